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
// Exit codes (kspin/core/cli.hpp): 0 success; 2 bad input (an unknown or malformed option, a
// malformed config file, an unknown key, a checkpoint or output directory of another
// configuration); 1 a failure while running (a config file that does not exist or cannot be read,
// an output directory or log that cannot be created or written).
#include <kspin/core/cli.hpp>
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

const char* const usage =
    "usage: kspin-rl toy --problem {shortest-path,blackmailer,optimal-stopping} [--gamma G] [--json]\n"
    "  --problem P  the App. B MDP\n"
    "  --gamma G    discount in (0, 1] (default 1: Fig. 3; < 1: Fig. 4)\n"
    "  --json       print one JSON line at the end\n"
    "       kspin-rl train --env {pendulum,mountaincar} --algo {ppo,ppo+h,ddpg,ddpg+h} --steps N --seeds S\n"
    "                      [--threads T] [--config FILE] [--out DIR] [--first-seed K] [--checkpoint-every S]\n"
    "                      [--json]\n"
    "  --steps N       environment steps per seed (or `steps = N` in the config)\n"
    "  --seeds S       number of seeds\n"
    "  --threads T     seeds trained at once (default 1)\n"
    "  --config FILE   `key = value` hyperparameters, e.g. bench/configs/pendulum-ppo.cfg\n"
    "  --out DIR       CSV logs, checkpoints, curve.csv, summary.json; rerunning resumes\n"
    "  --first-seed K  seeds K, K + 1, ... (default 1)\n"
    "  --checkpoint-every S  seconds between checkpoints with --out (default 30; 0: every iteration)\n"
    "  --json          print one JSON line at the end\n";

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
    std::printf("{\"problem\": \"%s\", \"gamma\": %.10g, \"initial_values\": %zu, \"without_h\": {\"terminal_fraction\": %.6f}, "
                "\"with_h\": {\"terminal_fraction\": %.6f}, \"with_paper_h\": {\"terminal_fraction\": %.6f}}\n",
                options.problem.c_str(), options.gamma, sweep.size(), totals[0], totals[1], totals[2]);
  }
  return 0;
}

// ---------------------------------------------------------------- train
struct TrainOptions {
  std::string env, algo, config, out;
  kspin::Index steps = 0, seeds = 0, threads = 1, first_seed = 1;
  double checkpoint_every_s = 30;
  bool json = false;
};

constexpr long long largest_count = 1LL << 40;

kspin::Index parse_count(const std::string& flag, const std::string& text, kspin::Index low) {
  return static_cast<kspin::Index>(kspin::cli::parse_integer(flag, text, low, largest_count));
}

TrainOptions parse_train(int argc, char** argv) {
  TrainOptions o;
  kspin::cli::ArgumentCursor arguments(argc, argv, 2);
  while (!arguments.done()) {
    const std::string flag = arguments.next();
    if (flag == "--json") {
      o.json = true;
      continue;
    }
    if (flag != "--env" && flag != "--algo" && flag != "--steps" && flag != "--seeds" && flag != "--threads" &&
        flag != "--config" && flag != "--out" && flag != "--first-seed" && flag != "--checkpoint-every")
      bad_argument("unknown option: " + flag);
    const std::string value = arguments.value_of(flag);
    if (flag == "--env") {
      if (value != "pendulum" && value != "mountaincar")
        bad_argument("--env must be pendulum or mountaincar, got '" + value + "'");
      o.env = value;
    } else if (flag == "--algo") {
      if (value != "ppo" && value != "ppo+h" && value != "ddpg" && value != "ddpg+h")
        bad_argument("--algo must be ppo, ppo+h, ddpg or ddpg+h, got '" + value + "'");
      o.algo = value;
    } else if (flag == "--steps") {
      o.steps = parse_count(flag, value, 1);
    } else if (flag == "--seeds") {
      o.seeds = parse_count(flag, value, 1);
    } else if (flag == "--threads") {
      o.threads = parse_count(flag, value, 1);
    } else if (flag == "--first-seed") {
      o.first_seed = parse_count(flag, value, 0);
    } else if (flag == "--checkpoint-every") {
      o.checkpoint_every_s = kspin::cli::parse_real(flag, value, 0.0, 1e9);
    } else if (flag == "--config") {
      o.config = value;
    } else {
      o.out = value;
    }
  }
  if (o.env.empty()) bad_argument("train needs --env");
  if (o.algo.empty()) bad_argument("train needs --algo");
  if (o.seeds == 0) bad_argument("train needs --seeds");
  return o;
}

