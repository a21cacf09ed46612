#!/usr/bin/env python3
"""RL final returns over seeds: runs `kspin-rl train --json` per configuration and prints markdown.

    python3 bench/rl_table.py [--binary PATH] [--seeds 10] [--threads 2] [--only pendulum|mountaincar]
                              [--out DIR]

Every configuration trains --seeds seeds (1, 2, ...) with the file in bench/configs/ for its
environment and algorithm; rows marked * add the H-term settings in H_VARIANT to the same file. A
final return is the mean undiscounted return of 10 deterministic evaluation episodes. The
variance reduction compares each +H row with its base algorithm on the same seeds:
100 (1 - var(+H) / var(base)). Seconds per seed are wall time of one seed; they are comparable
only between rows run with the same --threads on an otherwise idle machine (the PPO Pendulum row
is always run on one thread, for the time goal).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIGS = os.path.join(HERE, "configs")
# The H-term settings of the * rows: off-policy correction of D2's stale segments (clipped
# per-decision importance weights), rewards standardized with the buffer's running statistics
# (a constant baseline: Eq. 5's expected gradient is unchanged), and, for PPO, a smaller lambda.
# The unstarred +H rows: the paper's literal H-term, spelled out (kspin's defaults, when the H-term
# is enabled, are the starred settings).
H_LITERAL = ["h_lambda = 0.125", "h_correction = none", "segment_reward_normalization = none"]
H_VARIANT = {
    "ppo+h": ["h_correction = clipped_importance", "segment_reward_normalization = running_standardize",
              "h_lambda = 0.01"],
    "ddpg+h": ["h_correction = clipped_importance"],
}
ROWS = [  # (env, algo, config file, variant?, threads override)
    ("pendulum", "ppo", "pendulum-ppo.cfg", False, 1),
    ("pendulum", "ppo+h", "pendulum-ppo.cfg", False, None),
    ("pendulum", "ppo+h", "pendulum-ppo.cfg", True, None),
    ("pendulum", "ddpg", "pendulum-ddpg.cfg", False, None),
    ("pendulum", "ddpg+h", "pendulum-ddpg.cfg", False, None),
    ("pendulum", "ddpg+h", "pendulum-ddpg.cfg", True, None),
    ("mountaincar", "ppo", "mountaincar-ppo.cfg", False, None),
    ("mountaincar", "ppo+h", "mountaincar-ppo.cfg", False, None),
    ("mountaincar", "ppo+h", "mountaincar-ppo.cfg", True, None),
    ("mountaincar", "ddpg", "mountaincar-ddpg.cfg", False, None),
    ("mountaincar", "ddpg+h", "mountaincar-ddpg.cfg", False, None),
]


def run(binary, env, algo, config, seeds, threads, out):
    command = [binary, "train", "--env", env, "--algo", algo, "--seeds", str(seeds), "--threads", str(threads),
               "--config", config, "--json"]
    if out:
        command += ["--out", out]
    print("running:", " ".join(command), file=sys.stderr, flush=True)
    result = subprocess.run(command, check=True, capture_output=True, text=True)
    return json.loads(result.stdout.strip().splitlines()[-1])


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--binary", default=os.path.join(HERE, "..", "build", "examples", "kspin-rl"))
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--only", choices=["pendulum", "mountaincar"])
    parser.add_argument("--out", help="keep each run's CSVs under this directory (for scripts/plot_returns.sh)")
    args = parser.parse_args()
    results = {}
    lines = ["| env | algo | steps | seeds | mean | std | IQM | 95% CI | goal reached (seeds) | variance reduction vs base | s per seed |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    with tempfile.TemporaryDirectory() as scratch:
        for env, algo, name, variant, threads in ROWS:
            if args.only and env != args.only:
                continue
            config = os.path.join(CONFIGS, name)
            label = algo + ("*" if variant else "")
            if "+h" in algo:
                with open(config) as f:
                    text = f.read()
                config = os.path.join(scratch, f"{env}-{algo}{'-variant' if variant else ''}.cfg")
                with open(config, "w") as f:
                    f.write(text + "\n" + "\n".join(H_VARIANT[algo] if variant else H_LITERAL) + "\n")
            out = os.path.join(args.out, f"{env}-{label.replace('+', 'p').replace('*', '-variant')}") if args.out else None
            r = run(args.binary, env, algo, config, args.seeds, threads or args.threads, out)
            results[(env, label)] = r
            base = results.get((env, algo.replace("+h", ""))) if "+h" in algo else None
            reduction = "—"
            if base and base["variance"] > 0:
                percent = 100.0 * (1.0 - r['variance'] / base['variance'])
                reduction = f"{percent:+.0f}%" if percent > -1000 else "< -999%"
            goal = f"{r['seeds_reaching_goal']}/{r['seeds']}" if env == "mountaincar" else "—"
            lines.append(f"| {env} | {label} | {r['steps']} | {r['seeds']} | {r['mean']:.1f} | {r['std']:.1f} | "
                         f"{r['iqm']:.1f} | [{r['ci95'][0]:.1f}, {r['ci95'][1]:.1f}] | {goal} | {reduction} | "
                         f"{r['seconds_per_seed']:.1f} |")
            print(lines[-1], file=sys.stderr, flush=True)
    print("\n".join(lines))
    print("\n* = with " + "; ".join(f"{k}: " + ", ".join(v) for k, v in H_VARIANT.items()))


if __name__ == "__main__":
    main()
