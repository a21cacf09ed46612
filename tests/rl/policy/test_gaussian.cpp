// The diagonal Gaussian policy (kspin/rl/policy/gaussian.hpp): closed forms, Monte Carlo and
// central differences.
#include "support/helpers.hpp"

#include <kspin/rl/rl.hpp>

#include <catch2/catch.hpp>

#include <numbers>

using namespace kspin;
using namespace kspin::rl;
using namespace kspin::testing;

namespace {
Vector<double> log_probs(const Matrix<double>& mean, const Vector<double>& log_std, const Matrix<double>& actions) {
  Vector<double> out(mean.cols());
  diagonal_gaussian_log_prob(mean, log_std, actions, out);
  return out;
}
}  // namespace

TEST_CASE("log-probabilities equal the product of normal densities", "[rl][gaussian]") {
  Matrix<double> mean(2, 2), actions(2, 2);
  mean << 0.5, -1.0, 2.0, 0.0;
  actions << 1.0, -1.0, 1.5, 3.0;
  Vector<double> log_std(2);
  log_std << std::log(0.5), std::log(2.0);
  const Vector<double> result = log_probs(mean, log_std, actions);
  const std::array<double, 2> sigma{0.5, 2.0};
  for (Index b = 0; b < 2; ++b) {
    double density = 1.0;
    for (Index i = 0; i < 2; ++i) {
      const double z = (actions(i, b) - mean(i, b)) / sigma[static_cast<std::size_t>(i)];
      density *= std::exp(-0.5 * z * z) / (sigma[static_cast<std::size_t>(i)] * std::sqrt(2.0 * std::numbers::pi));
    }
    CHECK(result[b] == Approx(std::log(density)).epsilon(1e-14));
  }
}

TEST_CASE("the entropy equals its closed form and a Monte Carlo estimate", "[rl][gaussian]") {
  Vector<double> log_std(3);
  log_std << -0.5, 0.0, 0.7;
  double closed = 0;
  for (Index i = 0; i < 3; ++i) closed += 0.5 * std::log(2.0 * std::numbers::pi * std::numbers::e * std::exp(2 * log_std[i]));
  CHECK(diagonal_gaussian_entropy(log_std) == Approx(closed).epsilon(1e-14));
  // -E[log pi(a)] over samples
  const Index samples = 20000;
  const Matrix<double> mean = Matrix<double>::Zero(3, samples);
  Matrix<double> actions(3, samples);
  Rng rng(1);
  sample_diagonal_gaussian(mean, log_std, rng, actions);
  const double estimate = -log_probs(mean, log_std, actions).mean();
  CHECK(estimate == Approx(closed).margin(0.03));  // standard error ~ sqrt(3/2 / 20000) = 0.009
  // d entropy / d log sigma_i = 1
  const Vector<double> numeric =
      central_difference_gradient([](const Vector<double>& x) { return diagonal_gaussian_entropy(x); }, log_std);
  CHECK((numeric - Vector<double>::Ones(3)).norm() <= 1e-8);
}

TEST_CASE("samples have the policy's mean and std and follow the seed", "[rl][gaussian]") {
  Vector<double> log_std(2);
  log_std << std::log(0.3), std::log(1.5);
  const Index samples = 40000;
  Matrix<double> mean(2, samples);
  mean.row(0).setConstant(1.0);
  mean.row(1).setConstant(-2.0);
  Matrix<double> actions(2, samples), again(2, samples);
  Rng rng(5), same(5);
  sample_diagonal_gaussian(mean, log_std, rng, actions);
  sample_diagonal_gaussian(mean, log_std, same, again);
  CHECK(actions == again);
  const Vector<double> average = actions.rowwise().mean();
  const Vector<double> spread = ((actions.colwise() - average).array().square().rowwise().sum() / samples).sqrt();
  CHECK(average[0] == Approx(1.0).margin(5 * 0.3 / 200));
  CHECK(average[1] == Approx(-2.0).margin(5 * 1.5 / 200));
  CHECK(spread[0] == Approx(0.3).epsilon(0.02));
  CHECK(spread[1] == Approx(1.5).epsilon(0.02));
}

TEST_CASE("log-probability gradients equal central differences", "[rl][gaussian]") {
  kspin::Rng gen(2);
  const Matrix<double> mean = random_matrix<double>(3, 4, gen);
  const Matrix<double> actions = random_matrix<double>(3, 4, gen, -2.0, 2.0);
  const Vector<double> log_std = random_vector<double>(3, gen, -0.5, 0.5);
  const Vector<double> weights = random_vector<double>(4, gen);
  Matrix<double> d_mean(3, 4);
  Vector<double> d_log_std(3);
  diagonal_gaussian_log_prob_gradient(mean, log_std, actions, weights, d_mean, d_log_std);
  const Matrix<double> numeric_mean = central_difference_gradient(
      [&](const Matrix<double>& m) { return weights.dot(log_probs(m, log_std, actions)); }, mean);
  const Vector<double> numeric_log_std = central_difference_gradient(
      [&](const Vector<double>& l) { return weights.dot(log_probs(mean, l, actions)); }, log_std);
  CHECK((d_mean - numeric_mean).norm() <= 1e-8);
  CHECK((d_log_std - numeric_log_std).norm() <= 1e-8);
}

