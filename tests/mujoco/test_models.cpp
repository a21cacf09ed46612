// The six task models (examples/mujoco/models/*.xml, embedded in the binary) compile in MuJoCo to the
// sizes, body masses, timesteps, integrators and actuators that docs/mujoco-tasks.md
// ("The models") documents. Body order is observation order and actuator order
// is action order, so bodies are checked by index and by name, actuators by index.
// uses examples/mujoco/mujoco_env.hpp
#include "mujoco_env.hpp"

#include <catch2/catch.hpp>

#include <mujoco/mujoco.h>

#include <numbers>
#include <string>
#include <utility>
#include <vector>

// A named namespace, so that a unity build with the other mujoco tests sees no clashes.
namespace models_test {

using kspin_mujoco::Task;

struct BodySpec {
  const char* name;  // nullptr: unnamed in the document (Ant's ankle bodies)
  double mass;       // kg, as printed in the document
};

struct ModelSpec {
  Task task;
  const char* file;
  int nq, nv, nu;
  std::vector<BodySpec> bodies;  // bodies 1.. in file order (body 0 is the world)
  double total_mass;
  double timestep;
  int integrator;  // mjINT_EULER or mjINT_RK4
  double ctrl_low, ctrl_high;
  std::vector<double> gears;                    // action order
  std::vector<std::pair<int, double>> qpos0;    // the non-zero entries of qpos0
};

// A strict comparison: the document prints masses to 6 decimals.
Approx exactly(double value, double margin = 1e-6) { return Approx(value).epsilon(0).margin(margin); }

void check_model(const ModelSpec& spec) {
  INFO("model " << spec.file);
  const auto model = kspin_mujoco::load_model_xml(kspin_mujoco::embedded_model_xml(spec.task), spec.file);
  REQUIRE(model != nullptr);
  const mjModel* m = model.get();

  CHECK(m->nq == spec.nq);
  CHECK(m->nv == spec.nv);
  CHECK(m->nu == spec.nu);
  REQUIRE(m->nbody == static_cast<int>(spec.bodies.size()) + 1);

  CHECK(m->body_mass[0] == 0.0);
  for (int i = 1; i < m->nbody; ++i) {
    const BodySpec& body = spec.bodies[static_cast<std::size_t>(i - 1)];
    INFO("body " << i << " (" << (body.name ? body.name : "unnamed") << ")");
    if (body.name) CHECK(mj_name2id(m, mjOBJ_BODY, body.name) == i);
    CHECK(m->body_mass[i] == exactly(body.mass));
  }
  CHECK(mj_getTotalmass(const_cast<mjModel*>(m)) == exactly(spec.total_mass));

  CHECK(m->opt.timestep == exactly(spec.timestep, 1e-15));
  CHECK(m->opt.integrator == spec.integrator);

  REQUIRE(static_cast<int>(spec.gears.size()) == m->nu);
  for (int a = 0; a < m->nu; ++a) {
    INFO("actuator " << a << " (" << mj_id2name(m, mjOBJ_ACTUATOR, a) << ")");
    CHECK(m->actuator_ctrllimited[a] == 1);
    CHECK(m->actuator_ctrlrange[2 * a] == exactly(spec.ctrl_low, 1e-15));
    CHECK(m->actuator_ctrlrange[2 * a + 1] == exactly(spec.ctrl_high, 1e-15));
    CHECK(m->actuator_gear[6 * a] == spec.gears[static_cast<std::size_t>(a)]);
  }

  std::vector<double> qpos0(static_cast<std::size_t>(m->nq), 0.0);
  for (const auto& [index, value] : spec.qpos0) qpos0[static_cast<std::size_t>(index)] = value;
  for (int i = 0; i < m->nq; ++i) {
    INFO("qpos0[" << i << "]");
    CHECK(m->qpos0[i] == exactly(qpos0[static_cast<std::size_t>(i)], 1e-15));
  }
}

}  // namespace models_test

using kspin_mujoco::Task;
using models_test::check_model;
using models_test::exactly;

