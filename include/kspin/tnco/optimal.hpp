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
#include <functional>
#include <limits>
#include <vector>

namespace kspin::tnco {

namespace detail {

// The number of set bits. Without a popcount instruction in the target (no -mpopcnt, as in a
// plain -O3 build for x86-64) std::popcount is a call into libgcc, a fifth of the DP's time;
// the same bit trick inline is faster there.
inline int bit_count(std::uint64_t x) {
#if defined(__POPCNT__) || !(defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__)))
  return std::popcount(x);
#else
  x = x - ((x >> 1) & 0x5555555555555555ULL);
  x = (x & 0x3333333333333333ULL) + ((x >> 2) & 0x3333333333333333ULL);
  x = (x + (x >> 4)) & 0x0f0f0f0f0f0f0f0fULL;
  return static_cast<int>((x * 0x0101010101010101ULL) >> 56);
#endif
}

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
        total += bit_count(word) * (bits > 0 ? weight[0] : 0.0);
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
  // The DP over subsets; `product(a, b)` is the step's product in the units the costs are kept
  // in and `add` their sum.
  auto solve = [&](auto&& product, auto&& add) {
    for (std::size_t s = 1; s < subsets; ++s) {
      const std::size_t low = s & (~s + 1);
      if (s == low) continue;
      double best_cost = std::numeric_limits<double>::infinity(), best_width = std::numeric_limits<double>::infinity();
      std::size_t best_split = 0;
      // Every split once: A holds the lowest tensor of S, B = S - A is non-empty.
      for (std::size_t rest = s ^ low, sub = rest; sub != 0;) {
        sub = (sub - 1) & rest;  // the proper subsets of S - {lowest}, largest first
        const std::size_t a = sub | low;
        const std::size_t b = s ^ a;
        const double pair = product(a, b);
        if (objective == Objective::flops) {
          if (pair >= best_cost) continue;
          const double total = add(add(cost[a], cost[b]), pair);
          const double node_width = std::max({width[a], width[b], keep_log2[s]});
          if (total < best_cost || (total == best_cost && node_width < best_width)) {
            best_cost = total;
            best_width = node_width;
            best_split = a;
          }
        } else {
          const double node_width = std::max({width[a], width[b], keep_log2[s]});
          if (node_width > best_width) continue;
          const double total = add(add(cost[a], cost[b]), pair);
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
  };
  double total_weight = 0;
  for (const double w : weight) total_weight += w;
  // For F, the DP runs on plain doubles relative to 2^total_weight (every step's product is at
  // most that, and at least 2^-total_weight of it), which spares the log-sum of every split;
  // with very large dimensions, and for the width, it stays in log2 units (log2_add).
  if (objective == Objective::flops && total_weight <= 900) {
    for (int l = 0; l < m; ++l) cost[std::size_t{1} << l] = 0;  // a leaf costs nothing
    if (uniform) {
      // A table of 2^(k w - total) for the k indices of a step.
      std::vector<double> power;
      for (std::size_t k = 0; k <= bits; ++k) power.push_back(std::exp2(static_cast<double>(k) * (bits > 0 ? weight[0] : 0.0) - total_weight));
      solve(
          [&](std::size_t a, std::size_t b) {
            int count = 0;
            for (std::size_t w = 0; w < words; ++w) count += bit_count(keep_bits[a * words + w] | keep_bits[b * words + w]);
            return power[static_cast<std::size_t>(count)];
          },
          std::plus<double>{});
    } else {
      solve([&](std::size_t a, std::size_t b) { return std::exp2(set_weight(&keep_bits[a * words], &keep_bits[b * words]) - total_weight); },
            std::plus<double>{});
    }
  } else {
    for (int l = 0; l < m; ++l) cost[std::size_t{1} << l] = none;  // a leaf costs nothing
    solve([&](std::size_t a, std::size_t b) { return set_weight(&keep_bits[a * words], &keep_bits[b * words]); },
          [](double x, double y) { return log2_add(x, y); });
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
