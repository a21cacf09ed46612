// kspin/tnco/rlsolver.hpp - networks as RLSolver's adjacency lists: a Python list of lists, row
// i = the tensors adjacent to tensor i; each adjacent pair is one index (of dimension 2 by
// default); closed. Errors as in formats.hpp.
#pragma once

#include "kspin/core/text_io.hpp"
#include "kspin/tnco/common.hpp"
#include "kspin/tnco/literal.hpp"
#include "kspin/tnco/network.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace kspin::tnco {

// Reads RLSolver's adjacency lists: a Python list of lists, row i = the ids of the tensors
// adjacent to tensor i, e.g. [[1, 2], [0], [0]]. Each adjacent pair {i, j} is one index of
// dimension `bond_dimension`, created in the order row i < j is met; tensor t carries its indices
// in the order of its row; no output (closed). Throws std::invalid_argument
// ("<source>:<line>: ...") for a malformed literal, no rows, an id outside [0, rows), a self-loop,
// a repeated neighbour, or an asymmetric pair (i lists j but j does not list i).
inline Network parse_rlsolver(std::string_view text, std::string_view source = "RLSolver list",
                              std::int64_t bond_dimension = 2) {
  detail::require(bond_dimension >= 1, "parse_rlsolver", "bond_dimension must be >= 1, got ", bond_dimension);
  const detail::LiteralNode root = detail::parse_literal(text, source);
  if (!root.is_sequence) detail::fail_at(source, root.line, "expected a list of lists, found the number ", root.value);
  const std::size_t n = root.items.size();
  if (n == 0) detail::fail_at(source, root.line, "the list is empty (no tensors)");
  std::vector<std::vector<Index>> rows(n);
  for (std::size_t i = 0; i < n; ++i) {
    const detail::LiteralNode& row = root.items[i];
    if (!row.is_sequence) detail::fail_at(source, row.line, "row ", i, " must be a list of ids, found ", row.value);
    for (const detail::LiteralNode& entry : row.items) {
      if (entry.is_sequence) detail::fail_at(source, entry.line, "row ", i, " holds a nested list where an id was expected");
      if (entry.value < 0 || entry.value >= static_cast<long long>(n))
        detail::fail_at(source, entry.line, "row ", i, " lists tensor ", entry.value, ", outside [0, ", n, ")");
      const Index j = static_cast<Index>(entry.value);
      if (j == static_cast<Index>(i)) detail::fail_at(source, entry.line, "row ", i, " lists itself (a self-loop)");
      if (std::find(rows[i].begin(), rows[i].end(), j) != rows[i].end())
        detail::fail_at(source, entry.line, "row ", i, " lists tensor ", j, " twice");
      rows[i].push_back(j);
    }
  }
  Network network;
  network.tensors.resize(n);
  std::map<std::pair<Index, Index>, Index> index_of;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < rows[i].size(); ++k) {
      const Index j = rows[i][k];
      const std::vector<Index>& back = rows[static_cast<std::size_t>(j)];
      if (std::find(back.begin(), back.end(), static_cast<Index>(i)) == back.end())
        detail::fail_at(source, root.items[i].items[k].line, "row ", i, " lists tensor ", j, " but row ", j,
                        " does not list ", i, " (the adjacency must be symmetric)");
      const std::pair<Index, Index> key(std::min<Index>(static_cast<Index>(i), j), std::max<Index>(static_cast<Index>(i), j));
      auto [it, inserted] = index_of.emplace(key, network.index_count());
      if (inserted) network.dimensions.push_back(bond_dimension);
      network.tensors[i].push_back(it->second);
    }
  }
  validate(network, source);
  return network;
}

inline Network read_rlsolver_file(const std::filesystem::path& path, std::int64_t bond_dimension = 2) {
  return parse_rlsolver(detail::read_text_file(path), path.string(), bond_dimension);
}

// Writes the adjacency lists on one line, "[[19, 20, 3], [20, 43, 6], ...]", row t listing the
// other carrier of each index of tensor t in order. The format holds a plain graph, so this
// throws std::invalid_argument for an output, an index not on exactly two tensors, two tensors
// sharing two indices, or dimensions that are not all equal (the reader's bond_dimension).
inline std::string format_rlsolver(const Network& network) {
  constexpr std::string_view where = "format_rlsolver";
  validate(network, where);
  detail::require(network.output.empty(), where, "the network has outputs; RLSolver lists are closed networks");
  std::vector<std::vector<Index>> carriers(network.dimensions.size());
  for (Index t = 0; t < network.tensor_count(); ++t)
    for (const Index i : network.tensors[static_cast<std::size_t>(t)]) carriers[static_cast<std::size_t>(i)].push_back(t);
  for (Index i = 0; i < network.index_count(); ++i) {
    detail::require(carriers[static_cast<std::size_t>(i)].size() == 2, where, "index ", i, " is on ",
                    carriers[static_cast<std::size_t>(i)].size(), " tensors; each must be on exactly two");
    detail::require(network.dimensions[static_cast<std::size_t>(i)] == network.dimensions[0], where, "index ", i,
                    " has dimension ", network.dimensions[static_cast<std::size_t>(i)], " and index 0 has ",
                    network.dimensions[0], "; the format carries one dimension for all");
  }
  std::string out = "[";
  for (Index t = 0; t < network.tensor_count(); ++t) {
    if (t > 0) out += ", ";
    out += '[';
    std::vector<Index> neighbours;
    for (const Index i : network.tensors[static_cast<std::size_t>(t)]) {
      const std::vector<Index>& pair = carriers[static_cast<std::size_t>(i)];
      const Index other = pair[0] == t ? pair[1] : pair[0];
      detail::require(std::find(neighbours.begin(), neighbours.end(), other) == neighbours.end(), where, "tensors ",
                      t, " and ", other, " share two indices; an adjacency list holds one");
      if (!neighbours.empty()) out += ", ";
      out += std::to_string(other);
      neighbours.push_back(other);
    }
    out += ']';
  }
  out += "]\n";
  return out;
}

inline void write_rlsolver_file(const std::filesystem::path& path, const Network& network) {
  detail::write_text_file(path, format_rlsolver(network));
}

}  // namespace kspin::tnco
