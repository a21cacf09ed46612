#!/usr/bin/env python3
"""cotengra's hyper-optimizer WITH SLICING on one tensor network, one JSON line out: the peer
measurement next to kspin's sliced contraction planner (kspin/tnco/slicing.hpp, slice_finder.hpp).

    PYTHONPATH=/work/peers/cotengra:/work/peers/autoray /usr/bin/python3 \\
        bench/tnco_sliced_cotengra.py NETWORK --max-width 30 --time 30 [--mode both] [--seed 1] \\
        [--max-repeats N] [--methods greedy,labels] [--optlib NAME] [--parallel False] \\
        [--format auto|cotengra|rlsolver] [--bond-dimension 2] [--out FILE.json] [--plan PLAN.json]
    ... bench/tnco_sliced_cotengra.py --self-check

Written against cotengra commit 2182a79 (2026-06-22) and autoray from /work/peers, on Debian's
python3 (numpy, scipy, networkx); nothing is pip-installed.

Input (NETWORK):
  cotengra JSON  {"inputs": [...], "output": [...], "size_dict": {...}}, read as
                 kspin/tnco/cotengra_json.hpp reads it: each input a list of index names
                 (strings) or one string whose every code point is a name; output optional
                 (absent = closed); every name needs a size; a name repeated within one tensor
                 (a trace) is refused.
  RLSolver list  a Python list of lists, row i = the tensors adjacent to tensor i
                 (kspin/tnco/rlsolver.hpp): each adjacent pair {i, j} is one index of dimension
                 --bond-dimension (2), ids given in the order the pairs are first met scanning the
                 rows in order, named "i<id>" as kspin's index_label names them; tensor t carries
                 its indices in its row's order; closed (no output). Asymmetric rows, self-loops
                 and repeated neighbours are refused.
  --format auto picks by the first character ('{' cotengra, '[' RLSolver).

Modes (target_size = 2**W elements, W = --max-width):
  slicing  HyperOptimizer(slicing_opts={'target_size': 2**W})
  reconf   HyperOptimizer(slicing_reconf_opts={'target_size': 2**W})
  both     HyperOptimizer(slicing_opts=..., slicing_reconf_opts=..., same target_size) (default)
  Passing any of these makes cotengra drop its default reconf_opts={} (subtree reconfiguration of
  the unsliced tree): HyperOptimizer.__init__ only fills reconf_opts in when all four refinement
  options are "auto". NOTE on 'both' in this cotengra version: each trial is first sliced by
  SlicedTrialFn (tree.slice_ down to target_size), then SlicedReconfTrialFn calls
  tree.slice_and_reconfigure_, whose loop is `while tree.max_size() > target_size`: the tree
  already fits, so that stage does nothing, and 'both' scores the same trees as 'slicing'
  (checked on m20 at W = 30: PYTHONHASHSEED=0, --seed 1, --max-repeats 3 gave the same F and the
  same sliced indices in both modes). 'reconf' is the mode that interleaves slicing with subtree
  reconfiguration, and it is slow in pure Python: one trial took 19 s on RLSolver m12 at W = 27
  and more than 60 s on m20 at W = 30, so a short --time ends after the first trial, late.
  Runs are repeatable only with PYTHONHASHSEED fixed as well (cotengra iterates sets of names).

What cotengra falls back to here (no optuna, cmaes, nevergrad, kahypar, cotengrust, cytoolz):
  optlib   get_default_optlib() returns 'sbplx' (cotengra's own dependency-free Nelder-Mead
           Subplex over each method's hyper-parameters, an LCB bandit choosing the method), not
           random search; --optlib random (Latin-hypercube warm-up then uniform) or
           random-uniform, sses, neldermead are also dependency-free. --seed goes to the optlib
           (its `seed`) and seeds Python's `random` and numpy's global generator, which the
           path finders (greedy's size jitter, labels) and the SliceFinder draw from when given no
           seed.
  methods  get_default_hq_methods() would give ('greedy', 'labels') with a warning that kahypar
           is missing; this script passes --methods explicitly (default greedy,labels: the same
           pair, no warning). 'greedy' runs cotengra's pure-Python optimize_greedy (no
           cotengrust); 'labels' is pure Python/numpy label propagation (PartitionTreeBuilder).
           kahypar* need kahypar; betweenness/walktrap/spinglass/labelprop need igraph;
           flowcutter/quickbb need external binaries.
  parallel --parallel False (default): trials run one at a time in this process.

Cost convention (what the output reports), cotengra's ContractionTree of this version:
  tree.total_flops(dtype=None) = tree.multiplicity * sum over the pairwise contractions of
  get_flops(node), get_flops = the product of the dimensions of every index involved in the
  contraction (both children's legs, kept and summed), sliced indices excluded (remove_ind drops
  them from 'involved'); leaves count 0. No factor 2 (dtype='float' would double it, 'complex'
  quadruple it). contraction_cost() is an alias of total_flops(dtype=None). multiplicity (alias
  nslices) = product of the sliced dimensions. So total F = F per slice x slices, kspin's
  "total F" (slicing.hpp, cost.hpp: "cotengra's total_flops()"). The script recounts F per slice
  and the width independently from the tree's SSA path and sliced indices (plain Python, no
  cotengra) and reports the comparison as "recount_ok".
  contraction_width() = log2 of the largest intermediate (a pairwise contraction's result) of one
  slice; the inputs are not counted (kspin's target also asks the inputs to fit;
  "log2_largest_input" is given to compare).
  unsliced F = tree.unslice_all().total_flops(dtype=None): the same contraction tree with every
  sliced index restored; overhead = total F / unsliced F.
  Index names may be any strings for these counts; only ContractionTree.contract (not used here)
  needs one-character names (it joins legs into einsum equations).
  Time: HyperOptimizer checks max_time after each finished trial, so elapsed_s can pass --time by
  up to one trial; trials = len(opt.scores), every trial finished (inf-scored failures included;
  "failed_trials" counts them).

Output: one JSON line on stdout (and written to --out), fields listed in `result` below;
cotengra's warnings go to stderr and into "warnings". --plan writes the best tree in kspin's plan
form, so `kspin-tnco NETWORK --evaluate PLAN` recounts the same sliced contraction with kspin's
cost model.
"""
import argparse
import ast
import collections
import json
import math
import os
import random
import subprocess
import sys
import time
import warnings

