// Tests for kspin/tnco/tree.hpp's large-neighbourhood search in its focused and Metropolis
// forms: the tree stays valid and recounts to the cost it reports, it ends no worse than it
// started, the same seed gives the same tree, and bad parameters are refused by name. (The
// other tree tests are in test_partition.cpp.)
#include "support/helpers.hpp"
#include "tnco/support.hpp"

#include "kspin/tnco/cost.hpp"
#include "kspin/tnco/greedy.hpp"
#include "kspin/tnco/tree.hpp"

#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::tnco;

namespace {
const auto no_stop = [] { return false; };

NeighbourhoodParameters annealed_search(double focus) {
  NeighbourhoodParameters parameters;
  parameters.steps = 60;
  parameters.frontier_size = 10;
  parameters.greedy = GreedyParameters{1.0, 0.3};
  parameters.window = 6;
  parameters.focus = focus;
  parameters.t_start = 1.0;
  parameters.t_end = 0.05;
  return parameters;
}
}  // namespace

TEST_CASE("the focused, annealed neighbourhood search keeps a valid tree that recounts to its cost", "[tnco][tree]") {
  Rng networks(31);
  for (int trial = 0; trial < 4; ++trial) {
    // Dimensions 2 (the DP's table of powers) and 2..4, with open legs.
    const Network network = test::random_network(networks, 40, 30, trial % 2 == 0 ? 2 : 4, trial);
    for (const double focus : {0.0, 0.5, 1.0}) {
      ContractionTree tree(network, greedy_path(network));
      const double start = tree.log2_flops();
      Rng rng(100 + static_cast<std::uint64_t>(trial));
      tree.neighbourhood_search(rng, annealed_search(focus), Objective::flops, no_stop);
      const SsaPath path = tree.ssa_path();
      REQUIRE_NOTHROW(validate_ssa_path(network.tensor_count(), path));
      const ContractionCost cost = contraction_cost(network, path);
      CHECK(cost.flops.log2() == Approx(tree.log2_flops()).epsilon(1e-12));
      CHECK(cost.log2_width == Approx(tree.log2_width()));
      // It ends at the best tree it saw, so no_stop above its start.
      CHECK(tree.log2_flops() <= start + 1e-9);
    }
  }
  // The width objective too.
  const Network network = test::random_network(networks, 30, 25, 3, 2);
  ContractionTree tree(network, greedy_path(network));
  const double width = tree.log2_width();
  Rng rng(7);
  tree.neighbourhood_search(rng, annealed_search(0.5), Objective::width, no_stop);
  CHECK(tree.log2_width() <= width + 1e-9);
  CHECK(contraction_cost(network, tree.ssa_path()).flops.log2() == Approx(tree.log2_flops()).epsilon(1e-12));
}

TEST_CASE("the neighbourhood search is deterministic for a seed and the default form matches the positional one", "[tnco][tree]") {
  Rng networks(32);
  const Network network = test::random_network(networks, 50, 40, 2, 1);
  auto run = [&](const NeighbourhoodParameters& parameters, std::uint64_t seed) {
    ContractionTree tree(network, greedy_path(network));
    Rng rng(seed);
    const Index improvements = tree.neighbourhood_search(rng, parameters, Objective::flops, no_stop);
    return std::make_pair(tree.ssa_path().steps, improvements);
  };
  const NeighbourhoodParameters focused = annealed_search(0.7);
  CHECK(run(focused, 5) == run(focused, 5));
  // Improvements only, uniform regions: the positional overload is the same search.
  NeighbourhoodParameters plain;
  plain.steps = 40;
  plain.frontier_size = 12;
  plain.greedy = GreedyParameters{1.0, 0.1};
  plain.window = 6;
  ContractionTree tree(network, greedy_path(network));
  Rng rng(9);
  const Index improvements = tree.neighbourhood_search(rng, 40, 12, GreedyParameters{1.0, 0.1}, 6, Objective::flops, no_stop);
  CHECK(run(plain, 9) == std::make_pair(tree.ssa_path().steps, improvements));
}

TEST_CASE("neighbourhood parameters are validated with the field's name", "[tnco][tree]") {
  NeighbourhoodParameters parameters;
  REQUIRE_NOTHROW(parameters.validate());
  parameters.focus = 1.5;
  REQUIRE_INVALID(parameters.validate(), "NeighbourhoodParameters: focus must lie in [0, 1]");
  parameters = {};
  parameters.t_start = -1;
  REQUIRE_INVALID(parameters.validate(), "NeighbourhoodParameters: t_start must be finite and >= 0");
  parameters = {};
  parameters.t_start = 0.5;
  parameters.t_end = 0;
  REQUIRE_INVALID(parameters.validate(), "NeighbourhoodParameters: t_end must lie in (0, t_start] when t_start > 0");
  parameters.t_end = 0.6;
  REQUIRE_INVALID(parameters.validate(), "t_end must lie in (0, t_start]");
  parameters = {};
  parameters.window = 13;
  REQUIRE_INVALID(parameters.validate(), "NeighbourhoodParameters: window must lie in [3, 12]");
  parameters = {};
  parameters.greedy.costmod = 0;
  REQUIRE_INVALID(parameters.validate(), "NeighbourhoodParameters: greedy: GreedyParameters: costmod must be finite and > 0");
  // The search checks them first.
  Rng networks(33);
  const Network network = test::random_network(networks, 10, 5, 2);
  ContractionTree tree(network, greedy_path(network));
  Rng rng(1);
  parameters = {};
  parameters.focus = -0.1;
  REQUIRE_INVALID(tree.neighbourhood_search(rng, parameters, Objective::flops, no_stop),
                  "ContractionTree::neighbourhood_search: parameters: NeighbourhoodParameters: focus must lie in [0, 1]");
}
