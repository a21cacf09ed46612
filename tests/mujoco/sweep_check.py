#!/usr/bin/env python3
"""bench/mujoco_sweep.py's rule and table on made-up cells (no training, no MuJoCo): which cells
"help", stage 2's lambda in each of the rule's three cases, incomplete and foreign summaries
refused, the configs it writes, and the --csv that scripts/plot_sweep.sh draws.

    python3 tests/mujoco/sweep_check.py BENCH_DIR [PLOT_SCRIPT]
"""
import contextlib
import csv
import io
import json
import os
import subprocess
import sys
import tempfile
import types
import unittest

BENCH = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..", "bench")
PLOT = sys.argv[2] if len(sys.argv) > 2 else ""
sys.path.insert(0, BENCH)
sys.dont_write_bytecode = True  # no __pycache__ in the source tree
import mujoco_study  # noqa: E402
import mujoco_sweep as sweep  # noqa: E402

# 2000 resamples instead of 10000 (five times faster): the made-up cells lie far from the rule's
# edges, so the verdicts do not depend on it.
mujoco_study.RESAMPLES = sweep.RESAMPLES = 2000

# PPO's made-up final returns: mean 3000, a spread of several hundred.
PPO = [2200.0, 2500.0, 2700.0, 2850.0, 2950.0, 3050.0, 3150.0, 3300.0, 3500.0, 3800.0]
SAME_MEAN_TIGHT = [3000.0 + d for d in (-45, -35, -25, -15, -5, 5, 15, 25, 35, 45)]   # far smaller variance
SAME_MEAN_TIGHTER = [3000.0 + d for d in (-9, -7, -5, -3, -1, 1, 3, 5, 7, 9)]         # smaller still
LOW_MEAN_TIGHT = [1000.0 + d for d in (-9, -7, -5, -3, -1, 1, 3, 5, 7, 9)]            # smaller variance, mean far lower
WIDE = [3000.0 + 4 * (v - 3000.0) for v in PPO]                                        # 16 times the variance


def write_cell(out, task, cell, finals, seeds=sweep.SEEDS, first_seed=1):
    folder = os.path.join(out, f"{task}-{cell}")
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "summary.json"), "w") as f:
        json.dump({"first_seed": first_seed, "seeds": seeds, "final_returns": finals, "diverged_seeds": []}, f)
    with open(os.path.join(folder, "gait.json"), "w") as f:  # mujoco_study.gaits reads it instead of evaluating
        json.dump({"episodes": 10, "gait_counts": {"hopping": len(finals)}, "wanted_gait": "hopping",
                   "seeds_with_wanted_gait": len(finals)}, f)


def stage1(out, task, by_exponent):
    write_cell(out, task, "ppo", PPO)
    for lam in sweep.LAMBDAS:
        write_cell(out, task, sweep.cell_name(lam, sweep.STAGE1_K), by_exponent[sweep.exponent(lam)])


