// DDPG / DDPG+H (kspin/rl/algo/ddpg.hpp): the losses' gradients against central differences,
// the soft update, parameters and configs, bit-identical checkpoint resume, determinism, learning
// on a 1-D tracking task, the H-term's effect on the actor update, and bad input.
#include "support/helpers.hpp"

#include <kspin/rl/rl.hpp>

#include "kspin/rl/algo/ddpg.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include <unistd.h>
#include <sstream>
#include <string>

using namespace kspin;
using namespace kspin::rl;
using kspin::testing::TemporaryFile;

// A 1-D tracking task: observe x ~ U(-1, 1), reward -(a - x)^2, then a fresh x; 10 steps. The
// best return is 0, a uniform random action earns 10 * (-2/3) on average.
namespace track {
struct TrackState {
  double x = 0;
  kspin::rl::EpisodeClock clock;
  kspin::rl::Rng rng;
};
struct TrackParameters {
  using State = TrackState;
  kspin::Index max_episode_steps = 10;
  void validate() const {}
};
inline kspin::rl::EnvironmentSpec spec(const TrackParameters& p) {
  return kspin::rl::box_action_spec("Track", 1, -1.0, 1.0, p.max_episode_steps);
}
inline void reset(const TrackParameters&, TrackState& s, kspin::rl::OutVector<double> observation) {
  s.x = kspin::rl::uniform(s.rng, -1.0, 1.0);
  kspin::rl::start_episode(s.clock);
  observation[0] = s.x;
}
inline kspin::rl::StepResult step(const TrackParameters& p, TrackState& s, const kspin::rl::InVector<double>& action,
                                  kspin::rl::OutVector<double> observation) {
  kspin::rl::require_step_input(s.clock, action, 1, 1, observation.size(), "step (Track)");
  kspin::rl::StepResult result;
  result.reward = -(action[0] - s.x) * (action[0] - s.x);
  s.x = kspin::rl::uniform(s.rng, -1.0, 1.0);
  kspin::rl::end_step(s.clock, p.max_episode_steps, result);
  observation[0] = s.x;
  return result;
}
}  // namespace track

static_assert(Trainer<DdpgTrainer<PendulumParameters>>);
static_assert(Trainer<DdpgTrainer<track::TrackParameters, double>>);

namespace {
// Tiny networks and buffers: the whole file stays fast under sanitizers.
DdpgParameters tiny_parameters(bool h_term) {
  DdpgParameters p;
  p.actor_hidden = {8};
  p.critic_hidden = {8};
  p.batch_size = 16;
  p.environments = 2;
  p.steps_per_iteration = 100;
  p.warmup_steps = 60;
  p.replay_capacity = 150;  // wraps within three iterations
  p.per_beta_steps = 300;
  p.h_term.enabled = h_term;
  p.h_term.segments_per_update = 3;
  p.h_term.buffer.segment_length = 4;
  p.h_term.buffer.capacity = 10;
  return p;
}
PendulumParameters short_pendulum() {
  PendulumParameters env;
  env.max_episode_steps = 40;
  return env;
}

template <class T> bool same_bytes(const T& a, const T& b) { return std::memcmp(&a, &b, sizeof(T)) == 0; }

template <class Env, class S> void check_same_state(const DdpgTrainer<Env, S>& a, const DdpgTrainer<Env, S>& b) {
  CHECK(a.actor.network.parameters == b.actor.network.parameters);
  CHECK(a.target_actor.network.parameters == b.target_actor.network.parameters);
  CHECK(a.critic.parameters == b.critic.parameters);
  CHECK(a.target_critic.parameters == b.target_critic.parameters);
  CHECK(a.actor_adam.first == b.actor_adam.first);
  CHECK(a.critic_adam.second == b.critic_adam.second);
  CHECK(a.critic_adam.steps == b.critic_adam.steps);
  CHECK(a.replay.size == b.replay.size);
  CHECK(a.replay.observations == b.replay.observations);
  CHECK(a.replay.tree.sum == b.replay.tree.sum);
  CHECK(a.replay.tree.min == b.replay.tree.min);
  CHECK(a.replay.max_priority == b.replay.max_priority);
  CHECK(a.segments.size == b.segments.size);
  CHECK(a.segments.rewards == b.segments.rewards);
  CHECK(a.env.observations == b.env.observations);
  CHECK(a.steps == b.steps);
  CHECK(a.updates == b.updates);
  CHECK(same_bytes(a.exploration_rng, b.exploration_rng));
  CHECK(same_bytes(a.replay_rng, b.replay_rng));
  REQUIRE(a.episode_log.size() == b.episode_log.size());
  for (std::size_t i = 0; i < a.episode_log.size(); ++i) {
    CHECK(a.episode_log[i].environment_steps == b.episode_log[i].environment_steps);
    CHECK(a.episode_log[i].episode_return == b.episode_log[i].episode_return);
    CHECK(a.episode_log[i].length == b.episode_log[i].length);
  }
}

}  // namespace

