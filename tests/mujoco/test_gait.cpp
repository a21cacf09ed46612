// examples/mujoco/gait.hpp: the rules that name a gait mode, on given descriptors and on scripted
// episodes (a cheetah started on its back, a hopper tipped forward or back, a resting swimmer, a
// collapsing humanoid).
#include "gait.hpp"
#include "mujoco_env.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace gait_test {

namespace mj = kspin_mujoco;
namespace rl = kspin::rl;
using kspin::Index;
using kspin::Vector;
using mj::Task;

// Labelled episodes: each descriptor set with the mode gait.hpp's documented rules give it, chosen
// from the meaning of the mode (not from the code), on both sides of every threshold of the
// default GaitRules (moving 0.01 m/s, running 0.5 m/s, standing 0.3 m/s, one leg 5%, upside down
// more than half the episode), and where two rules compete, which one wins.
struct Labelled {
  Task task;
  mj::GaitDescriptors episode;
  const char* mode;
  const char* why;
};

mj::GaitDescriptors episode(double velocity, bool terminated = false, double upside_down = 0, double pitch = 0,
                            double left_foot = 0.5, double right_foot = 0.5) {
  mj::GaitDescriptors g;
  g.length = terminated ? 120 : 1000;
  g.terminated = terminated;
  g.mean_forward_velocity = velocity;
  g.upside_down_fraction = upside_down;
  g.final_pitch = pitch;
  g.left_foot_contact = left_foot;
  g.right_foot_contact = right_foot;
  return g;
}

TEST_CASE("mujoco gait: labelled episodes get their modes, on both sides of every threshold", "[mujoco]") {
  const Labelled cases[] = {
      {Task::swimmer, episode(0.01), "moving", "exactly the moving speed counts as moving"},
      {Task::swimmer, episode(0.0099), "static", "just below the moving speed"},
      {Task::swimmer, episode(-0.2), "static", "swimming backwards is not the wanted direction"},
      {Task::hopper, episode(0.5), "hopping", "exactly the running speed"},
      {Task::hopper, episode(0.4999), "balancing", "upright but slower than the running speed"},
      {Task::hopper, episode(2.0, true, 0, 0.01), "diving", "fell leaning forward"},
      {Task::hopper, episode(2.0, true, 0, -0.01), "falling back", "fell leaning back, however fast it went"},
      {Task::hopper, episode(0.0, true, 0, 0.0), "falling back", "a fall with zero pitch is not forward"},
      {Task::walker2d, episode(0.5), "walking", "exactly the running speed"},
      {Task::walker2d, episode(0.3), "balancing", "slower than the running speed"},
      {Task::walker2d, episode(1.0, true, 0, 0.3), "diving", "fell forward"},
      {Task::half_cheetah, episode(0.5), "running", "exactly the running speed"},
      {Task::half_cheetah, episode(0.49), "standing", "below the running speed"},
      {Task::half_cheetah, episode(5.0, false, 0.5), "running", "upside down for exactly half: not more than half"},
      {Task::half_cheetah, episode(5.0, false, 0.51), "flipped", "on its back most of the time, however fast"},
      {Task::ant, episode(1.0, true, 0.9), "unhealthy", "an early end wins over being upside down"},
      {Task::ant, episode(1.0, false, 0.9), "flipped", "upside down most of the episode"},
      {Task::ant, episode(0.5), "running", "exactly the running speed"},
      {Task::ant, episode(0.2), "static", "below the running speed"},
      {Task::humanoid, episode(2.0, true), "fallen", "an early end, whatever the speed"},
      {Task::humanoid, episode(0.3), "forward, two legs", "exactly the standing speed is moving"},
      {Task::humanoid, episode(0.2999), "standing", "just below the standing speed"},
      {Task::humanoid, episode(-0.2999), "standing", "slow backwards is standing too"},
      {Task::humanoid, episode(-0.3), "backward, two legs", "exactly the standing speed, backwards"},
      {Task::humanoid, episode(1.0, false, 0, 0, 0.05, 0.6), "forward, two legs", "a foot touching 5% of the time is used"},
      {Task::humanoid, episode(1.0, false, 0, 0, 0.6, 0.0499), "forward, one leg", "the right foot almost never touches"},
      {Task::humanoid, episode(-1.0, false, 0, 0, 0.01, 0.9), "backward, one leg", "backwards on the right leg"},
      {Task::custom, episode(0.5), "moving", "a custom task moves at the running speed"},
      {Task::custom, episode(0.1), "static", "a custom task's threshold is the running speed, not the swimmer's"},
  };
  for (const Labelled& c : cases) {
    INFO(mj::task_name(c.task) << ": " << c.why);
    CHECK(mj::classify_gait(c.task, c.episode) == c.mode);
  }
}

