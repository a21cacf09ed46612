// kspin/core/clock.hpp - the one wall clock of kspin: every time limit, time-to-best and
// "seconds" field of a result is measured by a Stopwatch (std::chrono::steady_clock, so a change of
// the system time does not move it).
#pragma once

#include <chrono>

namespace kspin {

class Stopwatch {
 public:
  using Clock = std::chrono::steady_clock;

  Stopwatch() : start_(Clock::now()) {}
  explicit Stopwatch(Clock::time_point start) : start_(start) {}

  // Seconds since construction (or the last restart).
  double elapsed_s() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  Clock::time_point start() const { return start_; }
  void restart() { start_ = Clock::now(); }

 private:
  Clock::time_point start_;
};

}  // namespace kspin
