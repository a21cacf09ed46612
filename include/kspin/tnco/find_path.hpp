// kspin/tnco/find_path.hpp - the one call for a contraction path:
//     SearchResult result = find_path(network, Method::automatic, budget);
// runs one method (search.hpp's Method) under a kspin::Budget with each method's default
// parameters and returns the same result type for all. Every method's result is at least as
// good as greedy's (milliseconds): where greedy_path is strictly better under the objective (a
// search cut short by its time limit, or a formulation that does not reach it), greedy's path is
// returned, with best_trial = -1. For a method's own parameters call it directly
// (random_greedy, kspin_order_search, partition_search, optimal_path, greedy_path).
//
// With a memory target, find_plan returns a sliced plan (slicing.hpp) that meets it: the
// search's best path and greedy's, sliced (slice_finder.hpp), and with the partition search
// also partition trees, each sliced inside its annealing; the cheapest in total F kept and
// annealed within the target.
#pragma once

#include "kspin/core/budget.hpp"
#include "kspin/core/clock.hpp"
#include "kspin/core/interrupt.hpp"
#include "kspin/tnco/common.hpp"
#include "kspin/tnco/greedy.hpp"
#include "kspin/tnco/kspin_order.hpp"
#include "kspin/tnco/network.hpp"
#include "kspin/tnco/optimal.hpp"
#include "kspin/tnco/partition.hpp"
#include "kspin/tnco/search.hpp"
#include "kspin/tnco/slice_finder.hpp"
#include "kspin/tnco/slicing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <type_traits>
#include <utility>
#include <vector>

