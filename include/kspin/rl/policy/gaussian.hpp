// kspin/rl/policy/gaussian.hpp - the diagonal Gaussian policy of PPO: a network gives the mean
// mu_theta(s), a state-independent vector gives log sigma (CleanRL / the PPO reference
// implementations' "logstd" parameter).
//
// Batches are column-major: mean and actions are A x B, one column per sample.
//     log pi(a | s) = -sum_i [ (a_i - mu_i)^2 / (2 sigma_i^2) + log sigma_i + log(2 pi) / 2 ]
//     entropy      =  sum_i log sigma_i + A (1 + log(2 pi)) / 2      (d/d log sigma_i = 1)
// For a loss  sum_b w_b log pi(a_b | s_b)  (w_b: dLoss/dlog pi of sample b):
//     d/d mu_b        = w_b (a_b - mu_b) / sigma^2
//     d/d log sigma_i = sum_b w_b ((a_ib - mu_ib)^2 / sigma_i^2 - 1)
// The same formulas with a fixed sigma = delta give the Gaussian around a deterministic action
// of Eq. 29 (kspin/rl/policy/deterministic.hpp).
#pragma once

#include "kspin/rl/common.hpp"
#include "kspin/rl/nn/mlp.hpp"
#include "kspin/rl/random.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>

