// The H-term gradient for actors (kspin/rl/hterm/h_gradient.hpp) against core's Eq. 5 estimator
// fed with per-step scores from central differences.
#include "support/helpers.hpp"

#include <kspin/rl/rl.hpp>

#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::rl;
using namespace kspin::testing;

namespace {
SegmentBatch random_batch(Index k, Index segments, Index observation_size, Index action_size, std::uint64_t seed) {
  kspin::Rng gen(seed);
  SegmentBatch batch;
  batch.observations = random_matrix<double>(observation_size, k * segments, gen);
  batch.actions = random_matrix<double>(action_size, k * segments, gen, -1.5, 1.5);
  batch.rewards = random_matrix<double>(k, segments, gen, -2.0, 1.0);
  return batch;
}
// Column i K + j = grad_theta log pi(a_ij | s_ij) by central differences of log_prob(column, theta).
template <class LogProb> Matrix<double> scores_by_differences(const SegmentBatch& batch, const Vector<double>& theta,
                                                              LogProb&& log_prob) {
  Matrix<double> scores(theta.size(), batch.observations.cols());
  for (Index column = 0; column < batch.observations.cols(); ++column)
    scores.col(column) = central_difference_gradient([&](const Vector<double>& x) { return log_prob(column, x); }, theta);
  return scores;
}
}  // namespace

TEST_CASE("the Gaussian policy's H-term gradient equals lambda times Eq. 5", "[rl][hterm]") {
  GaussianPolicy<double> policy = make_gaussian_policy(MlpArchitecture{3, {4}, 2}, 1, -0.2);
  kspin::Rng gen(2);
  policy.mean_network.parameters = random_vector<double>(policy.mean_network.parameter_count(), gen);
  const Index k = 4, segments = 3;
  const SegmentBatch batch = random_batch(k, segments, 3, 2, 3);
  const HTermParameters parameters = HTermParameters::paper_literal();  // Eq. 5 as written
  const double gamma = 0.9;
  GaussianPolicyWorkspace<double> ws;
  GaussianPolicyGradient<double> gradient = zero_gradient(policy);
  accumulate_h_term_gradient(policy, ws, batch, parameters, gamma, gradient);

  // scores s_ij = grad log pi(a_ij | s_ij) over (network parameters, log_std), by central differences
  const Index network_size = policy.mean_network.parameter_count();
  Vector<double> theta(network_size + 2);
  theta << policy.mean_network.parameters, policy.log_std;
  const Matrix<double> scores = scores_by_differences(batch, theta, [&](Index column, const Vector<double>& x) {
    GaussianPolicy<double> copy = policy;
    copy.mean_network.parameters = x.head(network_size);
    copy.log_std = x.tail(2);
    GaussianPolicyWorkspace<double> local;
    const Matrix<double> mean = policy_mean(copy, local, batch.observations.col(column));
    Vector<double> out(1);
    diagonal_gaussian_log_prob(mean, copy.log_std, batch.actions.col(column), out);
    return out[0];
  });
  const Vector<double> expected = parameters.lambda * hamiltonian_policy_gradient(batch.rewards, scores, gamma);
  Vector<double> got(theta.size());
  got << gradient.mean_network, gradient.log_std;
  CHECK((got - expected).norm() <= 1e-7 * std::max(1.0, expected.norm()));
  CHECK(segment_energy(batch, 0.9) == Approx(-hamiltonian_step_weights(batch.rewards, 0.9).row(0).sum()));
}

