// Tests for kspin/tnco/executor.hpp: contractions of random networks (hyperedges, outputs,
// summed legs, dimensions 1 to 4) along random and greedy paths, sliced and not, in the four
// element types, on 1 and 2 threads and split over workers, against the brute-force sum of
// contract.hpp; circuit amplitudes against a state-vector simulation; memory, callbacks, the
// interrupt and the refusals.
#include "support/helpers.hpp"
#include "tnco/support.hpp"

#include "kspin/core/interrupt.hpp"
#include "kspin/tnco/executor.hpp"
#include "kspin/tnco/greedy.hpp"
#include "kspin/tnco/simplify.hpp"
#include "kspin/tnco/slice_finder.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <complex>
#include <cstdint>
#include <utility>
#include <vector>

using namespace kspin;
using namespace kspin::tnco;

namespace {

// The largest |x - y| relative to the largest |y|, y the reference in double precision.
template <class T> double executor_test_error(const std::vector<T>& x, const TensorValues& reference, bool real_only) {
  REQUIRE(x.size() == reference.size());
  double error = 0, scale = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const std::complex<double> expected = real_only ? std::complex<double>(reference[k].real(), 0) : reference[k];
    const std::complex<double> got(static_cast<std::complex<double>>(x[k]));
    error = std::max(error, std::abs(got - expected));
    scale = std::max(scale, std::abs(expected));
  }
  return error / std::max(scale, 1e-300);
}

// A random network as test::random_network, with a hyperedge on three tensors, a summed leg on one
// tensor and an index of dimension 1 when it has room for them.
Network executor_test_network(Rng& rng, Index tensors, Index open_legs) {
  Network network = test::random_network(rng, tensors, tensors / 2, 3, open_legs);
  if (tensors >= 3) test::add_shared_index(network, {0, tensors / 2, tensors - 1}, 2);
  test::add_shared_index(network, {tensors - 1}, 2);  // summed on its own
  if (tensors >= 2) test::add_shared_index(network, {0, 1}, 1);
  if (tensors >= 4 && open_legs > 0) {  // an output on two tensors: a batch index to the end
    network.output.push_back(test::add_shared_index(network, {1, 3}, 2));
  }
  return network;
}

template <class T> void executor_test_check_types(const Network& network, const NetworkValues& values, const SlicedPlan& plan,
                                                  const TensorValues& reference, int threads) {
  ExecutorParameters parameters;
  parameters.threads = threads;
  const bool real = std::is_same_v<T, float> || std::is_same_v<T, double>;
  const double tolerance = std::is_same_v<T, float> || std::is_same_v<T, std::complex<float>> ? 1e-4 : 1e-11;
  TensorValues expected = reference;
  if (real) {  // the reference of the real parts alone
    NetworkValues real_values = values;
    for (TensorValues& tensor : real_values)
      for (std::complex<double>& v : tensor) v = {v.real(), 0.0};
    expected = contract_directly(network, real_values).values;
  }
  const ContractionResult<T> result = contract(network, entries_as<T>(values), plan, parameters);
  CHECK(result.status == Status::completed);
  CHECK(executor_test_error(result.values, expected, real) < tolerance);
}

}  // namespace

