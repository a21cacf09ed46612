// kspin/rl/algo/ppo.hpp - PPO with GAE (Schulman et al. 2017), and PPO+H: the actor maximizes
// J - lambda H with the H-term of Sec. 3.2 (Eq. 5-6).
//
// The implementation details are those of the reference implementations (OpenAI baselines'
// ppo2, CleanRL's ppo_continuous_action, "The 37 Implementation Details of PPO"):
//   - N environment copies stepped together for T steps per rollout (VectorEnvironment);
//   - running observation normalization (clipped to +-observation_clip), reward scaling by the
//     running std of the discounted return (clipped to +-reward_clip);
//   - GAE(gamma, lambda) with truncated episodes bootstrapped from their final observation;
//   - `epochs` passes over the rollout in shuffled minibatches; advantages normalized per
//     minibatch; the clipped surrogate  min(r A, clip(r, 1 - eps, 1 + eps) A),  r = pi / pi_old;
//   - a separate critic with the clipped value loss  0.5 max((V - R)^2, (V_old + clip(V - V_old,
//     -eps_v, eps_v) - R)^2);
//   - orthogonal initialization, a state-independent log-std, Adam (epsilon 1e-5) with the
//     learning rate annealed linearly to 0, gradient norms clipped per network;
//   - an optional entropy bonus.
// PPO+H: every actor minibatch step also ADDS lambda grad H^ (Eq. 5) computed on N' segments
// drawn from the segment buffer D2, which every collected step is recorded into (raw
// observations, normalized with the current statistics when the gradient is taken).
//
// The networks compute in S (float by default: Eigen vectorizes float tanh; double tanh is a
// scalar loop); environments, normalizers and advantages stay in double.
#pragma once

#include "kspin/rl/algo/config.hpp"
#include "kspin/rl/algo/state_io.hpp"
#include "kspin/rl/algo/training.hpp"
#include "kspin/rl/common.hpp"
#include "kspin/rl/env/environment.hpp"
#include "kspin/rl/hterm/h_gradient.hpp"
#include "kspin/rl/hterm/segment_buffer.hpp"
#include "kspin/rl/nn/adam.hpp"
#include "kspin/rl/nn/mlp.hpp"
#include "kspin/rl/policy/gaussian.hpp"
#include "kspin/rl/random.hpp"
#include "kspin/rl/train/gae.hpp"
#include "kspin/rl/train/running_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

namespace kspin::rl {

// Defaults: the paper's Table 4 where it gives a value (learning rate, gamma, GAE lambda, 3
// hidden layers of 256, minibatch 32, lambda = 2^-3, K = 16), the reference implementations'
// (CleanRL) otherwise.
struct PpoParameters {
  std::vector<Index> hidden{256, 256, 256};   // hidden widths of the actor and of the critic (Table 4)
  Activation activation = Activation::tanh;   // after every hidden layer
  Index environments = 1;                     // N copies stepped together, in [1, 65536]
  Index steps_per_environment = 2048;         // T steps per copy per rollout, >= 1; N T <= 2^31
  Index minibatch_size = 32;                  // Table 4; in [1, N T]
  Index epochs = 10;                          // passes over each rollout, in [1, 10000]
  double learning_rate = 3e-4;                // Adam step size of both networks (Table 4), > 0
  bool anneal_learning_rate = true;           // linearly to 0 over total_steps
  Index total_steps = 1000000;                // environment steps of the whole run (sets the annealing; the
                                              // runner sets it to its `steps`, so no config key), >= 1
  double adam_epsilon = 1e-5;                 // the reference implementations' Adam epsilon, > 0
  double gamma = 0.99;                        // discount (Table 4), in (0, 1]
  double gae_lambda = 0.95;                   // GAE parameter (Table 4), in [0, 1]
  double clip_range = 0.2;                    // surrogate clip eps, > 0
  bool clip_value_loss = true;
  double value_clip_range = 0.2;              // eps_v of the clipped value loss, > 0
  double value_coefficient = 0.5;             // scale of the critic's loss, > 0
  double entropy_coefficient = 0.0;           // entropy bonus, >= 0
  double max_gradient_norm = 0.5;             // per network; 0 disables clipping
  bool normalize_advantages = true;           // per minibatch
  bool normalize_observations = true;
  double observation_clip = 10;               // > 0
  bool scale_rewards = true;
  double reward_clip = 10;                    // > 0
  double initial_log_std = 0.0;               // log sigma at the start (finite)
  // PPO+H (Sec. 3.2): off; when enabled, HTermParameters::recommended_for_ppo()'s setting
  // (HTermParameters::paper_literal() for the paper's), discounted with `gamma`
  HTermParameters h_term{};

