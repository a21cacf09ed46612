#!/usr/bin/env python3
"""QUBO on Beasley's bqp instances (or Palubeckis's p3000-p7000, --set palubeckis): kspin-maxcut
against the best known values and, side by side, MQLib's QUBO heuristics. Prints a markdown table.

    python3 bench/qubo_bqp.py [--set bqp|palubeckis] [--data DIR] [--binary PATH] [--time 10] [--seed 1]
                              [--mqlib PATH] [--heuristics PALUBECKIS2004bMST2,GLOVER2010]
                              [--instances bqp50_1,...] [--out FILE.jsonl]

--set palubeckis generates the 21 instances with `kspin-maxcut --palubeckis NAME` (their best known
values come with them) and gives MQLib the file that `--write-problem` writes.

DIR defaults to ../shared/data/qubo next to the repository (qbsolv's .qubo files, maximized as
Beasley's problems are; the best known values are read from its PROVENANCE.txt). Every run is one
thread at --time seconds and --seed. kspin runs pinned to core 0; with --mqlib, the first
heuristic runs at the same time on core 1 (taskset), and each further heuristic afterwards on
core 1 alone, each with the same limit and seed (`PATH -fQ FILE -h H -r SECONDS -s SEED`, on
the problem written in MQLib's format: "n m", then 1-based "i j q" with q_ij = w_ij / 2). With
--out every finished instance is appended to FILE as a JSON line, and running the same command
again skips the instances already there.
"""
import argparse
import csv
import json
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from binary_identity import binary_identity  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SIZES = ["bqp50", "bqp100", "bqp250", "bqp500", "bqp1000"]
PALUBECKIS = ([f"p3000.{k}" for k in range(1, 6)] + [f"p4000.{k}" for k in range(1, 6)] +
              [f"p5000.{k}" for k in range(1, 6)] + [f"p6000.{k}" for k in range(1, 4)] +
              [f"p7000.{k}" for k in range(1, 4)])


def read_best_known(data):
    """{instance: best known value} from the best-known lines of DIR/PROVENANCE.txt."""
    best = {}
    with open(os.path.join(data, "PROVENANCE.txt")) as f:
        for line in f:
            fields = line.split()
            if fields and fields[0] in SIZES and len(fields) >= 11 and all(re.fullmatch(r"-?\d+", v) for v in fields[1:11]):
                for k, value in enumerate(fields[1:11]):
                    best[f"{fields[0]}_{k + 1}"] = int(value)
    return best


def write_mqlib(qubo_path, out_path):
    """qbsolv's .qubo (the coefficients a_i, w_ij) as MQLib's x'Qx file (q_ii = a_i, q_ij = w_ij / 2)."""
    entries, n = [], None
    with open(qubo_path) as f:
        for line in f:
            fields = line.split()
            if not fields or fields[0] == "c":
                continue
            if fields[0] == "p":
                n = int(fields[3])
                continue
            i, j, w = int(fields[0]), int(fields[1]), float(fields[2])
            entries.append((i + 1, j + 1, w if i == j else w / 2))
    with open(out_path, "w") as f:
        f.write(f"{n} {len(entries)}\n")
        for i, j, q in entries:
            f.write(f"{i} {j} {q:.17g}\n")


def parse_mqlib(text, heuristic):
    """(best objective, time to it in s) from MQLib's result line
    `limit,heuristic,"file",best,elapsed_s,[value:time;...]`."""
    for line in reversed(text.strip().splitlines()):
        fields = next(csv.reader([line]))
        if len(fields) >= 6 and fields[1] == heuristic:
            history = [entry.split(":") for entry in fields[5].strip("[]").split(";") if ":" in entry]
            return float(fields[3]), float(history[-1][1]) if history else float("nan")
    raise RuntimeError("no result line in MQLib's output:\n" + text)


def mqlib_command(args, heuristic, path, core):
    return ["taskset", "-c", str(core), args.mqlib, "-fQ", path, "-h", heuristic, "-r", str(args.time), "-s", str(args.seed)]


def value(v):
    """An objective as the table prints it: integers in full, others to 6 digits."""
    return str(int(v)) if float(v).is_integer() else f"{v:g}"


def problem_arguments(args, name, path):
    """kspin-maxcut's arguments for the instance: a bqp file maximized, or a generated p-instance."""
    return ["--palubeckis", name] if args.set == "palubeckis" else [path, "--sense", "max"]


def write_palubeckis(args, name, out_path):
    """The generated instance in MQLib's format (kspin-maxcut --write-problem, after a one-move solve);
    returns its best known value."""
    done = subprocess.run([args.binary, "--palubeckis", name, "--write-problem", out_path, "--move-limit", "1",
                           "--time-limit", "1000", "--json", "--quiet"], capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"kspin-maxcut could not write {name}: {done.stderr}")
    return json.loads(done.stdout.strip().splitlines()[-1])["best_known"]


