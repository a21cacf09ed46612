// Tests for kspin/maxcut/search.hpp: 1-flip local optima, and Breakout Local Search against
// brute-force enumeration.
#include "maxcut/support.hpp"

#include <catch2/catch.hpp>

#include <limits>

using namespace kspin;
using namespace kspin::maxcut;

TEST_CASE("1-flip local search ends in a local optimum and never lowers the cut", "[maxcut][search]") {
  for (const auto weights : {testing::Weights::unit, testing::Weights::small_integers, testing::Weights::reals}) {
    const Graph graph = testing::random_graph(60, 0.15, 21, weights);
    const Adjacency adjacency = make_adjacency(graph);
    for (std::uint64_t seed = 0; seed < 5; ++seed) {
      CutState state(adjacency);
      state.assign(testing::random_spins(60, seed));
      const double before = state.cut();
      const Index flips = one_flip_local_search(state, seed);
      CHECK(flips >= 0);
      CHECK(state.cut() >= before);
      CHECK(state.cut() == Approx(cut_value(graph, state.spins())).margin(1e-9));
      for (Index v = 0; v < 60; ++v) REQUIRE(state.gain(v) <= 1e-9);
    }
  }
}

TEST_CASE("Breakout Local Search finds the brute-force maximum cut (N <= 20)", "[maxcut][search]") {
  int graphs = 0;
  for (const auto weights : {testing::Weights::unit, testing::Weights::small_integers, testing::Weights::reals}) {
    for (Index n : {2, 5, 11, 16, 20}) {
      const Graph graph = testing::random_graph(n, 0.35, static_cast<std::uint64_t>(100 + n), weights);
      if (graph.edges.empty()) continue;
      const double optimum = testing::brute_force_max_cut(graph);
      const Adjacency adjacency = make_adjacency(graph);
      CutState state(adjacency);
      state.assign(testing::random_spins(n, 7));
      BreakoutLimits budget;
      budget.move_limit = 20000;
      const BreakoutOutcome outcome = breakout_local_search(
          state, BreakoutParameters{}, 3, budget, [] { return false; }, [](double, const Spins&) {});
      INFO("n = " << n << ", weights " << static_cast<int>(weights));
      CHECK(outcome.best_cut == Approx(optimum).margin(1e-9));
      CHECK(cut_value(graph, outcome.best_spins) == Approx(outcome.best_cut).margin(1e-9));
      CHECK(outcome.moves == 20000);
      ++graphs;
    }
  }
  CHECK(graphs >= 12);  // a few of the smallest random graphs have no edge
}

TEST_CASE("huge integer weights use the linear scan and still find the optimum", "[maxcut][search]") {
  Graph graph = testing::random_graph(14, 0.4, 61, testing::Weights::small_integers);
  for (WeightedEdge& e : graph.edges) e.weight *= 1e9;  // buckets would need ~1e10 entries
  const Adjacency adjacency = make_adjacency(graph);
  REQUIRE(adjacency.integer_weights);
  CHECK_FALSE(use_gain_buckets(adjacency));
  CutState state(adjacency);
  state.assign(testing::random_spins(14, 2));
  BreakoutLimits budget;
  budget.move_limit = 5000;
  const BreakoutOutcome outcome =
      breakout_local_search(state, BreakoutParameters{}, 1, budget, [] { return false; }, [](double, const Spins&) {});
  CHECK(outcome.best_cut == testing::brute_force_max_cut(graph));
}

