// kspin/tnco/cost.hpp - the cost of a contraction path, counted exactly (App. E, Eq. 18):
//   F      = sum over the pairwise contractions of the product of the dimensions of every index
//            of the two tensors (contracted and kept), no factor 2: cotengra's total_flops() and
//            RLSolver's count;
//   opt_einsum's opt_cost = sum of that product times 2 when the step sums an index (an inner
//            product) and times 1 when it sums none (an outer or Hadamard product), so 2F on
//            networks whose every step sums an index;
//   width  = log2 of the largest intermediate (a result of a pairwise contraction); a network of
//            one tensor, which no step contracts, has that tensor's width (and F = 0: its cost
//            is defined, not the log of nothing);
//   write  = sum of the sizes of the intermediates (cotengra's total_write).
// All are ScaledNumbers, so huge networks do not overflow.
#pragma once

#include "kspin/tnco/common.hpp"
#include "kspin/tnco/network.hpp"
#include "kspin/tnco/path.hpp"
#include "kspin/tnco/scaled_number.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace kspin::tnco {

struct ContractionCost {
  ScaledNumber flops;            // F
  ScaledNumber opt_einsum_cost;  // opt_einsum's opt_cost
  ScaledNumber total_write;      // sum of the intermediate sizes
  double log2_width = -std::numeric_limits<double>::infinity();  // log2 of the largest intermediate

  double log10_flops() const { return flops.log10(); }
  double log10_opt_einsum_cost() const { return opt_einsum_cost.log10(); }
  double log10_total_write() const { return total_write.log10(); }
};

namespace detail {

// A contraction in progress: the live tensors (by SSA id) with their sorted index lists, and for
// every index the number of live tensors that carry it. Contracting a and b creates the next id;
// the result keeps an index when another live tensor carries it or it is an output, and sums it
// otherwise.
class ContractionState {
 public:
  explicit ContractionState(const Network& network)
      : log2_dimensions_(log2_dimensions(network)), multiplicity_(index_multiplicity(network)),
        is_output_(network.dimensions.size(), 0), dimensions_(network.dimensions.begin(), network.dimensions.end()) {
    for (const Index i : network.output) is_output_[static_cast<std::size_t>(i)] = 1;
    const std::size_t n = network.tensors.size();
    indices_.reserve(2 * n);
    log2_sizes_.reserve(2 * n);
    alive_.reserve(2 * n);
    for (const std::vector<Index>& tensor : network.tensors) {
      std::vector<Index> sorted = tensor;
      std::sort(sorted.begin(), sorted.end());
      log2_sizes_.push_back(log2_size_of(sorted));
      indices_.push_back(std::move(sorted));
      alive_.push_back(1);
    }
  }

  Index id_count() const { return static_cast<Index>(indices_.size()); }
  bool alive(Index id) const { return alive_[static_cast<std::size_t>(id)] != 0; }
  const std::vector<Index>& indices(Index id) const { return indices_[static_cast<std::size_t>(id)]; }
  double log2_size(Index id) const { return log2_sizes_[static_cast<std::size_t>(id)]; }
  Index multiplicity(Index index) const { return multiplicity_[static_cast<std::size_t>(index)]; }
  bool is_output(Index index) const { return is_output_[static_cast<std::size_t>(index)] != 0; }
  double log2_dimension(Index index) const { return log2_dimensions_[static_cast<std::size_t>(index)]; }
  double dimension(Index index) const { return dimensions_[static_cast<std::size_t>(index)]; }

  // Whether contracting a and b keeps `index` (carried by `carriers` of the two, 1 or 2).
  bool keeps(Index index, Index carriers) const {
    return is_output(index) || multiplicity(index) > carriers;
  }