COTENGRA_DIR = "/work/peers/cotengra"


# ----------------------------------------------------------------------------------------------
# Reading networks (as kspin reads them).


def _names_of(term, what):
    if isinstance(term, str):
        return list(term)  # every code point is a name
    if isinstance(term, list):
        for name in term:
            if not isinstance(name, str):
                raise ValueError(f"{what} holds {type(name).__name__} where an index name was expected")
            if not name:
                raise ValueError(f"{what} holds an empty index name")
        return list(term)
    raise ValueError(f"{what} must be a list of names or a string")


def parse_cotengra_json(text):
    root = json.loads(text)
    if not isinstance(root, dict):
        raise ValueError("expected a JSON object with inputs, output and size_dict")
    if "inputs" not in root or "size_dict" not in root:
        raise ValueError('the object needs "inputs" and "size_dict"')
    inputs = []
    seen = set()
    for t, term in enumerate(root["inputs"]):
        names = _names_of(term, f"input {t}")
        if len(set(names)) != len(names):
            raise ValueError(f"input {t} repeats an index (a trace; sum it out first)")
        inputs.append(tuple(names))
        seen.update(names)
    if not inputs:
        raise ValueError('"inputs" is empty (no tensors)')
    output = tuple(_names_of(root.get("output", []), '"output"'))
    if len(set(output)) != len(output):
        raise ValueError("the output repeats an index")
    for name in output:
        if name not in seen:
            raise ValueError(f'output index "{name}" is on no input')
    size_dict = {}
    for name, size in root["size_dict"].items():
        if name not in seen:
            raise ValueError(f'size_dict gives a size to "{name}", which no input uses')
        if not isinstance(size, int) or isinstance(size, bool) or size < 1:
            raise ValueError(f'the size of "{name}" must be an integer >= 1')
        size_dict[name] = size
    for name in seen:
        if name not in size_dict:
            raise ValueError(f'index "{name}" has no entry in size_dict')
    return inputs, output, size_dict


