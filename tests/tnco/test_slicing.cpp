// Tests for kspin/tnco/slicing.hpp: the sliced cost model by hand on a chain, against brute force
// on random networks (every slice contracted by contract.hpp and summed, or placed as a block of
// the output, equals the unsliced contraction; the flops recounted by enumerating every slice's
// multiply-adds), the exact slice count and its overflow, and the refusals.
#include "support/helpers.hpp"
#include "tnco/support.hpp"

#include "kspin/tnco/contract.hpp"
#include "kspin/tnco/slicing.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <map>
#include <vector>

using namespace kspin;
using namespace kspin::tnco;

namespace {

// The path (A B) C of test::chain_of_three.
const SsaPath chain_path{{{0, 1}, {3, 2}}};

// Calls f(digits) for every assignment of `extents` (the last fastest).
template <class F> void for_each_assignment(const std::vector<std::int64_t>& extents, F&& f) {
  std::vector<std::int64_t> digits(extents.size(), 0);
  while (true) {
    f(digits);
    std::size_t k = extents.size();
    while (k > 0) {
      --k;
      if (++digits[k] < extents[k]) break;
      digits[k] = 0;
      if (k == 0) return;
    }
    if (extents.empty()) return;
  }
}

// The entries of `values` (over `indices`, row-major) whose sliced indices take `fixed`
// (index -> value): the tensor of one slice, over the same indices, those of dimension 1.
TensorValues slice_values(const std::vector<Index>& indices, const TensorValues& values, const std::vector<std::int64_t>& dims,
                          const std::map<Index, std::int64_t>& fixed) {
  std::vector<std::int64_t> extents;
  for (const Index i : indices) extents.push_back(dims[static_cast<std::size_t>(i)]);
  TensorValues kept;
  std::size_t offset = 0;
  for_each_assignment(extents, [&](const std::vector<std::int64_t>& digits) {
    bool match = true;
    for (std::size_t k = 0; k < indices.size(); ++k) {
      const auto it = fixed.find(indices[k]);
      if (it != fixed.end() && it->second != digits[k]) match = false;
    }
    if (match) kept.push_back(values[offset]);
    ++offset;
  });
  return kept;
}

// Contracts every slice of `plan` along its path and sums the slices (or writes each into its
// block of the output), as an executor would.
DenseTensor contract_sliced(const Network& network, const NetworkValues& values, const SlicedPlan& plan) {
  const Network slice = slice_network(network, plan.sliced);
  std::vector<std::int64_t> extents;
  for (const Index i : plan.sliced) extents.push_back(network.dimensions[static_cast<std::size_t>(i)]);
  std::int64_t out_size = 1;
  for (const Index i : network.output) out_size *= network.dimensions[static_cast<std::size_t>(i)];
  DenseTensor total{network.output, TensorValues(static_cast<std::size_t>(out_size), {0.0, 0.0})};
  for_each_assignment(extents, [&](const std::vector<std::int64_t>& digits) {
    std::map<Index, std::int64_t> fixed;
    for (std::size_t k = 0; k < plan.sliced.size(); ++k) fixed[plan.sliced[k]] = digits[k];
    NetworkValues sliced_values;
    for (std::size_t t = 0; t < network.tensors.size(); ++t)
      sliced_values.push_back(slice_values(network.tensors[t], values[t], network.dimensions, fixed));
    const DenseTensor part = contract_along(slice, sliced_values, plan.path);
    // The slice's output entry j (over the output with sliced indices of dimension 1) is the
    // full output's entry with the sliced output indices at their fixed values.
    std::vector<std::int64_t> part_extents;
    for (const Index i : network.output) part_extents.push_back(slice.dimensions[static_cast<std::size_t>(i)]);
    std::size_t j = 0;
    for_each_assignment(part_extents, [&](const std::vector<std::int64_t>& out_digits) {
      std::int64_t offset = 0;
      for (std::size_t k = 0; k < network.output.size(); ++k) {
        const Index i = network.output[k];
        const auto it = fixed.find(i);
        offset = offset * network.dimensions[static_cast<std::size_t>(i)] + (it != fixed.end() ? it->second : out_digits[k]);
      }
      total.values[static_cast<std::size_t>(offset)] += part.values[j++];
    });
  });
  return total;
}

// The multiply-adds of every slice, counted one by one: the tensors' index sets followed through
// the path (an index is kept while it is an output or another live tensor carries it), and for
// every slice and step an enumeration of the assignments of both tensors' indices with the
// sliced ones fixed. Also the largest intermediate of one slice, in elements.
struct Enumerated {
  double flops = 0;
  double largest = 0;
};
Enumerated enumerate_flops(const Network& network, const SlicedPlan& plan) {
  std::vector<std::vector<Index>> live(network.tensors.begin(), network.tensors.end());
  std::map<Index, int> carriers;
  for (const auto& tensor : network.tensors)
    for (const Index i : tensor) ++carriers[i];
  const auto is_output = [&](Index i) { return std::find(network.output.begin(), network.output.end(), i) != network.output.end(); };
  const auto is_sliced = [&](Index i) { return std::find(plan.sliced.begin(), plan.sliced.end(), i) != plan.sliced.end(); };
  std::int64_t slices = 1;
  for (const Index i : plan.sliced) slices *= network.dimensions[static_cast<std::size_t>(i)];
  Enumerated counted;
  for (const PathStep& step : plan.path.steps) {
    std::vector<Index> both = live[static_cast<std::size_t>(step[0])];
    for (const Index i : live[static_cast<std::size_t>(step[1])])
      if (std::find(both.begin(), both.end(), i) == both.end()) both.push_back(i);
    std::vector<std::int64_t> extents;
    for (const Index i : both) extents.push_back(is_sliced(i) ? 1 : network.dimensions[static_cast<std::size_t>(i)]);
    for (std::int64_t s = 0; s < slices; ++s)
      for_each_assignment(extents, [&](const std::vector<std::int64_t>&) { counted.flops += 1; });
    std::vector<Index> result;
    double size = 1;
    for (const Index i : both) {
      for (const Index id : {step[0], step[1]}) {
        const std::vector<Index>& tensor = live[static_cast<std::size_t>(id)];
        carriers[i] -= static_cast<int>(std::count(tensor.begin(), tensor.end(), i));
      }
      if (is_output(i) || carriers[i] > 0) {  // kept: the result carries it
        result.push_back(i);
        ++carriers[i];
        if (!is_sliced(i)) size *= static_cast<double>(network.dimensions[static_cast<std::size_t>(i)]);
      }
    }
    counted.largest = std::max(counted.largest, size);
    live.push_back(result);
  }
  return counted;
}

}  // namespace

