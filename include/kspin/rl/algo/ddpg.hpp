// kspin/rl/algo/ddpg.hpp - DDPG (Lillicrap et al. 2016) with prioritized replay (Schaul et al.
// 2016) and the H-term add-on of Sec. 3.2 (DDPG+H), as a Trainer of kspin/rl/algo/training.hpp.
//
// Eq. 6 with a deterministic actor mu_theta and a critic Q_phi(s, a) (one MLP on [s; a]):
//   critic: min_phi (1 / 2B) sum_b w_b (Q_phi(s_b, a_b) - y_b)^2,
//           y_b = r_b + gamma (1 - terminated_b) Q_phi'(s'_b, mu_theta'(s'_b))   (target networks)
//   actor:  min_theta -(1 / B) sum_b Q_phi(s_b, mu_theta(s_b)) [+ lambda H^(theta)]
// (Eq. 6's constant 1 - gamma only rescales the actor's step and is dropped). w_b are PER's
// importance weights (1 with uniform replay). The targets follow with theta' <- (1 - tau) theta' +
// tau theta after every update. With the H-term enabled, lambda grad H^ (Eq. 5) is added to the actor's
// gradient on N' segments of the segment buffer D2, with the log-probabilities of Eq. 29's
// Gaussian N(mu_theta(s), delta^2 I) around the deterministic action (kspin/rl/hterm/h_gradient.hpp);
// every collected step is recorded into D2 with its behaviour log-probability under that Gaussian.
//
// Exploration: uniform random actions for the first warmup_steps environment steps, then
// mu_theta(s) + N(0, (noise_std * half_range)^2), clipped to the action box.
// Scalar: the networks are Mlp<S>, S = float by default (bench/configs/pendulum-ddpg.cfg, 10k
// steps: 6.5 s in float, 10.2 s in double); the replay buffer, D2 and the environments stay in double.
#pragma once

#include "kspin/rl/algo/checkpoint.hpp"
#include "kspin/rl/algo/config.hpp"
#include "kspin/rl/algo/replay.hpp"
#include "kspin/rl/algo/state_io.hpp"
#include "kspin/rl/algo/training.hpp"
#include "kspin/rl/common.hpp"
#include "kspin/rl/env/environment.hpp"
#include "kspin/rl/hterm/h_gradient.hpp"
#include "kspin/rl/hterm/segment_buffer.hpp"
#include "kspin/rl/nn/adam.hpp"
#include "kspin/rl/nn/mlp.hpp"
#include "kspin/rl/policy/deterministic.hpp"
#include "kspin/rl/random.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

namespace kspin::rl {

struct DdpgParameters {
  // networks (Table 4: 3 hidden layers of 256 for all networks)
  std::vector<Index> actor_hidden{256, 256, 256};
  std::vector<Index> critic_hidden{256, 256, 256};
  Activation hidden_activation = Activation::relu;  // Lillicrap et al.'s choice
  double actor_output_gain = 0.01;                   // orthogonal gain of the actor's last layer (small first actions)
  double critic_output_gain = 1.0;                   // and of the critic's
  // optimization (Table 4)
  double actor_learning_rate = 5e-4;   // Adam, > 0
  double critic_learning_rate = 5e-4;  // Adam, > 0
  double gamma = 0.995;                // discount, in (0, 1]
  double tau = 1e-3;                   // target update rate, in (0, 1]
  Index batch_size = 64;               // minibatch, in [1, 2^20]
  double critic_max_grad_norm = 0;     // clip the critic's gradient norm; 0: no clipping (>= 0)
  double actor_max_grad_norm = 0;      // the same for the actor (after adding the H-term)
  // collection (left open by the paper)
  Index environments = 1;              // copies stepped together, in [1, 65536]
  Index steps_per_iteration = 1000;    // environment steps (over all copies) per train_iteration, in [1, 2^31]
  Index warmup_steps = 10000;          // uniform random actions for the first steps; no update before, >= 0
  Index updates_per_step = 1;          // gradient updates after each environment step (per copy), in [1, 10000]
  double noise_std = 0.1;              // Gaussian exploration std as a fraction of the action half-range, >= 0
  // replay (Table 4: 10^6; PER as in Schaul et al. 2016)
  Index replay_capacity = 1000000;     // in [1, 2^31]
  bool use_per = true;                 // prioritized (true) or uniform replay
  double per_alpha = 0.6;              // >= 0
  double per_beta0 = 0.4;              // in [0, 1], annealed linearly to 1 over per_beta_steps
  double per_epsilon = 1e-6;           // > 0
  Index per_beta_steps = 1000000;      // environment steps over which beta reaches 1, >= 1 (the runner
                                       // sets it to its `steps`, so no config key)
  // the H-term (Sec. 3.2): lambda 2^-3 and K = 16 (Table 4), |D2| = 1000 (Sec. 4)
  // off; when enabled, HTermParameters::recommended_for_ddpg()'s setting, discounted with `gamma`
  HTermParameters h_term = disabled(HTermParameters::recommended_for_ddpg());

