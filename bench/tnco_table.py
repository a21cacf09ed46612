#!/usr/bin/env python3
"""Contraction ordering benchmarks (issue 10): runs kspin-tnco and prints markdown tables.

    python3 bench/tnco_table.py [--data DIR] [--binary PATH] [--out FILE] [--tables train,sycamore,long]
                                [--times 10,60] [--long-time 300] [--seed N]

DIR defaults to ../shared/data/sycamore next to the repository. Every run's JSON line is appended
to FILE (default bench/tnco-runs.jsonl); a run already in FILE with the same binary (its SHA-256)
and arguments is not repeated, so a killed run resumes where it stopped, and another build runs
everything again instead of reprinting an older one's numbers. Tables:
  train     tensor trains and rings, N = 100..20000, greedy (one thread)
  sycamore  the RLSolver lists m12..m20 and cotengra's m20 JSON: greedy, random-greedy and the
            partition search at each --times limit, one thread
  long      m20 (list and JSON): the partition search for --long-time seconds on 2 threads
Costs are log10 F (no factor 2) and log2 of the largest intermediate.
"""
import argparse
import json
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from binary_identity import binary_identity  # noqa: E402

LOG2 = math.log10(2.0)
# The issue's measurements (opt_einsum 3.x, cotengra from source, no KaHyPar), log10 F.
COTENGRA = {
    "n53_m12": (17.49, 13.59, 13.28), "n53_m14": (19.38, 14.39, 14.16), "n53_m16": (25.59, 17.60, 17.06),
    "n53_m18": (26.49, 18.31, 17.58), "n53_m20": (26.19, 18.68, 18.38),
}
# The paper's Table 11: OE Greedy, CTG Greedy, CTG Kahypar, RL-Hamiltonian.
PAPER_11 = {
    "n53_m12": (17.795, 17.065, 13.408, 12.12), "n53_m14": (19.679, 19.282, 14.152, 14.731),
    "n53_m16": (25.889, 23.151, 17.012, 15.967), "n53_m18": (26.793, 23.570, 17.684, 15.777),
    "n53_m20": (26.491, 25.623, 18.826, 16.978),
}
# The paper's Table 10: OE Greedy, CTG Greedy, CTG Kahypar, RL-Hamiltonian ("-": not given).
PAPER_10 = {
    100: (30.927, 30.705, 30.710, 30.404), 200: (61.030, 60.808, 60.810, 60.507),
    400: (121.236, 121.014, 121.010, 120.713), 600: (181.442, 181.220, 181.220, 180.919),
    800: (241.648, 241.426, 241.430, 241.125), 1000: (301.854, 301.632, 301.630, 301.331),
    1500: (None, None, 452.150, 451.846), 2000: (None, None, 602.660, 602.361),
}
TRAIN_SIZES = [100, 200, 400, 600, 800, 1000, 1500, 2000, 5000, 10000, 20000]
LISTS = ["n53_m12", "n53_m14", "n53_m16", "n53_m18", "n53_m20"]
JSON_M20 = "sycamore_n53_m20_s0_e0_pABCDCDAB"


class Runs:
    """The runs of --out, keyed by the binary's identity and the command line (records written
    before the identity was part of the key match no build); new ones are appended as they finish."""

    def __init__(self, path):
        self.path = path
        self.done = {}
        if os.path.exists(path):
            with open(path) as f:
                for line in f:
                    if line.strip():
                        record = json.loads(line)
                        self.done[record["key"]] = record["result"]

    def get(self, binary, arguments):
        key = binary_identity(binary) + " " + " ".join(arguments)
        if key not in self.done:
            print(f"running kspin-tnco {key}", file=sys.stderr, flush=True)
            out = subprocess.run([binary] + arguments + ["--json", "--quiet"], check=True, capture_output=True, text=True).stdout
            self.done[key] = json.loads(out.strip().splitlines()[-1])
            with open(self.path, "a") as f:
                f.write(json.dumps({"key": key, "result": self.done[key]}) + "\n")
        return self.done[key]


def cell(result):
    return f"{result['log10_flops']:.3f} / {result['log2_width']:.0f}"