TEST_CASE("the critic's loss gradient matches central differences", "[rl][ddpg]") {
  kspin::Rng gen(1);
  Mlp<double> critic = make_mlp<double>(MlpArchitecture{3, {5}, 1, Activation::tanh, Activation::identity});
  critic.parameters = testing::random_vector<double>(critic.parameter_count(), gen, -0.8, 0.8);
  const Matrix<double> observations = testing::random_matrix<double>(2, 6, gen);
  const Matrix<double> actions = testing::random_matrix<double>(1, 6, gen, -2.0, 2.0);
  const Vector<double> targets = testing::random_vector<double>(6, gen, -1.0, 1.0);
  const Vector<double> weights = testing::random_vector<double>(6, gen, 0.2, 1.0);
  DdpgWorkspace<double> ws;
  Vector<double> gradient = Vector<double>::Zero(critic.parameter_count());
  const double loss = ddpg_critic_loss_gradient(critic, ws, observations, actions, targets, weights, gradient);
  // the loss itself: (1 / 2B) sum w (Q - y)^2
  Matrix<double> input(3, 6);
  input << observations, actions;
  MlpWorkspace<double> plain;
  const Vector<double> q = forward(critic, plain, input).row(0).transpose();
  CHECK(loss == Approx(0.5 * (weights.array() * (q - targets).array().square()).sum() / 6.0).epsilon(1e-12));
  CHECK((ws.td_errors - (q - targets)).norm() < 1e-12);
  const Vector<double> expected = central_difference_gradient(
      [&](const Vector<double>& x) {
        Mlp<double> copy = critic;
        copy.parameters = x;
        DdpgWorkspace<double> local;
        Vector<double> scratch = Vector<double>::Zero(x.size());
        return ddpg_critic_loss_gradient(copy, local, observations, actions, targets, weights, scratch);
      },
      critic.parameters);
  CHECK((gradient - expected).norm() <= 1e-7 * std::max(1.0, expected.norm()));
}

TEST_CASE("the actor's loss gradient (through the critic's input gradient) matches central differences", "[rl][ddpg]") {
  kspin::Rng gen(2);
  const Vector<double> low = Vector<double>::Constant(1, -2.0), high = Vector<double>::Constant(1, 2.0);
  DeterministicActor<double> actor =
      make_deterministic_actor<double>(MlpArchitecture{2, {4}, 1, Activation::tanh}, low, high, 3, 1.0);
  actor.network.parameters = testing::random_vector<double>(actor.network.parameter_count(), gen, -0.8, 0.8);
  Mlp<double> critic = make_mlp<double>(MlpArchitecture{3, {5}, 1, Activation::tanh, Activation::identity});
  critic.parameters = testing::random_vector<double>(critic.parameter_count(), gen, -0.8, 0.8);
  const Matrix<double> observations = testing::random_matrix<double>(2, 7, gen);
  DdpgWorkspace<double> ws;
  Vector<double> gradient = Vector<double>::Zero(actor.network.parameter_count());
  const double loss = ddpg_actor_loss_gradient(actor, critic, ws, observations, gradient);
  const Vector<double> expected = central_difference_gradient(
      [&](const Vector<double>& x) {
        DeterministicActor<double> copy = actor;
        copy.network.parameters = x;
        DdpgWorkspace<double> local;
        Vector<double> scratch = Vector<double>::Zero(x.size());
        return ddpg_actor_loss_gradient(copy, critic, local, observations, scratch);
      },
      actor.network.parameters);
  CHECK(std::isfinite(loss));
  CHECK((gradient - expected).norm() <= 1e-7 * std::max(1.0, expected.norm()));
}