  // log2 of the product of the dimensions of all indices of a and b, and of the result's.
  struct PairSizes {
    double log2_union = 0;
    double log2_result = 0;
    bool sums_an_index = false;
  };
  PairSizes pair_sizes(Index a, Index b) const {
    PairSizes sizes;
    visit_union(a, b, [&](Index index, Index carriers) {
      const double w = log2_dimension(index);
      sizes.log2_union += w;
      if (keeps(index, carriers)) sizes.log2_result += w; else sizes.sums_an_index = true;
    });
    return sizes;
  }

  // The exact product of the dimensions of all indices of a and b.
  ScaledNumber union_product(Index a, Index b) const {
    ScaledNumber product(1.0);
    visit_union(a, b, [&](Index index, Index) { product *= dimension(index); });
    return product;
  }

  // Contracts a and b into the next id and returns it.
  Index contract(Index a, Index b) {
    std::vector<Index> result;
    result.reserve(indices(a).size() + indices(b).size());
    double log2_result = 0;
    visit_union(a, b, [&](Index index, Index carriers) {
      const bool kept = keeps(index, carriers);
      multiplicity_[static_cast<std::size_t>(index)] -= carriers - (kept ? 1 : 0);
      if (kept) {
        result.push_back(index);
        log2_result += log2_dimension(index);
      }
    });
    alive_[static_cast<std::size_t>(a)] = 0;
    alive_[static_cast<std::size_t>(b)] = 0;
    indices_.push_back(std::move(result));
    log2_sizes_.push_back(log2_result);
    alive_.push_back(1);
    return id_count() - 1;
  }

  // Calls f(index, carriers) for every index of a or b, in increasing order.
  template <class F> void visit_union(Index a, Index b, F&& f) const {
    const std::vector<Index>& x = indices(a);
    const std::vector<Index>& y = indices(b);
    std::size_t i = 0, j = 0;
    while (i < x.size() || j < y.size()) {
      if (j == y.size() || (i < x.size() && x[i] < y[j])) {
        f(x[i++], Index{1});
      } else if (i == x.size() || y[j] < x[i]) {
        f(y[j++], Index{1});
      } else {
        f(x[i], Index{2});
        ++i;
        ++j;
      }
    }
  }

 private:
  double log2_size_of(const std::vector<Index>& list) const {
    double total = 0;
    for (const Index i : list) total += log2_dimension(i);
    return total;
  }

  std::vector<double> log2_dimensions_;
  std::vector<Index> multiplicity_;
  std::vector<char> is_output_;
  std::vector<double> dimensions_;
  std::vector<std::vector<Index>> indices_;
  std::vector<double> log2_sizes_;
  std::vector<char> alive_;
};

}  // namespace detail

// The exact cost of a complete SSA path on `network` (both validated; std::invalid_argument on
// a bad one).
inline ContractionCost contraction_cost(const Network& network, const SsaPath& path) {
  validate(network);
  validate_ssa_path(network.tensor_count(), path, "contraction_cost: path");
  detail::ContractionState state(network);
  ContractionCost cost;
  for (const PathStep& step : path.steps) {
    const detail::ContractionState::PairSizes sizes = state.pair_sizes(step[0], step[1]);
    const ScaledNumber product = state.union_product(step[0], step[1]);
    cost.flops += product;
    cost.opt_einsum_cost += sizes.sums_an_index ? product * ScaledNumber(2.0) : product;
    const Index result = state.contract(step[0], step[1]);
    ScaledNumber written(1.0);
    for (const Index i : state.indices(result)) written *= state.dimension(i);
    cost.total_write += written;
    cost.log2_width = std::max(cost.log2_width, state.log2_size(result));
  }
  if (path.steps.empty() && network.tensor_count() == 1) cost.log2_width = state.log2_size(0);
  return cost;
}

// The cost of a complete linear (opt_einsum) path.
inline ContractionCost contraction_cost(const Network& network, const LinearPath& path) {
  return contraction_cost(network, linear_to_ssa(network.tensor_count(), path, "contraction_cost: path"));
}

}  // namespace kspin::tnco
