// kspin/core/estimator.hpp - the Monte Carlo Hamiltonian policy gradient (Theorem 1, Eq. 5).
//
// Given N' sampled segments mu^i_0..mu^i_{K-1} with per-step rewards R(mu^i_k) and per-step score
// vectors s^i_j = grad_theta log pi_theta(mu^i_j), Eq. 5 is
//     grad H^ = -(1/N') sum_i sum_k gamma^k R(mu^i_k) sum_{j<=k} s^i_j .
// Swapping the two inner sums gives the same number with each score used once:
//     grad H^ = -sum_i sum_j w^i_j s^i_j,   w^i_j = (1/N') sum_{k>=j} gamma^k R(mu^i_k),
// the within-segment discounted reward-to-go (discounted from the segment start, not from j).
// This costs O(N' K) score terms instead of the literal O(N' K (K+1) / 2).
//
// Sign: Eq. 5 (and Eq. 4) carry a minus sign: they are the gradient of
//     H(theta) = -E[ sum_k gamma^k R(mu_k) ],
// the Ising sign convention of Eq. 3 (low energy = high segment reward). An actor that
// maximizes J - lambda H (Eq. 6) therefore moves along -lambda * grad H^.
//
// Layout: rewards is K x N' (column i = segment i, row k = step k); scores is d x (K N') with
// column i*K + j holding s^i_j, i.e. the same (step, segment) order as rewards flattened
// column-major. The weights come back K x N' in that layout too.
#pragma once

#include "kspin/core/error.hpp"
#include "kspin/core/tensor.hpp"
#include "kspin/core/types.hpp"

#include <cmath>
#include <string>

