// examples/mujoco/mujoco_env.hpp - MuJoCo (Debian's 2.2.2 C API) as a kspin::rl environment: the
// six Gymnasium v4 locomotion tasks and a generic forward-locomotion task on any MJCF model.
//
// This is the adapter example: kspin's headers never include MuJoCo; this one includes both.
// Its parts, one concern each:
//   mujoco_errors.hpp      MuJoCo's errors as exceptions, its warnings kept; the SimulationLog
//   mujoco_models.hpp      compiling MJCF text or files into a shared mjModel
//   mujoco_tasks.hpp       the task table, MujocoParameters, make_task, make_custom_task
//   mujoco_state.hpp       MujocoState: one mjData, the episode clock, the random stream
//   mujoco_checkpoint.hpp  the state in a kspin::rl checkpoint
//   mujoco_env.hpp (this)  spec / reset / step: kspin::rl's Environment concept
//                          (kspin/rl/env/environment.hpp), so PPO, DDPG, the H-term, the runner,
//                          checkpoints and statistics work unchanged.
//
// Gymnasium v4 semantics (mujoco_env.py and <task>_v4.py; the facts are listed in
// docs/mujoco-tasks.md): ctrl = action (not clipped unless clip_actions; MuJoCo clamps
// ctrl to ctrlrange itself, the control cost uses the action as given); mj_step frame_skip times,
// then mj_rnePostConstraint once (cfrc_ext); reward, termination and observation from the
// resulting mjData. Forward velocity = (position after - position before) / dt with the position
// of each task's documented source (Swimmer, Hopper, Walker2d, HalfCheetah: qpos[0]; Ant: xpos of
// the torso; Humanoid: the mass-weighted mean of xipos), read as the last mj_step left it (for
// RK4 models that is the state of the 4th stage, not the final qpos), which is what v4 does.
// Reset: mj_resetData, qpos = qpos0 + U(-s, s), qvel = U(-s, s) or s N(0, 1), mj_forward.
// Truncation at 1000 steps (max_episode_steps). Noise comes from kspin's seeded stream: the same
// distributions as Gymnasium's NumPy draws, not the same numbers.
//
// A diverged state is reset silently inside mj_step by MuJoCo. A step during which MuJoCo reset a
// bad state (NaN or huge qpos, qvel, qacc) or ran out of contact or constraint buffer (the warning
// counters of mjData) ends the episode (terminated, reward 0, the state left as MuJoCo left it)
// and is reported to the parameters' SimulationLog, which the program writes to the run's log: it
// never passes unnoticed.
#pragma once

#include "mujoco_checkpoint.hpp"
#include "mujoco_errors.hpp"
#include "mujoco_models.hpp"
#include "mujoco_state.hpp"
#include "mujoco_tasks.hpp"

#include <kspin/rl/env/environment.hpp>
#include <kspin/rl/random.hpp>

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <string>

