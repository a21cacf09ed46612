// Tests for kspin/tnco/tree.hpp and partition.hpp: trees round-trip, refinements never lose,
// bisections respect the balance bound, and every trial returns a valid path, seed by seed.
#include "support/helpers.hpp"
#include "tnco/support.hpp"

#include "kspin/tnco/greedy.hpp"
#include "kspin/tnco/optimal.hpp"
#include "kspin/tnco/partition.hpp"
#include "kspin/tnco/tree.hpp"

#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::tnco;

namespace {
const auto never = [] { return false; };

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

TEST_CASE("a contraction tree gives back its path and its cost", "[tnco][tree]") {
  Rng rng(21);
  for (int trial = 0; trial < 10; ++trial) {
    const Network network = test::random_network(rng, 12, 8, 4, 3);
    GreedyParameters noisy;
    noisy.temperature = 0.5;
    const SsaPath path = greedy_path(network, noisy, rng);
    const ContractionTree tree(network, path);
    const SsaPath again = tree.ssa_path();
    REQUIRE_NOTHROW(validate_ssa_path(network.tensor_count(), again));
    const ContractionCost cost = contraction_cost(network, path);
    CHECK(contraction_cost(network, again).flops.to_double() == Approx(cost.flops.to_double()).epsilon(1e-12));
    CHECK(tree.log2_flops() == Approx(cost.flops.log2()).epsilon(1e-12));
    CHECK(tree.log2_width() == Approx(cost.log2_width));
  }
}

TEST_CASE("subtree reconfiguration never loses and reaches the optimum with a full window", "[tnco][tree]") {
  Rng rng(22);
  for (int trial = 0; trial < 12; ++trial) {
    const Index tensors = 5 + static_cast<Index>(uniform_index(rng, 5));  // 5..9
    const Network network = test::random_network(rng, tensors, 5, 4, 2);
    GreedyParameters noisy;
    noisy.temperature = 1.0;
    const SsaPath start = greedy_path(network, noisy, rng);
    ContractionTree tree(network, start);
    const double before = tree.log2_flops();
    tree.reconfigure(std::min<Index>(12, tensors), 3, Objective::flops, never);
    const SsaPath after = tree.ssa_path();
    REQUIRE_NOTHROW(validate_ssa_path(network.tensor_count(), after));
    const double optimum = contraction_cost(network, optimal_path(network)).flops.log2();
    CHECK(tree.log2_flops() <= before + 1e-12);
    CHECK(contraction_cost(network, after).flops.log2() == Approx(optimum).epsilon(1e-12));
  }
  // A small window on a larger network: valid, and no worse.
  const Network large = test::random_network(rng, 60, 50, 3, 4);
  ContractionTree tree(large, greedy_path(large));
  const double before = tree.log2_flops();
  tree.reconfigure(6, 2, Objective::flops, never);
  CHECK(tree.log2_flops() <= before + 1e-12);
  CHECK(contraction_cost(large, tree.ssa_path()).flops.log2() == Approx(tree.log2_flops()).epsilon(1e-12));
  // The large-neighbourhood search keeps only improvements, and its tree stays valid.
  ContractionTree searched(large, greedy_path(large));
  const double start = searched.log2_flops();
  searched.neighbourhood_search(rng, 30, 12, GreedyParameters{1.0, 0.1}, 6, Objective::flops, never);
  CHECK(searched.log2_flops() <= start + 1e-12);
  REQUIRE_NOTHROW(validate_ssa_path(large.tensor_count(), searched.ssa_path()));
  CHECK(contraction_cost(large, searched.ssa_path()).flops.log2() == Approx(searched.log2_flops()).epsilon(1e-12));
  REQUIRE_INVALID(searched.neighbourhood_search(rng, 1, 2, GreedyParameters{}, 6, Objective::flops, never),
                  "frontier_size must be >= 3");
  // Annealing returns the best tree it saw: never worse than its start.
  const double reconfigured = tree.log2_flops();
  tree.anneal(rng, 0.5, 0.01, 20, Objective::flops, never);
  CHECK(tree.log2_flops() <= reconfigured + 1e-9);
  CHECK(contraction_cost(large, tree.ssa_path()).flops.log2() == Approx(tree.log2_flops()).epsilon(1e-12));
}

TEST_CASE("balanced bisection finds the bridge between two cliques and respects the bound", "[tnco][partition]") {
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

TEST_CASE("partition trials return valid paths on networks with hyperedges and open legs", "[tnco][partition]") {
  Rng rng(23);
  for (int trial = 0; trial < 8; ++trial) {
    Network network = test::random_network(rng, 30 + static_cast<Index>(uniform_index(rng, 30)), 25, 4, 3);
    // A hyperedge on three tensors and an index only one tensor has (summed at its first step).
    network.dimensions.push_back(3);
    for (const Index t : {Index{1}, Index{5}, Index{9}}) network.tensors[static_cast<std::size_t>(t)].push_back(network.index_count() - 1);
    network.dimensions.push_back(2);
    network.tensors[2].push_back(network.index_count() - 1);
    for (const TreeBuilder builder : {TreeBuilder::bisection, TreeBuilder::greedy}) {
      PartitionTrialParameters parameters;
      parameters.builder = builder;
      parameters.bisection.kspin_replicas = trial % 2 == 0 ? 4 : 0;
      parameters.outside_weight = trial % 3 == 0 ? 0.5 : 0.0;
      parameters.anneal_sweeps = trial % 2;
      if (trial % 4 >= 2) parameters.local_anneal = LocalAnnealParameters{.levels = 20, .sweeps = 5};
      const SsaPath path = partition_trial(network, parameters, rng);
      REQUIRE_NOTHROW(validate_ssa_path(network.tensor_count(), path));
      CHECK(std::isfinite(contraction_cost(network, path).log10_flops()));
    }
  }
}

TEST_CASE("the partition search is seeded, the same on 1 or 2 threads, and strictly beats greedy", "[tnco][partition]") {
  // On this network of 70 tensors greedy is far from the best (every variant below beats it).
  Rng rng(24);
  const Network network = test::random_network(rng, 70, 70, 2);
  PartitionSearchParameters parameters;
  parameters.generation = 4;
  Budget budget;
  budget.trial_limit = 12;
  budget.time_limit_s = 1e9;
  budget.seed = 5;
  // Also with the neighbourhood trials focused and annealed (from the first generation on).
  PartitionSearchParameters annealed = parameters;
  annealed.exploit_after = 0;
  annealed.neighbourhood_steps = 30;
  annealed.neighbourhood_focus = 0.5;
  annealed.neighbourhood_t_start_min = 0.05;
  annealed.neighbourhood_t_start_max = 0.5;
  // And with every fresh trial annealed locally (a short schedule), or none.
  PartitionSearchParameters local = parameters;
  local.local_anneal_fraction = 1;
  local.local_anneal = LocalAnnealParameters{.levels = 30, .sweeps = 5};
  local.exploit_after = 0;
  local.reanneal_fraction = 1;
  local.reanneal_levels = 10;
  PartitionSearchParameters no_local = parameters;
  no_local.local_anneal_fraction = 0;
  no_local.reanneal_fraction = 0;
  for (const PartitionSearchParameters& searched : {parameters, annealed, local, no_local}) {
    budget.threads = 1;
    const PartitionSearchResult one = partition_search(network, searched, budget, Objective::flops);
    budget.threads = 2;
    const PartitionSearchResult two = partition_search(network, searched, budget, Objective::flops);
    CHECK(one.search.path.steps == two.search.path.steps);
    CHECK(one.search.best_trial == two.search.best_trial);
    CHECK(one.search.trials == 12);
    CHECK(one.search.status == Status::iteration_limit);
    CHECK(one.search.cost.flops < contraction_cost(network, greedy_path(network)).flops);
    CHECK(contraction_cost(network, one.search.path).flops == one.search.cost.flops);
  }

  struct Count {
    int improvements = 0;
    bool on_step(const PathProgress&) { return ++improvements >= 2; }
  } stop_at_second;
  const PartitionSearchResult stopped = partition_search(network, parameters, budget, Objective::flops, stop_at_second);
  CHECK(stopped.search.status == Status::stopped_by_callback);
  CHECK(stop_at_second.improvements == 2);
}

TEST_CASE("partition parameters are validated with the field's name", "[tnco][partition]") {
  PartitionTrialParameters trial;
  trial.subtree_size = 2;
  REQUIRE_INVALID(trial.validate(), "PartitionTrialParameters: subtree_size must be 0 or lie in [3, 12]");
  trial = {};
  trial.bisection.imbalance = 2;
  REQUIRE_INVALID(trial.validate(), "PartitionTrialParameters: bisection: BisectionParameters: imbalance must lie in [0, 1]");
  PartitionSearchParameters search;
  search.leaf_size_max = 20;
  REQUIRE_INVALID(search.validate(), "leaf_size must be a range 2 <= min <= max <= 14");
  search = {};
  search.costmod_min = 0;
  REQUIRE_INVALID(search.validate(), "PartitionSearchParameters: costmod must be a range 0 < min <= max");
  search = {};
  search.local_anneal_fraction = -0.5;
  REQUIRE_INVALID(search.validate(), "PartitionSearchParameters: local_anneal_fraction must lie in [0, 1]");
  search = {};
  search.local_anneal.sweeps = 0;
  REQUIRE_INVALID(search.validate(), "PartitionSearchParameters: local_anneal.sweeps must be >= 1");
  search = {};
  search.reanneal_beta_start = 16;
  REQUIRE_INVALID(search.validate(), "PartitionSearchParameters: reanneal_beta_start must lie in (0, local_anneal.beta_end]");
  search = {};
  search.reanneal_fraction = 2;
  REQUIRE_INVALID(search.validate(), "PartitionSearchParameters: reanneal_fraction must lie in [0, 1]");
  search = {};
  search.reanneal_levels = 0;
  REQUIRE_INVALID(search.validate(), "PartitionSearchParameters: reanneal_levels must be >= 1");
  search = {};
  search.local_anneal.beta_end = -1;
  REQUIRE_INVALID(search.validate(), "PartitionSearchParameters: local_anneal: LocalAnnealParameters: beta_start and beta_end");
  trial = {};
  trial.local_anneal.levels = 0;
  REQUIRE_INVALID(trial.validate(), "PartitionTrialParameters: local_anneal: LocalAnnealParameters: levels must be >= 1");
  search = {};
  search.neighbourhood_focus = 1.2;
  REQUIRE_INVALID(search.validate(), "PartitionSearchParameters: neighbourhood_focus must lie in [0, 1]");
  search = {};
  search.neighbourhood_t_start_min = 0;
  search.neighbourhood_t_start_max = 0;
  REQUIRE_NOTHROW(search.validate());  // 0 and 0: improvements only
  search.neighbourhood_t_start_max = 0.1;
  REQUIRE_INVALID(search.validate(), "PartitionSearchParameters: neighbourhood_t_start must be a range 0 < min <= max");
  search.neighbourhood_t_start_min = 0.2;
  REQUIRE_INVALID(search.validate(), "neighbourhood_t_start must be a range 0 < min <= max");
  search = {};
  search.neighbourhood_cooling = 0;
  REQUIRE_INVALID(search.validate(), "PartitionSearchParameters: neighbourhood_cooling must lie in (0, 1]");
  search.neighbourhood_cooling = 1.5;
  REQUIRE_INVALID(search.validate(), "neighbourhood_cooling must lie in (0, 1]");
}
