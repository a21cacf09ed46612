// Tests for kspin/tnco/tree.hpp: a tree gives back its path and cost; subtree reconfiguration
// never loses and reaches the optimum with a full window; simulated annealing keeps its best
// tree; the large-neighbourhood search in its focused and Metropolis forms and the local
// (TreeSA) annealing keep the tree valid and recounting to the cost it reports, the
// neighbourhood search ends no worse than it started, the annealing (then reconfiguration) finds
// the tensor train's optimum from a random tree and never widens a tree past its size limit,
// the same seed gives the same tree, and bad parameters are refused by name.
#include "support/helpers.hpp"
#include "tnco/support.hpp"

#include "kspin/tnco/cost.hpp"
#include "kspin/tnco/generators.hpp"
#include "kspin/tnco/greedy.hpp"
#include "kspin/tnco/optimal.hpp"
#include "kspin/tnco/tree.hpp"

#include <catch2/catch.hpp>

#include <limits>
#include <tuple>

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

TEST_CASE("the neighbourhood search is deterministic for a seed", "[tnco][tree]") {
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
  CHECK(run(focused, 5) != run(focused, 6));
}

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
    tree.reconfigure({std::min<Index>(12, tensors), 3}, Objective::flops, no_stop);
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
  tree.reconfigure({6, 2}, Objective::flops, no_stop);
  CHECK(tree.log2_flops() <= before + 1e-12);
  CHECK(contraction_cost(large, tree.ssa_path()).flops.log2() == Approx(tree.log2_flops()).epsilon(1e-12));
  // The large-neighbourhood search keeps only improvements, and its tree stays valid.
  ContractionTree searched(large, greedy_path(large));
  const double start = searched.log2_flops();
  NeighbourhoodParameters improving;
  improving.steps = 30;
  improving.frontier_size = 12;
  improving.window = 6;
  searched.neighbourhood_search(rng, improving, Objective::flops, no_stop);
  CHECK(searched.log2_flops() <= start + 1e-12);
  REQUIRE_NOTHROW(validate_ssa_path(large.tensor_count(), searched.ssa_path()));
  CHECK(contraction_cost(large, searched.ssa_path()).flops.log2() == Approx(searched.log2_flops()).epsilon(1e-12));
  improving.frontier_size = 2;
  REQUIRE_INVALID(searched.neighbourhood_search(rng, improving, Objective::flops, no_stop), "frontier_size must be >= 3");
  // Annealing returns the best tree it saw: never worse than its start.
  const double reconfigured = tree.log2_flops();
  tree.anneal(rng, {.t_start = 0.5, .t_end = 0.01, .sweeps = 20}, Objective::flops, no_stop);
  CHECK(tree.log2_flops() <= reconfigured + 1e-9);
  CHECK(contraction_cost(large, tree.ssa_path()).flops.log2() == Approx(tree.log2_flops()).epsilon(1e-12));
}

