// Tests for kspin/maxcut/cut.hpp: Eq. 12, the cut recount, and gains that stay exact under flips.
#include "maxcut/support.hpp"

#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::maxcut;

TEST_CASE("cut equals (total weight - H) / 2 (Eq. 12) and a recount of cut edges", "[maxcut][cut]") {
  for (const auto weights : {testing::Weights::unit, testing::Weights::small_integers, testing::Weights::reals}) {
    const Graph graph = testing::random_graph(15, 0.4, 5, weights);
    Rng rng(1);
    Spins spins(15);
    for (auto& s : spins) s = (rng() >> 63) ? 1 : -1;
    double total = 0, recount = 0, energy = 0;
    for (const WeightedEdge& e : graph.edges) {
      total += e.weight;
      energy += e.weight * spins[e.u] * spins[e.v];
      if (spins[e.u] != spins[e.v]) recount += e.weight;
    }
    CHECK(ising_energy(graph, spins) == Approx(energy).margin(1e-12));
    CHECK(cut_value(graph, spins) == Approx(recount).margin(1e-12));
    CHECK(cut_value(graph, spins) == Approx((total - ising_energy(graph, spins)) / 2).margin(1e-12));
  }
}

TEST_CASE("the adjacency lists hold every edge twice with its weight", "[maxcut][cut]") {
  const Graph graph{4, {{0, 1, 2.0}, {1, 2, -1.0}, {3, 0, 0.5}}};
  const Adjacency adjacency = make_adjacency(graph);
  CHECK(adjacency.degree(0) == 2);
  CHECK(adjacency.degree(1) == 2);
  CHECK(adjacency.degree(2) == 1);
  CHECK(adjacency.total_weight == 1.5);
  CHECK(adjacency.max_weighted_degree == 3.0);
  CHECK_FALSE(adjacency.integer_weights);
  REQUIRE_INVALID(make_adjacency(Graph{3, {{0, 1, 1.0}, {1, 0, 1.0}}}), "duplicates edges[0]");
  REQUIRE_INVALID(make_adjacency(Graph{3, {{0, 3, 1.0}}}), "outside [0, vertex_count)");
  REQUIRE_INVALID(make_adjacency(Graph{0, {}}), "the graph has no vertices");
}

TEST_CASE("incremental gains equal recomputed ones after many random flips", "[maxcut][cut]") {
  for (const auto weights : {testing::Weights::unit, testing::Weights::small_integers, testing::Weights::reals}) {
    const Graph graph = testing::random_graph(40, 0.2, 8, weights);
    const Adjacency adjacency = make_adjacency(graph);
    CutState state(adjacency);
    Rng rng(9);
    for (int flip = 1; flip <= 20000; ++flip) {
      const Index v = static_cast<Index>(rng.uniform_index(40));
      const double predicted = state.cut() + state.gain(v);
      state.flip(v);
      REQUIRE(state.cut() == Approx(predicted).margin(1e-9));
      if (flip % 1000 == 0) {
        CutState fresh(adjacency);
        fresh.assign(state.spins());
        for (Index u = 0; u < 40; ++u) REQUIRE(state.gain(u) == Approx(fresh.gain(u)).margin(1e-9));
        REQUIRE(state.cut() == Approx(cut_value(graph, state.spins())).margin(1e-9));
      }
    }
  }
}

TEST_CASE("partitions of the wrong size or with other values are rejected", "[maxcut][cut]") {
  const Graph graph{3, {{0, 1, 1.0}}};
  REQUIRE_INVALID(cut_value(graph, Spins{1, -1}), "cut_value", "spins has 2 entries", "3 vertices");
  REQUIRE_INVALID(ising_energy(graph, Spins{1, 0, 1}), "ising_energy", "spins[1] must be -1 or +1");
  const Adjacency adjacency = make_adjacency(graph);
  CutState state(adjacency);
  REQUIRE_INVALID(state.assign(Spins{1, 1, 1, 1}), "CutState::assign", "4 entries");
}
