"""kspin.maxcut: the cut of a networkx graph equals kspin-maxcut's for the same seed and budget,
every graph form gives the same problem, QUBO against brute force, and the error paths."""

import itertools
import json
import os
import subprocess

import networkx as nx
import numpy as np
import pytest
import scipy.sparse as sparse

import kspin.maxcut as maxcut

DATA = os.path.join(os.path.dirname(__file__), "..", "maxcut", "data")
BUDGET = dict(time_limit=60, move_limit=3000)  # the move limit ends the search: deterministic


def weighted_graph(seed):
    """A random graph with integer weights in [-2, 3] (some negative), node labels strings."""
    rng = np.random.default_rng(seed)
    graph = nx.gnm_random_graph(60, 240, seed=seed)
    for u, v in graph.edges:
        graph.edges[u, v]["weight"] = int(rng.choice([-2, -1, 1, 2, 3]))
    return nx.relabel_nodes(graph, {v: f"v{v}" for v in graph.nodes})


def write_gset(path, graph):
    """graph as a Gset file (1-based), the edges in networkx's order."""
    index = {node: k + 1 for k, node in enumerate(graph.nodes)}
    with open(path, "w") as out:
        out.write(f"{graph.number_of_nodes()} {graph.number_of_edges()}\n")
        for u, v, w in graph.edges(data="weight"):
            out.write(f"{index[u]} {index[v]} {w}\n")


def cut_of(graph, sides):
    return sum(w for u, v, w in graph.edges(data="weight", default=1) if sides[u] != sides[v])


@pytest.mark.parametrize("seed,threads", [(5, 1), (9, 2)])
def test_networkx_cut_equals_the_cli(tmp_path, seed, threads):
    cli = os.environ.get("KSPIN_MAXCUT_CLI")
    if not cli:
        pytest.skip("KSPIN_MAXCUT_CLI is not set (kspin-maxcut is built with KSPIN_BUILD_EXAMPLES; ctest sets it)")
    graph = weighted_graph(seed)
    write_gset(tmp_path / "graph.txt", graph)
    run = subprocess.run([cli, str(tmp_path / "graph.txt"), "--json", "--quiet", "--seed", str(seed), "--threads",
                          str(threads), "--time-limit", "60", "--move-limit", "3000", "--solution",
                          str(tmp_path / "partition")], capture_output=True, text=True, check=True)
    expected = json.loads(run.stdout)
    result = maxcut.solve(graph, seed=seed, threads=threads, **BUDGET)
    assert result.cut == expected["cut"]
    assert result.statistics.status == expected["status"] == "iteration_limit"
    assert result.statistics.moves == expected["moves"] and result.statistics.trials == expected["trials"]
    cli_partition = np.loadtxt(tmp_path / "partition", dtype=np.int8)
    np.testing.assert_array_equal(result.partition, cli_partition)
    assert result.nodes == list(graph.nodes)
    assert cut_of(graph, dict(zip(result.nodes, result.partition))) == result.cut


def test_every_graph_form_is_the_same_problem(tmp_path):
    graph = weighted_graph(5)
    reference = maxcut.solve(graph, seed=3, **BUDGET)
    n = graph.number_of_nodes()
    index = {node: k for k, node in enumerate(graph.nodes)}
    edges = np.array([(index[u], index[v], w) for u, v, w in graph.edges(data="weight")], dtype=float)
    # The same edges in the same order: the same search, to the partition.
    from_array = maxcut.solve(edges, seed=3, **BUDGET)
    np.testing.assert_array_equal(from_array.partition, reference.partition)
    write_gset(tmp_path / "graph.txt", graph)
    from_file = maxcut.solve(tmp_path / "graph.txt", seed=3, **BUDGET)
    np.testing.assert_array_equal(from_file.partition, reference.partition)
    # A sparse matrix lists the edges by row: the same graph, so a partition of the same cut value
    # is recounted from it (scipy's edge order differs from networkx's).
    upper = sparse.coo_matrix((edges[:, 2], (edges[:, 0], edges[:, 1])), shape=(n, n))
    for matrix in (upper, upper.T, (upper + upper.T).tocsr()):
        result = maxcut.solve(matrix, seed=3, **BUDGET)
        assert cut_of(graph, dict(zip(graph.nodes, result.partition))) == result.cut
    # The Petersen graph's maximum cut is 12 in every form, unit weights by default.
    petersen = nx.petersen_graph()
    assert maxcut.solve(petersen, **BUDGET).cut == 12
    assert maxcut.solve(np.array(list(petersen.edges)), **BUDGET).cut == 12
    assert maxcut.solve(nx.to_scipy_sparse_array(petersen), **BUDGET).cut == 12
    assert maxcut.solve(os.path.join(DATA, "petersen.txt"), **BUDGET).cut == 12
    assert maxcut.solve(os.path.join(DATA, "petersen-edges0.txt"), format="edges0", **BUDGET).cut == 12
    # vertex_count keeps isolated vertices with the largest ids.
    assert len(maxcut.solve(np.array([[0, 1]]), vertex_count=4, **BUDGET).partition) == 4


