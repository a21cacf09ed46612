// kspin/tnco/simplify.hpp - shrinking a tensor network with values (fusing parallel indices,
// absorbing tensors of rank <= 2, merging pairs that do not grow) without changing what it
// contracts to; for qsim amplitude networks (qsim.hpp) and any other network with values.
#pragma once

#include "kspin/tnco/common.hpp"
#include "kspin/tnco/contract.hpp"
#include "kspin/tnco/network.hpp"

#include <algorithm>
#include <complex>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace kspin::tnco {

struct SimplifyReport {
  Index tensors_before = 0, indices_before = 0;
  Index tensors_after = 0, indices_after = 0;
  std::vector<Index> rank_counts_before;  // [r] = the number of tensors with r indices
  std::vector<Index> rank_counts_after;
  Index absorbed = 0;        // tensors of rank <= 2 (or scalars) contracted into a neighbour
  Index fusions = 0;         // groups of parallel indices fused into one
  Index fused_indices = 0;   // indices that fusion removed
  Index merged = 0;          // pairs contracted because the result is no larger than the larger one
};

struct SimplifyOptions {
  // Also contract two neighbours whenever the result has no more entries than the larger of the
  // two (after fusion this joins the pairs of rank-3 tensors left by two fSims in a row).
  bool merge_pairs_that_do_not_grow = true;
};

struct SimplifiedNetwork {
  Network network;
  NetworkValues values;
  SimplifyReport report;
};

namespace detail {
inline std::vector<Index> rank_counts(const std::vector<std::vector<Index>>& tensors) {
  std::vector<Index> counts;
  for (const std::vector<Index>& tensor : tensors) {
    if (counts.size() <= tensor.size()) counts.resize(tensor.size() + 1, 0);
    ++counts[tensor.size()];
  }
  return counts;
}
}  // namespace detail

