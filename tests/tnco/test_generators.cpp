// Tests for kspin/tnco/generators.hpp: the tensor train and ring, their structure and
// validation, and the train's left-to-right and balanced contraction costs.
#include "support/helpers.hpp"
#include "tnco/support.hpp"

#include "kspin/tnco/cost.hpp"
#include "kspin/tnco/generators.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace kspin;
using namespace kspin::tnco;

TEST_CASE("tensor train and ring: structure, validation and data", "[tnco][formats][train]") {
  const Network train = tensor_train(4, 3, 2);
  CHECK(train.tensors == std::vector<std::vector<Index>>{{0, 4}, {4, 1, 5}, {5, 2, 6}, {6, 3}});
  CHECK(train.dimensions == std::vector<std::int64_t>{2, 2, 2, 2, 3, 3, 3});
  CHECK(train.output == std::vector<Index>{0, 1, 2, 3});
  CHECK(train.index_names[4] == "b0");
  const Network ring = tensor_ring(4);
  CHECK(ring.tensors == std::vector<std::vector<Index>>{{7, 0, 4}, {4, 1, 5}, {5, 2, 6}, {6, 3, 7}});
  CHECK(index_multiplicity(ring) == std::vector<Index>{1, 1, 1, 1, 2, 2, 2, 2});
  REQUIRE_INVALID(tensor_train(1), "tensor_train", "cores must be >= 2, got 1");
  REQUIRE_INVALID(tensor_ring(2), "tensor_ring", "cores must be >= 3, got 2");
  REQUIRE_INVALID(tensor_train(5, 0), "bond_dimension must be >= 1");
  REQUIRE_INVALID(tensor_ring(5, 2, 0), "physical_dimension must be >= 1");
  REQUIRE_INVALID(tensor_train(Index{1} << 25), "cores must be <= 2^24");

  // The ring is a valid network the dense contractor agrees on.
  Rng rng(4);
  const Network small_ring = tensor_ring(5, 2, 2);
  const NetworkValues values = test::random_values(rng, small_ring);
  const DenseTensor direct = contract_directly(small_ring, values);
  const DenseTensor along = contract_along(small_ring, values, test::random_ssa_path(rng, 5));
  double error = 0;
  for (std::size_t k = 0; k < direct.values.size(); ++k) error = std::max(error, std::abs(direct.values[k] - along.values[k]));
  CHECK(error < 1e-12);
}

namespace {
// ((0 1) 2) ... (N-1): SSA steps (0, 1) -> N, (N, 2) -> N + 1, ...
SsaPath generators_test_left_to_right(Index cores) {
  SsaPath path{{{0, 1}}};
  for (Index k = 2; k < cores; ++k) path.steps.push_back({cores + k - 2, k});
  return path;
}
}  // namespace

TEST_CASE("tensor train: the left-to-right cost is 3 * 2^(N+1) - 16, the balanced one ~2^(N+1)",
          "[tnco][formats][train]") {
  for (Index n = 2; n <= 40; ++n) {
    const ContractionCost cost = contraction_cost(tensor_train(n), generators_test_left_to_right(n));
    CHECK(cost.flops.to_double() == 3.0 * std::ldexp(1.0, static_cast<int>(n + 1)) - 16.0);
    CHECK(cost.log2_width == Approx(static_cast<double>(n)));  // the last result: all N legs
  }
  // General dimensions: F = sum_{k=2}^{N-1} D^2 d^k + D d^N; N = 6, D = 3, d = 2.
  CHECK(contraction_cost(tensor_train(6, 3, 2), generators_test_left_to_right(6)).flops.to_double() ==
        9.0 * (4 + 8 + 16 + 32) + 3.0 * 64);

  // N = 100: left to right log10 F = log10(3 * 2^101 - 16) = 30.881; two halves of 50 cores
  // built separately and joined last cost 2^101 + 2 (2^53 - 16), log10 F = 101 log10 2 = 30.404.
  const Index n = 100;
  const double left_to_right = contraction_cost(tensor_train(n), generators_test_left_to_right(n)).log10_flops();
  CHECK(left_to_right == Approx(std::log10(3.0) + 101 * std::log10(2.0)).epsilon(1e-12));
  SsaPath halves;
  Index next = n, left = 0, right = n - 1;
  halves.steps.push_back({0, 1});  // left half: cores 0..49
  left = next++;
  for (Index k = 2; k < 50; ++k, left = next++) halves.steps.push_back({left, k});
  halves.steps.push_back({n - 1, n - 2});  // right half: cores 99..50
  right = next++;
  for (Index k = n - 3; k >= 50; --k, right = next++) halves.steps.push_back({right, k});
  halves.steps.push_back({left, right});
  const ContractionCost balanced = contraction_cost(tensor_train(n), halves);
  CHECK(balanced.log10_flops() == Approx(101 * std::log10(2.0)).epsilon(1e-13));
  CHECK(std::abs(balanced.log10_flops() - 30.404) < 5e-4);
}
