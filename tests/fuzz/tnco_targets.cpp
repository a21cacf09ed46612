// Fuzz targets of kspin/tnco/'s readers: einsum equations, cotengra JSON, RLSolver adjacency
// lists, linear and SSA paths, qsim circuits, .npy arrays. See targets.hpp.
#include "targets.hpp"

#include <kspin/tnco/tnco.hpp>

#include <cmath>
#include <cstdint>
#include <string>

namespace kspin::fuzz {
namespace {

namespace tn = kspin::tnco;

bool same_network(const tn::Network& a, const tn::Network& b) {
  return a.tensors == b.tensors && a.dimensions == b.dimensions && a.output == b.output;
}

// A network that parses, is written and read back: the same tensors, dimensions and output, and
// the text written again is the same (the writer is a fixed point).
template <class Parse, class Format> void network_round_trip(std::string_view bytes, Parse parse, Format format) {
  const tn::Network network = parse(bytes, "fuzz");
  tn::validate(network);
  const std::string text = own_output([&] { return format(network); });
  const tn::Network back = own_output([&] { return parse(text, "round trip"); });
  KSPIN_FUZZ_CHECK(same_network(network, back));
  KSPIN_FUZZ_CHECK(own_output([&] { return format(back); }) == text);
}

void einsum(std::string_view bytes) {
  network_round_trip(
      bytes, [](std::string_view text, std::string_view source) { return tn::parse_einsum(text, source); },
      [](const tn::Network& n) { return tn::format_einsum(n); });
}

void cotengra_json(std::string_view bytes) {
  network_round_trip(
      bytes, [](std::string_view text, std::string_view source) { return tn::parse_cotengra_json(text, source); },
      [](const tn::Network& n) { return tn::format_cotengra_json(n); });
}

void rlsolver(std::string_view bytes) {
  network_round_trip(
      bytes, [](std::string_view text, std::string_view source) { return tn::parse_rlsolver(text, source); },
      [](const tn::Network& n) { return tn::format_rlsolver(n); });
}

void linear_path(std::string_view bytes) {
  const tn::LinearPath path = tn::parse_linear_path(bytes, "fuzz");
  KSPIN_FUZZ_CHECK(own_output([&] { return tn::parse_linear_path(tn::format_path(path), "round trip"); }).steps == path.steps);
}

void ssa_path(std::string_view bytes) {
  const tn::SsaPath path = tn::parse_ssa_path(bytes, "fuzz");
  KSPIN_FUZZ_CHECK(own_output([&] { return tn::parse_ssa_path(tn::format_path(path), "round trip"); }).steps == path.steps);
}

void qsim(std::string_view bytes) {
  const tn::QsimCircuit circuit = tn::parse_qsim(bytes, "fuzz");
  KSPIN_FUZZ_CHECK(circuit.qubit_count >= 1);
  Index previous = 0;
  for (const tn::QsimGate& gate : circuit.gates) {
    KSPIN_FUZZ_CHECK(gate.moment >= previous);  // the reader's promise: moments non-decreasing
    previous = gate.moment;
  }
}

// A .npy file that parses has as many values as its shape calls for.
void npy(std::string_view bytes) {
  const tn::NpyArray array = tn::parse_npy(bytes, "fuzz");
  std::int64_t count = 1;
  for (const std::int64_t d : array.shape) {
    KSPIN_FUZZ_CHECK(d >= 1);
    count *= d;
  }
  KSPIN_FUZZ_CHECK(static_cast<std::int64_t>(array.values.size()) == count);
}

// A sliced plan (plan_io.hpp) for a fixed network with named indices, hyperedge and output
// included: a plan that parses is written and read back to the same path and sliced indices,
// and its cost recount is finite, at least the unsliced cost's, with as many slices as the
// product of the sliced dimensions.
void sliced_plan(std::string_view bytes) {
  static const tn::Network network = tn::parse_einsum("ab,bcx,cdx,de,ea->ae", {{3, 2}, {2, 4, 2}, {4, 5, 2}, {5, 3}, {3, 3}});
  const tn::SlicedPlan plan = tn::parse_plan_json(bytes, network, "fuzz", tn::PathForm::linear, /*allow_output=*/true);
  const tn::SlicedPlan back = own_output([&] {
    return tn::parse_plan_json(tn::format_plan_json(network, plan), network, "round trip", tn::PathForm::linear, true);
  });
  KSPIN_FUZZ_CHECK(back.path.steps == plan.path.steps && back.sliced == plan.sliced);
  const tn::SlicedCost cost = own_output([&] { return tn::sliced_cost(network, plan); });  // an accepted plan recounts
  KSPIN_FUZZ_CHECK(std::isfinite(cost.log10_flops()) && cost.overhead() >= 1.0 - 1e-12);
  std::uint64_t slices = 1;
  for (const Index i : plan.sliced) slices *= static_cast<std::uint64_t>(network.dimensions[static_cast<std::size_t>(i)]);
  KSPIN_FUZZ_CHECK(cost.slice_count && *cost.slice_count == slices);
}

}  // namespace

void add_tnco_targets(std::vector<NamedTarget>& targets) {
  targets.insert(targets.end(), {{"einsum", einsum},
                                 {"cotengra_json", cotengra_json},
                                 {"rlsolver", rlsolver},
                                 {"linear_path", linear_path},
                                 {"ssa_path", ssa_path},
                                 {"qsim", qsim},
                                 {"npy", npy},
                                 {"sliced_plan", sliced_plan}});
}

}  // namespace kspin::fuzz
