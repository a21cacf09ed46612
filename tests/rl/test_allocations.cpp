// The hot paths of kspin::rl allocate nothing once their workspaces have seen the largest batch:
// Mlp forward/backward (also for a smaller batch afterwards), Adam, clipping, the policies and
// environment steps. Its own executable because the probe replaces global hooks.
#include "support/allocation_probe.hpp"

#include <kspin/rl/rl.hpp>

using namespace kspin;
using namespace kspin::rl;
using namespace kspin::testing;

TEST_CASE("Mlp forward and backward allocate nothing after warm-up", "[rl][allocations]") {
  Mlp<double> mlp = make_mlp(MlpArchitecture{3, {64, 64}, 2, Activation::tanh, Activation::identity});
  initialize_orthogonal(mlp, 1);
  kspin::Rng rng(2);
  const Matrix<double> large = random_matrix<double>(3, 256, rng);
  const Matrix<double> small = large.leftCols(37);
  const Matrix<double> upstream = random_matrix<double>(2, 256, rng);
  Vector<double> gradient = Vector<double>::Zero(mlp.parameter_count());
  Matrix<double> input_gradient(3, 256);
  MlpWorkspace<double> ws;
  CHECK(allocations_of([&] {
          forward(mlp, ws, large);
          backward(mlp, ws, upstream, gradient, input_gradient);
        }) == 0);
  Matrix<double> small_input_gradient(3, 37);
  CHECK(allocations_of([&] {
          forward(mlp, ws, small);
          backward(mlp, ws, upstream.leftCols(37), gradient, small_input_gradient);
        }) == 0);
  Mlp<float> single = make_mlp<float>(MlpArchitecture{3, {64, 64}, 2});
  const Matrix<float> large_single = large.cast<float>();
  const Matrix<float> upstream_single = upstream.cast<float>();
  Vector<float> gradient_single = Vector<float>::Zero(single.parameter_count());
  MlpWorkspace<float> ws_single;
  CHECK(allocations_of([&] {
          forward(single, ws_single, large_single);
          backward(single, ws_single, upstream_single, gradient_single);
        }) == 0);
  AdamState<double> adam = make_adam_state<double>(mlp.parameter_count());
  CHECK(allocations_of([&] {
          clip_gradient_norm<double>(gradient, 0.5);
          adam_step(adam, AdamHyperparameters{}, mlp.parameters, gradient);
        }) == 0);
}

TEST_CASE("policies allocate nothing after warm-up", "[rl][allocations]") {
  kspin::Rng rng(3);
  const Matrix<double> observations = random_matrix<double>(3, 64, rng);
  const Matrix<double> actions = random_matrix<double>(1, 64, rng);
  const Vector<double> weights = random_vector<double>(64, rng);
  GaussianPolicy<double> policy = make_gaussian_policy(MlpArchitecture{3, {64, 64}, 1}, 4);
  GaussianPolicyWorkspace<double> ws;
  GaussianPolicyGradient<double> gradient = zero_gradient(policy);
  Vector<double> log_prob(64);
  Rng sampler(5);
  Matrix<double> sampled(1, 64);
  CHECK(allocations_of([&] {
          const Eigen::Ref<const Matrix<double>> mean = policy_mean(policy, ws, observations);
          diagonal_gaussian_log_prob(mean, policy.log_std, actions, log_prob);
          sample_diagonal_gaussian(mean, policy.log_std, sampler, sampled);
          accumulate_log_prob_gradient(policy, ws, actions, weights, gradient);
        }) == 0);
  const DeterministicActor<double> actor = make_deterministic_actor<double>(
      MlpArchitecture{3, {64, 64}, 1}, Vector<double>::Constant(1, -2.0), Vector<double>::Constant(1, 2.0), 6);
  DeterministicActorWorkspace<double> actor_ws;
  Vector<double> actor_gradient = Vector<double>::Zero(actor.network.parameter_count());
  CHECK(allocations_of([&] {
          actor_actions(actor, actor_ws, observations);
          accumulate_actor_gradient(actor, actor_ws, actions, actor_gradient);
        }) == 0);
}

TEST_CASE("environment steps allocate nothing", "[rl][allocations]") {
  const PendulumParameters pendulum;
  PendulumState state;
  Vector<double> observation(3);
  const Vector<double> action = Vector<double>::Constant(1, 0.5);
  reset(pendulum, state, 1, observation);
  CHECK(allocations_of([&] { step(pendulum, state, action, observation); }) == 0);
  VectorEnvironment<MountainCarContinuousParameters> cars = make_vector_environment(MountainCarContinuousParameters{}, 4);
  reset(cars, 2);
  const Matrix<double> pushes = Matrix<double>::Constant(1, 4, 0.3);
  CHECK(allocations_of([&] { step(cars, pushes); }) == 0);
}
