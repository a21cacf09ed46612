"""kspin.tnco: numpy.einsum along kspin's paths equals numpy's own result, numpy's FLOP report equals
kspin's cost (kspin/tnco/cost.hpp), sliced plans add up to the whole, the opt_einsum protocol, and
the error paths."""

import importlib
import itertools
import math
import re
import string
import sys
import types

import numpy as np
import pytest

import kspin.tnco as tnco

LETTERS = string.ascii_letters


def random_network(rng, tensors, open_indices=2, hyperedges=1):
    """An einsum equation and shapes: random pairs of tensors share indices (every tensor joined to
    an earlier one, so the network is connected), plus open output indices, an index summed on
    one tensor and `hyperedges` indices on three tensors. Dimensions 2 or 3; rank at most 5."""
    terms = [[] for _ in range(tensors)]
    symbols = iter(LETTERS)

    def add(members):
        symbol = next(symbols)
        for t in members:
            terms[t].append(symbol)
        return symbol

    for t in range(1, tensors):
        add([t, int(rng.integers(t))])
    for _ in range(tensors // 2):
        a, b = rng.choice(tensors, size=2, replace=False)
        if len(terms[a]) < 4 and len(terms[b]) < 4:
            add([a, b])
    for _ in range(hyperedges):
        add(rng.choice(tensors, size=3, replace=False))
    output = [add([int(rng.integers(tensors))]) for _ in range(open_indices)]
    add([int(rng.integers(tensors))])  # summed where it stands
    dimensions = {s: int(rng.integers(2, 4)) for term in terms for s in term}
    equation = ",".join("".join(term) for term in terms) + "->" + "".join(output)
    shapes = [tuple(dimensions[s] for s in term) for term in terms]
    return equation, shapes


def grid_network(rows, columns):
    """An einsum equation and shapes of a rows x columns lattice of tensors with bonds of
    dimension 2 and one open index on the first tensor."""
    symbols = iter(LETTERS)
    terms = {(r, c): [] for r in range(rows) for c in range(columns)}
    for r, c in terms:
        for neighbour in ((r + 1, c), (r, c + 1)):
            if neighbour in terms:
                symbol = next(symbols)
                terms[(r, c)].append(symbol)
                terms[neighbour].append(symbol)
    output = next(symbols)
    terms[(0, 0)].append(output)
    equation = ",".join("".join(term) for term in terms.values()) + "->" + output
    return equation, [(2,) * len(term) for term in terms.values()]


def operands(rng, shapes, complex_values):
    arrays = [rng.standard_normal(shape) for shape in shapes]
    if complex_values:
        arrays = [a + 1j * rng.standard_normal(a.shape) for a in arrays]
    return arrays


def numpy_flop_count(equation, arrays, path):
    """numpy's printed "Optimized FLOP count" for `path` (4 significant digits)."""
    _, report = np.einsum_path(equation, *arrays, optimize=path)
    return float(re.search(r"Optimized FLOP count:\s*([0-9.e+]+)", report).group(1))


def split(equation):
    inputs, output = equation.split("->")
    return inputs.split(","), output


@pytest.mark.parametrize("complex_values", [False, True])
@pytest.mark.parametrize("seed", range(6))
def test_numpy_einsum_along_kspin_paths_equals_numpy(seed, complex_values):
    rng = np.random.default_rng(seed)
    equation, shapes = random_network(rng, tensors=4 + seed)  # 4..9 tensors: auto is the exact optimum
    arrays = operands(rng, shapes, complex_values)
    path = tnco.einsum_path(equation, *arrays)
    assert path[0] == "einsum_path" and len(path) == len(arrays)  # n - 1 pairwise steps
    expected = np.einsum(equation, *arrays, optimize=False)  # numpy's own single loop
    np.testing.assert_allclose(np.einsum(equation, *arrays, optimize=path), expected, rtol=1e-10, atol=1e-10)
    # The FLOP report: numpy counts 2 per multiply-add on steps that sum an index, 1 on the others,
    # plus 1: opt_einsum's cost (cost.hpp) + 1.
    inputs, output = split(equation)
    found = tnco.plan(inputs, output, dict(zip("".join(inputs), itertools.chain(*shapes))))
    assert found.path == path[1:]
    assert numpy_flop_count(equation, arrays, path) == pytest.approx(found.opt_einsum_cost + 1, rel=6e-4)


@pytest.mark.parametrize("method", ["greedy", "random-greedy", "kspin", "partition", "auto"])
def test_every_method_gives_a_path_numpy_contracts(method):
    rng = np.random.default_rng(42)
    equation, shapes = random_network(rng, tensors=16)  # auto: the partition search
    arrays = operands(rng, shapes, complex_values=True)
    path = tnco.einsum_path(equation, *arrays, method=method, trials=2, time_limit=5)
    expected = np.einsum(equation, *arrays, optimize="greedy")
    np.testing.assert_allclose(np.einsum(equation, *arrays, optimize=path), expected, rtol=1e-9, atol=1e-12)
    inputs, output = split(equation)
    sizes = {s: d for term, shape in zip(inputs, shapes) for s, d in zip(term, shape)}
    found = tnco.plan(inputs, output, sizes, method=method, trials=2, time_limit=5)
    assert numpy_flop_count(equation, arrays, path) == pytest.approx(found.opt_einsum_cost + 1, rel=6e-4)
    assert found.method == ("partition" if method == "auto" else method)
    assert found.trials >= 1 and found.status in ("completed", "iteration_limit")


def test_a_trial_limit_gives_the_same_plan_on_any_number_of_threads():
    rng = np.random.default_rng(5)
    equation, shapes = random_network(rng, tensors=18)
    inputs, output = split(equation)
    sizes = {s: d for term, shape in zip(inputs, shapes) for s, d in zip(term, shape)}
    one, two = (tnco.plan(inputs, output, sizes, trials=6, threads=t, seed=4) for t in (1, 2))
    assert one.path == two.path and one.log10_flops == two.log10_flops and one.trials == two.trials == 6


def test_plan_fields_and_paths():
    # A matrix chain A(2x3) B(3x4) C(4x5): the optimum contracts A B first, F = 24 + 40.
    found = tnco.plan(["ab", "bc", "cd"], "ad", {"a": 2, "b": 3, "c": 4, "d": 5})
    assert found.path == [(0, 1), (1, 0)]  # after step 1 the list is [C, AB]
    assert found.ssa_path == [(0, 1), (3, 2)] or found.ssa_path == [(0, 1), (2, 3)]
    assert found.log10_flops == pytest.approx(math.log10(24 + 40))
    assert found.opt_einsum_cost == pytest.approx(2 * (24 + 40))
    assert found.width == pytest.approx(math.log2(10))
    assert found.slices == 1 and found.sliced_indices == []
    assert found.method == "optimal"
    # Labels may be any hashables, inputs any sequences (opt_einsum gives frozensets).
    other = tnco.plan([("x", 1), (1, "y")], ["x", "y"], {"x": 2, 1: 3, "y": 4})
    assert other.path == [(0, 1)]


def test_a_single_tensor_is_one_step_for_numpy_and_opt_einsum():
    # kspin contracts one tensor in no pairwise step; numpy needs the step (0,) to sum its indices.
    a = np.arange(6.0).reshape(2, 3)
    assert tnco.plan(["ab"], "a", {"a": 2, "b": 3}).path == []
    path = tnco.einsum_path("ab->a", a)
    assert path == ["einsum_path", (0,)]
    np.testing.assert_array_equal(np.einsum("ab->a", a, optimize=path), a.sum(axis=1))
    assert tnco.PathOptimizer()([frozenset("ab")], frozenset("a"), {"a": 2, "b": 3}) == [(0,)]


def test_a_sliced_plan_adds_up_to_the_whole():
    rng = np.random.default_rng(7)
    equation, shapes = grid_network(5, 5)
    inputs, output = split(equation)
    sizes = {s: d for term, shape in zip(inputs, shapes) for s, d in zip(term, shape)}
    target = 4  # the largest inputs (the inner tensors, 2^4 elements); the unsliced width is larger
    assert tnco.plan(inputs, output, sizes, trials=8).width > target
    found = tnco.plan(inputs, output, sizes, max_width=target, trials=8)
    assert found.width <= target and found.sliced_indices
    assert found.slices == math.prod(sizes[s] for s in found.sliced_indices)
    assert not set(found.sliced_indices) & set(output)
    arrays = operands(rng, shapes, complex_values=False)
    # Every slice fixes the sliced indices and contracts along the plan's path; the slices add up.
    kept = ["".join(s for s in term if s not in found.sliced_indices) for term in inputs]
    sliced_equation = ",".join(kept) + "->" + output
    total = 0
    for values in itertools.product(*(range(sizes[s]) for s in found.sliced_indices)):
        fixed = dict(zip(found.sliced_indices, values))
        pieces = [a[tuple(fixed.get(s, slice(None)) for s in term)] for a, term in zip(arrays, inputs)]
        total = total + np.einsum(sliced_equation, *pieces, optimize=["einsum_path", *found.path])
    # numpy's own greedy path, without its default bound of the largest input on intermediates
    # (beyond which it contracts everything left in one loop: minutes here).
    expected = np.einsum(equation, *arrays, optimize=("greedy", 2**20))
    np.testing.assert_allclose(total, expected, rtol=1e-10, atol=1e-10)
    # memory_limit in bytes of dtype is the same target: 2^target complex64 elements of 8 bytes.
    by_memory = tnco.plan(inputs, output, sizes, memory_limit=8 * 2**target, trials=8)
    assert by_memory.width <= target


def _frozen(equation, shapes):
    inputs, output = split(equation)
    sizes = {s: d for term, shape in zip(inputs, shapes) for s, d in zip(term, shape)}
    return [frozenset(term) for term in inputs], frozenset(output), sizes


def check_protocol(optimizer_class):
    """Drives an optimizer as opt_einsum does: opt(inputs: list[frozenset], output: frozenset,
    size_dict, memory_limit) -> a linear path, which numpy contracts."""
    rng = np.random.default_rng(3)
    equation, shapes = random_network(rng, tensors=7)
    optimizer = optimizer_class(time_limit=1)
    inputs, output, sizes = _frozen(equation, shapes)
    path = optimizer(inputs, output, sizes, memory_limit=None)
    assert path == optimizer.best.path and all(isinstance(step, tuple) for step in path)
    arrays = operands(rng, shapes, complex_values=False)
    np.testing.assert_allclose(np.einsum(equation, *arrays, optimize=["einsum_path", *path]),
                               np.einsum(equation, *arrays, optimize=False), rtol=1e-10, atol=1e-10)
    assert optimizer(inputs, output, sizes, memory_limit=2**60) == path  # a bound that does not bind


def test_path_optimizer_subclasses_opt_einsum_when_it_is_there(monkeypatch):
    class StandIn:  # opt_einsum.paths.PathOptimizer's interface
        def __call__(self, inputs, output, size_dict, memory_limit=None):
            raise NotImplementedError

    package, paths = types.ModuleType("opt_einsum"), types.ModuleType("opt_einsum.paths")
    paths.PathOptimizer = StandIn
    package.paths = paths
    monkeypatch.setitem(sys.modules, "opt_einsum", package)
    monkeypatch.setitem(sys.modules, "opt_einsum.paths", paths)
    try:
        module = importlib.reload(tnco)
        assert issubclass(module.PathOptimizer, StandIn)
        check_protocol(module.PathOptimizer)
    finally:
        monkeypatch.undo()
        importlib.reload(tnco)


def test_path_optimizer_is_duck_typed_without_opt_einsum():
    try:
        import opt_einsum  # noqa: F401
    except ImportError:
        assert tnco.PathOptimizer.__mro__ == (tnco.PathOptimizer, object)
    check_protocol(tnco.PathOptimizer)


def test_memory_limit_is_a_width_bound():
    # A small random network on which the cheapest path (kspin's exact optimum) is not the
    # narrowest one (the exact optimum under minimize='width').
    rng = np.random.default_rng(11)
    for _ in range(200):
        equation, shapes = random_network(rng, tensors=6, open_indices=2)
        inputs, output, sizes = _frozen(equation, shapes)
        cheapest = tnco.plan(inputs, output, sizes)
        narrowest = tnco.plan(inputs, output, sizes, minimize="width")
        if narrowest.width < cheapest.width:
            break
    else:
        pytest.fail("no network where the cheapest path is not the narrowest")
    optimizer = tnco.PathOptimizer()
    path = optimizer(inputs, output, sizes, memory_limit=2 ** narrowest.width)
    assert optimizer.best.width <= narrowest.width + 1e-9 and path == optimizer.best.path
    assert optimizer(inputs, output, sizes) == cheapest.path
    with pytest.raises(ValueError, match="cannot be met without slicing.*max_width"):
        optimizer(inputs, output, sizes, memory_limit=2 ** narrowest.width / 2)
    with pytest.raises(ValueError, match="memory_limit must be >= 1"):
        optimizer(inputs, output, sizes, memory_limit=0)
    with pytest.raises(TypeError, match="memory_limit"):
        optimizer(inputs, output, sizes, memory_limit="lots")


def test_errors_name_the_field():
    sizes = {"a": 2, "b": 3, "c": 4}
    with pytest.raises(ValueError, match="method must be one of"):
        tnco.plan(["ab", "bc"], "ac", sizes, method="fastest")
    with pytest.raises(ValueError, match="minimize must be one of"):
        tnco.plan(["ab", "bc"], "ac", sizes, minimize="memory")
    with pytest.raises(TypeError, match="time_limit must be a real number"):
        tnco.plan(["ab", "bc"], "ac", sizes, time_limit="1")
    with pytest.raises(ValueError, match="kspin: .*time_limit_s must be > 0"):
        tnco.plan(["ab", "bc"], "ac", sizes, time_limit=float("nan"))
    with pytest.raises(ValueError, match="threads must lie in \\[1, 1024\\]"):
        tnco.plan(["ab", "bc"], "ac", sizes, threads=0)
    with pytest.raises(ValueError, match="seed must be >= 0"):
        tnco.plan(["ab", "bc"], "ac", sizes, seed=-1)
    with pytest.raises(ValueError, match="trials must be >= 1"):
        tnco.plan(["ab", "bc"], "ac", sizes, trials=0)
    with pytest.raises(ValueError, match="size_dict has no dimension for index 'c'"):
        tnco.plan(["ab", "bc"], "ac", {"a": 2, "b": 3})
    with pytest.raises(TypeError, match="size_dict must be a mapping"):
        tnco.plan(["ab", "bc"], "ac", [2, 3, 4])
    with pytest.raises(TypeError, match="size_dict\\['a'\\] must be an integer"):
        tnco.plan(["ab", "bc"], "ac", {"a": 2.5, "b": 3, "c": 4})
    with pytest.raises(ValueError, match="kspin: kspin.tnco: index 0 has dimension 0"):
        tnco.plan(["ab", "bc"], "ac", {"a": 0, "b": 3, "c": 4})
    with pytest.raises(ValueError, match="output index 'z' is on no input"):
        tnco.plan(["ab", "bc"], "az", sizes)
    with pytest.raises(ValueError, match="tensor 0 repeats index 0"):
        tnco.plan(["aa", "ab"], "b", sizes)
    with pytest.raises(ValueError, match="max_width or memory_limit, not both"):
        tnco.plan(["ab", "bc"], "ac", sizes, max_width=3, memory_limit=64)
    with pytest.raises(ValueError, match="dtype is for memory_limit"):
        tnco.plan(["ab", "bc"], "ac", sizes, dtype="float32")
    with pytest.raises(ValueError, match="dtype must be one of"):
        tnco.plan(["ab", "bc"], "ac", sizes, memory_limit=64, dtype="int8")
    with pytest.raises(ValueError, match="max_log2_width must be >= 0"):
        tnco.plan(["ab", "bc"], "ac", sizes, max_width=-1)
    with pytest.raises(ValueError, match=r"input tensor 0 has log2 size .*, above the target width 1\.0"):  # no plan
        tnco.plan(["ab", "bc"], "ac", sizes, max_width=1)
    with pytest.raises(TypeError, match="unexpected keyword argument 'optimise'"):
        tnco.plan(["ab", "bc"], "ac", sizes, optimise="greedy")
    # einsum_path: the equation and the shapes, checked by the library's einsum reader.
    with pytest.raises(ValueError, match="kspin: einsum:1: .*term 1 has 1 dimensions, its subscripts 2"):
        tnco.einsum_path("ab,bc->ac", (2, 3), (3,))
    with pytest.raises(ValueError, match="index 'b' has dimension 4 in term 1 but 3 in term 0"):
        tnco.einsum_path("ab,bc->ac", (2, 3), (4, 5))
    with pytest.raises(ValueError, match="the equation has 2 terms but 1 shapes"):
        tnco.einsum_path("ab,bc->ac", (2, 3))
    with pytest.raises(ValueError, match="a trace"):
        tnco.einsum_path("aa,ab->b", (2, 2), (2, 3))
    with pytest.raises(TypeError, match="operand 1 must be an array or a shape"):
        tnco.einsum_path("ab,bc->ac", (2, 3), "3 4")
    with pytest.raises(TypeError, match="eq must be an einsum equation string"):
        tnco.einsum_path(["ab", "bc"], (2, 3), (3, 4))
    with pytest.raises(TypeError, match="unexpected keyword argument 'memory_limit'"):
        tnco.einsum_path("ab,bc->ac", (2, 3), (3, 4), memory_limit=10)
    with pytest.raises(ValueError, match="method must be one of"):
        tnco.PathOptimizer(method="best")


@pytest.mark.parametrize("dtype", ["float32", "float64", "complex64", "complex128"])
@pytest.mark.parametrize("seed", range(4))
def test_contract_equals_numpy_einsum_with_and_without_slicing(seed, dtype):
    rng = np.random.default_rng(100 + seed)
    equation, shapes = random_network(rng, tensors=5 + seed)
    arrays = [a.astype(dtype) for a in operands(rng, shapes, dtype.startswith("complex"))]
    expected = np.einsum(equation, *[a.astype(np.complex128) for a in arrays])
    tolerance = 1e-4 if dtype in ("float32", "complex64") else 1e-11
    whole = tnco.contract(equation, *arrays, trials=4)
    assert whole.dtype == np.dtype(dtype) and whole.shape == expected.shape
    np.testing.assert_allclose(whole, expected, rtol=tolerance, atol=tolerance * np.abs(expected).max())
    # Sliced: every intermediate of one slice within the largest input (the tightest target
    # allowed). Seed 3's unsliced plan is wider than that (width 6 against 5.75), so it must
    # slice; seeds 0-2's are narrower than their inputs, so their plans need not.
    width = max(math.log2(math.prod(shape)) for shape in shapes)
    terms, output = equation.split("->")
    sizes = {label: n for term, shape in zip(terms.split(","), shapes) for label, n in zip(term, shape)}
    planned = tnco.plan(terms.split(","), output, sizes, max_width=width, trials=4)
    assert planned.width <= width + 1e-9
    if seed == 3:
        assert planned.slices > 1
    sliced = tnco.contract(equation, *arrays, max_width=width, threads=2, trials=4)
    np.testing.assert_allclose(sliced, expected, rtol=tolerance, atol=tolerance * np.abs(expected).max())


def test_contract_reads_and_converts_operands():
    rng = np.random.default_rng(5)
    a, b = rng.standard_normal((6, 4)), rng.standard_normal((4, 5))
    np.testing.assert_allclose(tnco.contract("ij,jk->ik", a, b), a @ b, rtol=1e-12)
    # A transposed view and integers: converted (to C order, to float64), the same product.
    np.testing.assert_allclose(tnco.contract("ji,jk->ik", a.T, b), a @ b, rtol=1e-12)
    counts = np.arange(6).reshape(2, 3)
    assert tnco.contract("ij,ij->", counts, counts).dtype == np.float64
    assert tnco.contract("ij,ij->", counts, counts) == pytest.approx(55.0)
    assert tnco.contract("ij,jk->ik", a.astype(np.float16), b.astype(np.float16)).dtype == np.float32
    # A full contraction is a 0-d array; memory_limit in bytes of the dtype slices it.
    ring = "ab,bc,cd,da->"
    matrices = [np.ones((3, 3))] * 4
    assert tnco.contract(ring, *matrices).shape == ()
    assert float(tnco.contract(ring, *matrices, memory_limit=9 * 8)) == pytest.approx(81.0)


def test_contract_errors_name_the_problem():
    a = np.ones((2, 3))
    with pytest.raises(TypeError, match="eq must be an einsum equation string"):
        tnco.contract(3, a)
    with pytest.raises(TypeError, match="contracts float32, float64, complex64, complex128"):
        tnco.contract("ij->", np.array([["x", "y"]]))
    with pytest.raises(ValueError, match="the equation has 2 terms but 1 shapes are given"):  # the library's message
        tnco.contract("ij,jk->ik", a)
    with pytest.raises(ValueError, match="give max_width or memory_limit, not both"):
        tnco.contract("ij,jk->ik", a, a.T, max_width=3, memory_limit=64)
    with pytest.raises(ValueError, match="above the target width"):  # an input larger than the width
        tnco.contract("ij,jk->ik", a, a.T, max_width=1)
