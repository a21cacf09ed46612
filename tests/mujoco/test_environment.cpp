// examples/mujoco/mujoco_env.hpp: Gymnasium v4 semantics of the six tasks (observation and action
// sizes, the reward decomposed on scripted actions, termination, truncation, reset noise), bit-exact
// determinism (same seed, copies, checkpoints, two threads), MuJoCo's errors and warnings, and the
// generic task on a model of one's own.
#include "mujoco_env.hpp"
#include "support/helpers.hpp"

#include <kspin/rl/algo/config.hpp>
#include <kspin/rl/algo/state_io.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace environment_test {

namespace mj = kspin_mujoco;
namespace rl = kspin::rl;
using kspin::Index;
using kspin::Vector;
using mj::Task;

const Task all_tasks[] = {Task::swimmer, Task::hopper, Task::walker2d, Task::half_cheetah, Task::ant, Task::humanoid};

// A trajectory under a fixed, seeded stream of uniform actions: every observation and reward.
std::vector<double> rollout(const mj::MujocoParameters& p, std::uint64_t seed, Index steps) {
  const rl::EnvironmentSpec s = mj::spec(p);
  mj::MujocoState state;
  Vector<double> observation(s.observation_size), action(s.action_size);
  rl::reset(p, state, seed, rl::OutVector<double>(observation));
  kspin::Rng actions(seed + 1000);
  std::vector<double> trace(observation.data(), observation.data() + observation.size());
  for (Index t = 0; t < steps; ++t) {
    for (Index a = 0; a < s.action_size; ++a) action[a] = rl::uniform(actions, s.action_low[a], s.action_high[a]);
    const rl::StepResult r = mj::step(p, state, action, observation);
    trace.insert(trace.end(), observation.data(), observation.data() + observation.size());
    trace.push_back(r.reward);
    if (r.terminated || r.truncated) {
      mj::reset(p, state, rl::OutVector<double>(observation));
      trace.insert(trace.end(), observation.data(), observation.data() + observation.size());
    }
  }
  return trace;
}

TEST_CASE("mujoco env: observation and action sizes of the six v4 tasks (Ant 111 with contact forces)", "[mujoco]") {
  const Index observations[] = {8, 11, 17, 17, 27, 376}, actions[] = {2, 3, 6, 6, 8, 17};
  const char* names[] = {"Swimmer-v4", "Hopper-v4", "Walker2d-v4", "HalfCheetah-v4", "Ant-v4", "Humanoid-v4"};
  for (int i = 0; i < 6; ++i) {
    const mj::MujocoParameters p = mj::make_task(all_tasks[i]);
    const rl::EnvironmentSpec s = mj::spec(p);
    CHECK(s.name == names[i]);
    CHECK(s.observation_size == observations[i]);
    CHECK(s.action_size == actions[i]);
    CHECK(s.max_episode_steps == 1000);
    const double bound = all_tasks[i] == Task::humanoid ? 0.4 : 1.0;
    CHECK((s.action_low.array() == -bound).all());
    CHECK((s.action_high.array() == bound).all());
  }
  mj::MujocoParameters ant = mj::make_task(Task::ant);
  ant.use_contact_forces = true;
  CHECK(mj::spec(ant).observation_size == 111);
  CHECK(mj::make_task(Task::hopper).dt() == Approx(0.008).epsilon(1e-15));
  CHECK(mj::make_task(Task::half_cheetah).dt() == Approx(0.05).epsilon(1e-15));
  CHECK(mj::make_task(Task::humanoid).dt() == Approx(0.015).epsilon(1e-15));
  static_assert(rl::check_environment<mj::MujocoParameters>());
}

// The position whose difference over dt gives the forward velocity, computed here from the
// documented source (docs/mujoco-tasks.md, "One step, one reset"), independently of the adapter.
double documented_position(Task task, const mjModel* m, const mjData* d) {
  if (task == Task::ant) return d->xpos[3];  // body 1 (torso), x
  if (task == Task::humanoid) {
    double mass = 0, moment = 0;
    for (int b = 0; b < m->nbody; ++b) {
      mass += m->body_mass[b];
      moment += m->body_mass[b] * d->xipos[3 * b];
    }
    return moment / mass;
  }
  return d->qpos[0];
}

