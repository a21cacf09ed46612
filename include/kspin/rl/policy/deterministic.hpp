// kspin/rl/policy/deterministic.hpp - the deterministic tanh actor of DDPG and the fixed-std
// Gaussian around it that gives DDPG+H its log-probabilities (Eq. 29).
//
//     mu_theta(s) = center + half_range .* y(s),   y = the network's tanh output in (-1, 1)^A,
// with center = (high + low) / 2 and half_range = (high - low) / 2, so actions stay inside the
// box [low, high]. The Hamiltonian gradient of a deterministic policy uses
//     pi~_{theta,delta}(a | s) = N(a; mu_theta(s), delta^2 I)          (Eq. 29)
// whose score is d log pi~ / d mu = (a - mu) / delta^2.
#pragma once

#include "kspin/rl/common.hpp"
#include "kspin/rl/nn/mlp.hpp"
#include "kspin/rl/policy/gaussian.hpp"

#include <cmath>
#include <cstdint>

namespace kspin::rl {

template <class S = double> struct DeterministicActor {
  Mlp<S> network;     // observations -> y, tanh output
  Vector<S> low;      // action box
  Vector<S> high;
};

template <class S = double> struct DeterministicActorWorkspace {
  MlpWorkspace<S> network;
  Matrix<S> actions;     // A x capacity
  Matrix<S> d_output;    // A x capacity
};

// An actor whose network follows `architecture` with a tanh output layer (the architecture's
// output_activation is overridden), orthogonally initialized (hidden gain sqrt(2), output gain
// output_gain), acting in the box [low, high].
template <class S = double>
DeterministicActor<S> make_deterministic_actor(MlpArchitecture architecture, const InVector<S>& low,
                                               const InVector<S>& high, std::uint64_t seed, double output_gain = 1.0) {
  constexpr const char* where = "make_deterministic_actor";
  detail::require(low.size() == architecture.outputs && high.size() == architecture.outputs, where,
                  "low and high must have ", architecture.outputs, " entries (the architecture's outputs)");
  detail::require_finite(low, where, "low");
  detail::require_finite(high, where, "high");
  detail::require((high - low).minCoeff() > 0, where, "low must be < high in every dimension");
  architecture.output_activation = Activation::tanh;
  DeterministicActor<S> actor{make_mlp<S>(architecture), low, high};
  initialize_orthogonal(actor.network, seed, std::sqrt(2.0), output_gain);
  return actor;
}

// mu_theta(s_b) for a batch of observations (A x B, a view into the workspace).
template <class S>
Eigen::Ref<const Matrix<S>> actor_actions(const DeterministicActor<S>& actor, DeterministicActorWorkspace<S>& ws,
                                          const InMatrix<S>& observations) {
  const Eigen::Ref<const Matrix<S>> y = forward(actor.network, ws.network, observations);
  const Index batch = y.cols();
  if (ws.actions.rows() != y.rows() || ws.actions.cols() < batch) ws.actions.resize(y.rows(), batch);
  Eigen::Block<Matrix<S>, Eigen::Dynamic, Eigen::Dynamic, true> actions = ws.actions.leftCols(batch);
  for (Index i = 0; i < y.rows(); ++i) {  // row by row: no temporary for the box vectors
    const S half_range = S(0.5) * (actor.high[i] - actor.low[i]);
    const S center = S(0.5) * (actor.high[i] + actor.low[i]);
    actions.row(i) = (y.row(i).array() * half_range + center).matrix();
  }
  return ws.actions.leftCols(batch);
}

// After actor_actions() on the batch: ADDS dLoss/dtheta into gradient, given dLoss/dmu (A x B).
template <class S>
void accumulate_actor_gradient(const DeterministicActor<S>& actor, DeterministicActorWorkspace<S>& ws,
                               const InMatrix<S>& d_actions, OutVector<S> gradient) {
  constexpr const char* where = "accumulate_actor_gradient";
  detail::require(ws.network.batch >= 1, where, "call actor_actions with this workspace first");
  const Index batch = ws.network.batch;
  detail::require(d_actions.rows() == actor.low.size() && d_actions.cols() == batch, where, "d_actions must be ",
                  actor.low.size(), " x ", batch, ", got ", d_actions.rows(), " x ", d_actions.cols());
  if (ws.d_output.rows() != d_actions.rows() || ws.d_output.cols() < batch) ws.d_output.resize(d_actions.rows(), batch);
  Eigen::Block<Matrix<S>, Eigen::Dynamic, Eigen::Dynamic, true> d_output = ws.d_output.leftCols(batch);
  for (Index i = 0; i < d_actions.rows(); ++i) d_output.row(i) = d_actions.row(i) * (S(0.5) * (actor.high[i] - actor.low[i]));
  backward(actor.network, ws.network, d_output, gradient);
}

// Eq. 29's score: WRITES d_mean_b = weights_b (a_b - mu_b) / delta^2, the gradient of
// sum_b weights_b log N(a_b; mu_b, delta^2 I) with respect to mu_b (delta > 0).
template <class M, class A, class W>
void fixed_std_log_prob_mean_gradient(const Eigen::MatrixBase<M>& mean, double delta, const Eigen::MatrixBase<A>& actions,
                                      const Eigen::MatrixBase<W>& weights, OutMatrix<typename M::Scalar> d_mean) {
  using S = typename M::Scalar;
  constexpr const char* where = "fixed_std_log_prob_mean_gradient";
  detail::require(std::isfinite(delta) && delta > 0, where, "delta must be finite and > 0");
  detail::require(actions.rows() == mean.rows() && actions.cols() == mean.cols(), where, "actions must be ",
                  mean.rows(), " x ", mean.cols(), " like mean");
  detail::require(weights.cols() == 1 && weights.rows() == mean.cols(), where, "weights must have ", mean.cols(),
                  " entries");
  detail::require(d_mean.rows() == mean.rows() && d_mean.cols() == mean.cols(), where, "d_mean must be ", mean.rows(),
                  " x ", mean.cols());
  detail::require_finite(mean, where, "mean");
  detail::require_finite(actions, where, "actions");
  detail::require_finite(weights, where, "weights");
  const S inverse_variance = static_cast<S>(1.0 / (delta * delta));
  d_mean = ((actions - mean).array().rowwise() * weights.transpose().array()).matrix() * inverse_variance;
}

}  // namespace kspin::rl
