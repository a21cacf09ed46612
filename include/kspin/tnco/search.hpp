// kspin/tnco/search.hpp - what every anytime path optimizer shares: the objective, the budget
// (time limit, trial limit, threads, seed), the result, and a driver that runs independent
// seeded trials on several threads and keeps the best path.
//
// Trial t always draws from the seed stream mix_seed(seed, t), and of equal costs the lowest
// trial wins, so with a trial limit (and a time limit that does not bind) the result is the same
// for every thread count. A time limit makes the number of trials, and so the result, depend on
// the machine.
#pragma once

#include "kspin/core/callbacks.hpp"
#include "kspin/core/random.hpp"
#include "kspin/core/status.hpp"
#include "kspin/tnco/common.hpp"
#include "kspin/tnco/cost.hpp"
#include "kspin/tnco/network.hpp"
#include "kspin/tnco/path.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <mutex>
#include <string_view>
#include <thread>
#include <vector>

namespace kspin::tnco {

enum class Objective {
  flops,  // the smallest F; width breaks ties
  width,  // the smallest largest intermediate; F breaks ties
};

inline std::string_view to_string(Objective objective) { return objective == Objective::flops ? "flops" : "width"; }

// Whether a is strictly better than b under `objective`.
inline bool better(const ContractionCost& a, const ContractionCost& b, Objective objective) {
  if (objective == Objective::flops) {
    if (a.flops != b.flops) return a.flops < b.flops;
    return a.log2_width < b.log2_width;
  }
  if (a.log2_width != b.log2_width) return a.log2_width < b.log2_width;
  return a.flops < b.flops;
}

struct SearchBudget {
  double time_limit_s = 10;     // wall-clock budget (> 0; infinity for none)
  std::int64_t trial_limit = 0; // trials in all, 0 for none (then the time limit must be finite)
  int threads = 1;              // trials run in parallel (>= 1)
  std::uint64_t seed = 0;       // trial t uses mix_seed(seed, t)
  Objective minimize = Objective::flops;

  void validate() const {
    constexpr const char* where = "SearchBudget";
    detail::require(time_limit_s > 0 && !std::isnan(time_limit_s), where, "time_limit_s must be > 0");
    detail::require(trial_limit >= 0, where, "trial_limit must be >= 0");
    detail::require(trial_limit > 0 || std::isfinite(time_limit_s), where,
                    "trial_limit or a finite time_limit_s must bound the search");
    detail::require(threads >= 1 && threads <= 1024, where, "threads must lie in [1, 1024]");
  }
};

struct SearchResult {
  SsaPath path;
  ContractionCost cost;
  std::int64_t trials = 0;       // trials finished
  std::int64_t best_trial = -1;  // the trial that found the path
  double time_s = 0;             // wall time of the search
  double time_to_best_s = 0;     // when the best path was found
  // completed: a method with a fixed amount of work finished it (greedy, optimal);
  // iteration_limit: trial_limit trials ran; time_limit: the time ran out first;
  // stopped_by_callback: an on_step asked to stop.
  Status status = Status::completed;
};

// What on_step(const SearchImprovement&) receives at every new best path. It is called with the
// driver's lock held, from whichever thread found the path.
struct SearchImprovement {
  const ContractionCost& cost;
  double time_s;
  std::int64_t trial;
};

namespace detail {
inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}
}  // namespace detail

// Runs trials t = 0, 1, ... (`trial(t, rng, deadline_reached)` returns a complete SSA path for
// `network`, drawing only from rng = Rng(mix_seed(budget.seed, t))) on budget.threads threads
// until the budget ends; returns the best. `deadline_reached()` lets a long trial stop early and
// return its best so far. An exception in a trial stops the search and is rethrown.
template <class Trial, class... Callbacks>
SearchResult run_trials(const Network& network, const SearchBudget& budget, Trial&& trial, Callbacks&&... callbacks) {
  budget.validate();
  const auto start = std::chrono::steady_clock::now();
  std::mutex mutex;
  SearchResult best;
  bool have_best = false;
  std::atomic<std::int64_t> next_trial{0};
  std::atomic<std::int64_t> finished{0};
  std::atomic<bool> stop{false};
  std::atomic<bool> by_callback{false};
  std::exception_ptr error;
  auto deadline_reached = [&]() { return stop.load(std::memory_order_relaxed) || detail::seconds_since(start) >= budget.time_limit_s; };
  auto worker = [&]() {
    try {
      while (!stop.load(std::memory_order_relaxed)) {
        const std::int64_t t = next_trial.fetch_add(1);
        if (budget.trial_limit > 0 && t >= budget.trial_limit) break;
        if (t > 0 && detail::seconds_since(start) >= budget.time_limit_s) break;
        Rng rng(mix_seed(budget.seed, static_cast<std::uint64_t>(t)));
        SsaPath path = trial(t, rng, deadline_reached);
        ContractionCost cost = contraction_cost(network, path);
        finished.fetch_add(1);
        std::lock_guard lock(mutex);
        const bool improves = !have_best || better(cost, best.cost, budget.minimize) ||
                              (!better(best.cost, cost, budget.minimize) && t < best.best_trial);
        if (!improves) continue;
        have_best = true;
        best.path = std::move(path);
        best.cost = cost;
        best.best_trial = t;
        best.time_to_best_s = detail::seconds_since(start);
        if (by_callback) continue;  // a callback asked to stop: no more calls
        bool asked = false;
        const SearchImprovement info{best.cost, best.time_to_best_s, t};
        (void)info;  // unused when there are no callbacks
        ((asked = hooks::step(callbacks, info) || asked), ...);
        if (asked) {
          by_callback = true;
          stop = true;
        }
      }
    } catch (...) {
      std::lock_guard lock(mutex);
      if (!error) error = std::current_exception();
      stop = true;
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < budget.threads; ++w) pool.emplace_back(worker);
  worker();
  for (std::thread& thread : pool) thread.join();
  if (error) std::rethrow_exception(error);
  best.trials = finished.load();
  best.time_s = detail::seconds_since(start);
  if (by_callback) best.status = Status::stopped_by_callback;
  else if (budget.trial_limit > 0 && best.trials >= budget.trial_limit) best.status = Status::iteration_limit;
  else best.status = Status::time_limit;
  return best;
}

// A path computed once (greedy, optimal) reported as a SearchResult.
inline SearchResult single_result(const Network& network, SsaPath path, std::chrono::steady_clock::time_point start) {
  SearchResult result;
  result.cost = contraction_cost(network, path);
  result.path = std::move(path);
  result.trials = 1;
  result.best_trial = 0;
  result.time_s = result.time_to_best_s = detail::seconds_since(start);
  result.status = Status::completed;
  return result;
}

}  // namespace kspin::tnco
