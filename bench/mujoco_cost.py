#!/usr/bin/env python3
"""The training cost of issue 12's study, per seed and in total, measured on one machine.

    python3 bench/mujoco_cost.py --binary build/examples/kspin-mujoco [--steps 200000] [--jobs 2]
                                 [--tasks swimmer,hopper,...] [--variants ppo,ppo+h,ppo+h-literal]
                                 [--segment-lengths 4,16,64]

Trains one seed (seed 1) of every (task, variant) for --steps environment steps with the study's
config (bench/mujoco_study.py's VARIANTS) and a single one-episode evaluation (evaluations = 1,
evaluation_episodes = 1 in a copy of the config), --jobs of them at once (each on its own core:
the trainer is single-threaded), and prints a markdown table: environment steps per second
including the learning, the ratio to PPO on the same task, the implied seconds for one seed of
the study's length (study steps / that rate: the evaluations are left out, and a 200k-step rate
is that of the early, short-episode phase) and the study's CPU hours for that row (times its
seed count). The study's seeds are far longer than this measurement; the point is the cost of a
seed on an idle core, which the study's own seconds_per_seed (two seeds at a time, paused for
other benchmarks, resumed across sessions) does not give.

--segment-lengths K1,K2,... measures each H-term variant once per K instead, its config's
segment_length replaced (rows "ppo+h K=4" ...): the cost per step of the H-term at each K, as
issue 27's sweep trains it (the sweep's h_lambda does not change the work per step).
"""
import argparse
import concurrent.futures
import csv
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mujoco_study  # noqa: E402  (VARIANTS, CONFIGS, seeds_of, DDPG_STEPS)

TASKS = tuple(mujoco_study.SEEDS)  # the study's tasks, in its table's order
STUDY_STEPS = 1000000


def config_copy(task, variant, directory, segment_length=None):
    """The study's config for `variant` with one one-episode evaluation (and, where given, this
    segment_length; nothing else changed)."""
    _, name = mujoco_study.VARIANTS[variant]
    replaced = ["evaluations", "evaluation_episodes"] + (["segment_length"] if segment_length else [])
    with open(os.path.join(mujoco_study.CONFIGS, name)) as f:
        original = f.readlines()
    lines = [line for line in original if line.split("=")[0].strip() not in replaced]
    if segment_length and not any(line.split("=")[0].strip() == "segment_length" for line in original):
        raise RuntimeError(f"{name} has no segment_length line to replace")
    # one file per run (task included): two jobs never write a config another one is reading
    path = os.path.join(directory, f"{task}-{variant}" + (f"-K{segment_length}" if segment_length else "") + ".cfg")
    with open(path, "w") as f:
        f.writelines(lines)
        f.write("\nevaluations = 1\nevaluation_episodes = 1\n")
        if segment_length:
            f.write(f"segment_length = {segment_length}\n")
    return path


def measure(binary, task, variant, steps, directory, segment_length=None):
    algo, _ = mujoco_study.VARIANTS[variant]
    out = os.path.join(directory, f"{task}-{variant}" + (f"-K{segment_length}" if segment_length else ""))
    command = [binary, "train", "--task", task, "--algo", algo, "--seeds", "1", "--steps", str(steps),
               "--config", config_copy(task, variant, directory, segment_length), "--out", out, "--checkpoint-every", "100000",
               "--json"]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} failed ({done.returncode}): {done.stderr.strip()[-400:]}")
    result = json.loads(done.stdout.strip().splitlines()[-1])
    with open(os.path.join(out, "seed-1", "evaluations.csv")) as f:
        trained = int(list(csv.DictReader(f))[-1]["environment_steps"])  # PPO rounds up to whole rollouts
    return trained, result["seconds_per_seed"], result["diverged_seeds"]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--binary", default="build/examples/kspin-mujoco")
    parser.add_argument("--steps", type=int, default=200000)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--tasks", default=",".join(TASKS))
    parser.add_argument("--variants", default="ppo,ppo+h,ppo+h-literal")
    parser.add_argument("--segment-lengths", default="",
                        help="comma-separated K: each H-term variant once per K (its segment_length replaced)")
    args = parser.parse_args()
    tasks = [t for t in args.tasks.split(",") if t]
    variants = [v for v in args.variants.split(",") if v]
    for t in tasks:
        if t not in TASKS:
            parser.error(f"--tasks: unknown task '{t}' (one of {', '.join(TASKS)})")
    for v in variants:
        if v not in mujoco_study.VARIANTS:
            parser.error(f"--variants: unknown variant '{v}' (one of {', '.join(mujoco_study.VARIANTS)})")
    try:
        lengths = [int(k) for k in args.segment_lengths.split(",") if k]
    except ValueError:
        parser.error(f"--segment-lengths: '{args.segment_lengths}' is not a comma-separated list of integers")
    if any(k < 2 for k in lengths):
        parser.error("--segment-lengths: each K must be >= 2")
    if args.steps <= 0 or args.jobs <= 0:
        parser.error("--steps and --jobs must be positive")
    if not os.access(args.binary, os.X_OK):
        parser.error(f"--binary: {args.binary} is not an executable (build the kspin-mujoco target)")
    def lengths_of(variant):  # the H-term variants once per K where --segment-lengths is given
        return lengths if lengths and "+h" in variant else [None]

    rows = [(t, v, k) for t in tasks for v in variants for k in lengths_of(v)]
    with tempfile.TemporaryDirectory(prefix="kspin-mujoco-cost-") as directory:
        with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
            futures = {row: pool.submit(measure, args.binary, row[0], row[1], args.steps, directory, row[2]) for row in rows}
            measured = {row: f.result() for row, f in futures.items()}
    print(f"| task | variant | steps | seconds | env steps/s incl. learning | cost vs PPO | s per study seed (est.) "
          f"| study seeds | study CPU hours (est.) |")
    print("|---|---|---|---|---|---|---|---|---|")
    total = 0.0
    for task, variant, k in rows:
        trained, seconds, diverged = measured[(task, variant, k)]
        rate = trained / seconds
        ppo = measured.get((task, "ppo", None))
        ratio = f"{(ppo[0] / ppo[1]) / rate:.2f}x" if ppo and variant != "ppo" else ""
        study_steps = mujoco_study.DDPG_STEPS if variant.startswith("ddpg") else STUDY_STEPS
        per_seed = study_steps / rate
        seeds = mujoco_study.seeds_of(task, variant)
        hours = per_seed * seeds / 3600
        total += hours
        note = " (diverged)" if diverged else ""
        name = f"{variant} K={k}" if k else variant
        print(f"| {task} | {name}{note} | {trained} | {seconds:.1f} | {rate:.0f} | {ratio} | {per_seed:.0f} "
              f"| {seeds} | {hours:.2f} |")
    print(f"| **total** | | | | | | | | **{total:.2f}** |")


if __name__ == "__main__":
    main()
