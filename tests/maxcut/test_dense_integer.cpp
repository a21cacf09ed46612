// Tests for kspin/maxcut/dense_integer.hpp: the integer matrix (its narrow type, weight scale and
// wide vertices) holds the graph's weights; its fields, gains and cut agree with the sparse state
// under random flips; its scan picks what the general scan picks; and Breakout Local Search on it
// makes the moves it makes on dense_cut.hpp's matrix, with both compiled kernel forms.
#include "maxcut/support.hpp"

#include <catch2/catch.hpp>

#include <functional>

using namespace kspin;
using namespace kspin::maxcut;

namespace {

// A graph on n vertices with edge probability p and weights from `draw`.
Graph integer_graph(Index n, double p, std::uint64_t seed, const std::function<double(Rng&)>& draw) {
  Rng rng(seed);
  Graph graph;
  graph.vertex_count = n;
  for (Index u = 0; u < n; ++u)
    for (Index v = u + 1; v < n; ++v)
      if (rng.bernoulli(p)) graph.edges.push_back({u, v, draw(rng)});
  return graph;
}

// The reduction of a Palubeckis-generator QUBO (even weights, one vertex with row sums).
Graph palubeckis_graph(Index n, int density, std::uint64_t seed) {
  PalubeckisParameters parameters;
  parameters.variable_count = n;
  parameters.density_percent = density;
  parameters.seed = static_cast<std::int64_t>(seed);
  return qubo_to_max_cut(palubeckis_qubo(parameters)).graph;
}

std::vector<SimdLevel> levels() {
  std::vector<SimdLevel> out{SimdLevel::portable};
  if (cpu_supports(SimdLevel::avx2)) out.push_back(SimdLevel::avx2);
  return out;
}

void check_weights(const Graph& graph, const DenseIntegerAdjacency& dense) {
  std::vector<double> expected(static_cast<std::size_t>(graph.vertex_count * graph.vertex_count), 0.0);
  for (const WeightedEdge& e : graph.edges)
    expected[static_cast<std::size_t>(e.u * graph.vertex_count + e.v)] =
        expected[static_cast<std::size_t>(e.v * graph.vertex_count + e.u)] = e.weight;
  for (Index u = 0; u < graph.vertex_count; ++u)
    for (Index v = 0; v < graph.vertex_count; ++v)
      REQUIRE(dense.weight(u, v) == expected[static_cast<std::size_t>(u * graph.vertex_count + v)]);
}

}  // namespace

TEST_CASE("the integer matrix takes the narrowest type, divides by the weights' gcd and keeps wide vertices apart",
          "[maxcut][dense]") {
  SECTION("weights in [-100, 100]: int8, no wide vertex") {
    const Graph graph = integer_graph(50, 0.7, 1, [](Rng& r) { return static_cast<double>(r.uniform_int(-100, 100)); });
    const DenseIntegerAdjacency dense = make_dense_integer_adjacency(graph);
    CHECK(dense.narrow_bytes == 1);
    CHECK(dense.weight_scale == 1);
    CHECK(dense.wide_vertices.empty());
    CHECK(dense.bytes() == 2500);
    check_weights(graph, dense);
  }
  SECTION("a QUBO's reduction: even weights halved into int8, the reference vertex wide") {
    const Graph graph = palubeckis_graph(120, 80, 5);
    const DenseIntegerAdjacency dense = make_dense_integer_adjacency(graph);
    CHECK(dense.narrow_bytes == 1);
    CHECK(dense.weight_scale == 2);
    REQUIRE(dense.wide_vertices == std::vector<Index>{120});
    CHECK(dense.wide_slot[120] == 0);
    CHECK(dense.bytes() == 121 * 121 + 121 * 4);
    check_weights(graph, dense);
    CHECK(dense.max_weighted_degree == make_dense_adjacency(graph).max_weighted_degree);
    CHECK(dense.total_weight == make_dense_adjacency(graph).total_weight);
    CHECK(dense.edge_count == static_cast<std::int64_t>(graph.edges.size()));
  }
  SECTION("weights up to 3000: int16; three vertices with larger weights are wide") {
    Graph graph = integer_graph(40, 0.9, 2, [](Rng& r) { return static_cast<double>(r.uniform_int(-3000, 3000) * 3 + 1); });
    for (Index v : {4, 17, 30})
      for (WeightedEdge& e : graph.edges)
        if (e.u == v || e.v == v) e.weight = 1e6 + static_cast<double>(e.u);
    const DenseIntegerAdjacency dense = make_dense_integer_adjacency(graph);
    CHECK(dense.narrow_bytes == 2);
    CHECK(dense.weight_scale == 1);
    CHECK(dense.wide_vertices == std::vector<Index>{4, 17, 30});
    check_weights(graph, dense);
  }
  SECTION("large weights everywhere: int32, no wide vertex") {
    const Graph graph = integer_graph(40, 0.9, 3, [](Rng& r) { return static_cast<double>(r.uniform_int(-200000, 200000)); });
    const DenseIntegerAdjacency dense = make_dense_integer_adjacency(graph);
    CHECK(dense.narrow_bytes == 4);
    CHECK(dense.wide_vertices.empty());
    check_weights(graph, dense);
  }
  SECTION("no edges") {
    Graph graph;
    graph.vertex_count = 3;
    const DenseIntegerAdjacency dense = make_dense_integer_adjacency(graph);
    CHECK(dense.weight_scale == 1);
    CHECK(dense.weight(0, 2) == 0);
  }
}

