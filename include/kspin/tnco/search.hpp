// kspin/tnco/search.hpp - what every path optimizer shares: the objective, the result, the
// progress its callbacks see, and a driver that runs independent seeded trials on kspin::run_pool
// under a kspin::Budget (time limit, trial limit, threads, seed) and keeps the best path.
//
// Trial t always draws from the seed stream mix_seed(seed, t), and of equal costs the lowest
// trial wins, so with a trial limit (and a time limit that does not bind) the result is the same
// for every thread count. A time limit makes the number of trials, and so the result, depend on
// the machine.
#pragma once

#include "kspin/core/budget.hpp"
#include "kspin/core/callbacks.hpp"
#include "kspin/core/clock.hpp"
#include "kspin/core/random.hpp"
#include "kspin/core/status.hpp"
#include "kspin/core/worker_pool.hpp"
#include "kspin/tnco/common.hpp"
#include "kspin/tnco/cost.hpp"
#include "kspin/tnco/network.hpp"
#include "kspin/tnco/path.hpp"

#include <atomic>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>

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

// The methods of find_path (find_path.hpp); a SearchResult says which one produced it.
enum class Method {
  greedy,         // opt_einsum's greedy rule (greedy_path), milliseconds
  random_greedy,  // cotengra's randomized greedy over trials (random_greedy)
  optimal,        // the exact optimum by subset DP (optimal_path), at most 16 tensors
  kspin,          // the paper's K-spin formulation, Eq. 20-22 (kspin_order_search)
  partition,      // the hyper-optimized partition search (partition_search)
  automatic,      // find_path picks: optimal up to 14 tensors, greedy above 5000, else partition
};

inline std::string_view to_string(Method method) {
  switch (method) {
    case Method::greedy: return "greedy";
    case Method::random_greedy: return "random-greedy";
    case Method::optimal: return "optimal";
    case Method::kspin: return "kspin";
    case Method::partition: return "partition";
    case Method::automatic: break;
  }
  return "auto";
}

// The method named `text` (as to_string writes it); std::invalid_argument otherwise.
inline Method parse_method(std::string_view text) {
  for (const Method method : {Method::greedy, Method::random_greedy, Method::optimal, Method::kspin, Method::partition,
                              Method::automatic})
    if (text == to_string(method)) return method;
  throw std::invalid_argument("method must be greedy, random-greedy, optimal, kspin, partition or auto, got '" +
                              std::string(text) + "'");
}

namespace detail {
// The bound a trial search needs besides kspin::Budget::validate: a trial limit or a finite time.
inline void validate_search_budget(const Budget& budget, std::string_view where) {
  budget.validate(where);
  require(budget.trial_limit > 0 || std::isfinite(budget.time_limit_s), where,
          "trial_limit or a finite time_limit_s must bound the search");
}
}  // namespace detail

struct SearchResult {
  SsaPath path;
  ContractionCost cost;
  std::int64_t trials = 0;       // trials finished
  std::int64_t best_trial = -1;  // the trial that found the path (-1: greedy's path, see find_path)
  double time_s = 0;             // wall time of the search
  double time_to_best_s = 0;     // when the best path was found
  // completed: a method with a fixed amount of work finished it (greedy, optimal);
  // iteration_limit: trial_limit trials ran; time_limit: the time ran out first;
  // stopped_by_callback: an on_step asked to stop.
  Status status = Status::completed;
  Method method = Method::greedy;  // the method that ran (find_path's choice for `automatic`)
};

// What on_step(const PathProgress&) receives at every new best path.
struct PathProgress {
  ContractionCost cost;    // the new best path's cost
  double elapsed_s = 0;    // seconds since the search started
  std::int64_t trial = 0;  // the trial that found it
};

