// kspin/rl/hterm/h_gradient.hpp - the H-term's gradient for an actor (Sec. 3.2, Eq. 5-6, 29):
// the glue between a segment batch from D2, core's estimator and a policy's backward pass.
//
// The actor maximizes J - lambda H (Eq. 6), i.e. minimizes  -J + lambda H. With the step weights
// w^i_j = (1/N') sum_{k>=j} gamma^k R(mu^i_k) of kspin/core/estimator.hpp,
//     grad H^ = -sum_{i,j} w^i_j grad log pi(a^i_j | s^i_j)          (Eq. 5)
// so lambda grad H^ is the gradient of  sum_{i,j} (-lambda w^i_j) log pi(a^i_j | s^i_j): one
// weighted log-probability backward pass over the K N' steps of the batch. These functions ADD
// lambda grad H^ into the actor's loss gradient (the direction an Adam step descends).
// For a deterministic actor, log pi is that of N(a; mu_theta(s), delta^2 I) (Eq. 29).
//
// Off-policy correction. Eq. 5 averages over segments drawn from pi_theta, but D2 holds segments
// of older policies mu. With OffPolicyCorrection::clipped_importance each reward R(mu^i_k) is
// weighted by the per-decision ratio c^i_k = prod_{m<=k} min(ratio_clip, pi(a^i_m|s^i_m) /
// mu(a^i_m|s^i_m)) (term k of Eq. 5 depends on the segment's first k+1 steps only), which is
// exact importance sampling when no ratio is clipped; the ratios are held constant in the
// gradient. OffPolicyCorrection::none is the paper's literal Eq. 5.
#pragma once

#include "kspin/core/estimator.hpp"
#include "kspin/rl/common.hpp"
#include "kspin/rl/hterm/segment_buffer.hpp"
#include "kspin/rl/policy/deterministic.hpp"
#include "kspin/rl/policy/gaussian.hpp"

#include <algorithm>
#include <cmath>

namespace kspin::rl {

enum class OffPolicyCorrection { none, clipped_importance };

// Everything about an agent's H-term (Sec. 3.2): whether it acts, its estimator (Eq. 5) and the
// segment buffer D2 it draws from. Its discount is the agent's own gamma (Table 4 gives the same
// value to both), so it has none of its own. The defaults are the setting that does not collapse
// training on the MuJoCo tasks (recommended_for_ppo, off until `enabled`); the paper's literal
// setting, which does (bench/README.md, the MuJoCo study), is paper_literal().
struct HTermParameters {
  bool enabled = false;        // add lambda grad H^ to the actor's gradient (config key use_h_term)
  double lambda = 0.01;        // importance of the H-term, > 0 (h_lambda; Table 4: 2^-3)
  Index segments_per_update = 32;  // N' segments drawn from D2 per update, >= 1 (h_segments)
  double delta = 0.1;          // std of Eq. 29's Gaussian around a deterministic action, > 0 (h_delta)
  OffPolicyCorrection correction = OffPolicyCorrection::clipped_importance;  // h_correction
  double ratio_clip = 1.0;     // c-bar of clipped_importance, > 0 (h_ratio_clip)
  // D2 (segment_* keys): K = 16 steps a segment (Table 4), the 1000 most recent (Sec. 4), rewards
  // standardized by their running mean and std.
  SegmentBufferParameters buffer = recommended_buffer();

  static SegmentBufferParameters recommended_buffer() {
    SegmentBufferParameters b;
    b.reward_normalization = RewardNormalization::running_standardize;
    return b;
  }
  // PPO+H as recommended (bench/configs/mujoco-ppo+h.cfg): lambda 0.01, clipped importance
  // weights, standardized segment rewards; enabled.
  static HTermParameters recommended_for_ppo() {
    HTermParameters h;
    h.enabled = true;
    return h;
  }
  // DDPG+H as recommended (bench/configs/mujoco-ddpg+h-small.cfg, harmless on Pendulum): the
  // paper's lambda 2^-3 with clipped importance weights on raw segment rewards; enabled.
  static HTermParameters recommended_for_ddpg() {
    HTermParameters h = recommended_for_ppo();
    h.lambda = 0.125;
    h.buffer.reward_normalization = RewardNormalization::none;
    return h;
  }
  // The paper's literal H-term (Table 4, Sec. 4, Eq. 5): lambda 2^-3, K = 16, the 1000 most
  // recent segments, raw rewards, no off-policy correction; enabled.
  static HTermParameters paper_literal() {
    HTermParameters h = recommended_for_ppo();
    h.lambda = 0.125;
    h.correction = OffPolicyCorrection::none;
    h.buffer.reward_normalization = RewardNormalization::none;
    return h;
  }