TEST_CASE("the deterministic actor's H-term gradient equals lambda times Eq. 5 with Eq. 29's Gaussian", "[rl][hterm]") {
  const Vector<double> low = Vector<double>::Constant(1, -2.0), high = Vector<double>::Constant(1, 2.0);
  DeterministicActor<double> actor = make_deterministic_actor<double>(MlpArchitecture{3, {5}, 1}, low, high, 4);
  kspin::Rng gen(5);
  actor.network.parameters = random_vector<double>(actor.network.parameter_count(), gen);
  const Index k = 5, segments = 2;
  const SegmentBatch batch = random_batch(k, segments, 3, 1, 6);
  HTermParameters parameters = HTermParameters::paper_literal();
  const double gamma = 0.995;
  parameters.delta = 0.3;
  DeterministicActorWorkspace<double> ws;
  Vector<double> gradient = Vector<double>::Zero(actor.network.parameter_count());
  accumulate_h_term_gradient(actor, ws, batch, parameters, gamma, gradient);
  const Vector<double> log_delta = Vector<double>::Constant(1, std::log(0.3));
  const Matrix<double> scores =
      scores_by_differences(batch, actor.network.parameters, [&](Index column, const Vector<double>& x) {
        DeterministicActor<double> copy = actor;
        copy.network.parameters = x;
        DeterministicActorWorkspace<double> local;
        const Matrix<double> mean = actor_actions(copy, local, batch.observations.col(column));
        Vector<double> out(1);
        diagonal_gaussian_log_prob(mean, log_delta, batch.actions.col(column), out);
        return out[0];
      });
  const Vector<double> expected = parameters.lambda * hamiltonian_policy_gradient(batch.rewards, scores, gamma);
  CHECK((gradient - expected).norm() <= 1e-7 * std::max(1.0, expected.norm()));
}

TEST_CASE("the off-policy correction weights rewards by clipped per-decision ratios", "[rl][hterm]") {
  SegmentBatch batch;
  batch.rewards = Matrix<double>::Ones(2, 1);
  batch.log_probs = Matrix<double>::Zero(2, 1);
  Vector<double> current(2);
  current << 0.5, -0.2;  // ratios e^0.5 and e^-0.2
  HTermParameters parameters;
  parameters.correction = OffPolicyCorrection::clipped_importance;
  parameters.ratio_clip = 10.0;
  Matrix<double> corrected = corrected_segment_rewards(batch, parameters, current);
  CHECK(corrected(0, 0) == Approx(std::exp(0.5)).epsilon(1e-15));
  CHECK(corrected(1, 0) == Approx(std::exp(0.3)).epsilon(1e-15));
  parameters.ratio_clip = 1.2;
  corrected = corrected_segment_rewards(batch, parameters, current);
  CHECK(corrected(0, 0) == 1.2);
  CHECK(corrected(1, 0) == Approx(1.2 * std::exp(-0.2)).epsilon(1e-15));
  parameters.correction = OffPolicyCorrection::none;
  CHECK(corrected_segment_rewards(batch, parameters, current) == batch.rewards);

  // through the policy: the corrected gradient equals the uncorrected one on pre-weighted rewards
  GaussianPolicy<double> policy = make_gaussian_policy(MlpArchitecture{3, {4}, 1}, 2, -0.5);
  kspin::Rng gen(7);
  policy.mean_network.parameters = random_vector<double>(policy.mean_network.parameter_count(), gen);
  SegmentBatch segments = random_batch(3, 4, 3, 1, 8);
  GaussianPolicyWorkspace<double> ws;
  Vector<double> log_pi(12);
  diagonal_gaussian_log_prob(Matrix<double>(policy_mean(policy, ws, segments.observations)), policy.log_std,
                             segments.actions, log_pi);
  segments.log_probs = Eigen::Map<const Matrix<double>>(log_pi.data(), 3, 4) + random_matrix<double>(3, 4, gen, -0.3, 0.3);
  HTermParameters corrected_parameters;
  corrected_parameters.correction = OffPolicyCorrection::clipped_importance;
  corrected_parameters.ratio_clip = 1.1;
  HTermParameters uncorrected = corrected_parameters;
  uncorrected.correction = OffPolicyCorrection::none;
  GaussianPolicyGradient<double> with_correction = zero_gradient(policy);
  accumulate_h_term_gradient(policy, ws, segments, corrected_parameters, 0.99, with_correction);
  SegmentBatch reweighted = segments;
  reweighted.rewards = corrected_segment_rewards(segments, corrected_parameters, log_pi);
  GaussianPolicyGradient<double> reference = zero_gradient(policy);
  accumulate_h_term_gradient(policy, ws, reweighted, uncorrected, 0.99, reference);
  CHECK((with_correction.mean_network - reference.mean_network).norm() <= 1e-12 * std::max(1.0, reference.mean_network.norm()));
  CHECK((with_correction.log_std - reference.log_std).norm() <= 1e-12 * std::max(1.0, reference.log_std.norm()));
  // and on-policy segments (ratios 1) change nothing
  segments.log_probs = Eigen::Map<const Matrix<double>>(log_pi.data(), 3, 4);
  GaussianPolicyGradient<double> on_policy = zero_gradient(policy), plain = zero_gradient(policy);
  accumulate_h_term_gradient(policy, ws, segments, corrected_parameters, 0.99, on_policy);
  accumulate_h_term_gradient(policy, ws, segments, uncorrected, 0.99, plain);
  CHECK((on_policy.mean_network - plain.mean_network).norm() <= 1e-12 * std::max(1.0, plain.mean_network.norm()));
}