def run_instance(args, name, path, mqlib_path):
    kspin = subprocess.Popen(["taskset", "-c", "0", args.binary] + problem_arguments(args, name, path) +
                             ["--time-limit", str(args.time), "--seed", str(args.seed), "--json", "--quiet"],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    side = None
    if args.mqlib:
        side = subprocess.Popen(mqlib_command(args, args.heuristics[0], mqlib_path, 1), stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)
    out, err = kspin.communicate()
    if kspin.returncode != 0:
        raise RuntimeError(f"kspin-maxcut failed on {name}: {err}")
    result = json.loads(out.strip().splitlines()[-1])
    row = {"instance": name, "n": result["n"], "couplings": result["couplings"], "seconds": args.time, "seed": args.seed,
           "binary": binary_identity(args.binary),
           "kspin": result["objective"], "kspin_time_to_best_s": result["time_to_best_s"],
           "kspin_path": result.get("path"), "kspin_start": result.get("start")}
    if "best_known" in result:
        row["best_known"] = result["best_known"]
    if side:
        out, err = side.communicate()
        if side.returncode != 0:
            raise RuntimeError(f"MQLib failed on {name}: {err}")
        row[args.heuristics[0]], row[args.heuristics[0] + "_time_to_best_s"] = parse_mqlib(out, args.heuristics[0])
    for heuristic in args.heuristics[1:] if args.mqlib else []:
        done = subprocess.run(mqlib_command(args, heuristic, mqlib_path, 1), capture_output=True, text=True)
        if done.returncode != 0:
            raise RuntimeError(f"MQLib {heuristic} failed on {name}: {done.stderr}")
        row[heuristic], row[heuristic + "_time_to_best_s"] = parse_mqlib(done.stdout, heuristic)
    return row


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--set", choices=["bqp", "palubeckis"], default="bqp")
    parser.add_argument("--data", default=os.path.join(HERE, "..", "..", "shared", "data", "qubo"))
    parser.add_argument("--binary", default=os.path.join(HERE, "..", "build", "examples", "kspin-maxcut"))
    parser.add_argument("--time", type=float, default=10)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--mqlib", default="", help="MQLib's binary, run side by side")
    parser.add_argument("--heuristics", default="PALUBECKIS2004bMST2,GLOVER2010")
    parser.add_argument("--instances", default="", help="comma-separated names (default: all 50)")
    parser.add_argument("--out", default="", help="append each finished instance here; skip those already in it")
    args = parser.parse_args()
    args.heuristics = [h for h in args.heuristics.split(",") if h]
    if args.mqlib and not os.access(args.mqlib, os.X_OK):
        sys.exit(f"qubo_bqp.py: {args.mqlib} is not an executable")
    best = read_best_known(args.data) if args.set == "bqp" else {}
    if args.instances:
        names = args.instances.split(",")
    else:
        names = PALUBECKIS if args.set == "palubeckis" else [f"{s}_{k}" for s in SIZES for k in range(1, 11)]
    missing = [name for name in names if name not in (PALUBECKIS if args.set == "palubeckis" else best)]
    if missing:
        sys.exit("qubo_bqp.py: no best known value in PROVENANCE.txt for " + ", ".join(missing))
    done = {}
    if args.out and os.path.exists(args.out):
        with open(args.out) as f:
            for line in f:
                row = json.loads(line)
                if (row["seconds"] == args.time and row["seed"] == args.seed and all(h in row for h in (args.heuristics if args.mqlib else []))
                        and row.get("binary") == binary_identity(args.binary)):  # the same build only
                    done[row["instance"]] = row
                    if "best_known" in row:
                        best[row["instance"]] = row["best_known"]
    rows = []
    with tempfile.TemporaryDirectory() as scratch:
        for name in names:
            if name in done:
                rows.append(done[name])
                continue
            path = os.path.join(args.data, name + ".qubo")
            mqlib_path = os.path.join(scratch, name + ".txt")
            if args.mqlib and args.set == "palubeckis":
                write_palubeckis(args, name, mqlib_path)
            elif args.mqlib:
                write_mqlib(path, mqlib_path)
            row = run_instance(args, name, path, mqlib_path)
            if "best_known" in row:
                best[name] = row["best_known"]
            if os.path.exists(mqlib_path):
                os.remove(mqlib_path)
            print(f"{name}: kspin {value(row['kspin'])} (best known {best[name]})", file=sys.stderr, flush=True)
            if args.out:
                with open(args.out, "a") as f:
                    f.write(json.dumps(row) + "\n")
            rows.append(row)
    heuristics = args.heuristics if args.mqlib else []
    header = "| instance | n | best known | kspin | kspin time to best (s) |" + "".join(f" {h} | {h} time to best (s) |" for h in heuristics)
    print(header)
    print("|" + "---|" * (header.count("|") - 1))
    for row in rows:
        cells = f"| {row['instance']} | {row['n']} | {best[row['instance']]} | {value(row['kspin'])} | {row['kspin_time_to_best_s']:.3f} |"
        for h in heuristics:
            cells += f" {value(row[h])} | {row[h + '_time_to_best_s']:.3f} |"
        print(cells)
    gaps = [(best[r["instance"]] - r["kspin"]) / best[r["instance"]] for r in rows]
    print(f"\nkspin's largest gap to the best known value: {100 * max(gaps):.4f}% "
          f"({sum(1 for g in gaps if g <= 1e-4)} of {len(rows)} instances within 0.01%).")
    reached = [r for r in rows if r["kspin"] >= best[r["instance"]]]
    print(f"\nkspin reaches the best known value on {len(reached)} of {len(rows)} instances"
          f" (slowest time to best {max(r['kspin_time_to_best_s'] for r in reached) if reached else float('nan'):.3f} s).")
    for h in heuristics:
        above = sum(1 for r in rows if r["kspin"] > r[h])
        equal = sum(1 for r in rows if r["kspin"] == r[h])
        below = [r["instance"] for r in rows if r["kspin"] < r[h]]
        print(f"Against {h}: above on {above}, equal on {equal}, below on {len(below)}" + (f" ({', '.join(below)})" if below else "") + ".")


if __name__ == "__main__":
    main()