namespace kspin::tnco {

// The method that Method::automatic stands for on `network` (any other method is itself): the
// exact optimum of small networks; greedy alone where a tree refinement would not pay (more than
// 5000 tensors: trains, rings); the partition search otherwise.
inline Method resolve_method(const Network& network, Method method) {
  if (method != Method::automatic) return method;
  if (network.tensor_count() <= 14) return Method::optimal;
  if (network.tensor_count() > 5000) return Method::greedy;
  return Method::partition;
}

// A path for `network` by `method` under `budget` and `objective` (the trial searches count
// trials in all, see search.hpp; greedy and optimal ignore the budget's limits). Callbacks as in
// search.hpp: on_begin and on_end once, on_step at every new best path (greedy and optimal: once).
template <class... Callbacks>
SearchResult find_path(const Network& network, Method method, const Budget& budget, Objective objective,
                       Callbacks&&... callbacks) {
  static_assert(detail::check_path_callbacks<Callbacks...>());
  validate(network);
  budget.validate("Budget");
  const Stopwatch clock;
  const Method chosen = resolve_method(network, method);
  detail::begin_all(network, callbacks...);
  detail::StepForwarder<std::remove_reference_t<Callbacks>...> steps{std::tie(callbacks...)};
  SearchResult result;
  if (chosen == Method::greedy || chosen == Method::optimal) {
    result = detail::single_result(
        network, chosen == Method::greedy ? greedy_path(network) : optimal_path(network, objective), clock);
    detail::step_all(PathProgress{result.cost, result.time_s, 0}, callbacks...);
  } else if (chosen == Method::random_greedy) {
    result = random_greedy(network, {}, budget, objective, steps);
  } else if (chosen == Method::kspin) {
    result = kspin_order_search(network, {}, budget, objective, steps);
  } else {
    result = partition_search(network, {}, budget, objective, steps).search;
  }
  if (chosen != Method::greedy) {
    SsaPath greedy = greedy_path(network);
    const ContractionCost greedy_cost = contraction_cost(network, greedy);
    if (better(greedy_cost, result.cost, objective)) {
      result.path = std::move(greedy);
      result.cost = greedy_cost;
      result.best_trial = -1;
      result.time_to_best_s = clock.elapsed_s();
      if (result.status != Status::stopped_by_callback)
        detail::step_all(PathProgress{result.cost, result.time_to_best_s, -1}, callbacks...);
    }
  }
  result.method = chosen;
  result.time_s = clock.elapsed_s();
  detail::end_all(result, callbacks...);
  return result;
}

// The same, minimizing flops.
template <class... Callbacks>
  requires(!detail::starts_with_objective<Callbacks...>)
SearchResult find_path(const Network& network, Method method, const Budget& budget, Callbacks&&... callbacks) {
  return find_path(network, method, budget, Objective::flops, callbacks...);
}

// What find_plan returns: the unsliced search (as find_path returns it) and the sliced plan.
struct PlanResult {
  SearchResult search;         // the unsliced search (its share of the budget); its status is
                               // interrupted where an interrupt came at any stage of the call
  SlicedPlan plan;             // meets the target
  SlicedCost cost;             // the plan's cost (total F, per slice, width, overhead)
  std::int64_t sliced_trials = 0;  // sliced partition trials finished
  std::int64_t best_sliced_trial = -1;  // the one the plan comes from (-1: the search's or greedy's path)
  double time_s = 0;                    // wall time of the whole call (search, slicing, sliced trials)
};

namespace detail {
struct SlicedTrials {
  SlicedPlan plan;           // the best trial's plan
  ScaledNumber total;        // its total F
  std::int64_t best = -1;    // its trial (-1: none finished)
  std::int64_t finished = 0;
};

// Sliced partition trials under `budget`: trial t builds a partition tree with knobs drawn
// uniformly from Rng(mix_seed(seed, 0x511ced0000000000 + t)), always locally annealed (of 8 m20
// trees sliced to width 30, the annealed ones gave log10 F 19.5 to 24.1, the others 22.5 to
// 28.2), slices it by anneal_while_slicing from the same stream (both cut short at the
// deadline) and scores it by total F (of equal totals the lowest trial wins, so a trial limit
// gives the same plan for every thread count).
inline SlicedTrials sliced_trials(const Network& network, const Budget& budget, const SliceTarget& target,
                                  const SliceFinderParameters& finder, Objective objective) {
  const Stopwatch clock;
  std::mutex mutex;
  SlicedTrials trials;
  PoolOptions options;
  options.threads = budget.threads;
  options.task_limit = budget.trial_limit;
  options.time_limit_s = budget.time_limit_s;
  const PartitionSearchParameters search{};
  run_pool(options, clock, [&](std::int64_t t, const StopToken& token) {
    Rng rng(mix_seed(budget.seed, 0x511ced0000000000ULL + static_cast<std::uint64_t>(t)));
    PartitionTrialParameters parameters = knob_parameters(search, uniform_knobs(rng));
    parameters.local_anneal = search.local_anneal;  // always annealed: the trees that slice best on Sycamore m20 were
    const auto deadline = [&token] { return token.deadline_passed(); };
    const SsaPath path = partition_trial(network, parameters, rng, objective, deadline);
    SlicedPlan plan = anneal_while_slicing(network, path, target, finder, rng, deadline);
    const ScaledNumber total = sliced_cost(network, plan).total_flops();
    std::lock_guard lock(mutex);
    ++trials.finished;
    if (trials.best < 0 || total < trials.total || (total == trials.total && t < trials.best)) {
      trials.plan = std::move(plan);
      trials.total = total;
      trials.best = t;
    }
  });
  return trials;
}
}  // namespace detail

// A sliced plan within `target`. With an inactive target: find_path(network, method, budget,
// objective, callbacks...) unsliced. Otherwise:
//   - where the method is (or resolves to) the partition search, finder.sliced_trial_share of the
//     budget (of its trial limit, else of its time limit) goes to sliced trials (partition trees
//     sliced as they are built, scored by total F: the trees that slice well are rarely the
//     cheapest unsliced ones) and the rest to find_path;
//   - the search's best path is sliced by anneal_while_slicing, greedy's by
//     slice_and_reconfigure (finder, both drawing from mix_seed(budget.seed, 0x511ce));
//   - the lowest total F of these is kept (ties: the search's, greedy's, the trials'), its walk
//     continued by anneal_while_slicing from it (finder.continuation_share of the time after the
//     search, in rounds until the time limit with the sliced trials; one round under a trial
//     limit or without them), then refined by
//     anneal_sliced_plan (finder.anneal_rounds rounds, 0 = none).
// An impossible target throws std::invalid_argument with the reason (check_slice_target) before
// the search starts. The callbacks see the unsliced search only. The slicing of the search's
// path comes after the search's share of the time (on Sycamore m20 about 14 s, cut at the time
// limit), the sliced trials take what is left, and the final annealing's first round (about
// 1.5 s there) runs after the limit.
template <class... Callbacks>
PlanResult find_plan(const Network& network, Method method, const Budget& budget, const SliceTarget& target,
                     const SliceFinderParameters& finder, Objective objective, Callbacks&&... callbacks) {
  check_slice_target(network, target, "find_plan");
  detail::validate_nested(finder, "find_plan", "finder");
  PlanResult result;
  const Stopwatch clock;
  if (!target.active()) {
    result.search = find_path(network, method, budget, objective, callbacks...);
    result.plan = {result.search.path, {}};
    result.cost = sliced_cost(network, result.plan);
    result.time_s = clock.elapsed_s();
    return result;
  }
  const bool trials = resolve_method(network, method) == Method::partition && finder.sliced_trial_share > 0 &&
                      network.tensor_count() >= 3;
  Budget search_budget = budget, trial_budget = budget;
  if (trials) {
    if (budget.trial_limit > 0) {
      trial_budget.trial_limit = static_cast<std::int64_t>(std::floor(finder.sliced_trial_share * static_cast<double>(budget.trial_limit)));
      search_budget.trial_limit = std::max<std::int64_t>(1, budget.trial_limit - trial_budget.trial_limit);
    } else {
      search_budget.time_limit_s = (1 - finder.sliced_trial_share) * budget.time_limit_s;
    }
  }
  result.search = find_path(network, method, search_budget, objective, callbacks...);
  Rng rng(mix_seed(budget.seed, 0x511ce));
  // The walks stop at the time limit, or at an interrupt (Ctrl-C, kspin/core/interrupt.hpp), at
  // their next level; their finish still brings the plan within the target.
  const auto over = [&] {
    return interrupt_requested() || (budget.trial_limit == 0 && clock.elapsed_s() >= budget.time_limit_s);
  };
  result.plan = anneal_while_slicing(network, result.search.path, target, finder, rng, over);
  ScaledNumber best = sliced_cost(network, result.plan).total_flops();
  SlicedPlan greedy = slice_and_reconfigure(network, greedy_path(network), target, finder, rng);
  if (const ScaledNumber total = sliced_cost(network, greedy).total_flops(); total < best) {
    result.plan = std::move(greedy);
    best = total;
  }
  if (trials && (budget.trial_limit == 0 || trial_budget.trial_limit > 0)) {
    if (budget.trial_limit == 0)
      trial_budget.time_limit_s = std::max(1e-3, (budget.time_limit_s - clock.elapsed_s()) * (1 - finder.continuation_share));
    detail::SlicedTrials sliced = detail::sliced_trials(network, trial_budget, target, finder, objective);
    result.sliced_trials = sliced.finished;
    if (sliced.best >= 0 && sliced.total < best) {
      result.plan = std::move(sliced.plan);
      result.best_sliced_trial = sliced.best;
    }
  }
  if (finder.continuation_share > 0) {
    // The walk goes on from the best plan (a warm start), in rounds until the time limit.
    SliceFinderParameters warm = finder;
    warm.slicing_anneal = finder.continuation_anneal;
    Rng continuation(mix_seed(budget.seed, 0xc0471e));
    ScaledNumber total = sliced_cost(network, result.plan).total_flops();
    do {
      SlicedPlan next = anneal_while_slicing(network, result.plan, target, warm, continuation, over);
      if (const ScaledNumber next_total = sliced_cost(network, next).total_flops(); next_total < total) {
        result.plan = std::move(next);
        total = next_total;
      }
    } while (trials && budget.trial_limit == 0 && !over());  // a method without trials (greedy, optimal): once
  }
  if (finder.anneal_rounds > 0 && !interrupt_requested()) {
    // Its first round always runs (but after an interrupt); the others while the time limit allows.
    result.plan = anneal_sliced_plan(network, std::move(result.plan), target, finder, rng, over);
  }
  // An interrupt during the slicing ends the run as one during the search does.
  if (interrupt_requested()) result.search.status = Status::interrupted;
  result.cost = sliced_cost(network, result.plan);
  result.time_s = clock.elapsed_s();
  return result;
}

}  // namespace kspin::tnco
