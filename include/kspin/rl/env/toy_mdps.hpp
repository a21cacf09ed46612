// kspin/rl/env/toy_mdps.hpp - the three MDPs of App. B (Fig. 3 for gamma = 1, Fig. 4 for
// gamma < 1) as environments. They have one terminal state, 0; the paper's point is that Bellman's
// equation has several fixed points on them (kspin/rl/tabular/ checks that with value iteration
// and Q-learning). The discount is the learner's, not the environment's: Fig. 3 and Fig. 4 differ
// in the rewards only (the staying reward c of the shortest path).
//
// Discrete actions are passed as action[0] in {0, 1, ...} (spec().action_count says how many).
#pragma once

#include "kspin/rl/common.hpp"
#include "kspin/rl/env/environment.hpp"
#include "kspin/rl/random.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace kspin::rl {

// ---------------------------------------------------------------- shortest path (Fig. 3a / 4a)
// At state 1: action 0 stays at 1 with reward c, action 1 moves to the terminal state 0 with
// reward b. Fig. 3a: c = 0; Fig. 4a: c > (1 - gamma) b. Observation: [1] (the only live state).
struct ShortestPathState {
  EpisodeClock clock;
  Rng rng;  // unused (a deterministic MDP); seeded like every other environment's
};

struct ShortestPathParameters {
  using State = ShortestPathState;
  static constexpr Index stay = 0, go = 1;
  double b = 1.0;                  // reward of moving to the terminal state
  double c = 0.0;                  // reward of staying at state 1
  Index max_episode_steps = 100;

  void validate() const {
    constexpr const char* where = "ShortestPathParameters";
    detail::require_finite_field(b, where, "b");
    detail::require_finite_field(c, where, "c");
    detail::require_positive_steps(max_episode_steps, where);
  }
};

inline EnvironmentSpec spec(const ShortestPathParameters& p) {
  return discrete_action_spec("ShortestPath", 1, 2, p.max_episode_steps);
}

inline void reset(const ShortestPathParameters&, ShortestPathState& s, OutVector<double> observation) {
  require_observation_size(observation.size(), 1, "reset (ShortestPath)");
  start_episode(s.clock);
  observation[0] = 1.0;
}

inline StepResult step(const ShortestPathParameters& p, ShortestPathState& s, const InVector<double>& action,
                       OutVector<double> observation) {
  constexpr const char* where = "step (ShortestPath)";
  require_step_input(s.clock, action, 1, 1, observation.size(), where);
  const Index chosen = discrete_action(action, 2, where);
  StepResult result;
  result.terminated = chosen == ShortestPathParameters::go;
  result.reward = result.terminated ? p.b : p.c;
  observation[0] = result.terminated ? 0.0 : 1.0;
  end_step(s.clock, p.max_episode_steps, result);
  return result;
}

// ---------------------------------------------------------------- blackmailer (Fig. 3b / 4b)
// At state 1 the blackmailer demands a in [min_demand, 1] (actions outside are clipped) and
// receives a; the victim then refuses (terminal state 0) with probability a and stays at state 1
// with probability 1 - a. This is the paper's equation V(1) = max_a {a + (1 - a) V(1)} (and
// a + gamma (1 - a) V(1)); its prose swaps the two probabilities, which would contradict the
// equation and "a = 1 drives the victim to terminal state 0". Observation: [1].
struct BlackmailerState {
  EpisodeClock clock;
  Rng rng;
};

struct BlackmailerParameters {
  using State = BlackmailerState;
  double min_demand = 1e-3;   // the action box is [min_demand, 1]; the paper's a in (0, 1] needs > 0
  Index max_episode_steps = 1000;

  void validate() const {
    constexpr const char* where = "BlackmailerParameters";
    detail::require(std::isfinite(min_demand) && min_demand > 0 && min_demand <= 1, where,
                    "min_demand must lie in (0, 1], got ", min_demand);
    detail::require_positive_steps(max_episode_steps, where);
  }
};

inline EnvironmentSpec spec(const BlackmailerParameters& p) {
  return box_action_spec("Blackmailer", 1, p.min_demand, 1.0, p.max_episode_steps);
}

inline void reset(const BlackmailerParameters&, BlackmailerState& s, OutVector<double> observation) {
  require_observation_size(observation.size(), 1, "reset (Blackmailer)");
  start_episode(s.clock);
  observation[0] = 1.0;
}

