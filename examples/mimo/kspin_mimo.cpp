// kspin-mimo: downlink beamforming methods side by side on the same random channels (App. F).
// Channel entries CN(0, 1), noise variance 1, P = 10^(SNR/10).
//
// Usage: kspin-mimo --antennas N --users M --snr-db X --samples S [--seed N] [--methods LIST]
//                   [--json] [learned-mode and solver options, see --help]
#include "mimo_methods.hpp"

#include <cstdlib>
#include <iomanip>
#include <iostream>

namespace {

using kspin::Index;
namespace programs = kspin::mimo::programs;

const char* const usage =
    "usage: kspin-mimo --antennas N --users M --snr-db X --samples S [options]\n"
    "  --antennas N            base-station antennas, 1..256\n"
    "  --users M               single-antenna users, 1..256 (zf and zf_wf need M <= N)\n"
    "  --snr-db X              transmit SNR in dB, -50..60: P = 10^(X/10), noise variance 1\n"
    "  --samples S             channels (CN(0,1) entries), 1..100000\n"
    "  --seed N                seed of the channels (default 1)\n"
    "  --methods LIST          comma-separated subset of\n"
    "                          mrt,zf,mmse,zf_wf,wmmse,slsqp,kspin_solve,kspin_learned (default: all)\n"
    "  --json                  print one final JSON line with every method's mean sum-rate and time\n"
    "  --steps K               kspin_learned: unrolled steps, 1..100 (default 4)\n"
    "  --train-channels C      kspin_learned: training channels, 1..100000 (default 64)\n"
    "  --train-iterations I    kspin_learned: Adam iterations on theta, 0..100000 (default 30)\n"
    "  --warmup I              kspin_learned: MMSE-surrogate curriculum iterations first (default 0)\n"
    "  --load-model FILE       kspin_learned: load trained parameters instead of training\n"
    "  --save-model FILE       kspin_learned: save the trained parameters\n"
    "  --random-starts R       kspin_solve: random replicas besides WMMSE and MMSE, 0..64 (default 2)\n"
    "  --solve-iterations I    kspin_solve: Adam iterations, 0..100000 (default 300)\n"
    "  --slsqp-max-seconds T   slsqp: time limit per channel, 0 = none (default 0)\n";

struct Options {
  Index antennas = 0;
  Index users = 0;
  double snr_db = 0.0;
  Index samples = 0;
  std::uint64_t seed = 1;
  std::vector<std::string> methods = programs::method_names();
  bool json = false;
  programs::MethodSettings settings;
};

Options parse(int argc, char** argv) {
  Options options;
  options.settings.training.steps = 4;
  options.settings.training.training_channels = 64;
  options.settings.training.iterations = 30;
  bool antennas = false, users = false, snr = false, samples = false;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      std::cout << usage;
      std::exit(0);
    }
    if (flag == "--json") {
      options.json = true;
      continue;
    }
    if (flag.rfind("--", 0) != 0) throw std::invalid_argument("unexpected argument '" + flag + "'");
    if (i + 1 >= argc) throw std::invalid_argument(flag + " needs a value (or is unknown)");
    const std::string value = argv[++i];
    if (flag == "--antennas") {
      options.antennas = programs::parse_integer(flag, value, 1, 256);
      antennas = true;
    } else if (flag == "--users") {
      options.users = programs::parse_integer(flag, value, 1, 256);
      users = true;
    } else if (flag == "--snr-db") {
      options.snr_db = programs::parse_real(flag, value, -50.0, 60.0);
      snr = true;
    } else if (flag == "--samples") {
      options.samples = programs::parse_integer(flag, value, 1, 100000);
      samples = true;
    } else if (flag == "--seed") {
      options.seed = static_cast<std::uint64_t>(programs::parse_integer(flag, value, 0, 1LL << 62));
    } else if (flag == "--methods") {
      options.methods = programs::parse_methods(value);
    } else if (flag == "--steps") {
      options.settings.training.steps = programs::parse_integer(flag, value, 1, 100);
    } else if (flag == "--train-channels") {
      options.settings.training.training_channels = programs::parse_integer(flag, value, 1, 100000);
    } else if (flag == "--train-iterations") {
      options.settings.training.iterations = programs::parse_integer(flag, value, 0, 100000);
    } else if (flag == "--warmup") {
      options.settings.training.warmup_iterations = programs::parse_integer(flag, value, 0, 100000);
    } else if (flag == "--load-model") {
      options.settings.load_model = value;
    } else if (flag == "--save-model") {
      options.settings.save_model = value;
    } else if (flag == "--random-starts") {
      options.settings.solve.random_starts = programs::parse_integer(flag, value, 0, 64);
    } else if (flag == "--solve-iterations") {
      options.settings.solve.iterations = programs::parse_integer(flag, value, 0, 100000);
    } else if (flag == "--slsqp-max-seconds") {
      options.settings.slsqp.max_seconds = programs::parse_real(flag, value, 0.0, 1e6);
    } else {
      throw std::invalid_argument("unknown option " + flag);
    }
  }
  if (!antennas) throw std::invalid_argument("--antennas is required");
  if (!users) throw std::invalid_argument("--users is required");
  if (!snr) throw std::invalid_argument("--snr-db is required");
  if (!samples) throw std::invalid_argument("--samples is required");
  for (const std::string& method : options.methods) {
    if ((method == "zf" || method == "zf_wf") && options.users > options.antennas) {
      throw std::invalid_argument("method " + method + " needs --users <= --antennas");
    }
  }
  return options;
}

