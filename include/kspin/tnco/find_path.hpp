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
// search's best path and greedy's, each sliced by slice_and_reconfigure (slice_finder.hpp), the
// cheaper in total F kept.
#pragma once

#include "kspin/core/budget.hpp"
#include "kspin/core/clock.hpp"
#include "kspin/tnco/common.hpp"
#include "kspin/tnco/greedy.hpp"
#include "kspin/tnco/kspin_order.hpp"
#include "kspin/tnco/network.hpp"
#include "kspin/tnco/optimal.hpp"
#include "kspin/tnco/partition.hpp"
#include "kspin/tnco/search.hpp"
#include "kspin/tnco/slice_finder.hpp"
#include "kspin/tnco/slicing.hpp"

#include <type_traits>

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
  SearchResult search;  // the search; its cost is unsliced, its path the one the plan started from
  SlicedPlan plan;      // meets the target; its path is search.path reconfigured when sliced
  SlicedCost cost;      // the plan's cost (total F, per slice, width, overhead)
};

// A sliced plan within `target`: find_path(network, method, budget, objective, callbacks...),
// then, when the target is active, the best path and greedy's path sliced by
// slice_and_reconfigure(`finder`, drawing from the seed stream mix_seed(budget.seed, 0x511ce)),
// the lower total F kept (of equal totals the search's), then refined by anneal_sliced_plan when
// finder.anneal_rounds > 0. An impossible target throws
// std::invalid_argument with the reason (check_slice_target) before the search starts. The
// callbacks see the unsliced search only.
template <class... Callbacks>
PlanResult find_plan(const Network& network, Method method, const Budget& budget, const SliceTarget& target,
                     const SliceFinderParameters& finder, Objective objective, Callbacks&&... callbacks) {
  check_slice_target(network, target, "find_plan");
  detail::validate_nested(finder, "find_plan", "finder");
  PlanResult result;
  result.search = find_path(network, method, budget, objective, callbacks...);
  result.plan = {result.search.path, {}};
  if (target.active()) {
    Rng rng(mix_seed(budget.seed, 0x511ce));
    result.plan = slice_and_reconfigure(network, result.search.path, target, finder, rng);
    SlicedPlan greedy = slice_and_reconfigure(network, greedy_path(network), target, finder, rng);
    if (sliced_cost(network, greedy).total_flops() < sliced_cost(network, result.plan).total_flops())
      result.plan = std::move(greedy);
    if (finder.anneal_rounds > 0) result.plan = anneal_sliced_plan(network, std::move(result.plan), target, finder, rng);
  }
  result.cost = sliced_cost(network, result.plan);
  return result;
}

}  // namespace kspin::tnco
