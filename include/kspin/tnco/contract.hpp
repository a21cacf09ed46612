// kspin/tnco/contract.hpp - a small dense contractor: the numbers behind a Network, contracted
// pairwise along a path or summed term by term. It checks the cost model of cost.hpp on real
// data (tests) and carries the data of qsim.hpp's amplitude networks through simplification.
// It is no fast engine: one pairwise contraction loops over every assignment of the indices of
// both tensors, F multiply-adds (cost.hpp), so it is meant for small tensors.
//
// Data layout: a tensor's values are stored row-major in the order of its index list, the last
// index fastest: the entry at (j_0, ..., j_{r-1}) is values[((j_0 d_1 + j_1) d_2 + ...) + j_{r-1}].
// A tensor with no indices holds one value (a scalar).
#pragma once

#include "kspin/tnco/common.hpp"
#include "kspin/tnco/cost.hpp"
#include "kspin/tnco/network.hpp"
#include "kspin/tnco/path.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <string_view>
#include <vector>

namespace kspin::tnco {

using TensorValues = std::vector<std::complex<double>>;
// values[t] holds tensor t of a network, in the index order of network.tensors[t].
using NetworkValues = std::vector<TensorValues>;

struct DenseTensor {
  std::vector<Index> indices;  // index ids (of some network), no repeats
  TensorValues values;         // row-major over `indices`, last fastest
};

namespace detail {

// The dense contractor refuses tensors (and brute-force sums) beyond these sizes.
constexpr std::int64_t max_dense_entries = std::int64_t{1} << 30;
constexpr std::int64_t max_direct_terms = std::int64_t{1} << 22;

// The product of the dimensions of `indices`, or -1 when it exceeds `limit`.
inline std::int64_t product_up_to(const std::vector<Index>& indices, const std::vector<std::int64_t>& dimensions,
                                  std::int64_t limit) {
  std::int64_t product = 1;
  for (const Index i : indices) {
    const std::int64_t d = dimensions[static_cast<std::size_t>(i)];
    if (d > limit / product) return -1;
    product *= d;
  }
  return product;
}

inline std::int64_t checked_size(const std::vector<Index>& indices, const std::vector<std::int64_t>& dimensions,
                                 std::string_view where, std::string_view what) {
  const std::int64_t size = product_up_to(indices, dimensions, max_dense_entries);
  require(size >= 0, where, what, " would have more than 2^30 entries, beyond the dense contractor");
  return size;
}

// Row-major strides of `indices`: stride[k] = product of the dimensions after position k.
inline std::vector<std::int64_t> row_major_strides(const std::vector<Index>& indices,
                                                   const std::vector<std::int64_t>& dimensions) {
  std::vector<std::int64_t> strides(indices.size(), 1);
  for (std::size_t k = indices.size(); k-- > 1;)
    strides[k - 1] = strides[k] * dimensions[static_cast<std::size_t>(indices[k])];
  return strides;
}

// The stride of `index` in a tensor with `indices` (0 when absent: the entry does not vary).
inline std::int64_t stride_of(Index index, const std::vector<Index>& indices, const std::vector<std::int64_t>& strides) {
  const auto it = std::find(indices.begin(), indices.end(), index);
  return it == indices.end() ? 0 : strides[static_cast<std::size_t>(it - indices.begin())];
}

inline void require_tensor(const DenseTensor& tensor, const std::vector<std::int64_t>& dimensions,
                           std::string_view where, std::string_view name) {
  for (std::size_t k = 0; k < tensor.indices.size(); ++k) {
    const Index i = tensor.indices[k];
    require(i >= 0 && static_cast<std::size_t>(i) < dimensions.size(), where, name, " has index id ", i,
            " outside [0, ", dimensions.size(), ")");
    require(std::find(tensor.indices.begin(), tensor.indices.begin() + static_cast<std::ptrdiff_t>(k), i) ==
                tensor.indices.begin() + static_cast<std::ptrdiff_t>(k),
            where, name, " repeats index ", i);
  }
  const std::int64_t size = checked_size(tensor.indices, dimensions, where, name);
  require(static_cast<std::int64_t>(tensor.values.size()) == size, where, name, " has ", tensor.values.size(),
          " values, its indices call for ", size);
}

// out[result] += a[...] * b[...] over every assignment of the union of the indices of a and b;
// indices of the union outside `result` are summed. No validation (the callers do it).
inline DenseTensor contract_unchecked(const DenseTensor& a, const DenseTensor& b, const std::vector<Index>& result,
                                      const std::vector<std::int64_t>& dimensions) {
  std::vector<Index> all = a.indices;
  for (const Index i : b.indices)
    if (std::find(all.begin(), all.end(), i) == all.end()) all.push_back(i);
  const std::vector<std::int64_t> a_strides = row_major_strides(a.indices, dimensions);
  const std::vector<std::int64_t> b_strides = row_major_strides(b.indices, dimensions);
  const std::vector<std::int64_t> r_strides = row_major_strides(result, dimensions);
  const std::size_t n = all.size();
  std::vector<std::int64_t> da(n), db(n), dr(n), extent(n);
  for (std::size_t k = 0; k < n; ++k) {
    da[k] = stride_of(all[k], a.indices, a_strides);
    db[k] = stride_of(all[k], b.indices, b_strides);
    dr[k] = stride_of(all[k], result, r_strides);
    extent[k] = dimensions[static_cast<std::size_t>(all[k])];
  }
  std::int64_t result_size = 1;
  for (const Index i : result) result_size *= dimensions[static_cast<std::size_t>(i)];
  DenseTensor out{result, TensorValues(static_cast<std::size_t>(result_size), {0.0, 0.0})};
  // An odometer over `all`, the last index fastest, moving the three offsets along.
  std::vector<std::int64_t> digit(n, 0);
  std::int64_t oa = 0, ob = 0, orr = 0;
  while (true) {
    out.values[static_cast<std::size_t>(orr)] +=
        a.values[static_cast<std::size_t>(oa)] * b.values[static_cast<std::size_t>(ob)];
    bool advanced = false;
    for (std::size_t k = n; k-- > 0;) {
      if (++digit[k] < extent[k]) {
        oa += da[k];
        ob += db[k];
        orr += dr[k];
        advanced = true;
        break;
      }
      oa -= da[k] * (extent[k] - 1);
      ob -= db[k] * (extent[k] - 1);
      orr -= dr[k] * (extent[k] - 1);
      digit[k] = 0;
    }
    if (!advanced) return out;
  }
}

}  // namespace detail

// Contracts a and b into a tensor over `result_indices` (in that order): every index of a or b
// that is not in `result_indices` is summed; an index on both and in the result is a Hadamard
// (diagonal) product. Throws std::invalid_argument for an index id outside `dimensions`, a
// repeated index, values of the wrong size, a result index on neither tensor, or a result above
// 2^30 entries.
inline DenseTensor contract_pair(const DenseTensor& a, const DenseTensor& b, const std::vector<Index>& result_indices,
                                 const std::vector<std::int64_t>& dimensions) {
  constexpr std::string_view where = "contract_pair";
  detail::require_tensor(a, dimensions, where, "the first tensor");
  detail::require_tensor(b, dimensions, where, "the second tensor");
  DenseTensor result_shape{result_indices, {}};
  for (const Index i : result_indices) {
    const bool on_a = std::find(a.indices.begin(), a.indices.end(), i) != a.indices.end();
    const bool on_b = std::find(b.indices.begin(), b.indices.end(), i) != b.indices.end();
    detail::require(on_a || on_b, where, "result index ", i, " is on neither tensor");
  }
  result_shape.values.resize(static_cast<std::size_t>(
      detail::checked_size(result_indices, dimensions, where, "the result")));
  detail::require_tensor(result_shape, dimensions, where, "the result");
  return detail::contract_unchecked(a, b, result_indices, dimensions);
}

// The same tensor with its indices in `order` (a permutation of tensor.indices).
inline DenseTensor permute(const DenseTensor& tensor, const std::vector<Index>& order,
                           const std::vector<std::int64_t>& dimensions) {
  std::vector<Index> a = tensor.indices, b = order;
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  detail::require(a == b, "permute", "the new order is no permutation of the tensor's indices");
  const DenseTensor one{{}, {{1.0, 0.0}}};
  return contract_pair(tensor, one, order, dimensions);
}

namespace detail {
inline void require_values(const Network& network, const NetworkValues& values, std::string_view where) {
  validate(network, where);
  require(values.size() == network.tensors.size(), where, "there are ", values.size(), " value arrays for ",
          network.tensors.size(), " tensors");
  for (std::size_t t = 0; t < values.size(); ++t) {
    const std::int64_t size = product_up_to(network.tensors[t], network.dimensions, max_dense_entries);
    require(size >= 0, where, "tensor ", t, " has more than 2^30 entries, beyond the dense contractor");
    require(static_cast<std::int64_t>(values[t].size()) == size, where, "tensor ", t, " has ", values[t].size(),
            " values, its indices call for ", size);
  }
}
}  // namespace detail

// Contracts the network along a complete SSA path. At each step the result keeps an index when it
// is an output or another live tensor still carries it (a hyperedge stays until its last carrier)
// and sums it otherwise: the rule of cost.hpp's ContractionState, which decides it here too.
// Returns the final tensor over network.output, in output order. A single-tensor network (no
// steps) has its non-output indices summed. Throws std::invalid_argument for a bad network, bad
// values, a bad path or an intermediate above 2^30 entries.
inline DenseTensor contract_along(const Network& network, const NetworkValues& values, const SsaPath& path) {
  constexpr std::string_view where = "contract_along";
  detail::require_values(network, values, where);
  validate_ssa_path(network.tensor_count(), path, "contract_along: path");
  detail::ContractionState state(network);
  std::vector<DenseTensor> live;
  live.reserve(2 * network.tensors.size());
  for (std::size_t t = 0; t < network.tensors.size(); ++t) live.push_back({network.tensors[t], values[t]});
  for (const PathStep& step : path.steps) {
    const Index created = state.contract(step[0], step[1]);
    const std::vector<Index>& kept = state.indices(created);
    detail::checked_size(kept, network.dimensions, where, "an intermediate");
    live.push_back(detail::contract_unchecked(live[static_cast<std::size_t>(step[0])],
                                              live[static_cast<std::size_t>(step[1])], kept, network.dimensions));
    live[static_cast<std::size_t>(step[0])] = {};  // free what is no longer needed
    live[static_cast<std::size_t>(step[1])] = {};
  }
  const DenseTensor one{{}, {{1.0, 0.0}}};
  detail::checked_size(network.output, network.dimensions, where, "the output");
  return detail::contract_unchecked(live.back(), one, network.output, network.dimensions);
}

// The brute-force contraction: for every assignment of all indices, the product of every
// tensor's entry, added into the output entry. For tests; throws std::invalid_argument when
// there would be more than 2^22 terms (or for a bad network or bad values).
inline DenseTensor contract_directly(const Network& network, const NetworkValues& values) {
  constexpr std::string_view where = "contract_directly";
  detail::require_values(network, values, where);
  std::vector<Index> all(static_cast<std::size_t>(network.index_count()));
  for (Index i = 0; i < network.index_count(); ++i) all[static_cast<std::size_t>(i)] = i;
  const std::int64_t terms = detail::product_up_to(all, network.dimensions, detail::max_direct_terms);
  detail::require(terms >= 0, where, "the sum would have more than 2^22 terms");
  std::vector<std::vector<std::int64_t>> strides;
  for (const std::vector<Index>& tensor : network.tensors) {
    const std::vector<std::int64_t> row = detail::row_major_strides(tensor, network.dimensions);
    std::vector<std::int64_t> per_index(all.size(), 0);
    for (std::size_t k = 0; k < tensor.size(); ++k) per_index[static_cast<std::size_t>(tensor[k])] = row[k];
    strides.push_back(std::move(per_index));
  }
  const std::vector<std::int64_t> out_row = detail::row_major_strides(network.output, network.dimensions);
  std::vector<std::int64_t> out_stride(all.size(), 0);
  for (std::size_t k = 0; k < network.output.size(); ++k) out_stride[static_cast<std::size_t>(network.output[k])] = out_row[k];
  DenseTensor out{network.output, TensorValues(static_cast<std::size_t>(
                                      detail::product_up_to(network.output, network.dimensions, terms)), {0.0, 0.0})};
  std::vector<std::int64_t> digit(all.size(), 0);
  for (std::int64_t term = 0; term < terms; ++term) {
    // Decode `term` (last index fastest) into the assignment, then multiply the entries.
    std::int64_t rest = term;
    for (std::size_t k = all.size(); k-- > 0;) {
      digit[k] = rest % network.dimensions[k];
      rest /= network.dimensions[k];
    }
    std::complex<double> product(1.0, 0.0);
    for (std::size_t t = 0; t < network.tensors.size(); ++t) {
      std::int64_t offset = 0;
      for (const Index i : network.tensors[t]) offset += digit[static_cast<std::size_t>(i)] * strides[t][static_cast<std::size_t>(i)];
      product *= values[t][static_cast<std::size_t>(offset)];
    }
    std::int64_t offset = 0;
    for (const Index i : network.output) offset += digit[static_cast<std::size_t>(i)] * out_stride[static_cast<std::size_t>(i)];
    out.values[static_cast<std::size_t>(offset)] += product;
  }
  return out;
}

}  // namespace kspin::tnco
