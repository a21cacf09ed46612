#!/usr/bin/env python3
"""The dense search path against the sparse one (kspin/maxcut/dense_integer.hpp, dense_cut.hpp,
cut.hpp): time per tabu move and peak memory of kspin-maxcut on Palubeckis-generator QUBOs of one
size at several densities.

    python3 bench/maxcut_dense_path.py [--binary PATH] [--n 3000] [--densities 10,25,50,75,100]
                                       [--moves 2000000] [--seed 777]

Each cell runs `kspin-maxcut --palubeckis N:D:SEED --start random --path P` twice, with --moves and
with a tenth of them (deterministic budgets), on one thread; the time per move is the difference
of the two solve times over the difference of the moves, so the setup and the starts cancel. The
paths: sparse (adjacency lists), dense float (`--no-dense-integer`: the float matrix and double
gains) and dense integer (the default on integer weights: an int8 matrix here, int32 fields, the
AVX2 kernels where the CPU has them). The three make the same objective after the same moves
(the integer and float dense paths the same moves; the sparse one breaks ties its own way, so
its objective may differ). All three search with the dense path's tabu tenures (`--tenure 0.08`,
which sets both paths), so that they make the same search. The peak memory (GNU time's maximum resident set) is that of the
longer run: the problem, its reduction and the search's structure together. Run it with nothing
else on the machine.
"""
import argparse
import json
import os
import subprocess
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def solve(binary, spec, path, moves, seed):
    """One run; path is sparse, dense-float or dense-integer."""
    flags = ["--path", "sparse"] if path == "sparse" else ["--path", "dense"]
    if path == "dense-float":
        flags.append("--no-dense-integer")
    with tempfile.NamedTemporaryFile("r", suffix=".time") as timing:
        done = subprocess.run(["/usr/bin/time", "-f", "%M", "-o", timing.name, binary, "--palubeckis", spec,
                               "--start", "random", *flags, "--tenure", "0.08", "--move-limit", str(moves), "--time-limit", "1e6",
                               "--seed", str(seed), "--json", "--quiet"], capture_output=True, text=True)
        if done.returncode != 0:
            raise RuntimeError(f"kspin-maxcut failed on {spec}: {done.stderr}")
        peak_kb = int(timing.read().split()[-1])
    result = json.loads(done.stdout.strip().splitlines()[-1])
    assert result["moves"] == moves and result["path"] == flags[1], result
    assert result["dense_integer"] == (path == "dense-integer"), result
    return result, peak_kb


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--binary", default=os.path.join(HERE, "..", "build", "examples", "kspin-maxcut"))
    parser.add_argument("--n", type=int, default=3000)
    parser.add_argument("--densities", default="10,25,50,75,100")
    parser.add_argument("--moves", type=int, default=2000000)
    parser.add_argument("--seed", type=int, default=777)
    args = parser.parse_args()
    paths = ("sparse", "dense-float", "dense-integer")
    print("| density | couplings | sparse us/move | dense float us/move | dense integer us/move | float/integer | "
          "sparse/integer | sparse peak MB | dense float peak MB | dense integer peak MB | same objective |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for density in [int(d) for d in args.densities.split(",")]:
        spec = f"{args.n}:{density}:{args.seed}"
        cells = {}
        for path in paths:
            long_run, peak_kb = solve(args.binary, spec, path, args.moves, args.seed)
            short_run, _ = solve(args.binary, spec, path, args.moves // 10, args.seed)
            per_move_us = 1e6 * (long_run["time_s"] - short_run["time_s"]) / (args.moves - args.moves // 10)
            cells[path] = (per_move_us, peak_kb / 1024, long_run)
        sparse, floats, integers = (cells[p] for p in paths)
        same = len({cells[p][2]["objective"] for p in paths}) == 1
        print(f"| {density}% | {sparse[2]['couplings']} | {sparse[0]:.2f} | {floats[0]:.2f} | {integers[0]:.2f} | "
              f"{floats[0] / integers[0]:.2f} | {sparse[0] / integers[0]:.2f} | {sparse[1]:.0f} | {floats[1]:.0f} | "
              f"{integers[1]:.0f} | {'yes' if same else 'no'} |", flush=True)


if __name__ == "__main__":
    main()