TEST_CASE("sliced_cost on a chain, by hand", "[tnco][slicing]") {
  const Network network = test::chain_of_three();
  // Unsliced: F = 2*3*4 + 2*4*5 = 64; the intermediates (a c) = 8 and (a d) = 10.
  const SlicedCost none = sliced_cost(network, {chain_path, {}});
  CHECK(none.total_flops().to_double() == 64);
  CHECK(none.overhead() == 1);
  CHECK(none.slice_count == std::optional<std::uint64_t>(1));
  CHECK(none.log2_width() == Approx(std::log2(10.0)));

  // c (4) is in both steps: per slice 2*3 + 2*5 = 16, 4 slices, total 64, no overhead.
  const SlicedCost c = sliced_cost(network, {chain_path, {2}});
  CHECK(c.per_slice.flops.to_double() == 16);
  CHECK(c.total_flops().to_double() == 64);
  CHECK(c.slice_count == std::optional<std::uint64_t>(4));
  CHECK(c.overhead() == Approx(1.0));
  CHECK(c.log2_width() == Approx(std::log2(10.0)));  // the output (a d) is the largest

  // b (3) is only in the first step: per slice 2*4 + 40 = 48, total 144, overhead 2.25.
  const SlicedCost b = sliced_cost(network, {chain_path, {1}});
  CHECK(b.per_slice.flops.to_double() == 48);
  CHECK(b.total_flops().to_double() == 144);
  CHECK(b.overhead() == Approx(2.25));
  CHECK(b.log10_flops() == Approx(std::log10(144.0)));
  CHECK(b.log10_flops_per_slice() == Approx(std::log10(48.0)));
  CHECK(b.total().flops.to_double() == 144);

  // The output index d (5): per slice 2*3*4 + 2*4 = 32, total 160, width log2 8 (the (a c) step).
  const SlicedCost d = sliced_cost(network, {chain_path, {3}});
  CHECK(d.total_flops().to_double() == 160);
  CHECK(d.log2_width() == Approx(3.0));

  REQUIRE_INVALID(validate_plan(network, {chain_path, {3}}), "index 'i3' is an output index");
  REQUIRE_INVALID(validate_plan(network, {chain_path, {1, 2, 1}}), "index 'i1' is sliced twice");
  REQUIRE_INVALID(validate_plan(network, {chain_path, {4}}), "sliced index id 4 outside [0, 4)");
  REQUIRE_INVALID(validate_plan(network, {chain_path, {-1}}), "sliced index id -1 outside");
  REQUIRE_INVALID(validate_plan(network, {SsaPath{{{0, 1}}}, {}}), "a complete path of 3 tensors has 2 steps");
  REQUIRE_INVALID(sliced_cost(network, {SsaPath{{{0, 1}, {0, 2}}}, {}}), "sliced_cost", "already contracted");
  Network named = network;
  named.index_names = {"a", "b", "c", "d"};
  REQUIRE_INVALID(validate_plan(named, {chain_path, {0}}, false, "plan.json"), "plan.json", "index 'a' is an output index");
  CHECK_NOTHROW(validate_plan(named, {chain_path, {0, 3}}, true));
}

