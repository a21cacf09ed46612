// Tests for kspin/tnco/contract.hpp: pairwise contraction by hand, random networks (hyperedges,
// open legs) contracted along random paths against the brute-force sum, and the refusals.
#include "support/helpers.hpp"
#include "tnco/support.hpp"

#include "kspin/tnco/contract.hpp"

#include <catch2/catch.hpp>

#include <complex>

using namespace kspin;
using namespace kspin::tnco;

TEST_CASE("contract_pair multiplies matrices and takes Hadamard products", "[tnco][contract]") {
  const std::vector<std::int64_t> dims = {2, 3, 2};
  // A(i0 i1) = [[1 2 3] [4 5 6]], B(i1 i2) = [[1 0] [0 1] [1 1]]: A B = [[4 5] [10 11]].
  const DenseTensor a{{0, 1}, {1, 2, 3, 4, 5, 6}};
  const DenseTensor b{{1, 2}, {1, 0, 0, 1, 1, 1}};
  const DenseTensor ab = contract_pair(a, b, {0, 2}, dims);
  CHECK(ab.values == TensorValues{4, 5, 10, 11});
  // The result order is the caller's: (i2 i0) is the transpose.
  CHECK(contract_pair(a, b, {2, 0}, dims).values == TensorValues{4, 10, 5, 11});
  // Keeping the shared index i1: C(i0 i1 i2) = A(i0 i1) B(i1 i2), nothing summed.
  const DenseTensor kept = contract_pair(a, b, {0, 1, 2}, dims);
  CHECK(kept.values[1 * 6 + 2 * 2 + 1] == std::complex<double>(6.0));
  // Summing everything: sum_{i0 i1 i2} A B = 4 + 5 + 10 + 11.
  CHECK(contract_pair(a, b, {}, dims).values == TensorValues{30});
  CHECK(permute(a, {1, 0}, dims).values == TensorValues{1, 4, 2, 5, 3, 6});

  REQUIRE_INVALID(contract_pair(a, b, {0, 3}, dims), "contract_pair", "result index 3 is on neither tensor");
  REQUIRE_INVALID(contract_pair(DenseTensor{{0, 5}, {}}, b, {0}, dims), "first tensor has index id 5 outside [0, 3)");
  REQUIRE_INVALID(contract_pair(a, DenseTensor{{1, 2}, {1, 2}}, {0}, dims), "second tensor has 2 values",
                  "call for 6");
  REQUIRE_INVALID(contract_pair(DenseTensor{{0, 0}, {1, 2, 3, 4}}, b, {0}, dims), "first tensor repeats index 0");
  REQUIRE_INVALID(contract_pair(a, b, {0, 0}, dims), "the result repeats index 0");
  REQUIRE_INVALID(contract_pair(DenseTensor{{0}, {1, 2}}, DenseTensor{{1}, {1, 2, 3}}, {2}, dims),
                  "result index 2 is on neither tensor");
  REQUIRE_INVALID(permute(a, {0}, dims), "permute", "no permutation");
  const std::vector<std::int64_t> huge = {1 << 16, 1 << 16};
  REQUIRE_INVALID(contract_pair(DenseTensor{{0}, TensorValues(1 << 16)}, DenseTensor{{1}, TensorValues(1 << 16)},
                                {0, 1}, huge),
                  "the result would have more than 2^30 entries");
}