namespace kspin {

namespace detail {
template <class R>
void validate_segment_rewards(const Eigen::MatrixBase<R>& rewards, double gamma, const char* where) {
  static_assert(RealSpinScalar<typename R::Scalar>, "kspin: rewards must be float or double");
  require(rewards.rows() >= 1, where, "rewards must have K >= 1 rows (steps per segment)");
  require(rewards.cols() >= 1, where, "rewards must have N' >= 1 columns (segments)");
  require_finite(rewards, where, "rewards");
  require_gamma(gamma, where);
}

template <class R, class G>
void validate_segment_scores(const Eigen::MatrixBase<R>& rewards, const Eigen::MatrixBase<G>& scores,
                             const char* where) {
  static_assert(std::same_as<typename R::Scalar, typename G::Scalar>,
                "kspin: rewards and scores must have the same Scalar");
  require(scores.rows() >= 1, where, "scores must have d >= 1 rows (the parameter dimension)");
  require(scores.cols() == rewards.rows() * rewards.cols(), where,
          "scores must have K * N' = ", rewards.rows() * rewards.cols(),
          " columns (one per step of every segment), got ", scores.cols());
  require_finite(scores, where, "scores");
}
}  // namespace detail

namespace detail {
template <class R> Matrix<typename R::Scalar> step_weights(const Eigen::MatrixBase<R>& rewards, double gamma) {
  using S = typename R::Scalar;
  const Index steps = rewards.rows();
  const Index segments = rewards.cols();
  Vector<S> discount(steps);
  for (Index k = 0; k < steps; ++k) discount[k] = static_cast<S>(std::pow(gamma, static_cast<double>(k)));
  const S inverse_count = S(1) / static_cast<S>(segments);
  Matrix<S> weights(steps, segments);
  for (Index i = 0; i < segments; ++i) {
    S to_go = 0;
    for (Index j = steps - 1; j >= 0; --j) {
      to_go += discount[j] * rewards(j, i);
      weights(j, i) = inverse_count * to_go;
    }
  }
  return weights;
}
}  // namespace detail

// w^i_j = (1/N') sum_{k>=j} gamma^k R(mu^i_k), K x N'. A caller with its own backprop forms the
// surrogate loss  l(theta) = -sum_{i,j} w^i_j log pi_theta(mu^i_j)  (w held constant); its gradient
// is exactly the estimate of hamiltonian_policy_gradient().
template <class R>
Matrix<typename R::Scalar> hamiltonian_step_weights(const Eigen::MatrixBase<R>& rewards, double gamma) {
  detail::validate_segment_rewards(rewards, gamma, "hamiltonian_step_weights");
  return detail::step_weights(rewards, gamma);
}

// ---------------------------------------------------------------- stored scores
// The estimate of Eq. 5 by reward-to-go with stored scores: -scores * vec(weights), one
// matrix-vector product that reads every score once.
template <class R, class G>
Vector<typename R::Scalar> hamiltonian_policy_gradient(const Eigen::MatrixBase<R>& rewards,
                                                       const Eigen::MatrixBase<G>& scores, double gamma) {
  using S = typename R::Scalar;
  detail::validate_segment_rewards(rewards, gamma, "hamiltonian_policy_gradient");
  detail::validate_segment_scores(rewards, scores, "hamiltonian_policy_gradient");
  const Matrix<S> weights = detail::step_weights(rewards, gamma);
  const Eigen::Map<const Vector<S>> flat(weights.data(), weights.size());
  Vector<S> result(scores.rows());
  result.noalias() = -(scores * flat);
  detail::require(result.allFinite(), "hamiltonian_policy_gradient",
                  "the estimate is not finite (rewards times scores overflowed)");
  return result;
}

// ---------------------------------------------------------------- scores computed on demand
// A score function writes s^i_j = grad_theta log pi_theta(mu^i_j) into `out` (size d):
//     void score(Index segment, Index step, VectorRef<S> out);
// This is the form in which Eq. 5's complexity is counted: the reward-to-go estimator calls it
// N' K times, the literal Eq. 5 N' K (K+1) / 2 times (once per factor of every
// grad log [pi(mu_0) ... pi(mu_k)]).
template <class F, class S>
concept ScoreFunction = requires(F& score, Index segment, Index step, VectorRef<S> out) { score(segment, step, out); };

namespace detail {
template <class R>
void validate_score_function_input(const Eigen::MatrixBase<R>& rewards, Index dimension, double gamma,
                                   const char* where) {
  validate_segment_rewards(rewards, gamma, where);
  require(dimension >= 1, where, "dimension must be >= 1 (the size d of a score vector)");
}

// A NaN or Inf from any score call propagates into the estimate (0 * Inf is NaN too), so one
// check of the result catches it without a per-call cost (and also an overflow of finite input).
template <class S> void require_finite_estimate(const Vector<S>& estimate, const char* where) {
  require(estimate.allFinite(), where,
          "the estimate is not finite (the score function returned NaN or Inf, or rewards times scores overflowed)");
}
}  // namespace detail

// Eq. 5 by reward-to-go with scores from `score(i, j, out)`: N' K score evaluations.
template <class R, class F>
  requires ScoreFunction<F, typename R::Scalar>
Vector<typename R::Scalar> hamiltonian_policy_gradient(const Eigen::MatrixBase<R>& rewards, F&& score,
                                                       Index dimension, double gamma) {
  using S = typename R::Scalar;
  constexpr const char* where = "hamiltonian_policy_gradient";
  detail::validate_score_function_input(rewards, dimension, gamma, where);
  const Matrix<S> weights = detail::step_weights(rewards, gamma);
  Vector<S> result = Vector<S>::Zero(dimension);
  Vector<S> step_score(dimension);
  for (Index i = 0; i < rewards.cols(); ++i) {
    for (Index j = 0; j < rewards.rows(); ++j) {
      score(i, j, VectorRef<S>(step_score));
      result.noalias() -= weights(j, i) * step_score;
    }
  }
  detail::require_finite_estimate(result, where);
  return result;
}

// Eq. 5 exactly as written, with the nested sum over j <= k: the O(N' K (K+1)/2) reference.
template <class R, class F>
  requires ScoreFunction<F, typename R::Scalar>
Vector<typename R::Scalar> hamiltonian_policy_gradient_literal(const Eigen::MatrixBase<R>& rewards, F&& score,
                                                               Index dimension, double gamma) {
  using S = typename R::Scalar;
  constexpr const char* where = "hamiltonian_policy_gradient_literal";
  detail::validate_score_function_input(rewards, dimension, gamma, where);
  const Index steps = rewards.rows();
  const Index segments = rewards.cols();
  Vector<S> result = Vector<S>::Zero(dimension);
  Vector<S> log_path_score(dimension);  // grad log [pi(mu_0) ... pi(mu_k)]
  Vector<S> step_score(dimension);
  for (Index i = 0; i < segments; ++i) {
    for (Index k = 0; k < steps; ++k) {
      log_path_score.setZero();
      for (Index j = 0; j <= k; ++j) {
        score(i, j, VectorRef<S>(step_score));
        log_path_score += step_score;
      }
      result += static_cast<S>(std::pow(gamma, static_cast<double>(k))) * rewards(k, i) * log_path_score;
    }
  }
  result *= -S(1) / static_cast<S>(segments);
  detail::require_finite_estimate(result, where);
  return result;
}

// The literal Eq. 5 with stored scores (d x K N', column i*K + j = s^i_j).
template <class R, class G>
Vector<typename R::Scalar> hamiltonian_policy_gradient_literal(const Eigen::MatrixBase<R>& rewards,
                                                               const Eigen::MatrixBase<G>& scores, double gamma) {
  constexpr const char* where = "hamiltonian_policy_gradient_literal";
  detail::validate_segment_rewards(rewards, gamma, where);
  detail::validate_segment_scores(rewards, scores, where);
  const Index steps = rewards.rows();
  auto stored = [&](Index segment, Index step, VectorRef<typename R::Scalar> out) {
    out = scores.col(segment * steps + step);
  };
  return hamiltonian_policy_gradient_literal(rewards, stored, scores.rows(), gamma);
}

}  // namespace kspin
