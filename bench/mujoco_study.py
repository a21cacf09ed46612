#!/usr/bin/env python3
"""The MuJoCo study (issue 12): PPO and PPO+H on the six tasks over many seeds, DDPG and DDPG+H on
Hopper and HalfCheetah, resumable.

    python3 bench/mujoco_study.py --out runs/mujoco [--binary PATH] [--threads 2] [--only TASK[,TASK]]
                                  [--variants ppo,ppo+h,ppo+h-literal,ddpg,ddpg+h] [--jobs J] [--dry-run]
    python3 bench/mujoco_study.py --out runs/mujoco --table [--gait-episodes 10]

Runs `kspin-mujoco train --json` for every (task, variant) of PLAN in order, each into
<out>/<task>-<variant>/ with the runner's per-seed checkpoints: killing it and running the same
command again continues where it stopped (finished seeds are read back, the others resume from
their checkpoints). Each finished configuration's JSON line is appended to <out>/study.jsonl.
With --jobs J > 1 the unit of work is a seed instead of a configuration: J one-seed runs
(`--seeds 1 --first-seed K --threads 1`) at a time over all the selected configurations, then one
pass per configuration over all its seeds (which only reads them back) writes its summary.json
and JSON line. That keeps J cores busy where a configuration has fewer seeds than cores (DDPG's 3
seeds on 2 cores leave one idle for a third of the time with --threads 2).
--table trains nothing: it reads every finished configuration under --out (summary.json) and
prints, per task and variant, the seeds, mean, std, IQM, 95% percentile-bootstrap CIs of the
mean and of the std, the variance change of each PPO+H variant against PPO (DDPG+H against
DDPG) in % with its bootstrap CI, and the gait counts (running `kspin-mujoco evaluate --gait` on each run's seeds
first when its gait.json is missing), beside the paper's Table 5. A seed whose training diverged
(kspin-mujoco's diverged_seeds) is kept, with the final return of its last finite policy, and
counted in the seeds column.
The settings were fixed before any MuJoCo PPO+H run: bench/configs/mujoco-ppo.cfg (CleanRL's
PPO), mujoco-ppo+h.cfg (kspin's recommended H-term from Pendulum) and mujoco-ppo+h-literal.cfg
(the paper's literal H-term); the seed counts are issue 12's minimums. DDPG's, before any MuJoCo
DDPG run: mujoco-ddpg-small.cfg (CleanRL's DDPG at 128x128, for cost) and mujoco-ddpg+h-small.cfg
(the same with the H-term that was harmless on Pendulum: the paper's lambda, clipped importance
weights).
"""
import argparse
import concurrent.futures
import json
import os
import random
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIGS = os.path.join(HERE, "configs")
VARIANTS = {  # variant: (--algo, config file)
    "ppo": ("ppo", "mujoco-ppo.cfg"),
    "ppo+h": ("ppo+h", "mujoco-ppo+h.cfg"),
    "ppo+h-literal": ("ppo+h", "mujoco-ppo+h-literal.cfg"),
    "ddpg": ("ddpg", "mujoco-ddpg-small.cfg"),
    "ddpg+h": ("ddpg+h", "mujoco-ddpg+h-small.cfg"),
}
BASELINE = {"ppo+h": "ppo", "ppo+h-literal": "ppo", "ddpg+h": "ddpg"}  # the variance change is against this
SEEDS = {"swimmer": 10, "hopper": 10, "walker2d": 10, "halfcheetah": 10, "ant": 5, "humanoid": 5}
LITERAL_SEEDS = 3  # the literal PPO+H: 3 seeds per task first (more where it does not collapse)
# DDPG and DDPG+H (issue 12's minimum): Hopper and HalfCheetah, 3 seeds, 300k steps each.
DDPG_TASKS = ("hopper", "halfcheetah")
DDPG_SEEDS = 3
DDPG_STEPS = 300000
# cheap tasks first, so that whole rows finish early
PLAN = [(task, variant) for variant in ("ppo", "ppo+h", "ppo+h-literal")
        for task in ("hopper", "halfcheetah", "swimmer", "walker2d", "ant", "humanoid")]
PLAN += [(task, variant) for variant in ("ddpg", "ddpg+h") for task in DDPG_TASKS]


def seeds_of(task, variant):
    if variant in ("ddpg", "ddpg+h"):
        return DDPG_SEEDS
    return LITERAL_SEEDS if variant == "ppo+h-literal" else SEEDS[task]


