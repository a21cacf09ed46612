#!/usr/bin/env python3
"""Sliced Sycamore plans, kspin against cotengra side by side (issue 23, bench/README.md).

    PYTHONPATH=/work/peers/cotengra:/work/peers/autoray /usr/bin/python3 bench/tnco_sliced.py \\
        --binary build-o3/examples/kspin-tnco --out runs/tnco-sliced [--kspin-seconds 60] \\
        [--cotengra-seconds 300] [--seeds 1,2] [--table-only]

Two queues run at the same time, each pinned to its own core (taskset), nothing else on the
machine: core 0 runs kspin-tnco (--threads 1, --time-limit kspin-seconds, one run per cell and
seed), core 1 runs bench/tnco_sliced_cotengra.py (cotengra's hyper-optimizer with slicing, one
process, cotengra-seconds). Each finished run is one JSON file in --out, named by its cell, seed
and seconds (and kspin's by its binary's SHA-256), so a second call with the same settings and
build resumes where the first stopped, and one with others runs again; --table-only prints the
markdown table of what is there for these settings. (Directories written before 2026-12-25 name
their files by cell and seed only.)

The cells: cotengra's m20 JSON at widths 27, 29, 30 and 32; RLSolver's m20 list at 27, 30 and
32 (kspin only: the list is the same network as the JSON, numbered otherwise); the m12-m18 lists
at width 27. cotengra runs on the JSON cells at 27, 30 and 32 and on the m12-m18 cells in its
'both' mode (slicing_opts and slicing_reconf_opts, target_size = 2**W), and once in its 'reconf'
mode on the JSON at width 30. Reported: log10 of the total F over all slices, the width (log2
elements of one slice's largest intermediate), the number of slices, log10 F per slice, the
overhead against the same tree unsliced and against kspin's unsliced 60 s figure (bench/README's
Sycamore table: m12 13.010, m14 13.699, m16 16.337, m18 17.071, m20 list 18.019, m20 JSON 18.017).
"""
import argparse
import json
import math
import os
import subprocess
import sys
import threading

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from binary_identity import binary_identity  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "..", "shared", "data", "sycamore")
JSON = "sycamore_n53_m20_s0_e0_pABCDCDAB.json"
UNSLICED = {"m12": 13.010, "m14": 13.699, "m16": 16.337, "m18": 17.071, "m20 list": 18.019, "m20 JSON": 18.017}


def cells():
    out = [("m20 JSON", JSON, w, True) for w in (27, 29, 30, 32)]
    out += [("m20 list", "rlsolver/n53_m20.txt", w, False) for w in (27, 30, 32)]
    out += [("m%d" % m, "rlsolver/n53_m%d.txt" % m, 27, True) for m in (12, 14, 16, 18)]
    return [(name, f, w, cot and w != 29) for name, f, w, cot in out]


def run_queue(jobs):
    for path, command in jobs:
        if os.path.exists(path):
            continue
        result = subprocess.run(command, capture_output=True, text=True)
        lines = [l for l in result.stdout.splitlines() if l.startswith("{")]
        if result.returncode != 0 or not lines:
            sys.stderr.write("failed (%d): %s\n%s\n" % (result.returncode, " ".join(command), result.stderr[-2000:]))
            continue
        with open(path + ".tmp", "w") as f:
            f.write(lines[-1] + "\n")
        os.replace(path + ".tmp", path)


def key(name, width):
    return name.replace(" ", "-") + "-w%d" % width


# A result's file names its settings and, for kspin, the binary (its SHA-256): a rerun with other
# seconds or another build runs again instead of tabling an older result under the new header.
def kspin_file(args, name, width, seed):
    return os.path.join(args.out, "kspin-%s-s%d-%gs-%s.json" % (key(name, width), seed, args.kspin_seconds,
                                                                 binary_identity(args.binary)))


def cotengra_file(args, name, width, mode):
    return os.path.join(args.out, "cotengra-%s-%s-%gs.json" % (key(name, width), mode, args.cotengra_seconds))


