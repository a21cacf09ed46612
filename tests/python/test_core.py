"""kspin.core.ReplicaHamiltonian: the engine's energy against a brute-force sum over every path of
Eq. 15, its gradient against central differences, and the error paths."""

import itertools

import networkx as nx
import numpy as np
import pytest

import kspin.core as core
import kspin.rl as rl


def brute_force_energy(w, x, gamma, scale):
    """Eq. 12 on every replica plus Eq. 15's coupling, summed path by path: replicas 0..k carry
    spins j0..jk, J = gamma^(K-1-k) w(j0,j1) ... w(j_{k-1},j_k) / scale^k, for k = 1..K-1."""
    n, replicas = x.shape
    energy = sum(w[i, j] * x[i, r] * x[j, r] for r in range(replicas) for i in range(n) for j in range(i + 1, n))
    for k in range(1, replicas):
        for path in itertools.product(range(n), repeat=k + 1):
            weight = np.prod([w[path[m], path[m + 1]] / scale for m in range(k)])
            energy += gamma ** (replicas - 1 - k) * weight * np.prod([x[path[m], m] for m in range(k + 1)])
    return energy


def small_graph():
    graph = nx.Graph()
    for u, v, weight in [(0, 1, 1.0), (1, 2, -0.5), (2, 3, 2.0), (3, 0, 1.5), (0, 2, 0.7), (3, 4, -1.0)]:
        graph.add_edge(u, v, weight=weight)
    return graph


@pytest.mark.parametrize("normalization", ["none", "spectral_radius", "max_degree", "custom"])
def test_energy_is_the_sum_over_paths_and_the_gradient_its_derivative(normalization):
    graph = small_graph()
    w = nx.to_numpy_array(graph, nodelist=range(5))
    hamiltonian = core.ReplicaHamiltonian(graph, gamma=0.8, normalization=normalization, custom_scale=2.5)
    expected_scale = {"none": 1.0, "spectral_radius": np.abs(np.linalg.eigvalsh(w)).max(),
                      "max_degree": np.abs(w).sum(axis=1).max(), "custom": 2.5}[normalization]
    assert hamiltonian.scale == pytest.approx(expected_scale, rel=1e-6)
    rng = np.random.default_rng(4)
    x = rng.uniform(-1, 1, size=(5, 3))
    energy, gradient = hamiltonian.energy_and_gradient(x)
    assert energy == pytest.approx(brute_force_energy(w, x, 0.8, hamiltonian.scale), rel=1e-12)
    assert hamiltonian.energy(x) == energy
    # H is affine in each single spin (no self-loops, one replica per factor): central differences are exact.
    step = 1e-3
    numeric = np.zeros_like(x)
    for index in np.ndindex(*x.shape):
        up, down = x.copy(), x.copy()
        up[index] += step
        down[index] -= step
        numeric[index] = (hamiltonian.energy(up) - hamiltonian.energy(down)) / (2 * step)
    np.testing.assert_allclose(gradient, numeric, rtol=1e-8, atol=1e-10)
    assert gradient.shape == x.shape


def test_one_replica_is_the_ising_energy_and_rl_exports_it():
    graph = small_graph()
    w = nx.to_numpy_array(graph, nodelist=range(5))
    spins = np.array([[1.0], [-1.0], [1.0], [-1.0], [1.0]])
    assert rl.ReplicaHamiltonian is core.ReplicaHamiltonian
    hamiltonian = rl.ReplicaHamiltonian(graph)
    assert hamiltonian.energy(spins) == pytest.approx(0.5 * spins[:, 0] @ w @ spins[:, 0])
    assert hamiltonian.vertex_count == 5
    # The same graph as an edge array, C-ordered or Fortran-ordered spins alike.
    from_edges = core.ReplicaHamiltonian(np.array([(u, v, d) for u, v, d in graph.edges(data="weight")]))
    x = np.random.default_rng(0).uniform(-1, 1, (5, 4))
    assert from_edges.energy(x) == pytest.approx(hamiltonian.energy(np.asfortranarray(x)), rel=1e-14)


def test_errors_name_the_field():
    hamiltonian = core.ReplicaHamiltonian(small_graph())
    with pytest.raises(ValueError, match="kspin: energy: spins must have N = 5 rows, got 4"):
        hamiltonian.energy(np.zeros((4, 2)))
    with pytest.raises(ValueError, match="kspin: energy: .*NaN or Inf"):
        hamiltonian.energy(np.full((5, 2), np.nan))
    with pytest.raises(ValueError, match="spins must be 2-D, got shape \\(5,\\)"):
        hamiltonian.energy(np.zeros(5))
    with pytest.raises(TypeError, match="spins must hold real numbers, got dtype complex128"):
        hamiltonian.energy_and_gradient(np.zeros((5, 2), dtype=complex))
    with pytest.raises(ValueError, match="kspin: energy_with_gradient: spins must have K >= 1 columns"):
        hamiltonian.energy_and_gradient(np.zeros((5, 0)))
    with pytest.raises(ValueError, match="kspin: GraphCouplingParameters: gamma must lie in \\(0, 1\\]"):
        core.ReplicaHamiltonian(small_graph(), gamma=2)
    with pytest.raises(ValueError, match="normalization must be one of 'none', 'max_degree'"):
        core.ReplicaHamiltonian(small_graph(), normalization="l2")
    with pytest.raises(ValueError, match="kspin: GraphReplicaTensor: the graph has no edges"):
        core.ReplicaHamiltonian(np.zeros((0, 3)), vertex_count=3)
    with pytest.raises(ValueError, match="kspin: GraphCouplingParameters: custom_scale must be finite and > 0"):
        core.ReplicaHamiltonian(small_graph(), normalization="custom", custom_scale=0)