TEST_CASE("the integer matrix refuses real weights, huge degrees and the graphs make_adjacency refuses", "[maxcut][dense]") {
  Graph graph;
  graph.vertex_count = 3;
  graph.edges = {{0, 1, 1.5}};
  CHECK_FALSE(dense_integer_eligible(graph));
  REQUIRE_INVALID(make_dense_integer_adjacency(graph), "needs integer weights whose weighted degrees are at most 2^30 - 1");
  graph.edges = {{0, 1, 6e8}, {1, 2, 6e8}};  // vertex 1: 1.2e9 > 2^30
  CHECK_FALSE(dense_integer_eligible(graph));
  REQUIRE_INVALID(make_dense_integer_adjacency(graph), "at most 2^30 - 1");
  graph.edges = {{0, 1, 1073741824.0}, {1, 2, 1.0}};  // exactly 2^30: twice it would overflow an int32
  CHECK_FALSE(dense_integer_eligible(graph));
  graph.edges = {{0, 1, 1073741822.0}, {1, 2, 1.0}};  // vertex 1: 2^30 - 1
  CHECK(dense_integer_eligible(graph));
  graph.edges = {{0, 1, 6e8}, {0, 2, -4e8}};  // vertex 0: 1e9 < 2^30
  CHECK(dense_integer_eligible(graph));
  CHECK(make_dense_integer_adjacency(graph).narrow_bytes == 1);  // 2e8 times {3, -2}
  graph.edges = {{0, 1, 1.0}, {1, 0, 2.0}};
  REQUIRE_INVALID(make_dense_integer_adjacency(graph), "edges[1] duplicates edges[0]");
  graph.edges = {{0, 3, 1.0}};
  CHECK_FALSE(dense_integer_eligible(graph));
  REQUIRE_INVALID(make_dense_integer_adjacency(graph), "edges[0] has a vertex id outside");
  graph.edges = {{0, 1, std::numeric_limits<double>::quiet_NaN()}};
  REQUIRE_INVALID(make_dense_integer_adjacency(graph), "edges[0] has a NaN or Inf weight");
  graph.vertex_count = 0;
  graph.edges.clear();
  REQUIRE_INVALID(make_dense_integer_adjacency(graph), "the graph has no vertices");
}

