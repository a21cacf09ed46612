// Tests for kspin/tnco/qsim.hpp: the gate matrices (unitary, known identities), the parser and
// its refusals, and amplitudes of small embedded circuits from their networks (plain and
// simplified) against a state-vector simulation written here.
#include "support/helpers.hpp"
#include "tnco/support.hpp"

#include "kspin/tnco/qsim.hpp"
#include "kspin/tnco/simplify.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>

using namespace kspin;
using namespace kspin::tnco;

namespace {
using Complex = std::complex<double>;

double qsim_test_distance(const TensorValues& a, const TensorValues& b) {
  REQUIRE(a.size() == b.size());
  double d = 0;
  for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, std::abs(a[k] - b[k]));
  return d;
}

TensorValues qsim_test_product(const TensorValues& a, const TensorValues& b, int n) {
  TensorValues c(static_cast<std::size_t>(n * n), 0.0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        c[static_cast<std::size_t>(i * n + j)] += a[static_cast<std::size_t>(i * n + k)] * b[static_cast<std::size_t>(k * n + j)];
  return c;
}

// Contracts tensor 0 with 1, the result with 2, and so on: in the amplitude network's order this
// is the state-vector evolution, so no intermediate has more than qubits + 2 legs.
Complex qsim_test_contract_in_order(const NetworkWithValues& net) {
  const Index n = net.network.tensor_count();
  SsaPath path;
  for (Index t = 1; t < n; ++t) path.steps.push_back({t == 1 ? 0 : n + t - 2, t});
  const DenseTensor scalar = contract_along(net.network, net.values, path);
  REQUIRE(scalar.indices.empty());
  return scalar.values[0];
}

std::string qsim_test_bits(std::size_t basis, Index n) {
  std::string bits;
  for (Index q = 0; q < n; ++q) bits += (basis >> (n - 1 - q)) & 1 ? '1' : '0';
  return bits;
}

// Sycamore-like: the three square-root gates, rz and fSim (the gates of the m20 file), then the
// other supported gates, on four qubits; gates on the same pair in a row (moments 3, 4) leave
// parallel wires for simplify to fuse.
const char* const qsim_test_circuit = R"(4
0 hz_1_2 0
0 x_1_2 1
0 y_1_2 2
0 h 3
1 rz 1 2.4326562950300605
1 fs 2 3 1.5707963267948966 0.5235987755982988
2 fs 0 1 1.2 -0.4
3 cz 1 2
4 fs 1 2 0.3 0.9
4 t 0
4 s 3
5 cnot 3 0
5 x 1
5 y 2
6 cx 2 1
6 z 0
7 sw 0 2
7 rx 3 0.7
8 is 1 3
8 ry 0 -1.1
9 cp 0 3 2.1
9 id1 1
10 id2 1 2
11 x_1_2 0
11 y_1_2 1
11 hz_1_2 2
11 rz 3 -2.225882728378087
)";
}  // namespace