namespace kspin_mujoco {

namespace rl = kspin::rl;
using kspin::Vector;

inline rl::EnvironmentSpec spec(const MujocoParameters& p) {
  p.validate();
  const mjModel* m = p.model.get();
  Vector<double> low(m->nu), high(m->nu);
  for (int a = 0; a < m->nu; ++a) {
    low[a] = m->actuator_ctrlrange[2 * a];
    high[a] = m->actuator_ctrlrange[2 * a + 1];
  }
  return rl::box_action_spec(p.name, observation_size(p), low, high, p.max_episode_steps);
}

// The observation of the current mjData: qpos without the root's x/y, qvel (clipped to +-10 where
// the task says so), then what the task adds (Ant: contact forces, Humanoid: body dynamics).
inline void observe(const MujocoParameters& p, const mjData* d, rl::OutVector<double> observation) {
  const mjModel* m = p.model.get();
  Index at = 0;
  for (int i = p.root_xy_coordinates; i < m->nq; ++i) observation[at++] = d->qpos[i];
  for (int i = 0; i < m->nv; ++i)
    observation[at++] = p.clip_observed_velocity ? std::clamp(d->qvel[i], -10.0, 10.0) : d->qvel[i];
  definition(p.task).observe_extras(p, d, observation.data() + at);
}

namespace detail {
inline bool warning_rose(const mjData* d, const int (&before)[mjNWARNING], std::initializer_list<int> kinds) {
  for (int kind : kinds)
    if (d->warning[kind].number != before[kind]) return true;  // an in-step reset zeroes, then counts
  return false;
}
}  // namespace detail

// Continues the episode stream: a new episode from the noisy initial state.
inline void reset(const MujocoParameters& p, MujocoState& s, rl::OutVector<double> observation) {
  p.validate();
  const mjModel* m = p.model.get();
  if (observation.size() != observation_size(p))
    kspin::detail::fail("reset (" + p.name + ")", "observation must have ", observation_size(p), " entries, got ",
                        observation.size());
  if (!s.simulation.belongs_to(p.model)) s.simulation = SimulationData(p.model);
  mjData* d = s.simulation.get();
  mj_resetData(m, d);
  const double noise = p.reset_noise_scale;
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = m->qpos0[i] + rl::uniform(s.rng, -noise, noise);
  for (int i = 0; i < m->nv; ++i)
    d->qvel[i] = p.velocity_noise == VelocityNoise::uniform ? rl::uniform(s.rng, -noise, noise)
                                                            : noise * rl::standard_normal(s.rng);
  mj_forward(m, d);
  s.last_terms = {};
  rl::start_episode(s.clock);
  observe(p, d, observation);
}

// Seeds the environment's random stream, then starts an episode: the seeded reset of kspin::rl's
// Environment concept, which also restarts the stream position that SimulationLog keys events by.
inline void reset(const MujocoParameters& p, MujocoState& s, std::uint64_t seed, rl::OutVector<double> observation) {
  s.rng.reseed(seed);
  s.stream = {seed, 0};
  reset(p, s, observation);
}

// One environment step (Gymnasium v4). An action of the wrong size or with NaN/Inf raises
// std::invalid_argument naming the episode step and the entry (no silent reset).
inline rl::StepResult step(const MujocoParameters& p, MujocoState& s, const rl::InVector<double>& action,
                           rl::OutVector<double> observation) {
  const mjModel* m = p.model.get();
  // the checks build their message only when they fail (no allocation in a normal step)
  const auto where = [&] { return "step (" + p.name + ")"; };
  if (!s.clock.active) kspin::detail::fail(where(), "the episode has ended or was never started; call reset first");
  if (action.size() != m->nu) kspin::detail::fail(where(), "action must have ", m->nu, " entries, got ", action.size());
  for (Index i = 0; i < action.size(); ++i)
    if (!std::isfinite(action[i]))
      kspin::detail::fail(where(), "action[", i, "] is ", std::isnan(action[i]) ? "NaN" : "Inf", " at episode step ",
                          s.clock.elapsed_steps, " (nothing was simulated)");
  if (observation.size() != observation_size(p))
    kspin::detail::fail(where(), "observation must have ", observation_size(p), " entries, got ", observation.size());
  mjData* d = s.simulation.get();
  const TaskDefinition& task = definition(p.task);
  ++s.stream.stream_step;
  double control = 0;
  for (int a = 0; a < m->nu; ++a) {
    const double value = p.clip_actions ? std::clamp(action[a], m->actuator_ctrlrange[2 * a], m->actuator_ctrlrange[2 * a + 1])
                                        : action[a];
    d->ctrl[a] = value;
    control += value * value;
  }
  const double before = task.forward_position(p, d);
  int warnings_before[mjNWARNING];
  for (int k = 0; k < mjNWARNING; ++k) warnings_before[k] = d->warning[k].number;
  bool bad_state = false, overflow = false;
  for (Index k = 0; k < p.frame_skip && !bad_state && !overflow; ++k) {
    mj_step(m, d);
    bad_state = detail::warning_rose(d, warnings_before, {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC});
    overflow = detail::warning_rose(d, warnings_before, {mjWARN_CONTACTFULL, mjWARN_CNSTRFULL});
  }
  rl::StepResult result;
  if (bad_state || overflow) {
    p.log->report(p.name, bad_state, d->time, s.clock.elapsed_steps, s.stream, last_mujoco_warning());
    s.last_terms = {};
    result.terminated = true;
    observe(p, d, observation);
    rl::end_step(s.clock, p.max_episode_steps, result);
    return result;
  }
  mj_rnePostConstraint(m, d);
  const double after = task.forward_position(p, d);
  RewardTerms& terms = s.last_terms;
  terms.forward_velocity = (after - before) / p.dt();
  terms.forward_reward = p.forward_reward_weight * terms.forward_velocity;
  const bool is_healthy = task.healthy(p, d, task.height(p, d));
  // v4: the healthy reward is paid on every step when unhealthy states terminate (is_healthy or
  // terminate_when_unhealthy), the terminating one included
  terms.healthy_reward = (is_healthy || p.terminate_when_unhealthy) ? p.healthy_reward : 0.0;
  terms.control_cost = p.ctrl_cost_weight * control;
  terms.contact_cost = 0;
  if (task.has_contact_forces && p.use_contact_forces) {
    double sum = 0;
    for (int i = 0; i < 6 * m->nbody; ++i) {
      const double f = std::clamp(d->cfrc_ext[i], -1.0, 1.0);
      sum += f * f;
    }
    terms.contact_cost = p.contact_cost_weight * sum;
  }
  result.reward = terms.forward_reward + terms.healthy_reward - terms.control_cost - terms.contact_cost;
  result.terminated = p.terminate_when_unhealthy && !is_healthy;
  observe(p, d, observation);
  rl::end_step(s.clock, p.max_episode_steps, result);
  return result;
}

}  // namespace kspin_mujoco
