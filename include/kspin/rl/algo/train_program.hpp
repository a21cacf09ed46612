// kspin/rl/algo/train_program.hpp - a program's `train` command on any kspin::rl environment (what
// kspin-rl and kspin-mujoco run): the common options, the config file split between the run, the
// environment and the algorithm, kspin::rl's multi-seed runner, the summary over seeds, and seed
// sweeps over MPI ranks. Not part of <kspin/rl/rl.hpp>: a program includes it on its own.
//
//   kspin::rl::program::TrainOptions o;            // filled by parse_train_option per flag
//   kspin::rl::program::TrainContext context;      // the program's name, JSON fields, config lines
//   return kspin::rl::program::train_on(o, context, environment_parameters, config_file);
//
// MPI (built with KSPIN_WITH_MPI, Debian's OpenMPI; kspin/core/mpi.hpp): started by mpirun / srun,
// the R ranks split the S seeds into contiguous blocks; each rank trains its block (in --threads
// threads) and writes its own seed directories in the shared --out (so resuming per seed works as before); rank 0 checks
// or writes <out>/config.cfg first, gathers every seed's evaluations, prints the summary and the
// JSON line and writes curve.csv and summary.json. A seed's result depends only on its seed, so
// the summary equals the single-process one. A failure on any rank aborts the whole job
// (mpi::finish: MPI_Abort with the exit code). Started without a launcher, the program runs as
// one process.
#pragma once

#include "kspin/core/cli.hpp"
#include "kspin/core/interrupt.hpp"
#include "kspin/core/json.hpp"
#include "kspin/core/mpi.hpp"
#include "kspin/core/text_io.hpp"
#include "kspin/rl/rl.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace kspin::rl::program {

namespace detail {
// A SeedResult as numbers (for MPI_Gatherv) and back.
inline void pack(const rl::SeedResult& r, std::vector<double>& out) {
  out.insert(out.end(), {static_cast<double>(r.seed), static_cast<double>(r.environment_steps),
                         static_cast<double>(r.episodes), r.seconds, r.resumed ? 1.0 : 0.0,
                         static_cast<double>(static_cast<int>(r.status)), static_cast<double>(r.evaluations.size())});
  for (const rl::EvaluationRecord& e : r.evaluations)
    out.insert(out.end(), {static_cast<double>(e.environment_steps), e.mean_return, e.std_return,
                           static_cast<double>(e.episodes), e.goal_fraction});
}
inline rl::SeedResult unpack(const double*& at) {
  rl::SeedResult r;
  r.seed = static_cast<std::uint64_t>(at[0]);
  r.environment_steps = static_cast<std::int64_t>(at[1]);
  r.episodes = static_cast<Index>(at[2]);
  r.seconds = at[3];
  r.resumed = at[4] != 0;
  r.status = static_cast<Status>(static_cast<int>(at[5]));
  const std::size_t count = static_cast<std::size_t>(at[6]);
  at += 7;
  for (std::size_t k = 0; k < count; ++k, at += 5)
    r.evaluations.push_back({static_cast<std::int64_t>(at[0]), at[1], at[2], static_cast<Index>(at[3]), at[4]});
  if (!r.evaluations.empty()) r.final_evaluation = r.evaluations.back();
  return r;
}

}  // namespace detail

