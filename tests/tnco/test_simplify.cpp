// Tests of kspin/tnco/simplify.hpp on random networks (test_qsim.cpp has it on qsim circuits).
#include "support/helpers.hpp"
#include "tnco/support.hpp"

#include "kspin/tnco/contract.hpp"
#include "kspin/tnco/simplify.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace kspin;
using namespace kspin::tnco;

TEST_CASE("simplify keeps the value of random networks with hyperedges and open legs", "[tnco][simplify]") {
  Rng rng(77);
  for (int trial = 0; trial < 40; ++trial) {
    const Index tensors = 2 + static_cast<Index>(uniform_index(rng, 6));
    Network network = test::random_network(rng, tensors, static_cast<Index>(uniform_index(rng, 4)), 3,
                                           static_cast<Index>(uniform_index(rng, 3)));
    if (tensors >= 3 && rng.bernoulli(0.5)) test::add_shared_index(network, {0, 1, 2}, 2);
    if (rng.bernoulli(0.5)) test::add_shared_index(network, {0, tensors - 1}, 2);  // maybe parallel to an edge
    if (rng.bernoulli(0.3)) test::add_shared_index(network, {tensors - 1}, 3);     // a dangling summed leg
    if (rng.bernoulli(0.2)) {                                                     // a scalar tensor
      network.tensors.push_back({});
    }
    const NetworkValues values = test::random_values(rng, network);
    const DenseTensor expected = contract_directly(network, values);
    const SimplifiedNetwork simple = simplify(network, values, SimplifyOptions{rng.bernoulli(0.5)});
    CHECK(simple.report.tensors_after <= simple.report.tensors_before);
    CHECK(simple.network.output.size() == network.output.size());
    const DenseTensor got = contract_directly(simple.network, simple.values);
    REQUIRE(got.values.size() == expected.values.size());
    double error = 0, scale = 0;
    for (std::size_t k = 0; k < got.values.size(); ++k) {
      error = std::max(error, std::abs(got.values[k] - expected.values[k]));
      scale = std::max(scale, std::abs(expected.values[k]));
    }
    CHECK(error <= 1e-10 * std::max(scale, 1e-300));
  }
  Network network;
  network.tensors = {{0}};
  network.dimensions = {2};
  REQUIRE_INVALID(simplify(network, NetworkValues{TensorValues(3)}), "simplify", "tensor 0 has 3 values");
}
