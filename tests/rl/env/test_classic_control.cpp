// Pendulum-v1 and MountainCarContinuous-v0 (kspin/rl/env/classic_control.hpp): transitions and
// rewards computed by hand from Gymnasium's definitions, limits, truncation, seeding, bad actions.
#include "support/helpers.hpp"

#include <kspin/rl/rl.hpp>

#include <catch2/catch.hpp>

#include <numbers>

using namespace kspin;
using namespace kspin::rl;

namespace {
Vector<double> one(double value) { return Vector<double>::Constant(1, value); }

template <class P> typename P::State started(const P& parameters, std::uint64_t seed = 0) {
  typename P::State state;
  Vector<double> observation(spec(parameters).observation_size);
  reset(parameters, state, seed, observation);
  return state;
}
}  // namespace

static_assert(Environment<PendulumParameters>);
static_assert(Environment<MountainCarContinuousParameters>);

TEST_CASE("angle_normalize uses Python's modulo", "[rl][env][pendulum]") {
  CHECK(python_modulo(-1.0, 3.0) == 2.0);
  CHECK(python_modulo(5.5, 2.0) == 1.5);
  CHECK(python_modulo(1.0, -3.0) == -2.0);
  CHECK(angle_normalize(1.5 * std::numbers::pi) == Approx(-0.5 * std::numbers::pi).epsilon(1e-15));
  CHECK(angle_normalize(-1.5 * std::numbers::pi) == Approx(0.5 * std::numbers::pi).epsilon(1e-15));
  CHECK(angle_normalize(std::numbers::pi) == Approx(-std::numbers::pi).epsilon(1e-15));
  CHECK(angle_normalize(0.25) == Approx(0.25).epsilon(1e-15));
}

TEST_CASE("a Pendulum step follows Gymnasium's equations", "[rl][env][pendulum]") {
  PendulumParameters parameters;
  parameters.float32_observations = false;
  PendulumState state = started(parameters);
  state.theta = 1.0;
  state.theta_dot = 0.5;
  Vector<double> observation(3);
  const StepResult result = step(parameters, state, one(1.0), observation);
  // cost = 1^2 + 0.1 * 0.5^2 + 0.001 * 1^2; theta_dot' = 0.5 + (15 sin 1 + 3) * 0.05
  CHECK(result.reward == Approx(-1.026).epsilon(1e-15));
  CHECK(state.theta_dot == Approx(1.2811032386059224).epsilon(1e-15));
  CHECK(state.theta == Approx(1.0640551619302961).epsilon(1e-15));
  CHECK(observation[0] == std::cos(state.theta));
  CHECK(observation[1] == std::sin(state.theta));
  CHECK(observation[2] == state.theta_dot);
  CHECK_FALSE(result.terminated);
  CHECK_FALSE(result.truncated);

  // torque clipped to 2 (cost 0.001 * 4), speed clipped to 8; the cost uses the angle in [-pi, pi)
  state.theta = 0.5 * std::numbers::pi + 2.0 * std::numbers::pi;
  state.theta_dot = 7.9;
  const StepResult clipped = step(parameters, state, one(5.0), observation);
  const double normalized = 0.5 * std::numbers::pi;
  CHECK(clipped.reward == Approx(-(normalized * normalized + 0.1 * 7.9 * 7.9 + 0.004)).epsilon(1e-14));
  CHECK(state.theta_dot == 8.0);
  CHECK(state.theta == Approx(2.5 * std::numbers::pi + 0.4).epsilon(1e-15));

  // float32 observations by default
  PendulumParameters rounded;
  PendulumState other = started(rounded);
  other.theta = 1.0;
  other.theta_dot = 0.1;
  step(rounded, other, one(0.0), observation);
  CHECK(observation[0] == static_cast<double>(static_cast<float>(std::cos(other.theta))));
  CHECK(observation[2] == static_cast<double>(static_cast<float>(other.theta_dot)));
}

TEST_CASE("Pendulum resets uniformly within its bounds and follows the seed", "[rl][env][pendulum]") {
  const PendulumParameters parameters;
  PendulumState state;
  Vector<double> observation(3), again(3);
  double low_theta = 10, high_theta = -10, low_speed = 10, high_speed = -10;
  reset(parameters, state, 123, observation);
  for (int episode = 0; episode < 2000; ++episode) {
    reset(parameters, state, observation);
    low_theta = std::min(low_theta, state.theta);
    high_theta = std::max(high_theta, state.theta);
    low_speed = std::min(low_speed, state.theta_dot);
    high_speed = std::max(high_speed, state.theta_dot);
  }
  CHECK(low_theta >= -std::numbers::pi);
  CHECK(low_theta < -3.0);
  CHECK(high_theta <= std::numbers::pi);
  CHECK(high_theta > 3.0);
  CHECK(low_speed >= -1.0);
  CHECK(low_speed < -0.99);
  CHECK(high_speed <= 1.0);
  CHECK(high_speed > 0.99);
  PendulumState a, b, c;
  reset(parameters, a, 7, observation);
  reset(parameters, b, 7, again);
  CHECK(observation == again);
  reset(parameters, c, 8, again);
  CHECK(observation != again);
}