def brute_force_qubo(q):
    values = [x @ q @ x for x in map(np.array, itertools.product((0, 1), repeat=len(q)))]
    return min(values), max(values)


@pytest.mark.parametrize("seed", range(3))
def test_qubo_equals_brute_force(seed):
    rng = np.random.default_rng(seed)
    q = rng.integers(-5, 6, size=(9, 9)).astype(float)  # not symmetric: q_ij and q_ji both count
    q[rng.random((9, 9)) < 0.4] = 0
    low, high = brute_force_qubo(q)
    for form in (q, sparse.csr_matrix(q)):
        smallest = maxcut.solve_qubo(form, sense="minimize", seed=seed, **BUDGET)
        largest = maxcut.solve_qubo(form, sense="maximize", seed=seed, **BUDGET)
        assert smallest.objective == low and largest.objective == high
        assert smallest.x @ q @ smallest.x == low and largest.x.dtype == np.uint8
    assert maxcut.solve_qubo(q, sense="minimize", offset=2.5, **BUDGET).objective == low + 2.5


def test_the_search_path_and_start_are_chosen_and_reported():
    rng = np.random.default_rng(4)
    q = rng.integers(-50, 51, size=(14, 14)).astype(float)  # dense: the dense path on integers
    low, high = brute_force_qubo(q)
    automatic = maxcut.solve_qubo(q, sense="maximize", **BUDGET)
    assert automatic.objective == high
    assert (automatic.statistics.path, automatic.statistics.dense_integer, automatic.statistics.start) == \
        ("dense", True, "random")
    for path, start in (("sparse", "kspin"), ("dense", "kspin"), ("sparse", "random")):
        found = maxcut.solve_qubo(q, sense="minimize", path=path, start=start, **BUDGET)
        assert found.objective == low
        assert (found.statistics.path, found.statistics.start) == (path, start)
    assert maxcut.solve_qubo(q / 3, sense="maximize", path="dense", **BUDGET).statistics.dense_integer is False
    graph = maxcut.solve(nx.petersen_graph(), path="dense", **BUDGET)
    assert graph.cut == 12 and graph.statistics.path == "dense"
    with pytest.raises(ValueError, match="path must be one of 'auto', 'sparse', 'dense', got 'fast'"):
        maxcut.solve_qubo(q, sense="maximize", path="fast")
    with pytest.raises(ValueError, match="start must be one of 'auto', 'kspin', 'random', got 'replicas'"):
        maxcut.solve(nx.petersen_graph(), start="replicas")


