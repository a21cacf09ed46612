"""kspin: the K-spin Hamiltonian library's one-call entry points for Python.

- ``kspin.tnco``: contraction paths and sliced plans (``plan``, ``einsum_path``, ``PathOptimizer``
  for opt_einsum and cotengra);
- ``kspin.maxcut``: Max-Cut of a graph (``solve``) and QUBO (``solve_qubo``);
- ``kspin.rl``: the H-term of Eq. 5 for agents written elsewhere (``hterm_weights``);
- ``kspin.core``: the engine's energy and gradient of a graph replica Hamiltonian (Eq. 15).

Every search runs with the GIL released and stops with KeyboardInterrupt on Ctrl-C. Bad input
raises ValueError or TypeError with the library's message.
"""

from . import core, maxcut, rl, tnco

__all__ = ["core", "maxcut", "rl", "tnco"]
__version__ = "0.1.0"
