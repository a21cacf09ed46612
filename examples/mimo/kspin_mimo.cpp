// kspin-mimo: downlink beamforming methods side by side on the same random channels (App. F).
// Channel entries CN(0, 1), noise variance 1, P = 10^(SNR/10).
//
// Usage: kspin-mimo --antennas N --users M --snr-db X --samples S [--seed N] [--methods LIST]
//                   [--json] [learned-mode and solver options, see --help]
#include <kspin/core/cli.hpp>
#include <kspin/core/interrupt.hpp>
#include <kspin/mimo/methods.hpp>

#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

namespace {

using kspin::Index;
namespace cli = kspin::cli;
namespace mimo = kspin::mimo;

const char* const usage =
    "usage: kspin-mimo --antennas N --users M --snr-db X --samples S [options]\n"
    "  --antennas N            base-station antennas, 1..256\n"
    "  --users M               single-antenna users, 1..256 (zf and zf_wf need M <= N)\n"
    "  --snr-db X              transmit SNR in dB, -50..60: P = 10^(X/10), noise variance 1\n"
    "  --samples S             channels (CN(0,1) entries), 1..100000\n"
    "  --seed N                seed of the channels (default 1)\n"
    "  --methods LIST          comma-separated subset of\n"
    "                          mrt,zf,mmse,zf_wf,wmmse,slsqp,kspin_solve,kspin_learned (default: all;\n"
    "                          slsqp only when kspin is built with NLopt)\n"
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
  std::vector<std::string> methods = mimo::method_names();
  bool json = false;
  bool help = false;
  mimo::MethodSettings settings;
};

Options parse(int argc, char** argv) {
  Options options;
  options.settings.training.steps = 4;
  options.settings.training.training_channels = 64;
  options.settings.training.iterations = 30;
  bool antennas = false, users = false, snr = false, samples = false;
  std::string training_flag;  // the last training option given (a loaded model skips the training)
  for (cli::ArgumentCursor cursor(argc, argv); !cursor.done();) {
    const std::string flag = cursor.next();
    if (flag == "--help" || flag == "-h") {
      options.help = true;
      return options;
    }
    if (!cli::ArgumentCursor::is_flag(flag)) cli::bad_argument("unexpected argument '" + flag + "'");
    if (flag == "--steps" || flag == "--train-channels" || flag == "--train-iterations" || flag == "--warmup")
      training_flag = flag;
    if (flag == "--json") {
      options.json = true;
    } else if (flag == "--antennas") {
      options.antennas = cli::parse_integer(flag, cursor.value_of(flag), 1, 256);
      antennas = true;
    } else if (flag == "--users") {
      options.users = cli::parse_integer(flag, cursor.value_of(flag), 1, 256);
      users = true;
    } else if (flag == "--snr-db") {
      options.snr_db = cli::parse_real(flag, cursor.value_of(flag), -50.0, 60.0);
      snr = true;
    } else if (flag == "--samples") {
      options.samples = cli::parse_integer(flag, cursor.value_of(flag), 1, 100000);
      samples = true;
    } else if (flag == "--seed") {
      options.seed = cli::parse_seed(flag, cursor.value_of(flag));
    } else if (flag == "--methods") {
      options.methods = mimo::parse_methods(cursor.value_of(flag));
    } else if (flag == "--steps") {
      options.settings.training.steps = cli::parse_integer(flag, cursor.value_of(flag), 1, 100);
    } else if (flag == "--train-channels") {
      options.settings.training.training_channels = cli::parse_integer(flag, cursor.value_of(flag), 1, 100000);
    } else if (flag == "--train-iterations") {
      options.settings.training.iterations = cli::parse_integer(flag, cursor.value_of(flag), 0, 100000);
    } else if (flag == "--warmup") {
      options.settings.training.warmup_iterations = cli::parse_integer(flag, cursor.value_of(flag), 0, 100000);
    } else if (flag == "--load-model") {
      options.settings.load_model = cursor.value_of(flag);
    } else if (flag == "--save-model") {
      options.settings.save_model = cursor.value_of(flag);
    } else if (flag == "--random-starts") {
      options.settings.solve.random_starts = cli::parse_integer(flag, cursor.value_of(flag), 0, 64);
    } else if (flag == "--solve-iterations") {
      options.settings.solve.iterations = cli::parse_integer(flag, cursor.value_of(flag), 0, 100000);
    } else if (flag == "--slsqp-max-seconds") {
      options.settings.set_slsqp_max_seconds(cli::parse_real(flag, cursor.value_of(flag), 0.0, 1e6));
    } else {
      cli::bad_argument("unknown option " + flag);
    }
  }
  if (!antennas) cli::bad_argument("--antennas is required");
  if (!users) cli::bad_argument("--users is required");
  if (!snr) cli::bad_argument("--snr-db is required");
  if (!samples) cli::bad_argument("--samples is required");
  if (options.settings.load_model && !training_flag.empty())
    cli::bad_argument(training_flag + " sets the training, which --load-model skips (the file brings its trained model)");
  for (const std::string& method : options.methods) {
    if ((method == "zf" || method == "zf_wf") && options.users > options.antennas) {
      cli::bad_argument("method " + method + " needs --users <= --antennas");
    }
  }
  return options;
}

