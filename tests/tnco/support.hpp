// tests/tnco/support.hpp - small networks the TNCO tests share.
#pragma once

#include "kspin/core/random.hpp"
#include "kspin/tnco/contract.hpp"
#include "kspin/tnco/formats.hpp"
#include "kspin/tnco/network.hpp"
#include "kspin/tnco/path.hpp"
#include "kspin/tnco/qsim.hpp"

#include <algorithm>
#include <complex>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <system_error>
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

// A connected random network of `tensors` tensors: a random spanning tree plus `extra_edges`
// more edges (no pair twice; fewer when the pairs run out), every index of a dimension drawn from [2, max_dimension], and
// `open_legs` of the tensors with one output leg each.
// Throws std::invalid_argument for tensors < 1, extra_edges < 0, max_dimension < 2 or open_legs
// outside [0, tensors]. For the tests and bench/tnco_speed.cpp.
inline Network random_network(Rng& rng, Index tensors, Index extra_edges, int max_dimension, Index open_legs = 0) {
  constexpr const char* where = "random_network";
  detail::require(tensors >= 1, where, "tensors must be >= 1");
  detail::require(extra_edges >= 0, where, "extra_edges must be >= 0");
  detail::require(max_dimension >= 2, where, "max_dimension must be >= 2");
  detail::require(open_legs >= 0 && open_legs <= tensors, where, "open_legs must lie in [0, tensors]");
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

// A(a b) B(b c) C(c d), dimensions a = 2, b = 3, c = 4, d = 5, output a d.
inline Network chain_of_three() {
  Network network;
  network.tensors = {{0, 1}, {1, 2}, {2, 3}};
  network.dimensions = {2, 3, 4, 5};
  network.output = {0, 3};
  return network;
}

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

// A scratch file under the system's temporary folder, removed at the end of the scope.
struct ScratchFile {
  std::filesystem::path path;
  explicit ScratchFile(const std::string& name)
      : path(std::filesystem::temp_directory_path() / ("kspin_tnco_formats_" + name)) {}
  ~ScratchFile() {
    std::error_code error;
    std::filesystem::remove(path, error);
  }
};

// Whether b is a with its indices renumbered by name: b's index named `label(i)` stands for a's i.
inline bool same_network_by_label(const Network& a, const Network& b, const std::function<std::string(Index)>& label) {
  if (a.tensors.size() != b.tensors.size() || a.dimensions.size() != b.dimensions.size()) return false;
  std::map<std::string, Index> id_in_b;
  for (Index i = 0; i < b.index_count(); ++i) id_in_b[tnco::detail::label_text(b, i)] = i;
  std::vector<Index> to_b(a.dimensions.size());
  for (Index i = 0; i < a.index_count(); ++i) {
    const auto it = id_in_b.find(label(i));
    if (it == id_in_b.end()) return false;
    to_b[static_cast<std::size_t>(i)] = it->second;
    if (a.dimensions[static_cast<std::size_t>(i)] != b.dimensions[static_cast<std::size_t>(it->second)]) return false;
  }
  const auto mapped = [&](const std::vector<Index>& list) {
    std::vector<Index> out;
    for (const Index i : list) out.push_back(to_b[static_cast<std::size_t>(i)]);
    return out;
  };
  for (std::size_t t = 0; t < a.tensors.size(); ++t)
    if (mapped(a.tensors[t]) != b.tensors[t]) return false;
  return mapped(a.output) == b.output;
}

// A state-vector simulation of a qsim circuit, written here to check the networks: the state
// after the circuit, |0...0> in; qubit q is bit (n - 1 - q) of the basis index, so
// that character q of a bitstring is qubit q (the most significant first).
inline TensorValues state_vector(const QsimCircuit& circuit) {
  const Index n = circuit.qubit_count;
  TensorValues state(std::size_t{1} << n, 0.0);
  state[0] = 1.0;
  const auto bit_of = [&](Index q) { return std::size_t{1} << (n - 1 - q); };
  for (const QsimGate& gate : circuit.gates) {
    const TensorValues u = qsim_gate_matrix(gate);
    TensorValues next(state.size(), 0.0);
    for (std::size_t basis = 0; basis < state.size(); ++basis) {
      if (gate.qubits.size() == 1) {
        const std::size_t mask = bit_of(gate.qubits[0]);
        const std::size_t in = (basis & mask) ? 1 : 0;
        for (std::size_t out = 0; out < 2; ++out)
          next[(basis & ~mask) | (out ? mask : 0)] += u[out * 2 + in] * state[basis];
      } else {
        const std::size_t ma = bit_of(gate.qubits[0]), mb = bit_of(gate.qubits[1]);
        const std::size_t in = ((basis & ma) ? 2 : 0) + ((basis & mb) ? 1 : 0);
        for (std::size_t out = 0; out < 4; ++out)
          next[(basis & ~ma & ~mb) | ((out & 2) ? ma : 0) | ((out & 1) ? mb : 0)] += u[out * 4 + in] * state[basis];
      }
    }
    state = std::move(next);
  }
  return state;
}


// A random Sycamore-like circuit on `qubits` qubits in a line: `depth` moments, each a random
// square-root gate or rz on every qubit, then fSim gates on alternate neighbour pairs (moment m
// pairs (q, q+1) with q = m mod 2, 2 + m mod 2, ...), qsim's text in file order.
inline QsimCircuit random_circuit(Rng& rng, Index qubits, Index depth) {
  QsimCircuit circuit;
  circuit.qubit_count = qubits;
  const char* const singles[] = {"x_1_2", "y_1_2", "hz_1_2", "rz"};
  for (Index m = 0; m < depth; ++m) {
    for (Index q = 0; q < qubits; ++q) {
      QsimGate gate{2 * m, singles[uniform_index(rng, 4)], {q}, {}, 0};
      if (gate.name == "rz") gate.parameters = {uniform(rng, -3.0, 3.0)};
      circuit.gates.push_back(gate);
    }
    for (Index q = m % 2; q + 1 < qubits; q += 2)
      circuit.gates.push_back({2 * m + 1, "fs", {q, q + 1}, {uniform(rng, 0.0, 3.0), uniform(rng, -3.0, 3.0)}, 0});
  }
  return circuit;
}

}  // namespace kspin::tnco::test
