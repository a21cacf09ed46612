// kspin/tnco/qsim.hpp - a qsim circuit as a closed tensor network for one amplitude <x|C|0...0>
// (App. E's Sycamore benchmarks); simplify.hpp shrinks such networks before an optimizer sees them.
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
                        detail::quoted_excerpt(current));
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
      detail::fail_at(source, line, "the moment must be a non-negative integer, found ", detail::quoted_excerpt(tokens[0]));
    gate.moment = static_cast<Index>(moment);
    if (gate.moment < moment_so_far)
      detail::fail_at(source, line, "moment ", gate.moment, " comes after moment ", moment_so_far,
                      " (qsim needs the gates ordered by moment)");
    moment_so_far = gate.moment;
    if (tokens.size() < 2) detail::fail_at(source, line, "no gate after the moment");
    gate.name = std::string(tokens[1]);
    const detail::QsimGateKind* kind = detail::find_qsim_gate(gate.name);
    if (kind == nullptr) detail::fail_at(source, line, "unknown gate ", detail::quoted_excerpt(tokens[1]));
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
        detail::fail_at(source, line, "qubit ", detail::quoted_excerpt(token), " is not an id in [0, ", circuit.qubit_count,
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
        detail::fail_at(source, line, "parameter ", detail::quoted_excerpt(token), " of gate '", gate.name,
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
// segments of dimension 2 named "q<qubit>.<segment>".
// The qubits of `open_qubits` get no <b_q|: their last wire segments are the outputs, in the
// list's order, and the network contracts to the 2^k amplitudes <b| C |0...0> over their bits
// (the first listed qubit the slowest), the others fixed by `bitstring` (its characters at open
// qubits are not used). Throws std::invalid_argument for a bitstring of the wrong length or with
// other characters, a gate outside the circuit, or an open qubit outside it or listed twice.
inline NetworkWithValues qsim_amplitude_network(const QsimCircuit& circuit, std::string_view bitstring,
                                                const std::vector<Index>& open_qubits = {}) {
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
  std::vector<char> open(static_cast<std::size_t>(circuit.qubit_count), 0);
  for (const Index q : open_qubits) {
    detail::require(q >= 0 && q < circuit.qubit_count, where, "open qubit ", q, " outside [0, ", circuit.qubit_count, ")");
    detail::require(!open[static_cast<std::size_t>(q)], where, "open qubit ", q, " is listed twice");
    open[static_cast<std::size_t>(q)] = 1;
    network.output.push_back(wire[static_cast<std::size_t>(q)]);
  }
  for (Index q = 0; q < circuit.qubit_count; ++q) {
    if (open[static_cast<std::size_t>(q)]) continue;
    network.tensors.push_back({wire[static_cast<std::size_t>(q)]});
    result.values.push_back(bitstring[static_cast<std::size_t>(q)] == '0' ? TensorValues{1.0, 0.0}
                                                                          : TensorValues{0.0, 1.0});
  }
  validate(network, where);
  return result;
}

}  // namespace kspin::tnco
