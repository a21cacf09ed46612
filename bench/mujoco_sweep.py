#!/usr/bin/env python3
"""The H-term's dose-response on MuJoCo (issue 27): PPO+H's strength lambda and segment length K
swept on Hopper and HalfCheetah, 10 seeds a cell, against PPO's 10 seeds; resumable.

    python3 bench/mujoco_sweep.py --out runs/sweep [--binary PATH] [--jobs 2] [--only TASK] [--dry-run]
    python3 bench/mujoco_sweep.py --out runs/sweep --table [--gait-episodes 10] [--csv FILE]

Stage 1 trains, for each task, PPO (bench/configs/mujoco-ppo.cfg) and PPO+H at every lambda of
LAMBDAS with K = 16 (bench/configs/mujoco-ppo+h.cfg, kspin's recommended corrections, with only
`h_lambda` changed). Stage 2, once stage 1 is complete (one run trains the stage 1 of every task
it is given first), picks each task's lambda by RULE below and trains K = 4 and K = 64 at it (only `segment_length` changed; K = 16 is stage 1's
cell). Each cell is `kspin-mujoco train --json` into <out>/<task>-<cell>/, one seed per run,
--jobs runs at a time, so that killing the sweep and running the same command again continues
where it stopped (finished seeds are read back, the others resume from their checkpoints). Each
cell's config is written to <out>/configs/<cell>.cfg. --table trains nothing: per task, each cell's
seeds, mean, std, IQM, the variance change against PPO and the mean difference against PPO with
their 95% percentile-bootstrap CIs (the two samples resampled apart), whether it "helps" by RULE,
and the gait counts; --csv also writes those numbers for scripts/plot_sweep.sh.

Fixed before any run of the sweep (2026-12-25), not chosen after: the lambdas, K values, tasks,
seeds (1-10), 1M steps, the configs above, RULE and the choice of stage 2's lambda. A seed whose
training diverged stays in the statistics (with the final return of its last finite policy).

Added after the first cells (2026-12-25), changing no choice: the issue's "one more cell", the
recommended lambda = 0.01 at K = 16 that issue 12's study ran (REFERENCE), trained last. Its
runs did not survive, and the sweep's PPO cells reproduced that study's PPO rows to the digit,
so this cell checks the study's PPO+H rows too. It is tabled and drawn with the others but is
not one of the lambdas stage 2 chooses from.
"""
import argparse
import concurrent.futures
import csv
import json
import math
import os
import random
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import mujoco_study  # noqa: E402  (its statistics and gait labels)

CONFIGS = os.path.join(HERE, "configs")
TASKS = ("hopper", "halfcheetah")
LAMBDAS = (2.0 ** -10, 2.0 ** -8, 2.0 ** -6, 2.0 ** -4, 2.0 ** -2)
STAGE1_K = 16
STAGE2_K = (4, 64)
REFERENCE = (0.01, 16)  # issue 12's recommended lambda and K (mujoco-ppo+h.cfg as it is)
SEEDS = 10
RESAMPLES = mujoco_study.RESAMPLES
RULE = ('"helps": the 95% bootstrap CI of the variance change against PPO lies below 0 and the 95% CI '
        'of the mean difference against PPO includes or exceeds 0 (its upper end >= 0). Stage 2\'s '
        'lambda per task: of the lambdas that help, the one with the lowest variance change; if none '
        'helps, of those whose mean-difference CI includes or exceeds 0, the one with the lowest '
        'variance change; if there is none either, the smallest lambda.')


def exponent(lam):
    return round(math.log2(lam))


def lambda_text(lam):
    """2^e for the sweep's powers of two, else the value (REFERENCE's 0.01)."""
    return f"2^{exponent(lam)}" if 2.0 ** exponent(lam) == lam else repr(lam)


def cell_name(lam, k):
    return f"ppo+h-lambda{lambda_text(lam)}-K{k}"


def config_text(lam, k):
    """mujoco-ppo+h.cfg with h_lambda and segment_length replaced (both lines must be there)."""
    with open(os.path.join(CONFIGS, "mujoco-ppo+h.cfg")) as f:
        lines = f.read().splitlines()
    replaced = {"h_lambda": repr(lam), "segment_length": str(k)}
    found = set()
    out = [f"# issue 27's sweep: mujoco-ppo+h.cfg with h_lambda = {lam!r} and segment_length = {k}"]
    for line in lines:
        key = line.split("=", 1)[0].strip()
        if key in replaced and "=" in line and not line.lstrip().startswith("#"):
            out.append(f"{key} = {replaced[key]}")
            found.add(key)
        else:
            out.append(line)
    if found != set(replaced):
        sys.exit(f"mujoco_sweep.py: mujoco-ppo+h.cfg lacks {sorted(set(replaced) - found)}")
    return "\n".join(out) + "\n"


def cells_of_stage1():
    return [("ppo", None, None)] + [(cell_name(lam, STAGE1_K), lam, STAGE1_K) for lam in LAMBDAS]


