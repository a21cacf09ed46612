// kspin/rl/env/environment.hpp - the one interface every kspin::rl environment has, and
// vectorized stepping of several copies.
//
// An environment is a parameters struct P (plain data, documented defaults, validate()) that
// names its state type `using State = ...;`, plus free functions found by argument-dependent
// lookup (RLtools' split into parameters / spec / state, behaviour as free functions):
//     EnvironmentSpec spec(const P&);
//     void reset(const P&, State&, std::uint64_t seed, OutVector<double> observation);  // seeds, starts
//     void reset(const P&, State&, OutVector<double> observation);  // next episode, same stream
//     StepResult step(const P&, State&, InVector<double> action, OutVector<double> observation);
// Like Gymnasium: reset(seed) seeds the environment's own random stream, later resets continue it;
// step returns (reward, terminated, truncated); truncated is set when the episode reaches
// spec.max_episode_steps (TimeLimit semantics: it may coincide with terminated). Stepping a
// finished episode, an action of the wrong size or with NaN/Inf raises std::invalid_argument.
// The State holds everything that changes (also the random stream), so copying it forks the
// environment exactly.
#pragma once

#include "kspin/rl/common.hpp"
#include "kspin/rl/random.hpp"

#include <cmath>
#include <concepts>
#include <cstdint>
#include <string>
#include <vector>