TEST_CASE("mujoco env: the reward decomposes into the forward term, the healthy reward and the control cost", "[mujoco]") {
  const double weights[] = {1.0, 1.0, 1.0, 1.0, 1.0, 1.25}, ctrl[] = {1e-4, 1e-3, 1e-3, 0.1, 0.5, 0.1};
  const double healthy[] = {0, 1, 1, 0, 1, 5};
  for (int i = 0; i < 6; ++i) {
    const Task task = all_tasks[i];
    INFO("task " << mj::task_name(task));
    const mj::MujocoParameters p = mj::make_task(task);
    const rl::EnvironmentSpec s = mj::spec(p);
    mj::MujocoState state;
    Vector<double> observation(s.observation_size);
    rl::reset(p, state, 7, rl::OutVector<double>(observation));
    const mjModel* m = p.model.get();
    for (int t = 0; t < 5; ++t) {
      Vector<double> action(s.action_size);
      for (Index a = 0; a < s.action_size; ++a) action[a] = s.action_high[a] * static_cast<double>((a + t) % 3 - 1) * 0.5;  // scripted
      const double before = documented_position(task, m, state.simulation.get());
      const rl::StepResult r = mj::step(p, state, action, observation);
      const double after = documented_position(task, m, state.simulation.get());
      const double velocity = (after - before) / (m->opt.timestep * static_cast<double>(p.frame_skip));
      const double control_cost = ctrl[i] * action.squaredNorm();
      CHECK(state.last_terms.forward_velocity == Approx(velocity).epsilon(1e-12).margin(1e-12));
      CHECK(state.last_terms.control_cost == Approx(control_cost).epsilon(1e-15));
      CHECK(state.last_terms.healthy_reward == healthy[i]);
      CHECK(r.reward == Approx(weights[i] * velocity + healthy[i] - control_cost).epsilon(1e-12).margin(1e-12));
      if (r.terminated) break;
    }
  }
}

// A copy of a task's model without gravity, contacts, joint limits, passive forces (springs,
// damping, Swimmer's fluid) or actuation: a body started with a root x velocity then translates
// at exactly that velocity whatever the action, so the reward is known without simulating.
mj::Model free_flight_model(const mj::Model& model) {
  mjModel* copy = mj_copyModel(nullptr, model.get());
  copy->opt.disableflags |= mjDSBL_GRAVITY | mjDSBL_CONTACT | mjDSBL_LIMIT | mjDSBL_PASSIVE | mjDSBL_ACTUATION;
  return mj::Model(copy, [](const mjModel* m) { mj_deleteModel(const_cast<mjModel*>(m)); });
}

TEST_CASE("mujoco env: golden rewards of one scripted step per task, computed by hand", "[mujoco]") {
  // The state: qpos0 with the height coordinate set to `height`, qvel zero but for the root's x
  // velocity 0.5 (dof 0 of every task). The action: a_i = step * (i + 1). Each expected reward was
  // worked out by hand from docs/mujoco-tasks.md's table: forward weight * 0.5 + healthy reward
  // (paid also on a terminating step in v4) - control weight * sum(a_i^2).
  struct Golden {
    Task task;
    int height_coordinate;  // qpos index of the height the healthy range applies to
    double height;
    double action_step;
    double reward;
    bool terminated;
  };
  const Golden cases[] = {
      // 0.5 - 1e-4 * (0.01 + 0.04)
      {Task::swimmer, 1, 0.0, 0.1, 0.499995, false},
      // 0.5 + 1 - 1e-3 * (0.01 + 0.04 + 0.09); z = 1.25 > 0.7
      {Task::hopper, 1, 1.25, 0.1, 1.49986, false},
      // the same below z = 0.7: unhealthy, terminated, the healthy reward still paid
      {Task::hopper, 1, 0.6, 0.1, 1.49986, true},
      // 0.5 + 1 - 1e-3 * 0.91 (0.91 = 0.1^2 + ... + 0.6^2); 0.8 < z < 2
      {Task::walker2d, 1, 1.25, 0.1, 1.49909, false},
      {Task::walker2d, 1, 2.2, 0.1, 1.49909, true},
      // 0.5 - 0.1 * 0.91; never terminates
      {Task::half_cheetah, 1, 0.0, 0.1, 0.409, false},
      // 0.5 + 1 - 0.5 * 2.04 (2.04 = 0.1^2 + ... + 0.8^2); 0.2 <= z <= 1 (closed: 1 itself is healthy)
      {Task::ant, 2, 0.75, 0.1, 0.48, false},
      {Task::ant, 2, 1.0, 0.1, 0.48, false},
      {Task::ant, 2, 1.2, 0.1, 0.48, true},
      // 1.25 * 0.5 + 5 - 0.1 * 0.0004 * 1785 (1785 = 1^2 + ... + 17^2); 1 < z < 2
      {Task::humanoid, 2, 1.4, 0.02, 5.5536, false},
      {Task::humanoid, 2, 2.5, 0.02, 5.5536, true},
  };
  for (const Golden& golden : cases) {
    INFO("task " << mj::task_name(golden.task) << ", height " << golden.height);
    mj::MujocoParameters p = mj::make_task(golden.task);
    p.model = free_flight_model(p.model);
    const rl::EnvironmentSpec s = mj::spec(p);
    mj::MujocoState state;
    Vector<double> observation(s.observation_size), action(s.action_size);
    mj::reset(p, state, 1, rl::OutVector<double>(observation));
    const mjModel* m = p.model.get();
    mjData* d = state.simulation.get();
    for (int i = 0; i < m->nq; ++i) d->qpos[i] = m->qpos0[i];
    for (int i = 0; i < m->nv; ++i) d->qvel[i] = 0;
    d->qpos[golden.height_coordinate] = golden.height;
    d->qvel[0] = 0.5;
    mj_forward(m, d);
    for (Index a = 0; a < s.action_size; ++a) action[a] = golden.action_step * static_cast<double>(a + 1);
    const rl::StepResult r = mj::step(p, state, action, observation);
    CHECK(state.last_terms.forward_velocity == Approx(0.5).epsilon(0).margin(1e-9));
    CHECK(r.reward == Approx(golden.reward).epsilon(0).margin(1e-9));
    CHECK(r.terminated == golden.terminated);
    CHECK_FALSE(r.truncated);
  }
}