namespace kspin::rl {

namespace detail {
template <class M, class L, class A>
void validate_gaussian_batch(const Eigen::MatrixBase<M>& mean, const Eigen::MatrixBase<L>& log_std,
                             const Eigen::MatrixBase<A>& actions, const char* where) {
  require(log_std.cols() == 1 && log_std.rows() == mean.rows(), where, "log_std must have ", mean.rows(),
          " entries (one per action dimension), got ", log_std.rows(), " x ", log_std.cols());
  require(actions.rows() == mean.rows() && actions.cols() == mean.cols(), where, "actions must be ", mean.rows(), " x ",
          mean.cols(), " like mean, got ", actions.rows(), " x ", actions.cols());
  require_finite(mean, where, "mean");
  require_finite(log_std, where, "log_std");
  require_finite(actions, where, "actions");
}
}  // namespace detail

// log pi(a_b | mu_b, sigma) for every column b, written into log_prob (B entries).
template <class M, class L, class A>
void diagonal_gaussian_log_prob(const Eigen::MatrixBase<M>& mean, const Eigen::MatrixBase<L>& log_std,
                                const Eigen::MatrixBase<A>& actions, OutVector<typename M::Scalar> log_prob) {
  using S = typename M::Scalar;
  constexpr const char* where = "diagonal_gaussian_log_prob";
  detail::validate_gaussian_batch(mean, log_std, actions, where);
  detail::require(log_prob.size() == mean.cols(), where, "log_prob must have ", mean.cols(), " entries, got ",
                  log_prob.size());
  const S constant = log_std.sum() + static_cast<S>(0.5 * std::log(2.0 * std::numbers::pi)) * static_cast<S>(mean.rows());
  for (Index b = 0; b < mean.cols(); ++b) {
    S quadratic = 0;
    for (Index i = 0; i < mean.rows(); ++i) {
      const S z = (actions(i, b) - mean(i, b)) * std::exp(-log_std(i));
      quadratic += z * z;
    }
    log_prob[b] = -S(0.5) * quadratic - constant;
  }
}

template <class L> typename L::Scalar diagonal_gaussian_entropy(const Eigen::MatrixBase<L>& log_std) {
  using S = typename L::Scalar;
  detail::require(log_std.cols() == 1 && log_std.rows() >= 1, "diagonal_gaussian_entropy",
                  "log_std must be a non-empty vector");
  detail::require_finite(log_std, "diagonal_gaussian_entropy", "log_std");
  return log_std.sum() + static_cast<S>(0.5 * (1.0 + std::log(2.0 * std::numbers::pi))) * static_cast<S>(log_std.rows());
}

// The gradient of sum_b weights_b log pi(a_b | mu_b, sigma): WRITES d_mean (A x B) and d_log_std (A).
template <class M, class L, class A, class W>
void diagonal_gaussian_log_prob_gradient(const Eigen::MatrixBase<M>& mean, const Eigen::MatrixBase<L>& log_std,
                                         const Eigen::MatrixBase<A>& actions, const Eigen::MatrixBase<W>& weights,
                                         OutMatrix<typename M::Scalar> d_mean, OutVector<typename M::Scalar> d_log_std) {
  using S = typename M::Scalar;
  constexpr const char* where = "diagonal_gaussian_log_prob_gradient";
  detail::validate_gaussian_batch(mean, log_std, actions, where);
  detail::require(weights.cols() == 1 && weights.rows() == mean.cols(), where, "weights must have ", mean.cols(),
                  " entries (one per sample), got ", weights.rows(), " x ", weights.cols());
  detail::require_finite(weights, where, "weights");
  detail::require(d_mean.rows() == mean.rows() && d_mean.cols() == mean.cols(), where, "d_mean must be ", mean.rows(),
                  " x ", mean.cols());
  detail::require(d_log_std.size() == mean.rows(), where, "d_log_std must have ", mean.rows(), " entries");
  d_log_std.setZero();
  for (Index b = 0; b < mean.cols(); ++b) {
    for (Index i = 0; i < mean.rows(); ++i) {
      const S inverse_variance = std::exp(S(-2) * log_std(i));
      const S difference = actions(i, b) - mean(i, b);
      d_mean(i, b) = weights[b] * difference * inverse_variance;
      d_log_std[i] += weights[b] * (difference * difference * inverse_variance - S(1));
    }
  }
}

// a_b = mu_b + sigma .* z_b with z_b standard normal from rng (column by column, row by row).
template <class M, class L>
void sample_diagonal_gaussian(const Eigen::MatrixBase<M>& mean, const Eigen::MatrixBase<L>& log_std, Rng& rng,
                              OutMatrix<typename M::Scalar> actions) {
  using S = typename M::Scalar;
  constexpr const char* where = "sample_diagonal_gaussian";
  detail::validate_gaussian_batch(mean, log_std, mean, where);
  detail::require(actions.rows() == mean.rows() && actions.cols() == mean.cols(), where, "actions must be ",
                  mean.rows(), " x ", mean.cols());
  for (Index b = 0; b < mean.cols(); ++b)
    for (Index i = 0; i < mean.rows(); ++i)
      actions(i, b) = mean(i, b) + std::exp(log_std(i)) * static_cast<S>(standard_normal(rng));
}

// ---------------------------------------------------------------- the policy
template <class S = double> struct GaussianPolicy {
  Mlp<S> mean_network;  // observations -> mean (identity output)
  Vector<S> log_std;    // one per action dimension, independent of the state
};

// The gradient of a loss with respect to both parts of a GaussianPolicy.
template <class S = double> struct GaussianPolicyGradient {
  Vector<S> mean_network;
  Vector<S> log_std;
};

// A policy with an orthogonally initialized mean network (hidden gain sqrt(2), output gain 0.01,
// the PPO reference implementations' choice) and log sigma = initial_log_std everywhere.
template <class S = double>
GaussianPolicy<S> make_gaussian_policy(const MlpArchitecture& architecture, std::uint64_t seed,
                                       double initial_log_std = 0.0) {
  detail::require(std::isfinite(initial_log_std), "make_gaussian_policy", "initial_log_std must be finite");
  GaussianPolicy<S> policy{make_mlp<S>(architecture), Vector<S>::Constant(architecture.outputs, static_cast<S>(initial_log_std))};
  initialize_orthogonal(policy.mean_network, seed, std::sqrt(2.0), 0.01);
  return policy;
}

template <class S> GaussianPolicyGradient<S> zero_gradient(const GaussianPolicy<S>& policy) {
  return {Vector<S>::Zero(policy.mean_network.parameter_count()), Vector<S>::Zero(policy.log_std.size())};
}

// Workspace of one policy evaluation (the network's and the per-sample buffers).
template <class S = double> struct GaussianPolicyWorkspace {
  MlpWorkspace<S> network;
  Matrix<S> d_mean;
  Vector<S> d_log_std;
};

// The means mu_theta(s_b) of a batch of observations (a view into the workspace).
template <class S>
Eigen::Ref<const Matrix<S>> policy_mean(const GaussianPolicy<S>& policy, GaussianPolicyWorkspace<S>& ws,
                                        const InMatrix<S>& observations) {
  return forward(policy.mean_network, ws.network, observations);
}

// After policy_mean() on the batch: ADDS the gradient of sum_b weights_b log pi(a_b | s_b) with
// respect to the network's parameters and log sigma into `gradient`.
template <class S>
void accumulate_log_prob_gradient(const GaussianPolicy<S>& policy, GaussianPolicyWorkspace<S>& ws,
                                  const InMatrix<S>& actions, const InVector<S>& weights,
                                  GaussianPolicyGradient<S>& gradient) {
  constexpr const char* where = "accumulate_log_prob_gradient";
  detail::require(ws.network.batch >= 1, where, "call policy_mean with this workspace first");
  detail::require(gradient.mean_network.size() == policy.mean_network.parameter_count() &&
                      gradient.log_std.size() == policy.log_std.size(),
                  where, "gradient does not match the policy (use zero_gradient(policy))");
  const Index batch = ws.network.batch;
  const Eigen::Block<Matrix<S>, Eigen::Dynamic, Eigen::Dynamic, true> mean =
      ws.network.activations.back().leftCols(batch);
  if (ws.d_mean.rows() != mean.rows() || ws.d_mean.cols() < batch) ws.d_mean.resize(mean.rows(), batch);
  if (ws.d_log_std.size() != mean.rows()) ws.d_log_std.resize(mean.rows());
  Eigen::Block<Matrix<S>, Eigen::Dynamic, Eigen::Dynamic, true> d_mean = ws.d_mean.leftCols(batch);
  diagonal_gaussian_log_prob_gradient(mean, policy.log_std, actions, weights, d_mean, ws.d_log_std);
  gradient.log_std += ws.d_log_std;
  backward(policy.mean_network, ws.network, d_mean, gradient.mean_network);
}

}  // namespace kspin::rl
