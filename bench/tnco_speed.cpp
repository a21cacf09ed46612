// tnco_speed: the speed table of issue 10 (markdown on stdout): greedy on the Sycamore networks
// in milliseconds, the time of one trial of each optimizer, and the share of a bisection trial
// that the K-spin engine takes (a bisection trial with K-spin replicas against the same trial
// with random starts: the relaxation is what the replicas add). With --kspin, the table of the
// paper's K-spin formulation (Eq. 20-22, kspin_order.hpp) instead: its log10 F against the exact
// optimum, greedy and random-greedy on random networks and on Sycamore m12.
// With --executor, the executor's table (issue 23): a circuit's amplitude contracted along plans
// of several widths (find_plan, partition search of --time-limit s), its GFLOP/s against Eigen's
// GEMM on the same matrix shapes in the same run, the share of time in permutations, the peak.
//   tnco_speed [--data DIR] [--repeats N] [--kspin] [--synthetic]
//   tnco_speed --executor [--circuit FILE] [--widths 20,24,27] [--time-limit S] [--threads T]
// DIR defaults to ../shared/data/sycamore next to the source tree; --synthetic times random
// networks of 100 and 200 tensors instead (no data needed: CI's smoke run).
#include <kspin/core/cli.hpp>
#include <kspin/tnco/tnco.hpp>

#include "../tests/tnco/support.hpp"  // random_network

#include <algorithm>
#include <chrono>
#include <complex>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace tn = kspin::tnco;
using kspin::Index;

