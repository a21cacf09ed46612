// kspin-rl: reinforcement learning with the H-term from the command line.
//
//   kspin-rl toy --problem {shortest-path,blackmailer,optimal-stopping} [--gamma G] [--json]
//       Value iteration on the App. B MDP from a sweep of initial values, without the H-term,
//       with Eq. 4-6's H-term (with_h) and with App. B's divergent H (with_paper_h); prints per
//       initial value the fraction of live states where the final policy terminates at once, and
//       with --json one final line {"problem", "gamma", "without_h": {"terminal_fraction"}, ...}
//       where terminal_fraction averages over the sweep.
//
//   kspin-rl train --env {pendulum,mountaincar} --algo {ppo,ppo+h,ddpg,ddpg+h} --steps N --seeds S
//                  [--threads T] [--config FILE] [--out DIR] [--first-seed K] [--checkpoint-every S] [--json]
//       Trains S seeds (K, K + 1, ...) for N environment steps each (kspin/rl/algo/runner.hpp),
//       evaluating the deterministic policy on >= 10 episodes along the way; prints progress on
//       stderr and a summary over seeds (mean, std, IQM, 95% bootstrap CI of the final returns).
//       --config reads `key = value` hyperparameters (bench/configs/); --out writes per-seed CSVs,
//       checkpoints, curve.csv and summary.json, and a rerun with the same --out resumes.
//       Under `mpirun -n R` (built with MPI) the ranks split the seeds (kspin/rl/algo/train_program.hpp).
// Exit codes (kspin/core/cli.hpp): 0 success; 2 bad input (an unknown or malformed option, a
// malformed config file, an unknown key, a checkpoint or output directory of another
// configuration); 1 a failure while running (a config file that does not exist or cannot be read,
// an output directory or log that cannot be created or written).
#include <kspin/core/cli.hpp>
#include <kspin/rl/algo/train_program.hpp>
#include <kspin/rl/rl.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace {

namespace rl = kspin::rl;

const std::string usage = std::string(
    "usage: kspin-rl toy --problem {shortest-path,blackmailer,optimal-stopping} [--gamma G] [--json]\n"
    "  --problem P  the App. B MDP\n"
    "  --gamma G    discount in (0, 1] (default 1: Fig. 3; < 1: Fig. 4)\n"
    "  --json       print one JSON line at the end\n"
    "       kspin-rl train --env {pendulum,mountaincar} --algo {ppo,ppo+h,ddpg,ddpg+h} --steps N --seeds S\n"
    "                      [--threads T] [--config FILE] [--out DIR] [--first-seed K] [--checkpoint-every S]\n"
    "                      [--json]\n"
    "  --env E         pendulum or mountaincar\n") +
    kspin::rl::program::train_options_usage;

struct ToyOptions {
  std::string problem;
  double gamma = 1.0;
  bool json = false;
};

using kspin::cli::bad_argument;

// A discount in (0, 1]: cli::parse_real checks [0, 1], and 0 is refused here.
double parse_gamma(const std::string& text) {
  const double value = kspin::cli::parse_real("--gamma", text, 0.0, 1.0);
  if (value <= 0) bad_argument("--gamma must lie in (0, 1], got " + text);
  return value;
}

ToyOptions parse_toy(int argc, char** argv) {
  ToyOptions options;
  kspin::cli::ArgumentCursor arguments(argc, argv, 2);
  while (!arguments.done()) {
    const std::string flag = arguments.next();
    if (flag == "--json") {
      options.json = true;
    } else if (flag == "--problem") {
      const std::string value = arguments.value_of(flag);
      if (value != "shortest-path" && value != "blackmailer" && value != "optimal-stopping")
        bad_argument("--problem must be shortest-path, blackmailer or optimal-stopping, got '" + value + "'");
      options.problem = value;
    } else if (flag == "--gamma") {
      options.gamma = parse_gamma(arguments.value_of(flag));
    } else {
      bad_argument("unknown option: " + flag);
    }
  }
  if (options.problem.empty()) bad_argument("toy needs --problem");
  return options;
}