TEST_CASE("mujoco env: observations are the documented parts of the state", "[mujoco]") {
  SECTION("hopper: qpos[1:] and qvel clipped to +-10") {
    const mj::MujocoParameters p = mj::make_task(Task::hopper);
    mj::MujocoState state;
    Vector<double> observation(11), action = Vector<double>::Zero(3);
    rl::reset(p, state, 3, rl::OutVector<double>(observation));
    mjData* d = state.simulation.get();
    for (int k = 0; k < 5; ++k) CHECK(observation[k] == d->qpos[k + 1]);
    for (int k = 0; k < 6; ++k) CHECK(observation[5 + k] == d->qvel[k]);
    mj::step(p, state, action, observation);
    d->qvel[3] = 50;  // what the next observation would clip
    const mjModel* m = p.model.get();
    mj::MujocoParameters copy = p;
    Vector<double> clipped(11);
    mj::observe(copy, d, rl::OutVector<double>(clipped));
    CHECK(clipped[5 + 3] == 10.0);
    CHECK(m->nq == 6);
  }
  SECTION("humanoid: qpos[2:], qvel, cinert, cvel, qfrc_actuator, cfrc_ext (after mj_rnePostConstraint)") {
    const mj::MujocoParameters p = mj::make_task(Task::humanoid);
    mj::MujocoState state;
    Vector<double> observation(376), action = Vector<double>::Constant(17, 0.3);
    rl::reset(p, state, 3, rl::OutVector<double>(observation));
    // step until the feet touch the floor (cfrc_ext is zero in the air)
    for (int t = 0; t < 100 && state.simulation.get()->ncon == 0; ++t) REQUIRE_FALSE(mj::step(p, state, action, observation).terminated);
    const mjData* d = state.simulation.get();
    // Each block whole, at its offset (a shifted block fails), and none of them all zeros (so
    // the comparison is not 0 == 0): qpos[2:] 22, qvel 23, cinert 14 x 10, cvel 14 x 6,
    // qfrc_actuator 23, cfrc_ext 14 x 6 (contact forces are real in v4).
    struct Block {
      const char* name;
      Index offset;
      const mjtNum* values;
      Index size;
    };
    const Block blocks[] = {{"qpos[2:]", 0, d->qpos + 2, 22}, {"qvel", 22, d->qvel, 23},          {"cinert", 45, d->cinert, 140},
                            {"cvel", 185, d->cvel, 84},       {"qfrc_actuator", 269, d->qfrc_actuator, 23}, {"cfrc_ext", 292, d->cfrc_ext, 84}};
    Index end = 0;
    for (const Block& block : blocks) {
      INFO(block.name);
      CHECK(block.offset == end);
      end = block.offset + block.size;
      Index differing = 0;
      double largest = 0;
      for (Index k = 0; k < block.size; ++k) {
        differing += observation[block.offset + k] != block.values[k];
        largest = std::max(largest, std::abs(block.values[k]));
      }
      CHECK(differing == 0);
      CHECK(largest > 0);
    }
    CHECK(end == 376);
  }
  SECTION("ant with contact forces: the cost and the 84 clipped entries") {
    mj::MujocoParameters p = mj::make_task(Task::ant);
    p.use_contact_forces = true;
    mj::MujocoState state;
    Vector<double> observation(111), action = Vector<double>::Constant(8, 0.5);
    rl::reset(p, state, 3, rl::OutVector<double>(observation));
    for (int t = 0; t < 20; ++t) mj::step(p, state, action, observation);
    const mjData* d = state.simulation.get();
    double sum = 0;
    for (int k = 0; k < 84; ++k) {
      const double f = std::clamp(d->cfrc_ext[k], -1.0, 1.0);
      CHECK(observation[27 + k] == f);
      sum += f * f;
    }
    CHECK(sum > 0);
    CHECK(state.last_terms.contact_cost == Approx(5e-4 * sum).epsilon(1e-14));
  }
}