TEST_CASE("qsim gates: unitary, and the identities qsim's matrices satisfy", "[tnco][qsim]") {
  Rng rng(9);
  for (const char* name : {"id1", "h", "t", "s", "x", "y", "z", "x_1_2", "y_1_2", "hz_1_2", "rx", "ry", "rz", "id2",
                           "cz", "cnot", "cx", "sw", "is", "cp", "fs"}) {
    const std::string gate = name;
    const int params = gate == "fs" ? 2 : (gate == "rx" || gate == "ry" || gate == "rz" || gate == "cp") ? 1 : 0;
    std::vector<double> angles;
    for (int k = 0; k < params; ++k) angles.push_back(uniform(rng, -4.0, 4.0));
    const TensorValues u = qsim_gate_matrix(gate, angles);
    const int dim = u.size() == 4 ? 2 : 4;
    TensorValues adjoint(u.size());
    for (int i = 0; i < dim; ++i)
      for (int j = 0; j < dim; ++j) adjoint[static_cast<std::size_t>(j * dim + i)] = std::conj(u[static_cast<std::size_t>(i * dim + j)]);
    TensorValues identity(u.size(), 0.0);
    for (int i = 0; i < dim; ++i) identity[static_cast<std::size_t>(i * dim + i)] = 1.0;
    INFO(gate);
    CHECK(qsim_test_distance(qsim_test_product(u, adjoint, dim), identity) < 1e-14);
  }
  const double r = 1.0 / std::numbers::sqrt2;
  const Complex i(0, 1);
  // x_1_2^2 = X, y_1_2^2 = Y, hz_1_2^2 = (X + Y) / sqrt 2, exactly as the names say.
  CHECK(qsim_test_distance(qsim_test_product(qsim_gate_matrix("x_1_2"), qsim_gate_matrix("x_1_2"), 2), qsim_gate_matrix("x")) < 1e-15);
  CHECK(qsim_test_distance(qsim_test_product(qsim_gate_matrix("y_1_2"), qsim_gate_matrix("y_1_2"), 2), qsim_gate_matrix("y")) < 1e-15);
  CHECK(qsim_test_distance(qsim_test_product(qsim_gate_matrix("hz_1_2"), qsim_gate_matrix("hz_1_2"), 2),
                           TensorValues{0.0, (1.0 - i) * r, (1.0 + i) * r, 0.0}) < 1e-15);
  CHECK(qsim_test_distance(qsim_gate_matrix("rz", {0.8}), TensorValues{std::polar(1.0, -0.4), 0.0, 0.0, std::polar(1.0, 0.4)}) < 1e-15);
  // fSim(theta, phi) in Cirq's convention.
  const TensorValues fs = qsim_gate_matrix("fs", {0.3, 0.9});
  CHECK(fs[0] == Complex(1.0));
  CHECK(std::abs(fs[5] - std::cos(0.3)) < 1e-15);
  CHECK(std::abs(fs[6] + i * std::sin(0.3)) < 1e-15);
  CHECK(std::abs(fs[9] + i * std::sin(0.3)) < 1e-15);
  CHECK(std::abs(fs[15] - std::polar(1.0, -0.9)) < 1e-15);
  CHECK(fs[3] == Complex(0.0));
  // cnot: the first qubit controls, |10> <-> |11>.
  CHECK(qsim_gate_matrix("cnot")[2 * 4 + 3] == Complex(1.0));
  CHECK(qsim_gate_matrix("cnot")[1 * 4 + 1] == Complex(1.0));
  REQUIRE_INVALID(qsim_gate_matrix("u3"), "qsim_gate_matrix", "unknown gate 'u3'");
  REQUIRE_INVALID(qsim_gate_matrix("fs", {0.1}), "gate 'fs' takes 2 parameters, got 1");
}