TEST_CASE("contract_along agrees with the brute-force sum on random networks", "[tnco][contract]") {
  Rng rng(2024);
  for (int trial = 0; trial < 40; ++trial) {
    const Index tensors = 2 + static_cast<Index>(uniform_index(rng, 5));  // 2..6
    const Index extra = static_cast<Index>(uniform_index(rng, 3));
    const Index open = static_cast<Index>(uniform_index(rng, 3));
    Network network = test::random_network(rng, tensors, extra, 3, open);
    if (tensors >= 3 && rng.bernoulli(0.7)) {  // a hyperedge on three tensors, sometimes open
      const Index h = test::add_shared_index(network, {0, 1, tensors - 1}, 2);
      if (rng.bernoulli(0.3)) network.output.push_back(h);
    }
    if (rng.bernoulli(0.3)) test::add_shared_index(network, {tensors - 1}, 2);  // a dangling summed leg
    if (network.output.size() >= 2 && rng.bernoulli(0.5)) std::swap(network.output[0], network.output[1]);
    const NetworkValues values = test::random_values(rng, network);
    const DenseTensor expected = contract_directly(network, values);
    CHECK(expected.indices == network.output);
    for (int p = 0; p < 4; ++p) {
      const SsaPath path = test::random_ssa_path(rng, tensors);
      const DenseTensor got = contract_along(network, values, path);
      CHECK(test::relative_difference(got, expected) < 1e-10);
    }
  }
}

TEST_CASE("contract_along handles a single tensor and a scalar result", "[tnco][contract]") {
  Network one;
  one.tensors = {{0, 1}};
  one.dimensions = {2, 2};
  one.output = {1};
  const NetworkValues values = {{1, 2, 3, 4}};
  // Index 0 is summed: (1 + 3, 2 + 4).
  CHECK(contract_along(one, values, SsaPath{}).values == TensorValues{4, 6});
  CHECK(contract_directly(one, values).values == TensorValues{4, 6});

  Network closed;  // <u|v> with u = (1, i), v = (2, 3): 2 + 3i
  closed.tensors = {{0}, {0}};
  closed.dimensions = {2};
  const NetworkValues uv = {{1.0, std::complex<double>(0, 1)}, {2, 3}};
  const DenseTensor scalar = contract_along(closed, uv, SsaPath{{{1, 0}}});
  CHECK(scalar.indices.empty());
  CHECK(scalar.values == TensorValues{std::complex<double>(2, 3)});
}

TEST_CASE("the contractor refuses bad data, bad paths and huge sums", "[tnco][contract]") {
  Network network;
  network.tensors = {{0, 1}, {1}};
  network.dimensions = {2, 3};
  const NetworkValues good = {TensorValues(6, 1.0), TensorValues(3, 1.0)};
  REQUIRE_INVALID(contract_along(network, NetworkValues{TensorValues(6)}, SsaPath{{{0, 1}}}),
                  "contract_along", "1 value arrays for 2 tensors");
  REQUIRE_INVALID(contract_along(network, NetworkValues{TensorValues(6), TensorValues(2)}, SsaPath{{{0, 1}}}),
                  "tensor 1 has 2 values, its indices call for 3");
  REQUIRE_INVALID(contract_along(network, good, SsaPath{}), "contract_along: path", "has 1 steps");
  REQUIRE_INVALID(contract_along(network, good, SsaPath{{{0, 0}}}), "contract_along: path");
  Network bad = network;
  bad.dimensions[0] = 0;
  REQUIRE_INVALID(contract_directly(bad, good), "index 0 has dimension 0");

  Network wide;  // 23 indices of dimension 2: 2^23 terms
  wide.tensors = {{}, {}};
  for (Index i = 0; i < 23; ++i) {
    wide.dimensions.push_back(2);
    wide.tensors[static_cast<std::size_t>(i % 2)].push_back(i);
  }
  REQUIRE_INVALID(contract_directly(wide, NetworkValues{}), "contract_directly");
  NetworkValues wide_values = {TensorValues(std::size_t{1} << 12, 1.0), TensorValues(std::size_t{1} << 11, 1.0)};
  REQUIRE_INVALID(contract_directly(wide, wide_values), "more than 2^22 terms");
  // The same network contracts fine along a path: all 23 legs are summed, 2^23 ones.
  CHECK(contract_along(wide, wide_values, SsaPath{{{0, 1}}}).values == TensorValues{8388608.0});
}
