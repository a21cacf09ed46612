"""The engine (kspin/core/hamiltonian.hpp) on numpy arrays: the energy and gradient of the K-spin
Hamiltonian of a graph's replicas (Eq. 12-15), as the Max-Cut solver minimizes it
(kspin/maxcut/replica.hpp, without its annealing entropy term):
    H(x^1..x^K) = sum_k sum_{i<j} w_ij x^k_i x^k_j + sum_paths J x^1_{i1} ... x^k_{ik},
    J_{i1..ik} = gamma^(K-k) w(i1,i2) ... w(i_{k-1},i_k) / s^(k-1),
for relaxed spins x (an N x K array, column k = replica k) and the scale s of `normalization`.
"""

import numpy as np

from . import _checks, _kspin

__all__ = ["ReplicaHamiltonian"]

NORMALIZATIONS = ("none", "max_degree", "spectral_radius", "custom")


class ReplicaHamiltonian:
    """Eq. 15's Hamiltonian of a graph (any form kspin.maxcut.solve takes: networkx, scipy.sparse,
    an (i, j, w) edge array, a file). gamma in (0, 1]; normalization of the coupling: 'none' (the
    paper's literal J), 'max_degree', 'spectral_radius' (the solver's default) or 'custom'
    (divide by custom_scale)."""

    def __init__(self, graph, *, gamma=0.9, normalization="spectral_radius", custom_scale=1.0, vertex_count=None,
                 format="gset"):
        from .maxcut import _graph

        kspin_graph, self.nodes = _graph(graph, vertex_count, format)
        _checks.choice(normalization, "normalization", NORMALIZATIONS)
        self._engine = _kspin.ReplicaHamiltonian(kspin_graph, _checks.real(gamma, "gamma"), normalization,
                                                 _checks.real(custom_scale, "custom_scale"))

    @property
    def vertex_count(self):
        return self._engine.size

    @property
    def scale(self):
        """The s that divides every edge weight of the coupling (1 for 'none')."""
        return self._engine.scale

    def _spins(self, spins):
        x = _checks.real_array(spins, "spins", ndim=2)
        return np.asfortranarray(x)

    def energy(self, spins):
        """H(spins), spins N x K (ValueError for another N, K < 1, NaN or Inf)."""
        return self._engine.energy(self._spins(spins))

    def energy_and_gradient(self, spins):
        """(H(spins), dH/dspins), the gradient N x K."""
        return self._engine.energy_and_gradient(self._spins(spins))
