// Tests for kspin/tnco/partition.hpp: the knobs are drawn in their documented order and mapped
// onto their ranges, every trial returns a valid path, and the search is seeded, the same on any
// thread count, and better than greedy.
#include "support/helpers.hpp"
#include "tnco/support.hpp"

#include "kspin/tnco/greedy.hpp"
#include "kspin/tnco/optimal.hpp"
#include "kspin/tnco/partition.hpp"
#include "kspin/tnco/tree.hpp"

#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::tnco;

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

namespace {

// On this network of 70 tensors greedy is far from the best (every variant below beats it).
Network partition_test_network() {
  Rng rng(24);
  return test::random_network(rng, 70, 70, 2);
}

Budget twelve_trials(int threads) {
  Budget budget;
  budget.trial_limit = 12;
  budget.time_limit_s = 1e9;
  budget.seed = 5;
  budget.threads = threads;
  return budget;
}

PartitionSearchParameters four_generations() {
  PartitionSearchParameters parameters;
  parameters.generation = 4;
  return parameters;
}

// Seeded, the same on 1 or 2 threads, 12 trials, strictly better than greedy, cost recounted.
void check_seeded_and_better_than_greedy(const PartitionSearchParameters& searched) {
  const Network network = partition_test_network();
  const PartitionSearchResult one = partition_search(network, searched, twelve_trials(1), Objective::flops);
  const PartitionSearchResult two = partition_search(network, searched, twelve_trials(2), Objective::flops);
  CHECK(one.search.path.steps == two.search.path.steps);
  CHECK(one.search.best_trial == two.search.best_trial);
  CHECK(one.search.trials == 12);
  CHECK(one.search.status == Status::iteration_limit);
  CHECK(one.search.cost.flops < contraction_cost(network, greedy_path(network)).flops);
  CHECK(contraction_cost(network, one.search.path).flops == one.search.cost.flops);
}

}  // namespace

// Four test cases, not one loop, so that ctest runs them side by side (under the sanitizers each
// takes about 12 s).
TEST_CASE("the partition search is seeded, the same on 1 or 2 threads, and strictly beats greedy", "[tnco][partition]") {
  check_seeded_and_better_than_greedy(four_generations());
}

TEST_CASE("the partition search with focused, annealed neighbourhood trials: seeded, thread-independent, beats greedy", "[tnco][partition]") {
  PartitionSearchParameters annealed = four_generations();  // from the first generation on
  annealed.exploit_after = 0;
  annealed.neighbourhood_steps = 30;
  annealed.neighbourhood_focus = 0.5;
  annealed.neighbourhood_t_start_min = 0.05;
  annealed.neighbourhood_t_start_max = 0.5;
  check_seeded_and_better_than_greedy(annealed);
}

TEST_CASE("the partition search with every fresh trial annealed locally: seeded, thread-independent, beats greedy", "[tnco][partition]") {
  PartitionSearchParameters local = four_generations();  // a short schedule
  local.local_anneal_fraction = 1;
  local.local_anneal = LocalAnnealParameters{.levels = 30, .sweeps = 5};
  local.exploit_after = 0;
  local.reanneal_fraction = 1;
  local.reanneal_levels = 10;
  check_seeded_and_better_than_greedy(local);
}

TEST_CASE("the partition search without local annealing: seeded, thread-independent, beats greedy", "[tnco][partition]") {
  PartitionSearchParameters no_local = four_generations();
  no_local.local_anneal_fraction = 0;
  no_local.reanneal_fraction = 0;
  check_seeded_and_better_than_greedy(no_local);
}

TEST_CASE("the partition search stops when on_step asks it to", "[tnco][partition]") {
  const Network network = partition_test_network();
  const PartitionSearchParameters parameters = four_generations();
  const Budget budget = twelve_trials(2);
  struct Count {
    int improvements = 0;
    bool on_step(const PathProgress&) { return ++improvements >= 2; }
  } stop_at_second;
  const PartitionSearchResult stopped = partition_search(network, parameters, budget, Objective::flops, stop_at_second);
  CHECK(stopped.search.status == Status::stopped_by_callback);
  CHECK(stop_at_second.improvements == 2);
}

TEST_CASE("partition knobs are drawn in their order and mapped onto their ranges", "[tnco][partition]") {
  Rng rng(5), same(5);
  const PartitionKnobs knobs = uniform_knobs(rng);
  for (const double knob : {knobs.builder, knobs.imbalance, knobs.leaf_size, knobs.balance_weight, knobs.kspin_starts,
                            knobs.costmod, knobs.temperature, knobs.subtree_size, knobs.neighbourhood_t_start,
                            knobs.local_anneal})
    CHECK(knob == uniform01(same));
  // Perturbed knobs stay in [0, 1); the categorical ones are mostly the parent's.
  int kept = 0;
  for (int draw = 0; draw < 200; ++draw) {
    PartitionKnobs child = perturbed_knobs(knobs, rng);
    child.for_each([](double& knob) { CHECK((knob >= 0 && knob < 1)); });
    kept += child.builder == knobs.builder;
    CHECK(child.costmod != knobs.costmod);
  }
  CHECK(kept >= 160);
  CHECK(kept < 200);

  const PartitionSearchParameters search;
  PartitionKnobs low;  // every knob 0: the bottom of each range, and the categorical "below" choices
  PartitionTrialParameters p = knob_parameters(search, low);
  CHECK(p.builder == TreeBuilder::bisection);
  CHECK(p.bisection.imbalance == Approx(search.imbalance_min));
  CHECK(p.leaf_size == search.leaf_size_min);
  CHECK(p.bisection.kspin_replicas > 0);
  CHECK(p.greedy.costmod == Approx(search.costmod_min));
  CHECK(p.subtree_size == search.subtree_size_min);
  CHECK(p.local_anneal.sweeps == search.local_anneal.sweeps);
  PartitionKnobs high;
  high.for_each([](double& knob) { knob = 1.0 - 1e-12; });
  p = knob_parameters(search, high);
  CHECK(p.builder == TreeBuilder::greedy);
  CHECK(p.bisection.imbalance == Approx(search.imbalance_max));
  CHECK(p.leaf_size == search.leaf_size_max);
  CHECK(p.bisection.kspin_replicas == 0);
  CHECK(p.greedy.temperature == Approx(search.temperature_max));
  CHECK(p.subtree_size == search.subtree_size_max);
  CHECK(p.local_anneal.sweeps == 0);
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