TEST_CASE("the targets are r + gamma (1 - terminated) Q'(s', mu'(s'))", "[rl][ddpg]") {
  kspin::Rng gen(4);
  const Vector<double> low = Vector<double>::Constant(1, -1.0), high = Vector<double>::Constant(1, 1.0);
  const DeterministicActor<double> actor =
      make_deterministic_actor<double>(MlpArchitecture{2, {4}, 1, Activation::tanh}, low, high, 5, 1.0);
  Mlp<double> critic = make_mlp<double>(MlpArchitecture{3, {5}, 1, Activation::tanh, Activation::identity});
  critic.parameters = testing::random_vector<double>(critic.parameter_count(), gen);
  const Matrix<double> next = testing::random_matrix<double>(2, 4, gen);
  Vector<double> rewards(4), not_terminal(4);
  rewards << 1.0, -2.0, 0.5, 3.0;
  not_terminal << 1.0, 0.0, 1.0, 0.0;
  DdpgWorkspace<double> ws;
  ddpg_targets(actor, critic, ws, next, rewards, not_terminal, 0.9);
  for (Index b = 0; b < 4; ++b) {
    DeterministicActorWorkspace<double> aw;
    MlpWorkspace<double> cw;
    Vector<double> input(3);
    input << next.col(b), actor_actions(actor, aw, next.col(b));
    const double q = forward(critic, cw, input)(0, 0);
    CHECK(ws.targets[b] == Approx(rewards[b] + 0.9 * not_terminal[b] * q).epsilon(1e-12));
  }
}

TEST_CASE("the soft update is theta' <- (1 - tau) theta' + tau theta", "[rl][ddpg]") {
  Vector<float> target(3), online(3);
  target << 1.0f, -2.0f, 4.0f;
  online << 3.0f, 2.0f, -4.0f;
  soft_update<float>(target, online, 0.25);
  CHECK(target[0] == Approx(1.5f));
  CHECK(target[1] == Approx(-1.0f));
  CHECK(target[2] == Approx(2.0f));
  soft_update<float>(target, online, 1.0);
  CHECK(target == online);
  REQUIRE_INVALID(soft_update<float>(target, online, 0.0), "tau");
}