TEST_CASE("Breakout Local Search: same seed same search, and its hooks", "[maxcut][search]") {
  const Graph graph = testing::random_graph(200, 0.05, 4, testing::Weights::unit);
  const Adjacency adjacency = make_adjacency(graph);
  const auto run = [&](std::uint64_t seed, std::vector<double>* improvements) {
    CutState state(adjacency);
    state.assign(testing::random_spins(200, 1));
    BreakoutLimits budget;
    budget.move_limit = 50000;
    return breakout_local_search(state, BreakoutParameters{}, seed, budget, [] { return false; },
                                 [&](double cut, const Spins&) {
                                   if (improvements) improvements->push_back(cut);
                                 });
  };
  std::vector<double> improvements;
  const BreakoutOutcome a = run(5, &improvements), b = run(5, nullptr), c = run(6, nullptr);
  CHECK(a.best_spins == b.best_spins);
  CHECK(a.best_cut == b.best_cut);
  CHECK(a.local_optima == b.local_optima);
  CHECK(a.local_optima != c.local_optima);  // another seed takes another path
  REQUIRE(!improvements.empty());
  CHECK(std::is_sorted(improvements.begin(), improvements.end()));
  CHECK(improvements.back() == a.best_cut);
  // should_stop ends the search at the first local optimum.
  CutState state(adjacency);
  state.assign(testing::random_spins(200, 1));
  const BreakoutOutcome stopped = breakout_local_search(state, BreakoutParameters{}, 1, BreakoutLimits{},
                                                      [] { return true; }, [](double, const Spins&) {});
  CHECK(stopped.local_optima == 1);
}

TEST_CASE("BreakoutParameters::validate names the field", "[maxcut][search]") {
  BreakoutParameters p;
  p.initial_jump_fraction = 0;
  REQUIRE_INVALID(p.validate(), "BreakoutParameters", "initial_jump_fraction");
  p = {};
  p.max_jump_fraction = 1.5;
  REQUIRE_INVALID(p.validate(), "max_jump_fraction");
  p = {};
  p.stagnation_limit = 0;
  REQUIRE_INVALID(p.validate(), "stagnation_limit");
  p = {};
  p.min_directed_probability = -0.1;
  REQUIRE_INVALID(p.validate(), "min_directed_probability");
  p = {};
  p.recency_probability = std::nan("");
  REQUIRE_INVALID(p.validate(), "recency_probability");
  p = {};
  p.min_tabu_tenure = -1;
  REQUIRE_INVALID(p.validate(), "min_tabu_tenure must lie in [0, 2^29]");
  p.min_tabu_tenure = (std::int64_t(1) << 29) + 1;  // the integer dense path's tabu times hold 2^29 moves ahead
  REQUIRE_INVALID(p.validate(), "min_tabu_tenure must lie in [0, 2^29]");
  p.min_tabu_tenure = std::int64_t(1) << 29;
  CHECK_NOTHROW(p.validate());
  p = {};
  p.max_tabu_tenure_fraction = 2;
  REQUIRE_INVALID(p.validate(), "max_tabu_tenure_fraction");
}

TEST_CASE("breakout: the tabu descent applies below tabu_descent_below_vertices and from a mean degree only", "[maxcut]") {
  kspin::maxcut::BreakoutParameters p;
  CHECK(p.uses_tabu_descent(800, 11.7));   // G14
  CHECK(p.uses_tabu_descent(9999, 4.9));   // G60-like
  CHECK_FALSE(p.uses_tabu_descent(10000, 11.7));
  CHECK_FALSE(p.uses_tabu_descent(800, 4.0));  // a 4-regular torus of any size
  CHECK_FALSE(p.uses_tabu_descent(7000, 4.0));
  p.tabu_descent_min_mean_degree = 0;
  CHECK(p.uses_tabu_descent(7000, 4.0));
  p.tabu_descent_below_vertices = 0;
  CHECK_FALSE(p.uses_tabu_descent(5, 20.0));
  CHECK_FALSE(kspin::maxcut::BreakoutParameters::benlic_hao_2013().uses_tabu_descent(5, 20.0));
  p.tabu_descent_below_vertices = -1;
  REQUIRE_INVALID(p.validate(), "BreakoutParameters", "tabu_descent_below_vertices must be >= 0");
  p.tabu_descent_below_vertices = 10000;
  p.tabu_descent_min_mean_degree = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_INVALID(p.validate(), "BreakoutParameters", "tabu_descent_min_mean_degree must be finite and >= 0");
  p.tabu_descent_min_mean_degree = -1;
  REQUIRE_INVALID(p.validate(), "BreakoutParameters", "tabu_descent_min_mean_degree must be finite and >= 0");
}