  Index rollout_size() const { return environments * steps_per_environment; }

  void validate() const {
    constexpr const char* where = "PpoParameters";
    detail::require_layer_widths(where, "hidden", hidden);
    constexpr Index largest_rollout = Index{1} << 31;  // the rollout's columns: one matrix of them
    detail::require(environments >= 1 && environments <= 65536, where, "environments must lie in [1, 65536], got ",
                    environments);
    detail::require(steps_per_environment >= 1 && steps_per_environment <= largest_rollout / environments, where,
                    "steps_per_environment must lie in [1, ", largest_rollout / environments,
                    "] (environments x steps_per_environment at most 2^31), got ", steps_per_environment);
    detail::require(minibatch_size >= 1 && minibatch_size <= rollout_size(), where,
                    "minibatch_size must lie in [1, environments * steps_per_environment = ", rollout_size(), "], got ",
                    minibatch_size);
    // An upper bound on each iteration's work, so that a typo cannot make one iteration endless
    detail::require(epochs >= 1 && epochs <= 10000, where, "epochs must lie in [1, 10000], got ", epochs);
    detail::require(std::isfinite(learning_rate) && learning_rate > 0, where, "learning_rate must be finite and > 0");
    detail::require(total_steps >= 1, where, "total_steps must be >= 1, got ", total_steps);
    detail::require(std::isfinite(adam_epsilon) && adam_epsilon > 0, where, "adam_epsilon must be finite and > 0");
    detail::require(std::isfinite(gamma) && gamma > 0 && gamma <= 1, where, "gamma must lie in (0, 1]");
    detail::require(std::isfinite(gae_lambda) && gae_lambda >= 0 && gae_lambda <= 1, where, "gae_lambda must lie in [0, 1]");
    detail::require(std::isfinite(clip_range) && clip_range > 0, where, "clip_range must be finite and > 0");
    detail::require(std::isfinite(value_clip_range) && value_clip_range > 0, where,
                    "value_clip_range must be finite and > 0");
    detail::require(std::isfinite(value_coefficient) && value_coefficient > 0, where,
                    "value_coefficient must be finite and > 0");
    detail::require(std::isfinite(entropy_coefficient) && entropy_coefficient >= 0, where,
                    "entropy_coefficient must be finite and >= 0");
    detail::require(std::isfinite(max_gradient_norm) && max_gradient_norm >= 0, where,
                    "max_gradient_norm must be finite and >= 0 (0 disables clipping)");
    detail::require(std::isfinite(observation_clip) && observation_clip > 0, where, "observation_clip must be finite and > 0");
    detail::require(std::isfinite(reward_clip) && reward_clip > 0, where, "reward_clip must be finite and > 0");
    detail::require(std::isfinite(initial_log_std), where, "initial_log_std must be finite");
    detail::validate_nested(h_term, where, "h_term");  // config keys use_h_term, h_*, segment_*
  }
};

// The keys of a `key = value` config file (kspin/rl/algo/config.hpp).
template <class V> void visit_fields(PpoParameters& p, V&& visit) {
  visit("hidden", p.hidden);
  visit("activation", p.activation);
  visit("environments", p.environments);
  visit("steps_per_environment", p.steps_per_environment);
  visit("minibatch_size", p.minibatch_size);
  visit("epochs", p.epochs);
  visit("learning_rate", p.learning_rate);
  visit("anneal_learning_rate", p.anneal_learning_rate);
  visit("adam_epsilon", p.adam_epsilon);
  visit("gamma", p.gamma);
  visit("gae_lambda", p.gae_lambda);
  visit("clip_range", p.clip_range);
  visit("clip_value_loss", p.clip_value_loss);
  visit("value_clip_range", p.value_clip_range);
  visit("value_coefficient", p.value_coefficient);
  visit("entropy_coefficient", p.entropy_coefficient);
  visit("max_gradient_norm", p.max_gradient_norm);
  visit("normalize_advantages", p.normalize_advantages);
  visit("normalize_observations", p.normalize_observations);
  visit("observation_clip", p.observation_clip);
  visit("scale_rewards", p.scale_rewards);
  visit("reward_clip", p.reward_clip);
  visit("initial_log_std", p.initial_log_std);
  visit_h_term_fields(p.h_term, visit);
}

// Everything one seed's PPO run holds; make it with make_ppo_trainer. Plain data: it owns copies of
// the parameters and the environment's, no reference to the caller's objects. Its workspaces and
// random streams change on every call, so one trainer belongs to one thread at a time (the runner
// gives each seed its own); copying it forks the run.
template <class Env, class S = float> struct PpoTrainer {
  PpoParameters parameters;
  VectorEnvironment<Env> env;
  GaussianPolicy<S> policy;
  Mlp<S> critic;
  AdamState<S> actor_adam, log_std_adam, critic_adam;
  AdamHyperparameters adam;
  RunningMeanStd observation_stats;
  RewardScaler reward_scaler;
  SegmentBuffer segments;  // D2 (used when parameters.h_term.enabled)
  Rng action_rng, shuffle_rng, segment_rng;
  std::int64_t iteration = 0;

  // rollout storage: sample j = t N + n (step t of copy n)
  Matrix<S> rollout_observations, rollout_actions;
  Vector<S> rollout_log_probs, rollout_values;
  Matrix<double> rewards, values, next_values, advantages, returns;  // T x N
  BoolMatrix terminated, truncated;
  // workspaces
  GaussianPolicyWorkspace<S> policy_ws, h_ws;
  MlpWorkspace<S> critic_ws;
  GaussianPolicyGradient<S> policy_gradient;
  Vector<S> critic_gradient;
  Matrix<double> normalized;                   // observation_size x max(N, minibatch)
  Matrix<S> step_observations, step_actions;   // per rollout step, N columns
  Matrix<double> env_actions, acted_observations;
  Vector<double> step_rewards;
  std::vector<bool> step_ended;
  Matrix<double> segment_observations;  // D2 batch observations, normalized
  Vector<S> step_log_probs;
  Matrix<S> mb_observations, mb_actions, mb_d_values;
  Vector<S> mb_old_log_probs, mb_new_log_probs, mb_weights;
  Vector<double> mb_advantages, mb_returns, mb_old_values;
  std::vector<Index> permutation;
  SegmentBatch segment_batch;

  std::vector<EpisodeRecord> episode_log;
  UpdateStatistics last_update;
};

template <class S = float, class Env>
PpoTrainer<Env, S> make_ppo_trainer(const Env& environment, const PpoParameters& parameters, std::uint64_t seed) {
  static_assert(check_environment<Env>());
  parameters.validate();
  PpoTrainer<Env, S> t;
  t.parameters = parameters;
  t.env = make_vector_environment(environment, parameters.environments);
  const EnvironmentSpec& spec = t.env.spec;
  detail::require(spec.action_count == 0, "make_ppo_trainer", "PPO here needs continuous (Box) actions; '", spec.name,
                  "' has discrete ones");
  const Index obs = spec.observation_size, act = spec.action_size, n = parameters.environments,
              steps = parameters.steps_per_environment, rollout = parameters.rollout_size();
  MlpArchitecture actor{obs, parameters.hidden, act, parameters.activation, Activation::identity};
  t.policy = make_gaussian_policy<S>(actor, mix_seed(seed, 1), parameters.initial_log_std);
  MlpArchitecture value{obs, parameters.hidden, 1, parameters.activation, Activation::identity};
  t.critic = make_mlp<S>(value);
  initialize_orthogonal(t.critic, mix_seed(seed, 2), std::sqrt(2.0), 1.0);
  t.actor_adam = make_adam_state<S>(t.policy.mean_network.parameter_count());
  t.log_std_adam = make_adam_state<S>(act);
  t.critic_adam = make_adam_state<S>(t.critic.parameter_count());
  t.adam.learning_rate = parameters.learning_rate;
  t.adam.epsilon = parameters.adam_epsilon;
  t.observation_stats = make_running_mean_std(obs);
  t.reward_scaler = make_reward_scaler(n, parameters.gamma);
  SegmentBufferParameters segment_parameters = parameters.h_term.buffer;
  if (!parameters.h_term.enabled) segment_parameters.capacity = 1;  // unused: keep it small
  t.segments = make_segment_buffer(segment_parameters, parameters.gamma, obs, act, n);
  t.action_rng = Rng(mix_seed(seed, 3));
  t.shuffle_rng = Rng(mix_seed(seed, 4));
  t.segment_rng = Rng(mix_seed(seed, 5));
  reset(t.env, mix_seed(seed, 6));

  t.rollout_observations.resize(obs, rollout);
  t.rollout_actions.resize(act, rollout);
  t.rollout_log_probs.resize(rollout);
  t.rollout_values.resize(rollout);
  for (Matrix<double>* m : {&t.rewards, &t.values, &t.next_values, &t.advantages, &t.returns}) m->resize(steps, n);
  t.terminated = BoolMatrix::Constant(steps, n, false);
  t.truncated = BoolMatrix::Constant(steps, n, false);
  t.policy_gradient = zero_gradient(t.policy);
  t.critic_gradient = Vector<S>::Zero(t.critic.parameter_count());
  t.normalized.resize(obs, std::max(n, parameters.minibatch_size));
  t.step_observations.resize(obs, n);
  t.step_actions.resize(act, n);
  t.env_actions.resize(act, n);
  t.acted_observations.resize(obs, n);
  t.step_rewards.resize(n);
  t.step_ended.assign(static_cast<std::size_t>(n), false);
  t.step_log_probs.resize(n);
  const Index m = parameters.minibatch_size;
  t.mb_observations.resize(obs, m);
  t.mb_actions.resize(act, m);
  t.mb_d_values.resize(1, m);
  for (Vector<S>* v : {&t.mb_old_log_probs, &t.mb_new_log_probs, &t.mb_weights}) v->resize(m);
  for (Vector<double>* v : {&t.mb_advantages, &t.mb_returns, &t.mb_old_values}) v->resize(m);
  t.permutation.resize(static_cast<std::size_t>(rollout));
  return t;
}

template <class Env, class S> std::int64_t environment_steps(const PpoTrainer<Env, S>& t) {
  return static_cast<std::int64_t>(t.env.steps_taken);
}

namespace detail {
// Observations (double, raw) -> the networks' input (S, normalized with the current statistics).
template <class Env, class S>
void network_input(PpoTrainer<Env, S>& t, const InMatrix<double>& raw, OutMatrix<S> input) {
  if (!t.parameters.normalize_observations) {
    input = raw.template cast<S>();
    return;
  }
  if (t.normalized.cols() < raw.cols()) t.normalized.resize(raw.rows(), raw.cols());
  Eigen::Block<Matrix<double>, Eigen::Dynamic, Eigen::Dynamic, true> scratch = t.normalized.leftCols(raw.cols());
  normalize(t.observation_stats, raw, scratch, t.parameters.observation_clip);
  input = scratch.template cast<S>();
}

template <class Env, class S> double current_learning_rate(const PpoTrainer<Env, S>& t) {
  if (!t.parameters.anneal_learning_rate) return t.parameters.learning_rate;
  const double rollout = static_cast<double>(t.parameters.rollout_size());
  const double iterations = std::max(1.0, std::ceil(static_cast<double>(t.parameters.total_steps) / rollout));
  const double remaining = std::max(0.0, 1.0 - static_cast<double>(t.iteration) / iterations);
  return std::max(remaining, 1e-3) * t.parameters.learning_rate;  // never exactly 0: Adam needs a rate > 0
}

// One rollout of T steps of every copy into the trainer's storage.
template <class Env, class S> void collect_rollout(PpoTrainer<Env, S>& t) {
  const PpoParameters& p = t.parameters;
  const Index n = p.environments, steps = p.steps_per_environment, act = t.env.spec.action_size;
  const Vector<S> sigma = t.policy.log_std.array().exp().matrix();
  for (Index ts = 0; ts < steps; ++ts) {
    if (p.normalize_observations) update(t.observation_stats, t.env.observations);
    network_input(t, t.env.observations, OutMatrix<S>(t.step_observations));
    t.rollout_observations.middleCols(ts * n, n) = t.step_observations;
    const Eigen::Ref<const Matrix<S>> mean = policy_mean(t.policy, t.policy_ws, t.step_observations);
    for (Index c = 0; c < n; ++c)
      for (Index i = 0; i < act; ++i) t.step_actions(i, c) = mean(i, c) + sigma[i] * static_cast<S>(standard_normal(t.action_rng));
    diagonal_gaussian_log_prob(mean, t.policy.log_std, t.step_actions, OutVector<S>(t.step_log_probs));
    t.rollout_actions.middleCols(ts * n, n) = t.step_actions;
    t.rollout_log_probs.segment(ts * n, n) = t.step_log_probs;
    const Eigen::Ref<const Matrix<S>> value = forward(t.critic, t.critic_ws, t.step_observations);
    t.rollout_values.segment(ts * n, n) = value.row(0).transpose();
    t.values.row(ts) = value.row(0).template cast<double>();
    if (p.h_term.enabled) t.acted_observations = t.env.observations;  // raw, for D2
    t.env_actions = t.step_actions.template cast<double>();
    step(t.env, t.env_actions);
    for (Index c = 0; c < n; ++c) {
      const std::size_t k = static_cast<std::size_t>(c);
      t.terminated(ts, c) = t.env.terminated[k];
      t.truncated(ts, c) = t.env.truncated[k];
      if (p.h_term.enabled)
        record_step(t.segments, c, InVector<double>(t.acted_observations.col(c)), InVector<double>(t.env_actions.col(c)),
                    t.env.rewards[c], t.env.terminated[k] || t.env.truncated[k], static_cast<double>(t.step_log_probs[c]));
    }
    t.rewards.row(ts) = t.env.rewards.transpose();
    if (p.scale_rewards) {
      for (Index c = 0; c < n; ++c) t.step_ended[static_cast<std::size_t>(c)] = t.terminated(ts, c) || t.truncated(ts, c);
      t.step_rewards = t.env.rewards;
      scale_rewards(t.reward_scaler, OutVector<double>(t.step_rewards), t.step_ended);
      t.rewards.row(ts) = t.step_rewards.cwiseMax(-p.reward_clip).cwiseMin(p.reward_clip).transpose();
    }
    // A truncated (not terminated) ts bootstraps from the value of its final observation.
    for (Index c = 0; c < n; ++c) {
      t.next_values(ts, c) = 0;
      if (t.truncated(ts, c) && !t.terminated(ts, c)) {
        Matrix<S> final_input(t.env.spec.observation_size, 1);
        network_input(t, t.env.final_observations.col(c), OutMatrix<S>(final_input));
        t.next_values(ts, c) = static_cast<double>(forward(t.critic, t.critic_ws, final_input)(0, 0));
      }
    }
    for (const FinishedEpisode& e : t.env.finished)
      t.episode_log.push_back({static_cast<std::int64_t>(t.env.steps_taken), e.episode_return, e.length, e.terminated});
    t.env.finished.clear();
  }
  // V'_t: the next ts's value inside an episode, the bootstrap observation's after the last ts.
  network_input(t, t.env.observations, OutMatrix<S>(t.step_observations));
  const Eigen::Ref<const Matrix<S>> bootstrap = forward(t.critic, t.critic_ws, t.step_observations);
  for (Index c = 0; c < n; ++c)
    for (Index ts = 0; ts < steps; ++ts) {
      if (t.truncated(ts, c) || t.terminated(ts, c)) continue;  // set above (or unused)
      t.next_values(ts, c) = ts + 1 < steps ? t.values(ts + 1, c) : static_cast<double>(bootstrap(0, c));
    }
  compute_gae(t.rewards, t.values, t.next_values, t.terminated, t.truncated, GaeParameters{p.gamma, p.gae_lambda},
              t.advantages, t.returns);
}

// The minibatch (t.mb_*) with its advantages normalized as the parameters say.
template <class Env, class S> void prepare_minibatch(PpoTrainer<Env, S>& t) {
  const Index m = t.parameters.minibatch_size;
  if (t.parameters.normalize_advantages && m > 1) {
    const double mean = t.mb_advantages.mean();
    const double std = std::sqrt((t.mb_advantages.array() - mean).square().sum() / static_cast<double>(m - 1));
    t.mb_advantages = ((t.mb_advantages.array() - mean) / (std + 1e-8)).matrix();
  }
}

// The actor's PPO loss on the prepared minibatch,
//     L = -(1/M) sum_b min(r_b A_b, clip(r_b, 1 - eps, 1 + eps) A_b) - c_ent entropy,
// returned, with its gradient WRITTEN into t.policy_gradient (the H-term is not included).
template <class Env, class S> double actor_loss_and_gradient(PpoTrainer<Env, S>& t) {
  const PpoParameters& p = t.parameters;
  const Index m = p.minibatch_size;
  t.policy_gradient.mean_network.setZero();
  t.policy_gradient.log_std.setZero();
  const Eigen::Ref<const Matrix<S>> mean = policy_mean(t.policy, t.policy_ws, t.mb_observations);
  diagonal_gaussian_log_prob(mean, t.policy.log_std, t.mb_actions, OutVector<S>(t.mb_new_log_probs));
  double loss = 0;
  for (Index b = 0; b < m; ++b) {
    const double ratio = std::exp(static_cast<double>(t.mb_new_log_probs[b] - t.mb_old_log_probs[b]));
    const double a = t.mb_advantages[b];
    const double clipped = std::clamp(ratio, 1 - p.clip_range, 1 + p.clip_range);
    loss -= std::min(ratio * a, clipped * a);
    // d min(.) / d log pi = r A where the unclipped term is the minimum, 0 where the clipped
    // (constant) one is; both agree inside the clip range.
    const bool unclipped_is_min = ratio * a < clipped * a || (ratio > 1 - p.clip_range && ratio < 1 + p.clip_range);
    t.mb_weights[b] = static_cast<S>(unclipped_is_min ? -a * ratio / static_cast<double>(m) : 0.0);
  }
  accumulate_log_prob_gradient(t.policy, t.policy_ws, t.mb_actions, t.mb_weights, t.policy_gradient);
  double entropy = 0;
  if (p.entropy_coefficient > 0) {
    entropy = static_cast<double>(diagonal_gaussian_entropy(t.policy.log_std));
    t.policy_gradient.log_std.array() -= static_cast<S>(p.entropy_coefficient);  // d entropy / d log sigma_i = 1
  }
  return loss / static_cast<double>(m) - p.entropy_coefficient * entropy;
}

// The critic's loss on the prepared minibatch,
//     L = c_v (1/M) sum_b 0.5 max((V_b - R_b)^2, (V_old_b + clip(V_b - V_old_b, -eps_v, eps_v) - R_b)^2)
// (the plain squared error without value clipping), returned, with its gradient WRITTEN into
// t.critic_gradient.
template <class Env, class S> double critic_loss_and_gradient(PpoTrainer<Env, S>& t) {
  const PpoParameters& p = t.parameters;
  const Index m = p.minibatch_size;
  t.critic_gradient.setZero();
  const Eigen::Ref<const Matrix<S>> v = forward(t.critic, t.critic_ws, t.mb_observations);
  double loss = 0;
  for (Index b = 0; b < m; ++b) {
    const double value = static_cast<double>(v(0, b)), target = t.mb_returns[b], old = t.mb_old_values[b];
    const double error = value - target;
    double d = error;
    double term = error * error;
    if (p.clip_value_loss) {
      const double clipped = old + std::clamp(value - old, -p.value_clip_range, p.value_clip_range);
      const double clipped_error = clipped - target;
      if (clipped_error * clipped_error > term) {
        term = clipped_error * clipped_error;
        const bool inside = value - old > -p.value_clip_range && value - old < p.value_clip_range;
        d = inside ? clipped_error : 0.0;
      }
    }
    loss += 0.5 * term;
    t.mb_d_values(0, b) = static_cast<S>(p.value_coefficient * d / static_cast<double>(m));
  }
  backward(t.critic, t.critic_ws, t.mb_d_values, t.critic_gradient);
  return p.value_coefficient * loss / static_cast<double>(m);
}

// One minibatch step: the actor (with lambda grad H^ for PPO+H) and the critic.
template <class Env, class S> void minibatch_step(PpoTrainer<Env, S>& t, double rate, double& actor_loss,
                                                  double& critic_loss, double& h_energy) {
  const PpoParameters& p = t.parameters;
  prepare_minibatch(t);
  actor_loss = actor_loss_and_gradient(t);
  if (p.h_term.enabled && t.segments.size >= 1) {
    sample_segments(t.segments, p.h_term.segments_per_update, t.segment_rng, t.segment_batch);
    if (p.normalize_observations) {
      t.segment_observations.resize(t.segment_batch.observations.rows(), t.segment_batch.observations.cols());
      normalize(t.observation_stats, t.segment_batch.observations, t.segment_observations, p.observation_clip);
      t.segment_batch.observations.swap(t.segment_observations);
    }
    accumulate_h_term_gradient(t.policy, t.h_ws, t.segment_batch, p.h_term, p.gamma, t.policy_gradient);
    h_energy = segment_energy(t.segment_batch, p.gamma);
  }
  {  // one norm over the mean network and log sigma; checked even when not clipping
    const double norm = std::sqrt(static_cast<double>(t.policy_gradient.mean_network.squaredNorm() +
                                                      t.policy_gradient.log_std.squaredNorm()));
    detail::require_finite_training(std::isfinite(norm), "PPO", "the actor's gradient is not finite");
    if (p.max_gradient_norm > 0 && norm > p.max_gradient_norm) {
      const S scale = static_cast<S>(p.max_gradient_norm / norm);
      t.policy_gradient.mean_network *= scale;
      t.policy_gradient.log_std *= scale;
    }
  }
  adam_step(t.actor_adam, t.adam, OutVector<S>(t.policy.mean_network.parameters), t.policy_gradient.mean_network, rate);
  adam_step(t.log_std_adam, t.adam, OutVector<S>(t.policy.log_std), t.policy_gradient.log_std, rate);
  critic_loss = critic_loss_and_gradient(t);
  finite_clipped_gradient<S>(t.critic_gradient, p.max_gradient_norm, "PPO critic");
  adam_step(t.critic_adam, t.adam, OutVector<S>(t.critic.parameters), t.critic_gradient, rate);
}
}  // namespace detail

// One rollout of N T steps and its update (epochs x minibatches).
template <class Env, class S> void train_iteration(PpoTrainer<Env, S>& t) {
  const PpoParameters& p = t.parameters;
  const double rate = detail::current_learning_rate(t);
  detail::collect_rollout(t);
  const Index n = p.environments, rollout = p.rollout_size(), m = p.minibatch_size;
  double actor_loss = 0, critic_loss = 0, h_energy = std::numeric_limits<double>::quiet_NaN();
  Index updates = 0;
  double actor_sum = 0, critic_sum = 0;
  for (Index epoch = 0; epoch < p.epochs; ++epoch) {
    std::iota(t.permutation.begin(), t.permutation.end(), Index{0});
    for (Index i = rollout - 1; i > 0; --i)  // Fisher-Yates with the trainer's own stream
      std::swap(t.permutation[static_cast<std::size_t>(i)],
                t.permutation[static_cast<std::size_t>(uniform_index(t.shuffle_rng, static_cast<std::uint64_t>(i + 1)))]);
    for (Index start = 0; start + m <= rollout; start += m) {
      for (Index b = 0; b < m; ++b) {
        const Index j = t.permutation[static_cast<std::size_t>(start + b)];
        const Index step = j / n, copy = j % n;
        t.mb_observations.col(b) = t.rollout_observations.col(j);
        t.mb_actions.col(b) = t.rollout_actions.col(j);
        t.mb_old_log_probs[b] = t.rollout_log_probs[j];
        t.mb_old_values[b] = static_cast<double>(t.rollout_values[j]);
        t.mb_advantages[b] = t.advantages(step, copy);
        t.mb_returns[b] = t.returns(step, copy);
      }
      detail::minibatch_step(t, rate, actor_loss, critic_loss, h_energy);
      actor_sum += actor_loss;
      critic_sum += critic_loss;
      ++updates;
    }
  }
  ++t.iteration;
  t.last_update.actor_loss = actor_sum / static_cast<double>(updates);
  t.last_update.critic_loss = critic_sum / static_cast<double>(updates);
  t.last_update.entropy = static_cast<double>(diagonal_gaussian_entropy(t.policy.log_std));
  t.last_update.h_energy = h_energy;
  t.last_update.learning_rate = rate;
}

// The deterministic policy mu(s) (observations normalized with the current statistics).
template <class Env, class S>
void act_deterministic(PpoTrainer<Env, S>& t, InMatrix<double> observations, OutMatrix<double> actions) {
  Matrix<S> input(observations.rows(), observations.cols());
  detail::network_input(t, observations, OutMatrix<S>(input));
  actions = policy_mean(t.policy, t.policy_ws, input).template cast<double>();
}

template <class Env, class S> void save_state(CheckpointWriter& out, const PpoTrainer<Env, S>& t) {
  out.write("iteration", t.iteration);
  save_parameters(out, "actor", t.policy.mean_network);
  out.write("log_std", t.policy.log_std);
  save_parameters(out, "critic", t.critic);
  save_adam(out, "actor_adam", t.actor_adam);
  save_adam(out, "log_std_adam", t.log_std_adam);
  save_adam(out, "critic_adam", t.critic_adam);
  save_running_stats(out, "observation_stats", t.observation_stats);
  save_reward_scaler(out, "reward_scaler", t.reward_scaler);
  save_segment_buffer(out, "segments", t.segments);
  save_vector_environment(out, "env", t.env);
  save_rng(out, "action_rng", t.action_rng);
  save_rng(out, "shuffle_rng", t.shuffle_rng);
  save_rng(out, "segment_rng", t.segment_rng);
}

template <class Env, class S> void load_state(CheckpointReader& in, PpoTrainer<Env, S>& t) {
  in.read("iteration", t.iteration);
  load_parameters(in, "actor", t.policy.mean_network);
  in.read("log_std", t.policy.log_std, t.policy.log_std.size());
  load_parameters(in, "critic", t.critic);
  load_adam(in, "actor_adam", t.actor_adam);
  load_adam(in, "log_std_adam", t.log_std_adam);
  load_adam(in, "critic_adam", t.critic_adam);
  load_running_stats(in, "observation_stats", t.observation_stats);
  load_reward_scaler(in, "reward_scaler", t.reward_scaler);
  load_segment_buffer(in, "segments", t.segments);
  load_vector_environment(in, "env", t.env);
  load_rng(in, "action_rng", t.action_rng);
  load_rng(in, "shuffle_rng", t.shuffle_rng);
  load_rng(in, "segment_rng", t.segment_rng);
}

}  // namespace kspin::rl