TEST_CASE("Pendulum truncates at 200 steps and refuses to step after", "[rl][env][pendulum]") {
  const PendulumParameters parameters;
  PendulumState state = started(parameters, 3);
  Vector<double> observation(3);
  for (int t = 1; t < 200; ++t) CHECK_FALSE(step(parameters, state, one(0.3), observation).truncated);
  const StepResult last = step(parameters, state, one(0.3), observation);
  CHECK(last.truncated);
  CHECK_FALSE(last.terminated);
  REQUIRE_INVALID(step(parameters, state, one(0.0), observation), "step (Pendulum)", "call reset first");
}

TEST_CASE("Pendulum rejects bad actions and parameters", "[rl][env][pendulum]") {
  PendulumParameters parameters;
  PendulumState state = started(parameters);
  Vector<double> observation(3);
  REQUIRE_INVALID(step(parameters, state, one(std::nan("")), observation), "step (Pendulum)", "action contains NaN");
  REQUIRE_INVALID(step(parameters, state, Vector<double>::Zero(2), observation), "action must have 1 entries, got 2");
  Vector<double> short_observation(2);
  REQUIRE_INVALID(step(parameters, state, one(0.0), short_observation), "observation must have 3 entries");
  PendulumState fresh;
  REQUIRE_INVALID(step(parameters, fresh, one(0.0), observation), "call reset first");
  parameters.dt = 0;
  REQUIRE_INVALID(parameters.validate(), "PendulumParameters", "dt must be > 0");
  parameters = {};
  parameters.max_episode_steps = 0;
  REQUIRE_INVALID(parameters.validate(), "PendulumParameters", "max_episode_steps");
  const EnvironmentSpec s = spec(PendulumParameters{});
  CHECK(s.name == "Pendulum-v1");
  CHECK(s.observation_size == 3);
  CHECK(s.action_low[0] == -2.0);
  CHECK(s.action_high[0] == 2.0);
  CHECK(s.max_episode_steps == 200);
}

TEST_CASE("a MountainCarContinuous step follows Gymnasium's equations", "[rl][env][mountaincar]") {
  const MountainCarContinuousParameters parameters;
  MountainCarState state = started(parameters);
  state.position = -0.5;
  state.velocity = 0;
  Vector<double> observation(2);
  const StepResult result = step(parameters, state, one(0.5), observation);
  // v = 0.5 * 0.0015 - 0.0025 cos(-1.5); x = -0.5 + v; stored as float32
  const double velocity = 0.00075 - 0.0025 * std::cos(-1.5);
  CHECK(velocity == Approx(0.000573156995830743).epsilon(1e-12));
  CHECK(state.velocity == static_cast<double>(static_cast<float>(velocity)));
  CHECK(state.position == static_cast<double>(static_cast<float>(-0.5 + velocity)));
  CHECK(observation[0] == state.position);
  CHECK(result.reward == Approx(-0.025).epsilon(1e-15));
  CHECK_FALSE(result.terminated);

  // reaching the goal: +100 and termination
  state.position = 0.44;
  state.velocity = 0.02;
  const StepResult goal = step(parameters, state, one(1.0), observation);
  CHECK(goal.terminated);
  CHECK(goal.reward == Approx(99.9).epsilon(1e-15));
  REQUIRE_INVALID(step(parameters, state, one(0.0), observation), "call reset first");

  // the left wall stops the car; the reward uses the unclipped action, the force the clipped one
  MountainCarState wall = started(parameters);
  wall.position = -1.19;
  wall.velocity = -0.05;
  const StepResult hit = step(parameters, wall, one(-3.0), observation);
  CHECK(wall.position == static_cast<double>(static_cast<float>(-1.2)));
  CHECK(wall.velocity == 0.0);
  CHECK(hit.reward == Approx(-0.9).epsilon(1e-15));
  MountainCarState fast = started(parameters), capped = started(parameters);
  fast.position = capped.position = -0.52;  // cos(3 x) ~ 0: the speed limit binds
  fast.velocity = capped.velocity = 0.069;
  step(parameters, fast, one(3.0), observation);
  step(parameters, capped, one(1.0), observation);
  CHECK(fast.velocity == capped.velocity);
  CHECK(fast.velocity == static_cast<double>(static_cast<float>(0.07)));  // speed limit
}

TEST_CASE("MountainCarContinuous resets in [-0.6 -0.4] at rest and truncates at 999", "[rl][env][mountaincar]") {
  const MountainCarContinuousParameters parameters;
  MountainCarState state;
  Vector<double> observation(2);
  reset(parameters, state, 5, observation);
  for (int episode = 0; episode < 500; ++episode) {
    reset(parameters, state, observation);
    CHECK(state.position >= -0.6);
    CHECK(state.position < -0.4);
    CHECK(state.velocity == 0.0);
    CHECK(observation[0] == static_cast<double>(static_cast<float>(state.position)));
  }
  int steps = 0;
  StepResult result;
  do {
    result = step(parameters, state, one(0.0), observation);  // no force: the car never reaches the goal
    ++steps;
  } while (!result.truncated && !result.terminated);
  CHECK(steps == 999);
  CHECK(result.truncated);
  CHECK_FALSE(result.terminated);
  MountainCarContinuousParameters bad;
  bad.min_position = 1.0;
  REQUIRE_INVALID(bad.validate(), "MountainCarContinuousParameters", "min_position must be < max_position");
  MountainCarState live = started(parameters);
  REQUIRE_INVALID(step(parameters, live, one(std::numeric_limits<double>::infinity()), observation),
                  "step (MountainCarContinuous)", "action contains NaN or Inf");
}