TEST_CASE("DdpgParameters validate names the field and round-trip through configs", "[rl][ddpg][config]") {
  const DdpgParameters defaults;
  CHECK(defaults.actor_learning_rate == 5e-4);
  CHECK(defaults.gamma == 0.995);
  CHECK(defaults.tau == 1e-3);
  CHECK(defaults.replay_capacity == 1000000);
  CHECK(defaults.batch_size == 64);
  CHECK(defaults.critic_hidden == std::vector<Index>{256, 256, 256});
  CHECK_FALSE(defaults.h_term.enabled);
  CHECK(defaults.h_term.lambda == 0.125);
  CHECK(defaults.h_term.correction == OffPolicyCorrection::clipped_importance);  // recommended_for_ddpg
  CHECK(defaults.h_term.buffer.segment_length == 16);
  defaults.validate();
  const auto broken = [](auto&& change) {
    DdpgParameters p;
    change(p);
    return p;
  };
  REQUIRE_INVALID(broken([](DdpgParameters& p) { p.tau = 0; }).validate(), "DdpgParameters", "tau");
  REQUIRE_INVALID(broken([](DdpgParameters& p) { p.gamma = 1.5; }).validate(), "gamma");
  REQUIRE_INVALID(broken([](DdpgParameters& p) { p.batch_size = 0; }).validate(), "batch_size");
  REQUIRE_INVALID(broken([](DdpgParameters& p) { p.per_beta0 = 1.5; }).validate(), "per_beta0");
  REQUIRE_INVALID(broken([](DdpgParameters& p) { p.per_alpha = -1; }).validate(), "per_alpha");
  REQUIRE_INVALID(broken([](DdpgParameters& p) { p.critic_hidden = {4, 0}; }).validate(), "critic_hidden[1]");
  REQUIRE_INVALID(broken([](DdpgParameters& p) { p.noise_std = -0.1; }).validate(), "noise_std");
  // upper bounds on one iteration's work and memory
  REQUIRE_INVALID(broken([](DdpgParameters& p) { p.batch_size = (Index{1} << 20) + 1; }).validate(),
                  "batch_size must lie in [1, 2^20], got 1048577");
  REQUIRE_INVALID(broken([](DdpgParameters& p) { p.updates_per_step = 10001; }).validate(),
                  "updates_per_step must lie in [1, 10000], got 10001");
  REQUIRE_INVALID(broken([](DdpgParameters& p) { p.steps_per_iteration = (Index{1} << 31) + 1; }).validate(),
                  "steps_per_iteration must lie in [1, 2^31]");
  // the nested structs' own validate(), rethrown with the field path (as PPO does)
  REQUIRE_INVALID(broken([](DdpgParameters& p) { p.h_term.lambda = -1; }).validate(),
                  "DdpgParameters: h_term: HTermParameters: lambda");
  REQUIRE_INVALID(broken([](DdpgParameters& p) { p.h_term.delta = 0; }).validate(), "h_term: HTermParameters: delta");
  REQUIRE_INVALID(broken([](DdpgParameters& p) { p.h_term.buffer.capacity = 0; }).validate(),
                  "DdpgParameters: h_term: HTermParameters: buffer: SegmentBufferParameters: capacity");
  REQUIRE_INVALID(broken([](DdpgParameters& p) { p.h_term.buffer.stride = 99; }).validate(), "buffer: SegmentBufferParameters: stride");

  DdpgParameters changed;
  changed.actor_hidden = {7, 3};
  changed.critic_hidden = {};
  changed.hidden_activation = Activation::tanh;
  changed.gamma = 0.97;
  changed.use_per = false;
  changed.h_term.enabled = true;
  changed.h_term.lambda = 0.3;
  changed.h_term.correction = OffPolicyCorrection::none;  // not the default (clipped_importance)
  changed.h_term.buffer.selection = SegmentSelection::highest_return;
  changed.h_term.buffer.reward_normalization = RewardNormalization::min_max;
  changed.h_term.buffer.cross_episode_ends = true;
  changed.warmup_steps = 17;
  const std::string text = format_config(changed);
  CHECK(text.find("h_lambda = 0.29999999999999999") != std::string::npos);
  CHECK(text.find("segment_reward_normalization = min_max") != std::string::npos);
  CHECK(text.find("critic_hidden = none") != std::string::npos);
  std::istringstream in(text);
  DdpgParameters reloaded;
  apply_config(reloaded, parse_config(in, "roundtrip.cfg"));
  CHECK(format_config(reloaded) == text);
  CHECK(format_config(reloaded) != format_config(DdpgParameters{}));
  // each changed field, one by one (a format_config that wrote a wrong value would also round-trip)
  CHECK(reloaded.actor_hidden == changed.actor_hidden);
  CHECK(reloaded.critic_hidden.empty());
  CHECK(reloaded.hidden_activation == Activation::tanh);
  CHECK(reloaded.gamma == 0.97);
  CHECK_FALSE(reloaded.use_per);
  CHECK(reloaded.h_term.enabled);
  CHECK(reloaded.h_term.lambda == 0.3);
  CHECK(reloaded.h_term.correction == OffPolicyCorrection::none);
  CHECK(reloaded.h_term.buffer.selection == SegmentSelection::highest_return);
  CHECK(reloaded.h_term.buffer.reward_normalization == RewardNormalization::min_max);
  CHECK(reloaded.h_term.buffer.cross_episode_ends);
  CHECK(reloaded.warmup_steps == 17);

  // a config in bench/configs/pendulum-ddpg.cfg's form (tests read no file outside tests/; the
  // key lists are pinned in test_config.cpp)
  std::istringstream pendulum_cfg("steps = 20000\ngamma = 0.99\nwarmup_steps = 1000\nh_delta = 0.2\n");
  DdpgParameters pendulum;
  apply_config(pendulum, parse_config(pendulum_cfg, "pendulum-ddpg.cfg"), is_run_parameter);  // `steps` is the runner's
  CHECK(pendulum.gamma == 0.99);
  CHECK(pendulum.h_term.delta == 0.2);
  CHECK_FALSE(pendulum.h_term.enabled);
  std::istringstream bad("tau = 0\n");
  REQUIRE_INVALID(apply_config(pendulum, parse_config(bad, "bad.cfg")), "bad.cfg", "tau");
}

