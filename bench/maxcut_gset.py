#!/usr/bin/env python3
"""Max-Cut on Gset: runs kspin-maxcut on each instance and prints markdown tables.

    python3 bench/maxcut_gset.py [--data DIR] [--binary PATH] [--instances G14,G15,...]
                                 [--times 10,60] [--ablation-time 10] [--seed N] [--no-ablations]
    python3 bench/maxcut_gset.py --all [--time 60] [--seed N] [--mqlib PATH] [--out FILE.jsonl]

DIR defaults to ../shared/data/gset next to the repository. Every run is one thread. The first
table gives the cut at each time limit (an independent run per limit) and the gap to the
best-known value; the second, the ablations at --ablation-time seconds.

--all runs every G<k>.txt of DIR in numeric order at one time limit and prints one table with
each instance's cut, its gap to BLS's published cut and to the best known one
(bench/gset-best-known.tsv, with sources). With --mqlib, MQLib's BURER2002 heuristic
(`PATH -fM FILE -h BURER2002 -r SECONDS -s SEED`) runs at the same time on the other core with
the same limit and seed (kspin pinned to core 0, MQLib to core 1 with taskset), so the two are
compared side by side under the same load. With --out every finished instance is appended to
FILE as a JSON line, and running the same command again skips the instances already there.
"""
import argparse
import csv
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from binary_identity import binary_identity  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
# Best-known cuts as quoted in issue 3. BLS (Benlic & Hao 2013) reached all of them except G55
# (10294) and G70 (9541); 10299 and 9595 are later improvements from the literature.
BEST_KNOWN = {"G14": 3064, "G15": 3050, "G22": 13359, "G49": 6000, "G50": 5880, "G55": 10299, "G70": 9595}
# The paper's own results (Table 8, "RL-Hamiltonian").
PAPER = {"G14": 3003, "G15": 2965, "G22": 12991, "G49": 5790, "G50": 5720, "G55": 9830, "G70": 9091}

ABLATIONS = [
    ("(a) relaxed K-spin replicas only, K = 8", ["--polish", "none", "--no-reduce"]),
    ("(b) relaxed replicas only, K = 1 (no coupling)", ["--polish", "none", "--replicas", "1", "--no-reduce"]),
    ("(c) (a) + 1-flip local search", ["--polish", "local", "--no-reduce"]),
    ("(d) (c) + tabu search + the degree <= 2 kernelization: the default solver", []),
    ("(e) (d) from random starts instead of K-spin replicas", ["--start", "random"]),
    ("(f) (d) without the kernelization: (c) + tabu search alone", ["--no-reduce"]),
    ("(g) plain BLS with the paper's settings, no pool, no kernel", ["--bls-paper", "--restart-after", "0", "--no-reduce"]),
]


