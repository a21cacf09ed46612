// Every optimizer's path is a valid contraction of its network: contracting small random networks
// (hyperedges, open legs, a summed private leg) along each optimizer's path gives the
// brute-force sum, and each reported cost is the path's recount.
#include "support/helpers.hpp"
#include "tnco/support.hpp"

#include "kspin/tnco/tnco.hpp"

#include <catch2/catch.hpp>

#include <complex>
#include <string>
#include <utility>

using namespace kspin;
using namespace kspin::tnco;

TEST_CASE("every optimizer's path contracts the network to the brute-force tensor", "[tnco][optimizers]") {
  Rng rng(31);
  for (int trial = 0; trial < 6; ++trial) {
    Network network = test::random_network(rng, 7 + trial % 3, 3, 3, 1 + trial % 2);
    test::add_shared_index(network, {0, 2, 4}, 2);  // a hyperedge
    network.dimensions.push_back(2);                 // a leg only tensor 1 has, summed
    network.tensors[1].push_back(network.index_count() - 1);
    const NetworkValues values = test::random_values(rng, network);
    const DenseTensor expected = contract_directly(network, values);

    Budget budget;
    budget.trial_limit = 4;
    budget.time_limit_s = 1e9;
    budget.seed = static_cast<std::uint64_t>(trial);
    PartitionSearchParameters partition;
    partition.generation = 2;
    KSpinOrderParameters kspin;
    kspin.steps = 30;
    const std::vector<std::pair<std::string, SearchResult>> results{
        {"greedy", find_path(network, Method::greedy, budget)},
        {"optimal", find_path(network, Method::optimal, budget)},
        {"random-greedy", random_greedy(network, {}, budget, Objective::flops)},
        {"partition", partition_search(network, partition, budget, Objective::flops).search},
        {"kspin", kspin_order_search(network, kspin, budget, Objective::flops)},
    };
    for (const auto& [name, result] : results) {
      INFO(name << " on network " << trial);
      REQUIRE_NOTHROW(validate_ssa_path(network.tensor_count(), result.path));
      CHECK(test::relative_difference(contract_along(network, values, result.path), expected) < 1e-10);
      CHECK(result.cost.flops == contraction_cost(network, result.path).flops);
      CHECK(result.cost.flops >= results[1].second.cost.flops);  // never below the optimum
    }
  }
}