def train_table(runs, binary):
    print("| N | train: log10 F | optimum (N+1) log10 2 | time s | ring: log10 F | ring bound (N+2) log10 2 | time s |"
          " paper (OE greedy, CTG greedy, CTG KaHyPar, RL-Hamiltonian) |")
    print("|---|---|---|---|---|---|---|---|")
    for n in TRAIN_SIZES:
        train = runs.get(binary, ["--tensor-train", str(n), "--method", "greedy"])
        ring = runs.get(binary, ["--tensor-ring", str(n), "--method", "greedy"])
        paper = ", ".join("-" if v is None else f"{v:.3f}" for v in PAPER_10[n]) if n in PAPER_10 else ""
        print(f"| {n} | {train['log10_flops']:.3f} | {(n + 1) * LOG2:.3f} | {train['time_s']:.3f} |"
              f" {ring['log10_flops']:.3f} | {(n + 2) * LOG2:.3f} | {ring['time_s']:.3f} | {paper} |")


def instances(data):
    for name in LISTS:
        yield name, os.path.join(data, "rlsolver", name + ".txt")
    yield "m20 JSON", os.path.join(data, JSON_M20 + ".json")


def sycamore_table(runs, binary, data, times, seed):
    head = "| network | tensors | greedy | random-greedy {t} s | " + " | ".join(f"partition {t:g} s" for t in times)
    print(head.format(t=f"{times[-1]:g}") + " | issue: OE greedy, CTG random-greedy x128, CTG hyper 300 s |"
          " paper Table 11: OE greedy, CTG greedy, CTG KaHyPar, RL-Hamiltonian |")
    print("|---|---|---|---|" + "---|" * len(times) + "---|---|")
    for name, path in instances(data):
        greedy = runs.get(binary, [path, "--method", "greedy"])
        rgreedy = runs.get(binary, [path, "--method", "random-greedy", "--time-limit", f"{times[-1]:g}", "--seed", str(seed)])
        parts = [runs.get(binary, [path, "--method", "partition", "--time-limit", f"{t:g}", "--seed", str(seed)]) for t in times]
        key = "n53_m20" if name == "m20 JSON" else name
        issue = ", ".join(f"{v:.2f}" for v in COTENGRA[key])
        paper = ", ".join(f"{v:.3f}" for v in PAPER_11[key])
        print(f"| {name} | {greedy['tensors']} | {cell(greedy)} | {cell(rgreedy)} | " + " | ".join(cell(p) for p in parts) +
              f" | {issue} | {paper} |")


def long_table(runs, binary, data, seconds, seed):
    print(f"| network | partition {seconds:g} s, 2 threads: log10 F / width | time to best s | trials |")
    print("|---|---|---|---|")
    for name, path in [("n53_m20", os.path.join(data, "rlsolver", "n53_m20.txt")),
                       ("m20 JSON", os.path.join(data, JSON_M20 + ".json"))]:
        result = runs.get(binary, [path, "--method", "partition", "--time-limit", f"{seconds:g}", "--threads", "2",
                                   "--seed", str(seed)])
        print(f"| {name} | {cell(result)} | {result['time_to_best_s']:.1f} | {result['trials']} |")


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--data", default=os.path.join(root, "..", "shared", "data", "sycamore"))
    parser.add_argument("--binary", default=os.path.join(root, "build", "examples", "kspin-tnco"))
    parser.add_argument("--out", default=os.path.join(root, "bench", "tnco-runs.jsonl"))
    parser.add_argument("--tables", default="train,sycamore,long")
    parser.add_argument("--times", default="10,60")
    parser.add_argument("--long-time", type=float, default=300)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    if not os.access(args.binary, os.X_OK):
        sys.exit(f"tnco_table.py: {args.binary} is not built; build the project first")
    tables = args.tables.split(",")
    if ("sycamore" in tables or "long" in tables) and not os.path.isdir(args.data):
        sys.exit(f"tnco_table.py: no Sycamore folder at {args.data}; give --data DIR")
    runs = Runs(args.out)
    times = [float(t) for t in args.times.split(",")]
    if "train" in tables:
        train_table(runs, args.binary)
        print()
    if "sycamore" in tables:
        sycamore_table(runs, args.binary, args.data, times, args.seed)
        print()
    if "long" in tables:
        long_table(runs, args.binary, args.data, args.long_time, args.seed)


if __name__ == "__main__":
    main()