TEST_CASE("the policy's gradient through its network equals central differences", "[rl][gaussian]") {
  GaussianPolicy<double> policy = make_gaussian_policy(MlpArchitecture{3, {5}, 2}, 7, -0.3);
  kspin::Rng gen(3);
  policy.mean_network.parameters = random_vector<double>(policy.mean_network.parameter_count(), gen);  // not 0.01-small
  policy.log_std << 0.2, -0.4;
  const Matrix<double> observations = random_matrix<double>(3, 6, gen);
  const Matrix<double> actions = random_matrix<double>(2, 6, gen, -2.0, 2.0);
  const Vector<double> weights = random_vector<double>(6, gen);
  auto objective = [&](const GaussianPolicy<double>& p) {
    GaussianPolicyWorkspace<double> local;
    const Matrix<double> mean = policy_mean(p, local, observations);
    return weights.dot(log_probs(mean, p.log_std, actions));
  };
  GaussianPolicyWorkspace<double> ws;
  policy_mean(policy, ws, observations);
  GaussianPolicyGradient<double> gradient = zero_gradient(policy);
  accumulate_log_prob_gradient(policy, ws, actions, weights, gradient);
  const Vector<double> numeric_network = central_difference_gradient(
      [&](const Vector<double>& p) {
        GaussianPolicy<double> copy = policy;
        copy.mean_network.parameters = p;
        return objective(copy);
      },
      policy.mean_network.parameters);
  const Vector<double> numeric_log_std = central_difference_gradient(
      [&](const Vector<double>& l) {
        GaussianPolicy<double> copy = policy;
        copy.log_std = l;
        return objective(copy);
      },
      policy.log_std);
  CHECK((gradient.mean_network - numeric_network).norm() <= 1e-7 * std::max(1.0, numeric_network.norm()));
  CHECK((gradient.log_std - numeric_log_std).norm() <= 1e-7);
  // the initial policy: log sigma as asked, mean near 0 (output gain 0.01)
  const GaussianPolicy<double> fresh = make_gaussian_policy(MlpArchitecture{3, {5}, 2}, 7, -0.3);
  CHECK((fresh.log_std.array() == -0.3).all());
  GaussianPolicyWorkspace<double> fresh_ws;
  CHECK(policy_mean(fresh, fresh_ws, observations).cwiseAbs().maxCoeff() < 0.1);
}

TEST_CASE("bad Gaussian input is rejected", "[rl][gaussian]") {
  const Matrix<double> mean = Matrix<double>::Zero(2, 3);
  const Vector<double> log_std = Vector<double>::Zero(2);
  Vector<double> out(3);
  REQUIRE_INVALID(diagonal_gaussian_log_prob(mean, Vector<double>::Zero(3), mean, out), "diagonal_gaussian_log_prob",
                  "log_std must have 2 entries");
  REQUIRE_INVALID(diagonal_gaussian_log_prob(mean, log_std, Matrix<double>::Zero(2, 2), out), "actions must be 2 x 3");
  Matrix<double> nan_actions = mean;
  nan_actions(1, 2) = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_INVALID(diagonal_gaussian_log_prob(mean, log_std, nan_actions, out), "actions contains NaN");
  Vector<double> short_out(2);
  REQUIRE_INVALID(diagonal_gaussian_log_prob(mean, log_std, mean, short_out), "log_prob must have 3 entries");
  Vector<double> inf_std = log_std;
  inf_std[0] = std::numeric_limits<double>::infinity();
  REQUIRE_INVALID(diagonal_gaussian_entropy(inf_std), "diagonal_gaussian_entropy", "log_std contains NaN");
  Matrix<double> d_mean(2, 3);
  Vector<double> d_log_std(2);
  REQUIRE_INVALID(diagonal_gaussian_log_prob_gradient(mean, log_std, mean, Vector<double>::Ones(2), d_mean, d_log_std),
                  "weights must have 3 entries");
  GaussianPolicy<double> policy = make_gaussian_policy(MlpArchitecture{2, {3}, 2}, 1);
  GaussianPolicyWorkspace<double> ws;
  GaussianPolicyGradient<double> gradient = zero_gradient(policy);
  REQUIRE_INVALID(accumulate_log_prob_gradient(policy, ws, mean, Vector<double>::Ones(3), gradient),
                  "accumulate_log_prob_gradient", "call policy_mean");
  REQUIRE_INVALID(make_gaussian_policy(MlpArchitecture{2, {3}, 2}, 1, std::nan("")), "initial_log_std");
}
