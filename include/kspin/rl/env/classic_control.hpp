// kspin/rl/env/classic_control.hpp - Pendulum-v1 and MountainCarContinuous-v0 exactly as Gymnasium
// defines them: gymnasium/envs/classic_control/pendulum.py and continuous_mountain_car.py
// (Farama-Foundation/Gymnasium, 1.x), with the episode limits of their registrations
// (TimeLimit: 200 and 999 steps).
//
// Same dynamics, rewards, limits, clipping order and initial-state distributions. Two things
// are reproduced on purpose: Gymnasium returns float32 observations (rounded here too), and
// MountainCarContinuous stores its state as float32 after every step (but not after reset), which
// changes the trajectory; both can be switched off. The arithmetic of a step is done in double,
// which is NumPy 1.x's promotion of float32 scalars with Python floats (NumPy 2 / NEP 50 would
// compute MountainCar's velocity update in float32). The random numbers come from kspin's seeded
// stream, not NumPy's PCG64: the same distribution, not the same draws.
#pragma once

#include "kspin/rl/common.hpp"
#include "kspin/rl/env/environment.hpp"
#include "kspin/rl/random.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace kspin::rl {

namespace detail {
// value rounded to the nearest float (when enabled). The float goes through a volatile: GCC 12's
// -O3 SLP vectorizer dropped the double -> float -> double round trip of observe() (found by
// tests/rl/env/test_environment.cpp, which compares a vectorized and a single pendulum bit for bit).
inline double round_to_float(double value, bool enabled = true) {
  if (!enabled) return value;
  const volatile float rounded = static_cast<float>(value);
  return static_cast<double>(rounded);
}
}  // namespace detail

// ---------------------------------------------------------------- Pendulum-v1
struct PendulumState {
  double theta = 0;      // angle, 0 = upright
  double theta_dot = 0;  // angular velocity
  EpisodeClock clock;
  Rng rng;
};

struct PendulumParameters {
  using State = PendulumState;
  double gravity = 10.0;                        // g (gym.make("Pendulum-v1", g=...))
  double mass = 1.0;                            // m
  double length = 1.0;                          // l
  double dt = 0.05;                             // integration step
  double max_speed = 8.0;                       // |theta_dot| clip
  double max_torque = 2.0;                      // action box [-max_torque, max_torque], actions clipped
  double initial_angle_bound = std::numbers::pi;  // reset: theta ~ U(-bound, bound) (DEFAULT_X)
  double initial_speed_bound = 1.0;             // reset: theta_dot ~ U(-bound, bound) (DEFAULT_Y)
  Index max_episode_steps = 200;                // truncation (registered max_episode_steps)
  bool float32_observations = true;             // round observations to float as Gymnasium does

  void validate() const {
    constexpr const char* where = "PendulumParameters";
    for (double value : {gravity, mass, length, dt, max_speed, max_torque, initial_angle_bound, initial_speed_bound})
      detail::require_finite_field(value, where, "every field");
    detail::require(mass > 0 && length > 0 && dt > 0, where, "mass, length and dt must be > 0");
    detail::require(max_speed > 0 && max_torque > 0, where, "max_speed and max_torque must be > 0");
    detail::require(initial_angle_bound >= 0 && initial_speed_bound >= 0, where, "initial bounds must be >= 0");
    detail::require_positive_steps(max_episode_steps, where);
  }
};

inline EnvironmentSpec spec(const PendulumParameters& p) {
  return box_action_spec("Pendulum-v1", 3, -p.max_torque, p.max_torque, p.max_episode_steps);
}

// Python's float modulo (the result takes the divisor's sign), as in angle_normalize().
inline double python_modulo(double x, double m) {
  double r = std::fmod(x, m);
  if (r != 0) {
    if ((m < 0) != (r < 0)) r += m;
  } else {
    r = std::copysign(0.0, m);
  }
  return r;
}

// ((x + pi) mod 2 pi) - pi, into [-pi, pi).
inline double angle_normalize(double x) {
  return python_modulo(x + std::numbers::pi, 2.0 * std::numbers::pi) - std::numbers::pi;
}

inline void observe(const PendulumParameters& p, const PendulumState& s, OutVector<double> observation) {
  observation[0] = detail::round_to_float(std::cos(s.theta), p.float32_observations);
  observation[1] = detail::round_to_float(std::sin(s.theta), p.float32_observations);
  observation[2] = detail::round_to_float(s.theta_dot, p.float32_observations);
}

inline void reset(const PendulumParameters& p, PendulumState& s, OutVector<double> observation) {
  require_observation_size(observation.size(), 3, "reset (Pendulum)");
  s.theta = uniform(s.rng, -p.initial_angle_bound, p.initial_angle_bound);
  s.theta_dot = uniform(s.rng, -p.initial_speed_bound, p.initial_speed_bound);
  start_episode(s.clock);
  observe(p, s, observation);
}

