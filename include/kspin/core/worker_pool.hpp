// kspin/core/worker_pool.hpp - the one pool of kspin's parallel work: numbered tasks (a TNCO
// trial, a Max-Cut search, an RL seed) run on a few threads under a time limit, with a stop that
// every task can see and the first error rethrown.
//
// run_pool(options, clock, task) calls task(index, token) for index = 0, 1, 2, ... on
// options.threads threads (the calling thread is one of them), each index once, in increasing
// order of start. No task starts once
//   - options.task_limit tasks have started (0: no such limit),
//   - the time limit has passed on `clock` (task 0 always starts, so a run has a result),
//   - a stop was requested: token.request_stop(), a task returning true, a task throwing, or an
//     interrupt (kspin/core/interrupt.hpp: Ctrl-C once a program installed the handler).
// A running task is never interrupted; it polls token.stop_requested() (a stop) or
// token.deadline_passed() (a stop or the time limit) to end early. When tasks throw, every thread
// ends after its current task, and the exception of the lowest index is rethrown, so an error
// never waits for the others' time limit and the one reported does not depend on timing.
#pragma once

#include "kspin/core/clock.hpp"
#include "kspin/core/interrupt.hpp"

#include <atomic>
#include <concepts>
#include <cstdint>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace kspin {

struct PoolOptions {
  int threads = 1;                                                 // >= 1
  std::int64_t task_limit = 0;                                     // tasks in all; 0 for none
  double time_limit_s = std::numeric_limits<double>::infinity();  // on the pool's clock
};

namespace detail {
struct PoolState {
  const Stopwatch* clock = nullptr;
  double time_limit_s = std::numeric_limits<double>::infinity();
  std::atomic<bool> stop{false};
  std::atomic<bool> stop_by_request{false};
};
}  // namespace detail

// What a task polls to end early; cheap to copy, valid while its run_pool call lasts.
class StopToken {
 public:
  explicit StopToken(detail::PoolState& state) : state_(&state) {}

  // A stop was requested (a task asked for it, a task threw, or an interrupt came).
  bool stop_requested() const { return state_->stop.load(std::memory_order_relaxed) || interrupt_requested(); }
  // A stop was requested or the time limit has passed.
  bool deadline_passed() const { return stop_requested() || elapsed_s() >= state_->time_limit_s; }
  // Seconds on the pool's clock.
  double elapsed_s() const { return state_->clock->elapsed_s(); }
  // Asks every task to stop and starts no new one (PoolReport::stop_requested).
  void request_stop() const {
    state_->stop_by_request.store(true);
    state_->stop.store(true);
  }

 private:
  detail::PoolState* state_;
};

struct PoolReport {
  std::int64_t tasks_started = 0;
  std::int64_t tasks_finished = 0;   // returned normally
  bool stop_requested = false;       // by request_stop or a task returning true
  bool time_limit_reached = false;   // a task was not started because the time limit had passed
  bool interrupted = false;          // an interrupt came before the run ended
};

// Runs the tasks as described at the top of this file. `task` is callable as
// task(std::int64_t index, const StopToken& token) and returns void or bool (true: stop).
template <class Task>
  requires std::invocable<Task&, std::int64_t, const StopToken&>
PoolReport run_pool(const PoolOptions& options, const Stopwatch& clock, Task&& task) {
  detail::PoolState state;
  state.clock = &clock;
  state.time_limit_s = options.time_limit_s;
  const StopToken token(state);
  std::atomic<std::int64_t> next{0}, started{0}, finished{0};
  std::atomic<bool> time_up{false};
  std::mutex error_mutex;
  std::exception_ptr error;
  std::int64_t error_index = std::numeric_limits<std::int64_t>::max();
  const auto worker = [&] {
    for (;;) {
      const std::int64_t index = next.fetch_add(1);
      if (index > 0 && token.stop_requested()) break;  // task 0 starts even after an early interrupt
      if (options.task_limit > 0 && index >= options.task_limit) break;
      if (index > 0 && clock.elapsed_s() >= options.time_limit_s) {
        time_up = true;
        break;
      }
      started.fetch_add(1);
      try {
        if constexpr (std::convertible_to<std::invoke_result_t<Task&, std::int64_t, const StopToken&>, bool>) {
          if (task(index, token)) token.request_stop();
        } else {
          task(index, token);
        }
        finished.fetch_add(1);
      } catch (...) {
        {
          std::lock_guard lock(error_mutex);
          if (index < error_index) {
            error_index = index;
            error = std::current_exception();
          }
        }
        state.stop.store(true);
      }
    }
  };
  const int threads = options.threads < 1 ? 1 : options.threads;
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(threads - 1));
  try {
    for (int w = 1; w < threads; ++w) pool.emplace_back(worker);
  } catch (...) {  // a thread could not start: stop the others before the error leaves
    state.stop.store(true);
    for (std::thread& thread : pool) thread.join();
    throw;
  }
  worker();
  for (std::thread& thread : pool) thread.join();
  if (error) std::rethrow_exception(error);
  PoolReport report;
  report.tasks_started = started.load();
  report.tasks_finished = finished.load();
  report.stop_requested = state.stop_by_request.load();
  report.time_limit_reached = time_up.load();
  report.interrupted = interrupt_requested();
  return report;
}

}  // namespace kspin
