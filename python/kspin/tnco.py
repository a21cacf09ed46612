"""Tensor-network contraction ordering (App. E): contraction paths and sliced plans from kspin's
searches (kspin/tnco/find_path.hpp), for numpy, opt_einsum and cotengra.

- ``plan(inputs, output, size_dict, ...)``: a Plan (linear and SSA paths, sliced indices, cost);
- ``einsum_path(eq, *arrays_or_shapes, ...)``: numpy's ``['einsum_path', (i, j), ...]`` list, for
  ``numpy.einsum(eq, *arrays, optimize=...)``;
- ``PathOptimizer``: an optimizer for ``opt_einsum.contract(..., optimize=PathOptimizer())``
  (a subclass of ``opt_einsum.paths.PathOptimizer`` when opt_einsum is installed) and cotengra;
- ``contract(eq, *arrays, ...)``: ``numpy.einsum(eq, *arrays)`` by kspin's executor along kspin's
  plan, sliced within ``max_width`` or ``memory_limit``, the slices over ``threads``.

Costs are counted as kspin/tnco/cost.hpp counts them: ``log10_flops`` is log10 of F, the sum over
the pairwise steps of the product of every dimension involved (cotengra's ``total_flops()``, no
factor 2); ``opt_einsum_cost`` doubles the steps that sum an index (opt_einsum's ``opt_cost``;
numpy's printed "Optimized FLOP count" is that plus 1); ``width`` is log2 of the largest
intermediate (of one slice).
"""

import dataclasses
import math
import numbers
from collections.abc import Mapping

import numpy

from . import _checks, _kspin

METHODS = ("auto", "greedy", "random-greedy", "optimal", "kspin", "partition")
DTYPES = ("float32", "float64", "complex64", "complex128")


@dataclasses.dataclass(frozen=True)
class Plan:
    """A contraction plan: a path and the indices sliced (every slice contracts along the same
    path; their results add up, or fill blocks of the output for sliced output indices)."""

    path: list  # linear (opt_einsum's): positions in the shrinking operand list, result appended
    ssa_path: list  # SSA (cotengra's): inputs 0..n-1, step t creates tensor n + t
    sliced_indices: list  # the labels of the sliced indices
    log10_flops: float  # total F over the slices
    width: float  # log2 of the largest intermediate of one slice, in elements
    slices: int  # the number of slices (a float when it reaches 2^64)
    log10_flops_per_slice: float
    opt_einsum_cost: float  # opt_einsum's opt_cost, total over the slices
    log10_opt_einsum_cost: float
    method: str  # the method that ran (auto's choice)
    trials: int  # trials of the search
    status: str  # why the search ended: completed, iteration_limit, time_limit
    time_s: float  # wall time of the call
    # What an executor needs besides the arrays (a contract(plan, *arrays) is one call of it with
    # network, ssa_path and sliced_ids): the network planned and the sliced indices' ids in it.
    network: object = dataclasses.field(repr=False, compare=False)
    sliced_ids: tuple = dataclasses.field(repr=False, compare=False)


def _search(network, labels, method, time_limit, seed, threads, trials, minimize, max_log2_width=math.inf):
    """The Plan of `network` (index ids label positions in `labels`) under the search options."""
    _checks.choice(method, "method", METHODS)
    _checks.choice(minimize, "minimize", ("flops", "width"))
    time_limit, trial_limit, threads, seed = _checks.search_budget(time_limit, seed, threads, trials)
    found = _kspin.find_plan(network, method, time_limit, trial_limit, threads, seed, max_log2_width, 1, minimize)
    return Plan(
        path=found["path"],
        ssa_path=found["ssa_path"],
        sliced_indices=[labels[i] for i in found["sliced"]],
        log10_flops=found["log10_flops"],
        width=found["width"],
        slices=found["slices"],
        log10_flops_per_slice=found["log10_flops_per_slice"],
        opt_einsum_cost=found["opt_einsum_cost"],
        log10_opt_einsum_cost=found["log10_opt_einsum_cost"],
        method=found["method"],
        trials=found["trials"],
        status=found["status"],
        time_s=found["time_s"],
        network=network,
        sliced_ids=tuple(found["sliced"]),
    )


