// tests/tnco/support.hpp - small networks the TNCO tests share.
#pragma once

#include "kspin/core/random.hpp"
#include "kspin/tnco/network.hpp"

#include <algorithm>
#include <vector>

namespace kspin::tnco::test {

// A connected random network of `tensors` tensors: a random spanning tree plus `extra_edges`
// more edges (no pair twice), every index of a dimension drawn from [2, max_dimension], and
// `open_legs` of the tensors with one output leg each.
inline Network random_network(Rng& rng, Index tensors, Index extra_edges, int max_dimension, Index open_legs = 0) {
  Network network;
  network.tensors.assign(static_cast<std::size_t>(tensors), {});
  std::vector<std::pair<Index, Index>> pairs;
  auto add_index = [&](std::vector<Index> carriers) {
    const Index id = network.index_count();
    network.dimensions.push_back(2 + static_cast<std::int64_t>(uniform_index(rng, max_dimension - 1)));
    for (const Index t : carriers) network.tensors[static_cast<std::size_t>(t)].push_back(id);
    return id;
  };
  for (Index t = 1; t < tensors; ++t) {
    const Index parent = static_cast<Index>(uniform_index(rng, static_cast<std::uint64_t>(t)));
    pairs.emplace_back(parent, t);
    add_index({parent, t});
  }
  for (Index e = 0, attempts = 0; e < extra_edges && attempts < 100 * (extra_edges + 1); ++attempts) {
    Index a = static_cast<Index>(uniform_index(rng, static_cast<std::uint64_t>(tensors)));
    Index b = static_cast<Index>(uniform_index(rng, static_cast<std::uint64_t>(tensors)));
    if (a == b) continue;
    if (a > b) std::swap(a, b);
    if (std::find(pairs.begin(), pairs.end(), std::make_pair(a, b)) != pairs.end()) continue;
    pairs.emplace_back(a, b);
    add_index({a, b});
    ++e;
  }
  for (Index o = 0; o < open_legs && o < tensors; ++o) network.output.push_back(add_index({o}));
  return network;
}

}  // namespace kspin::tnco::test
