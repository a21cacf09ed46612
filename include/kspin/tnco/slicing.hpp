// kspin/tnco/slicing.hpp - sliced contraction plans: a contraction path plus a set of sliced
// indices. Slicing index i fixes its value: the network splits into d_i slices, each the same
// network with i removed (of dimension 1), contracted along the same path; the slices are summed
// (a summed index) or fill their block of the output (an output index). Slicing trades memory for
// flops: every intermediate of one slice is smaller, and the total work grows.
//
// The cost model, as cotengra counts it for a sliced tree (total_flops of a ContractionTree with
// sliced_inds), with S the sliced indices:
//   slices      = prod_{i in S} d_i  (exact as an integer while it fits 64 bits);
//   F per slice = F of the path on the network with every index of S of dimension 1 (cost.hpp);
//   total F     = F per slice x slices;
//   overhead    = total F / F of the same path unsliced (>= 1);
//   width       = log2 of the largest intermediate of one slice (elements).
// The inputs are not intermediates: a target on the width (slice_finder.hpp) asks them to fit
// as well, since an executor holds them whole and reads each slice out of them.
#pragma once

#include "kspin/tnco/common.hpp"
#include "kspin/tnco/cost.hpp"
#include "kspin/tnco/network.hpp"
#include "kspin/tnco/path.hpp"
#include "kspin/tnco/scaled_number.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

namespace kspin::tnco {

struct SlicedPlan {
  SsaPath path;               // a complete SSA path of the network
  std::vector<Index> sliced;  // the sliced index ids, no repeats (empty: not sliced)
};

// Throws std::invalid_argument unless `plan` fits `network`: a complete path (validate_ssa_path),
// sliced ids in range and not repeated, and no output index unless `allow_output`. `where`
// prefixes the message; an index is named by its label (index_label).
inline void validate_plan(const Network& network, const SlicedPlan& plan, bool allow_output = false,
                          std::string_view where = "SlicedPlan") {
  validate(network, where);
  validate_ssa_path(network.tensor_count(), plan.path, where);
  std::vector<char> seen(static_cast<std::size_t>(network.index_count()), 0);
  std::vector<char> is_output(seen.size(), 0);
  for (const Index i : network.output) is_output[static_cast<std::size_t>(i)] = 1;
  for (const Index i : plan.sliced) {
    detail::require(i >= 0 && i < network.index_count(), where, "sliced index id ", i, " outside [0, ",
                    network.index_count(), ")");
    detail::require(!seen[static_cast<std::size_t>(i)], where, "index '", index_label(network, i), "' is sliced twice");
    detail::require(allow_output || !is_output[static_cast<std::size_t>(i)], where, "index '", index_label(network, i),
                    "' is an output index; slicing it splits the output into blocks and must be allowed");
    seen[static_cast<std::size_t>(i)] = 1;
  }
}

// One slice's network: `network` with every index of `sliced` of dimension 1 (the ids, tensors
// and outputs unchanged). No validation (validate_plan does it).
inline Network slice_network(const Network& network, const std::vector<Index>& sliced) {
  Network slice = network;
  for (const Index i : sliced) slice.dimensions[static_cast<std::size_t>(i)] = 1;
  return slice;
}

struct SlicedCost {
  ContractionCost per_slice;  // one slice (slice_network); its log2_width is the plan's width
  ContractionCost unsliced;   // the same path without slicing
  ScaledNumber slices{1.0};   // prod of the sliced dimensions
  std::optional<std::uint64_t> slice_count = 1;  // the same, exactly; empty when >= 2^64

  ScaledNumber total_flops() const { return per_slice.flops * slices; }
  double log10_flops() const { return total_flops().log10(); }                // total over the slices
  double log10_flops_per_slice() const { return per_slice.flops.log10(); }
  double log2_width() const { return per_slice.log2_width; }                  // one slice's
  double log2_slices() const { return slices.log2(); }
  // total F / unsliced F (1 when nothing is sliced, and for a single tensor, which costs no F).
  double overhead() const {
    return unsliced.flops.is_zero() ? 1.0 : std::exp2(total_flops().log2() - unsliced.flops.log2());
  }
  // The totals over all slices of cost.hpp's counts; the width is one slice's.
  ContractionCost total() const {
    ContractionCost sum = per_slice;
    sum.flops = total_flops();
    sum.opt_einsum_cost = per_slice.opt_einsum_cost * slices;
    sum.total_write = per_slice.total_write * slices;
    return sum;
  }
};

// The product of the dimensions of `sliced`: exact, or empty once it reaches 2^64.
inline std::optional<std::uint64_t> exact_slice_count(const Network& network, const std::vector<Index>& sliced) {
  std::uint64_t count = 1;
  for (const Index i : sliced) {
    const auto d = static_cast<std::uint64_t>(network.dimensions[static_cast<std::size_t>(i)]);
    if (count > std::numeric_limits<std::uint64_t>::max() / d) return std::nullopt;
    count *= d;
  }
  return count;
}

// The cost of `plan` on `network` (both validated; output indices may be sliced here, the
// searches decide whether they may).
inline SlicedCost sliced_cost(const Network& network, const SlicedPlan& plan) {
  validate_plan(network, plan, true, "sliced_cost");
  SlicedCost cost;
  cost.unsliced = contraction_cost(network, plan.path);
  cost.per_slice = plan.sliced.empty() ? cost.unsliced : contraction_cost(slice_network(network, plan.sliced), plan.path);
  for (const Index i : plan.sliced) cost.slices *= static_cast<double>(network.dimensions[static_cast<std::size_t>(i)]);
  cost.slice_count = exact_slice_count(network, plan.sliced);
  return cost;
}

}  // namespace kspin::tnco
