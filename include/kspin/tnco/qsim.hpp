// kspin/tnco/qsim.hpp - a qsim circuit as a closed tensor network for one amplitude <x|C|0...0>
// (App. E's Sycamore benchmarks), and a simplification that shrinks such networks before an
// optimizer sees them.
//
// qsim's text format (github quantumlib/qsim, docs/input_format.md): line 1 is the number of
// qubits; every further line is "<moment> <gate> <qubits...> [parameters]", e.g.
//     0 hz_1_2 3
//     1 rz 4 -2.2258
//     2 fs 3 7 1.5708 0.5236
// The gate matrices follow qsim's lib/gates_qsim.h (facts, not code, taken from it):
//     x_1_2  = [[1+i, 1-i], [1-i, 1+i]] / 2          (a square root of X)
//     y_1_2  = [[1+i, -1-i], [1+i, 1+i]] / 2         (a square root of Y)
//     hz_1_2 = [[(1+i)/2, -i/sqrt2], [1/sqrt2, (1+i)/2]]  (a square root of (X+Y)/sqrt2)
//     rz(p)  = diag(e^{-ip/2}, e^{ip/2}); rx(p) = exp(-i p X/2); ry(p) = exp(-i p Y/2)
//     h, x, y, z, s = diag(1, i), t = diag(1, e^{i pi/4}), id1
//     fs(theta, phi) = [[1,0,0,0], [0,cos t,-i sin t,0], [0,-i sin t,cos t,0], [0,0,0,e^{-i phi}]]
//     cz = diag(1,1,1,-1), cp(phi) = diag(1,1,1,e^{-i phi}), cnot (= cx; the first qubit
//     controls), sw (swap), is (iSwap: |01> -> i|10>, |10> -> i|01>), id2.
// A two-qubit matrix is indexed by 2 b_first + b_second, the first listed qubit the high bit.
#pragma once

#include "kspin/tnco/common.hpp"
#include "kspin/tnco/contract.hpp"
#include "kspin/tnco/formats.hpp"
#include "kspin/tnco/network.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