TEST_CASE("mujoco env: an unhealthy state terminates (with v4's healthy reward), 1000 steps truncate", "[mujoco]") {
  SECTION("hopper tilted past 0.2 rad") {
    const mj::MujocoParameters p = mj::make_task(Task::hopper);
    mj::MujocoState state;
    Vector<double> observation(11), action = Vector<double>::Zero(3);
    rl::reset(p, state, 1, rl::OutVector<double>(observation));
    const rl::StepResult healthy = mj::step(p, state, action, observation);
    CHECK_FALSE(healthy.terminated);
    state.simulation.get()->qpos[2] = 0.5;
    const rl::StepResult fallen = mj::step(p, state, action, observation);
    CHECK(fallen.terminated);
    CHECK_FALSE(fallen.truncated);
    CHECK(state.last_terms.healthy_reward == 1.0);  // v4 pays it on the terminating step too
    REQUIRE_INVALID(mj::step(p, state, action, observation), "the episode has ended");
  }
  SECTION("walker2d below z = 0.8, ant above z = 1, humanoid below z = 1") {
    for (Task task : {Task::walker2d, Task::ant, Task::humanoid}) {
      INFO(mj::task_name(task));
      const mj::MujocoParameters p = mj::make_task(task);
      const rl::EnvironmentSpec s = mj::spec(p);
      mj::MujocoState state;
      Vector<double> observation(s.observation_size), action = Vector<double>::Zero(s.action_size);
      rl::reset(p, state, 1, rl::OutVector<double>(observation));
      const int z = task == Task::walker2d ? 1 : 2;
      state.simulation.get()->qpos[z] = task == Task::ant ? 1.5 : 0.3;
      CHECK(mj::step(p, state, action, observation).terminated);
    }
  }
  SECTION("terminate_when_unhealthy = false: no termination and no healthy reward when unhealthy") {
    mj::MujocoParameters p = mj::make_task(Task::hopper);
    p.terminate_when_unhealthy = false;
    mj::MujocoState state;
    Vector<double> observation(11), action = Vector<double>::Zero(3);
    rl::reset(p, state, 1, rl::OutVector<double>(observation));
    state.simulation.get()->qpos[2] = 0.5;
    CHECK_FALSE(mj::step(p, state, action, observation).terminated);
    CHECK(state.last_terms.healthy_reward == 0.0);
  }
  SECTION("swimmer and halfcheetah never terminate: truncated at step 1000 exactly") {
    for (Task task : {Task::swimmer, Task::half_cheetah}) {
      const mj::MujocoParameters p = mj::make_task(task);
      const rl::EnvironmentSpec s = mj::spec(p);
      mj::MujocoState state;
      Vector<double> observation(s.observation_size), action = Vector<double>::Constant(s.action_size, 0.7);
      rl::reset(p, state, 1, rl::OutVector<double>(observation));
      for (int t = 1; t <= 1000; ++t) {
        const rl::StepResult r = mj::step(p, state, action, observation);
        CHECK_FALSE(r.terminated);
        if (t < 1000) REQUIRE_FALSE(r.truncated);
        else CHECK(r.truncated);
      }
    }
  }
}

TEST_CASE("mujoco env: reset noise has the documented distribution (uniform; normal qvel for halfcheetah and ant)", "[mujoco]") {
  // Every coordinate of qpos (around qpos0) and of qvel, over 4000 resets: uniform U(-s, s) within
  // s with variance s^2 / 3, or normal s N(0, 1) with variance s^2 and about 31.7% of its draws
  // beyond s (which tells it from a uniform of the same variance). Ant's free-joint quaternion
  // (qpos[3:7]) gets the noise too, but mj_forward then normalizes it in qpos, as in Gymnasium,
  // which calls the same mj_forward: it is checked to be a unit quaternion instead.
  for (Task task : {Task::hopper, Task::half_cheetah, Task::ant}) {
    INFO(mj::task_name(task));
    const mj::MujocoParameters p = mj::make_task(task);
    const mjModel* m = p.model.get();
    const bool normal_velocity = task != Task::hopper;
    CHECK((p.velocity_noise == mj::VelocityNoise::normal) == normal_velocity);
    mj::MujocoState state;
    Vector<double> observation(mj::spec(p).observation_size);
    rl::reset(p, state, 11, rl::OutVector<double>(observation));
    const int n = 4000;
    Vector<double> qpos_sum = Vector<double>::Zero(m->nq), qpos_squares = Vector<double>::Zero(m->nq);
    Vector<double> qvel_sum = Vector<double>::Zero(m->nv), qvel_squares = Vector<double>::Zero(m->nv);
    double qpos_max = 0, qvel_max = 0, worst_unit = 0;
    std::int64_t beyond = 0;
    const bool free_root = m->njnt > 0 && m->jnt_type[0] == mjJNT_FREE;
    CHECK(free_root == (task == Task::ant));
    const auto quaternion = [&](int i) { return free_root && i >= 3 && i < 7; };
    for (int k = 0; k < n; ++k) {
      mj::reset(p, state, rl::OutVector<double>(observation));
      const mjData* d = state.simulation.get();
      if (free_root)
        worst_unit = std::max(worst_unit, std::abs(std::sqrt(d->qpos[3] * d->qpos[3] + d->qpos[4] * d->qpos[4] +
                                                             d->qpos[5] * d->qpos[5] + d->qpos[6] * d->qpos[6]) - 1));
      for (int i = 0; i < m->nq; ++i) {
        if (quaternion(i)) continue;
        const double dq = d->qpos[i] - m->qpos0[i];
        qpos_sum[i] += dq;
        qpos_squares[i] += dq * dq;
        qpos_max = std::max(qpos_max, std::abs(dq));
      }
      for (int i = 0; i < m->nv; ++i) {
        const double dv = d->qvel[i];
        qvel_sum[i] += dv;
        qvel_squares[i] += dv * dv;
        qvel_max = std::max(qvel_max, std::abs(dv));
        beyond += std::abs(dv) > p.reset_noise_scale;
      }
    }
    const double s = p.reset_noise_scale;
    CHECK(qpos_max <= s);
    CHECK(worst_unit < 1e-12);
    for (int i = 0; i < m->nq; ++i) {
      if (quaternion(i)) continue;
      CHECK(qpos_sum[i] / n == Approx(0).margin(4 * s / std::sqrt(3.0 * n)));
      CHECK(qpos_squares[i] / n == Approx(s * s / 3).epsilon(0.08));
    }
    const double velocity_variance = normal_velocity ? s * s : s * s / 3;
    for (int i = 0; i < m->nv; ++i) {
      CHECK(qvel_sum[i] / n == Approx(0).margin(4 * std::sqrt(velocity_variance / n)));
      CHECK(qvel_squares[i] / n == Approx(velocity_variance).epsilon(0.1));
    }
    const double share_beyond = static_cast<double>(beyond) / (static_cast<double>(n) * m->nv);
    if (normal_velocity) {
      CHECK(share_beyond == Approx(0.3173).margin(0.02));
      CHECK(qvel_max > 2.5 * s);
    } else {
      CHECK(share_beyond == 0.0);
      CHECK(qvel_max <= s);
    }
  }
}

