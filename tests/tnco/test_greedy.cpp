// Tests for kspin/tnco/greedy.hpp and optimal.hpp: valid paths, the exact optimum against brute
// force, determinism, and trains far beyond double's range.
#include "support/helpers.hpp"
#include "tnco/support.hpp"

#include "kspin/tnco/greedy.hpp"
#include "kspin/tnco/optimal.hpp"

#include <catch2/catch.hpp>

#include <functional>
#include <limits>

using namespace kspin;
using namespace kspin::tnco;

namespace {
// The smallest F and, apart, the smallest width (log2 of the largest intermediate) over every
// complete pairwise path (outer products included), by enumeration.
struct BruteForce {
  ScaledNumber flops = ScaledNumber::power_of_two(100000);
  double log2_width = std::numeric_limits<double>::infinity();
};
BruteForce brute_force(const Network& network) {
  BruteForce best;
  SsaPath path;
  std::vector<Index> alive;
  for (Index i = 0; i < network.tensor_count(); ++i) alive.push_back(i);
  std::function<void()> recurse = [&]() {
    if (alive.size() == 1) {
      const ContractionCost cost = contraction_cost(network, path);
      best.flops = std::min(best.flops, cost.flops);
      best.log2_width = std::min(best.log2_width, cost.log2_width);
      return;
    }
    for (std::size_t x = 0; x < alive.size(); ++x)
      for (std::size_t y = x + 1; y < alive.size(); ++y) {
        const std::vector<Index> saved = alive;
        path.steps.push_back({alive[x], alive[y]});
        alive.erase(alive.begin() + static_cast<std::ptrdiff_t>(y));
        alive.erase(alive.begin() + static_cast<std::ptrdiff_t>(x));
        alive.push_back(network.tensor_count() + static_cast<Index>(path.steps.size()) - 1);
        recurse();
        path.steps.pop_back();
        alive = saved;
      }
  };
  recurse();
  return best;
}
ScaledNumber brute_force_minimum(const Network& network) { return brute_force(network).flops; }

Network train(Index cores) {  // open chain, bond 2, one open physical leg of 2 per core
  Network network;
  network.tensors.resize(static_cast<std::size_t>(cores));
  for (Index c = 0; c < cores; ++c) {
    network.tensors[static_cast<std::size_t>(c)].push_back(network.index_count());
    network.output.push_back(network.index_count());
    network.dimensions.push_back(2);
    if (c + 1 < cores) {
      network.tensors[static_cast<std::size_t>(c)].push_back(network.index_count());
      network.tensors[static_cast<std::size_t>(c + 1)].push_back(network.index_count());
      network.dimensions.push_back(2);
    }
  }
  return network;
}
}  // namespace

TEST_CASE("the optimal path equals the brute-force minimum on random networks", "[tnco][optimal]") {
  Rng rng(5);
  for (int trial = 0; trial < 25; ++trial) {
    const Index tensors = 3 + static_cast<Index>(uniform_index(rng, 4));  // 3..6
    Network network = test::random_network(rng, tensors, static_cast<Index>(uniform_index(rng, 4)), 5,
                                           static_cast<Index>(uniform_index(rng, 3)));
    if (trial % 3 == 0) {  // an index only tensor 0 has, not open: summed at its first step
      network.dimensions.push_back(3);
      network.tensors[0].push_back(network.index_count() - 1);
    }
    if (trial % 4 == 1) {  // a hyperedge on three tensors
      network.dimensions.push_back(2);
      for (const Index t : {Index{0}, Index{1}, Index{2}}) network.tensors[static_cast<std::size_t>(t)].push_back(network.index_count() - 1);
    }
    const SsaPath optimal = optimal_path(network);
    REQUIRE_NOTHROW(validate_ssa_path(network.tensor_count(), optimal));
    const BruteForce exact = brute_force(network);  // one enumeration for both minima
    const ScaledNumber minimum = exact.flops;
    CHECK(contraction_cost(network, optimal).flops.to_double() == Approx(minimum.to_double()).epsilon(1e-12));
    // Greedy is valid and never below the optimum.
    const SsaPath greedy = greedy_path(network);
    CHECK(contraction_cost(network, greedy).flops >= minimum);
    // The width objective: no path has a smaller largest intermediate than its optimum.
    const ContractionCost narrow = contraction_cost(network, optimal_path(network, Objective::width));
    CHECK(narrow.log2_width == Approx(exact.log2_width).margin(1e-12));
    CHECK(narrow.log2_width <= contraction_cost(network, greedy).log2_width + 1e-12);
  }
}

TEST_CASE("the optimal path equals the brute-force minimum with equal and with huge dimensions", "[tnco][optimal]") {
  // All dimensions 2 (the DP's table of powers) and all 2^62 (too large for its plain doubles:
  // it stays in log2 units).
  Rng rng(6);
  for (int trial = 0; trial < 12; ++trial) {
    const Index tensors = 3 + static_cast<Index>(uniform_index(rng, 4));  // 3..6
    // At least 16 indices: 16 x 62 bits is over the DP's 900.
    Network network = test::random_network(rng, tensors, 16 + static_cast<Index>(uniform_index(rng, 4)), 2,
                                           static_cast<Index>(uniform_index(rng, 3)));
    if (trial % 2 == 1)
      for (std::int64_t& dimension : network.dimensions) dimension = std::int64_t{1} << 62;
    const SsaPath optimal = optimal_path(network);
    REQUIRE_NOTHROW(validate_ssa_path(network.tensor_count(), optimal));
    const ScaledNumber minimum = brute_force_minimum(network);
    CHECK(contraction_cost(network, optimal).flops.log2() == Approx(minimum.log2()).epsilon(1e-12));
  }
}