TEST_CASE("mujoco models: swimmer compiles to the documented sizes and masses", "[mujoco]") {
  // The document prints 35.6047 kg per body and 106.8142 kg in all (4 decimals); each body is one
  // capsule of radius 0.1 and length 1 at density 1000, whose mass is checked to 1e-6 from that.
  const double capsule = 1000.0 * std::numbers::pi * (0.1 * 0.1 * 1.0 + 4.0 / 3.0 * 0.1 * 0.1 * 0.1);
  CHECK(capsule == exactly(35.6047, 5e-5));
  CHECK(3 * capsule == exactly(106.8142, 5e-5));
  check_model({Task::swimmer, "swimmer.xml", 5, 5, 2,
               {{"torso", capsule}, {"mid", capsule}, {"back", capsule}}, 3 * capsule,
               0.01, mjINT_RK4, -1, 1, {150, 150}, {}});
}

TEST_CASE("mujoco models: hopper compiles to the documented sizes and masses", "[mujoco]") {
  check_model({Task::hopper, "hopper.xml", 6, 6, 3,
               {{"torso", 3.665191}, {"thigh", 4.057891}, {"leg", 2.781357}, {"foot", 5.315575}},
               15.820013, 0.002, mjINT_RK4, -1, 1, {200, 200, 200}, {{1, 1.25}}});
}

TEST_CASE("mujoco models: walker2d compiles to the documented sizes and masses", "[mujoco]") {
  check_model({Task::walker2d, "walker2d.xml", 9, 9, 6,
               {{"torso", 3.665191}, {"thigh", 4.057891}, {"leg", 2.781357}, {"foot", 3.166725},
                {"thigh_left", 4.057891}, {"leg_left", 2.781357}, {"foot_left", 3.166725}},
               23.677137, 0.002, mjINT_RK4, -1, 1, {100, 100, 100, 100, 100, 100}, {{1, 1.25}}});
}

TEST_CASE("mujoco models: half_cheetah compiles to the documented sizes and masses", "[mujoco]") {
  check_model({Task::half_cheetah, "half_cheetah.xml", 9, 9, 6,
               {{"torso", 6.250209}, {"bthigh", 1.543515}, {"bshin", 1.587448}, {"bfoot", 1.095397},
                {"fthigh", 1.438075}, {"fshin", 1.200837}, {"ffoot", 0.884519}},
               14.0, 0.01, mjINT_EULER, -1, 1, {120, 90, 60, 120, 60, 30}, {}});
}

TEST_CASE("mujoco models: ant compiles to the documented sizes and masses", "[mujoco]") {
  const double base = 0.039158, ankle = 0.067592;
  check_model({Task::ant, "ant.xml", 15, 14, 8,
               {{"torso", 0.327249},
                {"front_left_leg", base}, {"aux_1", base}, {nullptr, ankle},
                {"front_right_leg", base}, {"aux_2", base}, {nullptr, ankle},
                {"back_leg", base}, {"aux_3", base}, {nullptr, ankle},
                {"right_back_leg", base}, {"aux_4", base}, {nullptr, ankle}},
               0.910880, 0.01, mjINT_RK4, -1, 1, {150, 150, 150, 150, 150, 150, 150, 150},
               {{2, 0.75}, {3, 1.0}}});
}

TEST_CASE("mujoco models: humanoid compiles to the documented sizes and masses", "[mujoco]") {
  check_model({Task::humanoid, "humanoid.xml", 24, 23, 17,
               {{"torso", 8.907462}, {"lwaist", 2.261947}, {"pelvis", 6.616194},
                {"right_thigh", 4.751751}, {"right_shin", 2.755696}, {"right_foot", 1.767146},
                {"left_thigh", 4.751751}, {"left_shin", 2.755696}, {"left_foot", 1.767146},
                {"right_upper_arm", 1.661080}, {"right_lower_arm", 1.229540},
                {"left_upper_arm", 1.661080}, {"left_lower_arm", 1.229540}},
               42.116030, 0.003, mjINT_RK4, -0.4, 0.4,
               {100, 100, 100, 100, 100, 300, 200, 100, 100, 300, 200, 25, 25, 25, 25, 25, 25},
               {{2, 1.4}, {3, 1.0}}});
}