int run_toy(const ToyOptions& options) {
  const rl::FiniteMdp mdp = rl::app_b_mdp(options.problem, options.gamma);
  const std::vector<double> sweep{-5.0, -1.0, 0.0, 0.5, 0.99, 1.0, 1.1, 1.2, 2.0, 5.0, 10.0, 100.0};
  const rl::HTermMode modes[] = {rl::HTermMode::none, rl::HTermMode::segment_return, rl::HTermMode::paper_divergent};
  double totals[3] = {0, 0, 0};
  std::printf("%s, gamma = %g: fraction of live states whose final policy terminates at once\n", options.problem.c_str(),
              options.gamma);
  std::printf("%10s  %10s  %10s  %12s\n", "V0", "without_h", "with_h", "with_paper_h");
  for (double v0 : sweep) {
    double fractions[3];
    for (int m = 0; m < 3; ++m) {
      rl::ValueIterationParameters parameters;
      parameters.gamma = options.gamma;
      parameters.max_iterations = 200000;
      parameters.h_term.mode = modes[m];
      const rl::TabularResult result =
          rl::value_iteration(mdp, kspin::Vector<double>::Constant(mdp.state_count, v0), parameters);
      fractions[m] = rl::immediate_termination_fraction(mdp, result.policy);
      totals[m] += fractions[m] / static_cast<double>(sweep.size());
    }
    std::printf("%10g  %10.3f  %10.3f  %12.3f\n", v0, fractions[0], fractions[1], fractions[2]);
  }
  if (options.json) {
    kspin::json::JsonObject line(10);
    line.add("problem", options.problem).add("gamma", options.gamma).add("initial_values", sweep.size())
        .add("without_h", kspin::json::JsonObject().add_fixed("terminal_fraction", totals[0], 6))
        .add("with_h", kspin::json::JsonObject().add_fixed("terminal_fraction", totals[1], 6))
        .add("with_paper_h", kspin::json::JsonObject().add_fixed("terminal_fraction", totals[2], 6));
    std::printf("%s\n", line.str().c_str());
  }
  return 0;
}

// ---------------------------------------------------------------- train
struct TrainOptions {
  std::string env;
  kspin::rl::program::TrainOptions common;
};

TrainOptions parse_train(int argc, char** argv) {
  TrainOptions o;
  kspin::rl::program::parse_train_arguments(argc, argv, 2, o.common,
                                            [&](const std::string& flag, kspin::cli::ArgumentCursor& arguments) {
                                              if (flag != "--env") return false;
                                              const std::string value = arguments.value_of(flag);
                                              if (value != "pendulum" && value != "mountaincar")
                                                bad_argument("--env must be pendulum or mountaincar, got '" + value + "'");
                                              o.env = value;
                                              return true;
                                            });
  if (o.env.empty()) bad_argument("train needs --env");
  return o;
}

int run_train(const TrainOptions& o) {
  rl::ConfigFile file{"(no config)", {}};
  if (!o.common.config.empty()) file = rl::read_config(o.common.config);
  kspin::rl::program::TrainContext context;
  context.program = "kspin-rl";
  context.json_fields.add("env", o.env);
  if (o.env == "pendulum") {
    context.config_lines = "env = " + rl::spec(rl::PendulumParameters{}).name + "\n";
    return kspin::rl::program::train_on(o.common, context, rl::PendulumParameters{}, file);
  }
  context.config_lines = "env = " + rl::spec(rl::MountainCarContinuousParameters{}).name + "\n";
  return kspin::rl::program::train_on(o.common, context, rl::MountainCarContinuousParameters{}, file);
}

}  // namespace

int main(int argc, char** argv) {
  // --help or -h anywhere (`kspin-rl train --help` too) prints the usage and exits 0, before any
  // other argument is checked, as in the other programs
  for (int i = 1; i < argc; ++i) kspin::cli::exit_with_usage_on_help(argv[i], usage);
  return kspin::mpi::finish(kspin::cli::run_program("kspin-rl", usage, [&] {
    if (argc < 2) bad_argument("missing command");
    const std::string command = argv[1];
    if (command == "toy") return run_toy(parse_toy(argc, argv));
    if (command == "train") return run_train(parse_train(argc, argv));
    bad_argument("unknown command '" + command + "' (commands: toy, train)");
  }));
}