TEST_CASE("greedy follows opt_einsum's rule on a worked example", "[tnco][greedy]") {
  // A(a b) B(b c) C(c d), dims 2, 3, 4, 5, output a d. Scores size(result) - size(A) - size(B):
  // (A B): 8 - 6 - 12 = -10; (B C): 15 - 12 - 20 = -17, the smaller, so (B C) goes first.
  Network network;
  network.tensors = {{0, 1}, {1, 2}, {2, 3}};
  network.dimensions = {2, 3, 4, 5};
  network.output = {0, 3};
  const SsaPath path = greedy_path(network);
  REQUIRE(path.steps.size() == 2);
  CHECK(path.steps[0] == PathStep{1, 2});
  CHECK(path.steps[1] == PathStep{0, 3});
  // A small costmod scores mostly by the result: (A B) -> 8 beats (B C) -> 15.
  GreedyParameters by_result;
  by_result.costmod = 0.1;
  CHECK(greedy_path(network, by_result).steps[0] == PathStep{0, 1});
}

TEST_CASE("disconnected networks are joined by outer products at the end", "[tnco][greedy]") {
  Network network;
  network.tensors = {{0}, {0, 1}, {2}, {2}, {3}};
  network.dimensions = {2, 3, 4, 5};
  network.output = {1, 3};
  const SsaPath path = greedy_path(network);
  REQUIRE_NOTHROW(validate_ssa_path(5, path));
  REQUIRE(path.steps.size() == 4);
  // The two contractions first ((T2 T3) -> scalar 5 for 4, (T0 T1) -> {1} 6 for 6), then the
  // outer products: 5 x 6 -> 7 for 3, 7 x T4 for 15; F = 28 by hand. The optimum, 27, folds
  // the scalar into T0 before T1 (2 instead of 3): greedy joins components only at the end.
  CHECK(path.steps[0] == PathStep{2, 3});
  CHECK(path.steps[1] == PathStep{0, 1});
  CHECK(path.steps[2] == PathStep{5, 6});
  CHECK(path.steps[3] == PathStep{7, 4});
  CHECK(contraction_cost(network, path).flops.to_double() == 28.0);
  CHECK(contraction_cost(network, optimal_path(network)).flops.to_double() == 27.0);
}

TEST_CASE("greedy reaches the train's optimum far past double's range", "[tnco][greedy]") {
  for (const Index cores : {Index{100}, Index{5000}}) {
    const Network network = train(cores);
    const ContractionCost cost = contraction_cost(network, greedy_path(network));
    // The last step makes the 2^N output from two halves that share one bond: F >= 2^(N+1).
    CHECK(cost.log10_flops() >= static_cast<double>(cores + 1) * std::log10(2.0) - 1e-12);
    CHECK(cost.log10_flops() <= static_cast<double>(cores + 1) * std::log10(2.0) + 1e-3);
    CHECK(cost.log2_width == Approx(static_cast<double>(cores)));
  }
  // The DP agrees on a small train.
  const Network small = train(8);
  CHECK(contraction_cost(small, greedy_path(small)).flops.to_double() ==
        contraction_cost(small, optimal_path(small)).flops.to_double());
}

TEST_CASE("random greedy is seeded, strictly better than greedy here, and the same on 1 or 2 threads", "[tnco][greedy]") {
  // Trial 0 is greedy itself, so <= would hold by construction; on this network the drawn
  // costmods and temperatures find a cheaper path.
  Rng rng(9);
  const Network network = test::random_network(rng, 40, 40, 3);
  Budget budget;
  budget.trial_limit = 24;
  budget.time_limit_s = 1e9;
  budget.seed = 17;
  const SearchResult one = random_greedy(network, {}, budget, Objective::flops);
  budget.threads = 2;
  const SearchResult two = random_greedy(network, {}, budget, Objective::flops);
  CHECK(one.path.steps == two.path.steps);
  CHECK(one.best_trial == two.best_trial);
  CHECK(one.trials == 24);
  CHECK(one.status == Status::iteration_limit);
  CHECK(one.cost.flops < contraction_cost(network, greedy_path(network)).flops);
  CHECK(one.best_trial > 0);
  budget.seed = 18;
  CHECK(random_greedy(network, {}, budget, Objective::flops).trials == 24);

  struct StopAtFirst {
    int calls = 0;
    bool on_step(const PathProgress&) { return ++calls >= 1; }
  } stopper;
  const SearchResult stopped = random_greedy(network, {}, budget, Objective::flops, stopper);
  CHECK(stopped.status == Status::stopped_by_callback);
  CHECK(stopper.calls == 1);
}

TEST_CASE("optimizer parameters are validated", "[tnco][greedy]") {
  Network network;
  network.tensors = {{0}, {0}};
  network.dimensions = {2};
  GreedyParameters bad;
  bad.temperature = -1;
  REQUIRE_INVALID(greedy_path(network, bad), "GreedyParameters: temperature must be finite and >= 0");
  RandomGreedyParameters range;
  range.costmod_max = 0.01;
  REQUIRE_INVALID(random_greedy(network, range, Budget{}, Objective::flops), "costmod_max must be finite and >= costmod_min");
  Budget unbounded;
  unbounded.time_limit_s = std::numeric_limits<double>::infinity();
  REQUIRE_INVALID(random_greedy(network, {}, unbounded, Objective::flops), "trial_limit or a finite time_limit_s must bound the search");
  Rng rng(1);
  REQUIRE_INVALID(optimal_path(test::random_network(rng, 30, 0, 2)), "at most 16 tensors; this one has 30");
}