# The paper's Table 5 (v3 tasks, 20 seeds): PPO and PPO+H (K = 16) mean +- the printed spread,
# and the count of "stationary" policies (PPO -> PPO+H).
PAPER = {
    "halfcheetah": ("4720.8 +- 969.2", "5104.3 +- 228.4", "13 -> 20"),
    "ant": ("4164 +- 1563.4", "4645.6 +- 225.4", "17 -> 20"),
    "humanoid": ("9433.4 +- 2513.5", "10189.1 +- 683.7", "7 -> 16"),
    "hopper": ("2659.3 +- 905.3", "3300.1 +- 184.2", "10 -> 20"),
    "swimmer": ("110.7", "132.5", "14 -> 20"),
    "walker2d": ("5461.7 +- 1290.1", "5927.2 +- 296.8", "5 -> 16"),
}
RESAMPLES = 10000


def sample_std(values):
    return statistics.stdev(values) if len(values) > 1 else 0.0


def iqm(values):
    ordered = sorted(values)
    cut = len(ordered) // 4
    kept = ordered[cut:len(ordered) - cut] if len(ordered) >= 4 else ordered
    return statistics.fmean(kept)


def bootstrap(values, statistic, rng):
    draws = sorted(statistic([rng.choice(values) for _ in values]) for _ in range(RESAMPLES))
    return draws[int(0.025 * RESAMPLES)], draws[int(0.975 * RESAMPLES) - 1]


def variance_change(base, other, rng):
    """100 (var(other) / var(base) - 1) and its bootstrap CI (the two samples resampled apart).
    A resample of `base` with no spread gives +inf where `other`'s has some (a rise without bound,
    kept in the percentiles: with 3 baseline seeds that is about 1 draw in 9) and is undefined
    only where neither has any (0/0, dropped)."""
    def change(b, o):
        vb = statistics.variance(b) if len(b) > 1 else 0.0
        vo = statistics.variance(o) if len(o) > 1 else 0.0
        if vb == 0:
            return float("nan") if vo == 0 else float("inf")
        return 100.0 * (vo / vb - 1.0)
    point = change(base, other)
    # NaN (0/0) is dropped *before* sorting: NaN compares false both ways, so a list holding it
    # does not sort and its percentiles are garbage. +inf sorts last, as it should.
    draws = [change([rng.choice(base) for _ in base], [rng.choice(other) for _ in other]) for _ in range(RESAMPLES)]
    draws = sorted(d for d in draws if d == d)
    if not draws:
        return point, float("nan"), float("nan")
    return point, draws[int(0.025 * len(draws))], draws[int(0.975 * len(draws)) - 1]


def gaits(binary, task, out, episodes):
    path = os.path.join(out, "gait.json")
    summary = os.path.join(out, "summary.json")
    seeds = None
    if os.path.exists(summary):
        with open(summary) as f:
            seeds = json.load(f).get("seeds")
    if os.path.exists(path):
        with open(path) as f:
            labels = json.load(f)
        # labels from another episode count, or of fewer (or other) seeds than the summary's
        if labels.get("episodes") != episodes or (seeds is not None and sum(labels.get("gait_counts", {}).values()) != seeds):
            os.remove(path)
    if not os.path.exists(path):
        subprocess.run([binary, "evaluate", "--task", task, "--run", out, "--episodes", str(episodes), "--gait", "--json"],
                       check=True, stdout=subprocess.DEVNULL)
    with open(path) as f:
        line = json.load(f)
    return line["gait_counts"], line["wanted_gait"], line["seeds_with_wanted_gait"]


