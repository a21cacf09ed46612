// kspin/core/status.hpp - why a run ended: the one status type of every kspin result that can stop
// before its work is done (optimizers, the Max-Cut solver, WMMSE, SLSQP, the MIMO solvers, the RL
// runner). A result carries `Status status`; each result's comment says which values it uses.
#pragma once

#include <string_view>

namespace kspin {

enum class Status {
  converged,            // a convergence test passed (a gradient norm, a change below a tolerance)
  iteration_limit,      // an iteration, step, move or trial budget ran out
  stopped_by_callback,  // a callback's hook returned true (or asked to stop)
  non_finite,           // a value or gradient became NaN/Inf (the result is that point)
  time_limit,           // a wall-clock limit passed
  completed,            // a fixed amount of work ran to its end (no convergence test applies)
  failed,               // the underlying solver reported an error (the result says which)
  interrupted,          // an interrupt (Ctrl-C: kspin/core/interrupt.hpp) ended it; the result is the best so far
};

inline std::string_view to_string(Status status) {
  switch (status) {
    case Status::converged: return "converged";
    case Status::iteration_limit: return "iteration_limit";
    case Status::stopped_by_callback: return "stopped_by_callback";
    case Status::non_finite: return "non_finite";
    case Status::time_limit: return "time_limit";
    case Status::completed: return "completed";
    case Status::failed: return "failed";
    case Status::interrupted: return "interrupted";
  }
  return "unknown";
}

}  // namespace kspin