TEST_CASE("mujoco gait: the thresholds come from GaitRules, and each task's wanted mode", "[mujoco]") {
  mj::GaitRules strict;
  strict.running_velocity = 3.0;
  strict.upside_down_fraction = 0.2;
  CHECK(mj::classify_gait(Task::hopper, episode(2.0)) == "hopping");
  CHECK(mj::classify_gait(Task::hopper, episode(2.0), strict) == "balancing");
  CHECK(mj::classify_gait(Task::half_cheetah, episode(5.0, false, 0.3)) == "running");
  CHECK(mj::classify_gait(Task::half_cheetah, episode(5.0, false, 0.3), strict) == "flipped");
  CHECK(mj::wanted_gait(Task::swimmer) == "moving");
  CHECK(mj::wanted_gait(Task::hopper) == "hopping");
  CHECK(mj::wanted_gait(Task::walker2d) == "walking");
  CHECK(mj::wanted_gait(Task::half_cheetah) == "running");
  CHECK(mj::wanted_gait(Task::ant) == "running");
  CHECK(mj::wanted_gait(Task::humanoid) == "forward, two legs");
  CHECK(mj::majority_gait({"running", "flipped", "running"}) == "running");
  CHECK(mj::majority_gait({"flipped", "running"}) == "flipped");  // a tie: the first in name order
  CHECK(mj::majority_gait({}).empty());
}

// One episode of a constant action from a reset state changed by `set` (then mj_forward).
template <class Set>
mj::GaitDescriptors scripted(Task task, double action_value, Index max_steps, Set&& set) {
  const mj::MujocoParameters p = mj::make_task(task);
  const rl::EnvironmentSpec s = mj::spec(p);
  mj::MujocoState state;
  Vector<double> observation(s.observation_size), action = Vector<double>::Constant(s.action_size, action_value);
  rl::reset(p, state, 1, rl::OutVector<double>(observation));
  set(state.simulation.get());
  mj_forward(p.model.get(), state.simulation.get());
  mj::GaitRecorder recorder(p);
  for (Index t = 0; t < max_steps; ++t) {
    const rl::StepResult r = mj::step(p, state, action, observation);
    recorder.record(state.simulation.get(), r, state.last_terms);
    if (r.terminated || r.truncated) break;
  }
  return recorder.descriptors();
}

TEST_CASE("mujoco gait: scripted episodes get the modes they act out", "[mujoco]") {
  const mj::GaitDescriptors cheetah = scripted(Task::half_cheetah, 0.0, 200, [](mjData* d) {
    d->qpos[1] = 0.3;
    d->qpos[2] = std::numbers::pi;  // on its back
  });
  CHECK(cheetah.upside_down_fraction > 0.9);
  CHECK(mj::classify_gait(Task::half_cheetah, cheetah) == "flipped");

  const mj::GaitDescriptors forward = scripted(Task::hopper, 0.0, 1000, [](mjData* d) { d->qpos[2] = 0.15; });
  CHECK(forward.terminated);
  CHECK(forward.final_pitch > 0);
  CHECK(mj::classify_gait(Task::hopper, forward) == "diving");
  const mj::GaitDescriptors back = scripted(Task::hopper, 0.0, 1000, [](mjData* d) { d->qpos[2] = -0.15; });
  CHECK(back.terminated);
  CHECK(mj::classify_gait(Task::hopper, back) == "falling back");

  const mj::GaitDescriptors swimmer = scripted(Task::swimmer, 0.0, 200, [](mjData*) {});
  CHECK(swimmer.length == 200);
  CHECK(mj::classify_gait(Task::swimmer, swimmer) == "static");

  const mj::GaitDescriptors humanoid = scripted(Task::humanoid, 0.0, 1000, [](mjData*) {});
  CHECK(humanoid.terminated);
  CHECK(humanoid.left_foot_contact + humanoid.right_foot_contact > 0);  // it stood on its feet before it fell
  CHECK(mj::classify_gait(Task::humanoid, humanoid) == "fallen");
}

}  // namespace gait_test