void print_json(const Options& options, const mimo::Comparison& comparison) {
  kspin::json::JsonObject methods;
  for (const std::string& name : options.methods) {
    if (!comparison.methods.contains(name)) continue;  // interrupted before its first channel
    const mimo::MethodStats& stats = comparison.methods.at(name);
    methods.add(name, kspin::json::JsonObject().add("sum_rate", stats.sum_rate).add("time_s", stats.seconds)
                          .add("channels", stats.channels));
  }
  kspin::json::JsonObject line;
  line.add("antennas", options.antennas).add("users", options.users).add("snr_db", options.snr_db)
      .add("samples", options.samples).add("methods", methods)
      .add("interrupted", comparison.status == kspin::Status::interrupted);
  std::cout << line.str() << '\n';
}

}  // namespace

// Exit codes (kspin/core/cli.hpp): 0 success, 1 a file that cannot be read or written, 2 bad input,
// 130 / 143 a SIGINT / SIGTERM ended the comparison at the next channel (or training iteration):
// the methods' figures over the channels they solved are printed, "interrupted": true.
int main(int argc, char** argv) {
  return cli::run_program("kspin-mimo", usage, [&] {
    const Options options = parse(argc, argv);
    if (options.help) {
      std::cout << usage;
      return 0;
    }
    kspin::install_interrupt_handler();  // Ctrl-C: the figures so far; a second one ends it at once
    const mimo::Comparison comparison = mimo::compare_methods(options.antennas, options.users, options.snr_db,
                                                              options.samples, options.seed, options.methods,
                                                              options.settings);
    std::cout << "N = " << options.antennas << " antennas, M = " << options.users << " users, SNR " << options.snr_db
              << " dB (P = " << mimo::LinkBudget::from_snr_db(options.snr_db).power
              << ", noise variance 1), " << options.samples << " channels, seed " << options.seed << '\n';
    if (comparison.training_seconds > 0.0) {
      std::cout << "kspin_learned: trained in " << comparison.training_seconds << " s, mean Eq. 28 objective "
                << comparison.learned_objective_before << " -> " << comparison.learned_objective_after << '\n';
    }
    std::cout << std::left << std::setw(15) << "method" << std::right << std::setw(14) << "sum-rate" << std::setw(16)
              << "ms / channel" << std::setw(14) << "max |W|^2/P" << '\n';
    for (const std::string& name : options.methods) {
      if (!comparison.methods.contains(name)) continue;
      const mimo::MethodStats& stats = comparison.methods.at(name);
      std::cout << std::left << std::setw(15) << name << std::right << std::fixed << std::setprecision(4)
                << std::setw(14) << stats.sum_rate << std::setw(16) << stats.seconds * 1e3 << std::setw(14)
                << stats.worst_power_ratio << std::defaultfloat << '\n';
    }
    if (comparison.status == kspin::Status::interrupted) {
      std::cout << "interrupted:";
      for (const std::string& name : options.methods) {
        const auto found = comparison.methods.find(name);
        std::cout << ' ' << name << ' ' << (found == comparison.methods.end() ? 0 : found->second.channels) << '/'
                  << options.samples;
      }
      std::cout << " channels solved\n";
    }
    if (options.json) print_json(options, comparison);
    return kspin::cli::exit_code_of(comparison.status);
  });
}