def parse_rlsolver(text, bond_dimension=2):
    rows = ast.literal_eval(text.strip())
    if not isinstance(rows, (list, tuple)) or not rows:
        raise ValueError("expected a non-empty list of lists")
    n = len(rows)
    rows = [list(r) for r in rows]
    for i, row in enumerate(rows):
        for j in row:
            if not isinstance(j, int) or not 0 <= j < n:
                raise ValueError(f"row {i} lists {j!r}, outside [0, {n})")
            if j == i:
                raise ValueError(f"row {i} lists itself (a self-loop)")
        if len(set(row)) != len(row):
            raise ValueError(f"row {i} lists a tensor twice")
    index_of = {}
    inputs = []
    for i, row in enumerate(rows):
        term = []
        for j in row:
            if i not in rows[j]:
                raise ValueError(f"row {i} lists tensor {j} but row {j} does not list {i}")
            key = (min(i, j), max(i, j))
            if key not in index_of:
                index_of[key] = len(index_of)
            term.append(f"i{index_of[key]}")
        inputs.append(tuple(term))
    size_dict = {f"i{k}": bond_dimension for k in range(len(index_of))}
    return inputs, (), size_dict


def read_network(path, fmt="auto", bond_dimension=2):
    with open(path, encoding="utf-8") as f:
        text = f.read()
    if fmt == "auto":
        first = text.lstrip()[:1]
        fmt = {"{": "cotengra", "[": "rlsolver"}.get(first)
        if fmt is None:
            raise ValueError(f"{path}: cannot tell the format (neither '{{' nor '[' first)")
    if fmt == "cotengra":
        return (*parse_cotengra_json(text), fmt)
    return (*parse_rlsolver(text, bond_dimension), fmt)


# ----------------------------------------------------------------------------------------------
# An independent recount of a sliced contraction (no cotengra code): F per slice, the largest
# intermediate of one slice, the number of slices.


def recount(inputs, output, size_dict, ssa_path, sliced):
    sliced = set(sliced)
    dim = {ix: (1 if ix in sliced else d) for ix, d in size_dict.items()}
    count = collections.Counter(ix for term in inputs for ix in term)
    out = set(output)
    # an index on one input and not in the output is summed inside that input (cotengra's leaf
    # preprocessing: it never enters a pairwise contraction)
    tensors = [frozenset(ix for ix in term if count[ix] > 1 or ix in out) for term in inputs]
    count = collections.Counter(ix for term in tensors for ix in term)
    flops = 0
    largest = 0
    for a, b in ssa_path:
        ta, tb = tensors[a], tensors[b]
        involved = ta | tb
        flops += math.prod(dim[ix] for ix in involved)
        for ix in ta:
            count[ix] -= 1
        for ix in tb:
            count[ix] -= 1
        kept = frozenset(ix for ix in involved if count[ix] > 0 or ix in out)
        for ix in kept:
            count[ix] += 1
        largest = max(largest, math.prod(dim[ix] for ix in kept))
        tensors.append(kept)
    nslices = math.prod(size_dict[ix] for ix in sliced)
    return flops, largest, nslices


# ----------------------------------------------------------------------------------------------


def cotengra_commit():
    try:
        return subprocess.run(["git", "-C", COTENGRA_DIR, "log", "-1", "--format=%h %cs"],
                              capture_output=True, text=True, timeout=10).stdout.strip() or None
    except (OSError, subprocess.SubprocessError):
        return None


def parse_parallel(text):
    low = str(text).lower()
    if low in ("false", "0", "no", "none"):
        return False
    if low in ("true", "yes"):
        return True
    if low == "auto":
        return "auto"
    try:
        return int(text)
    except ValueError:
        return text  # a backend name


def log10_or_none(x):
    return None if x is None or not math.isfinite(x) or x <= 0 else math.log10(x)