TEST_CASE("mujoco env: same seed, same trajectory bit for bit; copies fork; two threads agree with one", "[mujoco]") {
  for (Task task : all_tasks) {
    INFO(mj::task_name(task));
    const mj::MujocoParameters p = mj::make_task(task);
    const std::vector<double> first = rollout(p, 5, 60), second = rollout(p, 5, 60), other = rollout(p, 6, 60);
    CHECK(first == second);
    CHECK(first != other);
    std::vector<double> threaded[2];
    std::thread a([&] { threaded[0] = rollout(p, 5, 60); });
    std::thread b([&] { threaded[1] = rollout(p, 6, 60); });
    a.join();
    b.join();
    CHECK(threaded[0] == first);
    CHECK(threaded[1] == other);
  }
  // a copied state continues exactly as the original
  const mj::MujocoParameters p = mj::make_task(Task::walker2d);
  mj::MujocoState state;
  Vector<double> observation(17), action = Vector<double>::Constant(6, 0.2), o1(17), o2(17);
  rl::reset(p, state, 2, rl::OutVector<double>(observation));
  for (int t = 0; t < 10; ++t) mj::step(p, state, action, observation);
  mj::MujocoState copy = state;
  REQUIRE(copy.simulation.get() != state.simulation.get());
  for (int t = 0; t < 10; ++t) {
    const rl::StepResult r1 = mj::step(p, state, action, o1), r2 = mj::step(p, copy, action, o2);
    CHECK(r1.reward == r2.reward);
    CHECK(o1 == o2);
  }
}

TEST_CASE("mujoco env: a checkpointed vector environment continues bit for bit", "[mujoco]") {
  namespace fs = std::filesystem;
  const fs::path file = fs::temp_directory_path() / "kspin-test-mujoco-env.ckpt";
  for (Task task : {Task::hopper, Task::humanoid}) {
    INFO(mj::task_name(task));
    const mj::MujocoParameters p = mj::make_task(task);
    rl::VectorEnvironment<mj::MujocoParameters> env = rl::make_vector_environment(p, 2);
    rl::reset(env, 9);
    kspin::Matrix<double> actions = kspin::Matrix<double>::Constant(env.spec.action_size, 2, 0.1);
    for (int t = 0; t < 30; ++t) rl::step(env, actions);
    {
      rl::CheckpointWriter out(file.string(), "test");
      rl::save_vector_environment(out, "env", env);
      out.commit();
    }
    rl::VectorEnvironment<mj::MujocoParameters> restored = rl::make_vector_environment(p, 2);
    {
      rl::CheckpointReader in(file.string(), "test");
      rl::load_vector_environment(in, "env", restored);
    }
    for (int t = 0; t < 40; ++t) {
      actions(0, 1) = 0.01 * t - 0.2;
      rl::step(env, actions);
      rl::step(restored, actions);
      REQUIRE(env.observations == restored.observations);
      REQUIRE(env.rewards == restored.rewards);
    }
    // a checkpoint of another task is refused
    rl::VectorEnvironment<mj::MujocoParameters> walker = rl::make_vector_environment(mj::make_task(Task::walker2d), 2);
    rl::CheckpointReader in(file.string(), "test");
    REQUIRE_INVALID(rl::load_vector_environment(in, "env", walker), "another model");
  }
  fs::remove(file);
}

