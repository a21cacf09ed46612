// kspin/tnco/network.hpp - a tensor network as plain data: each tensor a list of index ids, each
// index a positive dimension, and the open (output) indices (App. E: the graph G = (V, E, w) whose
// vertices are tensors and whose edges are shared indices, w = log2 of the dimension).
//
// An index on two tensors is an edge; an index on three or more is a hyperedge (a shared copy
// index, as in qsim's diagonal gates or cotengra's hypergraphs); an index on one tensor that is
// not an output is summed when that tensor is first contracted. An output index stays open to the
// end. The network is "closed" when there are no outputs (the contraction gives a scalar).
#pragma once

#include "kspin/tnco/common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_set>
#include <vector>

namespace kspin::tnco {

struct Network {
  std::vector<std::vector<Index>> tensors;  // tensor t = the ids of its indices (no repeats)
  std::vector<std::int64_t> dimensions;     // dimensions[i] = size of index i (>= 1)
  std::vector<Index> output;                // the open indices, in output order (no repeats)
  // Empty, or one unique non-empty label per index (einsum letters, JSON names); the writers
  // make labels up when it is empty.
  std::vector<std::string> index_names;

  Index tensor_count() const { return static_cast<Index>(tensors.size()); }
  Index index_count() const { return static_cast<Index>(dimensions.size()); }
};

// Throws std::invalid_argument naming the first problem: no tensors, a dimension < 1, an index id
// out of range, an index repeated within one tensor (a trace: take it before), an index used by
// no tensor, an output index repeated or on no tensor, index_names of the wrong size, empty or
// repeated. `where` prefixes the message (a file name, for the readers).
inline void validate(const Network& network, std::string_view where = "Network") {
  const Index index_count = network.index_count();
  detail::require(network.tensor_count() >= 1, where, "the network has no tensors");
  for (Index i = 0; i < index_count; ++i)
    detail::require(network.dimensions[static_cast<std::size_t>(i)] >= 1, where, "index ", i,
                    " has dimension ", network.dimensions[static_cast<std::size_t>(i)], " (must be >= 1)");
  std::vector<Index> uses(static_cast<std::size_t>(index_count), 0);
  std::vector<Index> last_tensor(static_cast<std::size_t>(index_count), -1);
  for (Index t = 0; t < network.tensor_count(); ++t) {
    for (const Index i : network.tensors[static_cast<std::size_t>(t)]) {
      detail::require(i >= 0 && i < index_count, where, "tensor ", t, " has index id ", i, " outside [0, ",
                      index_count, ")");
      detail::require(last_tensor[static_cast<std::size_t>(i)] != t, where, "tensor ", t, " repeats index ", i,
                      " (a trace; sum it out before building the network)");
      last_tensor[static_cast<std::size_t>(i)] = t;
      ++uses[static_cast<std::size_t>(i)];
    }
  }
  for (Index i = 0; i < index_count; ++i)
    detail::require(uses[static_cast<std::size_t>(i)] > 0, where, "index ", i, " is on no tensor");
  std::vector<char> in_output(static_cast<std::size_t>(index_count), 0);
  for (const Index i : network.output) {
    detail::require(i >= 0 && i < index_count, where, "output index id ", i, " outside [0, ", index_count, ")");
    detail::require(!in_output[static_cast<std::size_t>(i)], where, "output repeats index ", i);
    in_output[static_cast<std::size_t>(i)] = 1;
  }
  if (!network.index_names.empty()) {
    detail::require(static_cast<Index>(network.index_names.size()) == index_count, where, "index_names has ",
                    network.index_names.size(), " labels for ", index_count, " indices");
    std::unordered_set<std::string_view> seen;
    for (Index i = 0; i < index_count; ++i) {
      const std::string& name = network.index_names[static_cast<std::size_t>(i)];
      detail::require(!name.empty(), where, "index ", i, " has an empty name");
      detail::require(seen.insert(name).second, where, "index name '", name, "' is used twice");
    }
  }
}

// log2 of every index dimension: the edge weights w of the tensor graph.
inline std::vector<double> log2_dimensions(const Network& network) {
  std::vector<double> weights(network.dimensions.size());
  for (std::size_t i = 0; i < weights.size(); ++i) weights[i] = std::log2(static_cast<double>(network.dimensions[i]));
  return weights;
}

// How many tensors carry each index (2 for an ordinary edge, >= 3 for a hyperedge).
inline std::vector<Index> index_multiplicity(const Network& network) {
  std::vector<Index> uses(network.dimensions.size(), 0);
  for (const std::vector<Index>& tensor : network.tensors)
    for (const Index i : tensor) ++uses[static_cast<std::size_t>(i)];
  return uses;
}

// The label of index i: its name, or a generated one ("i<id>") when the network has none.
inline std::string index_label(const Network& network, Index i) {
  if (!network.index_names.empty()) return network.index_names[static_cast<std::size_t>(i)];
  std::string label = "i";  // not "i" + std::to_string(i), on which GCC 12 warns falsely
  label += std::to_string(i);
  return label;
}

}  // namespace kspin::tnco