TEST_CASE("a truncated episode is stored as non-terminal with its final observation", "[rl][ddpg]") {
  PendulumParameters env;
  env.max_episode_steps = 5;
  env.float32_observations = false;  // exact observations: the steps are recomputed from them below
  DdpgParameters p = tiny_parameters(false);
  p.environments = 1;
  p.warmup_steps = 1000;  // collection only
  p.steps_per_iteration = 12;
  DdpgTrainer<PendulumParameters> t = make_ddpg_trainer(env, p, 1);
  train_iteration(t);
  REQUIRE(t.replay.size == 12);
  REQUIRE(t.episode_log.size() == 2);
  CHECK(t.episode_log[0].environment_steps == 5);
  CHECK(t.episode_log[1].environment_steps == 10);
  CHECK_FALSE(t.episode_log[0].terminated);
  for (Index i = 0; i + 1 < 12; ++i) {
    CHECK(t.replay.terminated[i] == 0.0);
    const bool boundary = i % 5 == 4;
    CHECK((t.replay.next_observations.col(i) == t.replay.observations.col(i + 1)) == !boundary);
  }
  // Every stored next observation, the truncated steps' included, is Pendulum's step (its
  // equations written out) from the stored observation under the stored action: the final
  // observation of the episode, not the next episode's first.
  for (Index i = 0; i < 12; ++i) {
    const double theta = std::atan2(t.replay.observations(1, i), t.replay.observations(0, i));
    const double u = std::clamp(t.replay.actions(0, i), -env.max_torque, env.max_torque);
    const double theta_dot = std::clamp(
        t.replay.observations(2, i) +
            (3.0 * env.gravity / (2.0 * env.length) * std::sin(theta) + 3.0 / (env.mass * env.length * env.length) * u) * env.dt,
        -env.max_speed, env.max_speed);
    const double next_theta = theta + theta_dot * env.dt;
    CHECK(t.replay.next_observations(0, i) == Approx(std::cos(next_theta)).margin(1e-12));
    CHECK(t.replay.next_observations(1, i) == Approx(std::sin(next_theta)).margin(1e-12));
    CHECK(t.replay.next_observations(2, i) == Approx(theta_dot).margin(1e-12));
  }
  CHECK(t.updates == 0);
}

TEST_CASE("a resumed DDPG run is bit-identical to the uninterrupted one", "[rl][ddpg][checkpoint]") {
  const bool h_term = GENERATE(false, true);
  const DdpgParameters p = tiny_parameters(h_term);
  const PendulumParameters env = short_pendulum();
  DdpgTrainer<PendulumParameters> straight = make_ddpg_trainer(env, p, 7);
  for (int i = 0; i < 3; ++i) train_iteration(straight);

  TemporaryFile file(h_term ? "ddpg_h.ckpt" : "ddpg.ckpt");
  {
    DdpgTrainer<PendulumParameters> first = make_ddpg_trainer(env, p, 7);
    train_iteration(first);
    train_iteration(first);
    CheckpointWriter out(file.path, "ddpg");
    save_state(out, first);
    out.commit();
  }
  DdpgTrainer<PendulumParameters> resumed = make_ddpg_trainer(env, p, 7);
  {
    CheckpointReader in(file.path, "ddpg");
    load_state(in, resumed);
    in.finish();
  }
  train_iteration(resumed);
  CHECK(straight.updates > 100);
  CHECK(straight.episode_log.size() >= 6);
  check_same_state(straight, resumed);
  if (h_term) CHECK(std::isfinite(straight.last_update.h_energy));
  CHECK(same_bytes(straight.last_update, resumed.last_update));

  // a checkpoint of another configuration is refused with a message
  DdpgParameters other = p;
  other.critic_hidden = {9};
  DdpgTrainer<PendulumParameters> wrong = make_ddpg_trainer(env, other, 7);
  CheckpointReader in(file.path, "ddpg");
  REQUIRE_INVALID(load_state(in, wrong), "another configuration");
}