TEST_CASE("mujoco env: the checkpoint's model fingerprint is 64-bit and unchanged for the tasks' models", "[mujoco]") {
  // the value earlier checkpoints hold (nq * 10^6 + nv * 10^3 + nbody, then computed in int)
  CHECK(mj::model_fingerprint(6, 6, 5) == 6006005);            // hopper
  CHECK(mj::model_fingerprint(24, 23, 14) == 24023014);        // humanoid
  CHECK(mj::model_fingerprint(mj::make_task(Task::ant).model.get()) == 15014014);
  // a model with 3000 coordinates overflowed an int (2^31 - 1 = 2147483647)
  CHECK(mj::model_fingerprint(3000, 2000, 1500) == std::int64_t{3002001500});
  CHECK(mj::model_fingerprint(3000, 2000, 1500) != mj::model_fingerprint(3000, 2000, 1501));
}

TEST_CASE("mujoco env: a simulation event replayed after a resume is counted once", "[mujoco]") {
  namespace fs = std::filesystem;
  const fs::path file = fs::temp_directory_path() / "kspin-test-mujoco-replayed.log";
  fs::remove(file);
  CHECK(mj::count_logged_events(file) == 0);  // no file, no events
  mj::SimulationLog log;
  log.echo = false;
  log.file = file;
  log.report("Hopper-v4", true, 0.5, 3, {7, 10}, "first");
  log.report("Hopper-v4", false, 0.9, 2, {7, 25}, "second");
  log.report("Hopper-v4", true, 0.5, 3, {8, 10}, "another stream");
  log.report("Hopper-v4", false, 0.9, 2, {7, 25}, "second");  // what a resumed run replays
  CHECK(log.total() == 4);
  CHECK(mj::count_logged_events(file) == 3);
  {
    std::ofstream old(file, std::ios::app);  // two identical lines of a log written before events had keys
    old << "Hopper-v4: episode step 3, simulation time 0.5: MuJoCo reset a diverged state\n";
    old << "Hopper-v4: episode step 3, simulation time 0.5: MuJoCo reset a diverged state\n";
  }
  CHECK(mj::count_logged_events(file) == 5);
  fs::remove(file);
}

TEST_CASE("mujoco env: bad actions are refused naming the step; nothing is simulated", "[mujoco]") {
  const mj::MujocoParameters p = mj::make_task(Task::hopper);
  mj::MujocoState state;
  Vector<double> observation(11), action = Vector<double>::Zero(3);
  rl::reset(p, state, 1, rl::OutVector<double>(observation));
  mj::step(p, state, action, observation);
  mj::step(p, state, action, observation);
  const double time = state.simulation.get()->time;
  action[1] = std::nan("");
  REQUIRE_INVALID(mj::step(p, state, action, observation), "step (Hopper-v4)", "action[1] is NaN at episode step 2");
  action[1] = INFINITY;
  REQUIRE_INVALID(mj::step(p, state, action, observation), "action[1] is Inf");
  CHECK(state.simulation.get()->time == time);
  Vector<double> short_action = Vector<double>::Zero(2), short_observation(10);
  REQUIRE_INVALID(mj::step(p, state, short_action, observation), "action must have 3 entries, got 2");
  REQUIRE_INVALID(mj::step(p, state, Vector<double>::Zero(3), short_observation), "observation must have 11 entries");
  mj::MujocoState fresh;
  REQUIRE_INVALID(mj::step(p, fresh, Vector<double>::Zero(3), observation), "call reset first");
  mj::MujocoParameters bad = p;
  bad.frame_skip = 0;
  REQUIRE_INVALID(bad.validate(), "MujocoParameters", "frame_skip must lie in [1, 10000]");
  bad.frame_skip = Index{1} << 40;  // a CLI probe's finding: one step ran for ever, deaf to SIGTERM
  REQUIRE_INVALID(bad.validate(), "frame_skip must lie in [1, 10000], got 1099511627776");
  bad = mj::make_task(Task::walker2d);  // healthy z in (0.8, 2)
  bad.healthy_z_low = 3;
  REQUIRE_INVALID(bad.validate(), "healthy_z_low must be < healthy_z_high");
  bad = p;
  bad.use_contact_forces = true;
  REQUIRE_INVALID(bad.validate(), "use_contact_forces applies to the ant task only");
}

