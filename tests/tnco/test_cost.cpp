// Tests for kspin/tnco/path.hpp and cost.hpp: both path forms, and costs worked by hand.
#include "support/helpers.hpp"
#include "tnco/support.hpp"

#include "kspin/tnco/cost.hpp"

#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::tnco;

TEST_CASE("linear and SSA paths convert both ways", "[tnco][path]") {
  // Five tensors: SSA (0,1)->5, (2,3)->6, (5,4)->7, (6,7)->8.
  const SsaPath ssa{{{0, 1}, {2, 3}, {5, 4}, {6, 7}}};
  const LinearPath linear = ssa_to_linear(5, ssa);
  // The lists: [0 1 2 3 4] -> [2 3 4 5] -> [4 5 6] -> [6 7] -> [8].
  const LinearPath expected{{{0, 1}, {0, 1}, {1, 0}, {0, 1}}};
  CHECK(linear.steps == expected.steps);
  CHECK(linear_to_ssa(5, linear).steps == ssa.steps);

  Rng rng(3);
  for (int trial = 0; trial < 20; ++trial) {  // random complete paths round-trip
    const Index n = 2 + static_cast<Index>(uniform_index(rng, 40));
    const SsaPath random = test::random_ssa_path(rng, n);
    CHECK(linear_to_ssa(n, ssa_to_linear(n, random)).steps == random.steps);
  }
}

TEST_CASE("bad paths are refused with the step at fault", "[tnco][path]") {
  REQUIRE_INVALID(validate_ssa_path(3, SsaPath{{{0, 1}}}), "a complete path of 3 tensors has 2 steps, this one has 1");
  REQUIRE_INVALID(validate_ssa_path(3, SsaPath{{{0, 1}, {1, 2}}}), "step 1 names tensor 1, which an earlier step");
  REQUIRE_INVALID(validate_ssa_path(3, SsaPath{{{0, 4}, {1, 2}}}), "step 0 names tensor 4, which does not exist yet");
  REQUIRE_INVALID(validate_ssa_path(3, SsaPath{{{0, 0}, {1, 2}}}), "step 0 names tensor 0");
  REQUIRE_INVALID(linear_to_ssa(3, LinearPath{{{0, 1}, {0, 2}}}), "step 1 names position 2, outside the current list of 2");
  REQUIRE_INVALID(linear_to_ssa(3, LinearPath{{{1, 1}, {0, 1}}}), "step 0 names position 1 twice");
  REQUIRE_NOTHROW(validate_ssa_path(1, SsaPath{}));
}

TEST_CASE("costs of a chain worked by hand", "[tnco][cost]") {
  const Network network = test::chain_of_three();
  // (A B) first: 2*3*4 = 24 flops, result (a c) of 8; then with C: 2*4*5 = 40; F = 64.
  const ContractionCost left = contraction_cost(network, SsaPath{{{0, 1}, {3, 2}}});
  CHECK(left.flops.to_double() == 64);
  CHECK(left.opt_einsum_cost.to_double() == 128);  // both steps sum an index: 2F
  CHECK(left.total_write.to_double() == 8 + 10);
  CHECK(left.log2_width == Approx(std::log2(10.0)));
  // (B C) first: 3*4*5 = 60, result (b d) of 15; then 2*3*5 = 30; F = 90.
  const ContractionCost right = contraction_cost(network, SsaPath{{{1, 2}, {0, 3}}});
  CHECK(right.flops.to_double() == 90);
  // (A C) first is an outer product: 2*3*4*5 = 120 (factor 1 in opt_einsum), then 120 more.
  const ContractionCost outer = contraction_cost(network, SsaPath{{{0, 2}, {3, 1}}});
  CHECK(outer.flops.to_double() == 240);
  CHECK(outer.opt_einsum_cost.to_double() == 120 + 240);
  CHECK(outer.log2_width == Approx(std::log2(120.0)));
  // The same through opt_einsum's linear form.
  CHECK(contraction_cost(network, LinearPath{{{0, 1}, {1, 0}}}).flops.to_double() == 64);
}

