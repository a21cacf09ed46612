// Support of the tests of kspin/rl/algo/: a tiny continuous task and a scratch directory.
#pragma once

#include <kspin/rl/env/environment.hpp>

#include <algorithm>
#include <filesystem>
#include <string>

#include <unistd.h>

// A point on a line, pushed by the action, paid -x^2 per step. Learnable in a few thousand steps
// by a few-unit network, so the tests stay fast under the sanitizers; the optimum moves x to 0
// and keeps it there.
namespace reach_target {

struct State {
  double x = 0;
  kspin::rl::EpisodeClock clock;
  kspin::rl::Rng rng;
};

struct Parameters {
  using State = reach_target::State;
  double gain = 0.25;             // x' = x + gain a
  kspin::Index episode_steps = 20;
  void validate() const {}
};

inline kspin::rl::EnvironmentSpec spec(const Parameters& p) {
  return kspin::rl::box_action_spec("ReachTarget", 1, -1.0, 1.0, p.episode_steps);
}
inline void reset(const Parameters&, State& s, kspin::rl::OutVector<double> observation) {
  s.x = kspin::rl::uniform(s.rng, -1.0, 1.0);
  kspin::rl::start_episode(s.clock);
  observation[0] = s.x;
}
inline kspin::rl::StepResult step(const Parameters& p, State& s, const kspin::rl::InVector<double>& action,
                                  kspin::rl::OutVector<double> observation) {
  kspin::rl::require_step_input(s.clock, action, 1, 1, observation.size(), "step (ReachTarget)");
  s.x = std::clamp(s.x + p.gain * std::clamp(action[0], -1.0, 1.0), -2.0, 2.0);
  kspin::rl::StepResult result;
  result.reward = -s.x * s.x;
  kspin::rl::end_step(s.clock, p.episode_steps, result);
  observation[0] = s.x;
  return result;
}

}  // namespace reach_target

namespace kspin::testing {
// A fresh directory under the system's temporary directory, removed with everything in it. The
// name holds the process id, so that test runs side by side (ctest -j, other checkouts) do not
// share one.
struct TemporaryDirectory {
  std::filesystem::path path;
  explicit TemporaryDirectory(const std::string& name)
      : path(std::filesystem::temp_directory_path() / ("kspin_algo_" + name + "_" + std::to_string(getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TemporaryDirectory() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};
}  // namespace kspin::testing
