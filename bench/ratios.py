#!/usr/bin/env python3
"""Turns kspin_bench's JSON output into the markdown tables of bench/README.md.

usage: build/bench/kspin_bench --benchmark_repetitions=5 --benchmark_out=bench.json --benchmark_out_format=json
       python3 bench/ratios.py bench.json
Every ratio is formed from numbers of the same run; with repetitions, from their medians.
"""
import json
import sys


def main(path):
    with open(path) as f:
        run = json.load(f)
    benchmarks = run["benchmarks"]
    medians = [b for b in benchmarks if b.get("run_type") == "aggregate" and b.get("aggregate_name") == "median"]
    if medians:  # --benchmark_repetitions: use the median of the repetitions
        times = {b["run_name"]: b["real_time"] for b in medians}
        unit = {b["run_name"]: b["time_unit"] for b in medians}
    else:
        times = {b["name"]: b["real_time"] for b in benchmarks if b.get("run_type", "iteration") == "iteration"}
        unit = {b["name"]: b["time_unit"] for b in benchmarks}
    context = run["context"]
    repetitions = "medians of repetitions" if medians else "single measurements"
    print(f"Run: {context.get('date', '?')}, {context.get('num_cpus', '?')} CPUs at "
          f"{context.get('mhz_per_cpu', '?')} MHz, {repetitions}.\n")

    print("| N | K | replica_energy_gradient | replica_chain_energy_gradient | spmv_reference (2K SpMV) "
          "| energy+gradient / spmv | chain only / spmv |")
    print("|---:|---:|---:|---:|---:|---:|---:|")
    for n in (10000, 100000, 1000000):
        for k in (2, 8, 16):
            full = times.get(f"replica_energy_gradient/{n}/{k}")
            chain = times.get(f"replica_chain_energy_gradient/{n}/{k}")
            spmv = times.get(f"spmv_reference/{n}/{k}")
            if None in (full, chain, spmv):
                continue
            u = unit[f"spmv_reference/{n}/{k}"]
            print(f"| {n} | {k} | {full:.0f} {u} | {chain:.0f} {u} | {spmv:.0f} {u} | {full / spmv:.2f} | {chain / spmv:.2f} |")

    print()
    print("| K | fast | literal | literal / fast | goal 0.8 (K+1)/2 | fast, stored scores | literal, stored scores "
          "| literal / fast, stored |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|")
    for k in (4, 8, 16, 32):
        names = [f"segment_estimator_{v}/{k}" for v in ("fast", "literal", "fast_stored", "literal_stored")]
        if any(name not in times for name in names):
            continue
        fast, literal, fast_stored, literal_stored = (times[name] for name in names)
        u = unit[names[0]]
        print(f"| {k} | {fast:.0f} {u} | {literal:.0f} {u} | {literal / fast:.2f} | {0.8 * (k + 1) / 2:.2f} | "
              f"{fast_stored:.0f} {u} | {literal_stored:.0f} {u} | {literal_stored / fast_stored:.2f} |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
