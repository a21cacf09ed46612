// tests/tnco/support.hpp - small networks the TNCO tests share.
#pragma once

#include "kspin/core/random.hpp"
#include "kspin/tnco/contract.hpp"
#include "kspin/tnco/formats.hpp"
#include "kspin/tnco/network.hpp"
#include "kspin/tnco/path.hpp"

#include <algorithm>
#include <complex>
#include <limits>
#include <vector>

namespace kspin::tnco::test {

// The largest |x - y| over two tensors, relative to the largest |y|; infinity when their indices
// or sizes differ.
inline double relative_difference(const DenseTensor& x, const DenseTensor& y) {
  if (x.indices != y.indices || x.values.size() != y.values.size()) return std::numeric_limits<double>::infinity();
  double error = 0, scale = 0;
  for (std::size_t k = 0; k < x.values.size(); ++k) {
    error = std::max(error, std::abs(x.values[k] - y.values[k]));
    scale = std::max(scale, std::abs(y.values[k]));
  }
  return error / std::max(scale, 1e-300);
}

// The library's random network generator (kspin/tnco/formats.hpp), under the name the tests use.
using ::kspin::tnco::random_network;

// Adds one index of dimension `dimension` carried by every tensor of `carriers` (3 or more: a
// hyperedge) and returns its id.
inline Index add_shared_index(Network& network, const std::vector<Index>& carriers, std::int64_t dimension) {
  const Index id = network.index_count();
  network.dimensions.push_back(dimension);
  for (const Index t : carriers) network.tensors[static_cast<std::size_t>(t)].push_back(id);
  return id;
}

// Random complex entries, real and imaginary parts uniform in [-1, 1], for every tensor.
inline NetworkValues random_values(Rng& rng, const Network& network) {
  NetworkValues values;
  for (const std::vector<Index>& tensor : network.tensors) {
    std::size_t size = 1;
    for (const Index i : tensor) size *= static_cast<std::size_t>(network.dimensions[static_cast<std::size_t>(i)]);
    TensorValues entries(size);
    for (std::complex<double>& entry : entries) entry = {uniform(rng, -1.0, 1.0), uniform(rng, -1.0, 1.0)};
    values.push_back(std::move(entries));
  }
  return values;
}

// A uniformly random complete SSA path: each step contracts two random live tensors.
inline SsaPath random_ssa_path(Rng& rng, Index tensors) {
  std::vector<Index> alive(static_cast<std::size_t>(tensors));
  for (Index i = 0; i < tensors; ++i) alive[static_cast<std::size_t>(i)] = i;
  SsaPath path;
  for (Index t = 0; t + 1 < tensors; ++t) {
    const std::size_t a = uniform_index(rng, alive.size());
    const Index first = alive[a];
    alive.erase(alive.begin() + static_cast<std::ptrdiff_t>(a));
    const std::size_t b = uniform_index(rng, alive.size());
    const Index second = alive[b];
    alive.erase(alive.begin() + static_cast<std::ptrdiff_t>(b));
    path.steps.push_back({first, second});
    alive.push_back(tensors + t);
  }
  return path;
}

}  // namespace kspin::tnco::test
