// The environment interface and vectorized stepping (kspin/rl/env/environment.hpp).
#include "support/helpers.hpp"

#include <kspin/rl/rl.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <limits>
#include <utility>
#include <vector>

using namespace kspin;
using namespace kspin::rl;

namespace {
struct NotAnEnvironment {
  using State = int;
};
}  // namespace

// A user's environment in its own namespace: a random walk on the integers that terminates at +-3.
namespace user_walk {
struct WalkState {
  int position = 0;
  kspin::rl::EpisodeClock clock;
  kspin::rl::Rng rng;
};
struct WalkParameters {
  using State = WalkState;
  void validate() const {}
};
inline kspin::rl::EnvironmentSpec spec(const WalkParameters&) {
  return kspin::rl::discrete_action_spec("Walk", 1, 1, 50);
}
inline void reset(const WalkParameters&, WalkState& s, kspin::rl::OutVector<double> observation) {
  s.position = 0;
  kspin::rl::start_episode(s.clock);
  observation[0] = 0;
}
inline kspin::rl::StepResult step(const WalkParameters&, WalkState& s, const kspin::rl::InVector<double>& action,
                                  kspin::rl::OutVector<double> observation) {
  kspin::rl::require_step_input(s.clock, action, 1, 1, observation.size(), "step (Walk)");
  s.position += kspin::rl::uniform01(s.rng) < 0.5 ? -1 : 1;
  observation[0] = s.position;
  kspin::rl::StepResult result;
  result.reward = -1.0;
  result.terminated = std::abs(s.position) == 3;
  kspin::rl::end_step(s.clock, 50, result);
  return result;
}
}  // namespace user_walk

static_assert(!Environment<NotAnEnvironment>);
static_assert(!HasEnvironmentSpec<NotAnEnvironment>);
static_assert(Environment<user_walk::WalkParameters>);  // the seeded reset comes from kspin::rl

TEST_CASE("an environment from another namespace gets the seeded reset and vector stepping", "[rl][env][vector]") {
  // Each copy's walk (its positions over 100 steps) and the episodes that ended.
  auto run = [](std::uint64_t seed) {
    VectorEnvironment<user_walk::WalkParameters> env = make_vector_environment(user_walk::WalkParameters{}, 2);
    reset(env, seed);
    const Matrix<double> actions = Matrix<double>::Zero(1, 2);
    std::array<std::vector<double>, 2> walks;
    for (int t = 0; t < 100; ++t) {
      step(env, actions);
      for (Index c = 0; c < 2; ++c) walks[static_cast<std::size_t>(c)].push_back(env.observations(0, c));
    }
    return std::make_pair(walks, env.finished.size());
  };
  const auto five = run(5);
  CHECK(five == run(5));               // same seed, same walks
  CHECK(five.first != run(6).first);   // the seed reaches the copies' generators
  CHECK(five.first[0] != five.first[1]);  // and each copy draws its own stream
  CHECK(five.second > 0);
}

TEST_CASE("the episode clock counts steps, truncates at the limit and refuses a step after the end", "[rl][env]") {
  EpisodeClock clock;
  const Vector<double> action = Vector<double>::Zero(2);
  Vector<double> observation(3);
  CHECK_THROWS_WITH(require_step_input(clock, action, 2, 3, observation.size(), "step (Test)"),
                    Catch::Contains("step (Test)") && Catch::Contains("call reset first"));
  start_episode(clock);
  CHECK(clock.active);
  CHECK(clock.elapsed_steps == 0);
  CHECK_NOTHROW(require_step_input(clock, action, 2, 3, observation.size(), "step (Test)"));
  CHECK_THROWS_WITH(require_step_input(clock, action, 3, 3, observation.size(), "step (Test)"),
                    Catch::Contains("action must have 3 entries, got 2"));
  CHECK_THROWS_WITH(require_step_input(clock, action, 2, 4, observation.size(), "step (Test)"),
                    Catch::Contains("observation must have 4 entries, got 3"));
  Vector<double> not_finite = action;
  not_finite[1] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(require_step_input(clock, not_finite, 2, 3, observation.size(), "step (Test)"),
                    Catch::Contains("step (Test)") && Catch::Contains("action contains NaN or Inf"));

  // a limit of 3 steps: steps 1 and 2 run on, step 3 is truncated and stops the clock
  for (Index t = 1; t <= 3; ++t) {
    StepResult result;
    end_step(clock, 3, result);
    CHECK(clock.elapsed_steps == t);
    CHECK(result.truncated == (t == 3));
    CHECK(clock.active == (t < 3));
  }
  CHECK_THROWS_WITH(require_step_input(clock, action, 2, 3, observation.size(), "step (Test)"),
                    Catch::Contains("call reset first"));

  // a terminating step stops the clock before the limit, without truncation
  start_episode(clock);
  StepResult terminal;
  terminal.terminated = true;
  end_step(clock, 3, terminal);
  CHECK(!terminal.truncated);
  CHECK(!clock.active);
  CHECK(clock.elapsed_steps == 1);
}