def read_finals(out, task, cell):
    path = os.path.join(out, f"{task}-{cell}", "summary.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        line = json.load(f)
    if line.get("first_seed", 1) != 1 or line["seeds"] < SEEDS:
        return None  # a one-seed run's summary, or a cell cut off before its pass
    return line


def mean_difference(base, other, rng):
    point = statistics.fmean(other) - statistics.fmean(base)
    draws = sorted(statistics.fmean([rng.choice(other) for _ in other]) - statistics.fmean([rng.choice(base) for _ in base])
                   for _ in range(RESAMPLES))
    return point, draws[int(0.025 * RESAMPLES)], draws[int(0.975 * RESAMPLES) - 1]


def compare(task, cell, base, values):
    rng = random.Random(f"sweep {task} {cell}")  # each row's resamples are its own
    variance = mujoco_study.variance_change(base, values, rng)
    mean = mean_difference(base, values, rng)
    helps = variance[2] < 0 and mean[2] >= 0
    return variance, mean, helps


def stage2_lambda(out, task):
    """RULE's choice, from a complete stage 1; None while it is not."""
    base = read_finals(out, task, "ppo")
    if base is None:
        return None
    scored = []
    for lam in LAMBDAS:
        line = read_finals(out, task, cell_name(lam, STAGE1_K))
        if line is None:
            return None
        variance, mean, helps = compare(task, cell_name(lam, STAGE1_K), base["final_returns"], line["final_returns"])
        scored.append((lam, variance[0], mean[2] >= 0, helps))
    helping = [s for s in scored if s[3]]
    if helping:
        return min(helping, key=lambda s: (s[1], s[0]))[0]
    harmless = [s for s in scored if s[2]]
    if harmless:
        return min(harmless, key=lambda s: (s[1], s[0]))[0]
    return min(LAMBDAS)


def train_command(args, task, cell, seed):
    command = [args.binary, "train", "--task", task, "--seeds", "1", "--first-seed", str(seed), "--threads", "1",
               "--out", os.path.join(args.out, f"{task}-{cell}"), "--json"]
    if cell == "ppo":
        return command + ["--algo", "ppo", "--config", os.path.join(CONFIGS, "mujoco-ppo.cfg")]
    return command + ["--algo", "ppo+h", "--config", os.path.join(args.out, "configs", f"{cell}.cfg")]


def summary_command(args, task, cell):
    """All SEEDS seeds of a cell in one run: only reads the finished seeds back, writes summary.json."""
    command = train_command(args, task, cell, 1)
    at = command.index("--first-seed")
    del command[at:at + 2]
    command[command.index("--seeds") + 1] = str(SEEDS)
    return command


def run_cells(args, cells):
    """cells: (task, cell, lambda, K). One-seed runs, --jobs at a time, then a summary per cell."""
    os.makedirs(os.path.join(args.out, "configs"), exist_ok=True)
    for _, cell, lam, k in cells:
        if lam is not None:
            path = os.path.join(args.out, "configs", f"{cell}.cfg")
            text = config_text(lam, k)
            if not os.path.exists(path):
                with open(path, "w") as f:
                    f.write(text)
            with open(path) as f:
                if f.read() != text:
                    sys.exit(f"mujoco_sweep.py: {path} is not this sweep's config (remove it or use another --out)")
    # PPO's cells first (the baseline every comparison needs, and the cheapest), then the H-term's in
    # task order: the sweep spans several sessions, and a cell is usable once its 10 seeds are done
    runs = [train_command(args, task, cell, seed) for task, cell, _, _ in sorted(cells, key=lambda c: c[1] != "ppo")
            for seed in range(1, SEEDS + 1)]
    for command in runs:
        print("queued:", " ".join(command), file=sys.stderr, flush=True)
    if args.dry_run:
        return
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        results = [pool.submit(subprocess.run, command, stdout=subprocess.DEVNULL) for command in runs]
        failed = [(" ".join(c), r.result().returncode) for c, r in zip(runs, results) if r.result().returncode]
    if failed:
        sys.exit("mujoco_sweep.py: " + "; ".join(f"{c} exited with {rc}" for c, rc in failed))
    for task, cell, _, _ in cells:
        result = subprocess.run(summary_command(args, task, cell), check=True, stdout=subprocess.PIPE, text=True)
        line = json.loads(result.stdout.strip().splitlines()[-1])
        line["cell"] = cell
        with open(os.path.join(args.out, "sweep.jsonl"), "a") as log:
            log.write(json.dumps(line) + "\n")


def summarize_finished(args, task, cell):
    """Writes a cell's summary.json as soon as all its seeds are finished (result.cfg), so that a
    sweep still running elsewhere (it spans sessions) can be tabled cell by cell."""
    folder = os.path.join(args.out, f"{task}-{cell}")
    if read_finals(args.out, task, cell) is not None:
        return
    if not all(os.path.exists(os.path.join(folder, f"seed-{seed}", "result.cfg")) for seed in range(1, SEEDS + 1)):
        return
    done = subprocess.run(summary_command(args, task, cell), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if done.returncode:
        sys.exit(f"mujoco_sweep.py: summarizing {folder} failed ({done.returncode}): {done.stderr[-2000:]}")


def table(args):
    print(f"Rule (fixed before the runs): {RULE}\n")
    print("| task | cell | lambda | K | seeds | mean | std | IQM | variance vs PPO [95% CI] | mean - PPO [95% CI] | helps "
          "| gaits (wanted) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    rows = []
    for task in TASKS:
        cells = cells_of_stage1()
        for cell, _, _ in cells:  # stage 2's lambda needs stage 1's summaries
            summarize_finished(args, task, cell)
        base_line = read_finals(args.out, task, "ppo")
        lam2 = stage2_lambda(args.out, task)
        cells.append((cell_name(*REFERENCE), *REFERENCE))
        if lam2 is not None:
            cells += [(cell_name(lam2, k), lam2, k) for k in STAGE2_K]
        for cell, lam, k in cells:
            summarize_finished(args, task, cell)  # a no-op for stage 1's, done above
            line = read_finals(args.out, task, cell)
            if line is None:
                continue
            values = line["final_returns"]
            variance_text = mean_text = helps_text = ""
            variance = mean = (float("nan"),) * 3
            helps = None
            if cell != "ppo" and base_line is not None:
                variance, mean, helps = compare(task, cell, base_line["final_returns"], values)
                variance_text = f"{variance[0]:+.0f}% [{variance[1]:+.0f}%, {variance[2]:+.0f}%]"
                mean_text = f"{mean[0]:+.1f} [{mean[1]:+.1f}, {mean[2]:+.1f}]"
                helps_text = "yes" if helps else "no"
            counts, wanted, hits = mujoco_study.gaits(args.binary, task, os.path.join(args.out, f"{task}-{cell}"),
                                                      args.gait_episodes)
            modes = ", ".join(f"{mode} {count}" for mode, count in sorted(counts.items(), key=lambda kv: -kv[1]))
            diverged = line.get("diverged_seeds", [])
            seeds = f"{len(values)}" + (f" ({len(diverged)} diverged)" if diverged else "")
            print(f"| {task} | {cell} | {'' if lam is None else lambda_text(lam)} "
                  f"| {'' if k is None else k} | {seeds} | {statistics.fmean(values):.1f} | "
                  f"{mujoco_study.sample_std(values):.1f} | {mujoco_study.iqm(values):.1f} | {variance_text} | {mean_text} | "
                  f"{helps_text} | {modes} ({wanted}: {hits}/{len(values)}) |")
            mean_ci = mujoco_study.bootstrap(values, statistics.fmean, random.Random(f"mean {task} {cell}"))
            std_ci = mujoco_study.bootstrap(values, mujoco_study.sample_std, random.Random(f"std {task} {cell}"))
            rows.append({"task": task, "cell": cell, "lambda": "" if lam is None else lam, "K": "" if k is None else k,
                         "mean": statistics.fmean(values), "mean_low": mean_ci[0], "mean_high": mean_ci[1],
                         "std": mujoco_study.sample_std(values), "std_low": std_ci[0], "std_high": std_ci[1],
                         "helps": "" if helps is None else int(helps)})
        if lam2 is not None:
            print(f"\n{task}: stage 2's lambda by the rule: 2^{exponent(lam2)}")
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=list(rows[0]) if rows else ["task"])
            writer.writeheader()
            writer.writerows(rows)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--binary", default=os.path.join(HERE, "..", "build", "examples", "kspin-mujoco"))
    parser.add_argument("--out", required=True)
    parser.add_argument("--jobs", type=int, default=2, help="one-seed runs at once")
    parser.add_argument("--only", default="", help="one task (hopper or halfcheetah)")
    parser.add_argument("--dry-run", action="store_true")
    parser.add_argument("--table", action="store_true")
    parser.add_argument("--gait-episodes", type=int, default=10)
    parser.add_argument("--csv", default="", help="with --table: the numbers of the figure")
    args = parser.parse_args()
    if args.jobs < 1:
        sys.exit("mujoco_sweep.py: --jobs must be at least 1")
    if args.only and args.only not in TASKS:
        sys.exit(f"mujoco_sweep.py: --only must be one of {', '.join(TASKS)}, got '{args.only}'")
    if args.table:
        table(args)
        return
    tasks = [args.only] if args.only else list(TASKS)
    run_cells(args, [(task, cell, lam, k) for task in tasks for cell, lam, k in cells_of_stage1()])
    if args.dry_run:
        return
    for task in tasks:
        lam = stage2_lambda(args.out, task)
        if lam is None:
            sys.exit(f"mujoco_sweep.py: {task}'s stage 1 is not complete")
        print(f"{task}: stage 2 at lambda 2^{exponent(lam)} by the rule", file=sys.stderr)
        run_cells(args, [(task, cell_name(lam, k), lam, k) for k in STAGE2_K])
    run_cells(args, [(task, cell_name(*REFERENCE), *REFERENCE) for task in tasks])


if __name__ == "__main__":
    main()