TEST_CASE("reconfiguration and annealing parameters are validated with the field's name", "[tnco][tree]") {
  REQUIRE_NOTHROW(ReconfigureParameters{}.validate());
  REQUIRE_INVALID((ReconfigureParameters{.subtree_size = 17}.validate()), "ReconfigureParameters: subtree_size must lie in [2, 16]");
  REQUIRE_INVALID((ReconfigureParameters{.max_passes = -1}.validate()), "ReconfigureParameters: max_passes must be >= 0");
  REQUIRE_NOTHROW(AnnealParameters{}.validate());
  REQUIRE_INVALID((AnnealParameters{.t_start = 0.1, .t_end = 0.2}.validate()),
                  "AnnealParameters: t_start and t_end must satisfy 0 < t_end <= t_start (finite)");
  REQUIRE_INVALID((AnnealParameters{.sweeps = -1}.validate()), "AnnealParameters: sweeps must be >= 0");
  Rng rng(3);
  const Network network = test::random_network(rng, 8, 4, 3);
  ContractionTree tree(network, greedy_path(network));
  REQUIRE_INVALID(tree.reconfigure({1, 1}, Objective::flops, no_stop),
                  "ContractionTree::reconfigure: parameters: ReconfigureParameters: subtree_size must lie in [2, 16]");
  REQUIRE_INVALID(tree.anneal(rng, {.t_end = 0}, Objective::flops, no_stop),
                  "ContractionTree::anneal: parameters: AnnealParameters: t_start and t_end");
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

namespace {
LocalAnnealParameters short_schedule() {
  LocalAnnealParameters parameters;
  parameters.levels = 60;
  parameters.sweeps = 10;
  return parameters;
}
}  // namespace

TEST_CASE("local annealing ends near the tensor train's optimum from random trees", "[tnco][tree]") {
  // The train's optimum is N+1 bits to O(2^(-N/2)) (bench/README, Table 10); a random tree of
  // 24 cores is far above it.
  const Index cores = 24;
  const Network train = tensor_train(cores);
  Rng paths(41);
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    ContractionTree tree(train, test::random_ssa_path(paths, cores));
    const double start = tree.log2_flops();
    Rng rng(seed);
    const std::int64_t accepted = tree.local_anneal(rng, LocalAnnealParameters{}, no_stop);  // TreeSA's schedule
    CHECK(accepted > 0);
    CHECK(start > static_cast<double>(cores + 1) + 5);
    // The walk ends near the optimum (its energy is local: within a fifth of a bit here) ...
    CHECK(tree.log2_flops() < static_cast<double>(cores + 1) + 0.2);
    CHECK(contraction_cost(train, tree.ssa_path()).flops.log2() == Approx(tree.log2_flops()).epsilon(1e-12));
    // ... and the reconfiguration that follows it in a partition trial reaches it: F is at
    // least the last step's 2^25, and absorbing cores one by one from both ends costs
    // 2^25 + 2^16 (log2 25.0028), so the optimum lies between.
    tree.reconfigure({10, 4}, Objective::flops, no_stop);
    CHECK(tree.log2_flops() >= static_cast<double>(cores + 1));
    CHECK(tree.log2_flops() <= static_cast<double>(cores + 1) + std::log2(1 + std::exp2(-9.0)) + 1e-9);
  }
}

TEST_CASE("local annealing keeps a valid tree, with hyperedges and open legs, and respects its size limit", "[tnco][tree]") {
  Rng networks(42);
  for (int trial = 0; trial < 4; ++trial) {
    Network network = test::random_network(networks, 30, 20, trial % 2 == 0 ? 2 : 3, trial);
    test::add_shared_index(network, {0, 5, 9, 17}, 2);  // a hyperedge
    Rng noise(3);
    ContractionTree tree(network, greedy_path(network, GreedyParameters{1.0, 1.0}, noise));
    const double width = tree.log2_width();
    LocalAnnealParameters limited = short_schedule();
    limited.max_log2_size = width;
    Rng rng(200 + static_cast<std::uint64_t>(trial));
    tree.local_anneal(rng, limited, no_stop);
    const SsaPath path = tree.ssa_path();
    REQUIRE_NOTHROW(validate_ssa_path(network.tensor_count(), path));
    const ContractionCost cost = contraction_cost(network, path);
    CHECK(cost.flops.log2() == Approx(tree.log2_flops()).epsilon(1e-12));
    CHECK(cost.log2_width <= width + 1e-9);
  }
}

TEST_CASE("local annealing on bit sets walks as the general path does, to the bit", "[tnco][tree]") {
  Rng networks(44);
  for (int trial = 0; trial < 6; ++trial) {
    // Dimensions all 2 (the bit-count shortcut), 2..3 and 2..4 (weights summed), open legs on
    // some; 70 indices and more span two words.
    const Network network = test::random_network(networks, 40 + 10 * trial, 35, 2 + trial % 3, trial % 2 == 0 ? 0 : 3);
    Rng noise(static_cast<std::uint64_t>(trial));
    const SsaPath start = greedy_path(network, GreedyParameters{1.0, 1.0}, noise);
    auto run = [&](bool bit_sets, double max_log2_size) {
      ContractionTree tree(network, start);
      LocalAnnealParameters parameters = short_schedule();
      parameters.bit_sets = bit_sets;
      parameters.max_log2_size = max_log2_size;
      Rng rng(300 + static_cast<std::uint64_t>(trial));
      const std::int64_t accepted = tree.local_anneal(rng, parameters, no_stop);
      return std::make_tuple(tree.ssa_path().steps, accepted, tree.log2_flops(), tree.log2_width());
    };
    const double width = ContractionTree(network, start).log2_width();
    for (const double limit : {std::numeric_limits<double>::infinity(), width}) {
      const auto fast = run(true, limit);
      const auto general = run(false, limit);
      CHECK(std::get<0>(fast) == std::get<0>(general));
      CHECK(std::get<1>(fast) == std::get<1>(general));
      CHECK(std::get<1>(fast) > 0);
      CHECK(std::get<2>(fast) == std::get<2>(general));
      CHECK(std::get<3>(fast) == std::get<3>(general));
      CHECK(std::get<3>(fast) <= limit);
    }
  }
}

