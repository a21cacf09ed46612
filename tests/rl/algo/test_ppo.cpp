// Tests for kspin/rl/algo/ppo.hpp: PPO's losses and their gradients, the rollout, resumption,
// reproducibility, learning, and PPO+H.
#include "rl/algo/support.hpp"
#include "support/helpers.hpp"

#include <kspin/rl/rl.hpp>

#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::rl;

namespace {
using Env = reach_target::Parameters;

PpoParameters small_ppo() {
  PpoParameters p;
  p.hidden = {6};
  p.environments = 2;
  p.steps_per_environment = 16;
  p.minibatch_size = 8;
  p.epochs = 2;
  p.learning_rate = 3e-3;
  p.total_steps = 2000;
  return p;
}

// Fills the trainer's minibatch with the first M samples of a fresh rollout and moves the policy
// and critic away from the ones that collected it, so that ratios and values leave the clip ranges.
template <class S> void prepare_off_policy_minibatch(PpoTrainer<Env, S>& t) {
  rl::detail::collect_rollout(t);
  const Index n = t.parameters.environments;
  for (Index b = 0; b < t.parameters.minibatch_size; ++b) {
    t.mb_observations.col(b) = t.rollout_observations.col(b);
    t.mb_actions.col(b) = t.rollout_actions.col(b);
    t.mb_old_log_probs[b] = t.rollout_log_probs[b];
    t.mb_old_values[b] = static_cast<double>(t.rollout_values[b]);
    t.mb_advantages[b] = t.advantages(b / n, b % n);
    t.mb_returns[b] = t.returns(b / n, b % n);
  }
  rl::detail::prepare_minibatch(t);
  Rng rng(77);
  for (Index i = 0; i < t.policy.mean_network.parameters.size(); ++i)
    t.policy.mean_network.parameters[i] += static_cast<S>(0.6 * standard_normal(rng));
  t.policy.log_std.array() += static_cast<S>(-0.3);
  for (Index i = 0; i < t.critic.parameters.size(); ++i) t.critic.parameters[i] += static_cast<S>(0.4 * standard_normal(rng));
}
}  // namespace

TEST_CASE("the clipped surrogate's gradient matches finite differences", "[rl][ppo]") {
  PpoParameters p = small_ppo();
  p.entropy_coefficient = 0.05;
  PpoTrainer<Env, double> t = make_ppo_trainer<double>(Env{}, p, 3);
  prepare_off_policy_minibatch(t);
  rl::detail::actor_loss_and_gradient(t);
  const Vector<double> analytic_network = t.policy_gradient.mean_network, analytic_log_std = t.policy_gradient.log_std;
  Index clipped = 0;
  for (Index b = 0; b < p.minibatch_size; ++b) clipped += t.mb_weights[b] == 0;
  CHECK(clipped > 0);                    // some samples are outside the clip range ...
  CHECK(clipped < p.minibatch_size);     // ... and some inside
  const auto loss_at = [&](Vector<double>& parameters, Index i, double delta) {
    const double saved = parameters[i];
    parameters[i] = saved + delta;
    const double loss = rl::detail::actor_loss_and_gradient(t);
    parameters[i] = saved;
    return loss;
  };
  const double h = 1e-6;
  for (Index i = 0; i < t.policy.mean_network.parameters.size(); ++i) {
    const double numeric = (loss_at(t.policy.mean_network.parameters, i, h) - loss_at(t.policy.mean_network.parameters, i, -h)) / (2 * h);
    REQUIRE(analytic_network[i] == Approx(numeric).margin(1e-6));
  }
  const double numeric = (loss_at(t.policy.log_std, 0, h) - loss_at(t.policy.log_std, 0, -h)) / (2 * h);
  CHECK(analytic_log_std[0] == Approx(numeric).margin(1e-6));
}

