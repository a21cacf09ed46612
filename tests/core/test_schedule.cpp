// Tests for kspin/core/schedule.hpp, budget.hpp and clock.hpp.
#include "support/helpers.hpp"

#include <kspin/core/budget.hpp>
#include <kspin/core/clock.hpp>
#include <kspin/core/optimize.hpp>
#include <kspin/core/schedule.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace kspin;

TEST_CASE("schedule: geometric from initial to final over the steps, then constant", "[core][schedule]") {
  const GeometricSchedule s{8.0, 0.5, 4};
  CHECK(s.at(0) == Approx(8.0 * std::pow(0.0625, 0.25)));
  CHECK(s.at(1) == Approx(2.0));
  CHECK(s.at(3) == Approx(0.5));
  CHECK(s.at(10) == Approx(0.5));
  const Vector<double> x = Vector<double>::Zero(1);
  double temperature = 3;
  TemperatureSchedule callback{&temperature, s};
  callback.on_step(StepInfo<Vector<double>>{1, 0.0, 0.0, x, x});
  CHECK(temperature == Approx(2.0));
  double untouched = 3;
  TemperatureSchedule off{&untouched, GeometricSchedule{0.0, 0.0, 4}};
  off.on_step(StepInfo<Vector<double>>{1, 0.0, 0.0, x, x});
  CHECK(untouched == 3);
}

TEST_CASE("budget: validate names the field", "[core][budget]") {
  Budget b;
  b.validate();
  b.time_limit_s = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_INVALID(b.validate("SearchParameters"), "kspin: SearchParameters: time_limit_s must be > 0");
  b = Budget{};
  b.trial_limit = -1;
  REQUIRE_INVALID(b.validate(), "trial_limit must be >= 0");
  b = Budget{};
  b.threads = 0;
  REQUIRE_INVALID(b.validate(), "threads must lie in [1, 1024]");
  b = Budget{};
  b.time_limit_s = Budget::no_time_limit;
  b.validate();
}

TEST_CASE("clock: a stopwatch counts up from its start", "[core][clock]") {
  Stopwatch watch;
  const double first = watch.elapsed_s();
  CHECK(first >= 0);
  CHECK(watch.elapsed_s() >= first);
  watch.restart();
  CHECK(watch.elapsed_s() < 1);
}