  void validate() const {
    constexpr const char* where = "HTermParameters";
    detail::require(std::isfinite(lambda) && lambda > 0, where, "lambda must be finite and > 0");
    detail::require(segments_per_update >= 1, where, "segments_per_update must be >= 1, got ", segments_per_update);
    detail::require(std::isfinite(delta) && delta > 0, where, "delta must be finite and > 0");
    detail::require(std::isfinite(ratio_clip) && ratio_clip > 0, where, "ratio_clip must be finite and > 0");
    detail::validate_nested(buffer, where, "buffer");
  }
};

// The Monte Carlo H^ itself: -(1/N') sum_i sum_k gamma^k R(mu^i_k), for logging (Fig. 6).
inline double segment_energy(const SegmentBatch& batch, double gamma) {
  const Matrix<double> weights = hamiltonian_step_weights(batch.rewards, gamma);
  return -weights.row(0).sum();
}

// The rewards Eq. 5 is applied to: the batch's, times the per-decision clipped importance weights
// c^i_k when the correction is on. current_log_probs: log pi(a | s) of every step (K N', column order).
inline Matrix<double> corrected_segment_rewards(const SegmentBatch& batch, const HTermParameters& parameters,
                                                const InVector<double>& current_log_probs) {
  parameters.validate();
  if (parameters.correction == OffPolicyCorrection::none) return batch.rewards;
  constexpr const char* where = "corrected_segment_rewards";
  const Index k = batch.rewards.rows();
  detail::require(batch.log_probs.rows() == k && batch.log_probs.cols() == batch.rewards.cols(), where,
                  "the batch has no behaviour log-probabilities of its shape");
  detail::require(current_log_probs.size() == batch.rewards.size(), where, "current_log_probs must have ",
                  batch.rewards.size(), " entries");
  Matrix<double> rewards = batch.rewards;
  for (Index i = 0; i < rewards.cols(); ++i) {
    double weight = 1;
    for (Index j = 0; j < k; ++j) {
      weight *= std::min(parameters.ratio_clip, std::exp(current_log_probs[i * k + j] - batch.log_probs(j, i)));
      rewards(j, i) *= weight;
    }
  }
  return rewards;
}

namespace detail {
// -lambda w^i_j flattened in the batch's column order (i K + j).
inline Vector<double> h_term_log_prob_weights(const Matrix<double>& rewards, const HTermParameters& parameters,
                                              double gamma) {
  const Matrix<double> weights = hamiltonian_step_weights(rewards, gamma);
  return -parameters.lambda * Eigen::Map<const Vector<double>>(weights.data(), weights.size());
}
}  // namespace detail

// ADDS lambda grad H^ (Eq. 5, discount `gamma`: the agent's) for a Gaussian policy into
// `gradient`. The weights of Eq. 5 are formed in double; a float policy receives the batch and the
// weights rounded to float.
template <class S>
void accumulate_h_term_gradient(const GaussianPolicy<S>& policy, GaussianPolicyWorkspace<S>& ws,
                                const SegmentBatch& batch, const HTermParameters& parameters, double gamma,
                                GaussianPolicyGradient<S>& gradient) {
  parameters.validate();
  detail::require(std::isfinite(gamma) && gamma > 0 && gamma <= 1, "accumulate_h_term_gradient", "gamma must lie in (0, 1]");
  const Matrix<S> observations = batch.observations.template cast<S>();
  const Matrix<S> actions = batch.actions.template cast<S>();
  const Eigen::Ref<const Matrix<S>> mean = policy_mean(policy, ws, observations);
  Vector<double> current(batch.rewards.size());
  if (parameters.correction != OffPolicyCorrection::none) {
    Vector<S> log_probs(batch.rewards.size());
    diagonal_gaussian_log_prob(mean, policy.log_std, actions, log_probs);
    current = log_probs.template cast<double>();
  }
  const Vector<S> weights =
      detail::h_term_log_prob_weights(corrected_segment_rewards(batch, parameters, current), parameters, gamma)
          .template cast<S>();
  accumulate_log_prob_gradient(policy, ws, actions, weights, gradient);
}

// ADDS lambda grad H^ for a deterministic actor with Eq. 29's pi~_{theta, delta} into `gradient`.
template <class S>
void accumulate_h_term_gradient(const DeterministicActor<S>& actor, DeterministicActorWorkspace<S>& ws,
                                const SegmentBatch& batch, const HTermParameters& parameters, double gamma,
                                OutVector<S> gradient) {
  parameters.validate();
  detail::require(std::isfinite(gamma) && gamma > 0 && gamma <= 1, "accumulate_h_term_gradient", "gamma must lie in (0, 1]");
  const Matrix<S> observations = batch.observations.template cast<S>();
  const Matrix<S> actions = batch.actions.template cast<S>();
  const Eigen::Ref<const Matrix<S>> mean = actor_actions(actor, ws, observations);
  Vector<double> current(batch.rewards.size());
  if (parameters.correction != OffPolicyCorrection::none) {
    Vector<S> log_probs(batch.rewards.size());
    diagonal_gaussian_log_prob(mean, Vector<S>::Constant(mean.rows(), static_cast<S>(std::log(parameters.delta))), actions,
                               log_probs);
    current = log_probs.template cast<double>();
  }
  const Vector<S> weights =
      detail::h_term_log_prob_weights(corrected_segment_rewards(batch, parameters, current), parameters, gamma)
          .template cast<S>();
  Matrix<S> d_mean(mean.rows(), mean.cols());
  fixed_std_log_prob_mean_gradient(mean, parameters.delta, actions, weights, d_mean);
  accumulate_actor_gradient(actor, ws, d_mean, gradient);
}

}  // namespace kspin::rl