TEST_CASE("the clipped value loss's gradient matches finite differences", "[rl][ppo]") {
  for (const bool clip : {true, false}) {
    PpoParameters p = small_ppo();
    p.clip_value_loss = clip;
    p.value_clip_range = 0.05;
    p.value_coefficient = 0.7;
    PpoTrainer<Env, double> t = make_ppo_trainer<double>(Env{}, p, 4);
    prepare_off_policy_minibatch(t);
    rl::detail::critic_loss_and_gradient(t);
    const Vector<double> analytic = t.critic_gradient;
    // Both branches are taken: a sample whose clipped error is the larger and whose value left
    // the clip range has no gradient (d = 0), the others have one.
    Index flat = 0;
    for (Index b = 0; b < p.minibatch_size; ++b) flat += t.mb_d_values(0, b) == 0;
    if (clip) {
      CHECK(flat > 0);
      CHECK(flat < p.minibatch_size);
    } else {
      CHECK(flat == 0);
    }
    const double h = 1e-6;
    for (Index i = 0; i < t.critic.parameters.size(); ++i) {
      const double saved = t.critic.parameters[i];
      t.critic.parameters[i] = saved + h;
      const double up = rl::detail::critic_loss_and_gradient(t);
      t.critic.parameters[i] = saved - h;
      const double down = rl::detail::critic_loss_and_gradient(t);
      t.critic.parameters[i] = saved;
      REQUIRE(analytic[i] == Approx((up - down) / (2 * h)).margin(1e-6));
    }
  }
}

TEST_CASE("a truncated last step bootstraps from the critic's value of its final observation", "[rl][ppo]") {
  // ReachTarget truncates after 20 steps; a rollout of exactly 20 leaves the truncated step's final
  // observation in env.final_observations, so V(final observation) can be recomputed here.
  PpoParameters p = small_ppo();
  p.steps_per_environment = 20;
  p.normalize_observations = false;  // the critic sees the raw observation
  PpoTrainer<Env, double> t = make_ppo_trainer<double>(Env{}, p, 5);
  rl::detail::collect_rollout(t);
  for (Index c = 0; c < 2; ++c) {
    REQUIRE(t.truncated(19, c));
    REQUIRE_FALSE(t.terminated(19, c));
    const Vector<double> final_observation = t.env.final_observations.col(c);
    CHECK(final_observation != t.env.observations.col(c));  // the next episode has started
    MlpWorkspace<double> ws;
    const Matrix<double> input = final_observation;
    CHECK(t.next_values(19, c) == forward(t.critic, ws, input)(0, 0));
  }
}

TEST_CASE("a rollout stores what the policy did and bootstraps truncated episodes", "[rl][ppo]") {
  PpoParameters p = small_ppo();
  p.steps_per_environment = 30;  // ReachTarget truncates after 20 steps
  p.scale_rewards = false;
  p.minibatch_size = 4;
  PpoTrainer<Env, double> t = make_ppo_trainer<double>(Env{}, p, 5);
  rl::detail::collect_rollout(t);
  CHECK(environment_steps(t) == 60);
  REQUIRE(t.episode_log.size() == 2);  // one episode per copy, both truncated at step 20
  CHECK(t.episode_log[0].length == 20);
  CHECK_FALSE(t.episode_log[0].terminated);
  CHECK(t.episode_log[0].environment_steps == 40);
  for (Index c = 0; c < 2; ++c) {
    CHECK(t.truncated(19, c));
    CHECK(t.rewards(19, c) <= 0);
    // a truncated step bootstraps from V(final observation), not from the next episode's first state
    CHECK(t.next_values(19, c) != t.values(20, c));
    CHECK(t.next_values(18, c) == t.values(19, c));
    CHECK(t.returns(5, c) == Approx(t.advantages(5, c) + t.values(5, c)));
  }
  double sum = 0;
  for (Index s = 0; s < 20; ++s) sum += t.rewards(s, 0);
  CHECK(t.episode_log[0].episode_return == Approx(sum));  // unscaled rewards: the logged return
}