TEST_CASE("contract: random networks along random paths equal the brute-force sum, in the four types",
          "[tnco][executor]") {
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    Rng rng(seed);
    const Index tensors = 1 + static_cast<Index>(uniform_index(rng, 7));
    const Index open = static_cast<Index>(uniform_index(rng, static_cast<std::uint64_t>(std::min<Index>(tensors, 3) + 1)));
    const Network network = executor_test_network(rng, tensors, open);
    INFO("seed " << seed << ", " << tensors << " tensors, " << network.output.size() << " outputs");
    const NetworkValues values = test::random_values(rng, network);
    const TensorValues reference = contract_directly(network, values).values;
    SlicedPlan plan{test::random_ssa_path(rng, tensors), {}};
    // Slice up to three random indices (outputs too).
    const Index slice_count = static_cast<Index>(uniform_index(rng, 4));
    for (Index s = 0; s < slice_count; ++s) {
      const Index i = static_cast<Index>(uniform_index(rng, static_cast<std::uint64_t>(network.index_count())));
      if (std::find(plan.sliced.begin(), plan.sliced.end(), i) == plan.sliced.end()) plan.sliced.push_back(i);
    }
    INFO(plan.sliced.size() << " sliced");
    const int threads = seed % 2 == 0 ? 2 : 1;
    executor_test_check_types<std::complex<double>>(network, values, plan, reference, threads);
    executor_test_check_types<std::complex<float>>(network, values, plan, reference, threads);
    executor_test_check_types<double>(network, values, plan, reference, threads);
    executor_test_check_types<float>(network, values, plan, reference, threads);
  }
}

TEST_CASE("contract: matrix-product steps in every layout, and a plan's multiply-adds are its F", "[tnco][executor]") {
  // Larger tensors, so that the steps go through Eigen's GEMM (m k n >= 4096) in place and permuted.
  int gemm = 0, in_place = 0, permuted = 0, x_transposed = 0, y_transposed = 0, y_permuted = 0, small_y = 0, split = 0;
  for (std::uint64_t seed = 1; seed <= 14; ++seed) {
    Rng rng(100 + seed);
    Network network;
    SsaPath path;
    if (seed <= 12) {
      network = test::random_network(rng, 5, 3, 2, 2);
      for (Index extra = 0; extra < 8; ++extra) {  // fatten: more indices of 2 between random pairs
        const Index a = static_cast<Index>(uniform_index(rng, 5));
        const Index b = (a + 1 + static_cast<Index>(uniform_index(rng, 4))) % 5;
        test::add_shared_index(network, {a, b}, 2 + static_cast<std::int64_t>(uniform_index(rng, 2)));
      }
      path = test::random_ssa_path(rng, 5);
    } else {
      // A(a c) B(d c) and A(c a) B(c d), a = 64, c = 32, d = 16: GEMMs with Y (and X) transposed.
      network.dimensions = {64, 32, 16};
      network.tensors = seed == 13 ? std::vector<std::vector<Index>>{{0, 1}, {2, 1}} : std::vector<std::vector<Index>>{{1, 0}, {1, 2}};
      network.output = {0, 2};
      path.steps = {{0, 1}};
    }
    const NetworkValues values = test::random_values(rng, network);
    const DenseTensor reference = contract_along(network, values, path);
    const ContractionResult<std::complex<double>> result =
        contract(network, entries_as<std::complex<double>>(values), SlicedPlan{path, {}}, ExecutorParameters{});
    CHECK(executor_test_error(result.values, reference.values, false) < 1e-11);
    CHECK(result.multiply_adds == Approx(contraction_cost(network, path).flops.to_double()));
    CHECK(result.slices == 1);
    CHECK(result.slices_done == 1);
    for (const tnco::detail::StepKernel& step : tnco::detail::compile_program(network, SlicedPlan{path, {}}).steps) {
      small_y += step.small_y;
      split += step.split_inner;
      if (step.small_y) continue;
      gemm += step.m * step.k * step.n >= 4096;
      (step.permute_x ? permuted : in_place) += 1;
      x_transposed += step.x_transposed;
      y_transposed += step.y_transposed;
      y_permuted += step.permute_y;
    }
  }
  // Every branch of the step kernels ran.
  CHECK(gemm > 0);
  CHECK(in_place > 0);
  CHECK(permuted > 0);
  CHECK(x_transposed > 0);
  CHECK(y_transposed > 0);
  CHECK(y_permuted > 0);
  CHECK(small_y > 0);
  CHECK(split > 0);
}