TEST_CASE("mujoco env: a diverged state ends the episode and is logged, never silently reset", "[mujoco]") {
  namespace fs = std::filesystem;
  mj::MujocoParameters p = mj::make_task(Task::hopper);
  p.log = std::make_shared<mj::SimulationLog>();
  p.log->echo = false;
  p.log->file = fs::temp_directory_path() / "kspin-test-mujoco-warnings.log";
  fs::remove(p.log->file);
  mj::MujocoState state;
  Vector<double> observation(11), action = Vector<double>::Zero(3);
  rl::reset(p, state, 1, rl::OutVector<double>(observation));
  state.simulation.get()->qvel[3] = 1e12;  // MuJoCo's bad-state check (|qvel| > 1e10) resets inside mj_step
  const rl::StepResult r = mj::step(p, state, action, observation);
  CHECK(r.terminated);
  CHECK(r.reward == 0);
  CHECK(p.log->bad_state_resets == 1);
  CHECK(p.log->total() == 1);
  std::ifstream in(p.log->file);
  std::string line;
  std::getline(in, line);
  CHECK(line.find("Hopper-v4: episode step 0") != std::string::npos);
  CHECK(line.find("MuJoCo reset a diverged state") != std::string::npos);
  CHECK(line.find("QVEL") != std::string::npos);  // MuJoCo's own warning text
  CHECK_FALSE(fs::exists("MUJOCO_LOG.TXT"));        // kspin's handler keeps warnings off the working directory
  in.close();
  fs::remove(p.log->file);
}

TEST_CASE("mujoco env: a full contact buffer ends the episode and is logged", "[mujoco]") {
  // four feet on the floor, room for two contacts (MuJoCo 2.2's fixed nconmax)
  const mj::Model model = mj::load_model_xml(R"(<mujoco>
    <size nconmax="2"/>
    <worldbody>
      <geom type="plane" size="5 5 0.1"/>
      <body name="table" pos="0 0 0.12">
        <freejoint/>
        <geom type="box" size="0.3 0.3 0.02"/>
        <geom type="sphere" pos="0.3 0.3 -0.1" size="0.03"/>
        <geom type="sphere" pos="-0.3 0.3 -0.1" size="0.03"/>
        <geom type="sphere" pos="0.3 -0.3 -0.1" size="0.03"/>
        <geom type="sphere" pos="-0.3 -0.3 -0.1" size="0.03"/>
        <body name="lid" pos="0 0 0.05">
          <joint name="lid" type="slide" axis="1 0 0" limited="true" range="-0.1 0.1"/>
          <geom type="box" size="0.05 0.05 0.01" contype="0" conaffinity="0"/>
        </body>
      </body>
    </worldbody>
    <actuator><motor joint="lid" ctrllimited="true" ctrlrange="-1 1"/></actuator>
  </mujoco>)", "table.xml");
  mj::MujocoParameters p = mj::make_custom_task(model, "table", "custom:table");
  p.reset_noise_scale = 0;
  p.log = std::make_shared<mj::SimulationLog>();
  p.log->echo = false;
  mj::MujocoState state;
  Vector<double> observation(mj::spec(p).observation_size), action = Vector<double>::Zero(1);
  rl::reset(p, state, 1, rl::OutVector<double>(observation));
  rl::StepResult r;
  int steps = 0;
  for (; steps < 200 && !r.terminated; ++steps) r = mj::step(p, state, action, observation);
  CHECK(r.terminated);  // the feet reach the floor: 4 contacts for 2 places
  CHECK(p.log->buffer_overflows == 1);
  CHECK(p.log->bad_state_resets == 0);
}

TEST_CASE("mujoco env: an error inside mj_step becomes a MujocoError carrying MuJoCo's message", "[mujoco]") {
  const mj::Model hopper = mj::task_model(Task::hopper);
  mjModel* small = mj_copyModel(nullptr, hopper.get());
  small->nstack = 200;  // too little stack for a step
  mjData* d = mj_makeData(small);
  REQUIRE_THROWS_MATCHES(mj_step(small, d), mj::MujocoError,
                         Catch::Matchers::Predicate<mj::MujocoError>([](const mj::MujocoError& e) {
                           return std::string(e.what()).find("MuJoCo error: ") == 0;
                         }));
  mj_deleteData(d);
  mj_deleteModel(small);
}

TEST_CASE("mujoco env: models from memory and from files; malformed ones are bad input", "[mujoco]") {
  REQUIRE_INVALID(mj::load_model_xml("<mujoco><worldbody><body></mujoco>", "broken.xml"), "broken.xml",
                  "MuJoCo cannot load the model");
  REQUIRE_INVALID(mj::load_model_xml("", "empty.xml"), "empty.xml", "empty");
  REQUIRE_RUNTIME_ERROR(mj::load_model_file("/nonexistent/robot.xml"), "/nonexistent/robot.xml", "no such model file");
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "kspin-test-robot.xml";
  {
    std::ofstream out(file);
    out << mj::embedded_model_xml(Task::hopper);
  }
  const mj::Model model = mj::load_model_file(file.string());
  CHECK(model->nq == 6);
  std::filesystem::remove(file);
}