TEST_CASE("PPO learns the reach-target task", "[rl][ppo][learning]") {
  PpoParameters p;
  p.hidden = {16};
  p.environments = 4;
  p.steps_per_environment = 64;
  p.minibatch_size = 64;
  p.epochs = 4;
  p.learning_rate = 3e-3;
  p.total_steps = 40 * 256;
  PpoTrainer<Env, float> t = make_ppo_trainer(Env{}, p, 11);
  const auto act = [&](InMatrix<double> o, OutMatrix<double> a) { act_deterministic(t, o, a); };
  const EvaluationRecord before = evaluate_policy(Env{}, 20, 99, act);
  while (environment_steps(t) < p.total_steps) train_iteration(t);
  const EvaluationRecord after = evaluate_policy(Env{}, 20, 99, act);
  // Doing nothing earns about -20 E[x^2] = -6.7; the optimum about -0.9.
  CHECK(before.mean_return < -4.0);
  CHECK(after.mean_return > -2.0);
  CHECK(std::isfinite(t.last_update.actor_loss));
  CHECK(std::isfinite(t.last_update.critic_loss));
  CHECK(t.last_update.learning_rate < p.learning_rate);  // annealed
}

TEST_CASE("a PPO run resumed from a checkpoint continues bit for bit", "[rl][ppo][checkpoint]") {
  PpoParameters p = small_ppo();
  p.h_term.enabled = true;  // the segment buffer and its stream are part of the state
  p.h_term.buffer.segment_length = 4;
  p.h_term.buffer.capacity = 5;
  p.h_term.segments_per_update = 3;
  p.h_term.correction = OffPolicyCorrection::clipped_importance;
  testing::TemporaryDirectory dir("ppo_resume");
  const std::string path = (dir.path / "ppo.bin").string();
  PpoTrainer<Env, float> straight = make_ppo_trainer(Env{}, p, 21);
  for (int i = 0; i < 3; ++i) train_iteration(straight);
  PpoTrainer<Env, float> first = make_ppo_trainer(Env{}, p, 21);
  for (int i = 0; i < 2; ++i) train_iteration(first);
  {
    CheckpointWriter out(path, "ppo test");
    save_state(out, first);
    out.commit();
  }
  PpoTrainer<Env, float> resumed = make_ppo_trainer(Env{}, p, 21);
  {
    CheckpointReader in(path, "ppo test");
    load_state(in, resumed);
    in.finish();
  }
  resumed.episode_log.clear();
  train_iteration(resumed);
  CHECK(resumed.policy.mean_network.parameters == straight.policy.mean_network.parameters);
  CHECK(resumed.policy.log_std == straight.policy.log_std);
  CHECK(resumed.critic.parameters == straight.critic.parameters);
  CHECK(resumed.observation_stats.mean == straight.observation_stats.mean);
  CHECK(environment_steps(resumed) == environment_steps(straight));
  // the straight run's episodes of its third iteration are the resumed run's
  std::vector<double> tail;
  for (const EpisodeRecord& e : straight.episode_log)
    if (e.environment_steps > 2 * p.rollout_size()) tail.push_back(e.episode_return);
  std::vector<double> resumed_returns;
  for (const EpisodeRecord& e : resumed.episode_log) resumed_returns.push_back(e.episode_return);
  CHECK(resumed_returns == tail);
  // a checkpoint of another network size is refused
  PpoParameters wider = p;
  wider.hidden = {7};
  PpoTrainer<Env, float> other = make_ppo_trainer(Env{}, wider, 21);
  CheckpointReader in(path, "ppo test");
  REQUIRE_INVALID(load_state(in, other), "record 'actor'", "another configuration");
}