void print_json(const Options& options, const programs::Comparison& comparison) {
  std::cout << std::setprecision(10) << "{\"antennas\": " << options.antennas << ", \"users\": " << options.users
            << ", \"snr_db\": " << options.snr_db << ", \"samples\": " << options.samples << ", \"methods\": {";
  bool first = true;
  for (const std::string& name : options.methods) {
    const programs::MethodStats& stats = comparison.methods.at(name);
    std::cout << (first ? "" : ", ") << '"' << name << "\": {\"sum_rate\": " << stats.sum_rate
              << ", \"time_s\": " << stats.seconds << '}';
    first = false;
  }
  std::cout << "}}\n";
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  try {
    options = parse(argc, argv);
  } catch (const std::exception& error) {
    std::cerr << "kspin-mimo: " << error.what() << "\n" << usage;
    return 2;
  }
  try {
    const programs::Comparison comparison = programs::compare_methods(
        options.antennas, options.users, options.snr_db, options.samples, options.seed, options.methods,
        options.settings);
    std::cout << "N = " << options.antennas << " antennas, M = " << options.users << " users, SNR " << options.snr_db
              << " dB (P = " << kspin::mimo::LinkBudget::from_snr_db(options.snr_db).power
              << ", noise variance 1), " << options.samples << " channels, seed " << options.seed << '\n';
    if (comparison.training_seconds > 0.0) {
      std::cout << "kspin_learned: trained in " << comparison.training_seconds << " s, mean Eq. 28 objective "
                << comparison.learned_objective_before << " -> " << comparison.learned_objective_after << '\n';
    }
    std::cout << std::left << std::setw(15) << "method" << std::right << std::setw(14) << "sum-rate" << std::setw(16)
              << "ms / channel" << std::setw(14) << "max |W|^2/P" << '\n';
    for (const std::string& name : options.methods) {
      const programs::MethodStats& stats = comparison.methods.at(name);
      std::cout << std::left << std::setw(15) << name << std::right << std::fixed << std::setprecision(4)
                << std::setw(14) << stats.sum_rate << std::setw(16) << stats.seconds * 1e3 << std::setw(14)
                << stats.worst_power_ratio << std::defaultfloat << '\n';
    }
    if (options.json) print_json(options, comparison);
  } catch (const std::invalid_argument& error) {
    std::cerr << "kspin-mimo: " << error.what() << '\n';
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "kspin-mimo: " << error.what() << '\n';
    return 1;
  }
  return 0;
}