def describe_tree(tree, inputs, output, size_dict):
    """The measured quantities of one sliced ContractionTree."""
    sliced = list(tree.sliced_inds)
    total = tree.total_flops(dtype=None)
    nslices = tree.multiplicity
    width = tree.contraction_width()  # log2 of the largest intermediate of one slice
    unsliced_tree = tree.unslice_all()
    unsliced = unsliced_tree.total_flops(dtype=None)
    rc_flops, rc_largest, rc_slices = recount(inputs, output, size_dict, tree.get_ssa_path(), sliced)
    recount_ok = (rc_slices == nslices and rc_flops * rc_slices == total
                  and math.isclose(math.log2(max(rc_largest, 1)), width, abs_tol=1e-9))
    rc_unsliced, _, _ = recount(inputs, output, size_dict, tree.get_ssa_path(), [])
    return {
        "log10_total_flops": math.log10(total),
        "total_flops": str(total),  # exact integer, as a string
        "log10_flops_per_slice": math.log10(total // nslices),
        "log2_width": width,
        "nslices": nslices,
        "log2_nslices": math.log2(nslices),
        "sliced_inds": sliced,
        "log10_unsliced_flops": math.log10(unsliced),
        "overhead": total / unsliced,
        "log2_unsliced_width": unsliced_tree.contraction_width(),
        "recount_ok": bool(recount_ok and rc_unsliced == unsliced),
    }


def run(args):
    inputs, output, size_dict, fmt = read_network(args.network, args.format, args.bond_dimension)
    target_size = 2 ** args.max_width
    methods = [m for m in args.methods.split(",") if m]

    random.seed(args.seed)
    try:
        import numpy as np
        np.random.seed(args.seed % 2**32)
    except ImportError:
        pass

    caught = []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        import cotengra as ctg
        from cotengra.hyperoptimizers.hyper import get_default_optlib

        optlib = args.optlib or get_default_optlib()
        slicing_opts = {"target_size": target_size}
        kw = {}
        if args.mode in ("slicing", "both"):
            kw["slicing_opts"] = dict(slicing_opts)
        if args.mode in ("reconf", "both"):
            kw["slicing_reconf_opts"] = dict(slicing_opts)
        opt = ctg.HyperOptimizer(
            methods=methods,
            minimize=args.minimize,
            max_repeats=args.max_repeats,
            max_time=args.time,
            parallel=parse_parallel(args.parallel),
            optlib=optlib,
            # optuna takes its seed through its sampler (create_study has no seed argument).
            optlib_opts=({"sampler_opts": {"seed": args.seed}} if optlib == "optuna" else {"seed": args.seed}),
            progbar=False,
            **kw,
        )
        t0 = time.perf_counter()
        opt._search(inputs, output, size_dict)  # what opt.search does, less `return self.tree`
        elapsed = time.perf_counter() - t0
        if "tree" in opt.best:
            measured = describe_tree(opt.best["tree"], inputs, output, size_dict)
        else:  # every trial failed (inf score): cotengra keeps no tree
            measured = {k: None for k in (
                "log10_total_flops", "total_flops", "log10_flops_per_slice", "log2_width", "nslices",
                "log2_nslices", "sliced_inds", "log10_unsliced_flops", "overhead",
                "log2_unsliced_width", "recount_ok")}

    warn_counts = collections.Counter(f"{w.category.__name__}: {w.message}" for w in caught)
    for text, k in warn_counts.items():
        print(f"warning ({k}x): {text}", file=sys.stderr)

    largest_input = max(math.prod(size_dict[ix] for ix in term) for term in inputs)
    best_params = dict(opt.best.get("params", {}))
    result = {
        "network": os.path.abspath(args.network),
        "format": fmt,
        "tensors": len(inputs),
        "indices": len(size_dict),
        "mode": args.mode,
        "max_width": args.max_width,
        "target_size": target_size,
        "time_budget_s": args.time,
        "max_repeats": args.max_repeats,
        "seed": args.seed,
        "methods": methods,
        "optlib": optlib,
        "minimize": args.minimize,
        "parallel": args.parallel,
        "elapsed_s": elapsed,
        "trials": len(opt.scores),
        "failed_trials": sum(1 for s in opt.scores if not math.isfinite(s)),
        "trials_per_method": dict(collections.Counter(opt.method_choices)),
        "mean_trial_s_per_method": {
            m: sum(t for t, c in zip(opt.times, opt.method_choices) if c == m) / k
            for m, k in collections.Counter(opt.method_choices).items()},
        **measured,
        "meets_target": (measured["log2_width"] is not None
                         and measured["log2_width"] <= args.max_width + 1e-9),
        "log2_largest_input": math.log2(largest_input),
        "best_method": best_params.pop("method", None),
        "best_params": best_params,
        "flops_convention": "total_flops(dtype=None): multiplicity x sum over steps of the product of all "
                            "involved dims (sliced excluded), no factor 2",
        "cotengra": cotengra_commit(),
        "warnings": [f"{t} (x{k})" for t, k in warn_counts.items()],
    }
    if args.plan and "tree" in opt.best:
        # kspin's plan form (kspin-tnco --plan writes it, --evaluate recounts it): the path in
        # opt_einsum's linear form and the sliced index names
        tree = opt.best["tree"]
        plan = {"path": [list(map(int, step)) for step in tree.get_path()],
                "sliced_indices": list(tree.sliced_inds)}
        with open(args.plan, "w", encoding="utf-8") as f:
            json.dump(plan, f)
            f.write("\n")
    line = json.dumps(result)
    print(line)
    if args.out:
        with open(args.out, "w", encoding="utf-8") as f:
            f.write(line + "\n")
    return 0


# ----------------------------------------------------------------------------------------------


def self_check():
    """Hand-counted rings against cotengra's counts and the recount; then a hyper-optimizer run on
    a small lattice in every mode, its sliced tree recounted and contracted numerically."""
    import numpy as np
    import cotengra as ctg

    failures = []

    def check(what, got, want):
        ok = got == want if not isinstance(want, float) else math.isclose(got, want, rel_tol=1e-12)
        print(f"  {'ok  ' if ok else 'FAIL'} {what}: got {got}, want {want}")
        if not ok:
            failures.append(what)

    # ring A(a,b) B(b,c) C(c,d) D(d,a); path (A,B), (C,D), (AB,CD) -> ssa [(0,1),(2,3),(4,5)]
    ring = [("a", "b"), ("b", "c"), ("c", "d"), ("d", "a")]
    ssa = [(0, 1), (2, 3), (4, 5)]
    cases = [
        # dims, sliced, F per slice (hand), slices, largest intermediate of one slice (hand)
        # dims 2: AB involves {a,b,c} = 8, CD {c,d,a} = 8, final {a,c} = 4 -> 20; AB = {a,c} -> 4
        ({"a": 2, "b": 2, "c": 2, "d": 2}, [], 20, 1, 4),
        # slice a: AB {b,c} 4, CD {c,d} 4, final {c} 2 -> 10 per slice, x2 = 20
        ({"a": 2, "b": 2, "c": 2, "d": 2}, ["a"], 10, 2, 2),
        # slice a and b: AB {c} 2, CD {c,d} 4, final {c} 2 -> 8 per slice, x4 = 32
        ({"a": 2, "b": 2, "c": 2, "d": 2}, ["a", "b"], 8, 4, 2),
        # a=2 b=3 c=5 d=7: AB {a,b,c} 30, CD {c,d,a} 70, final {a,c} 10 -> 110; AB = {a,c} 10
        ({"a": 2, "b": 3, "c": 5, "d": 7}, [], 110, 1, 10),
        # slice d (7): AB 30, CD {c,a} 10, final {a,c} 10 -> 50 per slice, x7 = 350
        ({"a": 2, "b": 3, "c": 5, "d": 7}, ["d"], 50, 7, 10),
        # slice c (5): AB {a,b} 6, CD {d,a} 14, final {a} 2 -> 22 per slice, x5 = 110
        ({"a": 2, "b": 3, "c": 5, "d": 7}, ["c"], 22, 5, 2),
    ]
    print("rings (hand counts):")
    for dims, sliced, f_slice, slices, largest in cases:
        tree = ctg.ContractionTree.from_path(ring, (), dims, ssa_path=ssa)
        for ix in sliced:
            tree.remove_ind_(ix)
        tag = f"dims {list(dims.values())} sliced {sliced}"
        check(f"{tag} total_flops", tree.total_flops(dtype=None), f_slice * slices)
        check(f"{tag} contraction_cost", tree.contraction_cost(), f_slice * slices)
        check(f"{tag} multiplicity", tree.multiplicity, slices)
        check(f"{tag} width", tree.contraction_width(), math.log2(largest))
        check(f"{tag} recount", recount(ring, (), dims, tree.get_ssa_path(), sliced), (f_slice, largest, slices))
        unsliced = cases[0][2] if dims["b"] == 2 else cases[3][2]
        check(f"{tag} unsliced F", tree.unslice_all().total_flops(dtype=None), unsliced)

    # a 4 x 4 closed lattice of bond 2, an open index on a corner (so slicing an output index is
    # possible): hyper-optimize with slicing at width 3 in every mode, recount, contract.
    L = 4
    inputs, sizes = [], {}
    # one character per index: ContractionTree.contract builds einsum/tensordot equations by
    # joining the index names ("".join(legs)), so names longer than one character break the
    # numerical contraction (not the cost counts, which take any hashable names)
    bonds = {}

    def bond(p, q):
        return bonds.setdefault((min(p, q), max(p, q)), ctg.get_symbol(len(bonds)))
    for r in range(L):
        for c in range(L):
            t = []
            for dr, dc in ((0, 1), (1, 0), (0, -1), (-1, 0)):
                rr, cc = r + dr, c + dc
                if 0 <= rr < L and 0 <= cc < L:
                    t.append(bond((r, c), (rr, cc)))
            inputs.append(tuple(t))
    inputs[0] = inputs[0] + ("Z",)  # get_symbol gives a..x for the 24 bonds
    output = ("Z",)
    for term in inputs:
        for ix in term:
            sizes[ix] = 2
    rng = np.random.default_rng(0)
    arrays = [rng.normal(size=[2] * len(t)) for t in inputs]
    letter = dict(zip(sorted(sizes), "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"))
    eq = ",".join("".join(letter[ix] for ix in t) for t in inputs)
    eq += "->" + "".join(letter[ix] for ix in output)
    exact = np.einsum(eq, *arrays, optimize="greedy")
    print("4x4 lattice, hyper-optimizer at width 3:")
    for mode in ("slicing", "reconf", "both"):
        kw = {}
        if mode in ("slicing", "both"):
            kw["slicing_opts"] = {"target_size": 2**3}
        if mode in ("reconf", "both"):
            kw["slicing_reconf_opts"] = {"target_size": 2**3}
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            opt = ctg.HyperOptimizer(methods=["greedy", "labels"], max_repeats=8, parallel=False,
                                     optlib_opts={"seed": 1}, **kw)
            tree = opt.search(inputs, output, sizes)
        m = describe_tree(tree, inputs, output, sizes)
        check(f"{mode} recount_ok", m["recount_ok"], True)
        check(f"{mode} width <= 3", m["log2_width"] <= 3, True)
        check(f"{mode} total divisible by slices",
              int(m["total_flops"]), (int(m["total_flops"]) // m["nslices"]) * m["nslices"])
        got = tree.contract(arrays)
        check(f"{mode} sliced contraction = einsum", bool(np.allclose(got, exact)), True)
        print(f"    {mode}: log10 F {m['log10_total_flops']:.4f}, slices {m['nslices']}, "
              f"sliced {m['sliced_inds']}, overhead {m['overhead']:.3f}, trials {len(opt.scores)}")
    print("self-check:", "FAILED " + ", ".join(failures) if failures else "all passed")
    return 1 if failures else 0


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("network", nargs="?", help="cotengra JSON or RLSolver adjacency list")
    p.add_argument("--max-width", type=float, default=30, help="log2 elements; target_size = 2**W")
    p.add_argument("--time", type=float, default=30.0, help="wall budget, cotengra's max_time (s)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--max-repeats", type=int, default=10**9, help="trial cap (large: time limits)")
    p.add_argument("--mode", choices=("slicing", "reconf", "both"), default="both")
    p.add_argument("--methods", default="greedy,labels", help="comma-separated hyper methods")
    p.add_argument("--optlib", default=None, help="default: cotengra's get_default_optlib()")
    p.add_argument("--minimize", default="flops", help="cotengra objective (default flops)")
    p.add_argument("--parallel", default="False", help="False (one process), True, N, or a backend")
    p.add_argument("--format", choices=("auto", "cotengra", "rlsolver"), default="auto")
    p.add_argument("--bond-dimension", type=int, default=2, help="RLSolver bond dimension")
    p.add_argument("--out", help="also write the JSON line here")
    p.add_argument("--plan", help='write the best tree as kspin\'s plan JSON {"path": [...] (linear), '
                                  '"sliced_indices": [...]}, for kspin-tnco FILE --evaluate PLAN')
    p.add_argument("--self-check", action="store_true", help="hand-counted checks, then exit")
    args = p.parse_args(argv)
    if args.max_width == int(args.max_width):
        args.max_width = int(args.max_width)
    if args.self_check:
        return self_check()
    if not args.network:
        p.error("a network file is needed (or --self-check)")
    return run(args)


if __name__ == "__main__":
    sys.exit(main())
