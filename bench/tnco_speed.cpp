// tnco_speed: the speed table of issue 10 (markdown on stdout): greedy on the Sycamore networks
// in milliseconds, the time of one trial of each optimizer, and the share of a bisection trial
// that the K-spin engine takes (a bisection trial with K-spin replicas against the same trial
// with random starts: the relaxation is what the replicas add).
//   tnco_speed [--data DIR] [--repeats N]
// DIR defaults to ../shared/data/sycamore next to the source tree.
#include <kspin/core/cli.hpp>
#include <kspin/tnco/tnco.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

namespace {

namespace tn = kspin::tnco;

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

int run(int argc, char** argv) {
  std::filesystem::path data = std::filesystem::path(KSPIN_SOURCE_DIR) / ".." / "shared" / "data" / "sycamore";
  int repeats = 9;
  kspin::cli::ArgumentCursor args(argc, argv);
  while (!args.done()) {
    const std::string flag = args.next();
    if (flag == "--data") data = args.value_of(flag);
    else if (flag == "--repeats") repeats = static_cast<int>(kspin::cli::parse_integer(flag, args.value_of(flag), 1, 10000));
    else kspin::cli::bad_argument("unknown option " + flag + " (tnco_speed [--data DIR] [--repeats N])");
  }
  if (!std::filesystem::is_directory(data)) kspin::cli::bad_argument("no Sycamore folder at " + data.string() + "; give --data DIR");
  std::printf("| network | tensors | greedy ms | random-greedy trial ms | bisection trial, K-spin starts, ms |"
              " bisection trial, random starts, ms | engine share of a K-spin bisection trial | greedy + reconfiguration trial ms |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const char* name : {"n53_m12", "n53_m14", "n53_m16", "n53_m18", "n53_m20"}) {
    const tn::Network network = tn::read_rlsolver_file(data / "rlsolver" / (std::string(name) + ".txt"));
    const double greedy = median_seconds(repeats * 5, [&](int) { (void)tn::greedy_path(network); });
    const tn::RandomGreedyParameters draws;
    const double random_greedy = median_seconds(repeats * 5, [&](int r) {
      kspin::Rng rng(kspin::mix_seed(1, static_cast<std::uint64_t>(r)));
      (void)tn::greedy_path(network, draws.draw(rng), rng());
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
    std::printf("| %s | %ld | %.2f | %.2f | %.1f | %.1f | %.0f%% | %.0f |\n", name, static_cast<long>(network.tensor_count()),
                1e3 * greedy, 1e3 * random_greedy, 1e3 * with_kspin, 1e3 * without,
                100.0 * std::max(0.0, with_kspin - without) / with_kspin, 1e3 * greedy_refined);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return kspin::cli::run_program("tnco_speed", "", [&] { return run(argc, argv); });
}
