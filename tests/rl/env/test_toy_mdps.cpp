// The App. B MDPs as environments (kspin/rl/env/toy_mdps.hpp).
#include "support/helpers.hpp"

#include <kspin/rl/rl.hpp>

#include <catch2/catch.hpp>

#include <numbers>

using namespace kspin;
using namespace kspin::rl;

namespace {
Vector<double> toy_action(double value) { return Vector<double>::Constant(1, value); }
}  // namespace

static_assert(Environment<ShortestPathParameters>);
static_assert(Environment<BlackmailerParameters>);
static_assert(Environment<OptimalStoppingParameters>);

TEST_CASE("shortest path: staying pays c and going pays b and terminates", "[rl][env][toy]") {
  ShortestPathParameters parameters;
  parameters.b = 2.0;
  parameters.c = 0.5;
  parameters.max_episode_steps = 3;
  ShortestPathState state;
  Vector<double> observation(1);
  reset(parameters, state, 1, observation);
  CHECK(observation[0] == 1.0);
  StepResult result = step(parameters, state, toy_action(0), observation);
  CHECK(result.reward == 0.5);
  CHECK_FALSE(result.terminated);
  CHECK(observation[0] == 1.0);
  result = step(parameters, state, toy_action(1), observation);
  CHECK(result.reward == 2.0);
  CHECK(result.terminated);
  CHECK(observation[0] == 0.0);
  reset(parameters, state, observation);
  step(parameters, state, toy_action(0), observation);
  step(parameters, state, toy_action(0), observation);
  result = step(parameters, state, toy_action(0), observation);
  CHECK(result.truncated);
  reset(parameters, state, observation);
  REQUIRE_INVALID(step(parameters, state, toy_action(0.5), observation), "step (ShortestPath)",
                  "action[0] must be an integer in [0, 2), got 0.5");
  REQUIRE_INVALID(step(parameters, state, toy_action(2), observation), "integer in [0, 2)");
  REQUIRE_INVALID(step(parameters, state, toy_action(-1), observation), "integer in [0, 2)");
  CHECK(spec(parameters).action_count == 2);
}

TEST_CASE("blackmailer: the demand is paid and the victim refuses with probability a", "[rl][env][toy]") {
  const BlackmailerParameters parameters;
  BlackmailerState state;
  Vector<double> observation(1);
  reset(parameters, state, 9, observation);
  StepResult result = step(parameters, state, toy_action(1.0), observation);
  CHECK(result.reward == 1.0);
  CHECK(result.terminated);  // a = 1 always ends the game
  reset(parameters, state, observation);
  CHECK(step(parameters, state, toy_action(7.0), observation).reward == 1.0);  // clipped to 1
  const int trials = 20000;
  int refusals = 0;
  for (int t = 0; t < trials; ++t) {
    reset(parameters, state, observation);
    result = step(parameters, state, toy_action(0.25), observation);
    CHECK(result.reward == 0.25);
    refusals += result.terminated ? 1 : 0;
  }
  CHECK(std::abs(refusals / static_cast<double>(trials) - 0.25) < 5 * std::sqrt(0.25 * 0.75 / trials));
  reset(parameters, state, observation);
  CHECK(step(parameters, state, toy_action(0.0), observation).reward == parameters.min_demand);
  // same seed, same refusals
  BlackmailerState a, b;
  reset(parameters, a, 4, observation);
  reset(parameters, b, 4, observation);
  for (int t = 0; t < 50; ++t) {
    const StepResult ra = step(parameters, a, toy_action(0.1), observation);
    const StepResult rb = step(parameters, b, toy_action(0.1), observation);
    CHECK(ra.terminated == rb.terminated);
    if (ra.terminated) {
      reset(parameters, a, observation);
      reset(parameters, b, observation);
    }
  }
  BlackmailerParameters bad;
  bad.min_demand = 0;
  REQUIRE_INVALID(bad.validate(), "BlackmailerParameters", "min_demand must lie in (0, 1]");
}

TEST_CASE("optimal stopping: continue shrinks x at cost |x| or c in the cone and stop costs c", "[rl][env][toy]") {
  OptimalStoppingParameters parameters;  // alpha 0.5, c 1, cone around angle 0 of half-width pi/8
  OptimalStoppingState state;
  Vector<double> observation(2);
  reset(parameters, state, 2, observation);
  const double r = std::hypot(observation[0], observation[1]);
  CHECK(r >= 0.1);
  CHECK(r <= 2.0);
  state.x = 0.0;
  state.y = 1.5;  // outside the cone
  StepResult result = step(parameters, state, toy_action(0), observation);
  CHECK(result.reward == -1.5);
  CHECK(observation[1] == 0.75);
  CHECK_FALSE(result.terminated);
  state.x = 0.3;
  state.y = 0.01;  // inside the cone
  result = step(parameters, state, toy_action(0), observation);
  CHECK(result.reward == -1.0);
  CHECK(state.x == 0.15);
  result = step(parameters, state, toy_action(1), observation);
  CHECK(result.reward == -1.0);
  CHECK(result.terminated);
  CHECK(observation.norm() == 0.0);
  CHECK(in_cone(parameters, 1.0, std::tan(std::numbers::pi / 8) * 0.99));
  CHECK_FALSE(in_cone(parameters, 1.0, std::tan(std::numbers::pi / 8) * 1.01));
  CHECK_FALSE(in_cone(parameters, -1.0, 0.0));
  parameters.cone_direction = std::numbers::pi;
  CHECK(in_cone(parameters, -1.0, -0.01));  // the wrap-around at +-pi
  parameters.cone_half_angle = 0;
  CHECK_FALSE(in_cone(parameters, -1.0, 0.0));
  OptimalStoppingParameters bad;
  bad.alpha = 1.0;
  REQUIRE_INVALID(bad.validate(), "OptimalStoppingParameters", "alpha must lie in (0, 1)");
  bad = {};
  bad.initial_radius_low = 0;
  REQUIRE_INVALID(bad.validate(), "initial radii");
}