def read(path):
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.loads(f.read())


def table(args, seeds):
    rows = ["| network | width | kspin %g s, seed | log10 F total | slices | log10 F per slice | overhead vs kspin unsliced | "
            "cotengra %g s (mode, trials) | log10 F total | slices | overhead vs kspin unsliced |" % (args.kspin_seconds, args.cotengra_seconds),
            "|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, _, width, cot in cells() + [("m20 JSON", JSON, 30, "reconf")]:
        base = UNSLICED[name]
        modes = ["both"] if cot is True else (["reconf"] if cot == "reconf" else [])
        kspin = [] if cot == "reconf" else [(s, read(kspin_file(args, name, width, s))) for s in seeds]
        cotengra = [(m, read(cotengra_file(args, name, width, m))) for m in modes]
        for k in range(max(len(kspin), len(cotengra))):
            cells_k = ["", "", "", "", ""]
            if k < len(kspin) and kspin[k][1]:
                s, d = kspin[k]
                cells_k = [str(s), "%.3f" % d["log10_flops"], "2^%g" % round(math.log2(d["slices"]), 2) if isinstance(d["slices"], (int, float)) else str(d["slices"]),
                           "%.3f" % d["log10_flops_per_slice"], "%.2f" % 10 ** (d["log10_flops"] - base)]
            cells_c = ["", "", "", ""]
            if k < len(cotengra) and cotengra[k][1]:
                m, d = cotengra[k]
                total = d.get("log10_total_flops")
                cells_c = ["%s, %s" % (m, d.get("trials")), "%.3f" % total if total is not None else "none",
                           "2^%g" % round(d["log2_nslices"], 2) if d.get("log2_nslices") is not None else "none",
                           "%.3g" % 10 ** (total - base) if total is not None else ""]
            rows.append("| %s | %d | %s | %s |" % (name, width, " | ".join(cells_k), " | ".join(cells_c)))
    print("\n".join(rows))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--binary", default="build-o3/examples/kspin-tnco")
    p.add_argument("--out", default="runs/tnco-sliced")
    p.add_argument("--kspin-seconds", type=float, default=60)
    p.add_argument("--cotengra-seconds", type=float, default=300)
    p.add_argument("--seeds", default="1,2")
    p.add_argument("--table-only", action="store_true")
    args = p.parse_args()
    seeds = [int(s) for s in args.seeds.split(",")]
    os.makedirs(args.out, exist_ok=True)
    if not args.table_only:
        kspin_jobs, cotengra_jobs = [], []
        for seed in seeds:
            for name, f, width, _ in cells():
                kspin_jobs.append((kspin_file(args, name, width, seed),
                                   ["taskset", "-c", "0", args.binary, os.path.join(DATA, f), "--time-limit", str(args.kspin_seconds),
                                    "--threads", "1", "--seed", str(seed), "--max-width", str(width), "--json", "--quiet"]))
        script = os.path.join(HERE, "tnco_sliced_cotengra.py")
        for name, f, width, cot in cells() + [("m20 JSON", JSON, 30, "reconf")]:
            if not cot:
                continue
            mode = "reconf" if cot == "reconf" else "both"
            out = cotengra_file(args, name, width, mode)
            cotengra_jobs.append((out, ["taskset", "-c", "1", sys.executable, script, os.path.join(DATA, f), "--max-width", str(width),
                                        "--time", str(args.cotengra_seconds), "--seed", "1", "--mode", mode]))
        env_ok = "PYTHONHASHSEED" in os.environ
        if not env_ok:
            sys.stderr.write("note: PYTHONHASHSEED is not set; cotengra's runs are repeatable only with it\n")
        threads = [threading.Thread(target=run_queue, args=(jobs,)) for jobs in (kspin_jobs, cotengra_jobs)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
    table(args, seeds)


if __name__ == "__main__":
    main()