TEST_CASE("local annealing with dimensions of 1 and a soft width penalty walks the same on bit sets and lists",
          "[tnco][tree]") {
  // anneal_while_slicing's walk: every fifth index sliced (dimension 1, weight 0: the bit count
  // skips it), the width above a target paid for in dE rather than refused.
  Rng networks(46);
  for (int trial = 0; trial < 6; ++trial) {
    Network network = test::random_network(networks, 40 + 8 * trial, 35, 2 + trial % 2, trial % 2 == 0 ? 0 : 3);
    for (Index i = 0; i < network.index_count(); i += 5) network.dimensions[static_cast<std::size_t>(i)] = 1;
    Rng noise(static_cast<std::uint64_t>(trial));
    const SsaPath start = greedy_path(network, GreedyParameters{1.0, 1.0}, noise);
    const double width = ContractionTree(network, start).log2_width();
    auto run = [&](bool bit_sets, double weight) {
      ContractionTree tree(network, start);
      LocalAnnealParameters parameters = short_schedule();
      parameters.bit_sets = bit_sets;
      parameters.width_target = width - 3;
      parameters.width_weight = weight;
      Rng rng(500 + static_cast<std::uint64_t>(trial));
      const std::int64_t accepted = tree.local_anneal(rng, parameters, no_stop);
      double excess = 0;  // the penalty's energy: the log2 units above the target, summed over the intermediates
      for (Index id = tree.leaf_count(); id < 2 * tree.leaf_count() - 1; ++id) excess += std::max(0.0, tree.log2_size(id) - (width - 3));
      return std::make_tuple(tree.ssa_path().steps, accepted, tree.log2_flops(), tree.log2_width(), excess);
    };
    for (const double weight : {0.0, 0.5, 50.0}) {
      INFO("trial " << trial << ", weight " << weight);
      const auto fast = run(true, weight);
      const auto general = run(false, weight);
      CHECK(std::get<0>(fast) == std::get<0>(general));
      CHECK(std::get<1>(fast) == std::get<1>(general));
      CHECK(std::get<2>(fast) == std::get<2>(general));
      CHECK(std::get<3>(fast) == std::get<3>(general));
      CHECK(std::get<4>(fast) == std::get<4>(general));
      REQUIRE_NOTHROW(validate_ssa_path(network.tensor_count(), SsaPath{std::get<0>(fast)}));
      CHECK(contraction_cost(network, SsaPath{std::get<0>(fast)}).flops.log2() == Approx(std::get<2>(fast)).epsilon(1e-12));
    }
  }
  // Where flops and width disagree the penalty decides: the chain A (2 x 4), B (4 x 64),
  // C (64 x 4) with output p s. (AB)C costs 2*4*64 + 2*64*4 = 1024 with a 2 x 64 intermediate
  // (log2 7), A(BC) costs 4*64*4 + 2*4*4 = 1056 with a 4 x 4 one (log2 4). Nearly frozen
  // (beta 1000), the walk keeps the cheaper tree without a penalty and the narrow one with it.
  const Network chain{{{0, 1}, {1, 2}, {2, 3}}, {2, 4, 64, 4}, {0, 3}, {}};
  for (const bool bit_sets : {true, false}) {
    for (const SsaPath& start : {SsaPath{{{0, 1}, {3, 2}}}, SsaPath{{{1, 2}, {0, 3}}}}) {
      auto anneal = [&](double weight) {
        ContractionTree tree(chain, start);
        LocalAnnealParameters parameters{.levels = 2, .sweeps = 20, .beta_start = 1000, .beta_end = 1000};
        parameters.bit_sets = bit_sets;
        parameters.width_target = 4;
        parameters.width_weight = weight;
        Rng rng(7);
        tree.local_anneal(rng, parameters, no_stop);
        return std::make_pair(tree.log2_width(), tree.log2_flops());
      };
      CHECK(anneal(0.0).first == 7.0);
      CHECK(anneal(0.0).second == Approx(10.0));
      CHECK(anneal(1.0).first == 4.0);
      CHECK(anneal(1.0).second == Approx(std::log2(1056.0)));
    }
  }
  LocalAnnealParameters bad;
  bad.width_weight = -1;
  REQUIRE_INVALID(bad.validate(), "width_weight must be finite and >= 0");
  bad.width_weight = 1;
  bad.width_target = std::nan("");
  REQUIRE_INVALID(bad.validate(), "width_target must be >= 0 (or infinite)");
}