def _network(inputs, output, size_dict):
    """The kspin network of opt_einsum's (inputs, output, size_dict) and its index labels (id i
    is the i-th label met in the inputs)."""
    if not isinstance(size_dict, Mapping):
        raise TypeError(f"size_dict must be a mapping from index to dimension, got {type(size_dict).__name__}")
    ids = {}
    tensors = []
    for term in inputs:
        tensors.append([ids.setdefault(label, len(ids)) for label in term])
    labels = list(ids)
    for label in output:
        if label not in ids:
            raise ValueError(f"output index {label!r} is on no input")
    dimensions = []
    for label in labels:
        if label not in size_dict:
            raise ValueError(f"size_dict has no dimension for index {label!r}")
        dimensions.append(_checks.integer(size_dict[label], f"size_dict[{label!r}]"))
    return _kspin.Network(tensors, dimensions, [ids[label] for label in output]), labels


def plan(inputs, output, size_dict, *, method="auto", time_limit=1.0, seed=1, threads=1, trials=None, max_width=None,
         memory_limit=None, dtype=None, minimize="flops"):
    """A contraction plan for the network of opt_einsum's arguments (kspin's find_plan).

    inputs: one sequence of index labels per tensor (strings are read letter by letter; any
    hashable labels); output: the open indices; size_dict: label -> dimension. method: 'auto'
    (the exact optimum up to 14 tensors, greedy above 5000, the partition search otherwise),
    'greedy', 'random-greedy', 'optimal', 'kspin' or 'partition'. The trial searches run for
    time_limit seconds, or trials trials in all (the same plan for a seed, whatever the threads).
    max_width (log2 elements) or memory_limit (bytes of one intermediate of dtype, complex64 by
    default, as kspin-tnco --memory) asks for a sliced plan within that width. minimize: 'flops'
    or 'width'.
    """
    network, labels = _network(inputs, output, size_dict)
    if max_width is not None and memory_limit is not None:
        raise ValueError("give max_width or memory_limit, not both")
    if dtype is not None and memory_limit is None:
        raise ValueError("dtype is for memory_limit (the bytes of one element)")
    bound = math.inf
    if max_width is not None:
        bound = _checks.real(max_width, "max_width")
    elif memory_limit is not None:
        dtype = _checks.choice("complex64" if dtype is None else dtype, "dtype", DTYPES)
        bound = _kspin.log2_width_for_memory(_checks.real(memory_limit, "memory_limit"), dtype)
    return _search(network, labels, method, time_limit, seed, threads, trials, minimize, bound)


def _shape(operand, position):
    shape = getattr(operand, "shape", operand)
    try:
        return [_checks.integer(d, f"operand {position}'s shape") for d in shape]
    except TypeError:
        raise TypeError(f"operand {position} must be an array or a shape (a sequence of integers), "
                        f"got {type(operand).__name__}") from None


def einsum_path(eq, *arrays_or_shapes, method="auto", time_limit=1.0, seed=1, threads=1, trials=None,
                minimize="flops"):
    """numpy's ``['einsum_path', (i, j), ...]`` for ``numpy.einsum(eq, *arrays, optimize=...)``:
    kspin's unsliced path for the equation (numpy's and opt_einsum's syntax; without '->' the
    output is every index that appears once, sorted) and the operands' shapes (arrays or shapes).
    The options are plan's search options; the path is unsliced (numpy contracts it as it is)."""
    if not isinstance(eq, str):
        raise TypeError(f"eq must be an einsum equation string, got {type(eq).__name__}")
    shapes = [_shape(operand, k) for k, operand in enumerate(arrays_or_shapes)]
    network = _kspin.einsum_network(eq, shapes)
    found = _search(network, network.index_names, method, time_limit, seed, threads, trials, minimize)
    return ["einsum_path", *_einsum_steps(found)]


def _einsum_steps(found):
    """found.path as numpy and opt_einsum take it: a single tensor, which kspin contracts in no
    pairwise step, is the one step (0,) (numpy returns the operand unreduced without it)."""
    return found.path if found.network.tensor_count > 1 else [(0,)]


def _optimizer_base():
    """opt_einsum's PathOptimizer when opt_einsum is installed, else object (the protocol is the
    call signature alone)."""
    try:
        from opt_einsum.paths import PathOptimizer as base
    except ImportError:
        return object
    return base