def test_errors_name_the_field(tmp_path):
    with pytest.raises(TypeError, match="missing 1 required keyword-only argument: 'sense'"):
        maxcut.solve_qubo(np.eye(3))
    with pytest.raises(ValueError, match="sense must be one of 'minimize', 'maximize', got 'min'"):
        maxcut.solve_qubo(np.eye(3), sense="min")
    with pytest.raises(ValueError, match="Q must be a square matrix"):
        maxcut.solve_qubo(np.ones((2, 3)), sense="maximize")
    with pytest.raises(ValueError, match="Q must be a square matrix"):
        maxcut.solve_qubo(sparse.csr_matrix(np.ones((2, 3))), sense="maximize")
    with pytest.raises(TypeError, match="Q must hold real numbers, got dtype complex128"):
        maxcut.solve_qubo(np.eye(2) * 1j, sense="maximize")
    with pytest.raises(ValueError, match="kspin: Qubo: linear\\[1\\] must be finite"):
        maxcut.solve_qubo(np.diag([1.0, np.nan]), sense="maximize")
    with pytest.raises(ValueError, match="kspin: Qubo: couplings\\[0\\] has a weight that is not finite"):
        maxcut.solve_qubo(np.array([[0, np.inf], [0, 0]]), sense="maximize")
    with pytest.raises(ValueError, match="an undirected simple networkx graph"):
        maxcut.solve(nx.DiGraph([(0, 1)]))
    with pytest.raises(TypeError, match="graph must be a networkx graph, a scipy.sparse matrix"):
        maxcut.solve({0: 1})
    with pytest.raises(ValueError, match="rows \\(i, j\\) or \\(i, j, w\\)"):
        maxcut.solve(np.zeros((3, 4)))
    with pytest.raises(ValueError, match="the edge array's ids must hold integer ids"):
        maxcut.solve(np.array([[0, 1.5, 1.0]]))
    with pytest.raises(ValueError, match="kspin: symmetric_adjacency: edges\\[0\\] has a vertex id outside"):
        maxcut.solve(np.array([[0, -1, 1.0]]), vertex_count=3)
    with pytest.raises(ValueError, match="kspin: .*weight"):
        maxcut.solve(np.array([[0, 1, np.nan]]))
    with pytest.raises(ValueError, match="kspin: symmetric_adjacency: edges\\[1\\] duplicates edges\\[0\\]"):
        maxcut.solve(np.array([[0, 1, 1.0], [1, 0, 2.0]]))
    with pytest.raises(ValueError, match="non-zero diagonal \\(a self-loop\\)"):
        maxcut.solve(sparse.eye(3, format="csr"))
    with pytest.raises(ValueError, match="must be symmetric, or hold each pair in one triangle"):
        maxcut.solve(sparse.csr_matrix(np.array([[0, 1.0], [2.0, 0]])))
    with pytest.raises(TypeError, match="the edge weights must hold real numbers"):
        maxcut.solve(nx.Graph([(0, 1, {"weight": "heavy"})]))
    with pytest.raises(OSError, match="kspin: .*nonexistent.txt: cannot open"):
        maxcut.solve(tmp_path / "nonexistent.txt")
    with pytest.raises(ValueError, match="kspin: .*malformed.txt:4: vertex id 'x' is not an integer"):
        maxcut.solve(os.path.join(DATA, "malformed.txt"))
    with pytest.raises(ValueError, match="format must be one of 'gset', 'edges0', 'edges1'"):
        maxcut.solve(os.path.join(DATA, "petersen.txt"), format="metis")
    with pytest.raises(ValueError, match="kspin: MaxCutSolverParameters: budget: .*time_limit_s must be > 0"):
        maxcut.solve(nx.petersen_graph(), time_limit=0)
    with pytest.raises(ValueError, match="kspin: MaxCutSolverParameters: relaxation: .*replicas must lie in"):
        maxcut.solve(nx.petersen_graph(), replicas=0)
    with pytest.raises(ValueError, match="move_limit must be >= 0"):
        maxcut.solve(nx.petersen_graph(), move_limit=-1)
    with pytest.raises(TypeError, match="seed must be an integer"):
        maxcut.solve(nx.petersen_graph(), seed=1.5)
    with pytest.raises(TypeError, match="vertex_count must be an integer"):
        maxcut.solve(os.path.join(DATA, "petersen-edges0.txt"), format="edges0", vertex_count=10.0)
    with pytest.raises(ValueError, match="vertex_count must be >= 1"):
        maxcut.solve(np.array([[0, 1]]), vertex_count=0)
    with pytest.raises(ValueError, match="kspin: make_adjacency: the graph has no vertices"):
        maxcut.solve(np.zeros((0, 3)))
