// kspin/rl/algo/training.hpp - what every training algorithm of kspin::rl shares: the records a
// run logs, the Trainer concept the multi-seed runner drives, and deterministic evaluation.
//
// A trainer is a plain struct holding the whole state of one seed's run (networks, optimizer
// moments, normalizers, environment copies, random streams, buffers), with free functions:
//     void train_iteration(T&);        // one unit of work: a PPO rollout and its update, or a
//                                      // chunk of DDPG steps; appends to t.episode_log
//     std::int64_t environment_steps(const T&);
//     void act_deterministic(T&, InMatrix<double> observations, OutMatrix<double> actions);
//     void save_state(CheckpointWriter&, const T&);  void load_state(CheckpointReader&, T&);
// and public members `std::vector<EpisodeRecord> episode_log` (the runner drains it) and
// `UpdateStatistics last_update`. Saving after any iteration and loading into a freshly made
// trainer of the same configuration continues the run bit for bit.
#pragma once

#include "kspin/rl/algo/checkpoint.hpp"
#include "kspin/rl/common.hpp"
#include "kspin/rl/env/environment.hpp"

#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <vector>

namespace kspin::rl {

// One finished training episode (with the exploration policy).
struct EpisodeRecord {
  std::int64_t environment_steps = 0;  // steps over all copies when it ended
  double episode_return = 0;           // undiscounted
  Index length = 0;
  bool terminated = false;             // false: truncated by the time limit
};

// Losses and diagnostics of the last update (NaN where an algorithm has no such quantity).
struct UpdateStatistics {
  double actor_loss = std::numeric_limits<double>::quiet_NaN();
  double critic_loss = std::numeric_limits<double>::quiet_NaN();
  double entropy = std::numeric_limits<double>::quiet_NaN();
  double h_energy = std::numeric_limits<double>::quiet_NaN();  // H^ of the last segment batch (Eq. 5)
  double learning_rate = std::numeric_limits<double>::quiet_NaN();
};

// Mean undiscounted return of deterministic-policy episodes.
struct EvaluationRecord {
  std::int64_t environment_steps = 0;  // training steps when evaluated
  double mean_return = 0;
  double std_return = 0;               // population std over the episodes
  Index episodes = 0;
  double goal_fraction = 0;            // fraction of episodes that ended by termination (reached the goal)
};

template <class T>
concept Trainer = requires(T& t, const T& ct, CheckpointWriter& writer, CheckpointReader& reader,
                           InMatrix<double> observations, OutMatrix<double> actions) {
  train_iteration(t);
  { environment_steps(ct) } -> std::convertible_to<std::int64_t>;
  act_deterministic(t, observations, actions);
  save_state(writer, ct);
  load_state(reader, t);
  { t.episode_log } -> std::convertible_to<std::vector<EpisodeRecord>&>;
  { t.last_update } -> std::convertible_to<UpdateStatistics&>;
};

// Runs `episodes` episodes of env with `act(observations, actions)` (observation_size x E in,
// action_size x E out, one column per episode, stepped in lockstep), episode e seeded with
// mix_seed(seed, e). Each episode runs until it terminates or is truncated.
template <class P, class Act>
EvaluationRecord evaluate_policy(const P& env, Index episodes, std::uint64_t seed, Act&& act) {
  static_assert(check_environment<P>());
  constexpr const char* where = "evaluate_policy";
  detail::require(episodes >= 1, where, "episodes must be >= 1, got ", episodes);
  const EnvironmentSpec s = spec(env);
  std::vector<typename P::State> states(static_cast<std::size_t>(episodes));
  Matrix<double> observations(s.observation_size, episodes), actions(s.action_size, episodes);
  Vector<double> returns = Vector<double>::Zero(episodes);
  std::vector<bool> active(static_cast<std::size_t>(episodes), true);
  Index goals = 0;
  for (Index e = 0; e < episodes; ++e)
    reset(env, states[static_cast<std::size_t>(e)], mix_seed(seed, static_cast<std::uint64_t>(e)),
          OutVector<double>(observations.col(e)));
  for (Index remaining = episodes; remaining > 0;) {
    act(InMatrix<double>(observations), OutMatrix<double>(actions));
    for (Index e = 0; e < episodes; ++e) {
      const std::size_t k = static_cast<std::size_t>(e);
      if (!active[k]) continue;
      const StepResult r = step(env, states[k], InVector<double>(actions.col(e)), OutVector<double>(observations.col(e)));
      returns[e] += r.reward;
      if (r.terminated || r.truncated) {
        active[k] = false;
        --remaining;
        if (r.terminated) ++goals;
      }
    }
  }
  EvaluationRecord record;
  record.episodes = episodes;
  record.mean_return = returns.mean();
  record.std_return = std::sqrt((returns.array() - record.mean_return).square().mean());
  record.goal_fraction = static_cast<double>(goals) / static_cast<double>(episodes);
  return record;
}

}  // namespace kspin::rl