// Shrinks a network without changing what it contracts to, repeating two moves until neither
// applies:
//   fuse:   two tensors that share several indices (none an output, none on a third tensor) get
//           one index in their place, of the product dimension (both tensors permuted so the
//           shared indices come last, in the same order, then reshaped);
//   absorb: a tensor with at most two indices is contracted into a neighbour (a tensor sharing
//           an index with it), the one whose result has the fewest indices (then the lowest id);
//           a scalar (no indices) is multiplied into the smallest other tensor. A tensor whose
//           indices are all outputs or its own is left alone;
//   merge:  (options.merge_pairs_that_do_not_grow, on by default) two neighbours are contracted
//           when the result has no more entries than the larger of the two.
// Contractions use contract.hpp's rule (an index is summed once no other tensor carries it and
// it is no output). The result keeps the surviving tensors and indices in their original order;
// a fused index is named "<a>*<b>..." from its parts. On a qsim amplitude network this removes
// every one-qubit gate, the |0> and <x| vectors and the rank-2 leftovers, fuses the two wires
// between two fSims that follow one another on the same pair of qubits, and merges such pairs.
// On the Sycamore m20 circuit (circuit_n53_m20_s0_e0_pABCDCDAB.qsim, 3369 tensors and 3746
// indices as built) it leaves 381 tensors (365 of rank 4, 16 of rank 3) and 754 indices of
// dimension 2, each on two tensors: the counts of cotengra's sycamore_n53_m20 JSON, and the
// tensor graph is isomorphic to it (colour refinement plus an explicit bijection, checked by hand
// outside the tests). Without the merge move: 385 tensors (361 of rank 4, 24 of rank 3) and 758
// indices (4 of dimension 4, from 4 fusions).
// Throws std::invalid_argument for a bad network or bad values.
inline SimplifiedNetwork simplify(const Network& network, const NetworkValues& values,
                                  const SimplifyOptions& options = {}) {
  constexpr std::string_view where = "simplify";
  detail::require_values(network, values, where);
  const std::size_t n = network.tensors.size();
  std::vector<std::int64_t> dims = network.dimensions;
  std::vector<char> is_output(dims.size(), 0);
  for (const Index i : network.output) is_output[static_cast<std::size_t>(i)] = 1;
  std::vector<DenseTensor> tensors(n);
  std::vector<char> alive(n, 1);
  std::vector<std::vector<Index>> carriers(dims.size());
  for (std::size_t t = 0; t < n; ++t) {
    tensors[t] = {network.tensors[t], values[t]};
    for (const Index i : network.tensors[t]) carriers[static_cast<std::size_t>(i)].push_back(static_cast<Index>(t));
  }
  std::vector<std::vector<Index>> fused_from(dims.size());  // the original indices of each index
  for (std::size_t i = 0; i < dims.size(); ++i) fused_from[i] = {static_cast<Index>(i)};
  SimplifiedNetwork result;
  SimplifyReport& report = result.report;
  report.tensors_before = network.tensor_count();
  report.indices_before = network.index_count();
  report.rank_counts_before = detail::rank_counts(network.tensors);
  Index live_count = static_cast<Index>(n);

  const auto remove_carrier = [&](Index index, Index t) {
    std::vector<Index>& list = carriers[static_cast<std::size_t>(index)];
    list.erase(std::remove(list.begin(), list.end(), t), list.end());
  };
  // The indices a's contraction into b keeps: b's, then a's new ones, less the summed ones.
  const auto kept_indices = [&](Index a, Index b) {
    std::vector<Index> kept;
    const auto keep = [&](Index i) {
      if (std::find(kept.begin(), kept.end(), i) != kept.end()) return;
      const std::vector<Index>& list = carriers[static_cast<std::size_t>(i)];
      const bool other = std::any_of(list.begin(), list.end(), [&](Index t) { return t != a && t != b; });
      if (is_output[static_cast<std::size_t>(i)] || other) kept.push_back(i);
    };
    for (const Index i : tensors[static_cast<std::size_t>(b)].indices) keep(i);
    for (const Index i : tensors[static_cast<std::size_t>(a)].indices) keep(i);
    return kept;
  };
  const auto absorb = [&](Index a, Index b, Index& counter) {
    DenseTensor& target = tensors[static_cast<std::size_t>(b)];
    const std::vector<Index> kept = kept_indices(a, b);
    detail::checked_size(kept, dims, where, "an absorbed tensor");
    DenseTensor merged = detail::contract_unchecked(tensors[static_cast<std::size_t>(a)], target, kept, dims);
    for (const Index i : tensors[static_cast<std::size_t>(a)].indices) remove_carrier(i, a);
    for (const Index i : target.indices)
      if (std::find(kept.begin(), kept.end(), i) == kept.end()) remove_carrier(i, b);
    for (const Index i : kept)
      if (std::find(target.indices.begin(), target.indices.end(), i) == target.indices.end())
        carriers[static_cast<std::size_t>(i)].push_back(b);
    target = std::move(merged);
    tensors[static_cast<std::size_t>(a)] = {};
    alive[static_cast<std::size_t>(a)] = 0;
    --live_count;
    ++counter;
  };
  // Fuses the indices `group` (shared by exactly x and y, no outputs) into group[0].
  const auto fuse = [&](Index x, Index y, const std::vector<Index>& group) {
    std::int64_t product = 1;
    for (const Index i : group) product *= dims[static_cast<std::size_t>(i)];
    for (const Index t : {x, y}) {
      DenseTensor& tensor = tensors[static_cast<std::size_t>(t)];
      std::vector<Index> order;
      for (const Index i : tensor.indices)
        if (std::find(group.begin(), group.end(), i) == group.end()) order.push_back(i);
      order.insert(order.end(), group.begin(), group.end());
      tensor = detail::contract_unchecked(tensor, DenseTensor{{}, {{1.0, 0.0}}}, order, dims);
      tensor.indices.resize(order.size() - group.size() + 1);  // the group, now contiguous, is one index
    }
    const Index kept = group[0];
    for (std::size_t k = 1; k < group.size(); ++k) {
      const std::size_t i = static_cast<std::size_t>(group[k]);
      carriers[i].clear();
      fused_from[static_cast<std::size_t>(kept)].insert(fused_from[static_cast<std::size_t>(kept)].end(),
                                                        fused_from[i].begin(), fused_from[i].end());
      fused_from[i].clear();
    }
    dims[static_cast<std::size_t>(kept)] = product;
    ++report.fusions;
    report.fused_indices += static_cast<Index>(group.size()) - 1;
  };

  bool changed = true;
  while (changed) {
    changed = false;
    for (Index x = 0; x < static_cast<Index>(n); ++x) {
      if (!alive[static_cast<std::size_t>(x)]) continue;
      std::map<Index, std::vector<Index>> shared;  // partner -> indices shared with x only
      for (const Index i : tensors[static_cast<std::size_t>(x)].indices) {
        const std::vector<Index>& list = carriers[static_cast<std::size_t>(i)];
        if (list.size() == 2 && !is_output[static_cast<std::size_t>(i)]) shared[list[0] == x ? list[1] : list[0]].push_back(i);
      }
      for (const auto& [y, group] : shared) {
        if (group.size() < 2) continue;
        fuse(x, y, group);
        changed = true;
      }
    }
    for (Index a = 0; a < static_cast<Index>(n) && live_count > 1; ++a) {
      if (!alive[static_cast<std::size_t>(a)] || tensors[static_cast<std::size_t>(a)].indices.size() > 2) continue;
      Index best = -1;
      std::size_t best_rank = 0, best_own = 0;
      const auto consider = [&](Index b) {
        const std::size_t rank = kept_indices(a, b).size();
        const std::size_t own = tensors[static_cast<std::size_t>(b)].indices.size();
        if (best < 0 || rank < best_rank || (rank == best_rank && (own < best_own || (own == best_own && b < best)))) {
          best = b;
          best_rank = rank;
          best_own = own;
        }
      };
      for (const Index i : tensors[static_cast<std::size_t>(a)].indices)
        for (const Index b : carriers[static_cast<std::size_t>(i)])
          if (b != a) consider(b);
      if (best < 0 && tensors[static_cast<std::size_t>(a)].indices.empty())
        for (Index b = 0; b < static_cast<Index>(n); ++b)
          if (b != a && alive[static_cast<std::size_t>(b)]) consider(b);
      if (best < 0) continue;
      absorb(a, best, report.absorbed);
      changed = true;
    }
    if (!options.merge_pairs_that_do_not_grow) continue;
    for (Index x = 0; x < static_cast<Index>(n); ++x) {
      if (!alive[static_cast<std::size_t>(x)]) continue;
      Index partner = -1;
      for (const Index i : tensors[static_cast<std::size_t>(x)].indices) {
        for (const Index y : carriers[static_cast<std::size_t>(i)]) {
          if (y == x || partner >= 0) continue;
          const std::int64_t larger = static_cast<std::int64_t>(std::max(tensors[static_cast<std::size_t>(x)].values.size(),
                                                                         tensors[static_cast<std::size_t>(y)].values.size()));
          const std::int64_t size = detail::product_up_to(kept_indices(x, y), dims, larger);
          if (size >= 0) partner = y;
        }
      }
      if (partner < 0) continue;
      absorb(x, partner, report.merged);
      changed = true;
    }
  }

  // Renumber: the surviving indices in id order, the surviving tensors in id order.
  std::vector<Index> new_id(dims.size(), -1);
  Network& out = result.network;
  for (std::size_t i = 0; i < dims.size(); ++i) {
    if (carriers[i].empty()) continue;
    new_id[i] = out.index_count();
    out.dimensions.push_back(dims[i]);
    if (!network.index_names.empty()) {
      std::string name;
      for (const Index part : fused_from[i]) {
        if (!name.empty()) name += '*';
        name += network.index_names[static_cast<std::size_t>(part)];
      }
      out.index_names.push_back(std::move(name));
    }
  }
  for (std::size_t t = 0; t < n; ++t) {
    if (!alive[t]) continue;
    std::vector<Index> tensor;
    for (const Index i : tensors[t].indices) tensor.push_back(new_id[static_cast<std::size_t>(i)]);
    out.tensors.push_back(std::move(tensor));
    result.values.push_back(std::move(tensors[t].values));
  }
  for (const Index i : network.output) out.output.push_back(new_id[static_cast<std::size_t>(i)]);
  validate(out, where);
  report.tensors_after = out.tensor_count();
  report.indices_after = out.index_count();
  report.rank_counts_after = detail::rank_counts(out.tensors);
  return result;
}

}  // namespace kspin::tnco