TEST_CASE("local annealing leaves the bit sets for the index lists where they would take too much memory", "[tnco][tree]") {
  // m20-sized: 761 nodes x 12 words. A 12000-core train: 23999 nodes x 375 words, 72 MB.
  Rng networks(45);
  const Network small = test::random_network(networks, 381, 373, 2);
  CHECK(ContractionTree(small, greedy_path(small)).bit_set_bytes() == 761 * 12 * 8);
  const Network train = tensor_train(12000);
  ContractionTree tree(train, greedy_path(train));
  CHECK(tree.bit_set_bytes() == std::size_t{23999} * 375 * 8);
  CHECK(tree.bit_set_bytes() > ContractionTree::max_bit_set_bytes);
  // The anneal still runs (on the lists) and recounts to its cost.
  Rng rng(3);
  CHECK(tree.local_anneal(rng, LocalAnnealParameters{.levels = 2, .sweeps = 1}, no_stop) > 0);
  CHECK(contraction_cost(train, tree.ssa_path()).flops.log2() == Approx(tree.log2_flops()).epsilon(1e-12));
}

TEST_CASE("local annealing is deterministic for a seed, stops when asked, and validates its parameters", "[tnco][tree]") {
  Rng networks(43);
  const Network network = test::random_network(networks, 40, 30, 2, 1);
  auto run = [&](std::uint64_t seed) {
    ContractionTree tree(network, greedy_path(network));
    Rng rng(seed);
    tree.local_anneal(rng, short_schedule(), no_stop);
    return tree.ssa_path().steps;
  };
  CHECK(run(5) == run(5));
  CHECK(run(5) != run(6));
  // A stop asked at once leaves the tree as it was.
  ContractionTree tree(network, greedy_path(network));
  const auto before = tree.ssa_path().steps;
  Rng rng(1);
  CHECK(tree.local_anneal(rng, short_schedule(), [] { return true; }) == 0);
  CHECK(tree.ssa_path().steps == before);
  // sweeps = 0 is no annealing.
  LocalAnnealParameters none = short_schedule();
  none.sweeps = 0;
  CHECK(tree.local_anneal(rng, none, no_stop) == 0);

  LocalAnnealParameters parameters;
  REQUIRE_NOTHROW(parameters.validate());
  parameters.levels = 0;
  REQUIRE_INVALID(parameters.validate(), "LocalAnnealParameters: levels must be >= 1");
  parameters = {};
  parameters.sweeps = -1;
  REQUIRE_INVALID(parameters.validate(), "LocalAnnealParameters: sweeps must be >= 0");
  parameters = {};
  parameters.beta_start = 20;
  REQUIRE_INVALID(parameters.validate(), "LocalAnnealParameters: beta_start and beta_end must satisfy 0 < beta_start <= beta_end");
  parameters = {};
  parameters.beta_end = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_INVALID(parameters.validate(), "beta_start and beta_end must satisfy");
  parameters = {};
  parameters.max_log2_size = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_INVALID(parameters.validate(), "LocalAnnealParameters: max_log2_size must be > 0");
  parameters = {};
  parameters.beta_start = 0;
  REQUIRE_INVALID(tree.local_anneal(rng, parameters, no_stop),
                  "ContractionTree::local_anneal: parameters: LocalAnnealParameters: beta_start and beta_end");
}
