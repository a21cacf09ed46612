// kspin/core/budget.hpp - the one budget of kspin's anytime searches (the TNCO path searches, the
// Max-Cut solver): a wall-clock limit, a deterministic trial limit, the threads and the seed.
//
// With a trial limit and a time limit that does not bind, the same seed gives the same result on
// every run; a binding time limit makes the amount of work, and so the result, depend on the
// machine. Each search says what it counts as a trial and whether the limit is in all or per
// thread, and what else may bound it (Max-Cut's move_limit).
#pragma once

#include "kspin/core/error.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <string_view>

namespace kspin {

struct Budget {
  double time_limit_s = 10;      // wall-clock seconds (> 0; infinity for none)
  std::int64_t trial_limit = 0;  // trials, 0 for none (see the search that takes the budget)
  int threads = 1;               // searches or trials run in parallel, in [1, 1024]
  std::uint64_t seed = 0;        // the seed of every random choice (streams per thread or trial)

  static constexpr double no_time_limit = std::numeric_limits<double>::infinity();

  // Throws std::invalid_argument naming the field; `where` names the struct that holds the budget.
  void validate(std::string_view where = "Budget") const {
    detail::require(!std::isnan(time_limit_s) && time_limit_s > 0, where, "time_limit_s must be > 0");
    detail::require(trial_limit >= 0, where, "trial_limit must be >= 0");
    detail::require(threads >= 1 && threads <= 1024, where, "threads must lie in [1, 1024]");
  }
};

}  // namespace kspin