TEST_CASE("the H-term presets: off by default, the recommended settings and the paper's literal one", "[rl][hterm]") {
  const HTermParameters defaults;
  CHECK_FALSE(defaults.enabled);
  const HTermParameters ppo = HTermParameters::recommended_for_ppo();
  CHECK(ppo.enabled);
  CHECK(ppo.lambda == 0.01);
  CHECK(ppo.correction == OffPolicyCorrection::clipped_importance);
  CHECK(ppo.ratio_clip == 1.0);
  CHECK(ppo.buffer.reward_normalization == RewardNormalization::running_standardize);
  CHECK(ppo.buffer.segment_length == 16);
  CHECK(ppo.buffer.capacity == 1000);
  const HTermParameters ddpg = HTermParameters::recommended_for_ddpg();
  CHECK(ddpg.enabled);
  CHECK(ddpg.lambda == 0.125);
  CHECK(ddpg.correction == OffPolicyCorrection::clipped_importance);
  CHECK(ddpg.buffer.reward_normalization == RewardNormalization::none);
  const HTermParameters literal = HTermParameters::paper_literal();
  CHECK(literal.enabled);
  CHECK(literal.lambda == 0.125);  // Table 4: 2^-3
  CHECK(literal.correction == OffPolicyCorrection::none);
  CHECK(literal.buffer.reward_normalization == RewardNormalization::none);
  CHECK(literal.segments_per_update == 32);
  for (const HTermParameters& h : {defaults, ppo, ddpg, literal}) h.validate();
  // the trainers' defaults: off, and the recommended setting once enabled
  CHECK_FALSE(PpoParameters{}.h_term.enabled);
  CHECK(PpoParameters{}.h_term.lambda == ppo.lambda);
  CHECK_FALSE(DdpgParameters{}.h_term.enabled);
  CHECK(DdpgParameters{}.h_term.lambda == ddpg.lambda);
  CHECK(DdpgParameters{}.h_term.buffer.reward_normalization == RewardNormalization::none);
}

TEST_CASE("bad H-term parameters are rejected", "[rl][hterm]") {
  HTermParameters p;
  p.lambda = 0;
  REQUIRE_INVALID(p.validate(), "HTermParameters", "lambda must be finite and > 0");
  p = {};
  p.delta = -1;
  REQUIRE_INVALID(p.validate(), "delta must be finite and > 0");
  p = {};
  p.segments_per_update = 0;
  REQUIRE_INVALID(p.validate(), "segments_per_update must be >= 1");
  p = {};
  p.buffer.segment_length = 0;
  REQUIRE_INVALID(p.validate(), "HTermParameters: buffer: SegmentBufferParameters: segment_length must be >= 1");
  p = {};
  p.ratio_clip = 0;
  REQUIRE_INVALID(p.validate(), "ratio_clip must be finite and > 0");
}