TEST_CASE("contract: slicing, threads and workers give the same values; the peak stays within the plan's", "[tnco][executor]") {
  Rng rng(7);
  const Network network = test::random_network(rng, 14, 14, 2, 2);
  const NetworkValues values = test::random_values(rng, network);
  const SsaPath path = greedy_path(network);
  const TensorValues reference = contract_along(network, values, path).values;
  const auto inputs = entries_as<std::complex<double>>(values);
  const double full_width = contraction_cost(network, path).log2_width;
  double largest_input = 0;
  for (const std::vector<Index>& tensor : network.tensors) largest_input = std::max(largest_input, static_cast<double>(tensor.size()));
  SliceTarget target;
  target.max_log2_width = std::max(largest_input, full_width - 2);
  target.slice_outputs = true;
  Rng slicing(1);
  const SlicedPlan plan = slice_path(network, path, target, SliceFinderParameters{}, slicing);
  REQUIRE(!plan.sliced.empty());
  ExecutorParameters one;
  const ContractionResult<std::complex<double>> single = contract(network, inputs, plan, one);
  CHECK(executor_test_error(single.values, reference, false) < 1e-11);
  CHECK(single.slices == *exact_slice_count(network, plan.sliced));
  CHECK(single.multiply_adds == Approx(sliced_cost(network, plan).total_flops().to_double()));
  // The pool's peak: at most the live peak of one slice (plus the pool's rounding to buffers
  // it already holds, at most the same again) and the accumulator.
  const std::int64_t live = predicted_peak_elements(network, plan);
  const std::int64_t output = static_cast<std::int64_t>(reference.size());
  CHECK(single.peak_bytes >= (live + output) * 16 / 2);
  CHECK(single.peak_bytes <= (2 * live + output) * 16);

  ExecutorParameters two = one;
  two.threads = 2;
  const ContractionResult<std::complex<double>> threaded = contract(network, inputs, plan, two);
  CHECK(executor_test_error(threaded.values, reference, false) < 1e-11);
  CHECK(threaded.slices_done == single.slices);
  // The same threads, the same sum to the last bit.
  CHECK(contract(network, inputs, plan, two).values == threaded.values);

  // Three workers, each its share: their sum is the whole.
  std::vector<std::complex<double>> sum(reference.size(), 0.0);
  std::uint64_t slices = 0;
  for (std::uint64_t w = 0; w < 3; ++w) {
    ExecutorParameters worker = one;
    worker.worker = w;
    worker.workers = 3;
    const ContractionResult<std::complex<double>> part = contract(network, inputs, plan, worker);
    slices += part.slices_done;
    for (std::size_t e = 0; e < sum.size(); ++e) sum[e] += part.values[e];
  }
  CHECK(slices == single.slices);
  CHECK(executor_test_error(sum, reference, false) < 1e-11);
}