namespace kspin::tnco {

struct QsimGate {
  Index moment = 0;
  std::string name;                 // as written: "fs", "rz", "hz_1_2", ...
  std::vector<Index> qubits;        // 1 or 2 distinct qubits
  std::vector<double> parameters;   // rz/rx/ry: the angle; fs: theta, phi; cp: phi
  std::size_t line = 0;             // its line in the source (0 when built in code)
};

struct QsimCircuit {
  Index qubit_count = 0;
  std::vector<QsimGate> gates;  // in file order (moments non-decreasing)
};

namespace detail {

struct QsimGateKind {
  std::string_view name;
  int qubits;
  int parameters;
  std::string_view parameter_names;
};

inline const QsimGateKind* find_qsim_gate(std::string_view name) {
  static constexpr QsimGateKind kinds[] = {
      {"id1", 1, 0, ""},   {"h", 1, 0, ""},      {"t", 1, 0, ""},          {"s", 1, 0, ""},
      {"x", 1, 0, ""},     {"y", 1, 0, ""},      {"z", 1, 0, ""},          {"x_1_2", 1, 0, ""},
      {"y_1_2", 1, 0, ""}, {"hz_1_2", 1, 0, ""}, {"rx", 1, 1, "phi"},      {"ry", 1, 1, "phi"},
      {"rz", 1, 1, "phi"}, {"id2", 2, 0, ""},    {"cz", 2, 0, ""},         {"cnot", 2, 0, ""},
      {"cx", 2, 0, ""},    {"sw", 2, 0, ""},     {"is", 2, 0, ""},         {"cp", 2, 1, "phi"},
      {"fs", 2, 2, "theta phi"},
  };
  for (const QsimGateKind& kind : kinds)
    if (kind.name == name) return &kind;
  return nullptr;
}

}  // namespace detail

// The unitary of a gate, row-major (2x2 or 4x4, see the top of this file). Throws
// std::invalid_argument for an unknown gate or a wrong number of parameters.
inline TensorValues qsim_gate_matrix(std::string_view name, const std::vector<double>& parameters = {}) {
  using C = std::complex<double>;
  const detail::QsimGateKind* kind = detail::find_qsim_gate(name);
  detail::require(kind != nullptr, "qsim_gate_matrix", "unknown gate '", name, "'");
  detail::require(static_cast<int>(parameters.size()) == kind->parameters, "qsim_gate_matrix", "gate '", name,
                  "' takes ", kind->parameters, " parameters, got ", parameters.size());
  const double r = 1.0 / std::numbers::sqrt2;
  const C i(0.0, 1.0), half_1pi(0.5, 0.5), half_1mi(0.5, -0.5);
  const auto angle = [&](std::size_t k) { return parameters[k]; };
  if (name == "id1") return {1.0, 0.0, 0.0, 1.0};
  if (name == "h") return {r, r, r, -r};
  if (name == "t") return {1.0, 0.0, 0.0, std::polar(1.0, std::numbers::pi / 4)};
  if (name == "s") return {1.0, 0.0, 0.0, i};
  if (name == "x") return {0.0, 1.0, 1.0, 0.0};
  if (name == "y") return {0.0, -i, i, 0.0};
  if (name == "z") return {1.0, 0.0, 0.0, -1.0};
  if (name == "x_1_2") return {half_1pi, half_1mi, half_1mi, half_1pi};
  if (name == "y_1_2") return {half_1pi, -half_1pi, half_1pi, half_1pi};
  if (name == "hz_1_2") return {half_1pi, -i * r, C(r), half_1pi};
  if (name == "rx") {
    const double c = std::cos(angle(0) / 2), s = std::sin(angle(0) / 2);
    return {c, -i * s, -i * s, c};
  }
  if (name == "ry") {
    const double c = std::cos(angle(0) / 2), s = std::sin(angle(0) / 2);
    return {c, -s, s, c};
  }
  if (name == "rz") return {std::polar(1.0, -angle(0) / 2), 0.0, 0.0, std::polar(1.0, angle(0) / 2)};
  TensorValues m(16, 0.0);
  const auto at = [&](int row, int col) -> C& { return m[static_cast<std::size_t>(4 * row + col)]; };
  if (name == "id2") {
    for (int k = 0; k < 4; ++k) at(k, k) = 1.0;
  } else if (name == "cz" || name == "cp") {
    for (int k = 0; k < 3; ++k) at(k, k) = 1.0;
    at(3, 3) = name == "cz" ? C(-1.0) : std::polar(1.0, -angle(0));
  } else if (name == "cnot" || name == "cx") {
    at(0, 0) = at(1, 1) = at(2, 3) = at(3, 2) = 1.0;
  } else if (name == "sw") {
    at(0, 0) = at(1, 2) = at(2, 1) = at(3, 3) = 1.0;
  } else if (name == "is") {
    at(0, 0) = at(3, 3) = 1.0;
    at(1, 2) = at(2, 1) = i;
  } else {  // fs
    const double c = std::cos(angle(0)), s = std::sin(angle(0));
    at(0, 0) = 1.0;
    at(1, 1) = at(2, 2) = c;
    at(1, 2) = at(2, 1) = -i * s;
    at(3, 3) = std::polar(1.0, -angle(1));
  }
  return m;
}

inline TensorValues qsim_gate_matrix(const QsimGate& gate) { return qsim_gate_matrix(gate.name, gate.parameters); }

// Reads qsim's text format (see the top of this file); blank lines are skipped. Throws
// std::invalid_argument ("<source>:<line>: ...") for a bad qubit count, a moment that is not a
// non-negative integer or that decreases, an unknown gate, a missing or extra qubit or parameter,
// a qubit id outside [0, qubits), a two-qubit gate on one qubit, a qubit used twice in one moment,
// or a parameter that is not a finite number.
inline QsimCircuit parse_qsim(std::string_view text, std::string_view source = "qsim") {
  QsimCircuit circuit;
  std::vector<Index> last_moment;
  std::vector<std::size_t> last_line;
  Index moment_so_far = -1;
  bool header = false;
  std::size_t line = 0;
  for (std::size_t position = 0; position < text.size();) {
    const std::size_t end = std::min(text.find('\n', position), text.size());
    ++line;
    const std::string_view current = text.substr(position, end - position);
    position = end + 1;
    std::vector<std::string_view> tokens;
    for (std::size_t p = 0; p < current.size();) {
      const std::size_t start = current.find_first_not_of(" \t\r\f\v", p);
      if (start == std::string_view::npos) break;
      const std::size_t stop = std::min(current.find_first_of(" \t\r\f\v", start), current.size());
      tokens.push_back(current.substr(start, stop - start));
      p = stop;
    }
    if (tokens.empty()) continue;
    const auto integer = [&](std::string_view token, long long low, long long high, long long& value) {
      const auto [stop, error] = std::from_chars(token.data(), token.data() + token.size(), value);
      return error == std::errc() && stop == token.data() + token.size() && value >= low && value <= high;
    };
    if (!header) {
      long long qubits = 0;
      if (tokens.size() != 1 || !integer(tokens[0], 1, 1 << 20, qubits))
        detail::fail_at(source, line, "the first line must be the number of qubits (an integer in [1, 2^20]), found ",
                        detail::shortened(current));
      circuit.qubit_count = static_cast<Index>(qubits);
      last_moment.assign(static_cast<std::size_t>(qubits), -1);
      last_line.assign(static_cast<std::size_t>(qubits), 0);
      header = true;
      continue;
    }
    QsimGate gate;
    gate.line = line;
    long long moment = 0;
    if (!integer(tokens[0], 0, std::numeric_limits<std::int32_t>::max(), moment))
      detail::fail_at(source, line, "the moment must be a non-negative integer, found ", detail::shortened(tokens[0]));
    gate.moment = static_cast<Index>(moment);
    if (gate.moment < moment_so_far)
      detail::fail_at(source, line, "moment ", gate.moment, " comes after moment ", moment_so_far,
                      " (qsim needs the gates ordered by moment)");
    moment_so_far = gate.moment;
    if (tokens.size() < 2) detail::fail_at(source, line, "no gate after the moment");
    gate.name = std::string(tokens[1]);
    const detail::QsimGateKind* kind = detail::find_qsim_gate(gate.name);
    if (kind == nullptr) detail::fail_at(source, line, "unknown gate ", detail::shortened(tokens[1]));
    const std::size_t expected = 2 + static_cast<std::size_t>(kind->qubits + kind->parameters);
    if (tokens.size() != expected)
      detail::fail_at(source, line, "gate '", gate.name, "' takes ", kind->qubits, kind->qubits == 1 ? " qubit" : " qubits",
                      kind->parameters == 0 ? std::string(" and no parameter")
                                            : " and " + std::to_string(kind->parameters) + " parameter" +
                                                  (kind->parameters > 1 ? "s" : "") + " (" +
                                                  std::string(kind->parameter_names) + ")",
                      ", found ", tokens.size() - 2, " values after it");
    for (int k = 0; k < kind->qubits; ++k) {
      const std::string_view token = tokens[2 + static_cast<std::size_t>(k)];
      long long qubit = 0;
      if (!integer(token, 0, circuit.qubit_count - 1, qubit))
        detail::fail_at(source, line, "qubit ", detail::shortened(token), " is not an id in [0, ", circuit.qubit_count,
                        ")");
      if (std::find(gate.qubits.begin(), gate.qubits.end(), static_cast<Index>(qubit)) != gate.qubits.end())
        detail::fail_at(source, line, "gate '", gate.name, "' names qubit ", qubit, " twice");
      const std::size_t q = static_cast<std::size_t>(qubit);
      if (last_moment[q] == gate.moment)
        detail::fail_at(source, line, "qubit ", qubit, " is used twice in moment ", gate.moment, " (first on line ",
                        last_line[q], ")");
      last_moment[q] = gate.moment;
      last_line[q] = line;
      gate.qubits.push_back(static_cast<Index>(qubit));
    }
    for (int k = 0; k < kind->parameters; ++k) {
      const std::string_view token = tokens[2 + static_cast<std::size_t>(kind->qubits + k)];
      double value = 0;
      const char* first = token.data() + (token.starts_with('+') ? 1 : 0);
      const auto [stop, error] = std::from_chars(first, token.data() + token.size(), value);
      if (error != std::errc() || stop != token.data() + token.size() || !std::isfinite(value))
        detail::fail_at(source, line, "parameter ", detail::shortened(token), " of gate '", gate.name,
                        "' is not a finite number");
      gate.parameters.push_back(value);
    }
    circuit.gates.push_back(std::move(gate));
  }
  if (!header) detail::fail_at(source, std::max<std::size_t>(line, 1), "no qubit count (the text is empty)");
  return circuit;
}

inline QsimCircuit read_qsim_file(const std::filesystem::path& path) {
  return parse_qsim(detail::read_text_file(path), path.string());
}

// A network together with the entries of its tensors (contract.hpp's layout).
struct NetworkWithValues {
  Network network;
  NetworkValues values;
};

// The closed network whose contraction is the amplitude <bitstring| C |0...0>: a |0> vector on
// every qubit, then one tensor per gate in file order (a one-qubit gate U has indices (out, in)
// with entries U[out][in]; a two-qubit gate (a', b', a, b) with U[2a'+b'][2a+b]), then <b_q| on
// every qubit. Character q of `bitstring` ('0' or '1') is qubit q's bit. Indices are wire
// segments of dimension 2 named "q<qubit>.<segment>". Throws std::invalid_argument for a
// bitstring of the wrong length or with other characters, or a gate outside the circuit.
inline NetworkWithValues qsim_amplitude_network(const QsimCircuit& circuit, std::string_view bitstring) {
  constexpr std::string_view where = "qsim_amplitude_network";
  detail::require(circuit.qubit_count >= 1, where, "the circuit has no qubits");
  detail::require(static_cast<Index>(bitstring.size()) == circuit.qubit_count, where, "the bitstring has ",
                  bitstring.size(), " characters for ", circuit.qubit_count, " qubits");
  for (std::size_t q = 0; q < bitstring.size(); ++q)
    detail::require(bitstring[q] == '0' || bitstring[q] == '1', where, "bitstring character ", q,
                    " must be '0' or '1'");
  NetworkWithValues result;
  Network& network = result.network;
  std::vector<Index> wire(static_cast<std::size_t>(circuit.qubit_count));
  std::vector<Index> segments(static_cast<std::size_t>(circuit.qubit_count), 0);
  const auto new_segment = [&](Index q) {
    const Index id = network.index_count();
    network.dimensions.push_back(2);
    std::string name = "q";
    name += std::to_string(q);
    name += '.';
    name += std::to_string(segments[static_cast<std::size_t>(q)]++);
    network.index_names.push_back(std::move(name));
    wire[static_cast<std::size_t>(q)] = id;
    return id;
  };
  for (Index q = 0; q < circuit.qubit_count; ++q) {
    network.tensors.push_back({new_segment(q)});
    result.values.push_back({1.0, 0.0});
  }
  for (const QsimGate& gate : circuit.gates) {
    const detail::QsimGateKind* kind = detail::find_qsim_gate(gate.name);
    detail::require(kind != nullptr, where, "unknown gate '", gate.name, "' (line ", gate.line, ")");
    detail::require(static_cast<int>(gate.qubits.size()) == kind->qubits, where, "gate '", gate.name, "' (line ",
                    gate.line, ") acts on ", kind->qubits, " qubits, not ", gate.qubits.size());
    for (const Index q : gate.qubits)
      detail::require(q >= 0 && q < circuit.qubit_count, where, "gate '", gate.name, "' (line ", gate.line,
                      ") names qubit ", q, " outside [0, ", circuit.qubit_count, ")");
    detail::require(gate.qubits.size() == 1 || gate.qubits[0] != gate.qubits[1], where, "gate '", gate.name,
                    "' (line ", gate.line, ") names one qubit twice");
    std::vector<Index> inputs, outputs;
    for (const Index q : gate.qubits) inputs.push_back(wire[static_cast<std::size_t>(q)]);
    for (const Index q : gate.qubits) outputs.push_back(new_segment(q));
    outputs.insert(outputs.end(), inputs.begin(), inputs.end());
    network.tensors.push_back(std::move(outputs));
    result.values.push_back(qsim_gate_matrix(gate));
  }
  for (Index q = 0; q < circuit.qubit_count; ++q) {
    network.tensors.push_back({wire[static_cast<std::size_t>(q)]});
    result.values.push_back(bitstring[static_cast<std::size_t>(q)] == '0' ? TensorValues{1.0, 0.0}
                                                                          : TensorValues{0.0, 1.0});
  }
  validate(network, where);
  return result;
}

// ------------------------------------------------------------------------------ simplification

struct SimplifyReport {
  Index tensors_before = 0, indices_before = 0;
  Index tensors_after = 0, indices_after = 0;
  std::vector<Index> rank_counts_before;  // [r] = the number of tensors with r indices
  std::vector<Index> rank_counts_after;
  Index absorbed = 0;        // tensors of rank <= 2 (or scalars) contracted into a neighbour
  Index fusions = 0;         // groups of parallel indices fused into one
  Index fused_indices = 0;   // indices that fusion removed
  Index merged = 0;          // pairs contracted because the result is no larger than the larger one
};

struct SimplifyOptions {
  // Also contract two neighbours whenever the result has no more entries than the larger of the
  // two (after fusion this joins the pairs of rank-3 tensors left by two fSims in a row).
  bool merge_pairs_that_do_not_grow = true;
};

struct SimplifiedNetwork {
  Network network;
  NetworkValues values;
  SimplifyReport report;
};

namespace detail {
inline std::vector<Index> rank_counts(const std::vector<std::vector<Index>>& tensors) {
  std::vector<Index> counts;
  for (const std::vector<Index>& tensor : tensors) {
    if (counts.size() <= tensor.size()) counts.resize(tensor.size() + 1, 0);
    ++counts[tensor.size()];
  }
  return counts;
}
}  // namespace detail

// Shrinks a network without changing what it contracts to, repeating two moves until neither
// applies:
//   fuse:   two tensors that share several indices (none an output, none on a third tensor) get
//           one index in their place, of the product dimension (both tensors permuted so the
//           shared indices come last, in the same order, then reshaped);
//   absorb: a tensor with at most two indices is contracted into a neighbour (a tensor sharing
//           an index with it), the one whose result has the fewest indices (then the lowest id);
//           a scalar (no indices) is multiplied into the smallest other tensor. A tensor whose
//           indices are all outputs or its own is left alone;
//   merge:  (options.merge_pairs_that_do_not_grow, on by default) two neighbours are contracted
//           when the result has no more entries than the larger of the two.
// Contractions use contract.hpp's rule (an index is summed once no other tensor carries it and
// it is no output). The result keeps the surviving tensors and indices in their original order;
// a fused index is named "<a>*<b>..." from its parts. On a qsim amplitude network this removes
// every one-qubit gate, the |0> and <x| vectors and the rank-2 leftovers, fuses the two wires
// between two fSims that follow one another on the same pair of qubits, and merges such pairs.
// On the Sycamore m20 circuit (circuit_n53_m20_s0_e0_pABCDCDAB.qsim, 3369 tensors and 3746
// indices as built) it leaves 381 tensors (365 of rank 4, 16 of rank 3) and 754 indices of
// dimension 2, each on two tensors: the counts of cotengra's sycamore_n53_m20 JSON, and the
// tensor graph is isomorphic to it (colour refinement plus an explicit bijection, checked by hand
// outside the tests). Without the merge move: 385 tensors (361 of rank 4, 24 of rank 3) and 758
// indices (4 of dimension 4, from 4 fusions).
// Throws std::invalid_argument for a bad network or bad values.
inline SimplifiedNetwork simplify(const Network& network, const NetworkValues& values,
                                  const SimplifyOptions& options = {}) {
  constexpr std::string_view where = "simplify";
  detail::require_values(network, values, where);
  const std::size_t n = network.tensors.size();
  std::vector<std::int64_t> dims = network.dimensions;
  std::vector<char> is_output(dims.size(), 0);
  for (const Index i : network.output) is_output[static_cast<std::size_t>(i)] = 1;
  std::vector<DenseTensor> tensors(n);
  std::vector<char> alive(n, 1);
  std::vector<std::vector<Index>> carriers(dims.size());
  for (std::size_t t = 0; t < n; ++t) {
    tensors[t] = {network.tensors[t], values[t]};
    for (const Index i : network.tensors[t]) carriers[static_cast<std::size_t>(i)].push_back(static_cast<Index>(t));
  }
  std::vector<std::vector<Index>> fused_from(dims.size());  // the original indices of each index
  for (std::size_t i = 0; i < dims.size(); ++i) fused_from[i] = {static_cast<Index>(i)};
  SimplifiedNetwork result;
  SimplifyReport& report = result.report;
  report.tensors_before = network.tensor_count();
  report.indices_before = network.index_count();
  report.rank_counts_before = detail::rank_counts(network.tensors);
  Index live_count = static_cast<Index>(n);

  const auto remove_carrier = [&](Index index, Index t) {
    std::vector<Index>& list = carriers[static_cast<std::size_t>(index)];
    list.erase(std::remove(list.begin(), list.end(), t), list.end());
  };
  // The indices a's contraction into b keeps: b's, then a's new ones, less the summed ones.
  const auto kept_indices = [&](Index a, Index b) {
    std::vector<Index> kept;
    const auto keep = [&](Index i) {
      if (std::find(kept.begin(), kept.end(), i) != kept.end()) return;
      const std::vector<Index>& list = carriers[static_cast<std::size_t>(i)];
      const bool other = std::any_of(list.begin(), list.end(), [&](Index t) { return t != a && t != b; });
      if (is_output[static_cast<std::size_t>(i)] || other) kept.push_back(i);
    };
    for (const Index i : tensors[static_cast<std::size_t>(b)].indices) keep(i);
    for (const Index i : tensors[static_cast<std::size_t>(a)].indices) keep(i);
    return kept;
  };
  const auto absorb = [&](Index a, Index b, Index& counter) {
    DenseTensor& target = tensors[static_cast<std::size_t>(b)];
    const std::vector<Index> kept = kept_indices(a, b);
    detail::checked_size(kept, dims, where, "an absorbed tensor");
    DenseTensor merged = detail::contract_unchecked(tensors[static_cast<std::size_t>(a)], target, kept, dims);
    for (const Index i : tensors[static_cast<std::size_t>(a)].indices) remove_carrier(i, a);
    for (const Index i : target.indices)
      if (std::find(kept.begin(), kept.end(), i) == kept.end()) remove_carrier(i, b);
    for (const Index i : kept)
      if (std::find(target.indices.begin(), target.indices.end(), i) == target.indices.end())
        carriers[static_cast<std::size_t>(i)].push_back(b);
    target = std::move(merged);
    tensors[static_cast<std::size_t>(a)] = {};
    alive[static_cast<std::size_t>(a)] = 0;
    --live_count;
    ++counter;
  };
  // Fuses the indices `group` (shared by exactly x and y, no outputs) into group[0].
  const auto fuse = [&](Index x, Index y, const std::vector<Index>& group) {
    std::int64_t product = 1;
    for (const Index i : group) product *= dims[static_cast<std::size_t>(i)];
    for (const Index t : {x, y}) {
      DenseTensor& tensor = tensors[static_cast<std::size_t>(t)];
      std::vector<Index> order;
      for (const Index i : tensor.indices)
        if (std::find(group.begin(), group.end(), i) == group.end()) order.push_back(i);
      order.insert(order.end(), group.begin(), group.end());
      tensor = detail::contract_unchecked(tensor, DenseTensor{{}, {{1.0, 0.0}}}, order, dims);
      tensor.indices.resize(order.size() - group.size() + 1);  // the group, now contiguous, is one index
    }
    const Index kept = group[0];
    for (std::size_t k = 1; k < group.size(); ++k) {
      const std::size_t i = static_cast<std::size_t>(group[k]);
      carriers[i].clear();
      fused_from[static_cast<std::size_t>(kept)].insert(fused_from[static_cast<std::size_t>(kept)].end(),
                                                        fused_from[i].begin(), fused_from[i].end());
      fused_from[i].clear();
    }
    dims[static_cast<std::size_t>(kept)] = product;
    ++report.fusions;
    report.fused_indices += static_cast<Index>(group.size()) - 1;
  };

  bool changed = true;
  while (changed) {
    changed = false;
    for (Index x = 0; x < static_cast<Index>(n); ++x) {
      if (!alive[static_cast<std::size_t>(x)]) continue;
      std::map<Index, std::vector<Index>> shared;  // partner -> indices shared with x only
      for (const Index i : tensors[static_cast<std::size_t>(x)].indices) {
        const std::vector<Index>& list = carriers[static_cast<std::size_t>(i)];
        if (list.size() == 2 && !is_output[static_cast<std::size_t>(i)]) shared[list[0] == x ? list[1] : list[0]].push_back(i);
      }
      for (const auto& [y, group] : shared) {
        if (group.size() < 2) continue;
        fuse(x, y, group);
        changed = true;
      }
    }
    for (Index a = 0; a < static_cast<Index>(n) && live_count > 1; ++a) {
      if (!alive[static_cast<std::size_t>(a)] || tensors[static_cast<std::size_t>(a)].indices.size() > 2) continue;
      Index best = -1;
      std::size_t best_rank = 0, best_own = 0;
      const auto consider = [&](Index b) {
        const std::size_t rank = kept_indices(a, b).size();
        const std::size_t own = tensors[static_cast<std::size_t>(b)].indices.size();
        if (best < 0 || rank < best_rank || (rank == best_rank && (own < best_own || (own == best_own && b < best)))) {
          best = b;
          best_rank = rank;
          best_own = own;
        }
      };
      for (const Index i : tensors[static_cast<std::size_t>(a)].indices)
        for (const Index b : carriers[static_cast<std::size_t>(i)])
          if (b != a) consider(b);
      if (best < 0 && tensors[static_cast<std::size_t>(a)].indices.empty())
        for (Index b = 0; b < static_cast<Index>(n); ++b)
          if (b != a && alive[static_cast<std::size_t>(b)]) consider(b);
      if (best < 0) continue;
      absorb(a, best, report.absorbed);
      changed = true;
    }
    if (!options.merge_pairs_that_do_not_grow) continue;
    for (Index x = 0; x < static_cast<Index>(n); ++x) {
      if (!alive[static_cast<std::size_t>(x)]) continue;
      Index partner = -1;
      for (const Index i : tensors[static_cast<std::size_t>(x)].indices) {
        for (const Index y : carriers[static_cast<std::size_t>(i)]) {
          if (y == x || partner >= 0) continue;
          const std::int64_t larger = static_cast<std::int64_t>(std::max(tensors[static_cast<std::size_t>(x)].values.size(),
                                                                         tensors[static_cast<std::size_t>(y)].values.size()));
          const std::int64_t size = detail::product_up_to(kept_indices(x, y), dims, larger);
          if (size >= 0) partner = y;
        }
      }
      if (partner < 0) continue;
      absorb(x, partner, report.merged);
      changed = true;
    }
  }

  // Renumber: the surviving indices in id order, the surviving tensors in id order.
  std::vector<Index> new_id(dims.size(), -1);
  Network& out = result.network;
  for (std::size_t i = 0; i < dims.size(); ++i) {
    if (carriers[i].empty()) continue;
    new_id[i] = out.index_count();
    out.dimensions.push_back(dims[i]);
    if (!network.index_names.empty()) {
      std::string name;
      for (const Index part : fused_from[i]) {
        if (!name.empty()) name += '*';
        name += network.index_names[static_cast<std::size_t>(part)];
      }
      out.index_names.push_back(std::move(name));
    }
  }
  for (std::size_t t = 0; t < n; ++t) {
    if (!alive[t]) continue;
    std::vector<Index> tensor;
    for (const Index i : tensors[t].indices) tensor.push_back(new_id[static_cast<std::size_t>(i)]);
    out.tensors.push_back(std::move(tensor));
    result.values.push_back(std::move(tensors[t].values));
  }
  for (const Index i : network.output) out.output.push_back(new_id[static_cast<std::size_t>(i)]);
  validate(out, where);
  report.tensors_after = out.tensor_count();
  report.indices_after = out.index_count();
  report.rank_counts_after = detail::rank_counts(out.tensors);
  return result;
}

}  // namespace kspin::tnco