TEST_CASE("a network of one tensor costs F = 0 and has that tensor's width", "[tnco][cost]") {
  Network network;
  network.tensors = {{0, 1}};
  network.dimensions = {2, 3};
  network.output = {0, 1};
  const ContractionCost cost = contraction_cost(network, SsaPath{});
  CHECK(cost.flops.is_zero());
  CHECK(cost.opt_einsum_cost.is_zero());
  CHECK(cost.total_write.is_zero());
  CHECK(cost.log2_width == Approx(std::log2(6.0)));
  CHECK(std::isfinite(cost.log2_width));
}

TEST_CASE("hyperedges stay open until their last carrier is contracted", "[tnco][cost]") {
  // Index h (dim 2) on three tensors, each with a private leg x, y, z (dims 3, 4, 5), closed.
  Network network;
  network.tensors = {{0, 1}, {0, 2}, {0, 3}};
  network.dimensions = {2, 3, 4, 5};
  // (0 1): h x y -> h stays (tensor 2 has it); x, y summed: 2*3*4 = 24, result (h) of 2.
  // (3 2): h z: 2*5 = 10, everything summed. F = 34, width 1 bit.
  const ContractionCost cost = contraction_cost(network, SsaPath{{{0, 1}, {3, 2}}});
  CHECK(cost.flops.to_double() == 34);
  CHECK(cost.log2_width == Approx(1.0));
  CHECK(cost.total_write.to_double() == 2 + 1);
}

TEST_CASE("the cost of a path is the brute-force sum of its steps on random networks", "[tnco][cost]") {
  Rng rng(11);
  for (int trial = 0; trial < 30; ++trial) {
    const Network network = test::random_network(rng, 6, 4, 4, 2);
    // A random complete path, with every intermediate's indices tracked as plain sets.
    std::vector<std::vector<Index>> live(network.tensors.begin(), network.tensors.end());
    std::vector<Index> ids;
    for (Index i = 0; i < network.tensor_count(); ++i) ids.push_back(i);
    SsaPath path;
    double expected_flops = 0;
    for (Index t = 0; t + 1 < network.tensor_count(); ++t) {
      const std::size_t a = uniform_index(rng, ids.size());
      std::size_t b = uniform_index(rng, ids.size() - 1);
      if (b >= a) ++b;
      path.steps.push_back({ids[a], ids[b]});
      std::vector<Index> merged = live[static_cast<std::size_t>(ids[a])];
      for (const Index i : live[static_cast<std::size_t>(ids[b])])
        if (std::find(merged.begin(), merged.end(), i) == merged.end()) merged.push_back(i);
      double product = 1;
      for (const Index i : merged) product *= static_cast<double>(network.dimensions[static_cast<std::size_t>(i)]);
      expected_flops += product;
      // Keep an index carried by another live tensor or open.
      std::vector<Index> kept;
      for (const Index i : merged) {
        bool elsewhere = std::find(network.output.begin(), network.output.end(), i) != network.output.end();
        for (std::size_t c = 0; c < ids.size(); ++c) {
          if (c == a || c == b) continue;
          const std::vector<Index>& other = live[static_cast<std::size_t>(ids[c])];
          elsewhere = elsewhere || std::find(other.begin(), other.end(), i) != other.end();
        }
        if (elsewhere) kept.push_back(i);
      }
      live.push_back(kept);
      const Index created = network.tensor_count() + t;
      ids.erase(ids.begin() + static_cast<std::ptrdiff_t>(std::max(a, b)));
      ids.erase(ids.begin() + static_cast<std::ptrdiff_t>(std::min(a, b)));
      ids.push_back(created);
    }
    CHECK(contraction_cost(network, path).flops.to_double() == Approx(expected_flops).epsilon(1e-12));
  }
}
