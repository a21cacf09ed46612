#!/usr/bin/env python3
"""The Python module's benchmarks (issue 24); prints markdown tables.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py [--tables overhead,contract,hterm,einsum]
        [--data DIR] [--binary build/examples/kspin-tnco] [--trials 16] [--time-limit 1] [--repeats 3]
        [--seed 1]

  overhead  kspin.tnco.plan on cotengra's m20 JSON (DIR/sycamore_n53_m20_s0_e0_pABCDCDAB.json,
            DIR defaults to ../shared/data/sycamore) against kspin-tnco on the same file: the same
            seed and --trials partition trials on one thread, trials per second of each (the
            module's time is the whole call, the conversion of opt_einsum's arguments included;
            the program's its reported time_s, the search alone). The goal: within 5%.
  contract  kspin.tnco.contract's executor call against kspin-tnco --contract on one sliced plan of
            a closed L x L lattice of bond 4 (L = --lattice, 7 by default) within 2^24 elements
            (--trials partition trials, seed --seed): the plan written as a cotengra network and
            plan file, the program's contract_seconds (the executor alone) against the module's
            call on numpy arrays (complex64, one thread). The goal: within 5%.
  hterm     kspin.rl.hterm_weights on 2048 segments of K = 16 against numpy: the literal Eq. 5
            vectorized (the nested sum over k >= j as an (N', K) x (K, K) product with the
            triangle, O(N' K^2)) and numpy's reward-to-go (a reversed cumulative sum, O(N' K)).
  einsum    kspin.tnco.einsum_path next to numpy's einsum_path(optimize='greedy') and 'optimal'
            on random networks of 10..60 tensors made here (random_network: with hyperedges,
            to fit numpy's 52 index letters): each path's cost as numpy counts it
            (log10 of its "Optimized FLOP count") and the time of one call. numpy's 'optimal' is
            run up to 10 tensors (it enumerates every order: 41 s at 12). kspin: greedy,
            random-greedy for --trials trials, and 'auto' for --time-limit seconds.
"""
import argparse
import json
import math
import os
import re
import string
import subprocess
import sys
import time

import numpy as np

import kspin.rl
import kspin.tnco

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
JSON_M20 = "sycamore_n53_m20_s0_e0_pABCDCDAB.json"


def best_of(repeats, call):
    """(the least wall time of `repeats` calls, the last result)."""
    times, result = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        result = call()
        times.append(time.perf_counter() - start)
    return min(times), result


# ---------------------------------------------------------------- overhead
def overhead_table(args):
    path = os.path.join(args.data, JSON_M20)
    with open(path) as file:
        network = json.load(file)
    print(f"### Binding overhead: m20 JSON, {args.trials} partition trials, seed {args.seed}, one thread\n")
    print("| run | trials | time s | trials / s | log10 F |")
    print("|---|---|---|---|---|")
    rates = {}
    for run in range(args.repeats):
        out = subprocess.run([args.binary, path, "--method", "partition", "--trial-limit", str(args.trials), "--seed",
                              str(args.seed), "--time-limit", "1e6", "--json", "--quiet"],
                             check=True, capture_output=True, text=True).stdout
        cli = json.loads(out.strip().splitlines()[-1])
        start = time.perf_counter()
        found = kspin.tnco.plan(network["inputs"], network["output"], network["size_dict"], method="partition",
                                trials=args.trials, seed=args.seed, time_limit=1e6)
        elapsed = time.perf_counter() - start
        for name, trials, seconds, cost in (("kspin-tnco", cli["trials"], cli["time_s"], cli["log10_flops"]),
                                            ("kspin.tnco.plan", found.trials, elapsed, found.log10_flops)):
            rates.setdefault(name, []).append(trials / seconds)
            print(f"| {name} ({run + 1}) | {trials} | {seconds:.3f} | {trials / seconds:.2f} | {cost:.3f} |")
    cli_rate, module_rate = max(rates["kspin-tnco"]), max(rates["kspin.tnco.plan"])
    print(f"\nBest of {args.repeats}: kspin-tnco {cli_rate:.2f} trials/s, kspin.tnco.plan {module_rate:.2f} trials/s "
          f"({100 * (module_rate / cli_rate - 1):+.1f}%)\n")


# ---------------------------------------------------------------- contract
def lattice(size, bond):
    """opt_einsum's (inputs, output, size_dict) of a closed size x size lattice, one letter-like
    label per bond (numpy's einsum syntax needs single characters: code points from U+0100)."""
    sites = [(r, c) for r in range(size) for c in range(size)]
    labels = {}
    inputs = [[] for _ in sites]
    for k, (r, c) in enumerate(sites):
        for other in ((r + 1, c), (r, c + 1)):
            if other in sites:
                label = chr(0x100 + len(labels))
                labels[label] = bond
                inputs[k].append(label)
                inputs[sites.index(other)].append(label)
    return ["".join(term) for term in inputs], "", labels