TEST_CASE("qsim: the parser reads the Sycamore layout and refuses bad lines with their number", "[tnco][qsim]") {
  const QsimCircuit circuit = parse_qsim(qsim_test_circuit);
  CHECK(circuit.qubit_count == 4);
  REQUIRE(circuit.gates.size() == 27);
  CHECK(circuit.gates[5].name == "fs");
  CHECK(circuit.gates[5].qubits == std::vector<Index>{2, 3});
  CHECK(circuit.gates[5].parameters == std::vector<double>{1.5707963267948966, 0.5235987755982988});
  CHECK(circuit.gates[5].line == 7);
  CHECK(parse_qsim("2\n\n0 hz_1_2 0 \n\n1 rz 1 +0.5\n").gates.size() == 2);  // blank lines, trailing spaces

  const auto bad = [](const std::string& text) { return parse_qsim(text, "c.qsim"); };
  REQUIRE_INVALID(bad(""), "c.qsim:1:", "no qubit count");
  REQUIRE_INVALID(bad("x\n"), "c.qsim:1:", "the first line must be the number of qubits");
  REQUIRE_INVALID(bad("0\n"), "the first line must be the number of qubits");
  REQUIRE_INVALID(bad("3 4\n"), "the first line must be the number of qubits");
  REQUIRE_INVALID(bad("3\n0 h 0\n0 h 3\n"), "c.qsim:3:", "qubit '3' is not an id in [0, 3)");
  REQUIRE_INVALID(bad("3\n0 h -1\n"), "c.qsim:2:", "qubit '-1' is not an id");
  REQUIRE_INVALID(bad("3\n0 h a\n"), "qubit 'a' is not an id");
  REQUIRE_INVALID(bad("3\n0 h 0\n1 foo 1\n"), "c.qsim:3:", "unknown gate 'foo'");
  REQUIRE_INVALID(bad("3\n0 rz 1\n"), "c.qsim:2:", "gate 'rz' takes 1 qubit and 1 parameter (phi), found 1 values");
  REQUIRE_INVALID(bad("3\n0 fs 1 2 0.5\n"), "gate 'fs' takes 2 qubits and 2 parameters (theta phi), found 3 values");
  REQUIRE_INVALID(bad("3\n0 h 1 2\n"), "gate 'h' takes 1 qubit and no parameter, found 2 values");
  REQUIRE_INVALID(bad("3\n0 cz 1\n"), "gate 'cz' takes 2 qubits");
  REQUIRE_INVALID(bad("3\n0 h 1\n0 x 2\n0 y 1\n"), "c.qsim:4:", "qubit 1 is used twice in moment 0 (first on line 2)");
  REQUIRE_INVALID(bad("3\n0 h 1\n0 cz 2 1\n"), "c.qsim:3:", "qubit 1 is used twice in moment 0");
  REQUIRE_INVALID(bad("3\n0 cz 1 1\n"), "gate 'cz' names qubit 1 twice");
  REQUIRE_INVALID(bad("3\n1 h 1\n0 h 2\n"), "c.qsim:3:", "moment 0 comes after moment 1");
  REQUIRE_INVALID(bad("3\n-1 h 1\n"), "the moment must be a non-negative integer, found '-1'");
  REQUIRE_INVALID(bad("3\nx h 1\n"), "the moment must be a non-negative integer");
  REQUIRE_INVALID(bad("3\n0\n"), "c.qsim:2:", "no gate after the moment");
  REQUIRE_INVALID(bad("3\n0 rz 1 nan\n"), "parameter 'nan' of gate 'rz' is not a finite number");
  REQUIRE_INVALID(bad("3\n0 rz 1 0.5x\n"), "parameter '0.5x' of gate 'rz' is not a finite number");
  REQUIRE_RUNTIME_ERROR(read_qsim_file("/nonexistent/kspin/c.qsim"), "cannot open the file for reading");
}

TEST_CASE("qsim: amplitudes of the network, plain and simplified, match a state-vector simulation",
          "[tnco][qsim]") {
  const QsimCircuit circuit = parse_qsim(qsim_test_circuit);
  const TensorValues state = test::state_vector(circuit);
  double norm = 0;
  for (const Complex& a : state) norm += std::norm(a);
  CHECK(norm == Approx(1.0).epsilon(1e-12));
  for (std::size_t basis = 0; basis < state.size(); ++basis) {
    const std::string bits = qsim_test_bits(basis, circuit.qubit_count);
    INFO(bits);
    const NetworkWithValues net = qsim_amplitude_network(circuit, bits);
    CHECK(net.network.tensor_count() == 4 + 27 + 4);
    CHECK(net.network.output.empty());
    CHECK(std::abs(qsim_test_contract_in_order(net) - state[basis]) < 1e-10);

    const SimplifiedNetwork simple = simplify(net.network, net.values);
    CHECK(simple.report.tensors_before == 35);
    CHECK(simple.report.tensors_after == simple.network.tensor_count());
    CHECK(simple.report.tensors_after < simple.report.tensors_before);
    CHECK(simple.report.absorbed + simple.report.merged == simple.report.tensors_before - simple.report.tensors_after);
    // Nothing of rank <= 2 is left (unless one tensor is all that is left), no pair shares two indices.
    if (simple.network.tensor_count() > 1) {
      for (const std::vector<Index>& tensor : simple.network.tensors) CHECK(tensor.size() >= 3);
    }
    for (std::size_t a = 0; a < simple.network.tensors.size(); ++a)
      for (std::size_t b = a + 1; b < simple.network.tensors.size(); ++b) {
        int shared = 0;
        for (const Index i : simple.network.tensors[a])
          shared += std::count(simple.network.tensors[b].begin(), simple.network.tensors[b].end(), i) > 0;
        CHECK(shared <= 1);
      }
    Rng rng(basis);
    const DenseTensor simplified = contract_along(simple.network, simple.values,
                                                  test::random_ssa_path(rng, simple.network.tensor_count()));
    CHECK(std::abs(simplified.values[0] - state[basis]) < 1e-10);
  }
  // The counts by rank before: 8 vectors, 17 one-qubit gates, 10 two-qubit gates.
  const SimplifiedNetwork all = simplify(qsim_amplitude_network(circuit, "0000").network,
                                         qsim_amplitude_network(circuit, "0000").values);
  CHECK(all.report.rank_counts_before == std::vector<Index>{0, 8, 17, 0, 10});

  REQUIRE_INVALID(qsim_amplitude_network(circuit, "010"), "qsim_amplitude_network", "3 characters for 4 qubits");
  REQUIRE_INVALID(qsim_amplitude_network(circuit, "01x0"), "bitstring character 2 must be '0' or '1'");
  QsimCircuit broken = circuit;
  broken.gates[0].qubits = {7};
  REQUIRE_INVALID(qsim_amplitude_network(broken, "0000"), "gate 'hz_1_2' (line 2) names qubit 7 outside [0, 4)");
  broken.gates[0].name = "u3";
  REQUIRE_INVALID(qsim_amplitude_network(broken, "0000"), "unknown gate 'u3' (line 2)");
}

