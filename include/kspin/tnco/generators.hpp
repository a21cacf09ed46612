// kspin/tnco/generators.hpp - the tensor train and the tensor ring of the paper's Table 10
// (App. E), of any length and bond and physical dimensions.
#pragma once

#include "kspin/tnco/common.hpp"
#include "kspin/tnco/network.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace kspin::tnco {

namespace detail {
inline Network chain_of_cores(Index cores, std::int64_t bond_dimension, std::int64_t physical_dimension, bool closed,
                              std::string_view where) {
  require(cores >= (closed ? 3 : 2), where, "cores must be >= ", closed ? 3 : 2, ", got ", cores);
  require(cores <= (Index{1} << 24), where, "cores must be <= 2^24, got ", cores);
  require(bond_dimension >= 1, where, "bond_dimension must be >= 1, got ", bond_dimension);
  require(physical_dimension >= 1, where, "physical_dimension must be >= 1, got ", physical_dimension);
  const Index bonds = closed ? cores : cores - 1;
  Network network;
  network.tensors.resize(static_cast<std::size_t>(cores));
  // Ids 0..N-1: the physical legs p<k>; then N + k: the bond b<k> between core k and k + 1 (mod N).
  for (Index k = 0; k < cores; ++k) {
    network.dimensions.push_back(physical_dimension);
    network.index_names.push_back(std::string("p").append(std::to_string(k)));
    network.output.push_back(k);
  }
  for (Index k = 0; k < bonds; ++k) {
    network.dimensions.push_back(bond_dimension);
    network.index_names.push_back(std::string("b").append(std::to_string(k)));
  }
  for (Index k = 0; k < cores; ++k) {
    std::vector<Index>& core = network.tensors[static_cast<std::size_t>(k)];
    if (k > 0) core.push_back(cores + k - 1);          // the left bond
    else if (closed) core.push_back(cores + bonds - 1);  // core 0 closes the ring
    core.push_back(k);                                   // the physical leg
    if (k < bonds) core.push_back(cores + k);            // the right bond
  }
  return network;
}
}  // namespace detail

// N cores in an open chain (Table 10's tensor train): core k carries (left bond, physical leg
// p<k>, right bond), the end cores one bond; every physical leg is an output, in order p0..pN-1.
// Throws std::invalid_argument unless 2 <= cores <= 2^24 and both dimensions are >= 1.
// Contracting left to right, ((0 1) 2) ..., costs F = sum_{k=2}^{N-1} D^2 d^k + D d^N, which is
// 3 * 2^(N+1) - 16 for D = d = 2 (log10 F = 30.881 at N = 100); meeting in the middle costs
// 2^(N+1) (1 + O(2^(-N/2))), log10 F = (N + 1) log10 2 = 30.404 at N = 100 (tests/tnco).
inline Network tensor_train(Index cores, std::int64_t bond_dimension = 2, std::int64_t physical_dimension = 2) {
  return detail::chain_of_cores(cores, bond_dimension, physical_dimension, false, "tensor_train");
}

// The same chain closed into a ring: bond b<N-1> joins core N-1 to core 0 (core 0 carries it
// first). Throws std::invalid_argument unless 3 <= cores <= 2^24 and both dimensions are >= 1.
inline Network tensor_ring(Index cores, std::int64_t bond_dimension = 2, std::int64_t physical_dimension = 2) {
  return detail::chain_of_cores(cores, bond_dimension, physical_dimension, true, "tensor_ring");
}

}  // namespace kspin::tnco