  static HTermParameters disabled(HTermParameters h) {
    h.enabled = false;
    return h;
  }

  void validate() const {
    constexpr const char* where = "DdpgParameters";
    detail::require_layer_widths(where, "actor_hidden", actor_hidden);
    detail::require_layer_widths(where, "critic_hidden", critic_hidden);
    detail::require(std::isfinite(actor_output_gain) && actor_output_gain >= 0, where,
                    "actor_output_gain must be finite and >= 0");
    detail::require(std::isfinite(critic_output_gain) && critic_output_gain >= 0, where,
                    "critic_output_gain must be finite and >= 0");
    detail::require(std::isfinite(actor_learning_rate) && actor_learning_rate > 0, where,
                    "actor_learning_rate must be finite and > 0, got ", actor_learning_rate);
    detail::require(std::isfinite(critic_learning_rate) && critic_learning_rate > 0, where,
                    "critic_learning_rate must be finite and > 0, got ", critic_learning_rate);
    detail::require(std::isfinite(gamma) && gamma > 0 && gamma <= 1, where, "gamma must lie in (0, 1], got ", gamma);
    detail::require(std::isfinite(tau) && tau > 0 && tau <= 1, where, "tau must lie in (0, 1], got ", tau);
    // Upper bounds on each iteration's work and memory, so that a typo cannot make one iteration
    // endless or allocate without bound
    detail::require(batch_size >= 1 && batch_size <= (Index{1} << 20), where, "batch_size must lie in [1, 2^20], got ",
                    batch_size);
    detail::require(std::isfinite(critic_max_grad_norm) && critic_max_grad_norm >= 0, where,
                    "critic_max_grad_norm must be finite and >= 0 (0: off)");
    detail::require(std::isfinite(actor_max_grad_norm) && actor_max_grad_norm >= 0, where,
                    "actor_max_grad_norm must be finite and >= 0 (0: off)");
    detail::require(environments >= 1 && environments <= 65536, where, "environments must lie in [1, 65536], got ",
                    environments);
    detail::require(steps_per_iteration >= 1 && steps_per_iteration <= (Index{1} << 31), where,
                    "steps_per_iteration must lie in [1, 2^31], got ", steps_per_iteration);
    detail::require(warmup_steps >= 0, where, "warmup_steps must be >= 0, got ", warmup_steps);
    detail::require(updates_per_step >= 1 && updates_per_step <= 10000, where,
                    "updates_per_step must lie in [1, 10000], got ", updates_per_step);
    detail::require(std::isfinite(noise_std) && noise_std >= 0, where, "noise_std must be finite and >= 0, got ", noise_std);
    detail::require(replay_capacity >= 1 && replay_capacity <= (Index{1} << 31), where,
                    "replay_capacity must lie in [1, 2^31], got ", replay_capacity);
    detail::require(std::isfinite(per_alpha) && per_alpha >= 0, where, "per_alpha must be finite and >= 0, got ", per_alpha);
    detail::require(std::isfinite(per_beta0) && per_beta0 >= 0 && per_beta0 <= 1, where,
                    "per_beta0 must lie in [0, 1], got ", per_beta0);
    detail::require(std::isfinite(per_epsilon) && per_epsilon > 0, where, "per_epsilon must be finite and > 0, got ",
                    per_epsilon);
    detail::require(per_beta_steps >= 1, where, "per_beta_steps must be >= 1, got ", per_beta_steps);
    detail::validate_nested(h_term, where, "h_term");  // config keys use_h_term, h_*, segment_*
  }
};

// The replay buffer's parameters of a DDPG configuration.
inline ReplayParameters replay_parameters(const DdpgParameters& p) {
  return {p.replay_capacity, p.use_per, p.per_alpha, p.per_beta0, p.per_epsilon};
}

// Every field, the nested H-term and segment-buffer parameters flat with prefixes h_ and segment_
// (visit_h_term_fields, shared with PPO).
template <class V> void visit_fields(DdpgParameters& p, V&& visit) {
  visit("actor_hidden", p.actor_hidden);
  visit("critic_hidden", p.critic_hidden);
  visit("hidden_activation", p.hidden_activation);
  visit("actor_output_gain", p.actor_output_gain);
  visit("critic_output_gain", p.critic_output_gain);
  visit("actor_learning_rate", p.actor_learning_rate);
  visit("critic_learning_rate", p.critic_learning_rate);
  visit("gamma", p.gamma);
  visit("tau", p.tau);
  visit("batch_size", p.batch_size);
  visit("critic_max_grad_norm", p.critic_max_grad_norm);
  visit("actor_max_grad_norm", p.actor_max_grad_norm);
  visit("environments", p.environments);
  visit("steps_per_iteration", p.steps_per_iteration);
  visit("warmup_steps", p.warmup_steps);
  visit("updates_per_step", p.updates_per_step);
  visit("noise_std", p.noise_std);
  visit("replay_capacity", p.replay_capacity);
  visit("use_per", p.use_per);
  visit("per_alpha", p.per_alpha);
  visit("per_beta0", p.per_beta0);
  visit("per_epsilon", p.per_epsilon);
  // the shared h_* / segment_* keys, and DDPG's own h_delta (Eq. 29's std) after h_segments
  visit_h_term_fields(p.h_term, visit, [&] { visit("h_delta", p.h_term.delta); });
}

// ---------------------------------------------------------------- losses and their gradients
// Buffers of one update, sized for a batch on first use and reused afterwards.
template <class S> struct DdpgWorkspace {
  DeterministicActorWorkspace<S> actor, target_actor, h_actor;
  MlpWorkspace<S> critic, target_critic;
  Matrix<S> observations, actions, next_observations;  // the minibatch in S
  Vector<S> rewards, not_terminal, weights;
  Vector<S> targets;          // y_b
  Vector<S> td_errors;        // Q - y
  Matrix<S> critic_input;     // (O + A) x B: [s; a]
  Matrix<S> d_q;              // 1 x B
  Matrix<S> d_critic_input;   // (O + A) x B
  Vector<S> critic_scratch;   // parameter gradient of the critic, discarded in the actor step
  Vector<S> critic_gradient, actor_gradient;
  Vector<double> td_double;   // for update_priorities
  ReplaySample sample;
  SegmentBatch segments;
  Matrix<S> act_observations;  // O x N, for collection and act_deterministic
  Matrix<S> collect_mean;      // A x N: mu_theta of the collected observations
  Matrix<double> step_actions;  // A x N
  Matrix<double> previous_observations;  // O x N
};

namespace detail {
template <class S> void fill_critic_input(Matrix<S>& input, const InMatrix<S>& observations, const InMatrix<S>& actions) {
  const Index o = observations.rows(), a = actions.rows(), b = observations.cols();
  if (input.rows() != o + a || input.cols() != b) input.resize(o + a, b);
  input.topRows(o) = observations;
  input.bottomRows(a) = actions;
}
template <class S> void resize_to(Matrix<S>& m, Index rows, Index cols) {
  if (m.rows() != rows || m.cols() != cols) m.resize(rows, cols);
}
template <class S> void resize_to(Vector<S>& v, Index size) {
  if (v.size() != size) v.resize(size);
}
}  // namespace detail

// y_b = r_b + gamma (1 - terminated_b) Q'(s'_b, mu'(s'_b)) into ws.targets (Eq. 6's y with target networks).
template <class S>
void ddpg_targets(const DeterministicActor<S>& target_actor, const Mlp<S>& target_critic, DdpgWorkspace<S>& ws,
                  const InMatrix<S>& next_observations, const InVector<S>& rewards, const InVector<S>& not_terminal,
                  double gamma) {
  const Eigen::Ref<const Matrix<S>> next_actions = actor_actions(target_actor, ws.target_actor, next_observations);
  detail::fill_critic_input(ws.critic_input, next_observations, next_actions);
  const Eigen::Ref<const Matrix<S>> q_next = forward(target_critic, ws.target_critic, ws.critic_input);
  detail::resize_to(ws.targets, rewards.size());
  ws.targets = rewards + static_cast<S>(gamma) * not_terminal.cwiseProduct(q_next.row(0).transpose());
}

// The critic's loss (1 / 2B) sum_b w_b (Q(s_b, a_b) - y_b)^2 (Eq. 6); ADDS its gradient into
// `gradient` and leaves the TD errors Q - y in ws.td_errors.
template <class S>
double ddpg_critic_loss_gradient(const Mlp<S>& critic, DdpgWorkspace<S>& ws, const InMatrix<S>& observations,
                                 const InMatrix<S>& actions, const InVector<S>& targets, const InVector<S>& weights,
                                 OutVector<S> gradient) {
  constexpr const char* where = "ddpg_critic_loss_gradient";
  const Index b = observations.cols();
  detail::require(actions.cols() == b && targets.size() == b && weights.size() == b, where,
                  "observations, actions, targets and weights must have ", b, " samples");
  detail::fill_critic_input(ws.critic_input, observations, actions);
  const Eigen::Ref<const Matrix<S>> q = forward(critic, ws.critic, ws.critic_input);
  detail::resize_to(ws.td_errors, b);
  ws.td_errors = q.row(0).transpose() - targets;
  detail::resize_to(ws.d_q, 1, b);
  const S inverse_batch = S(1) / static_cast<S>(b);
  ws.d_q.row(0) = (weights.cwiseProduct(ws.td_errors) * inverse_batch).transpose();
  backward(critic, ws.critic, ws.d_q, gradient);
  return 0.5 * static_cast<double>((weights.array() * ws.td_errors.array().square()).sum()) / static_cast<double>(b);
}

// The actor's loss -(1 / B) sum_b Q(s_b, mu(s_b)); ADDS its gradient into `gradient` through the
// critic's input gradient dQ/da (the deterministic policy gradient).
template <class S>
double ddpg_actor_loss_gradient(const DeterministicActor<S>& actor, const Mlp<S>& critic, DdpgWorkspace<S>& ws,
                                const InMatrix<S>& observations, OutVector<S> gradient) {
  const Index b = observations.cols(), o = observations.rows();
  const Eigen::Ref<const Matrix<S>> mu = actor_actions(actor, ws.actor, observations);
  detail::fill_critic_input(ws.critic_input, observations, mu);
  const Eigen::Ref<const Matrix<S>> q = forward(critic, ws.critic, ws.critic_input);
  const double loss = -static_cast<double>(q.sum()) / static_cast<double>(b);
  detail::resize_to(ws.d_q, 1, b);
  ws.d_q.setConstant(S(-1) / static_cast<S>(b));
  detail::resize_to(ws.critic_scratch, critic.parameter_count());
  ws.critic_scratch.setZero();
  detail::resize_to(ws.d_critic_input, critic.input_size(), b);
  backward(critic, ws.critic, ws.d_q, ws.critic_scratch, ws.d_critic_input);
  accumulate_actor_gradient(actor, ws.actor, ws.d_critic_input.bottomRows(critic.input_size() - o), gradient);
  return loss;
}

// theta' <- (1 - tau) theta' + tau theta (soft target update).
template <class S> void soft_update(OutVector<S> target, const InVector<S>& online, double tau) {
  constexpr const char* where = "soft_update";
  detail::require(target.size() == online.size(), where, "target and online must have the same size");
  detail::require(std::isfinite(tau) && tau > 0 && tau <= 1, where, "tau must lie in (0, 1], got ", tau);
  const S t = static_cast<S>(tau);
  target = (S(1) - t) * target + t * online;
}

// ---------------------------------------------------------------- the trainer
// Plain data: copies of the parameters and the environment's, no reference to the caller's objects.
// Its workspaces, buffers and random streams change on every call, so one trainer belongs to one
// thread at a time (the runner gives each seed its own); copying it forks the run.
template <class Env, class S = float> struct DdpgTrainer {
  using Scalar = S;
  DdpgParameters parameters;
  DeterministicActor<S> actor, target_actor;
  Mlp<S> critic, target_critic;
  AdamState<S> actor_adam, critic_adam;
  AdamHyperparameters actor_optimizer, critic_optimizer;
  ReplayBuffer replay;
  SegmentBuffer segments;  // D2 (used when parameters.h_term.enabled)
  VectorEnvironment<Env> env;
  Rng exploration_rng, replay_rng, segment_rng;
  std::int64_t steps = 0;    // environment steps over all copies
  std::int64_t updates = 0;  // gradient updates
  std::vector<EpisodeRecord> episode_log;
  UpdateStatistics last_update;
  DdpgWorkspace<S> ws;
};

template <class S = float, class Env>
DdpgTrainer<Env, S> make_ddpg_trainer(const Env& environment, const DdpgParameters& parameters, std::uint64_t seed) {
  static_assert(check_environment<Env>());
  parameters.validate();
  DdpgTrainer<Env, S> t;
  t.parameters = parameters;
  t.env = make_vector_environment(environment, parameters.environments);
  const EnvironmentSpec& s = t.env.spec;
  detail::require(s.action_count == 0, "make_ddpg_trainer", "DDPG needs continuous (Box) actions; ", s.name,
                  " has discrete actions");
  const Index o = s.observation_size, a = s.action_size, n = parameters.environments;
  const Vector<S> low = s.action_low.template cast<S>(), high = s.action_high.template cast<S>();
  MlpArchitecture actor_architecture{o, parameters.actor_hidden, a, parameters.hidden_activation, Activation::tanh};
  t.actor = make_deterministic_actor<S>(actor_architecture, low, high, mix_seed(seed, 1), parameters.actor_output_gain);
  t.critic = make_mlp<S>(
      MlpArchitecture{o + a, parameters.critic_hidden, 1, parameters.hidden_activation, Activation::identity});
  initialize_orthogonal(t.critic, mix_seed(seed, 2), std::sqrt(2.0), parameters.critic_output_gain);
  t.target_actor = t.actor;
  t.target_critic = t.critic;
  t.actor_adam = make_adam_state<S>(t.actor.network.parameter_count());
  t.critic_adam = make_adam_state<S>(t.critic.parameter_count());
  t.actor_optimizer.learning_rate = parameters.actor_learning_rate;
  t.critic_optimizer.learning_rate = parameters.critic_learning_rate;
  t.replay = make_replay_buffer(replay_parameters(parameters), o, a);
  if (parameters.h_term.enabled) t.segments = make_segment_buffer(parameters.h_term.buffer, parameters.gamma, o, a, n);
  t.exploration_rng.reseed(mix_seed(seed, 3));
  t.replay_rng.reseed(mix_seed(seed, 4));
  t.segment_rng.reseed(mix_seed(seed, 5));
  reset(t.env, mix_seed(seed, 6));
  // preallocate the workspaces of collection and of one update
  const Index b = parameters.batch_size;
  t.ws.act_observations.resize(o, n);
  t.ws.collect_mean = Matrix<S>::Zero(a, n);
  t.ws.step_actions.resize(a, n);
  t.ws.previous_observations.resize(o, n);
  t.ws.observations.resize(o, b);
  t.ws.actions.resize(a, b);
  t.ws.next_observations.resize(o, b);
  t.ws.rewards.resize(b);
  t.ws.not_terminal.resize(b);
  t.ws.weights.resize(b);
  t.ws.targets.resize(b);
  t.ws.td_errors.resize(b);
  t.ws.critic_input.resize(o + a, b);
  t.ws.d_q.resize(1, b);
  t.ws.d_critic_input.resize(o + a, b);
  t.ws.critic_scratch = Vector<S>::Zero(t.critic.parameter_count());
  t.ws.critic_gradient = Vector<S>::Zero(t.critic.parameter_count());
  t.ws.actor_gradient = Vector<S>::Zero(t.actor.network.parameter_count());
  t.ws.td_double.resize(b);
  return t;
}

template <class Env, class S> std::int64_t environment_steps(const DdpgTrainer<Env, S>& t) { return t.steps; }

// mu_theta(s) for a batch of observations (observation_size x E -> action_size x E).
template <class Env, class S>
void act_deterministic(DdpgTrainer<Env, S>& t, InMatrix<double> observations, OutMatrix<double> actions) {
  constexpr const char* where = "act_deterministic (DDPG)";
  detail::require(observations.rows() == t.env.spec.observation_size, where, "observations must have ",
                  t.env.spec.observation_size, " rows, got ", observations.rows());
  detail::require(actions.rows() == t.env.spec.action_size && actions.cols() == observations.cols(), where,
                  "actions must be ", t.env.spec.action_size, " x ", observations.cols());
  detail::resize_to(t.ws.act_observations, observations.rows(), observations.cols());
  t.ws.act_observations = observations.template cast<S>();
  actions = actor_actions(t.actor, t.ws.actor, t.ws.act_observations).template cast<double>();
}

// One gradient update: critic on a replay minibatch, actor (+ lambda grad H^), soft targets,
// new priorities.
template <class Env, class S> void ddpg_update(DdpgTrainer<Env, S>& t) {
  const DdpgParameters& p = t.parameters;
  DdpgWorkspace<S>& ws = t.ws;
  const double beta = replay_beta(t.replay.parameters, static_cast<double>(t.steps) / static_cast<double>(p.per_beta_steps));
  sample_replay(t.replay, p.batch_size, beta, t.replay_rng, ws.sample);
  ws.observations = ws.sample.observations.template cast<S>();
  ws.actions = ws.sample.actions.template cast<S>();
  ws.next_observations = ws.sample.next_observations.template cast<S>();
  ws.rewards = ws.sample.rewards.template cast<S>();
  ws.not_terminal = (1.0 - ws.sample.terminated.array()).matrix().template cast<S>();
  ws.weights = ws.sample.weights.template cast<S>();

  ddpg_targets(t.target_actor, t.target_critic, ws, ws.next_observations, ws.rewards, ws.not_terminal, p.gamma);
  ws.critic_gradient.setZero();
  t.last_update.critic_loss =
      ddpg_critic_loss_gradient(t.critic, ws, ws.observations, ws.actions, ws.targets, ws.weights, ws.critic_gradient);
  finite_clipped_gradient<S>(ws.critic_gradient, p.critic_max_grad_norm, "DDPG critic");
  adam_step(t.critic_adam, t.critic_optimizer, t.critic.parameters, ws.critic_gradient);
  ws.td_double = ws.td_errors.template cast<double>();
  update_priorities(t.replay, ws.sample.indices, ws.td_double);

  ws.actor_gradient.setZero();
  t.last_update.actor_loss = ddpg_actor_loss_gradient(t.actor, t.critic, ws, ws.observations, ws.actor_gradient);
  if (p.h_term.enabled && t.segments.size >= 1) {
    // Eq. 6's + lambda H: lambda grad H^ (Eq. 5) with Eq. 29's Gaussian on N' segments of D2
    sample_segments(t.segments, p.h_term.segments_per_update, t.segment_rng, ws.segments);
    accumulate_h_term_gradient(t.actor, ws.h_actor, ws.segments, p.h_term, p.gamma, OutVector<S>(ws.actor_gradient));
    t.last_update.h_energy = segment_energy(ws.segments, p.gamma);
  }
  finite_clipped_gradient<S>(ws.actor_gradient, p.actor_max_grad_norm, "DDPG actor");
  adam_step(t.actor_adam, t.actor_optimizer, t.actor.network.parameters, ws.actor_gradient);

  soft_update<S>(t.target_critic.parameters, t.critic.parameters, p.tau);
  soft_update<S>(t.target_actor.network.parameters, t.actor.network.parameters, p.tau);
  t.last_update.learning_rate = p.actor_learning_rate;
  ++t.updates;
}

namespace detail {
// log N(a; mu, delta^2 I), Eq. 29's behaviour density of a collected action.
template <class A, class M> double fixed_std_log_prob(const A& action, const M& mean, double delta) {
  double quadratic = 0;
  for (Index i = 0; i < action.size(); ++i) {
    const double z = (action[i] - static_cast<double>(mean[i])) / delta;
    quadratic += z * z;
  }
  const double dims = static_cast<double>(action.size());
  return -0.5 * quadratic - dims * (std::log(delta) + 0.5 * std::log(2.0 * std::numbers::pi));
}
}  // namespace detail

// One environment step of every copy with exploration, stored into the replay (and D2).
template <class Env, class S> void ddpg_collect_step(DdpgTrainer<Env, S>& t) {
  const DdpgParameters& p = t.parameters;
  DdpgWorkspace<S>& ws = t.ws;
  const EnvironmentSpec& s = t.env.spec;
  const Index n = environment_count(t.env);
  const bool warmup = t.steps < p.warmup_steps;
  const bool need_mean = !warmup || p.h_term.enabled;
  ws.previous_observations = t.env.observations;
  if (need_mean) {
    ws.act_observations = t.env.observations.template cast<S>();
    ws.collect_mean = actor_actions(t.actor, ws.actor, ws.act_observations);
  }
  const Matrix<S>& mean = ws.collect_mean;
  for (Index e = 0; e < n; ++e) {
    for (Index i = 0; i < s.action_size; ++i) {
      const double low = s.action_low[i], high = s.action_high[i];
      double value = 0;
      if (warmup) {
        value = uniform(t.exploration_rng, low, high);
      } else {
        const double noise = p.noise_std * 0.5 * (high - low) * standard_normal(t.exploration_rng);
        value = std::clamp(static_cast<double>(mean(i, e)) + noise, low, high);
      }
      ws.step_actions(i, e) = value;
    }
  }
  step(t.env, ws.step_actions);
  t.steps += n;
  for (Index e = 0; e < n; ++e) {
    const std::size_t k = static_cast<std::size_t>(e);
    const bool ended = t.env.terminated[k] || t.env.truncated[k];
    // a truncated episode bootstraps from its last observation: only `terminated` is terminal
    const InVector<double> next = ended ? t.env.final_observations.col(e) : t.env.observations.col(e);
    add_transition(t.replay, ws.previous_observations.col(e), ws.step_actions.col(e), t.env.rewards[e], next,
                   t.env.terminated[k]);
    if (p.h_term.enabled) {
      const double log_prob = detail::fixed_std_log_prob(ws.step_actions.col(e), mean.col(e), p.h_term.delta);
      record_step(t.segments, e, ws.previous_observations.col(e), ws.step_actions.col(e), t.env.rewards[e], ended,
                  log_prob);
    }
  }
  for (const FinishedEpisode& f : t.env.finished)
    t.episode_log.push_back({t.steps, f.episode_return, f.length, f.terminated});
  t.env.finished.clear();
}

// steps_per_iteration environment steps, each followed (after warmup) by updates_per_step
// updates per copy.
template <class Env, class S> void train_iteration(DdpgTrainer<Env, S>& t) {
  const DdpgParameters& p = t.parameters;
  const std::int64_t end = t.steps + p.steps_per_iteration;
  const Index n = environment_count(t.env);
  while (t.steps < end) {
    ddpg_collect_step(t);
    if (t.steps >= p.warmup_steps && t.replay.size >= p.batch_size)
      for (Index u = 0; u < p.updates_per_step * n; ++u) ddpg_update(t);
  }
}

// ---------------------------------------------------------------- checkpoints

// The complete state: networks, targets, Adam moments, replay and D2 contents, environment
// states and observations, random streams, counters and the episode log.
template <class Env, class S> void save_state(CheckpointWriter& out, const DdpgTrainer<Env, S>& t) {
  out.write("actor", t.actor.network.parameters);
  out.write("target_actor", t.target_actor.network.parameters);
  out.write("critic", t.critic.parameters);
  out.write("target_critic", t.target_critic.parameters);
  save_adam(out, "actor_adam", t.actor_adam);
  save_adam(out, "critic_adam", t.critic_adam);
  save_replay(out, t.replay, "replay.");
  if (t.parameters.h_term.enabled) save_segment_buffer(out, "d2", t.segments);
  save_vector_environment(out, "env", t.env);
  save_rng(out, "rng.exploration", t.exploration_rng);
  save_rng(out, "rng.replay", t.replay_rng);
  save_rng(out, "rng.segment", t.segment_rng);
  out.write("steps", t.steps);
  out.write("updates", t.updates);
  out.write_bytes("episode_log", t.episode_log);
  out.write_bytes("last_update", t.last_update);
}

// Restores save_state's records into a trainer made with the same environment and parameters.
template <class Env, class S> void load_state(CheckpointReader& in, DdpgTrainer<Env, S>& t) {
  in.read("actor", t.actor.network.parameters, t.actor.network.parameter_count());
  in.read("target_actor", t.target_actor.network.parameters, t.target_actor.network.parameter_count());
  in.read("critic", t.critic.parameters, t.critic.parameter_count());
  in.read("target_critic", t.target_critic.parameters, t.target_critic.parameter_count());
  load_adam(in, "actor_adam", t.actor_adam);
  load_adam(in, "critic_adam", t.critic_adam);
  load_replay(in, t.replay, "replay.");
  if (t.parameters.h_term.enabled) load_segment_buffer(in, "d2", t.segments);
  load_vector_environment(in, "env", t.env);
  load_rng(in, "rng.exploration", t.exploration_rng);
  load_rng(in, "rng.replay", t.replay_rng);
  load_rng(in, "rng.segment", t.segment_rng);
  in.read("steps", t.steps);
  in.read("updates", t.updates);
  in.read_bytes("episode_log", t.episode_log, in.peek_rows("episode_log"));
  in.read_bytes("last_update", t.last_update);
}

}  // namespace kspin::rl