TEST_CASE("sliced plans contract to the unsliced result and cost what their slices enumerate", "[tnco][slicing]") {
  Rng rng(23);
  for (int trial = 0; trial < 30; ++trial) {
    const Index tensors = 2 + static_cast<Index>(uniform_index(rng, 5));  // 2..6
    const Index open = static_cast<Index>(uniform_index(rng, 3));
    Network network = test::random_network(rng, tensors, static_cast<Index>(uniform_index(rng, 3)), 3, open);
    if (tensors >= 3 && rng.bernoulli(0.5)) {  // a hyperedge on three tensors, sometimes open
      const Index h = test::add_shared_index(network, {0, 1, tensors - 1}, 2);
      if (rng.bernoulli(0.3)) network.output.push_back(h);
    }
    const NetworkValues values = test::random_values(rng, network);
    const DenseTensor expected = contract_directly(network, values);
    for (int p = 0; p < 3; ++p) {
      SlicedPlan plan{test::random_ssa_path(rng, tensors), {}};
      for (Index i = 0; i < network.index_count(); ++i)  // any index, outputs included, about a third
        if (rng.bernoulli(0.35)) plan.sliced.push_back(i);
      std::shuffle(plan.sliced.begin(), plan.sliced.end(), rng);
      INFO("trial " << trial << ", " << plan.sliced.size() << " sliced");
      CHECK(test::relative_difference(contract_sliced(network, values, plan), expected) < 1e-10);
      const SlicedCost cost = sliced_cost(network, plan);
      const Enumerated counted = enumerate_flops(network, plan);
      CHECK(cost.total_flops().to_double() == counted.flops);
      CHECK(cost.log2_width() == Approx(std::log2(counted.largest)).margin(1e-12));
      CHECK(cost.unsliced.flops == contraction_cost(network, plan.path).flops);
      CHECK(cost.overhead() >= 1 - 1e-12);
      std::uint64_t slices = 1;
      for (const Index i : plan.sliced) slices *= static_cast<std::uint64_t>(network.dimensions[static_cast<std::size_t>(i)]);
      CHECK(cost.slice_count == std::optional<std::uint64_t>(slices));
      CHECK(cost.slices.to_double() == static_cast<double>(slices));
    }
  }
}

TEST_CASE("the slice count is exact up to 2^64 - 1 and flagged beyond", "[tnco][slicing]") {
  // Two tensors sharing 70 indices of dimension 2.
  Network network;
  network.tensors.assign(2, {});
  for (Index i = 0; i < 70; ++i) {
    network.dimensions.push_back(2);
    network.tensors[0].push_back(i);
    network.tensors[1].push_back(i);
  }
  SlicedPlan plan{SsaPath{{{0, 1}}}, {}};
  for (Index i = 0; i < 63; ++i) plan.sliced.push_back(i);
  CHECK(sliced_cost(network, plan).slice_count == std::optional<std::uint64_t>(std::uint64_t{1} << 63));
  plan.sliced.push_back(63);  // 2^64 does not fit
  CHECK_FALSE(sliced_cost(network, plan).slice_count.has_value());
  for (Index i = 64; i < 70; ++i) plan.sliced.push_back(i);
  const SlicedCost all = sliced_cost(network, plan);
  CHECK_FALSE(all.slice_count.has_value());
  CHECK(all.log2_slices() == 70);
  CHECK(all.per_slice.flops.to_double() == 1);  // one multiply-add per slice
  CHECK(all.total_flops().log2() == 70);
  CHECK(all.overhead() == 1);
  CHECK(all.log2_width() == 0);
}