def run(binary, path, seconds, seed, extra):
    command = [binary, path, "--time-limit", str(seconds), "--seed", str(seed), "--json", "--quiet"] + extra
    out = subprocess.run(command, check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def read_best_known():
    """{instance: (n, bls, best_known, source)} from bench/gset-best-known.tsv."""
    table = {}
    with open(os.path.join(HERE, "gset-best-known.tsv")) as f:
        lines = [line.rstrip("\n") for line in f if line.strip() and not line.startswith("#")]
    for line in lines[1:]:
        name, n, bls, best, source = line.split("\t")
        table[name] = (int(n), int(bls), int(best), source)
    return table


def parse_mqlib(text):
    """(best cut, time to it in s) from MQLib's one result line,
    `limit,heuristic,"file",best_cut,elapsed_s,[cut:time;...]` (the history of new bests)."""
    for line in reversed(text.strip().splitlines()):
        fields = next(csv.reader([line]))
        if len(fields) >= 6 and fields[1] == "BURER2002":
            history = [entry.split(":") for entry in fields[5].strip("[]").split(";") if ":" in entry]
            return float(fields[3]), float(history[-1][1]) if history else float("nan")
    raise RuntimeError("no result line in MQLib's output:\n" + text)


def side_by_side(args, name, path, seconds):
    """kspin on core 0 and (with --mqlib) MQLib on core 1, started together."""
    kspin_command = ["taskset", "-c", "0", args.binary, path, "--time-limit", str(seconds), "--seed", str(args.seed),
                     "--json", "--quiet"]
    kspin = subprocess.Popen(kspin_command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    mqlib = None
    if args.mqlib:
        mqlib = subprocess.Popen(["taskset", "-c", "1", args.mqlib, "-fM", path, "-h", "BURER2002", "-r", str(seconds),
                                  "-s", str(args.seed)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    out, err = kspin.communicate()
    if kspin.returncode != 0:
        raise RuntimeError(f"kspin-maxcut failed on {name}: {err}")
    result = json.loads(out.strip().splitlines()[-1])
    row = {"instance": name, "n": result["n"], "m": result["m"], "seconds": seconds, "seed": args.seed,
           "binary": binary_identity(args.binary),
           "kspin_cut": result["cut"], "kspin_time_to_best_s": result["time_to_best_s"]}
    if mqlib:
        out, err = mqlib.communicate()
        if mqlib.returncode != 0:
            raise RuntimeError(f"MQLib failed on {name}: {err}")
        row["mqlib_cut"], row["mqlib_time_to_best_s"] = parse_mqlib(out)
    return row


def whole_gset(args):
    best_known = read_best_known()
    names = sorted((f[:-4] for f in os.listdir(args.data) if f.startswith("G") and f.endswith(".txt")),
                   key=lambda name: int(name[1:]))
    missing = [name for name in names if name not in best_known]
    if missing:
        sys.exit(f"maxcut_gset.py: no best-known cut for {', '.join(missing)} in bench/gset-best-known.tsv")
    done = {}
    if args.out and os.path.exists(args.out):
        with open(args.out) as f:
            for line in f:
                if line.strip():
                    row = json.loads(line)
                    if (row["seconds"] == args.time and row["seed"] == args.seed and ("mqlib_cut" in row or not args.mqlib)
                            and row.get("binary") == binary_identity(args.binary)):  # the same build only
                        done[row["instance"]] = row
    mq = bool(args.mqlib)
    header = "| instance | n | BLS | best known |" + (" MQLib BURER2002 |" if mq else "") + " kspin | "
    header += ("kspin - MQLib | " if mq else "") + "gap to BLS % | gap to best % | kspin time to best (s) |"
    print(f"{args.time:g} s per instance, one thread each, seed {args.seed}.")
    print()
    print(header)
    print("|---|---:|---:|---:|" + ("---:|" if mq else "") + "---:|" + ("---:|" if mq else "") + "---:|---:|---:|",
          flush=True)
    rows = []
    for name in names:
        row = done.get(name)
        if row is None:
            row = side_by_side(args, name, os.path.join(args.data, name + ".txt"), args.time)
            if args.out:
                with open(args.out, "a") as f:
                    f.write(json.dumps(row) + "\n")
        rows.append(row)
        n, bls, best, _ = best_known[name]
        cut = row["kspin_cut"]
        cells = f"| {name} | {row['n']} | {bls} | {best} |"
        if mq:
            cells += f" {row['mqlib_cut']:g} |"
        cells += f" {cut:g} |"
        if mq:
            cells += f" {cut - row['mqlib_cut']:+g} |"
        cells += f" {100.0 * (bls - cut) / bls:.2f} | {100.0 * (best - cut) / best:.2f} | {row['kspin_time_to_best_s']:.1f} |"
        print(cells, flush=True)
    print()
    at_bls = sum(1 for r in rows if r["kspin_cut"] >= best_known[r["instance"]][1])
    at_best = sum(1 for r in rows if r["kspin_cut"] >= best_known[r["instance"]][2])
    gaps = [100.0 * (best_known[r["instance"]][1] - r["kspin_cut"]) / best_known[r["instance"]][1] for r in rows]
    print(f"kspin: at or above BLS on {at_bls} of {len(rows)}, at the best known on {at_best}; "
          f"mean gap to BLS {sum(gaps) / len(gaps):.3f}%, largest {max(gaps):.3f}%.")
    if mq:
        above = sum(1 for r in rows if r["kspin_cut"] > r["mqlib_cut"])
        equal = sum(1 for r in rows if r["kspin_cut"] == r["mqlib_cut"])
        below = [r["instance"] for r in rows if r["kspin_cut"] < r["mqlib_cut"]]
        print(f"against MQLib BURER2002: above on {above}, equal on {equal}, below on {len(below)}"
              + (f" ({', '.join(below)})" if below else "") + ".")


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
    parser.add_argument("--all", action="store_true", help="every Gset instance of --data at --time seconds")
    parser.add_argument("--time", type=float, default=60, help="the time limit of --all")
    parser.add_argument("--mqlib", default="", help="MQLib's binary, run side by side with --all")
    parser.add_argument("--out", default="", help="with --all: a JSON-lines file of finished instances (resumes)")
    args = parser.parse_args()
    if not os.path.isdir(args.data):
        sys.exit(f"maxcut_gset.py: no Gset folder at {args.data}; give --data DIR")
    if not os.access(args.binary, os.X_OK):
        sys.exit(f"maxcut_gset.py: {args.binary} is not built; build the project first")
    if args.mqlib and not os.access(args.mqlib, os.X_OK):
        sys.exit(f"maxcut_gset.py: {args.mqlib} is not an executable")
    if args.all:
        whole_gset(args)
        return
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