def contract_table(args):
    import tempfile
    inputs, output, sizes = lattice(args.lattice, 4)
    found = kspin.tnco.plan(inputs, output, sizes, method="partition", trials=args.trials, seed=args.seed,
                            time_limit=1e6, max_width=24)
    rng = np.random.default_rng(args.seed)
    arrays = [(rng.standard_normal([4] * len(term)) + 1j * rng.standard_normal([4] * len(term))).astype(np.complex64)
              for term in inputs]
    with tempfile.TemporaryDirectory() as folder:
        network_file, plan_file = os.path.join(folder, "lattice.json"), os.path.join(folder, "lattice.plan")
        with open(network_file, "w") as file:
            json.dump({"inputs": [list(term) for term in inputs], "output": [], "size_dict": sizes}, file)
        with open(plan_file, "w") as file:
            json.dump({"path": [list(step) for step in found.ssa_path], "sliced_indices": found.sliced_indices}, file)
        print(f"### Binding overhead of contract: {args.lattice} x {args.lattice} lattice of bond 4, plan of width "
              f"{found.width:.1f}, {found.slices} slices, log10 F {found.log10_flops:.3f}, complex64, one thread\n")
        print("| run | executor s (kspin-tnco: contract_seconds; module: the whole call) |")
        print("|---|---|")
        times = {}
        for run in range(args.repeats):
            out = subprocess.run([args.binary, network_file, "--evaluate", plan_file, "--path-format", "ssa", "--contract",
                                  "--json", "--quiet"], check=True, capture_output=True, text=True).stdout
            cli = json.loads(out.strip().splitlines()[-1])
            start = time.perf_counter()
            kspin.tnco._kspin.contract(found.network, found.ssa_path, list(found.sliced_ids), arrays, "complex64", 1)
            elapsed = time.perf_counter() - start
            for name, seconds in (("kspin-tnco", cli["contract_seconds"]), ("kspin.tnco contract", elapsed)):
                times.setdefault(name, []).append(seconds)
                print(f"| {name} ({run + 1}) | {seconds:.3f} |")
    program, module = min(times["kspin-tnco"]), min(times["kspin.tnco contract"])
    print(f"\nBest of {args.repeats}: kspin-tnco {program:.3f} s, the module {module:.3f} s "
          f"({100 * (module / program - 1):+.1f}%)\n")


# ---------------------------------------------------------------- hterm
def literal_eq5_weights(rewards, gamma):
    """Eq. 5's per-step coefficients as written: c_ij = -(1/N') sum_{k>=j} gamma^k R_ik, the sum
    over the triangle k >= j of every segment at once."""
    segments, steps = rewards.shape
    discounted = rewards * gamma ** np.arange(steps)
    triangle = np.triu(np.ones((steps, steps)))  # [j, k] = 1 where k >= j
    return -(discounted @ triangle.T) / segments


def reward_to_go_weights(rewards, gamma):
    """The same by a reversed cumulative sum (the estimator's own form, in numpy)."""
    discounted = rewards * gamma ** np.arange(rewards.shape[1])
    return -np.cumsum(discounted[:, ::-1], axis=1)[:, ::-1] / rewards.shape[0]


def hterm_table(args):
    rewards = np.random.default_rng(args.seed).standard_normal((2048, 16))
    expected = kspin.rl.hterm_weights(rewards, 0.99)
    repeats = 200 * args.repeats
    rows = [("kspin.rl.hterm_weights", lambda: kspin.rl.hterm_weights(rewards, 0.99)),
            ("numpy, literal Eq. 5 (triangle product)", lambda: literal_eq5_weights(rewards, 0.99)),
            ("numpy, reward-to-go (cumsum)", lambda: reward_to_go_weights(rewards, 0.99))]
    print(f"### hterm_weights: N' = 2048 segments of K = 16, best of {repeats} calls\n")
    print("| implementation | us per call | / kspin |")
    print("|---|---|---|")
    times = {}
    for name, call in rows:
        seconds, result = best_of(repeats, call)
        np.testing.assert_allclose(result, expected, rtol=1e-10, atol=1e-14)
        times[name] = seconds
        print(f"| {name} | {1e6 * seconds:.1f} | {seconds / times[rows[0][0]]:.2f} |")
    print()


