"""kspin.rl.hterm_weights: sum_t c_t grad log pi_t equals the literal Eq. 5 (a brute-force numpy sum
over stored scores; torch autograd of the literal Eq. 5 on a small policy when torch is there),
with and without the off-policy correction, and the error paths."""

import numpy as np
import pytest

import kspin.rl as rl


def literal_eq5(rewards, scores, gamma):
    """Eq. 5 as printed: -(1/N') sum_i sum_k gamma^k R^i_k sum_{j<=k} s^i_j, scores (N', K, d)."""
    segments, steps = rewards.shape
    total = np.zeros(scores.shape[2])
    for i in range(segments):
        for k in range(steps):
            path_score = sum(scores[i, j] for j in range(k + 1))  # grad log [pi(mu_0) ... pi(mu_k)]
            total += gamma**k * rewards[i, k] * path_score
    return -total / segments


def clipped_rewards(rewards, log_probs, behaviour_log_probs, clip):
    """R^i_k times prod_{m<=k} min(clip, pi / mu) (kspin/rl/hterm/h_gradient.hpp)."""
    ratios = np.minimum(clip, np.exp(log_probs - behaviour_log_probs))
    return rewards * np.cumprod(ratios, axis=1)


@pytest.mark.parametrize("segments,steps,gamma", [(1, 1, 1.0), (5, 4, 0.99), (8, 16, 0.9)])
def test_weights_times_scores_equal_the_literal_eq5(segments, steps, gamma):
    rng = np.random.default_rng(segments * steps)
    rewards = rng.standard_normal((segments, steps))
    scores = rng.standard_normal((segments, steps, 3))
    c = rl.hterm_weights(rewards, gamma)
    assert c.shape == rewards.shape and c.dtype == np.float64
    np.testing.assert_allclose(np.einsum("ij,ijd->d", c, scores), literal_eq5(rewards, scores, gamma), rtol=1e-12, atol=1e-14)
    # lam scales the H-term: c = lam * (grad H^ coefficients).
    np.testing.assert_allclose(rl.hterm_weights(rewards, gamma, lam=0.125), 0.125 * c, rtol=1e-15)
    # 1-D rewards: segments of segment_length steps end to end, c of the same 1-D layout.
    flat = rl.hterm_weights(rewards.ravel(), gamma, segment_length=steps)
    np.testing.assert_array_equal(flat, c.ravel())
    # Any real dtype and layout: float32 and Fortran-ordered rewards give the same numbers.
    np.testing.assert_allclose(rl.hterm_weights(np.asfortranarray(rewards.astype(np.float32)), gamma),
                               rl.hterm_weights(rewards.astype(np.float32).astype(np.float64), gamma), rtol=1e-15)


def test_clipped_importance_equals_the_literal_eq5_of_weighted_rewards():
    rng = np.random.default_rng(1)
    rewards = rng.standard_normal((6, 5))
    scores = rng.standard_normal((6, 5, 2))
    log_probs = rng.normal(-1, 0.3, rewards.shape)
    behaviour = rng.normal(-1, 0.3, rewards.shape)
    for clip in (1.0, 2.0, 100.0):
        c = rl.hterm_weights(rewards, 0.95, correction="clipped_importance", log_probs=log_probs,
                             behaviour_log_probs=behaviour, ratio_clip=clip)
        expected = literal_eq5(clipped_rewards(rewards, log_probs, behaviour, clip), scores, 0.95)
        np.testing.assert_allclose(np.einsum("ij,ijd->d", c, scores), expected, rtol=1e-12)
    # On-policy (pi = mu) it is the plain Eq. 5.
    on_policy = rl.hterm_weights(rewards, 0.95, correction="clipped_importance", log_probs=log_probs,
                                 behaviour_log_probs=log_probs)
    np.testing.assert_allclose(on_policy, rl.hterm_weights(rewards, 0.95), rtol=1e-14)