TEST_CASE("contract: sliced outputs are split by blocks: the output held once, the same bits on any threads and workers",
          "[tnco][executor]") {
  Rng rng(31);
  const Network network = test::random_network(rng, 12, 10, 2, 4);
  REQUIRE(network.output.size() == 4);
  const NetworkValues values = test::random_values(rng, network);
  const SsaPath path = greedy_path(network);
  const TensorValues reference = contract_along(network, values, path).values;
  const auto inputs = entries_as<std::complex<double>>(values);
  // Two sliced outputs (4 blocks of the output) and two summed sliced indices (4 slices a block).
  SlicedPlan plan{path, {network.output[0], network.output[2]}};
  for (Index i = 0; i < network.index_count() && plan.sliced.size() < 4; ++i)
    if (std::find(network.output.begin(), network.output.end(), i) == network.output.end()) plan.sliced.push_back(i);
  const tnco::detail::ExecutionProgram program = tnco::detail::compile_program(network, plan);
  REQUIRE(program.output_blocks == 4);
  REQUIRE(program.slice_count == 16);
  CHECK(tnco::detail::owns_output_blocks(program, 1, 1));
  CHECK(tnco::detail::owns_output_blocks(program, 2, 2));
  CHECK(tnco::detail::owns_output_blocks(program, 4, 1));
  CHECK_FALSE(tnco::detail::owns_output_blocks(program, 3, 1));  // 4 blocks do not share out over 3
  CHECK_FALSE(tnco::detail::owns_output_blocks(program, 8, 1));
  CHECK_FALSE(tnco::detail::owns_output_blocks(tnco::detail::compile_program(network, SlicedPlan{path, {plan.sliced[2]}}), 1, 1));
  CHECK(tnco::detail::owns_output_blocks(tnco::detail::compile_program(network, SlicedPlan{path, {plan.sliced[0]}}), 8, 1));

  ExecutorParameters one;
  const ContractionResult<std::complex<double>> single = contract(network, inputs, plan, one);
  CHECK(executor_test_error(single.values, reference, false) < 1e-11);
  CHECK(single.slices == 16);
  for (const auto& [threads, workers] : std::vector<std::pair<int, std::uint64_t>>{{2, 1}, {4, 1}, {1, 2}, {2, 2}, {1, 4}, {3, 1}}) {
    INFO(threads << " threads, " << workers << " workers");
    std::vector<std::complex<double>> sum(reference.size(), 0.0);
    std::uint64_t slices = 0;
    for (std::uint64_t w = 0; w < workers; ++w) {
      ExecutorParameters worker = one;
      worker.threads = threads;
      worker.worker = w;
      worker.workers = workers;
      const ContractionResult<std::complex<double>> part = contract(network, inputs, plan, worker);
      slices += part.slices_done;
      for (std::size_t e = 0; e < sum.size(); ++e) sum[e] += part.values[e];
    }
    CHECK(slices == 16);
    if (threads == 3) {  // by slices, each task its accumulator: the same values, other roundings
      CHECK(executor_test_error(sum, reference, false) < 1e-11);
    } else {  // by blocks: every block summed in the same order, to the last bit
      CHECK(sum == single.values);
    }
  }
  // The memory limit counts the output once by blocks, once plus an accumulator per thread by
  // slices (3 threads here).
  const double live = static_cast<double>(predicted_peak_elements(network, plan)) * 16;
  const double output = static_cast<double>(reference.size()) * 16;
  ExecutorParameters limited;
  limited.threads = 2;
  limited.memory_limit_bytes = 2 * live + output;
  CHECK(contract(network, inputs, plan, limited).values == single.values);
  limited.threads = 3;
  limited.memory_limit_bytes = 3 * live + 2 * output;
  REQUIRE_INVALID(contract(network, inputs, plan, limited), "on 3 threads, above memory_limit_bytes");
  limited.memory_limit_bytes = 3 * live + 4 * output;
  CHECK(executor_test_error(contract(network, inputs, plan, limited).values, reference, false) < 1e-11);
  // By blocks the pool's peak holds no accumulator: at most two live peaks a thread and the output.
  limited.threads = 2;
  limited.memory_limit_bytes = 0;
  const ContractionResult<std::complex<double>> threaded = contract(network, inputs, plan, limited);
  CHECK(threaded.peak_bytes <= static_cast<std::int64_t>(2 * 2 * live + output));
  CHECK(threaded.peak_bytes >= static_cast<std::int64_t>(output));
}

