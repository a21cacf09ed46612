// The deterministic tanh actor and the fixed-std Gaussian of Eq. 29
// (kspin/rl/policy/deterministic.hpp).
#include "support/helpers.hpp"

#include <kspin/rl/rl.hpp>

#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::rl;
using namespace kspin::testing;

namespace {
DeterministicActor<double> test_actor() {
  Vector<double> low(2), high(2);
  low << -2.0, 0.0;
  high << 2.0, 1.0;
  DeterministicActor<double> actor = make_deterministic_actor<double>(MlpArchitecture{3, {6}, 2}, low, high, 4);
  kspin::Rng gen(1);
  actor.network.parameters = random_vector<double>(actor.network.parameter_count(), gen, -1.5, 1.5);
  return actor;
}
}  // namespace

TEST_CASE("actions are the tanh output mapped into the box", "[rl][actor]") {
  const DeterministicActor<double> actor = test_actor();
  CHECK(actor.network.layers.back().activation == Activation::tanh);
  kspin::Rng gen(2);
  const Matrix<double> observations = random_matrix<double>(3, 50, gen, -5.0, 5.0);
  DeterministicActorWorkspace<double> ws;
  const Matrix<double> actions = actor_actions(actor, ws, observations);
  MlpWorkspace<double> raw;
  const Matrix<double> y = forward(actor.network, raw, observations);
  CHECK((actions.row(0) - 2.0 * y.row(0)).norm() <= 1e-14);
  CHECK((actions.row(1) - (0.5 + 0.5 * y.row(1).array()).matrix()).norm() <= 1e-14);
  CHECK(actions.row(0).cwiseAbs().maxCoeff() < 2.0);
  CHECK(actions.row(1).minCoeff() > 0.0);
  CHECK(actions.row(1).maxCoeff() < 1.0);
}

TEST_CASE("the actor gradient and the Eq. 29 score equal central differences", "[rl][actor]") {
  const DeterministicActor<double> actor = test_actor();
  kspin::Rng gen(3);
  const Matrix<double> observations = random_matrix<double>(3, 4, gen);
  const Matrix<double> upstream = random_matrix<double>(2, 4, gen);  // loss = sum(upstream .* mu)
  DeterministicActorWorkspace<double> ws;
  actor_actions(actor, ws, observations);
  Vector<double> gradient = Vector<double>::Zero(actor.network.parameter_count());
  accumulate_actor_gradient(actor, ws, upstream, gradient);
  const Vector<double> numeric = central_difference_gradient(
      [&](const Vector<double>& p) {
        DeterministicActor<double> copy = actor;
        copy.network.parameters = p;
        DeterministicActorWorkspace<double> local;
        return actor_actions(copy, local, observations).cwiseProduct(upstream).sum();
      },
      actor.network.parameters);
  CHECK((gradient - numeric).norm() <= 1e-7 * std::max(1.0, numeric.norm()));

  // Eq. 29: the score of N(a; mu, delta^2 I) with respect to mu, against log N's differences
  const double delta = 0.3;
  const Matrix<double> mean = random_matrix<double>(2, 4, gen);
  const Matrix<double> actions = random_matrix<double>(2, 4, gen);
  const Vector<double> weights = random_vector<double>(4, gen);
  Matrix<double> d_mean(2, 4);
  fixed_std_log_prob_mean_gradient(mean, delta, actions, weights, d_mean);
  const Vector<double> log_delta = Vector<double>::Constant(2, std::log(delta));
  const Matrix<double> numeric_mean = central_difference_gradient(
      [&](const Matrix<double>& m) {
        Vector<double> lp(4);
        diagonal_gaussian_log_prob(m, log_delta, actions, lp);
        return weights.dot(lp);
      },
      mean);
  CHECK((d_mean - numeric_mean).norm() <= 1e-7);
}

TEST_CASE("bad actor input is rejected", "[rl][actor]") {
  Vector<double> low = Vector<double>::Constant(2, -1.0), high = Vector<double>::Constant(2, 1.0);
  REQUIRE_INVALID(make_deterministic_actor<double>(MlpArchitecture{3, {4}, 3}, low, high, 1), "make_deterministic_actor",
                  "low and high must have 3 entries");
  Vector<double> flat = low;
  REQUIRE_INVALID(make_deterministic_actor<double>(MlpArchitecture{3, {4}, 2}, low, flat, 1), "low must be < high");
  Vector<double> nan_high = high;
  nan_high[1] = std::nan("");
  REQUIRE_INVALID(make_deterministic_actor<double>(MlpArchitecture{3, {4}, 2}, low, nan_high, 1), "high contains NaN");
  const DeterministicActor<double> actor = make_deterministic_actor<double>(MlpArchitecture{3, {4}, 2}, low, high, 1);
  DeterministicActorWorkspace<double> ws;
  Vector<double> gradient = Vector<double>::Zero(actor.network.parameter_count());
  REQUIRE_INVALID(accumulate_actor_gradient(actor, ws, Matrix<double>::Zero(2, 1), gradient), "call actor_actions");
  actor_actions(actor, ws, Matrix<double>::Zero(3, 2));
  REQUIRE_INVALID(accumulate_actor_gradient(actor, ws, Matrix<double>::Zero(2, 1), gradient), "d_actions must be 2 x 2");
  Matrix<double> d_mean(2, 2);
  REQUIRE_INVALID(fixed_std_log_prob_mean_gradient(Matrix<double>::Zero(2, 2), 0.0, Matrix<double>::Zero(2, 2),
                                                   Vector<double>::Ones(2), d_mean),
                  "fixed_std_log_prob_mean_gradient", "delta must be finite and > 0");
}
