"""Max-Cut and QUBO (App. D): kspin's anytime solver (K-spin replica trials, then local search and
Breakout Local Search; kspin/maxcut/solver.hpp) and QUBO through its exact reduction to Max-Cut
(kspin/maxcut/qubo.hpp).

- ``solve(graph, ...)``: a networkx graph, a scipy.sparse adjacency matrix, an (i, j, w) edge
  array with 0-based ids, or a file path (Gset; 0- or 1-based edge lists);
- ``solve_qubo(Q, sense=...)``: the best x in {0, 1}^n of x'Qx + offset, Q dense or sparse.

The search ends at time_limit seconds, or (deterministically: the same cut for a seed and a
thread count) after move_limit flips of the tabu phase per thread.
"""

import dataclasses
import os

import numpy as np

from . import _checks, _kspin


@dataclasses.dataclass(frozen=True)
class SearchStatistics:
    time_s: float  # total wall time
    time_to_best_s: float  # when the best was first found
    moves: int  # flips of the tabu phase, all threads
    trials: int  # K-spin trials, all threads
    kernel_vertices: int  # the graph searched after the exact reduction of degree <= 2 vertices ...
    kernel_edges: int  # ... and its edges
    path: str  # 'sparse' (adjacency lists) or 'dense' (an n x n matrix; from 40% of the pairs as edges)
    dense_integer: bool  # whether the dense path kept integer weights as integers (its faster kernels)
    start: str  # where the searches started: 'kspin' (K-spin trials) or 'random' (partitions)
    status: str  # time_limit, iteration_limit (the move limit), completed (solved by the reduction)


@dataclasses.dataclass(frozen=True)
class MaxCutResult:
    cut: float  # the cut of partition, recounted from the edges
    partition: np.ndarray  # int8, +1 or -1 per vertex (networkx: in the order of graph.nodes)
    nodes: list  # the vertex of each entry of partition (networkx: the node labels; else 0..n-1)
    statistics: SearchStatistics


@dataclasses.dataclass(frozen=True)
class QuboResult:
    objective: float  # f(x), recounted from the problem
    x: np.ndarray  # uint8, 0 or 1 per variable
    statistics: SearchStatistics  # of the Max-Cut search of the reduction


def _edges_of_networkx(graph):
    if graph.is_directed() or graph.is_multigraph():
        raise ValueError("graph must be an undirected simple networkx graph (nx.Graph)")
    nodes = list(graph.nodes)
    index = {node: k for k, node in enumerate(nodes)}
    edges = list(graph.edges(data="weight", default=1.0))
    u = np.array([index[a] for a, _, _ in edges], dtype=np.int64)
    v = np.array([index[b] for _, b, _ in edges], dtype=np.int64)
    w = _checks.real_array([weight for _, _, weight in edges], "the edge weights")
    return len(nodes), u, v, w, nodes


def _pairs_of_sparse(matrix, name):
    """The pairs (i < j, weight) of a square sparse matrix given by one triangle, or by both with
    equal values (a symmetric matrix), and its diagonal."""
    _require_square(matrix, name)
    import scipy.sparse as sparse

    coo = sparse.coo_matrix(matrix, dtype=np.float64)
    coo.sum_duplicates()
    upper = sparse.triu(coo, k=1).tocoo()
    lower = sparse.tril(coo, k=-1).T.tocoo()
    if upper.nnz and lower.nnz:
        if (upper != lower).nnz:
            raise ValueError(f"{name} must be symmetric, or hold each pair in one triangle only")
    elif lower.nnz:
        upper = lower
    return upper.row.astype(np.int64), upper.col.astype(np.int64), upper.data, coo.diagonal()


def _require_square(matrix, name):
    if matrix.dtype.kind not in "biuf":
        raise TypeError(f"{name} must hold real numbers, got dtype {matrix.dtype}")
    if matrix.ndim != 2 or matrix.shape[0] != matrix.shape[1]:
        raise ValueError(f"{name} must be a square matrix, got shape {matrix.shape}")


def _edges_of_array(edges, vertex_count):
    array = _checks.real_array(edges, "the edge array", ndim=2)
    if array.shape[1] not in (2, 3):
        raise ValueError(f"the edge array must have rows (i, j) or (i, j, w), got shape {array.shape}")
    u = _checks.id_array(array[:, 0], "the edge array's ids")
    v = _checks.id_array(array[:, 1], "the edge array's ids")
    w = array[:, 2] if array.shape[1] == 3 else np.ones(len(array))
    n = vertex_count if vertex_count is not None else (int(max(u.max(), v.max())) + 1 if len(array) else 0)
    return n, u, v, w