class Rule(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.out = self.dir.name

    def tearDown(self):
        self.dir.cleanup()

    def test_helps_needs_a_lower_variance_and_no_lower_mean(self):
        cases = {"same": (PPO, False), "tight": (SAME_MEAN_TIGHT, True), "low": (LOW_MEAN_TIGHT, False), "wide": (WIDE, False)}
        for name, (values, expected) in cases.items():
            variance, mean, helps = sweep.compare("hopper", name, PPO, values)
            self.assertEqual(helps, expected, f"{name}: variance {variance}, mean {mean}")
        variance, mean, _ = sweep.compare("hopper", "tight", PPO, SAME_MEAN_TIGHT)
        self.assertLess(variance[2], 0)
        self.assertLessEqual(mean[1], 0)
        self.assertGreaterEqual(mean[2], 0)
        self.assertAlmostEqual(mean[0], 0.0, places=9)
        _, low, _ = sweep.compare("hopper", "low", PPO, LOW_MEAN_TIGHT)
        self.assertLess(low[2], 0)  # the mean's CI lies below 0: harmful

    def test_stage2_picks_the_helping_lambda_with_the_lowest_variance_change(self):
        stage1(self.out, "hopper", {-10: PPO, -8: SAME_MEAN_TIGHT, -6: LOW_MEAN_TIGHT, -4: SAME_MEAN_TIGHTER, -2: WIDE})
        self.assertEqual(sweep.stage2_lambda(self.out, "hopper"), 2.0 ** -4)

    def test_stage2_without_a_helping_lambda_takes_the_harmless_one_with_the_lowest_variance_change(self):
        # Neither helps: PPO's own values (a variance change of 0) and WIDE's (+1500%), both harmless.
        stage1(self.out, "hopper", {-10: WIDE, -8: LOW_MEAN_TIGHT, -6: PPO, -4: LOW_MEAN_TIGHT, -2: LOW_MEAN_TIGHT})
        self.assertEqual(sweep.stage2_lambda(self.out, "hopper"), 2.0 ** -6)

    def test_stage2_takes_the_smallest_lambda_when_every_one_harms(self):
        stage1(self.out, "hopper", {e: LOW_MEAN_TIGHT for e in (-10, -8, -6, -4, -2)})
        self.assertEqual(sweep.stage2_lambda(self.out, "hopper"), 2.0 ** -10)

    def test_an_incomplete_or_foreign_stage1_gives_no_lambda(self):
        stage1(self.out, "hopper", {e: SAME_MEAN_TIGHT for e in (-10, -8, -6, -4, -2)})
        self.assertIsNotNone(sweep.stage2_lambda(self.out, "hopper"))
        cell = sweep.cell_name(2.0 ** -6, sweep.STAGE1_K)
        write_cell(self.out, "hopper", cell, SAME_MEAN_TIGHT[:3], seeds=3)  # a cell cut off
        self.assertIsNone(sweep.read_finals(self.out, "hopper", cell))
        self.assertIsNone(sweep.stage2_lambda(self.out, "hopper"))
        write_cell(self.out, "hopper", cell, SAME_MEAN_TIGHT, first_seed=5)  # a one-seed run's summary
        self.assertIsNone(sweep.stage2_lambda(self.out, "hopper"))
        os.remove(os.path.join(self.out, f"hopper-{cell}", "summary.json"))
        self.assertIsNone(sweep.stage2_lambda(self.out, "hopper"))
        self.assertIsNone(sweep.stage2_lambda(self.out, "halfcheetah"))  # nothing at all

    def test_names_and_configs(self):
        self.assertEqual(sweep.cell_name(2.0 ** -8, 16), "ppo+h-lambda2^-8-K16")
        self.assertEqual(sweep.cell_name(*sweep.REFERENCE), "ppo+h-lambda0.01-K16")
        with open(os.path.join(sweep.CONFIGS, "mujoco-ppo+h.cfg")) as f:
            base = f.read().splitlines()
        text = sweep.config_text(2.0 ** -6, 64).splitlines()
        self.assertTrue(text[0].startswith("#"))
        changed = [(a, b) for a, b in zip(base, text[1:]) if a != b]
        self.assertEqual(len(base), len(text) - 1)
        self.assertEqual(sorted(b for _, b in changed), ["h_lambda = 0.015625", "segment_length = 64"])
        self.assertEqual([a for a, b in zip(base, sweep.config_text(*sweep.REFERENCE).splitlines()[1:]) if a != b], [])

    def test_table_and_csv(self):
        stage1(self.out, "hopper", {-10: PPO, -8: SAME_MEAN_TIGHT, -6: LOW_MEAN_TIGHT, -4: SAME_MEAN_TIGHTER, -2: WIDE})
        write_cell(self.out, "hopper", sweep.cell_name(*sweep.REFERENCE), WIDE)
        for k in sweep.STAGE2_K:
            write_cell(self.out, "hopper", sweep.cell_name(2.0 ** -4, k), SAME_MEAN_TIGHT)
        write_cell(self.out, "halfcheetah", "ppo", PPO)  # a task whose stage 1 is still running
        table_csv = os.path.join(self.out, "sweep.csv")
        args = types.SimpleNamespace(out=self.out, binary="/nonexistent", gait_episodes=10, csv=table_csv)
        printed = io.StringIO()
        with contextlib.redirect_stdout(printed):
            sweep.table(args)
        text = printed.getvalue()
        self.assertIn("hopper: stage 2's lambda by the rule: 2^-4", text)
        self.assertNotIn("halfcheetah: stage 2", text)
        with open(table_csv) as f:
            rows = list(csv.DictReader(f))
        cells = [(r["task"], r["cell"]) for r in rows]
        self.assertEqual(len(rows), 1 + 5 + 1 + 2 + 1)
        self.assertIn(("hopper", "ppo+h-lambda0.01-K16"), cells)
        self.assertIn(("hopper", "ppo+h-lambda2^-4-K64"), cells)
        self.assertIn(("halfcheetah", "ppo"), cells)
        helps = {r["cell"]: r["helps"] for r in rows if r["task"] == "hopper"}
        self.assertEqual(helps["ppo"], "")
        self.assertEqual(helps["ppo+h-lambda2^-8-K16"], "1")
        self.assertEqual(helps["ppo+h-lambda2^-6-K16"], "0")
        self.assertEqual(helps["ppo+h-lambda2^-2-K16"], "0")
        for r in rows:  # the CIs bracket their point estimates
            self.assertLessEqual(float(r["mean_low"]), float(r["mean"]) + 1e-9)
            self.assertGreaterEqual(float(r["mean_high"]), float(r["mean"]) - 1e-9)
        if PLOT:
            png = os.path.join(self.out, "sweep.png")
            done = subprocess.run(["bash", PLOT, table_csv, png], capture_output=True, text=True)
            self.assertEqual(done.returncode, 0, done.stderr)
            with open(png, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
            self.assertGreater(os.path.getsize(png), 30000)
            missing = subprocess.run(["bash", PLOT, os.path.join(self.out, "none.csv"), png], capture_output=True, text=True)
            self.assertEqual(missing.returncode, 1)
            self.assertIn("no ", missing.stderr)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]], verbosity=1)