// The median wall time in seconds of `repeats` calls.
double median_seconds(int repeats, const std::function<void(int)>& call) {
  std::vector<double> times;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    call(r);
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

// log10 F of a path.
double log10_flops(const tn::Network& network, const tn::SsaPath& path) { return tn::contraction_cost(network, path).log10_flops(); }

// The K-spin formulation with its defaults, 4 trials (2 on Sycamore), seed 1, one thread.
int kspin_formulation_table(const std::filesystem::path& data) {
  std::printf("| network | tensors | optimum | greedy | random-greedy (64 trials) | K-spin (Eq. 20-22) | K-spin time s |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  auto row = [](const std::string& name, const tn::Network& network, std::int64_t kspin_trials) {
    const double optimum = network.tensor_count() <= 12 ? log10_flops(network, tn::optimal_path(network)) : NAN;
    kspin::Budget budget;
    budget.time_limit_s = 1e9;
    budget.seed = 1;
    budget.trial_limit = 64;
    const double random_greedy = tn::random_greedy(network, {}, budget, tn::Objective::flops).cost.log10_flops();
    budget.trial_limit = kspin_trials;
    const tn::SearchResult kspin = tn::kspin_order_search(network, {}, budget, tn::Objective::flops);
    const std::string optimum_text = std::isnan(optimum) ? std::string("-") : std::to_string(optimum).substr(0, 6);
    std::printf("| %s | %ld | %s | %.3f | %.3f | %.3f | %.2f |\n", name.c_str(), static_cast<long>(network.tensor_count()),
                optimum_text.c_str(), log10_flops(network, tn::greedy_path(network)), random_greedy,
                kspin.cost.log10_flops(), kspin.time_s);
    std::fflush(stdout);
  };
  kspin::Rng rng(2026);
  for (const Index tensors : {6, 8, 10, 12})
    for (int copy = 0; copy < 3; ++copy)
      row("random " + std::to_string(tensors) + "." + std::to_string(copy), tn::test::random_network(rng, tensors, tensors / 2, 4, 1), 4);
  for (const Index tensors : {20, 35, 50}) row("random " + std::to_string(tensors), tn::test::random_network(rng, tensors, tensors / 2, 4, 1), 4);
  row("Sycamore n53_m12", tn::read_rlsolver_file(data / "rlsolver" / "n53_m12.txt"), 2);
  return 0;
}

// Eigen's GEMM on the matrix shapes of one slice of `program` (rows x k times k x n per step,
// rows the step's loop count times m, or X's rows for a small-Y step): seconds per slice.
template <class T> double gemm_seconds_per_slice(const tn::detail::ExecutionProgram& program, int repeats) {
  using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  double total = 0;
  for (const tn::detail::StepKernel& step : program.steps) {
    const Eigen::Index rows = step.small_y ? step.result_size / step.n : step.loop_count * step.m;
    const Matrix a = Matrix::Random(rows, step.k), b = Matrix::Random(step.k, step.n);
    Matrix c(rows, step.n);
    total += median_seconds(repeats, [&](int) { c.noalias() = a * b; });
  }
  return total;
}

int executor_table(const std::filesystem::path& circuit_file, const std::vector<double>& widths, double time_limit, int threads) {
  using Complex = std::complex<float>;
  const tn::QsimCircuit circuit = tn::read_qsim_file(circuit_file);
  const tn::NetworkWithValues amplitude = tn::qsim_amplitude_network(circuit, std::string(static_cast<std::size_t>(circuit.qubit_count), '0'));
  const tn::SimplifiedNetwork simple = tn::simplify(amplitude.network, amplitude.values);
  const std::vector<std::vector<Complex>> inputs = tn::entries_as<Complex>(simple.values);
  std::printf("%s, amplitude <0...0|C|0...0> in complex64, %d thread(s), plans from find_plan (partition, %g s, seed 1, min slices %d)\n\n",
              circuit_file.filename().string().c_str(), threads, time_limit, threads);
  std::printf("| target width | plan width | slices | log10 F | seconds | GFLOP/s | Eigen GEMM GFLOP/s, same shapes | ratio |"
              " permutations | peak bytes | predicted live bytes | amplitude |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const double width : widths) {
    kspin::Budget budget;
    budget.time_limit_s = time_limit;
    budget.seed = 1;
    tn::SliceTarget target;
    target.max_log2_width = width;
    target.min_slices = threads;
    const tn::PlanResult found = tn::find_plan(simple.network, tn::Method::partition, budget, target, tn::SliceFinderParameters{}, tn::Objective::flops);
    tn::ExecutorParameters parameters;
    parameters.threads = threads;
    const tn::ContractionResult<Complex> result = tn::contract(simple.network, inputs, found.plan, parameters);
    const tn::detail::ExecutionProgram program = tn::detail::compile_program(simple.network, found.plan);
    const double gemm = gemm_seconds_per_slice<Complex>(program, 3) * static_cast<double>(program.slice_count) / threads;
    const double gemm_gflops = result.multiply_adds * 8 / gemm / 1e9;
    const double busy = result.permute_seconds + result.product_seconds;
    std::printf("| %.0f | %.1f | %llu | %.3f | %.2f | %.2f | %.2f | %.2f | %.0f%% | %lld | %lld | %.6e%+.6ei |\n", width,
                found.cost.log2_width(), static_cast<unsigned long long>(program.slice_count), found.cost.log10_flops(),
                result.seconds, result.gflops, gemm_gflops, result.gflops / gemm_gflops, 100 * result.permute_seconds / busy,
                static_cast<long long>(result.peak_bytes), static_cast<long long>(program.predicted_peak_elements * 8 * threads),
                static_cast<double>(result.values[0].real()), static_cast<double>(result.values[0].imag()));
    std::fflush(stdout);
  }
  return 0;
}

int run(int argc, char** argv) {
  std::filesystem::path data = std::filesystem::path(KSPIN_SOURCE_DIR) / ".." / "shared" / "data" / "sycamore";
  int repeats = 9;
  bool kspin_table = false;
  bool synthetic = false;
  bool executor = false;
  std::filesystem::path circuit;
  std::vector<double> widths = {20, 24, 27};
  double time_limit = 10;
  int threads = 1;
  kspin::cli::ArgumentCursor args(argc, argv);
  while (!args.done()) {
    const std::string flag = args.next();
    if (flag == "--kspin") kspin_table = true;
    else if (flag == "--synthetic") synthetic = true;
    else if (flag == "--executor") executor = true;
    else if (flag == "--circuit") circuit = args.value_of(flag);
    else if (flag == "--time-limit") time_limit = kspin::cli::parse_real(flag, args.value_of(flag), 0.01, 1e6);
    else if (flag == "--threads") threads = static_cast<int>(kspin::cli::parse_integer(flag, args.value_of(flag), 1, 1024));
    else if (flag == "--widths") {
      widths.clear();
      std::string list = args.value_of(flag);
      for (std::size_t start = 0; start <= list.size();) {
        const std::size_t comma = std::min(list.find(',', start), list.size());
        widths.push_back(kspin::cli::parse_real(flag, list.substr(start, comma - start), 1, 60));
        start = comma + 1;
      }
    }
    else if (flag == "--data") data = args.value_of(flag);
    else if (flag == "--repeats") repeats = static_cast<int>(kspin::cli::parse_integer(flag, args.value_of(flag), 1, 10000));
    else kspin::cli::bad_argument("unknown option " + flag + " (tnco_speed [--data DIR] [--repeats N] [--kspin] [--synthetic] | --executor [--circuit FILE] [--widths W,...] [--time-limit S] [--threads T])");
  }
  if (executor) return executor_table(circuit.empty() ? data / "circuit_n53_m10_s0_e0_pABCDCDAB.qsim" : circuit, widths, time_limit, threads);
  if (!synthetic && !std::filesystem::is_directory(data))
    kspin::cli::bad_argument("no Sycamore folder at " + data.string() + "; give --data DIR or --synthetic");
  if (kspin_table) return kspin_formulation_table(data);
  std::vector<std::pair<std::string, tn::Network>> networks;
  if (synthetic) {
    kspin::Rng rng(7);
    for (const Index tensors : {100, 200}) networks.emplace_back("random " + std::to_string(tensors), tn::test::random_network(rng, tensors, tensors, 2));
  } else {
    for (const char* name : {"n53_m12", "n53_m14", "n53_m16", "n53_m18", "n53_m20"})
      networks.emplace_back(name, tn::read_rlsolver_file(data / "rlsolver" / (std::string(name) + ".txt")));
  }
  std::printf("| network | tensors | greedy ms | random-greedy trial ms | bisection trial, K-spin starts, ms |"
              " bisection trial, random starts, ms | engine share of a K-spin bisection trial | greedy + reconfiguration trial ms |"
              " greedy + local anneal + reconfiguration trial ms |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& [name, network] : networks) {
    const double greedy = median_seconds(repeats * 5, [&](int) { (void)tn::greedy_path(network); });
    const tn::RandomGreedyParameters draws;
    const double random_greedy = median_seconds(repeats * 5, [&](int r) {
      kspin::Rng rng(kspin::mix_seed(1, static_cast<std::uint64_t>(r)));
      (void)tn::greedy_path(network, draws.draw(rng), rng);
    });
    tn::PartitionTrialParameters bisection;
    bisection.subtree_size = 0;
    const double with_kspin = median_seconds(repeats, [&](int r) {
      kspin::Rng rng(static_cast<std::uint64_t>(r));
      (void)tn::partition_trial(network, bisection, rng);
    });
    tn::PartitionTrialParameters random_starts = bisection;
    random_starts.bisection.kspin_replicas = 0;
    const double without = median_seconds(repeats, [&](int r) {
      kspin::Rng rng(static_cast<std::uint64_t>(r));
      (void)tn::partition_trial(network, random_starts, rng);
    });
    tn::PartitionTrialParameters refined;
    refined.builder = tn::TreeBuilder::greedy;
    refined.subtree_size = 10;
    const double greedy_refined = median_seconds(repeats, [&](int r) {
      kspin::Rng rng(static_cast<std::uint64_t>(r));
      (void)tn::partition_trial(network, refined, rng);
    });
    tn::PartitionTrialParameters annealed = refined;
    annealed.local_anneal = tn::LocalAnnealParameters{};  // TreeSA's schedule, as the search's annealed trials
    const double greedy_annealed = median_seconds(std::max(1, repeats / 3), [&](int r) {
      kspin::Rng rng(static_cast<std::uint64_t>(r));
      (void)tn::partition_trial(network, annealed, rng);
    });
    std::printf("| %s | %ld | %.2f | %.2f | %.1f | %.1f | %.0f%% | %.0f | %.0f |\n", name.c_str(), static_cast<long>(network.tensor_count()),
                1e3 * greedy, 1e3 * random_greedy, 1e3 * with_kspin, 1e3 * without,
                100.0 * std::max(0.0, with_kspin - without) / with_kspin, 1e3 * greedy_refined, 1e3 * greedy_annealed);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return kspin::cli::run_program("tnco_speed", "", [&] { return run(argc, argv); });
}