TEST_CASE("contract: circuit amplitudes equal a state-vector simulation, sliced or not, closed or with open qubits",
          "[tnco][executor]") {
  for (const Index qubits : {10, 14}) {
    Rng rng(static_cast<std::uint64_t>(qubits));
    const QsimCircuit circuit = test::random_circuit(rng, qubits, 8);
    const TensorValues state = test::state_vector(circuit);
    std::string bits;
    for (Index q = 0; q < qubits; ++q) bits += uniform_index(rng, 2) ? '1' : '0';
    std::size_t basis = 0;
    for (const char c : bits) basis = 2 * basis + (c == '1' ? 1 : 0);
    INFO(qubits << " qubits, bitstring " << bits);
    const NetworkWithValues amplitude = qsim_amplitude_network(circuit, bits);
    const SimplifiedNetwork simple = simplify(amplitude.network, amplitude.values);
    const SsaPath path = greedy_path(simple.network);
    const auto inputs = entries_as<std::complex<double>>(simple.values);
    const std::complex<double> expected = state[basis];
    for (const int threads : {1, 2}) {
      ExecutorParameters parameters;
      parameters.threads = threads;
      const ContractionResult<std::complex<double>> plain = contract(simple.network, inputs, SlicedPlan{path, {}}, parameters);
      CHECK(std::abs(plain.values[0] - expected) <= 1e-10 * std::abs(expected));
      SliceTarget target;
      target.max_log2_width = std::max(2.0, contraction_cost(simple.network, path).log2_width - 3);
      Rng slicing(3);
      const SlicedPlan plan = slice_path(simple.network, path, target, SliceFinderParameters{}, slicing);
      CHECK(sliced_cost(simple.network, plan).log2_width() <= target.max_log2_width);
      const ContractionResult<std::complex<double>> sliced = contract(simple.network, inputs, plan, parameters);
      CHECK(sliced.slices >= 2);
      CHECK(std::abs(sliced.values[0] - expected) <= 1e-10 * std::abs(expected));
    }
    // Three open qubits: the 8 amplitudes over their bits, the first listed slowest; sliced outputs.
    const std::vector<Index> open = {qubits - 1, 0, qubits / 2};
    const NetworkWithValues batch = qsim_amplitude_network(circuit, bits, open);
    REQUIRE(batch.network.output.size() == 3);
    const SimplifiedNetwork simple_batch = simplify(batch.network, batch.values);
    SliceTarget target;
    target.max_log2_width = std::max(3.0, contraction_cost(simple_batch.network, greedy_path(simple_batch.network)).log2_width - 2);
    target.slice_outputs = true;
    Rng slicing(5);
    const SlicedPlan plan = slice_path(simple_batch.network, greedy_path(simple_batch.network), target, SliceFinderParameters{}, slicing);
    ExecutorParameters parameters;
    parameters.threads = 2;
    const ContractionResult<std::complex<float>> amplitudes =
        contract(simple_batch.network, entries_as<std::complex<float>>(simple_batch.values), plan, parameters);
    REQUIRE(amplitudes.values.size() == 8);
    for (std::size_t b = 0; b < 8; ++b) {
      std::string full = bits;
      for (std::size_t k = 0; k < 3; ++k) full[static_cast<std::size_t>(open[k])] = (b >> (2 - k)) & 1 ? '1' : '0';
      std::size_t index = 0;
      for (const char c : full) index = 2 * index + (c == '1' ? 1 : 0);
      const std::complex<double> got(amplitudes.values[b]);
      CHECK(std::abs(got - state[index]) <= 1e-5 * std::sqrt(1.0 / static_cast<double>(state.size())) + 1e-4 * std::abs(state[index]));
    }
  }
  const QsimCircuit four = [] {
    Rng rng(1);
    return test::random_circuit(rng, 4, 2);
  }();
  REQUIRE_INVALID(qsim_amplitude_network(four, "0000", {4}), "open qubit 4 outside [0, 4)");
  REQUIRE_INVALID(qsim_amplitude_network(four, "0000", {1, 1}), "open qubit 1 is listed twice");
}