// Callbacks of every TNCO search follow kspin/core/callbacks.hpp; each has one or more of
//     void on_begin(const Network& network);        // once, before the search
//     bool on_step(const PathProgress& progress);   // (or void) at every new best path; true stops
//                                                   // the search (status stopped_by_callback)
//     void on_end(const SearchResult& result);      // once, with the final result
// on_begin and on_end run on the calling thread; on_step on the thread that found the path,
// under the search's lock, so calls never overlap and a callback needs no locking of its own.
namespace detail {
template <class C> constexpr bool check_path_callback() {
  static_assert(hooks::HasAnyHook<C, Network, PathProgress, SearchResult>,
                "kspin: a TNCO search callback needs at least one of `void on_begin(const Network&)`, "
                "`bool on_step(const PathProgress&)` (or void) and `void on_end(const SearchResult&)`");
  return true;
}
template <class... Callbacks> constexpr bool check_path_callbacks() {
  return (check_path_callback<std::remove_reference_t<Callbacks>>() && ...);
}

// Whether a search's first argument after the budget is the objective (else it defaults to flops).
template <class... Arguments> constexpr bool starts_with_objective = false;
template <class First, class... Rest>
constexpr bool starts_with_objective<First, Rest...> = std::same_as<std::remove_cvref_t<First>, Objective>;

template <class... Callbacks> void begin_all(const Network& network, Callbacks&... callbacks) {
  (hooks::begin(callbacks, network), ...);
}
template <class... Callbacks> bool step_all(const PathProgress& progress, Callbacks&... callbacks) {
  bool asked = false;
  ((asked = hooks::step(callbacks, progress) || asked), ...);
  return asked;
}
// A callback for an inner search that forwards its on_step to `targets` (their on_begin and
// on_end are the outer search's to call).
template <class... Callbacks> struct StepForwarder {
  std::tuple<Callbacks&...> targets;
  bool on_step(const PathProgress& progress) {
    return std::apply([&](auto&... callbacks) { return step_all(progress, callbacks...); }, targets);
  }
};

template <class... Callbacks> void end_all(const SearchResult& result, Callbacks&... callbacks) {
  (hooks::end(callbacks, result), ...);
}

// Runs trials t = 0, 1, ... on kspin::run_pool (`trial(t, rng, deadline_passed)` returns a complete
// SSA path for `network`, drawing only from rng = Rng(mix_seed(budget.seed, t))) on
// budget.threads threads until the budget ends; returns the best under `objective`, of equal
// costs the lowest trial's. `deadline_passed()` lets a long trial stop early and return its best
// so far. An exception in a trial stops the others and is rethrown. Calls only the callbacks'
// on_step (the search that runs the trials calls on_begin and on_end).
template <class Trial, class... Callbacks>
SearchResult run_trials(const Network& network, const Budget& budget, Objective objective, Trial&& trial,
                        Callbacks&... callbacks) {
  validate_search_budget(budget, "Budget");
  const Stopwatch clock;
  std::mutex mutex;
  SearchResult best;
  bool have_best = false;
  bool by_callback = false;
  std::atomic<std::int64_t> finished{0};
  PoolOptions options;
  options.threads = budget.threads;
  options.task_limit = budget.trial_limit;
  options.time_limit_s = budget.time_limit_s;
  const PoolReport report = run_pool(options, clock, [&](std::int64_t t, const StopToken& token) {
    Rng rng(mix_seed(budget.seed, static_cast<std::uint64_t>(t)));
    const auto deadline_passed = [&token] { return token.deadline_passed(); };
    SsaPath path = trial(t, rng, deadline_passed);
    ContractionCost cost = contraction_cost(network, path);
    finished.fetch_add(1);
    std::lock_guard lock(mutex);
    const bool improves = !have_best || better(cost, best.cost, objective) ||
                          (!better(best.cost, cost, objective) && t < best.best_trial);
    if (!improves) return;
    have_best = true;
    best.path = std::move(path);
    best.cost = cost;
    best.best_trial = t;
    best.time_to_best_s = clock.elapsed_s();
    if (by_callback) return;  // a callback asked to stop: no more calls
    if (step_all(PathProgress{best.cost, best.time_to_best_s, t}, callbacks...)) {
      by_callback = true;
      token.request_stop();
    }
  });
  best.trials = finished.load();
  best.time_s = clock.elapsed_s();
  if (by_callback) best.status = Status::stopped_by_callback;
  else if (report.interrupted) best.status = Status::interrupted;  // Ctrl-C (kspin/core/interrupt.hpp)
  else if (budget.trial_limit > 0 && best.trials >= budget.trial_limit) best.status = Status::iteration_limit;
  else best.status = Status::time_limit;
  return best;
}

// A path computed once (greedy, optimal) reported as a SearchResult.
inline SearchResult single_result(const Network& network, SsaPath path, const Stopwatch& clock) {
  SearchResult result;
  result.cost = contraction_cost(network, path);
  result.path = std::move(path);
  result.trials = 1;
  result.best_trial = 0;
  result.time_s = result.time_to_best_s = clock.elapsed_s();
  result.status = Status::completed;
  return result;
}
}  // namespace detail

}  // namespace kspin::tnco