// Trains seeds first_seed .. first_seed + seeds - 1 with train_block(first, count) (which runs
// kspin::rl::run_seeds on them): in this process, or split over the MPI job's ranks. Returns all
// seeds' results on rank 0 (an empty vector on the other ranks).
template <class TrainBlock>
std::vector<rl::SeedResult> train_seeds_distributed(const rl::RunParameters& run, const std::filesystem::path& out,
                                                    const std::string& config_text, TrainBlock&& train_block) {
  const mpi::Session& session = mpi::session();
  if (!session.active || session.size == 1) return train_block(run.first_seed, run.seeds);
#if KSPIN_WITH_MPI
  int refused = 0;
  std::string message;
  if (session.rank == 0 && !out.empty()) {
    try {
      rl::prepare_output_directory(out, config_text);
    } catch (const std::exception& error) {
      refused = 1;
      message = error.what();
    }
  }
  MPI_Bcast(&refused, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (refused) {
    if (session.rank == 0) throw std::invalid_argument(message);
    std::exit(2);  // rank 0 reports the error
  }
  const Index ranks = session.size, rank = session.rank;
  const Index begin = run.seeds * rank / ranks, end = run.seeds * (rank + 1) / ranks;
  std::vector<rl::SeedResult> mine;
  if (end > begin) mine = train_block(run.first_seed + begin, end - begin);
  std::vector<double> packed;
  for (const rl::SeedResult& r : mine) detail::pack(r, packed);
  int count = static_cast<int>(packed.size());
  std::vector<int> counts(static_cast<std::size_t>(session.size)), offsets(counts.size());
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<double> all;
  if (session.rank == 0) {
    int total = 0;
    for (std::size_t i = 0; i < counts.size(); ++i) {
      offsets[i] = total;
      total += counts[i];
    }
    all.resize(static_cast<std::size_t>(total));
  }
  MPI_Gatherv(packed.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, 0, MPI_COMM_WORLD);
  std::vector<rl::SeedResult> results;
  if (session.rank == 0)
    for (const double* at = all.data(); at < all.data() + all.size();) results.push_back(detail::unpack(at));
  return results;
#else
  return train_block(run.first_seed, run.seeds);
#endif
}

// ---------------------------------------------------------------- options
struct TrainOptions {
  std::string algo, config, out;
  Index steps = 0, seeds = 0, threads = 1, first_seed = 1;
  double checkpoint_every_s = 30;
  bool json = false;
};

inline constexpr const char* train_options_usage =
    "  --algo A        ppo, ppo+h, ddpg or ddpg+h\n"
    "  --steps N       environment steps per seed (or `steps = N` in the config)\n"
    "  --seeds S       number of seeds\n"
    "  --threads T     seeds trained at once (default 1); under mpirun the ranks split the seeds\n"
    "  --config FILE   `key = value` hyperparameters, e.g. bench/configs/\n"
    "  --out DIR       CSV logs, checkpoints, curve.csv, summary.json; rerunning resumes\n"
    "  --first-seed K  seeds K, K + 1, ... (default 1)\n"
    "  --checkpoint-every S  seconds between checkpoints with --out (default 30; 0: every iteration)\n"
    "  --json          print one JSON line at the end\n";

// Consumes `flag` (and its value) when it is one of the options above; false otherwise.
inline bool parse_train_option(const std::string& flag, kspin::cli::ArgumentCursor& arguments, TrainOptions& o) {
  constexpr long long largest_count = 1LL << 40;
  const auto count = [&](Index low) {
    return static_cast<Index>(kspin::cli::parse_integer(flag, arguments.value_of(flag), low, largest_count));
  };
  if (flag == "--json") {
    o.json = true;
  } else if (flag == "--algo") {
    const std::string value = arguments.value_of(flag);
    if (value != "ppo" && value != "ppo+h" && value != "ddpg" && value != "ddpg+h")
      kspin::cli::bad_argument("--algo must be ppo, ppo+h, ddpg or ddpg+h, got '" + value + "'");
    o.algo = value;
  } else if (flag == "--steps") {
    o.steps = count(1);
  } else if (flag == "--seeds") {
    o.seeds = count(1);
  } else if (flag == "--threads") {
    o.threads = count(1);
  } else if (flag == "--first-seed") {
    o.first_seed = count(0);
  } else if (flag == "--checkpoint-every") {
    o.checkpoint_every_s = kspin::cli::parse_real(flag, arguments.value_of(flag), 0.0, 1e9);
  } else if (flag == "--config") {
    o.config = arguments.value_of(flag);
  } else if (flag == "--out") {
    o.out = arguments.value_of(flag);
  } else {
    return false;
  }
  return true;
}

inline void require_train_options(const TrainOptions& o) {
  if (o.algo.empty()) kspin::cli::bad_argument("train needs --algo");
  if (o.seeds == 0) kspin::cli::bad_argument("train needs --seeds");
}

// A program's `train` arguments from argv[first]: each flag goes first to
// parse_own(flag, arguments) (the program's own options: true when it took the flag), then to
// parse_train_option; any other flag is unknown. Ends with require_train_options.
template <class ParseOwn>
void parse_train_arguments(int argc, char** argv, int first, TrainOptions& o, ParseOwn&& parse_own) {
  kspin::cli::ArgumentCursor arguments(argc, argv, first);
  while (!arguments.done()) {
    const std::string flag = arguments.next();
    if (parse_own(flag, arguments) || parse_train_option(flag, arguments, o)) continue;
    kspin::cli::bad_argument("unknown option: " + flag);
  }
  require_train_options(o);
}

// What a program adds to the command: its name, the JSON fields that name the environment
// (`"env": "pendulum"`, or `"env": ..., "task": ...`), lines naming it in <out>/config.cfg, keys
// of the config file that are not the run's or the algorithm's (the environment's own), and
// extra JSON fields written after the run (e.g. kspin-mujoco's simulation failures).
struct TrainContext {
  std::string program;
  json::JsonObject json_fields;
  std::string config_lines;
  std::function<bool(std::string_view)> other_key = [](std::string_view) { return false; };
  std::function<json::JsonObject()> json_after = [] { return json::JsonObject(); };
};

// The programs' JSON lines show 10 significant digits.
constexpr int json_digits = 10;

// make(parameters, seed) builds one seed's trainer from the final parameters.
template <class Env, class Parameters, class Make>
int train_with(const TrainOptions& o, const TrainContext& c, const Env& env, Parameters parameters,
               const rl::ConfigFile& file, Make&& make) {
  rl::RunParameters run;
  rl::apply_config(run, file, [&](std::string_view key) { return !rl::is_run_parameter(key); });
  rl::apply_config(parameters, file, [&](std::string_view key) { return rl::is_run_parameter(key) || c.other_key(key); });
  const bool with_h = o.algo.ends_with("+h");
  for (const rl::ConfigEntry& e : file.entries)
    if (e.key == "use_h_term" && (e.value == "true") != with_h)
      kspin::cli::bad_argument(file.source + ":" + std::to_string(e.line) + ": use_h_term = " + e.value +
                               " contradicts --algo " + o.algo);
  parameters.h_term.enabled = with_h;
  if (o.steps > 0) run.steps = o.steps;
  if (o.steps == 0 && std::none_of(file.entries.begin(), file.entries.end(),
                                   [](const rl::ConfigEntry& e) { return e.key == "steps"; }))
    kspin::cli::bad_argument("train needs --steps (or `steps = N` in the config)");
  run.seeds = o.seeds;
  run.threads = o.threads;
  run.first_seed = o.first_seed;
  run.checkpoint_interval_s = o.checkpoint_every_s;
  if constexpr (requires { parameters.total_steps; }) parameters.total_steps = run.steps;        // PPO's annealing
  if constexpr (requires { parameters.per_beta_steps; }) parameters.per_beta_steps = run.steps;  // DDPG's PER beta
  parameters.validate();
  run.validate();
  const mpi::Session& session = mpi::session();
  using rl::spec;  // and the environment's own, by argument-dependent lookup
  const std::string env_name = spec(env).name;
  const std::string kind = o.algo + " " + env_name;
  const std::string config_text = "# " + c.program + " train: the configuration of this output directory\n" +
                                  c.config_lines + "algo = " + o.algo + "\n" + rl::format_config(run) +
                                  rl::format_config(parameters);
  if (session.rank == 0)
    std::fprintf(stderr, "%s train: %s on %s, %lld steps x %lld seeds, %lld thread(s)%s\n", c.program.c_str(),
                 o.algo.c_str(), env_name.c_str(), static_cast<long long>(run.steps), static_cast<long long>(run.seeds),
                 static_cast<long long>(run.threads),
                 session.size > 1 ? (" per rank, " + std::to_string(session.size) + " MPI ranks").c_str() : "");
  // the runner's on_step hook (kspin/rl/algo/runner.hpp), called under its lock: the progress line
  struct PrintProgress {
    Index evaluations;
    void on_step(const rl::RunProgress& p) const {
      std::fprintf(stderr, "seed %llu: evaluation %lld/%lld at %lld steps: return %.2f +- %.2f (%.1f s)\n",
                   static_cast<unsigned long long>(p.seed), static_cast<long long>(p.evaluation),
                   static_cast<long long>(evaluations), static_cast<long long>(p.environment_steps),
                   p.record.mean_return, p.record.std_return, p.seconds);
    }
  };
  const auto make_trainer = [&](std::uint64_t seed) { return make(parameters, seed); };
  // Ctrl-C / SIGTERM: every running seed stops after its current iteration and saves its
  // checkpoint; the same command then continues (a second signal ends the program at once).
  kspin::install_interrupt_handler();
  const std::vector<rl::SeedResult> results = train_seeds_distributed(
      run, std::filesystem::path(o.out), config_text, [&](Index first, Index count) {
        rl::RunParameters block = run;
        block.first_seed = first;
        block.seeds = count;
        return rl::run_seeds(make_trainer, env, block, kind, config_text, std::filesystem::path(o.out),
                             PrintProgress{run.evaluations});
      });
  if (session.rank != 0) return 0;
  const auto unfinished = std::count_if(results.begin(), results.end(), [](const rl::SeedResult& r) {
    return r.status == Status::interrupted || r.status == Status::stopped_by_callback;
  });
  if (unfinished > 0) {  // an interrupt (here or on another rank) stopped seeds before their end
    std::fprintf(stderr, "%s train: interrupted; %lld of %zu seeds finished%s\n", c.program.c_str(),
                 static_cast<long long>(results.size() - static_cast<std::size_t>(unfinished)), results.size(),
                 o.out.empty() ? " (no --out: nothing to resume from)"
                               : ", the others' checkpoints saved: the same command continues them");
    if (o.json) {
      json::JsonObject line(json_digits);
      line.merge(c.json_fields).add("algo", o.algo).add("steps", run.steps).add("seeds", results.size())
          .add("first_seed", run.first_seed).add("seeds_finished", static_cast<Index>(results.size()) - unfinished)
          .add("interrupted", true);
      std::printf("%s\n", line.str().c_str());
    }
    return kspin::interrupt_exit_code();  // 130 / 143; summary.json and curve.csv wait for the last seed
  }
  std::vector<double> finals;
  double seconds = 0, goal = 0;
  Index reaching = 0;  // seeds whose deterministic policy ends by termination in >= half the episodes
  std::vector<json::JsonObject> diverged;  // the seeds whose training diverged (kept in the statistics)
  for (const rl::SeedResult& r : results) {
    if (r.resumed) std::fprintf(stderr, "seed %llu: continued from %s\n", static_cast<unsigned long long>(r.seed), o.out.c_str());
    if (r.status == Status::non_finite) {
      std::fprintf(stderr, "seed %llu: training diverged at %lld steps%s%s; its final return is the last finite policy's\n",
                   static_cast<unsigned long long>(r.seed), static_cast<long long>(r.environment_steps),
                   r.divergence.empty() ? "" : ": ", r.divergence.c_str());
      diverged.push_back(json::JsonObject().add("seed", r.seed).add("at_steps", r.environment_steps));
    }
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
  json::JsonObject line(json_digits);
  line.merge(c.json_fields).add("algo", o.algo).add("steps", run.steps).add("seeds", results.size())
      .add("first_seed", run.first_seed).add_array("final_returns", finals).add("mean", s.mean).add("std", s.std)
      .add("variance", s.variance).add("iqm", s.iqm).add_array("ci95", std::vector<double>{s.ci95_low, s.ci95_high})
      .add("goal_fraction", goal / n).add("seeds_reaching_goal", reaching).add_array("diverged_seeds", diverged)
      .add("evaluation_episodes", run.evaluation_episodes).merge(c.json_after()).add("seconds_per_seed", seconds / n);
  if (!o.out.empty()) {
    rl::write_curve_csv(results, std::filesystem::path(o.out) / "curve.csv");
    const std::filesystem::path summary = std::filesystem::path(o.out) / "summary.json";
    kspin::detail::write_text_file(summary, line.str() + "\n", "cannot write the summary");
  }
  if (o.json) std::printf("%s\n", line.str().c_str());
  return 0;
}

// PPO or DDPG (with or without the H-term) on env, as --algo says.
template <class Env>
int train_on(const TrainOptions& o, const TrainContext& c, const Env& env, const rl::ConfigFile& file) {
  if (o.algo == "ppo" || o.algo == "ppo+h")
    return train_with(o, c, env, rl::PpoParameters{}, file, [&](const rl::PpoParameters& p, std::uint64_t seed) {
      return rl::make_ppo_trainer<float>(env, p, seed);
    });
  return train_with(o, c, env, rl::DdpgParameters{}, file, [&](const rl::DdpgParameters& p, std::uint64_t seed) {
    return rl::make_ddpg_trainer<float>(env, p, seed);
  });
}

}  // namespace kspin::rl::program