def test_torch_agent_loss_gradient_equals_autograd_of_the_literal_eq5():
    torch = pytest.importorskip("torch", reason="torch is not installed (Debian: python3-torch); "
                                                "the numpy checks above test the same identity")
    torch.manual_seed(0)
    segments, steps, features, actions, gamma = 4, 6, 5, 3, 0.97
    policy = torch.nn.Sequential(torch.nn.Linear(features, 8), torch.nn.Tanh(), torch.nn.Linear(8, actions)).double()
    states = torch.randn(segments, steps, features, dtype=torch.float64)
    with torch.no_grad():
        taken = torch.distributions.Categorical(logits=policy(states)).sample()
    rewards = torch.randn(segments, steps, dtype=torch.float64)

    def log_probs():
        return torch.distributions.Categorical(logits=policy(states)).log_prob(taken)  # (N', K)

    def gradient(loss):
        policy.zero_grad()
        loss.backward()
        return torch.cat([p.grad.flatten() for p in policy.parameters()])

    # The literal Eq. 5: grad H^ = -(1/N') sum_i sum_k gamma^k R_k grad log [pi(mu_0) ... pi(mu_k)].
    logp = log_probs()
    discount = gamma ** torch.arange(steps, dtype=torch.float64)
    literal = -(discount * rewards * torch.cumsum(logp, dim=1)).sum() / segments
    expected = gradient(literal)
    c = torch.from_numpy(rl.hterm_weights(rewards.numpy(), gamma))
    got = gradient((c * log_probs()).sum())
    torch.testing.assert_close(got, expected, rtol=1e-10, atol=1e-12)


def test_errors_name_the_field():
    rewards = np.ones((2, 3))
    with pytest.raises(ValueError, match="kspin: hamiltonian_step_weights: gamma must lie in \\(0, 1\\]"):
        rl.hterm_weights(rewards, 0.0)
    with pytest.raises(ValueError, match="kspin: hamiltonian_step_weights: rewards contains NaN or Inf"):
        rl.hterm_weights(np.array([[1.0, np.nan]]), 0.9)
    with pytest.raises(ValueError, match="kspin: HTermParameters: lambda must be finite and > 0"):
        rl.hterm_weights(rewards, 0.9, lam=0)
    with pytest.raises(ValueError, match="kspin: HTermParameters: ratio_clip must be finite and > 0"):
        rl.hterm_weights(rewards, 0.9, ratio_clip=-1)
    with pytest.raises(ValueError, match="rewards must be 1-D or 2-D, got shape \\(1, 2, 3\\)"):
        rl.hterm_weights(np.ones((1, 2, 3)), 0.9)
    with pytest.raises(ValueError, match="kspin: hamiltonian_step_weights: rewards must have K >= 1 rows"):
        rl.hterm_weights(np.ones((2, 0)), 0.9)
    with pytest.raises(ValueError, match="kspin: hamiltonian_step_weights: rewards must have N' >= 1 columns"):
        rl.hterm_weights(np.ones((0, 3)), 0.9)
    with pytest.raises(TypeError, match="rewards must hold real numbers, got dtype <U1"):
        rl.hterm_weights(np.array([["a"]]), 0.9)
    with pytest.raises(TypeError, match="gamma must be a real number"):
        rl.hterm_weights(rewards, "0.9")
    with pytest.raises(ValueError, match="1-D rewards need segment_length"):
        rl.hterm_weights(np.ones(6), 0.9)
    with pytest.raises(ValueError, match="segment_length 4 does not divide the 6 rewards"):
        rl.hterm_weights(np.ones(6), 0.9, segment_length=4)
    with pytest.raises(ValueError, match="segment_length 2 differs from the rewards' K = 3"):
        rl.hterm_weights(rewards, 0.9, segment_length=2)
    with pytest.raises(ValueError, match="correction must be one of 'none', 'clipped_importance'"):
        rl.hterm_weights(rewards, 0.9, correction="retrace")
    with pytest.raises(ValueError, match="correction 'clipped_importance' needs log_probs and behaviour_log_probs"):
        rl.hterm_weights(rewards, 0.9, correction="clipped_importance", log_probs=np.zeros((2, 3)))
    with pytest.raises(ValueError, match="are for correction='clipped_importance'"):
        rl.hterm_weights(rewards, 0.9, log_probs=np.zeros((2, 3)))
    with pytest.raises(ValueError, match="log_probs must have the rewards' shape \\(2, 3\\), got \\(3, 2\\)"):
        rl.hterm_weights(rewards, 0.9, correction="clipped_importance", log_probs=np.zeros((3, 2)),
                         behaviour_log_probs=np.zeros((2, 3)))
    with pytest.raises(ValueError, match="kspin: kspin.rl.hterm_weights: behaviour_log_probs contains NaN or Inf"):
        rl.hterm_weights(rewards, 0.9, correction="clipped_importance", log_probs=np.zeros((2, 3)),
                         behaviour_log_probs=np.full((2, 3), np.nan))
