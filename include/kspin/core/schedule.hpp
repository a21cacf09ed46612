// kspin/core/schedule.hpp - the annealing schedule of the relaxations with an entropy term
// (Max-Cut replicas, App. D; the K-spin contraction orders and the partition search, App. E): a
// temperature shared with an EntropyAnnealingTerm, lowered geometrically by the optimizer's
// on_step from `initial` to `final` over `steps` iterations,
//     T(i) = initial (final / initial)^min(1, (i + 1) / steps),
// so T reaches `final` after the last step. An initial temperature <= 0 leaves it unchanged (no
// annealing).
#pragma once

#include "kspin/core/types.hpp"

#include <algorithm>
#include <cmath>

namespace kspin {

struct GeometricSchedule {
  double initial = 1;
  double final = 0.01;
  Index steps = 1;

  // The temperature after iteration `iteration` (0-based).
  double at(Index iteration) const {
    const double progress = std::min(1.0, static_cast<double>(iteration + 1) / static_cast<double>(steps));
    return initial * std::pow(final / initial, progress);
  }
};

// An optimizer callback (kspin/core/callbacks.hpp) that writes the schedule's temperature into
// *temperature after every step.
struct TemperatureSchedule {
  double* temperature;
  GeometricSchedule schedule;

  template <class Step> void on_step(const Step& step) {
    if (schedule.initial > 0) *temperature = schedule.at(step.iteration);
  }
};

}  // namespace kspin
