#!/usr/bin/env python3
"""Max-Cut on Gset: runs kspin-maxcut on each instance and prints markdown tables.

    python3 bench/maxcut_gset.py [--data DIR] [--binary PATH] [--instances G14,G15,...]
                                 [--times 10,60] [--ablation-time 10] [--seed N] [--no-ablations]

DIR defaults to ../shared/data/gset next to the repository. Every run is one thread. The first
table gives the cut at each time limit (an independent run per limit) and the gap to the
best-known value; the second, the ablations at --ablation-time seconds.
"""
import argparse
import json
import os
import subprocess
import sys

# Best-known cuts as quoted in issue 3. BLS (Benlic & Hao 2013) reached all of them except G55
# (10294) and G70 (9541); 10299 and 9595 are later improvements from the literature.
BEST_KNOWN = {"G14": 3064, "G15": 3050, "G22": 13359, "G49": 6000, "G50": 5880, "G55": 10299, "G70": 9595}
# The paper's own results (Table 8, "RL-Hamiltonian").
PAPER = {"G14": 3003, "G15": 2965, "G22": 12991, "G49": 5790, "G50": 5720, "G55": 9830, "G70": 9091}

ABLATIONS = [
    ("(a) relaxed K-spin replicas only, K = 8", ["--polish", "none", "--no-reduce"]),
    ("(b) relaxed replicas only, K = 1 (no coupling)", ["--polish", "none", "--replicas", "1", "--no-reduce"]),
    ("(c) (a) + 1-flip local search", ["--polish", "local", "--no-reduce"]),
    ("(d) (c) + tabu search: the default solver", []),
    ("(e) (d) from random starts instead of K-spin replicas", ["--start", "random"]),
    ("(f) (d) without the degree <= 2 kernelization", ["--no-reduce"]),
    ("(g) plain BLS with the paper's settings, no pool, no kernel", ["--bls-paper", "--restart-after", "0", "--no-reduce"]),
]


def run(binary, path, seconds, seed, extra):
    command = [binary, path, "--time-limit", str(seconds), "--seed", str(seed), "--json", "--quiet"] + extra
    out = subprocess.run(command, check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--data", default=os.path.join(root, "..", "shared", "data", "gset"))
    parser.add_argument("--binary", default=os.path.join(root, "build", "examples", "kspin-maxcut"))
    parser.add_argument("--instances", default=",".join(BEST_KNOWN))
    parser.add_argument("--times", default="10,60")
    parser.add_argument("--ablation-time", type=float, default=10)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--no-ablations", action="store_true")
    args = parser.parse_args()
    if not os.path.isdir(args.data):
        sys.exit(f"maxcut_gset.py: no Gset folder at {args.data}; give --data DIR")
    if not os.access(args.binary, os.X_OK):
        sys.exit(f"maxcut_gset.py: {args.binary} is not built; build the project first")
    instances = [name for name in args.instances.split(",") if name]
    times = [float(t) for t in args.times.split(",")]

    def gap(cut, name):
        best = BEST_KNOWN.get(name)
        return f"{100.0 * (best - cut) / best:.2f}" if best else "-"

    header = "| instance | n | m | best known | paper (Table 8) |"
    rule = "|---|---:|---:|---:|---:|"
    for t in times:
        header += f" kspin {t:g} s | gap % | time to best (s) |"
        rule += "---:|---:|---:|"
    print(header)
    print(rule, flush=True)
    for name in instances:
        path = os.path.join(args.data, name + ".txt")
        row = None
        cells = []
        for t in times:
            result = run(args.binary, path, t, args.seed, [])
            row = result
            cells.append(f" {result['cut']:g} | {gap(result['cut'], name)} | {result['time_to_best_s']:.1f} |")
        print(f"| {name} | {row['n']} | {row['m']} | {BEST_KNOWN.get(name, '-')} | {PAPER.get(name, '-')} |"
              + "".join(cells), flush=True)

    if args.no_ablations:
        return
    print()
    print(f"Ablations, {args.ablation_time:g} s each, seed {args.seed}: cut (gap % to the best known).")
    print()
    print("| variant | " + " | ".join(instances) + " |")
    print("|---|" + "---:|" * len(instances), flush=True)
    for label, extra in ABLATIONS:
        cells = []
        for name in instances:
            result = run(args.binary, os.path.join(args.data, name + ".txt"), args.ablation_time, args.seed, extra)
            cells.append(f"{result['cut']:g} ({gap(result['cut'], name)})")
        print(f"| {label} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