TEST_CASE("integer dense flips keep the gains and the cut those of the sparse state, with each kernel form",
          "[maxcut][dense]") {
  std::vector<Graph> graphs;
  graphs.push_back(palubeckis_graph(76, 100, 3));  // int8, a wide vertex, n + 1 = 77: a scalar tail
  graphs.push_back(integer_graph(130, 0.5, 4, [](Rng& r) { return static_cast<double>(r.uniform_int(-30000, 30000)); }));
  graphs.push_back(integer_graph(33, 0.8, 5, [](Rng& r) { return static_cast<double>(r.uniform_int(-4, 4) * 100000); }));
  graphs.push_back(testing::random_graph(64, 0.3, 6, testing::Weights::small_integers));
  for (const Graph& graph : graphs) {
    const Index n = graph.vertex_count;
    const Adjacency adjacency = make_adjacency(graph);
    const DenseIntegerAdjacency dense = make_dense_integer_adjacency(graph);
    for (const SimdLevel level : levels()) {
      INFO("n = " << n << ", " << dense.narrow_bytes << "-byte weights, " << to_string(level));
      CutState sparse_state(adjacency);
      DenseIntegerCutState state(dense, level);
      CHECK(state.simd_level() == level);
      const Spins start = testing::random_spins(n, 5);
      sparse_state.assign(start);
      state.assign(start);
      REQUIRE(state.cut() == sparse_state.cut());
      Rng rng(17);
      for (int step = 0; step < 300; ++step) {
        const auto v = static_cast<Index>(rng.uniform_index(static_cast<std::uint64_t>(n)));
        sparse_state.flip(v);
        if (step % 2 == 0) {
          state.flip(v);
        } else {
          std::vector<double> before(static_cast<std::size_t>(n));
          for (Index u = 0; u < n; ++u) before[u] = state.gain(u);
          std::vector<int> seen(static_cast<std::size_t>(n), 0);
          state.flip(v, [&](Index u, double old_gain, double new_gain) {
            ++seen[u];
            CHECK(old_gain == before[u]);
            CHECK(new_gain == state.gain(u));
          });
          for (Index u = 0; u < n; ++u) CHECK(seen[u] == (u == v || dense.weight(u, v) != 0 ? 1 : 0));
        }
        REQUIRE(state.spins() == sparse_state.spins());
        for (Index u = 0; u < n; ++u) REQUIRE(state.gain(u) == sparse_state.gain(u));
        REQUIRE(state.cut() == sparse_state.cut());
      }
      CHECK(state.cut() == cut_value(graph, state.spins()));
    }
  }
  const Graph graph = testing::random_graph(5, 1.0, 1, testing::Weights::unit);
  const DenseIntegerAdjacency dense = make_dense_integer_adjacency(graph);
  DenseIntegerCutState state(dense);
  REQUIRE_INVALID(state.assign(Spins{1, 1}), "spins has 2 entries, the graph has 5 vertices");
  REQUIRE_INVALID(state.assign(Spins{1, 1, 0, 1, 1}), "spins[2] must be -1 or +1");
}

TEST_CASE("the integer scan's choices are the general scan's", "[maxcut][dense][search]") {
  for (const Index n : {1, 7, 64, 65, 200}) {
    const Graph graph = palubeckis_graph(n, 70, static_cast<std::uint64_t>(n) + 10);
    const DenseIntegerAdjacency dense = make_dense_integer_adjacency(graph);
    const Index vertices = n + 1;
    for (const SimdLevel level : levels()) {
      INFO("n = " << vertices << ", " << to_string(level));
      DenseIntegerCutState state(dense, level);
      state.assign(testing::random_spins(vertices, 9));
      ScanGainIndex<DenseIntegerCutState> index(state, 0, 0);
      Rng rng(static_cast<std::uint64_t>(n) + 1);
      int found = 0;
      for (int trial = 0; trial < 300; ++trial) {
        std::vector<std::int32_t> tabu_until(static_cast<std::size_t>(vertices));
        for (std::int32_t& t : tabu_until) t = static_cast<std::int32_t>(rng.uniform_int(0, 20));
        const auto iteration = static_cast<std::int32_t>(rng.uniform_int(0, 20));
        // Aspiration and tolerance in the graph's units, not multiples of its weight scale 2.
        const double aspiration = static_cast<double>(rng.uniform_int(-300, 300)) + 0.5;
        const double tolerance = rng.bernoulli(0.5) ? 0.5 : 3.0;
        for (const bool non_improving : {true, false}) {
          const Index expected = index.best([&](Index u, double gain) {
            return tabu_until[u] <= iteration || gain > aspiration || (non_improving && !(gain > tolerance));
          });
          REQUIRE(index.best_under_tabu(tabu_until.data(), iteration, aspiration, tolerance, non_improving) == expected);
          found += expected >= 0 ? 1 : 0;
        }
        const Index top = index.top_vertex();
        for (Index u = 0; u < vertices; ++u) REQUIRE((u < top ? state.gain(u) < state.gain(top) : state.gain(u) <= state.gain(top)));
        CHECK(index.top_gain() == state.gain(top));
        state.flip(static_cast<Index>(rng.uniform_index(static_cast<std::uint64_t>(vertices))));
      }
      CHECK(found > 0);
      const std::vector<std::int32_t> all_tabu(static_cast<std::size_t>(vertices), 1 << 30);
      CHECK(index.best_under_tabu(all_tabu.data(), 0, 1e18, 0.5, false) == -1);
      CHECK(index.best_under_tabu(all_tabu.data(), 0, -std::numeric_limits<double>::infinity(), 0.5, false) ==
            index.top_vertex());
    }
  }
}