class PathOptimizer(_optimizer_base()):
    """kspin's search as an opt_einsum path optimizer: ``opt_einsum.contract(eq, *arrays,
    optimize=kspin.tnco.PathOptimizer(time_limit=0.5))``; cotengra takes it as ``optimize=``
    too. The options are plan's; ``best`` is the Plan of the last call.

    opt_einsum's memory_limit (elements of the largest intermediate; 'max_input' for the largest
    input) is a width bound: the path minimizing `minimize` is returned when it meets the bound,
    else the narrowest path found when that does; otherwise ValueError (a path within the bound
    needs slicing: kspin.tnco.plan(..., max_width=...)).
    """

    def __init__(self, *, method="auto", time_limit=1.0, seed=1, threads=1, trials=None, minimize="flops"):
        self.options = dict(method=method, time_limit=time_limit, seed=seed, threads=threads, trials=trials)
        self.minimize = _checks.choice(minimize, "minimize", ("flops", "width"))
        _checks.choice(method, "method", METHODS)
        _checks.search_budget(time_limit, seed, threads, trials)
        self.best = None

    def __call__(self, inputs, output, size_dict, memory_limit=None):
        bound = _width_bound(inputs, size_dict, memory_limit)
        found = plan(inputs, output, size_dict, minimize=self.minimize, **self.options)
        if found.width > bound and self.minimize != "width":
            narrowest = plan(inputs, output, size_dict, minimize="width", **self.options)
            if narrowest.width <= bound:
                found = narrowest
        if found.width > bound:
            raise ValueError(f"kspin.tnco.PathOptimizer: memory_limit={memory_limit!r} (log2 width {bound:.3f}) "
                             f"cannot be met without slicing: the narrowest path found has width {found.width:.3f}; "
                             "slice with kspin.tnco.plan(..., max_width=...)")
        self.best = found
        return _einsum_steps(found)


def _width_bound(inputs, size_dict, memory_limit):
    """log2 of opt_einsum's memory_limit (in elements); infinity for none (None or -1)."""
    if memory_limit is None or (isinstance(memory_limit, numbers.Real) and memory_limit == -1):
        return math.inf
    if memory_limit == "max_input":
        return max(sum(math.log2(size_dict[label]) for label in term) for term in inputs)
    if isinstance(memory_limit, bool) or not isinstance(memory_limit, numbers.Real):
        raise TypeError(f"memory_limit must be a number of elements, 'max_input' or None, got {memory_limit!r}")
    if not memory_limit >= 1:
        raise ValueError(f"memory_limit must be >= 1 element (or -1 for none), got {memory_limit!r}")
    return math.log2(memory_limit) + 1e-9


def _contraction_dtype(arrays):
    """The one element type the executor contracts the operands in: numpy's result type, with
    integers and booleans as float64 and float16 as float32."""
    dtype = numpy.result_type(*arrays)
    if dtype.kind in "biu":
        return numpy.dtype(numpy.float64)
    if dtype == numpy.float16:
        return numpy.dtype(numpy.float32)
    if dtype.name not in DTYPES:
        raise TypeError(f"kspin.tnco.contract contracts {', '.join(DTYPES)} (and integers as float64), got {dtype}")
    return dtype


def contract(eq, *arrays, max_width=None, memory_limit=None, threads=1, method="auto", time_limit=1.0, seed=1,
             trials=None, minimize="flops"):
    """``numpy.einsum(eq, *arrays)`` by kspin's executor (kspin/tnco/executor.hpp) along the plan of
    ``plan(...)`` for the equation (numpy's syntax, no '...'), sliced so that every intermediate
    of one slice has at most 2^max_width elements, or memory_limit bytes of the arrays' dtype.
    The slices run on `threads` threads; the search options are plan's. The operands are read in
    place when they are C-contiguous arrays of the common dtype (float32, float64, complex64 or
    complex128; integers become float64), else converted once. Returns a numpy array over the
    output indices (0-d for a full contraction). The GIL is released while it runs; Ctrl-C
    raises KeyboardInterrupt."""
    if not isinstance(eq, str):
        raise TypeError(f"eq must be an einsum equation string, got {type(eq).__name__}")
    arrays = [numpy.asarray(a) for a in arrays]
    dtype = _contraction_dtype(arrays) if arrays else numpy.dtype(numpy.float64)
    arrays = [numpy.ascontiguousarray(a, dtype=dtype) for a in arrays]
    network = _kspin.einsum_network(eq, [list(a.shape) for a in arrays])
    if max_width is not None and memory_limit is not None:
        raise ValueError("give max_width or memory_limit, not both")
    bound = math.inf
    if max_width is not None:
        bound = _checks.real(max_width, "max_width")
    elif memory_limit is not None:
        bound = _kspin.log2_width_for_memory(_checks.real(memory_limit, "memory_limit"), dtype.name)
    threads = _checks.search_budget(time_limit, seed, threads, trials)[2]
    found = _search(network, network.index_names, method, time_limit, seed, threads, trials, minimize, bound)
    return _kspin.contract(network, found.ssa_path, list(found.sliced_ids), arrays, dtype.name, threads)