TEST_CASE("a discrete action is an integer index in range", "[rl][env]") {
  CHECK(discrete_action(Vector<double>::Constant(1, 0.0), 3, "step (Test)") == 0);
  CHECK(discrete_action(Vector<double>::Constant(1, 2.0), 3, "step (Test)") == 2);
  CHECK_THROWS_WITH(discrete_action(Vector<double>::Constant(1, 3.0), 3, "step (Test)"),
                    Catch::Contains("action[0] must be an integer in [0, 3)"));
  CHECK_THROWS_WITH(discrete_action(Vector<double>::Constant(1, -1.0), 3, "step (Test)"),
                    Catch::Contains("action[0] must be an integer in [0, 3)"));
  CHECK_THROWS_WITH(discrete_action(Vector<double>::Constant(1, 0.5), 3, "step (Test)"),
                    Catch::Contains("action[0] must be an integer in [0, 3)"));
}

TEST_CASE("a vector environment steps copies seeded like single ones", "[rl][env][vector]") {
  PendulumParameters parameters;
  parameters.max_episode_steps = 7;
  VectorEnvironment<PendulumParameters> env = make_vector_environment(parameters, 3);
  reset(env, 42);
  std::vector<PendulumState> singles(3);
  Matrix<double> single_observations(3, 3);
  for (Index i = 0; i < 3; ++i)
    reset(parameters, singles[static_cast<std::size_t>(i)], mix_seed(42, static_cast<std::uint64_t>(i)),
          single_observations.col(i));
  CHECK(env.observations == single_observations);
  Matrix<double> actions(1, 3);
  std::vector<double> returns(3, 0.0);
  for (int t = 0; t < 7; ++t) {
    actions << 0.5 * t, -1.0, 2.0;
    step(env, actions);
    for (Index i = 0; i < 3; ++i) {
      Vector<double> observation(3);
      const StepResult result = step(parameters, singles[static_cast<std::size_t>(i)], actions.col(i), observation);
      returns[static_cast<std::size_t>(i)] += result.reward;
      CHECK(env.rewards[i] == result.reward);
      CHECK(env.truncated[static_cast<std::size_t>(i)] == result.truncated);
      if (result.truncated) {
        CHECK(env.final_observations.col(i) == observation);
      } else {
        CHECK(env.observations.col(i) == observation);
      }
    }
  }
  // every copy truncated at step 7 and started a new episode from its own stream
  REQUIRE(env.finished.size() == 3);
  for (const FinishedEpisode& episode : env.finished) {
    CHECK(episode.length == 7);
    CHECK_FALSE(episode.terminated);
    CHECK(episode.episode_return == Approx(returns[static_cast<std::size_t>(episode.environment)]).epsilon(1e-14));
  }
  for (Index i = 0; i < 3; ++i) {
    Vector<double> observation(3);
    reset(parameters, singles[static_cast<std::size_t>(i)], observation);
    CHECK(env.observations.col(i) == observation);
  }
  CHECK(env.steps_taken == 21);
  CHECK(env.running_lengths[0] == 0);
}

TEST_CASE("the same seed gives the same vectorized trajectory", "[rl][env][vector]") {
  auto run = [](std::uint64_t seed) {
    VectorEnvironment<BlackmailerParameters> env = make_vector_environment(BlackmailerParameters{}, 4);
    reset(env, seed);
    Matrix<double> actions = Matrix<double>::Constant(1, 4, 0.2);
    Vector<double> total = Vector<double>::Zero(4);
    std::size_t episodes = 0;
    for (int t = 0; t < 200; ++t) {
      step(env, actions);
      total += env.rewards;
      episodes += env.finished.size();
      env.finished.clear();
    }
    return std::make_pair(total, episodes);
  };
  CHECK(run(3) == run(3));
  CHECK(run(3).second != run(4).second);
}

TEST_CASE("a vector environment terminates and resets copies independently", "[rl][env][vector]") {
  VectorEnvironment<ShortestPathParameters> env = make_vector_environment(ShortestPathParameters{}, 2);
  reset(env, 0);
  Matrix<double> actions(1, 2);
  actions << ShortestPathParameters::go, ShortestPathParameters::stay;
  step(env, actions);
  CHECK(env.terminated[0]);
  CHECK_FALSE(env.terminated[1]);
  CHECK(env.final_observations(0, 0) == 0.0);  // the terminal state ...
  CHECK(env.observations(0, 0) == 1.0);        // ... then the next episode's start
  REQUIRE(env.finished.size() == 1);
  CHECK(env.finished[0].terminated);
  CHECK(env.finished[0].episode_return == 1.0);
  REQUIRE_INVALID(step(env, Matrix<double>::Zero(1, 3)), "step (VectorEnvironment)", "actions must be 1 x 2");
  REQUIRE_INVALID(make_vector_environment(ShortestPathParameters{}, 0), "make_vector_environment", "count must be >= 1");
  ShortestPathParameters bad;
  bad.max_episode_steps = 0;
  REQUIRE_INVALID(make_vector_environment(bad, 1), "ShortestPathParameters", "max_episode_steps");
}
