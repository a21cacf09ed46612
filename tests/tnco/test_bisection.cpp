// Tests for kspin/tnco/bisection.hpp: the balanced bisection finds a known min-cut with K-spin
// replicas and with random starts, respects the balance bound, follows the pull, and FM
// refinement alone repairs a bad balanced split.
#include "support/helpers.hpp"
#include "tnco/support.hpp"

#include "kspin/tnco/bisection.hpp"
#include "kspin/tnco/network.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace kspin;
using namespace kspin::tnco;

namespace {
// Two cliques of `size` tensors joined by one index: the balanced min-cut is that index.
Network two_cliques(Index size) {
  Network network;
  network.tensors.resize(static_cast<std::size_t>(2 * size));
  auto join = [&](Index a, Index b) {
    network.tensors[static_cast<std::size_t>(a)].push_back(network.index_count());
    network.tensors[static_cast<std::size_t>(b)].push_back(network.index_count());
    network.dimensions.push_back(2);
  };
  for (Index side = 0; side < 2; ++side)
    for (Index a = 0; a < size; ++a)
      for (Index b = a + 1; b < size; ++b) join(side * size + a, side * size + b);
  join(0, size);
  return network;
}

BisectionGraph tensor_graph(const Network& network) {
  std::vector<WeightedEdge> edges;
  std::vector<std::vector<Index>> carriers(network.dimensions.size());
  for (Index t = 0; t < network.tensor_count(); ++t)
    for (const Index i : network.tensors[static_cast<std::size_t>(t)]) carriers[static_cast<std::size_t>(i)].push_back(t);
  for (const std::vector<Index>& c : carriers)
    if (c.size() == 2) edges.push_back({c[0], c[1], 1.0});
  return make_bisection_graph(network.tensor_count(), edges);
}
}  // namespace

TEST_CASE("balanced bisection finds the bridge between two cliques and respects the bound", "[tnco][bisection]") {
  const Network network = two_cliques(8);
  const BisectionGraph graph = tensor_graph(network);
  for (const Index replicas : {Index{0}, Index{4}}) {
    BisectionParameters parameters;
    parameters.kspin_replicas = replicas;
    parameters.imbalance = 0;
    Rng rng(3);
    const std::vector<char> side = balanced_bisection(graph, parameters, rng);
    CHECK(cut_weight(graph, side) == 1.0);
    CHECK(std::count(side.begin(), side.end(), 1) == 8);
  }
  Rng rng(4);
  const Network random = test::random_network(rng, 41, 40, 2);
  const BisectionGraph random_graph = tensor_graph(random);
  for (const double imbalance : {0.0, 0.2, 0.5}) {
    BisectionParameters parameters;
    parameters.imbalance = imbalance;
    const std::vector<char> side = balanced_bisection(random_graph, parameters, rng);
    const auto ones = std::count(side.begin(), side.end(), 1);
    const auto bound = std::max<Index>(21, static_cast<Index>(std::ceil((1 + imbalance) * 41 / 2 - 1e-9)));
    CHECK(ones <= bound);
    CHECK(41 - ones <= bound);
  }
  // A pull on vertex 0 (outside legs) moves the bridge's side: side 1 avoids the pulled vertex.
  BisectionGraph pulled = graph;
  pulled.pull.assign(16, 0.0);
  pulled.pull[0] = 3.0;
  BisectionParameters plain;
  plain.imbalance = 0;
  const std::vector<char> side = balanced_bisection(pulled, plain, rng);
  CHECK(side[0] == 0);
  CHECK(cut_weight(pulled, side) == 1.0);
  REQUIRE_INVALID(balanced_bisection(make_bisection_graph(1, {}), plain, rng), "needs at least 2 vertices");
}

TEST_CASE("FM refinement moves a balanced split of two cliques to the bridge", "[tnco][bisection]") {
  const BisectionGraph graph = tensor_graph(two_cliques(4));
  std::vector<char> side{0, 1, 0, 1, 1, 0, 1, 0};  // half of each clique on each side: cut 8 + 1
  REQUIRE(cut_weight(graph, side) == 9.0);
  tnco::detail::fm_refine(graph, side, 4, 6);
  CHECK(cut_weight(graph, side) == 1.0);
  CHECK(std::count(side.begin(), side.end(), 1) == 4);
  CHECK(std::count(side.begin(), side.begin() + 4, side[0]) == 4);
}