inline StepResult step(const BlackmailerParameters& p, BlackmailerState& s, const InVector<double>& action,
                       OutVector<double> observation) {
  require_step_input(s.clock, action, 1, 1, observation.size(), "step (Blackmailer)");
  const double demand = std::clamp(action[0], p.min_demand, 1.0);
  StepResult result;
  result.reward = demand;
  result.terminated = uniform01(s.rng) < demand;  // refuses with probability a
  observation[0] = result.terminated ? 0.0 : 1.0;
  end_step(s.clock, p.max_episode_steps, result);
  return result;
}

// ---------------------------------------------------------------- optimal stopping (Fig. 3c / 4c)
// A point x != 0 of the plane. Action 0 (continue) moves to alpha x with reward -|x|, or -c when x
// lies in the cone C (directions within cone_half_angle of cone_direction); action 1 (stop) jumps
// to the terminal point 0 with reward -c. Without the cone the optimal policy continues inside the
// disk of radius (1 - alpha) c and stops outside; with it, stopping at once is optimal in C.
// Reset: x = r (cos phi, sin phi), r ~ U(initial_radius_low, initial_radius_high), phi ~ U(0, 2 pi).
// Observation: x.
struct OptimalStoppingState {
  double x = 1, y = 0;
  EpisodeClock clock;
  Rng rng;
};

struct OptimalStoppingParameters {
  using State = OptimalStoppingState;
  static constexpr Index continue_action = 0, stop_action = 1;
  double alpha = 0.5;               // contraction of a continue step, in (0, 1)
  double c = 1.0;                   // stopping cost (> 0)
  double cone_direction = 0.0;      // angle of the cone's axis (radians)
  double cone_half_angle = std::numbers::pi / 8;  // 0 disables the cone; at most pi
  double initial_radius_low = 0.1;  // > 0
  double initial_radius_high = 2.0;
  Index max_episode_steps = 100;

  void validate() const {
    constexpr const char* where = "OptimalStoppingParameters";
    detail::require(std::isfinite(alpha) && alpha > 0 && alpha < 1, where, "alpha must lie in (0, 1), got ", alpha);
    detail::require(std::isfinite(c) && c > 0, where, "c must be finite and > 0, got ", c);
    detail::require_finite_field(cone_direction, where, "cone_direction");
    detail::require(std::isfinite(cone_half_angle) && cone_half_angle >= 0 && cone_half_angle <= std::numbers::pi, where,
                    "cone_half_angle must lie in [0, pi]");
    detail::require(std::isfinite(initial_radius_low) && std::isfinite(initial_radius_high) && initial_radius_low > 0 &&
                        initial_radius_low <= initial_radius_high,
                    where, "the initial radii must satisfy 0 < initial_radius_low <= initial_radius_high");
    detail::require_positive_steps(max_episode_steps, where);
  }
};

// Whether the direction of (x, y) lies in the cone C.
inline bool in_cone(const OptimalStoppingParameters& p, double x, double y) {
  if (p.cone_half_angle <= 0) return false;
  const double angle = std::atan2(y, x) - p.cone_direction;
  const double wrapped = std::remainder(angle, 2.0 * std::numbers::pi);  // in [-pi, pi]
  return std::abs(wrapped) <= p.cone_half_angle;
}

inline EnvironmentSpec spec(const OptimalStoppingParameters& p) {
  return discrete_action_spec("OptimalStopping", 2, 2, p.max_episode_steps);
}

inline void reset(const OptimalStoppingParameters& p, OptimalStoppingState& s, OutVector<double> observation) {
  require_observation_size(observation.size(), 2, "reset (OptimalStopping)");
  const double radius = uniform(s.rng, p.initial_radius_low, p.initial_radius_high);
  const double angle = uniform(s.rng, 0.0, 2.0 * std::numbers::pi);
  s.x = radius * std::cos(angle);
  s.y = radius * std::sin(angle);
  start_episode(s.clock);
  observation[0] = s.x;
  observation[1] = s.y;
}

inline StepResult step(const OptimalStoppingParameters& p, OptimalStoppingState& s, const InVector<double>& action,
                       OutVector<double> observation) {
  constexpr const char* where = "step (OptimalStopping)";
  require_step_input(s.clock, action, 1, 2, observation.size(), where);
  const Index chosen = discrete_action(action, 2, where);
  StepResult result;
  if (chosen == OptimalStoppingParameters::stop_action) {
    result.reward = -p.c;
    result.terminated = true;
    s.x = 0;
    s.y = 0;
  } else {
    result.reward = in_cone(p, s.x, s.y) ? -p.c : -std::hypot(s.x, s.y);
    s.x *= p.alpha;
    s.y *= p.alpha;
  }
  observation[0] = s.x;
  observation[1] = s.y;
  end_step(s.clock, p.max_episode_steps, result);
  return result;
}

}  // namespace kspin::rl