namespace kspin::rl {

struct StepResult {
  double reward = 0;
  bool terminated = false;  // the MDP reached a terminal state
  bool truncated = false;   // the time limit ended the episode
};

struct EnvironmentSpec {
  std::string name;                 // e.g. "Pendulum-v1"
  Index observation_size = 0;
  Index action_size = 0;
  Vector<double> action_low;        // continuous actions: the Box (actions outside are clipped)
  Vector<double> action_high;
  Index action_count = 0;           // > 0: one discrete action, action[0] an integer in [0, action_count)
  Index max_episode_steps = 0;      // truncation limit
};

// A spec with one continuous action dimension per entry of [low, high].
inline EnvironmentSpec box_action_spec(std::string name, Index observation_size, const Vector<double>& low,
                                       const Vector<double>& high, Index max_episode_steps) {
  return {std::move(name), observation_size, low.size(), low, high, 0, max_episode_steps};
}
inline EnvironmentSpec box_action_spec(std::string name, Index observation_size, double low, double high,
                                       Index max_episode_steps) {
  return box_action_spec(std::move(name), observation_size, Vector<double>::Constant(1, low),
                         Vector<double>::Constant(1, high), max_episode_steps);
}
// A spec with one discrete action in {0, ..., count - 1}, passed as action[0].
inline EnvironmentSpec discrete_action_spec(std::string name, Index observation_size, Index count,
                                            Index max_episode_steps) {
  return {std::move(name), observation_size, 1, Vector<double>::Zero(1),
          Vector<double>::Constant(1, static_cast<double>(count - 1)), count, max_episode_steps};
}

// ---------------------------------------------------------------- the episode clock
// Episode bookkeeping for an environment's State: how many steps the current episode has taken
// and whether it is still running. An environment written against this header calls
//     start_episode(state.clock);                     // at the end of reset
//     require_step_input(state.clock, action, ...);   // first thing in step
//     end_step(state.clock, max_episode_steps, result);  // last thing in step
// which gives every environment the same checks and Gymnasium's TimeLimit truncation.
struct EpisodeClock {
  Index elapsed_steps = 0;
  bool active = false;  // reset() called and the episode not ended yet
};

// A new episode: no steps taken, stepping allowed.
inline void start_episode(EpisodeClock& clock) {
  clock.elapsed_steps = 0;
  clock.active = true;
}

// Ends a step: counts it and applies the time limit (Gymnasium's TimeLimit wrapper): truncated
// once elapsed_steps reaches max_episode_steps; a terminated or truncated step stops the clock.
inline void end_step(EpisodeClock& clock, Index max_episode_steps, StepResult& result) {
  ++clock.elapsed_steps;
  result.truncated = clock.elapsed_steps >= max_episode_steps;
  if (result.terminated || result.truncated) clock.active = false;
}

// Raises std::invalid_argument naming `where` unless the observation buffer has `expected` entries.
inline void require_observation_size(Index size, Index expected, const char* where) {
  detail::require(size == expected, where, "observation must have ", expected, " entries, got ", size);
}

// The checks at the start of every step (std::invalid_argument naming `where`): an active episode,
// an action of action_size finite entries and an observation buffer of observation_size entries.
inline void require_step_input(const EpisodeClock& clock, const InVector<double>& action, Index action_size,
                               Index observation_size, Index observation_given, const char* where) {
  detail::require(clock.active, where, "the episode has ended or was never started; call reset first");
  detail::require(action.size() == action_size, where, "action must have ", action_size, " entries, got ",
                  action.size());
  detail::require_finite(action, where, "action");
  require_observation_size(observation_given, observation_size, where);
}

// A discrete action (discrete_action_spec): action[0] must be an integer in [0, count), returned
// as an index; anything else raises std::invalid_argument naming `where`.
inline Index discrete_action(const InVector<double>& action, Index count, const char* where) {
  const double value = action[0];
  detail::require(value == std::floor(value) && value >= 0 && value < static_cast<double>(count), where,
                  "action[0] must be an integer in [0, ", count, "), got ", value);
  return static_cast<Index>(value);
}

// ---------------------------------------------------------------- the concept
template <class P>
concept HasEnvironmentState = requires { typename P::State; };
template <class P>
concept HasContinuingReset = requires(const P& p, typename P::State& s, OutVector<double> o) { reset(p, s, o); };

// The seeded reset of every environment whose State keeps its random stream in `Rng rng`:
// reseed, then the continuing reset. An environment may define its own instead. (Declared
// before the concepts below so that they and the templates of this header find it for
// environments of any namespace.)
template <class P>
  requires HasEnvironmentState<P> && HasContinuingReset<P> && requires(typename P::State& s) { s.rng.reseed(0); }
void reset(const P& parameters, typename P::State& state, std::uint64_t seed, OutVector<double> observation) {
  state.rng.reseed(seed);
  reset(parameters, state, observation);
}

template <class P>
concept HasEnvironmentSpec = requires(const P& p) {
  { spec(p) } -> std::same_as<EnvironmentSpec>;
};
template <class P>
concept HasSeededReset = requires(const P& p, typename P::State& s, std::uint64_t seed, OutVector<double> o) {
  reset(p, s, seed, o);
};
template <class P>
concept HasStep = requires(const P& p, typename P::State& s, InVector<double> a, OutVector<double> o) {
  { step(p, s, a, o) } -> std::same_as<StepResult>;
};
template <class P>
concept Environment = HasEnvironmentState<P> && HasEnvironmentSpec<P> && HasSeededReset<P> && HasContinuingReset<P> &&
                      HasStep<P>;

template <class P> constexpr bool check_environment() {
  static_assert(HasEnvironmentState<P>, "kspin: an environment's parameters struct needs `using State = ...;`");
  if constexpr (HasEnvironmentState<P>) {
    static_assert(HasEnvironmentSpec<P>, "kspin: an environment needs `EnvironmentSpec spec(const P&)`");
    static_assert(HasSeededReset<P>,
                  "kspin: an environment needs `void reset(const P&, State&, std::uint64_t seed, OutVector<double> observation)`");
    static_assert(HasContinuingReset<P>,
                  "kspin: an environment needs `void reset(const P&, State&, OutVector<double> observation)`");
    static_assert(HasStep<P>, "kspin: an environment needs "
                              "`StepResult step(const P&, State&, InVector<double> action, OutVector<double> observation)`");
  }
  return true;
}

namespace detail {

inline void require_positive_steps(Index steps, const char* where) {
  require(steps >= 1, where, "max_episode_steps must be >= 1, got ", steps);
}

inline void require_finite_field(double value, const char* where, const char* name) {
  require(std::isfinite(value), where, name, " must be finite");
}

}  // namespace detail

// ---------------------------------------------------------------- vectorized stepping
struct FinishedEpisode {
  Index environment = 0;  // which copy
  double episode_return = 0;
  Index length = 0;
  bool terminated = false;  // false: truncated by the time limit
};

// N copies of one environment stepped together (PPO's "several environments", a replay
// collector's actors). Copy i is seeded with mix_seed(seed, i). A copy whose episode ends is reset
// in the same step (continuing its stream): `observations` then holds the new episode's first
// observation and `final_observations` the last observation of the ended one (what a learner
// bootstraps from on truncation), as in Stable-Baselines3's VecEnv.
template <class P> struct VectorEnvironment {
  static_assert(check_environment<P>());
  P parameters;
  EnvironmentSpec spec;
  std::vector<typename P::State> states;
  Matrix<double> observations;        // observation_size x N
  Matrix<double> final_observations;  // observation_size x N, valid where terminated or truncated
  Vector<double> rewards;             // N
  std::vector<bool> terminated, truncated;
  Vector<double> running_returns;     // undiscounted return of each copy's current episode
  std::vector<Index> running_lengths;
  std::vector<FinishedEpisode> finished;  // appended by step(); the caller clears it
  std::uint64_t steps_taken = 0;          // environment steps over all copies
};

template <class P> VectorEnvironment<P> make_vector_environment(const P& parameters, Index count) {
  static_assert(check_environment<P>());
  detail::require(count >= 1, "make_vector_environment", "count must be >= 1, got ", count);
  parameters.validate();
  VectorEnvironment<P> env;
  env.parameters = parameters;
  env.spec = spec(parameters);
  env.states.resize(static_cast<std::size_t>(count));
  env.observations = Matrix<double>::Zero(env.spec.observation_size, count);
  env.final_observations = env.observations;
  env.rewards = Vector<double>::Zero(count);
  env.terminated.assign(static_cast<std::size_t>(count), false);
  env.truncated.assign(static_cast<std::size_t>(count), false);
  env.running_returns = Vector<double>::Zero(count);
  env.running_lengths.assign(static_cast<std::size_t>(count), 0);
  return env;
}

template <class P> Index environment_count(const VectorEnvironment<P>& env) {
  return static_cast<Index>(env.states.size());
}

template <class P> void reset(VectorEnvironment<P>& env, std::uint64_t seed) {
  for (Index i = 0; i < environment_count(env); ++i) {
    reset(env.parameters, env.states[static_cast<std::size_t>(i)], mix_seed(seed, static_cast<std::uint64_t>(i)),
          OutVector<double>(env.observations.col(i)));
    env.running_returns[i] = 0;
    env.running_lengths[static_cast<std::size_t>(i)] = 0;
  }
  env.finished.clear();
}

// Steps every copy with its column of `actions` (action_size x N).
template <class P> void step(VectorEnvironment<P>& env, const InMatrix<double>& actions) {
  const Index count = environment_count(env);
  detail::require(actions.rows() == env.spec.action_size && actions.cols() == count, "step (VectorEnvironment)",
                  "actions must be ", env.spec.action_size, " x ", count, ", got ", actions.rows(), " x ", actions.cols());
  for (Index i = 0; i < count; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    OutVector<double> observation(env.observations.col(i));
    const StepResult result = step(env.parameters, env.states[k], InVector<double>(actions.col(i)), observation);
    env.rewards[i] = result.reward;
    env.terminated[k] = result.terminated;
    env.truncated[k] = result.truncated;
    env.running_returns[i] += result.reward;
    ++env.running_lengths[k];
    if (result.terminated || result.truncated) {
      env.final_observations.col(i) = env.observations.col(i);
      env.finished.push_back({i, env.running_returns[i], env.running_lengths[k], result.terminated});
      env.running_returns[i] = 0;
      env.running_lengths[k] = 0;
      reset(env.parameters, env.states[k], observation);
    }
  }
  env.steps_taken += static_cast<std::uint64_t>(count);
}

}  // namespace kspin::rl
