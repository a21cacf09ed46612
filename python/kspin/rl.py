"""The H-term of "Stationary Deep RL with Quantum K-spin Hamiltonian Regularization" (Sec. 3.2,
Eq. 5) for agents written elsewhere (PyTorch, JAX, numpy), through kspin's estimator
(kspin/core/estimator.hpp, kspin/rl/hterm/h_gradient.hpp).

With N' segments of K steps, rewards R^i_k and scores s^i_j = grad log pi(a^i_j | s^i_j), Eq. 5 is
    grad H^ = -(1/N') sum_i sum_k gamma^k R^i_k sum_{j<=k} s^i_j = sum_{i,j} c^i_j s^i_j / lam,
    c^i_j = -lam (1/N') sum_{k>=j} gamma^k R^i_k      (the discount runs from the segment start).
``hterm_weights`` returns c: an agent that minimizes its loss adds ``(c * logp).sum()`` (c held
constant, logp the log-probabilities of the same steps), whose gradient is lam grad H^: the actor
maximizes J - lam H (Eq. 6).

The engine's energy and gradient of a graph replica Hamiltonian (Eq. 15) on numpy arrays is
``ReplicaHamiltonian`` (kspin.core's, also here).
"""

from . import _checks, _kspin
from .core import ReplicaHamiltonian

__all__ = ["hterm_weights", "ReplicaHamiltonian"]


def hterm_weights(rewards, gamma, *, segment_length=None, lam=1.0, correction="none", log_probs=None,
                  behaviour_log_probs=None, ratio_clip=1.0):
    """The per-step coefficients c of Eq. 5 (see the module): lam grad H^ = sum_t c_t grad log pi(a_t | s_t).

    rewards: an (N', K) array, row i the K rewards of segment i; or 1-D, N' K steps of segments
    of segment_length = K laid end to end. gamma: the discount, in (0, 1]. lam: the H-term's
    weight lambda (> 0; 1 gives grad H^ itself). correction: 'none' (the paper's literal Eq. 5)
    or 'clipped_importance' (segments of an older behaviour policy mu: reward k of a segment is
    weighted by prod_{m<=k} min(ratio_clip, pi(a_m|s_m) / mu(a_m|s_m)), from log_probs under the
    current policy and behaviour_log_probs under mu, both of the rewards' shape).
    Returns c, float64, of the rewards' shape (step t of c goes with step t of rewards).
    """
    array = _checks.real_array(rewards, "rewards", ndim=(1, 2))
    if array.ndim == 1:
        if segment_length is None:
            raise ValueError("1-D rewards need segment_length (K, the steps of a segment)")
        k = _checks.integer(segment_length, "segment_length", low=1)
        if array.size % k != 0:
            raise ValueError(f"segment_length {k} does not divide the {array.size} rewards")
        segments = array.reshape(-1, k)
    else:
        if segment_length is not None and segment_length != array.shape[1]:
            raise ValueError(f"segment_length {segment_length} differs from the rewards' K = {array.shape[1]} columns")
        segments = array
    _checks.choice(correction, "correction", ("none", "clipped_importance"))
    if correction == "none" and (log_probs is not None or behaviour_log_probs is not None):
        raise ValueError("log_probs and behaviour_log_probs are for correction='clipped_importance'")

    def matching(values, name):
        if values is None:
            return None
        values = _checks.real_array(values, name)
        if values.shape != array.shape:
            raise ValueError(f"{name} must have the rewards' shape {array.shape}, got {values.shape}")
        return values.reshape(segments.shape).T  # K x N', the estimator's layout (no copy when C-ordered)

    weights = _kspin.hterm_weights(segments.T, _checks.real(gamma, "gamma"), _checks.real(lam, "lam"), correction,
                                   _checks.real(ratio_clip, "ratio_clip"), matching(log_probs, "log_probs"),
                                   matching(behaviour_log_probs, "behaviour_log_probs"))
    return weights.reshape(array.shape)