TEST_CASE("qsim: a five-qubit brickwork keeps rank-4 tensors and fuses repeated pairs", "[tnco][qsim]") {
  // Two fSim layers on (0 1) (2 3) then (1 2) (3 4), each preceded by square-root gates; the
  // pair (0 1) gets two fSims in a row (moments 1 and 2) so their two wires fuse into one of size 4.
  std::string text = "5\n";
  const char* roots[] = {"x_1_2", "y_1_2", "hz_1_2"};
  int moment = 0;
  for (int layer = 0; layer < 6; ++layer, ++moment) {
    if (layer % 2 == 0) {
      for (int q = 0; q < 5; ++q) text += std::to_string(moment) + " " + roots[(q + layer) % 3] + " " + std::to_string(q) + "\n";
      ++moment;
    }
    if (layer % 3 == 0) {
      text += std::to_string(moment) + " fs 0 1 1.1 0.5\n" + std::to_string(moment) + " fs 2 3 0.4 0.2\n";
      ++moment;
      text += std::to_string(moment) + " fs 0 1 0.3 -0.7\n";
    } else {
      text += std::to_string(moment) + " fs 1 2 0.9 0.1\n" + std::to_string(moment) + " fs 3 4 1.3 0.6\n";
    }
  }
  const QsimCircuit circuit = parse_qsim(text, "brickwork");
  const TensorValues state = test::state_vector(circuit);
  for (std::size_t basis = 0; basis < state.size(); basis += 5) {
    const NetworkWithValues net = qsim_amplitude_network(circuit, qsim_test_bits(basis, 5));
    CHECK(std::abs(qsim_test_contract_in_order(net) - state[basis]) < 1e-10);
    // the two-qubit gates stay rank-4 tensors (the single-qubit ones rank 2, the ends rank 1)
    CHECK(std::any_of(net.network.tensors.begin(), net.network.tensors.end(), [](const auto& t) { return t.size() == 4; }));
    for (const bool merge : {false, true}) {
      const SimplifiedNetwork simple = simplify(net.network, net.values, SimplifyOptions{merge});
      CHECK(simple.report.fusions >= 1);
      CHECK((simple.report.merged > 0) == merge);
      Rng rng(basis + 1);
      for (int p = 0; p < 3; ++p) {
        const DenseTensor value = contract_along(simple.network, simple.values,
                                                 test::random_ssa_path(rng, simple.network.tensor_count()));
        CHECK(std::abs(value.values[0] - state[basis]) < 1e-10);
      }
    }
  }
}