TEST_CASE("the same seed gives the same run, another seed another", "[rl][ddpg]") {
  const DdpgParameters p = tiny_parameters(true);
  const PendulumParameters env = short_pendulum();
  DdpgTrainer<PendulumParameters> a = make_ddpg_trainer(env, p, 3), b = make_ddpg_trainer(env, p, 3),
                                  c = make_ddpg_trainer(env, p, 4);
  for (int i = 0; i < 2; ++i) {
    train_iteration(a);
    train_iteration(b);
    train_iteration(c);
  }
  check_same_state(a, b);
  CHECK(a.actor.network.parameters != c.actor.network.parameters);
  CHECK(a.episode_log[0].episode_return != c.episode_log[0].episode_return);
}

TEST_CASE("the H-term changes the actor update and only it", "[rl][ddpg][hterm]") {
  DdpgTrainer<PendulumParameters> with_h = make_ddpg_trainer(short_pendulum(), tiny_parameters(true), 5);
  train_iteration(with_h);
  REQUIRE(with_h.segments.size >= 1);
  DdpgTrainer<PendulumParameters> without_h = with_h;
  without_h.parameters.h_term.enabled = false;
  without_h.last_update = UpdateStatistics{};
  ddpg_update(with_h);
  ddpg_update(without_h);
  CHECK(with_h.critic.parameters == without_h.critic.parameters);  // same sample, same critic step
  CHECK(with_h.actor.network.parameters != without_h.actor.network.parameters);
  CHECK(std::isfinite(with_h.last_update.h_energy));
  CHECK(std::isnan(without_h.last_update.h_energy));
  CHECK(with_h.last_update.actor_loss == without_h.last_update.actor_loss);  // logged: the -Q part
}

TEST_CASE("DDPG learns the tracking task far beyond a random policy", "[rl][ddpg][learning]") {
  const track::TrackParameters env;
  DdpgParameters p;
  p.actor_hidden = {16};
  p.critic_hidden = {16, 16};
  p.actor_learning_rate = 3e-3;
  p.critic_learning_rate = 3e-3;
  p.gamma = 0.5;
  p.tau = 0.05;
  p.batch_size = 32;
  p.warmup_steps = 200;
  p.steps_per_iteration = 500;
  p.replay_capacity = 5000;
  p.per_beta_steps = 2000;
  p.noise_std = 0.2;
  DdpgTrainer<track::TrackParameters> t = make_ddpg_trainer(env, p, 1);
  const auto act = [&](InMatrix<double> o, OutMatrix<double> a) { act_deterministic(t, o, a); };
  const EvaluationRecord before = evaluate_policy(env, 20, 99, act);
  for (int i = 0; i < 3; ++i) train_iteration(t);
  const EvaluationRecord after = evaluate_policy(env, 20, 99, act);
  // random actions: about -6.7; the untrained actor (mu ~ 0): about -3.3; mu(x) = x: 0
  CHECK(before.mean_return < -2.0);
  CHECK(after.mean_return > -0.5);
  CHECK(t.updates == 1500 - 200 + 1);
}

TEST_CASE("DDPG rejects bad input", "[rl][ddpg]") {
  DdpgParameters p = tiny_parameters(false);
  p.batch_size = 0;
  REQUIRE_INVALID(make_ddpg_trainer(PendulumParameters{}, p, 1), "batch_size");
  p = tiny_parameters(false);
  DdpgTrainer<PendulumParameters> t = make_ddpg_trainer(PendulumParameters{}, p, 1);
  Matrix<double> observations = Matrix<double>::Zero(2, 3), actions(1, 3);
  REQUIRE_INVALID(act_deterministic(t, observations, actions), "observations must have 3 rows");
  Matrix<double> good = Matrix<double>::Zero(3, 3), wrong(2, 3);
  REQUIRE_INVALID(act_deterministic(t, good, wrong), "actions must be 1 x 3");
  good(0, 0) = std::nan("");
  REQUIRE_INVALID(act_deterministic(t, good, actions), "NaN");
  TemporaryFile file("ddpg_other_kind.ckpt");
  {
    CheckpointWriter out(file.path, "ppo");
    out.commit();
  }
  REQUIRE_INVALID(CheckpointReader(file.path, "ddpg"), "not a checkpoint of this kind");
}