def table(args):
    print("| task | variant | seeds | mean | std | IQM | 95% CI of the mean | 95% CI of the std | variance vs PPO (DDPG) "
          "| gaits (wanted) | paper: PPO / PPO+H, stationary |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for task in SEEDS:
        finals, diverged = {}, {}
        for variant in VARIANTS:
            summary = os.path.join(args.out, f"{task}-{variant}", "summary.json")
            if os.path.exists(summary):
                with open(summary) as f:
                    line = json.load(f)
                if line.get("first_seed", 1) != 1 or line["seeds"] < seeds_of(task, variant):
                    # a one-seed run of --jobs (or a study cut off before its per-configuration
                    # pass) leaves a summary of part of the seeds: not a row of the study
                    print(f"mujoco_study.py: {summary} holds seeds {line.get('first_seed', 1)}.."
                          f"{line.get('first_seed', 1) + line['seeds'] - 1} of {seeds_of(task, variant)}: "
                          f"left out (run the study's command again to finish it)", file=sys.stderr)
                    continue
                finals[variant] = line["final_returns"]
                diverged[variant] = line.get("diverged_seeds", [])  # kept in the statistics
        for variant, values in finals.items():
            rng = random.Random(f"{task} {variant}")  # each row's resamples are its own: rows do not move each other
            mean_ci = bootstrap(values, statistics.fmean, rng)
            std_ci = bootstrap(values, sample_std, rng)
            change = ""
            base = BASELINE.get(variant)
            if base in finals:
                point, low, high = variance_change(finals[base], values, rng)
                change = f"{point:+.0f}% [{low:+.0f}%, {high:+.0f}%]"
            counts, wanted, hits = gaits(args.binary, task, os.path.join(args.out, f"{task}-{variant}"), args.gait_episodes)
            modes = ", ".join(f"{mode} {count}" for mode, count in sorted(counts.items(), key=lambda kv: -kv[1]))
            paper = PAPER[task] if variant.startswith("ppo") else ("Fig. 2 only", "Fig. 2 only", "-")
            seeds = f"{len(values)}" + (f" ({len(diverged[variant])} diverged)" if diverged[variant] else "")
            print(f"| {task} | {variant} | {seeds} | {statistics.fmean(values):.1f} | {sample_std(values):.1f} | "
                  f"{iqm(values):.1f} | [{mean_ci[0]:.1f}, {mean_ci[1]:.1f}] | [{std_ci[0]:.1f}, {std_ci[1]:.1f}] | "
                  f"{change} | {modes} ({wanted}: {hits}/{len(values)}) | "
                  f"{paper[0] if variant == 'ppo' else paper[1]}, {paper[2]} |")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--binary", default=os.path.join(HERE, "..", "build", "examples", "kspin-mujoco"))
    parser.add_argument("--out", required=True)
    parser.add_argument("--threads", type=int, default=2, help="seeds of one configuration trained at once")
    parser.add_argument("--jobs", type=int, default=1,
                        help="one-seed runs at once over all the selected configurations (overrides --threads)")
    parser.add_argument("--only", default="", help="comma-separated tasks")
    parser.add_argument("--variants", default=",".join(VARIANTS))
    parser.add_argument("--dry-run", action="store_true")
    parser.add_argument("--table", action="store_true", help="print the results table of the finished runs")
    parser.add_argument("--gait-episodes", type=int, default=10)
    args = parser.parse_args()
    if args.table:
        table(args)
        return
    only = set(filter(None, args.only.split(",")))
    variants = args.variants.split(",")
    for variant in variants:
        if variant not in VARIANTS:
            sys.exit(f"mujoco_study.py: unknown variant '{variant}' (known: {', '.join(VARIANTS)})")
    if args.jobs < 1:
        sys.exit("mujoco_study.py: --jobs must be at least 1")
    os.makedirs(args.out, exist_ok=True)
    selected = [(task, variant) for task, variant in PLAN
                if (not only or task in only) and variant in variants]

    def train_command(task, variant, seeds, first_seed, threads):
        algo, config = VARIANTS[variant]
        command = [args.binary, "train", "--task", task, "--algo", algo, "--seeds", str(seeds),
                   "--threads", str(threads), "--config", os.path.join(CONFIGS, config),
                   "--out", os.path.join(args.out, f"{task}-{variant}"), "--json"]
        if first_seed != 1:
            command += ["--first-seed", str(first_seed)]
        if algo.startswith("ddpg"):
            command += ["--steps", str(DDPG_STEPS)]
        return command

    if args.jobs > 1:
        # First every seed on its own, J at a time; the per-configuration pass below then finds
        # them all finished and only reads them back.
        # The H-term's configurations first: they cost about twice their baseline, and starting
        # the longest runs first ends the pool sooner.
        by_cost = sorted(selected, key=lambda row: "+h" not in row[1])
        seed_runs = [train_command(task, variant, 1, seed, 1) for task, variant in by_cost
                     for seed in range(1, seeds_of(task, variant) + 1)]
        for command in seed_runs:
            print("queued:", " ".join(command), file=sys.stderr, flush=True)
        if not args.dry_run:
            with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
                runs = [pool.submit(subprocess.run, command, stdout=subprocess.DEVNULL) for command in seed_runs]
                failed = [(" ".join(c), r.result().returncode) for c, r in zip(seed_runs, runs) if r.result().returncode]
            if failed:
                sys.exit("mujoco_study.py: " + "; ".join(f"{c} exited with {rc}" for c, rc in failed))
    for task, variant in selected:
        command = train_command(task, variant, seeds_of(task, variant), 1, 1 if args.jobs > 1 else args.threads)
        print("running:", " ".join(command), file=sys.stderr, flush=True)
        if args.dry_run:
            continue
        result = subprocess.run(command, check=True, stdout=subprocess.PIPE, text=True)
        line = json.loads(result.stdout.strip().splitlines()[-1])
        line["variant"] = variant
        with open(os.path.join(args.out, "study.jsonl"), "a") as log:
            log.write(json.dumps(line) + "\n")
        print(json.dumps(line), flush=True)


if __name__ == "__main__":
    main()