// A free-floating two-link robot (own MJCF, for the generic task).
const char* const robot_xml = R"(<mujoco>
  <option timestep="0.005"/>
  <worldbody>
    <geom type="plane" size="10 10 0.1"/>
    <body name="base" pos="0 0 0.3">
      <freejoint/>
      <geom type="box" size="0.2 0.1 0.05"/>
      <body name="arm" pos="0.2 0 0">
        <joint name="swing" type="hinge" axis="0 1 0" limited="true" range="-60 60"/>
        <geom type="capsule" fromto="0 0 0 0.2 0 -0.2" size="0.03"/>
      </body>
    </body>
  </worldbody>
  <actuator><motor joint="swing" gear="5" ctrllimited="true" ctrlrange="-1 1"/></actuator>
</mujoco>)";

TEST_CASE("mujoco env: the generic forward-locomotion task on a model of one's own", "[mujoco]") {
  const mj::Model model = mj::load_model_xml(robot_xml, "robot.xml");
  mj::MujocoParameters p = mj::make_custom_task(model, "base", "custom:robot");
  CHECK(p.root_xy_coordinates == 2);
  const rl::EnvironmentSpec s = mj::spec(p);
  CHECK(s.observation_size == (8 - 2) + 7);
  CHECK(s.action_size == 1);
  mj::MujocoState state;
  Vector<double> observation(13), action = Vector<double>::Constant(1, 0.8);
  rl::reset(p, state, 4, rl::OutVector<double>(observation));
  const mjData* d = state.simulation.get();
  CHECK(observation[0] == d->qpos[2]);
  const double before = d->xpos[3 * 1];
  const rl::StepResult r = mj::step(p, state, action, observation);
  const double velocity = (d->xpos[3] - before) / (0.005 * 5);
  CHECK(r.reward == Approx(velocity - 0.1 * 0.64).epsilon(1e-12).margin(1e-12));
  CHECK_FALSE(r.terminated);
  // an optional healthy height range terminates outside it
  p.healthy_z_low = 0.5;
  p.terminate_when_unhealthy = true;
  p.healthy_reward = 1;
  rl::reset(p, state, 4, rl::OutVector<double>(observation));
  CHECK(mj::step(p, state, action, observation).terminated);
  REQUIRE_INVALID(mj::make_custom_task(model, "wheel", "custom:robot"), "no body named 'wheel'", "bodies: base, arm");
  const mj::Model passive = mj::load_model_xml(
      "<mujoco><worldbody><body name=\"b\"><freejoint/><geom size=\"0.1\"/></body></worldbody></mujoco>", "passive.xml");
  REQUIRE_INVALID(mj::make_custom_task(passive, "b", "custom:passive"), "no actuators");
  // MuJoCo compiles these without a word (a CLI probe trained on timestep -1 and printed a return)
  const auto with = [](const std::string& from, const std::string& to) {
    std::string xml = robot_xml;
    xml.replace(xml.find(from), from.size(), to);
    return mj::load_model_xml(xml, "edited.xml");
  };
  REQUIRE_INVALID(mj::make_custom_task(with("timestep=\"0.005\"", "timestep=\"-1\""), "base", "custom:robot"),
                  "custom:robot", "the model's timestep must be finite and > 0, got -1");
  REQUIRE_INVALID(mj::make_custom_task(with("timestep=\"0.005\"", "timestep=\"nan\""), "base", "custom:robot"),
                  "timestep must be finite and > 0");
  REQUIRE_INVALID(mj::make_custom_task(with("ctrlrange=\"-1 1\"", "ctrlrange=\"nan 1\""), "base", "custom:robot"),
                  "actuator 0's ctrlrange must be finite with low < high");
  REQUIRE_INVALID(mj::make_custom_task(with("ctrlrange=\"-1 1\"", "ctrlrange=\"-1e308 1e308\""), "base", "custom:robot"),
                  "actuator 0's ctrlrange must be finite with low < high");
}

TEST_CASE("mujoco env: env_ config keys set the task's parameters", "[mujoco]") {
  mj::MujocoParameters p = mj::make_task(Task::hopper);
  std::istringstream text("env_ctrl_cost_weight = 0.5\nenv_clip_actions = true\nenv_frame_skip = 2\n");
  rl::apply_config(p, rl::parse_config(text, "test.cfg"), [](std::string_view key) { return !mj::is_environment_key(key); });
  CHECK(p.ctrl_cost_weight == 0.5);
  CHECK(p.clip_actions);
  CHECK(p.frame_skip == 2);
  std::istringstream bad("env_frame_skip = 0\n");
  REQUIRE_INVALID(rl::apply_config(p, rl::parse_config(bad, "bad.cfg")), "bad.cfg", "frame_skip must lie in [1, 10000]");
  // clipped actions: the control cost uses the clipped value
  mj::MujocoState state;
  Vector<double> observation(11), action = Vector<double>::Constant(3, 3.0);
  rl::reset(p, state, 1, rl::OutVector<double>(observation));
  mj::step(p, state, action, observation);
  CHECK(state.last_terms.control_cost == Approx(0.5 * 3.0).epsilon(1e-15));
}

}  // namespace environment_test
