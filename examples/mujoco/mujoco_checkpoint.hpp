// examples/mujoco/mujoco_checkpoint.hpp - a MuJoCo environment's state in a kspin::rl checkpoint
// (the save_environment_state / load_environment_state pair of kspin/rl/algo/state_io.hpp).
#pragma once

#include "mujoco_state.hpp"
#include "mujoco_tasks.hpp"

#include <kspin/rl/algo/checkpoint.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <string>

namespace kspin_mujoco {

// The checkpoint's check that it was made with the same model: nq * 10^6 + nv * 10^3 + nbody.
// Computed in 64 bits; for every model with fewer than 1000 velocities and bodies (all six tasks,
// and any model whose value fitted in an int before) it is the number earlier checkpoints hold,
// so they still load.
constexpr std::int64_t model_fingerprint(std::int64_t nq, std::int64_t nv, std::int64_t nbody) {
  return nq * 1000000 + nv * 1000 + nbody;
}
inline std::int64_t model_fingerprint(const mjModel* m) { return model_fingerprint(m->nq, m->nv, m->nbody); }

// The records of one copy: the integration state (qpos, qvel, act, ctrl, qacc_warmstart, time),
// the positions the next step's forward velocity starts from (xpos, xipos as the last mj_step
// left them), the clock, the random stream and the reward terms; enough to continue bit for bit.
// Then the stream position (which simulation events a resumed run replays).
inline void save_environment_state(kspin::rl::CheckpointWriter& out, const std::string& name, const MujocoParameters& p,
                                   const MujocoState& s) {
  const mjModel* m = p.model.get();
  out.write(name + ".model", model_fingerprint(m));
  out.write(name + ".allocated", s.simulation.get() != nullptr);
  if (const mjData* d = s.simulation.get()) {
    using Map = Eigen::Map<const Eigen::VectorXd>;
    out.write(name + ".qpos", Map(d->qpos, m->nq));
    out.write(name + ".qvel", Map(d->qvel, m->nv));
    out.write(name + ".act", Map(d->act, m->na));
    out.write(name + ".ctrl", Map(d->ctrl, m->nu));
    out.write(name + ".time", d->time);
    out.write(name + ".qacc_warmstart", Map(d->qacc_warmstart, m->nv));
    out.write(name + ".xpos", Map(d->xpos, 3 * m->nbody));
    out.write(name + ".xipos", Map(d->xipos, 3 * m->nbody));
  }
  out.write_bytes(name + ".clock", s.clock);
  out.write_bytes(name + ".rng", s.rng);
  out.write_bytes(name + ".terms", s.last_terms);
  out.write_bytes(name + ".stream", s.stream);
}

inline void load_environment_state(kspin::rl::CheckpointReader& in, const std::string& name, const MujocoParameters& p,
                                   MujocoState& s) {
  const mjModel* m = p.model.get();
  std::int64_t fingerprint = 0;
  in.read(name + ".model", fingerprint);
  kspin::detail::require(fingerprint == model_fingerprint(m), name, "the checkpoint was made with another model than ",
                         p.name);
  bool allocated = false;
  in.read(name + ".allocated", allocated);
  if (allocated) {
    if (!s.simulation.belongs_to(p.model)) s.simulation = SimulationData(p.model);
    mjData* d = s.simulation.get();
    mj_resetData(m, d);
    const auto read = [&](const char* field, mjtNum* values, Index count) {
      Eigen::Map<Eigen::VectorXd> block(values, count);
      in.read_into(name + field, block);
    };
    read(".qpos", d->qpos, m->nq);
    read(".qvel", d->qvel, m->nv);
    read(".act", d->act, m->na);
    read(".ctrl", d->ctrl, m->nu);
    in.read(name + ".time", d->time);
    mj_forward(m, d);  // derived quantities of the restored state; then what the last step left
    read(".qacc_warmstart", d->qacc_warmstart, m->nv);
    read(".xpos", d->xpos, 3 * m->nbody);
    read(".xipos", d->xipos, 3 * m->nbody);
  }
  in.read_bytes(name + ".clock", s.clock);
  in.read_bytes(name + ".rng", s.rng);
  in.read_bytes(name + ".terms", s.last_terms);
  s.stream = {};  // a checkpoint written before streams were recorded has none
  if (in.next_record_is(name + ".stream")) in.read_bytes(name + ".stream", s.stream);
}

}  // namespace kspin_mujoco