TEST_CASE("contract: progress, a callback's stop and an interrupt end it between slices", "[tnco][executor]") {
  Rng rng(11);
  const Network network = test::random_network(rng, 8, 6, 2, 1);
  const NetworkValues values = test::random_values(rng, network);
  const SsaPath path = greedy_path(network);
  SlicedPlan plan{path, {}};
  for (Index i = 0; i < network.index_count() && plan.sliced.size() < 6; ++i)
    if (std::find(network.output.begin(), network.output.end(), i) == network.output.end()) plan.sliced.push_back(i);
  const auto inputs = entries_as<double>(values);
  struct Counting {
    int begins = 0, steps = 0, ends = 0;
    std::uint64_t last_done = 0;
    int stop_after = -1;
    void on_begin(const ExecutorParameters&) { ++begins; }
    bool on_step(const ContractionProgress& progress) {
      ++steps;
      CHECK(progress.slices_done > last_done);
      CHECK(progress.slices_done <= progress.slices);
      last_done = progress.slices_done;
      return steps == stop_after;
    }
    void on_end(const ContractionResult<double>&) { ++ends; }
  };
  ExecutorParameters parameters;
  parameters.progress_interval_s = 0;  // after every slice
  Counting all;
  const ContractionResult<double> full = contract(network, inputs, plan, parameters, all);
  CHECK(all.begins == 1);
  CHECK(all.ends == 1);
  CHECK(all.steps == static_cast<int>(full.slices));
  CHECK(full.status == Status::completed);
  Counting stopping;
  stopping.stop_after = 3;
  const ContractionResult<double> stopped = contract(network, inputs, plan, parameters, stopping);
  CHECK(stopped.status == Status::stopped_by_callback);
  CHECK(stopped.slices_done == 3);
  request_interrupt();
  const ContractionResult<double> interrupted = contract(network, inputs, plan, parameters);
  clear_interrupt();
  CHECK(interrupted.status == Status::interrupted);
  CHECK(interrupted.slices_done == 0);
}

TEST_CASE("contract: refuses wrong inputs, bad parameters and a plan above the memory limit", "[tnco][executor]") {
  const Network network = test::chain_of_three();
  Rng rng(2);
  const auto inputs = entries_as<double>(test::random_values(rng, network));
  const SlicedPlan plan{SsaPath{{{0, 1}, {3, 2}}}, {}};
  CHECK(contract(network, inputs, plan, ExecutorParameters{}).values.size() == 10);
  auto short_input = inputs;
  short_input[1].pop_back();
  REQUIRE_INVALID(contract(network, short_input, plan, ExecutorParameters{}), "contract", "input 1 has 11 values, its indices call for 12");
  auto missing = inputs;
  missing.pop_back();
  REQUIRE_INVALID(contract(network, missing, plan, ExecutorParameters{}), "there are 2 input arrays for 3 tensors");
  REQUIRE_INVALID(contract(network, inputs, SlicedPlan{SsaPath{{{0, 1}}}, {}}, ExecutorParameters{}), "contract");
  REQUIRE_INVALID(contract(network, inputs, SlicedPlan{plan.path, {1, 1}}, ExecutorParameters{}), "sliced twice");
  ExecutorParameters bad;
  bad.threads = 0;
  REQUIRE_INVALID(contract(network, inputs, plan, bad), "ExecutorParameters", "threads must lie in [1, 1024], got 0");
  bad = {};
  bad.workers = 2;
  bad.worker = 2;
  REQUIRE_INVALID(contract(network, inputs, plan, bad), "worker must be < workers (2), got 2");
  bad = {};
  bad.progress_interval_s = -1;
  REQUIRE_INVALID(contract(network, inputs, plan, bad), "progress_interval_s must be finite and >= 0");
  bad = {};
  bad.memory_limit_bytes = 100;  // the chain's result alone is 10 doubles, twice over
  REQUIRE_INVALID(contract(network, inputs, plan, bad), "above memory_limit_bytes 100");
  // A worker beyond the slices has nothing to do: zeros, completed.
  ExecutorParameters idle;
  idle.workers = 4;
  idle.worker = 3;
  const ContractionResult<double> none = contract(network, inputs, SlicedPlan{plan.path, {1}}, idle);
  CHECK(none.slices == 0);
  CHECK(none.status == Status::completed);
  for (const double v : none.values) CHECK(v == 0.0);
}