TEST_CASE("Breakout Local Search makes the same moves on the integer matrix as on the float one", "[maxcut][dense][search]") {
  for (const Index n : {20, 90}) {
    const Graph graph = palubeckis_graph(n, 90, static_cast<std::uint64_t>(n));
    const DenseAdjacency floats = make_dense_adjacency(graph);
    const DenseIntegerAdjacency integers = make_dense_integer_adjacency(graph);
    BreakoutLimits budget;
    budget.move_limit = 30000;
    DenseCutState reference(floats);
    reference.assign(testing::random_spins(n + 1, 4));
    one_flip_local_search(reference, 1);
    const Spins start = reference.spins();
    const BreakoutOutcome expected = breakout_local_search(
        reference, BreakoutParameters{}, 8, budget, [] { return false; }, [](double, const Spins&) {});
    for (const SimdLevel level : levels()) {
      INFO("n = " << n + 1 << ", " << to_string(level));
      DenseIntegerCutState state(integers, level);
      state.assign(testing::random_spins(n + 1, 4));
      one_flip_local_search(state, 1);
      REQUIRE(state.spins() == start);
      std::vector<double> improvements;
      const BreakoutOutcome outcome = breakout_local_search(
          state, BreakoutParameters{}, 8, budget, [] { return false; },
          [&](double cut, const Spins& spins) {
            improvements.push_back(cut);
            CHECK(cut == cut_value(graph, spins));
          });
      CHECK(outcome.moves == expected.moves);
      CHECK(outcome.local_optima == expected.local_optima);
      CHECK(outcome.best_cut == expected.best_cut);
      CHECK(outcome.best_spins == expected.best_spins);
      CHECK(state.spins() == reference.spins());
      CHECK(!improvements.empty());
      if (n == 20) CHECK(outcome.best_cut == testing::brute_force_max_cut(graph));
    }
  }
}

TEST_CASE("an integer tabu list moves its base and keeps its answers past 2^31 moves", "[maxcut][search]") {
  maxcut::detail::TabuList<std::int32_t> narrow(4);
  maxcut::detail::TabuList<double> wide(4);
  Rng rng(3);
  std::int64_t iteration = 0;
  for (int step = 0; step < 2000; ++step) {
    iteration += static_cast<std::int64_t>(rng.uniform_int(1, 3)) << 22;  // ~2^23 moves a step: 2^34 in all
    const auto v = static_cast<Index>(rng.uniform_index(4));
    const auto tenure = static_cast<std::int64_t>(rng.uniform_int(0, 1 << 23));
    narrow.forbid(v, iteration, tenure);
    wide.forbid(v, iteration, tenure);
    const std::int64_t probe = iteration + static_cast<std::int64_t>(rng.uniform_int(0, 1 << 23));
    const std::int32_t now = narrow.now(probe);
    for (Index u = 0; u < 4; ++u) {
      REQUIRE(narrow.allows(u, probe) == wide.allows(u, probe));
      REQUIRE((narrow.data()[u] <= now) == wide.allows(u, probe));
      REQUIRE(narrow.data()[u] >= 0);
    }
  }
  CHECK(iteration > (std::int64_t(1) << 33));
}
