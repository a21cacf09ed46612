// kspin/tnco/optimal.hpp - the exact optimum over all contraction trees (outer products included)
// by dynamic programming over subsets, for small networks: O(3^n) time, O(2^n) memory. It checks
// the other optimizers in the tests, and re-contracts small subtrees optimally in the partition
// search's refinement.
//
// For a subset S of the tensors, the tensor it contracts to keeps the indices of S that are also
// on a tensor outside S or are external (outputs), and
//     cost(S) = min over splits S = A + B of cost(A) + cost(B) + prod dims(keep(A) u keep(B)).
// The DP is exact for the objective's first criterion (F, or the width); the second one only
// breaks ties between equally good splits.
#pragma once

#include "kspin/tnco/common.hpp"
#include "kspin/tnco/cost.hpp"
#include "kspin/tnco/network.hpp"
#include "kspin/tnco/path.hpp"
#include "kspin/tnco/search.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace kspin::tnco {

namespace detail {

// log2(2^a + 2^b), with -inf for an empty sum.
inline double log2_add(double a, double b) {
  if (a < b) std::swap(a, b);
  if (b == -std::numeric_limits<double>::infinity()) return a;
  return a + std::log2(1.0 + std::exp2(b - a));
}

// The optimal tree over `leaves` (each a list of global index ids) whose result keeps the
// indices in `external` (and those on two or more leaves' complements, see above), as an SSA
// path over leaf positions 0..m-1. `log2_dimensions` is indexed by global index id. m <= 24.
inline SsaPath optimal_subtree(const std::vector<const std::vector<Index>*>& leaves, const std::vector<Index>& external,
                               const std::vector<double>& log2_dimensions, Objective objective) {
  const int m = static_cast<int>(leaves.size());
  require(m >= 1 && m <= 24, "optimal_subtree", "needs 1 to 24 tensors, got ", m);
  SsaPath path;
  if (m == 1) return path;
  // Local bit ids of the indices involved.
  std::vector<Index> globals;
  for (const std::vector<Index>* leaf : leaves) globals.insert(globals.end(), leaf->begin(), leaf->end());
  std::sort(globals.begin(), globals.end());
  globals.erase(std::unique(globals.begin(), globals.end()), globals.end());
  const std::size_t bits = globals.size();
  const std::size_t words = std::max<std::size_t>(1, (bits + 63) / 64);
  auto local = [&](Index global) {
    return static_cast<std::size_t>(std::lower_bound(globals.begin(), globals.end(), global) - globals.begin());
  };
  std::vector<double> weight(bits);
  bool uniform = true;
  for (std::size_t b = 0; b < bits; ++b) {
    weight[b] = log2_dimensions[static_cast<std::size_t>(globals[b])];
    uniform = uniform && weight[b] == weight[0];
  }
  const std::size_t subsets = std::size_t{1} << m;
  std::vector<std::uint64_t> union_bits(subsets * words, 0), keep_bits(subsets * words, 0), ext(words, 0);
  for (const Index g : external) {
    const auto it = std::lower_bound(globals.begin(), globals.end(), g);
    if (it != globals.end() && *it == g) {
      const std::size_t b = static_cast<std::size_t>(it - globals.begin());
      ext[b / 64] |= std::uint64_t{1} << (b % 64);
    }
  }
  for (int l = 0; l < m; ++l)
    for (const Index g : *leaves[static_cast<std::size_t>(l)]) {
      const std::size_t b = local(g);
      union_bits[(std::size_t{1} << l) * words + b / 64] |= std::uint64_t{1} << (b % 64);
    }
  for (std::size_t s = 1; s < subsets; ++s) {
    const std::size_t low = s & (~s + 1);
    if (s == low) continue;
    for (std::size_t w = 0; w < words; ++w) union_bits[s * words + w] = union_bits[(s ^ low) * words + w] | union_bits[low * words + w];
  }
  auto set_weight = [&](const std::uint64_t* x, const std::uint64_t* y) {  // weight of x | y (y may be null)
    double total = 0;
    for (std::size_t w = 0; w < words; ++w) {
      std::uint64_t word = x[w] | (y != nullptr ? y[w] : 0);
      if (uniform) {
        total += std::popcount(word) * (bits > 0 ? weight[0] : 0.0);
      } else {
        while (word != 0) {
          total += weight[w * 64 + static_cast<std::size_t>(std::countr_zero(word))];
          word &= word - 1;
        }
      }
    }
    return total;
  };
  const std::size_t full = subsets - 1;
  std::vector<double> keep_log2(subsets, 0);
  for (std::size_t s = 1; s < subsets; ++s) {
    const std::size_t complement = full ^ s;
    // A single tensor enters its first contraction with all its indices, also those only it has.
    const bool single = (s & (s - 1)) == 0;
    for (std::size_t w = 0; w < words; ++w)
      keep_bits[s * words + w] =
          single ? union_bits[s * words + w] : union_bits[s * words + w] & (union_bits[complement * words + w] | ext[w]);
    keep_log2[s] = set_weight(&keep_bits[s * words], nullptr);
  }
  constexpr double none = -std::numeric_limits<double>::infinity();
  std::vector<double> cost(subsets, std::numeric_limits<double>::infinity()), width(subsets, none);
  std::vector<std::uint32_t> split(subsets, 0);
  for (int l = 0; l < m; ++l) cost[std::size_t{1} << l] = none;  // a leaf costs nothing
  for (std::size_t s = 1; s < subsets; ++s) {
    const std::size_t low = s & (~s + 1);
    if (s == low) continue;
    double best_cost = std::numeric_limits<double>::infinity(), best_width = std::numeric_limits<double>::infinity();
    std::size_t best_split = 0;
    // Every split once: A holds the lowest tensor of S, B = S - A is non-empty.
    for (std::size_t a = (s - 1) & s; a != 0; a = (a - 1) & s) {
      if ((a & low) == 0) continue;
      const std::size_t b = s ^ a;
      const double pair = set_weight(&keep_bits[a * words], &keep_bits[b * words]);
      if (objective == Objective::flops) {
        if (pair >= best_cost) continue;
        const double total = log2_add(log2_add(cost[a], cost[b]), pair);
        const double node_width = std::max({width[a], width[b], keep_log2[s]});
        if (total < best_cost || (total == best_cost && node_width < best_width)) {
          best_cost = total;
          best_width = node_width;
          best_split = a;
        }
      } else {
        const double node_width = std::max({width[a], width[b], keep_log2[s]});
        if (node_width > best_width) continue;
        const double total = log2_add(log2_add(cost[a], cost[b]), pair);
        if (node_width < best_width || total < best_cost) {
          best_cost = total;
          best_width = node_width;
          best_split = a;
        }
      }
    }
    cost[s] = best_cost;
    width[s] = best_width;
    split[s] = static_cast<std::uint32_t>(best_split);
  }
  // Post-order: children before parents, SSA ids in creation order.
  Index next_id = m;
  auto emit = [&](auto&& self, std::size_t s) -> Index {
    if ((s & (s - 1)) == 0) return std::countr_zero(s);
    const Index left = self(self, split[s]);
    const Index right = self(self, s ^ split[s]);
    path.steps.push_back({left, right});
    return next_id++;
  };
  emit(emit, full);
  return path;
}

}  // namespace detail

// The optimal path of a network of at most max_tensors tensors (<= 24; 3^n work: 16 tensors
// take about a second).
inline SsaPath optimal_path(const Network& network, Objective objective = Objective::flops, Index max_tensors = 16) {
  validate(network);
  detail::require(max_tensors >= 1 && max_tensors <= 24, "optimal_path", "max_tensors must lie in [1, 24]");
  detail::require(network.tensor_count() <= max_tensors, "optimal_path", "the exact optimum is for networks of at most ",
                  max_tensors, " tensors; this one has ", network.tensor_count(), " (use greedy or partition)");
  std::vector<std::vector<Index>> sorted = network.tensors;
  std::vector<const std::vector<Index>*> leaves;
  for (std::vector<Index>& tensor : sorted) {
    std::sort(tensor.begin(), tensor.end());
    leaves.push_back(&tensor);
  }
  return detail::optimal_subtree(leaves, network.output, log2_dimensions(network), objective);
}

}  // namespace kspin::tnco