# ---------------------------------------------------------------- einsum
def random_network(rng, tensors):
    """A connected random network within numpy's 52 index letters: a random hypertree (each new
    index joins one tensor already placed to 1..3 new ones), then indices on 2..3 random tensors
    up to 48 indices, and two open indices; dimensions 2..3. Indices on three or more tensors
    (hyperedges) are what lets 60 tensors share 50 letters."""
    letters = iter(string.ascii_letters)
    terms = [[] for _ in range(tensors)]
    order = list(rng.permutation(tensors))
    placed = [order.pop()]
    while order:
        joined = [order.pop() for _ in range(min(len(order), int(rng.integers(1, 4))))]
        symbol = next(letters)
        for t in [placed[int(rng.integers(len(placed)))]] + joined:
            terms[t].append(symbol)
        placed += joined
    while sum(map(len, terms)) < 3 * tensors and len(set().union(*map(set, terms))) < 48:
        symbol = next(letters)
        for t in rng.choice(tensors, size=int(rng.integers(2, 4)), replace=False):
            terms[t].append(symbol)
    output = [next(letters) for _ in range(2)]
    for symbol in output:
        terms[int(rng.integers(tensors))].append(symbol)
    sizes = {s: int(rng.integers(2, 4)) for term in terms for s in term}
    equation = ",".join("".join(term) for term in terms) + "->" + "".join(output)
    return equation, [tuple(sizes[s] for s in term) for term in terms]


def numpy_cost(equation, arrays, path):
    """log10 of numpy's printed "Optimized FLOP count" for `path`."""
    _, report = np.einsum_path(equation, *arrays, optimize=path)
    return math.log10(float(re.search(r"Optimized FLOP count:\s*([0-9.e+]+)", report).group(1)))


def einsum_table(args):
    rng = np.random.default_rng(args.seed)
    print(f"### einsum_path next to numpy's: log10 of numpy's FLOP count / ms per call (best of {args.repeats})\n")
    print("numpy's 'greedy' and 'optimal' bound every intermediate by the largest input unless told otherwise "
          "(past it, greedy contracts all that is left in one loop); 'greedy, no bound' is "
          "optimize=('greedy', 2**62). kspin's 'auto' is its exact optimum up to 14 tensors and the partition "
          f"search beyond, for time_limit={args.time_limit} s; random-greedy runs {args.trials} trials.\n")
    print("| tensors | indices | numpy greedy | numpy greedy, no bound | numpy optimal | kspin greedy | "
          "kspin random-greedy | kspin auto |")
    print("|---|---|---|---|---|---|---|---|")
    for tensors in (10, 12, 20, 30, 40, 50, 60):
        equation, shapes = random_network(rng, tensors)
        arrays = [np.empty(shape) for shape in shapes]  # einsum_path reads the shapes only
        optimizers = [
            lambda: np.einsum_path(equation, *arrays, optimize="greedy")[0],
            lambda: np.einsum_path(equation, *arrays, optimize=("greedy", 2**62))[0],
            (lambda: np.einsum_path(equation, *arrays, optimize="optimal")[0]) if tensors <= 10 else None,
            lambda: kspin.tnco.einsum_path(equation, *shapes, method="greedy"),
            lambda: kspin.tnco.einsum_path(equation, *shapes, method="random-greedy", trials=args.trials,
                                           seed=args.seed),
            lambda: kspin.tnco.einsum_path(equation, *shapes, time_limit=args.time_limit, seed=args.seed)]
        cells = []
        for optimizer in optimizers:
            if optimizer is None:
                cells.append("-")
                continue
            seconds, path = best_of(args.repeats, optimizer)
            cells.append(f"{numpy_cost(equation, arrays, path):.3f} / {1e3 * seconds:.2f}")
        indices = len(set(equation) - set(",->"))
        print(f"| {tensors} | {indices} | " + " | ".join(cells) + " |")
    print()


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tables", default="overhead,contract,hterm,einsum")
    parser.add_argument("--lattice", type=int, default=7)
    parser.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data", "sycamore"))
    parser.add_argument("--binary", default=os.path.join(ROOT, "build", "examples", "kspin-tnco"))
    parser.add_argument("--trials", type=int, default=16)
    parser.add_argument("--time-limit", type=float, default=1.0)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    tables = {"overhead": overhead_table, "contract": contract_table, "hterm": hterm_table, "einsum": einsum_table}
    for name in args.tables.split(","):
        if name not in tables:
            sys.exit(f"python_bench.py: unknown table '{name}' (overhead, contract, hterm, einsum)")
        tables[name](args)


if __name__ == "__main__":
    main()
