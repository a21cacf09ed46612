// mimo_table: the paper's Table 12 grid (N = M in {4, 8, 16, 32}, SNR in {10, 20} dB) with every
// method side by side on the same channels, printed as a markdown table: mean sum-rate
// (bit/s/Hz) and mean time per channel. Channel entries CN(0, 1), noise variance 1,
// P = 10^(SNR/10). Goals (issue 4): kspin_solve >= WMMSE's mean sum-rate on every row;
// kspin_learned >= 98% of WMMSE's at <= 1/10 of its time.
//
// Usage: mimo_table [--sizes 4,8,16,32] [--snrs 10,20] [--samples 500] [--samples-32 100]
//                   [--methods LIST] [--seed N] [--slsqp-max-seconds T] [--repetitions R] [--steps K]
#include <kspin/core/cli.hpp>
#include <kspin/mimo/methods.hpp>

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using kspin::Index;
namespace cli = kspin::cli;
namespace mimo = kspin::mimo;

const char* const usage =
    "usage: mimo_table [--sizes LIST] [--snrs LIST] [--samples S] [--samples-32 S] [--methods LIST]\n"
    "                  [--seed N] [--slsqp-max-seconds T] [--steps K] [--train-iterations I]\n"
    "  --sizes LIST           N = M values (default 4,8,16,32)\n"
    "  --snrs LIST            SNRs in dB (default 10,20)\n"
    "  --samples S            channels per row for N < 32 (default 500)\n"
    "  --samples-32 S         channels per row for N >= 32 (default 100)\n"
    "  --methods LIST         subset of mrt,zf,mmse,zf_wf,wmmse,slsqp,kspin_solve,kspin_learned (default all;\n"
    "                         slsqp only when kspin is built with NLopt)\n"
    "  --seed N               seed of the channels (default 1)\n"
    "  --slsqp-max-seconds T  SLSQP time limit per channel, 0 = none (default 0)\n"
    "  --repetitions R        a method whose pass over the channels takes < 1 s is timed R times,\n"
    "                         the fastest pass reported (default 3)\n"
    "  --steps K              kspin_learned unrolled steps (default 4)\n"
    "  --train-iterations I   kspin_learned Adam iterations on theta (default 60)\n";

std::vector<double> parse_list(const std::string& flag, const std::string& text, double low, double high) {
  std::vector<double> values;
  std::stringstream stream(text);
  for (std::string part; std::getline(stream, part, ',');) values.push_back(cli::parse_real(flag, part, low, high));
  if (values.empty()) cli::bad_argument(flag + " needs at least one value");
  return values;
}

std::string cell(const mimo::MethodStats& stats) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2) << stats.sum_rate << " (";
  const double ms = stats.seconds * 1e3;
  if (ms >= 1000.0) {
    out << std::setprecision(2) << ms / 1e3 << " s)";
  } else if (ms >= 1.0) {
    out << std::setprecision(2) << ms << " ms)";
  } else {
    out << std::setprecision(1) << ms * 1e3 << " us)";
  }
  return out.str();
}

struct TableOptions {
  std::vector<double> sizes{4, 8, 16, 32};
  std::vector<double> snrs{10, 20};
  Index samples = 500;
  Index samples_32 = 100;
  Index repetitions = 3;
  std::uint64_t seed = 1;
  std::vector<std::string> methods = mimo::method_names();
  mimo::MethodSettings settings;
  bool help = false;
};