def _graph(graph, vertex_count, format):
    """(kspin Graph, node labels) of any of solve's graph forms."""
    nodes = None
    if vertex_count is not None:
        _checks.integer(vertex_count, "vertex_count", low=1)
    if isinstance(graph, (str, os.PathLike)):
        _checks.choice(format, "format", ("gset", "edges0", "edges1"))
        n, u, v, w = _kspin.read_graph(os.fspath(graph), format, 0 if vertex_count is None else vertex_count)
    elif hasattr(graph, "is_directed") and hasattr(graph, "edges"):
        n, u, v, w, nodes = _edges_of_networkx(graph)
    elif hasattr(graph, "tocoo"):
        u, v, w, diagonal = _pairs_of_sparse(graph, "the adjacency matrix")
        if np.any(diagonal != 0):
            raise ValueError("the adjacency matrix has a non-zero diagonal (a self-loop)")
        n = graph.shape[0]
    elif isinstance(graph, np.ndarray) or isinstance(graph, (list, tuple)):
        n, u, v, w = _edges_of_array(graph, vertex_count)
    else:
        raise TypeError("graph must be a networkx graph, a scipy.sparse matrix, an (i, j, w) edge array or a file path, "
                        f"got {type(graph).__name__}")
    return _kspin.Graph(n, u, v, w), list(range(n)) if nodes is None else nodes


def _statistics(found):
    return SearchStatistics(**found["statistics"])


def solve(graph, *, time_limit=1.0, seed=1, threads=1, move_limit=0, replicas=8, vertex_count=None, format="gset",
          path="auto", start="auto"):
    """The best cut of `graph` (maximizes the sum of w_ij over the cut edges) within the budget.

    graph: a networkx Graph (edge attribute 'weight', 1 when absent); a scipy.sparse adjacency
    matrix (symmetric, or one triangle); an array of rows (i, j) or (i, j, w) with 0-based ids
    (vertex_count: for isolated vertices with the largest ids); or a file path, read as `format`:
    'gset' (as kspin-maxcut reads it), 'edges0' or 'edges1' (lines "i j [w]").
    time_limit: seconds; move_limit: tabu flips per thread (0: none), a deterministic budget;
    replicas: K of the K-spin trials. path: 'auto', 'sparse' or 'dense', the search's data
    structure; start: 'auto', 'kspin' or 'random' (auto: K-spin trials on the sparse path, random
    partitions on the dense one). The same arguments give kspin-maxcut's cut for --seed,
    --threads, --move-limit, --replicas, --path and --start.
    """
    kspin_graph, nodes = _graph(graph, vertex_count, format)
    time_limit, _, threads, seed = _checks.search_budget(time_limit, seed, threads)
    found = _kspin.solve_max_cut(kspin_graph, time_limit, seed, threads, _checks.integer(move_limit, "move_limit"),
                                 _checks.integer(replicas, "replicas"), *_path_and_start(path, start))
    return MaxCutResult(cut=found["cut"], partition=found["partition"], nodes=nodes, statistics=_statistics(found))


def _path_and_start(path, start):
    return _checks.choice(path, "path", ("auto", "sparse", "dense")), _checks.choice(start, "start", ("auto", "kspin", "random"))


def solve_qubo(Q, *, sense, offset=0.0, time_limit=1.0, seed=1, threads=1, move_limit=0, replicas=8, path="auto",
               start="auto"):
    """The best x in {0, 1}^n of f(x) = x'Qx + offset, in the `sense` given: 'minimize' or
    'maximize' (no default). Q: a square numpy array or scipy.sparse matrix; it need not be
    symmetric (q_ij and q_ji both multiply x_i x_j). The budget as in solve."""
    _checks.choice(sense, "sense", ("minimize", "maximize"))
    if hasattr(Q, "tocoo"):
        _require_square(Q, "Q")
        i, j, w, linear = _pairs_of_sparse(Q + Q.T - _diagonal_matrix(Q), "Q")
    else:
        dense = _checks.real_array(Q, "Q", ndim=2)
        _require_square(dense, "Q")
        pairs = np.triu(dense + dense.T, k=1)
        i, j = np.nonzero(pairs)
        w, linear = pairs[i, j], np.diagonal(dense).copy()
    time_limit, _, threads, seed = _checks.search_budget(time_limit, seed, threads)
    found = _kspin.solve_qubo(len(linear), linear, i, j, w, _checks.real(offset, "offset"), sense, time_limit, seed,
                              threads, _checks.integer(move_limit, "move_limit"), _checks.integer(replicas, "replicas"),
                              *_path_and_start(path, start))
    return QuboResult(objective=found["objective"], x=found["x"], statistics=_statistics(found))


def _diagonal_matrix(matrix):
    import scipy.sparse as sparse

    return sparse.diags(matrix.diagonal())