inline StepResult step(const PendulumParameters& p, PendulumState& s, const InVector<double>& action,
                       OutVector<double> observation) {
  require_step_input(s.clock, action, 1, 3, observation.size(), "step (Pendulum)");
  const double u = std::clamp(action[0], -p.max_torque, p.max_torque);
  const double normalized = angle_normalize(s.theta);
  const double costs = normalized * normalized + 0.1 * s.theta_dot * s.theta_dot + 0.001 * (u * u);
  double new_theta_dot =
      s.theta_dot + (3.0 * p.gravity / (2.0 * p.length) * std::sin(s.theta) + 3.0 / (p.mass * p.length * p.length) * u) * p.dt;
  new_theta_dot = std::clamp(new_theta_dot, -p.max_speed, p.max_speed);
  s.theta = s.theta + new_theta_dot * p.dt;
  s.theta_dot = new_theta_dot;
  StepResult result;
  result.reward = -costs;
  end_step(s.clock, p.max_episode_steps, result);
  observe(p, s, observation);
  return result;
}

// ---------------------------------------------------------------- MountainCarContinuous-v0
struct MountainCarState {
  double position = 0;
  double velocity = 0;
  EpisodeClock clock;
  Rng rng;
};

struct MountainCarContinuousParameters {
  using State = MountainCarState;
  double min_action = -1.0;             // force clip (the action box)
  double max_action = 1.0;
  double min_position = -1.2;
  double max_position = 0.6;
  double max_speed = 0.07;
  double goal_position = 0.45;          // terminated when position >= goal_position ...
  double goal_velocity = 0.0;           // ... and velocity >= goal_velocity
  double power = 0.0015;                // velocity += force * power - 0.0025 cos(3 position)
  double initial_position_low = -0.6;   // reset: position ~ U(low, high), velocity 0
  double initial_position_high = -0.4;
  double goal_reward = 100.0;           // added on the terminating step
  double action_cost = 0.1;             // reward -= action_cost * action^2 (the unclipped action)
  Index max_episode_steps = 999;        // truncation (registered max_episode_steps)
  bool float32_state = true;            // store the state as float32 after each step, as Gymnasium does

  void validate() const {
    constexpr const char* where = "MountainCarContinuousParameters";
    for (double value : {min_action, max_action, min_position, max_position, max_speed, goal_position, goal_velocity,
                         power, initial_position_low, initial_position_high, goal_reward, action_cost})
      detail::require_finite_field(value, where, "every field");
    detail::require(min_action < max_action, where, "min_action must be < max_action");
    detail::require(min_position < max_position, where, "min_position must be < max_position");
    detail::require(max_speed > 0, where, "max_speed must be > 0");
    detail::require(initial_position_low <= initial_position_high, where,
                    "initial_position_low must be <= initial_position_high");
    detail::require_positive_steps(max_episode_steps, where);
  }
};

inline EnvironmentSpec spec(const MountainCarContinuousParameters& p) {
  return box_action_spec("MountainCarContinuous-v0", 2, p.min_action, p.max_action, p.max_episode_steps);
}

inline void observe(const MountainCarContinuousParameters&, const MountainCarState& s, OutVector<double> observation) {
  observation[0] = detail::round_to_float(s.position);  // always float32, like the returned array
  observation[1] = detail::round_to_float(s.velocity);
}

inline void reset(const MountainCarContinuousParameters& p, MountainCarState& s, OutVector<double> observation) {
  require_observation_size(observation.size(), 2, "reset (MountainCarContinuous)");
  s.position = uniform(s.rng, p.initial_position_low, p.initial_position_high);  // kept in double until the first step
  s.velocity = 0;
  start_episode(s.clock);
  observe(p, s, observation);
}

inline StepResult step(const MountainCarContinuousParameters& p, MountainCarState& s, const InVector<double>& action,
                       OutVector<double> observation) {
  require_step_input(s.clock, action, 1, 2, observation.size(), "step (MountainCarContinuous)");
  const double force = std::min(std::max(action[0], p.min_action), p.max_action);
  double position = s.position;
  double velocity = s.velocity + (force * p.power - 0.0025 * std::cos(3.0 * position));  // `velocity += ...`
  if (velocity > p.max_speed) velocity = p.max_speed;
  if (velocity < -p.max_speed) velocity = -p.max_speed;
  position += velocity;
  if (position > p.max_position) position = p.max_position;
  if (position < p.min_position) position = p.min_position;
  if (position == p.min_position && velocity < 0) velocity = 0;
  StepResult result;
  result.terminated = position >= p.goal_position && velocity >= p.goal_velocity;
  result.reward = (result.terminated ? p.goal_reward : 0.0) - p.action_cost * (action[0] * action[0]);
  s.position = detail::round_to_float(position, p.float32_state);
  s.velocity = detail::round_to_float(velocity, p.float32_state);
  end_step(s.clock, p.max_episode_steps, result);
  observe(p, s, observation);
  return result;
}

}  // namespace kspin::rl