TableOptions parse(int argc, char** argv) {
  TableOptions options;
  options.settings.training.steps = 4;
  options.settings.training.training_channels = 64;
  options.settings.training.iterations = 60;
  for (cli::ArgumentCursor cursor(argc, argv); !cursor.done();) {
    const std::string flag = cursor.next();
    if (flag == "--help" || flag == "-h") {
      options.help = true;
      return options;
    }
    if (flag == "--sizes") {
      options.sizes = parse_list(flag, cursor.value_of(flag), 1, 256);
    } else if (flag == "--snrs") {
      options.snrs = parse_list(flag, cursor.value_of(flag), -50, 60);
    } else if (flag == "--samples") {
      options.samples = cli::parse_integer(flag, cursor.value_of(flag), 1, 1000000);
    } else if (flag == "--samples-32") {
      options.samples_32 = cli::parse_integer(flag, cursor.value_of(flag), 1, 1000000);
    } else if (flag == "--methods") {
      options.methods = mimo::parse_methods(cursor.value_of(flag));
    } else if (flag == "--seed") {
      options.seed = cli::parse_seed(flag, cursor.value_of(flag));
    } else if (flag == "--slsqp-max-seconds") {
      options.settings.set_slsqp_max_seconds(cli::parse_real(flag, cursor.value_of(flag), 0.0, 1e6));
    } else if (flag == "--repetitions") {
      options.repetitions = cli::parse_integer(flag, cursor.value_of(flag), 1, 100);
    } else if (flag == "--steps") {
      options.settings.training.steps = cli::parse_integer(flag, cursor.value_of(flag), 1, 100);
    } else if (flag == "--train-iterations") {
      options.settings.training.iterations = cli::parse_integer(flag, cursor.value_of(flag), 0, 100000);
    } else {
      cli::bad_argument("unknown option " + flag);
    }
  }
  return options;
}

int run(int argc, char** argv) {
  const TableOptions options = parse(argc, argv);
  if (options.help) {
    std::cout << usage;
    return 0;
  }
  const std::vector<std::string>& methods = options.methods;
  const bool has_wmmse = std::find(methods.begin(), methods.end(), "wmmse") != methods.end();
  const bool has_solve = std::find(methods.begin(), methods.end(), "kspin_solve") != methods.end();
  const bool has_learned = std::find(methods.begin(), methods.end(), "kspin_learned") != methods.end();

  std::cout << "| N = M | SNR (dB) | channels |";
  for (const std::string& name : methods) std::cout << ' ' << name << " |";
  if (has_wmmse && has_solve) std::cout << " solve - wmmse |";
  if (has_wmmse && has_learned) std::cout << " learned / wmmse rate | learned / wmmse time | learned training |";
  std::cout << "\n|---:|---:|---:|";
  for (std::size_t m = 0; m < methods.size(); ++m) std::cout << "---:|";
  if (has_wmmse && has_solve) std::cout << "---:|";
  if (has_wmmse && has_learned) std::cout << "---:|---:|---:|";
  std::cout << '\n' << std::flush;
  for (double size : options.sizes) {
    for (double snr : options.snrs) {
      const Index n = static_cast<Index>(size);
      const Index count = n >= 32 ? options.samples_32 : options.samples;
      const mimo::Comparison result = mimo::compare_methods(n, n, snr, count, options.seed, methods,
                                                            options.settings, options.repetitions, 1.0);
      std::cout << std::defaultfloat << std::setprecision(6) << "| " << n << " | " << snr << " | " << count << " |";
      for (const std::string& name : methods) std::cout << ' ' << cell(result.methods.at(name)) << " |";
      std::cout << std::fixed;
      if (has_wmmse && has_solve) {
        std::cout << ' ' << std::showpos << std::setprecision(3)
                  << result.methods.at("kspin_solve").sum_rate - result.methods.at("wmmse").sum_rate << std::noshowpos
                  << " |";
      }
      if (has_wmmse && has_learned) {
        const mimo::MethodStats& wm = result.methods.at("wmmse");
        const mimo::MethodStats& le = result.methods.at("kspin_learned");
        std::cout << ' ' << std::setprecision(4) << le.sum_rate / wm.sum_rate << " | " << le.seconds / wm.seconds
                  << " | " << std::setprecision(1) << result.training_seconds << " s |";
      }
      std::cout << std::defaultfloat << '\n' << std::flush;
    }
  }
  return 0;
}

}  // namespace

// Exit codes (kspin/core/cli.hpp): 0 success, 1 a failure while running, 2 bad input.
int main(int argc, char** argv) {
  return cli::run_program("mimo_table", usage, [&] { return run(argc, argv); });
}
