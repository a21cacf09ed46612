// examples/mujoco/mujoco_state.hpp - what changes while a MuJoCo environment runs: one mjData
// (copied with mj_copyData, so copying a state forks the simulation exactly), the episode clock,
// the random stream, the position in that stream and the last step's reward terms.
#pragma once

#include "mujoco_errors.hpp"
#include "mujoco_models.hpp"

#include <kspin/rl/env/environment.hpp>
#include <kspin/rl/random.hpp>

#include <mujoco/mujoco.h>

#include <utility>

namespace kspin_mujoco {

// Owns one mjData of a model; copying copies the whole simulation state (mj_copyData).
class SimulationData {
 public:
  SimulationData() = default;
  explicit SimulationData(Model model) : model_(std::move(model)), data_(mj_makeData(model_.get())) {
    if (data_ == nullptr) throw MujocoError("MuJoCo error: mj_makeData could not allocate the simulation data");
  }
  SimulationData(const SimulationData& other) : model_(other.model_) {
    if (other.data_ != nullptr) data_ = mj_copyData(nullptr, model_.get(), other.data_);
  }
  SimulationData(SimulationData&& other) noexcept : model_(std::move(other.model_)), data_(other.data_) {
    other.data_ = nullptr;
  }
  SimulationData& operator=(const SimulationData& other) {
    if (this == &other) return *this;
    if (other.data_ == nullptr) {
      release();
    } else if (data_ != nullptr && model_ == other.model_) {
      mj_copyData(data_, model_.get(), other.data_);
    } else {
      SimulationData copy(other);
      *this = std::move(copy);
    }
    return *this;
  }
  SimulationData& operator=(SimulationData&& other) noexcept {
    if (this != &other) {
      release();
      model_ = std::move(other.model_);
      data_ = other.data_;
      other.data_ = nullptr;
    }
    return *this;
  }
  ~SimulationData() { release(); }

  mjData* get() const { return data_; }
  const mjModel* model() const { return model_.get(); }
  bool belongs_to(const Model& model) const { return data_ != nullptr && model_ == model; }

 private:
  void release() {
    if (data_ != nullptr) mj_deleteData(data_);
    data_ = nullptr;
  }
  Model model_;
  mjData* data_ = nullptr;
};

// The terms of the last step's reward (what `evaluate --trajectory` writes).
struct RewardTerms {
  double forward_velocity = 0;
  double forward_reward = 0;
  double healthy_reward = 0;
  double control_cost = 0;
  double contact_cost = 0;
};

struct MujocoState {
  SimulationData simulation;
  kspin::rl::EpisodeClock clock;
  kspin::rl::Rng rng;
  RewardTerms last_terms;
  StreamPosition stream;  // the seed of the last seeded reset and the steps taken since
};

}  // namespace kspin_mujoco