TEST_CASE("PPO is reproducible seed by seed", "[rl][ppo]") {
  const PpoParameters p = small_ppo();
  PpoTrainer<Env, float> a = make_ppo_trainer(Env{}, p, 8), b = make_ppo_trainer(Env{}, p, 8), c = make_ppo_trainer(Env{}, p, 9);
  for (int i = 0; i < 2; ++i) {
    train_iteration(a);
    train_iteration(b);
    train_iteration(c);
  }
  CHECK(a.policy.mean_network.parameters == b.policy.mean_network.parameters);
  CHECK(a.critic.parameters == b.critic.parameters);
  CHECK(a.policy.mean_network.parameters != c.policy.mean_network.parameters);
}

TEST_CASE("PPO+H adds the H-term's gradient to the actor's update", "[rl][ppo][hterm]") {
  PpoParameters p = small_ppo();
  p.h_term = HTermParameters::paper_literal();  // raw rewards: the sign of H^ below
  p.h_term.enabled = false;
  p.h_term.buffer.segment_length = 4;
  p.h_term.segments_per_update = 4;
  PpoTrainer<Env, float> plain = make_ppo_trainer(Env{}, p, 13);
  p.h_term.enabled = true;
  PpoTrainer<Env, float> with_h = make_ppo_trainer(Env{}, p, 13);
  train_iteration(plain);
  train_iteration(with_h);
  CHECK(std::isnan(plain.last_update.h_energy));
  CHECK(std::isfinite(with_h.last_update.h_energy));
  CHECK(with_h.last_update.h_energy > 0);  // H^ = -sum gamma^k R with R = -x^2 <= 0
  CHECK(with_h.segments.size >= 1);
  CHECK(with_h.policy.mean_network.parameters != plain.policy.mean_network.parameters);
  // the rollout itself is the same: H changes the update, not the collected data of iteration 1
  CHECK(with_h.rollout_actions == plain.rollout_actions);
  // and the critic, which H does not touch, learned from the same data
  CHECK(with_h.critic.parameters == plain.critic.parameters);
}

TEST_CASE("PPO rejects bad parameters and discrete actions", "[rl][ppo]") {
  PpoParameters p = small_ppo();
  p.minibatch_size = 33;  // rollout is 32
  REQUIRE_INVALID(make_ppo_trainer(Env{}, p, 1), "PpoParameters", "minibatch_size", "32");
  p = small_ppo();
  p.clip_range = 0;
  REQUIRE_INVALID(p.validate(), "PpoParameters", "clip_range");
  p = small_ppo();
  p.hidden = {4, 0};
  REQUIRE_INVALID(p.validate(), "hidden[1]");
  p.hidden = {64, 214748364864};  // a typo in a config: refused, not allocated
  REQUIRE_INVALID(p.validate(), "PpoParameters", "hidden[1] must lie in [1, 65536], got 214748364864");
  p = small_ppo();
  p.environments = 999999999999999999;  // the campaign's rl_config_ppo finding: N T overflowed in validate()
  REQUIRE_INVALID(p.validate(), "PpoParameters", "environments must lie in [1, 65536], got 999999999999999999");
  p = small_ppo();
  p.environments = 4;
  p.steps_per_environment = Index{1} << 30;
  REQUIRE_INVALID(p.validate(), "steps_per_environment must lie in [1, 536870912]");
  p = small_ppo();
  p.h_term.ratio_clip = 0;
  REQUIRE_INVALID(p.validate(), "PpoParameters: h_term: HTermParameters: ratio_clip");
  p = small_ppo();
  p.learning_rate = std::nan("");
  REQUIRE_INVALID(p.validate(), "learning_rate");
  p = small_ppo();
  p.epochs = Index{1} << 40;  // a CLI probe's finding: one iteration ran for ever, deaf to SIGTERM
  REQUIRE_INVALID(p.validate(), "PpoParameters", "epochs must lie in [1, 10000], got 1099511627776");
  p.epochs = 10000;
  p.validate();
  REQUIRE_INVALID(make_ppo_trainer(ShortestPathParameters{}, small_ppo(), 1), "continuous");
}