std::string json_number(double value) {
  if (!std::isfinite(value)) return "null";
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

// make(parameters, seed) builds one seed's trainer from the final parameters.
template <class Env, class Parameters, class Make>
int train_with(const TrainOptions& o, const Env& env, Parameters parameters, const rl::ConfigFile& file, Make&& make) {
  rl::RunParameters run;
  rl::apply_config(run, file, [](std::string_view key) { return !rl::is_run_parameter(key); });
  rl::apply_config(parameters, file, rl::is_run_parameter);
  const bool with_h = o.algo.ends_with("+h");
  for (const rl::ConfigEntry& e : file.entries)
    if (e.key == "use_h_term" && (e.value == "true") != with_h)
      bad_argument(file.source + ":" + std::to_string(e.line) + ": use_h_term = " + e.value + " contradicts --algo " +
                   o.algo);
  parameters.use_h_term = with_h;
  if (o.steps > 0) run.steps = o.steps;
  if (o.steps == 0 && std::none_of(file.entries.begin(), file.entries.end(),
                                   [](const rl::ConfigEntry& e) { return e.key == "steps"; }))
    bad_argument("train needs --steps (or `steps = N` in the config)");
  run.seeds = o.seeds;
  run.threads = o.threads;
  run.first_seed = o.first_seed;
  run.checkpoint_interval_s = o.checkpoint_every_s;
  if constexpr (requires { parameters.total_steps; }) parameters.total_steps = run.steps;        // PPO's annealing
  if constexpr (requires { parameters.per_beta_steps; }) parameters.per_beta_steps = run.steps;  // DDPG's PER beta
  parameters.validate();
  run.validate();
  const std::string env_name = rl::spec(env).name;
  const std::string kind = o.algo + " " + env_name;
  std::string config_text = "# kspin-rl train: the configuration of this output directory\nenv = " + env_name +
                            "\nalgo = " + o.algo + "\n" + rl::format_config(run) + rl::format_config(parameters);
  std::fprintf(stderr, "kspin-rl train: %s on %s, %lld steps x %lld seeds, %lld thread(s)\n", o.algo.c_str(),
               env_name.c_str(), static_cast<long long>(run.steps), static_cast<long long>(run.seeds),
               static_cast<long long>(run.threads));
  // the runner's on_step hook (kspin/rl/algo/runner.hpp), called under its lock: the progress line
  struct PrintProgress {
    kspin::Index evaluations;
    void on_step(const rl::RunProgress& p) const {
      std::fprintf(stderr, "seed %llu: evaluation %lld/%lld at %lld steps: return %.2f +- %.2f (%.1f s)\n",
                   static_cast<unsigned long long>(p.seed), static_cast<long long>(p.evaluation),
                   static_cast<long long>(evaluations), static_cast<long long>(p.environment_steps),
                   p.record.mean_return, p.record.std_return, p.seconds);
    }
  };
  const auto make_trainer = [&](std::uint64_t seed) { return make(parameters, seed); };
  const std::vector<rl::SeedResult> results =
      rl::run_seeds(make_trainer, env, run, kind, config_text, std::filesystem::path(o.out), PrintProgress{run.evaluations});
  std::vector<double> finals;
  double seconds = 0, goal = 0;
  kspin::Index reaching = 0;  // seeds whose deterministic policy ends at the goal in >= half the episodes
  for (const rl::SeedResult& r : results) {
    if (r.resumed) std::fprintf(stderr, "seed %llu: continued from %s\n", static_cast<unsigned long long>(r.seed), o.out.c_str());
    finals.push_back(r.final_evaluation.mean_return);
    seconds += r.seconds;
    goal += r.final_evaluation.goal_fraction;
    reaching += r.final_evaluation.goal_fraction >= 0.5;
  }
  const rl::SampleSummary s = rl::summarize(finals, 12345);
  const double n = static_cast<double>(results.size());
  std::printf("%s on %s: final return over %zu seeds: mean %.2f, std %.2f, IQM %.2f, 95%% CI [%.2f, %.2f]; "
              "%.2f s per seed\n",
              o.algo.c_str(), env_name.c_str(), results.size(), s.mean, s.std, s.iqm, s.ci95_low, s.ci95_high, seconds / n);
  std::ostringstream json;
  json << "{\"env\": \"" << o.env << "\", \"algo\": \"" << o.algo << "\", \"steps\": " << run.steps
       << ", \"seeds\": " << results.size() << ", \"first_seed\": " << run.first_seed << ", \"final_returns\": [";
  for (std::size_t i = 0; i < finals.size(); ++i) json << (i ? ", " : "") << json_number(finals[i]);
  json << "], \"mean\": " << json_number(s.mean) << ", \"std\": " << json_number(s.std)
       << ", \"variance\": " << json_number(s.variance) << ", \"iqm\": " << json_number(s.iqm) << ", \"ci95\": ["
       << json_number(s.ci95_low) << ", " << json_number(s.ci95_high) << "], \"goal_fraction\": " << json_number(goal / n)
       << ", \"seeds_reaching_goal\": " << reaching
       << ", \"evaluation_episodes\": " << run.evaluation_episodes << ", \"seconds_per_seed\": " << json_number(seconds / n)
       << "}";
  if (!o.out.empty()) {
    rl::write_curve_csv(results, std::filesystem::path(o.out) / "curve.csv");
    const std::filesystem::path summary = std::filesystem::path(o.out) / "summary.json";
    std::ofstream out(summary, std::ios::trunc);
    out << json.str() << '\n';
    out.close();
    if (!out) kspin::detail::fail_io(summary.string(), "cannot write the summary");
  }
  if (o.json) std::printf("%s\n", json.str().c_str());
  return 0;
}

template <class Env> int train_on(const TrainOptions& o, const Env& env, const rl::ConfigFile& file) {
  if (o.algo == "ppo" || o.algo == "ppo+h") {
    return train_with(o, env, rl::PpoParameters{}, file, [&](const rl::PpoParameters& p, std::uint64_t seed) {
      return rl::make_ppo_trainer<float>(env, p, seed);
    });
  }
  return train_with(o, env, rl::DdpgParameters{}, file, [&](const rl::DdpgParameters& p, std::uint64_t seed) {
    return rl::make_ddpg_trainer<float>(env, p, seed);
  });
}

int run_train(const TrainOptions& o) {
  rl::ConfigFile file{"(no config)", {}};
  if (!o.config.empty()) file = rl::read_config(o.config);
  if (o.env == "pendulum") return train_on(o, rl::PendulumParameters{}, file);
  return train_on(o, rl::MountainCarContinuousParameters{}, file);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    std::cout << usage;
    return 0;
  }
  return kspin::cli::run_program("kspin-rl", usage, [&] {
    if (argc < 2) bad_argument("missing command");
    const std::string command = argv[1];
    if (command == "toy") return run_toy(parse_toy(argc, argv));
    if (command == "train") return run_train(parse_train(argc, argv));
    bad_argument("unknown command '" + command + "' (commands: toy, train)");
  });
}
