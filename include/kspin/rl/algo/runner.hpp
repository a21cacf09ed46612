// kspin/rl/algo/runner.hpp - runs one training configuration over S seeds (in threads), with
// periodic deterministic evaluations, per-episode CSV logs, checkpoints, and resumption.
//
// With an output directory, seed s writes into <out>/seed-<s>/:
//   episodes.csv     environment_steps,episode_return,length,terminated   (training episodes)
//   evaluations.csv  environment_steps,mean_return,std_return,goal_fraction,episodes
//   iterations.csv   environment_steps,actor_loss,critic_loss,entropy,h_energy,learning_rate
//                    (the trainer's last_update after every train_iteration; h_energy is H^ of
//                    Eq. 5 on the last segment batch, the paper's Fig. 6; nan where not computed)
//   checkpoint.bin   the whole trainer state (kspin/rl/algo/checkpoint.hpp), every
//                    checkpoint_interval_s seconds and at the end
//   result.cfg       written when the seed is done: final_return = ..., etc.
// and <out>/config.cfg records the configuration. Running again with the same directory skips
// finished seeds (reading result.cfg) and resumes unfinished ones from their checkpoint; the CSV
// rows written after that checkpoint are dropped, so a killed run continues exactly as the
// uninterrupted one (same numbers, same files). A directory made with another configuration is
// refused.
//
// Evaluation k (k = 1..evaluations) runs once training has reached ceil(k steps / evaluations)
// environment steps: evaluation_episodes episodes of the deterministic policy, seeded from the
// run's seed and k; the last one is the seed's final return.
//
// Callbacks (kspin/core/callbacks.hpp, the one callback style of kspin): run_seeds and run_seed
// take `callbacks...` after their arguments, each with any of
//     void on_begin(const RunParameters& p);               // once, before any seed starts
//     bool on_step(const RunProgress& progress);           // after every evaluation of every seed
//     void on_end(const std::vector<SeedResult>& results); // once, after the last seed (run_seeds)
//     void on_end(const SeedResult& result);               // (run_seed: its one seed)
// on_step is called under a lock from the seed's thread (run_seeds trains seeds in threads), so a
// callback needs no locking of its own; on_begin and on_end run on the calling thread. An on_step
// returning true stops the run: the seed that reported stops at once, every other running seed
// after its current iteration, and no further seed starts. A stopped seed saves its checkpoint
// (with an output directory), so running again resumes it as after a kill; its SeedResult has
// status stopped_by_callback (a seed that never started too, with no evaluations), while a seed
// whose steps ran out has status completed. An interrupt (Ctrl-C once a program installed
// kspin/core/interrupt.hpp's handler) stops the run the same way, each running seed after its
// current iteration, with status interrupted instead: its checkpoint saved, so that running the
// same command again continues it exactly.
//
// Divergence: when train_iteration throws TrainingDiverged (a NaN or Inf gradient; common.hpp),
// that seed's training stops there and its remaining evaluations are made at once, of the
// policy as it was (the trainers check before applying an update, so its parameters are the
// last finite ones), each recorded at its scheduled step count: the seed stays in the results,
// its curve and its final return, as what the algorithm ended with. Its SeedResult has status
// non_finite, environment_steps where training stopped and `divergence` the message; result.cfg
// records both (status = non_finite, diverged_at_steps), so a resumed run reads it back, and the
// seed's checkpoint is that policy's (saved at the divergence, mid-iteration: for evaluating it,
// e.g. kspin-mujoco evaluate, not for training on).
//
// Errors: a file or directory that cannot be created, opened, read or written raises
// std::runtime_error (detail::fail_io: kspin-rl exits with 1); a malformed CSV row, a checkpoint of
// another kind, version or shape, or an output directory of another configuration raises
// std::invalid_argument (exit code 2).
//
// Thread safety: the functions hold no state between calls. One run_seeds call's seeds share the
// caller's environment parameters (read only), the callbacks (called under the lock) and
// make_trainer, which the seeds' threads call at the same time: it must be safe to call
// concurrently (a lambda that builds a trainer from parameters it captures is).
#pragma once

#include "kspin/core/callbacks.hpp"
#include "kspin/core/clock.hpp"
#include "kspin/core/status.hpp"
#include "kspin/core/text_io.hpp"
#include "kspin/core/worker_pool.hpp"
#include "kspin/rl/algo/checkpoint.hpp"
#include "kspin/rl/algo/config.hpp"
#include "kspin/rl/algo/training.hpp"
#include "kspin/rl/common.hpp"
#include "kspin/rl/random.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <mutex>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace kspin::rl {

struct RunParameters {
  Index steps = 100000;               // environment steps per seed (the last iteration may overshoot), >= 1
  Index seeds = 1;                    // S seeds: first_seed, first_seed + 1, ..., in [1, 2^20]
  Index first_seed = 1;               // >= 0
  Index threads = 1;                  // seeds trained at once, in [1, 4096]
  Index evaluation_episodes = 10;     // deterministic episodes per evaluation, in [1, 2^20]
  Index evaluations = 10;             // evenly spaced over the run; the last gives the final return, in [1, 2^20]
  double checkpoint_interval_s = 30;  // between checkpoints (with an output directory); 0: every iteration

  void validate() const {
    constexpr const char* where = "RunParameters";
    detail::require(steps >= 1, where, "steps must be >= 1, got ", steps);
    // Upper bounds where a count sizes the run's memory (a result per seed, a thread per thread)
    // or one evaluation's work, so that a typo is refused instead of exhausting memory or time
    constexpr Index largest_count = Index{1} << 20;
    detail::require(seeds >= 1 && seeds <= largest_count, where, "seeds must lie in [1, 2^20], got ", seeds);
    detail::require(first_seed >= 0, where, "first_seed must be >= 0, got ", first_seed);
    detail::require(threads >= 1 && threads <= 4096, where, "threads must lie in [1, 4096], got ", threads);
    detail::require(evaluation_episodes >= 1 && evaluation_episodes <= largest_count, where,
                    "evaluation_episodes must lie in [1, 2^20], got ", evaluation_episodes);
    detail::require(evaluations >= 1 && evaluations <= largest_count, where, "evaluations must lie in [1, 2^20], got ",
                    evaluations);
    detail::require(std::isfinite(checkpoint_interval_s) && checkpoint_interval_s >= 0, where,
                    "checkpoint_interval_s must be finite and >= 0");
  }
};

// The keys a config file may set; they shape the results (threads and checkpoint_interval_s do
// not, and seeds only adds or drops whole seeds, so they are options of the caller).
template <class V> void visit_fields(RunParameters& p, V&& visit) {
  visit("steps", p.steps);
  visit("evaluation_episodes", p.evaluation_episodes);
  visit("evaluations", p.evaluations);
}

// Whether `key` is one of RunParameters' config keys (a config file mixes them with an
// algorithm's: apply each struct's keys and let the other skip them).
inline bool is_run_parameter(std::string_view key) {
  RunParameters run;
  bool found = false;
  visit_fields(run, [&](const char* name, auto&) { found = found || key == name; });
  return found;
}

struct SeedResult {
  std::uint64_t seed = 0;
  EvaluationRecord final_evaluation;         // the last evaluation: the seed's final return
  std::vector<EvaluationRecord> evaluations; // all of them, in order
  std::int64_t environment_steps = 0;
  Index episodes = 0;                        // training episodes finished
  double seconds = 0;                        // training and evaluation time, over all sessions
  bool resumed = false;                      // continued from a checkpoint or read back finished
  // completed: the seed trained to RunParameters::steps and made every evaluation (or was read back
  // finished); stopped_by_callback: a callback's on_step stopped the run before that (a seed that
  // never started has no evaluations); non_finite: training diverged at environment_steps
  // (TrainingDiverged) and the remaining evaluations are of the last finite policy.
  Status status = Status::completed;
  std::string divergence;  // non_finite: what diverged (TrainingDiverged's message)
};

// What the runner reports to on_step after each evaluation.
struct RunProgress {
  std::uint64_t seed = 0;
  std::int64_t environment_steps = 0;
  Index evaluation = 0;  // 1-based index of the evaluation just made
  EvaluationRecord record;
  double seconds = 0;
};

namespace detail {
inline void create_output_directory(const std::filesystem::path& directory) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) fail_io(directory.string(), "cannot create the output directory (", error.message(), ")");
}

inline std::int64_t evaluation_target(const RunParameters& p, Index k) {
  return (static_cast<std::int64_t>(k) * p.steps + p.evaluations - 1) / p.evaluations;
}

// Keeps the header and the rows whose first column is <= max_steps.
inline void truncate_csv(const std::filesystem::path& path, std::int64_t max_steps) {
  if (!std::filesystem::exists(path)) return;
  std::ifstream in(path);
  if (!in) fail_io(path.string(), "cannot open the CSV log");
  std::string line, kept;
  bool header = true;
  while (std::getline(in, line)) {
    if (header) {
      kept += line + "\n";
      header = false;
      continue;
    }
    const std::size_t comma = line.find(',');
    std::int64_t steps = 0;
    std::istringstream(line.substr(0, comma)) >> steps;
    if (steps <= max_steps) kept += line + "\n";
  }
  if (in.bad()) fail_io(path.string(), "cannot read the CSV log");
  in.close();
  write_text_file(path, kept, "cannot rewrite the CSV log");
}

inline std::string format_evaluation_row(const EvaluationRecord& r) {
  std::ostringstream row;
  row << std::setprecision(17) << r.environment_steps << ',' << r.mean_return << ',' << r.std_return << ','
      << r.goal_fraction << ',' << r.episodes << '\n';
  return row.str();
}

inline EvaluationRecord parse_evaluation_row(const std::string& line, const std::string& where) {
  EvaluationRecord r;
  std::istringstream in(line);
  char c1 = 0, c2 = 0, c3 = 0, c4 = 0;
  in >> r.environment_steps >> c1 >> r.mean_return >> c2 >> r.std_return >> c3 >> r.goal_fraction >> c4 >> r.episodes;
  detail::require(!in.fail() && c1 == ',' && c2 == ',' && c3 == ',' && c4 == ',', where, "malformed row '", line, "'");
  return r;
}

inline std::vector<EvaluationRecord> read_evaluations(const std::filesystem::path& path) {
  std::vector<EvaluationRecord> records;
  std::ifstream in(path);
  if (!in) fail_io(path.string(), "cannot open the evaluation log");
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line))
    if (!line.empty()) records.push_back(parse_evaluation_row(line, path.string()));
  if (in.bad()) fail_io(path.string(), "cannot read the evaluation log");
  return records;
}
}  // namespace detail

namespace detail {
// The files of one seed's directory.
struct SeedFiles {
  std::filesystem::path checkpoint, done, episodes_csv, evaluations_csv, iterations_csv;
  explicit SeedFiles(const std::filesystem::path& directory)
      : checkpoint(directory / "checkpoint.bin"), done(directory / "result.cfg"),
        episodes_csv(directory / "episodes.csv"), evaluations_csv(directory / "evaluations.csv"),
        iterations_csv(directory / "iterations.csv") {}
};

inline constexpr const char* episodes_header = "environment_steps,episode_return,length,terminated\n";
inline constexpr const char* evaluations_header = "environment_steps,mean_return,std_return,goal_fraction,episodes\n";
inline constexpr const char* iterations_header =
    "environment_steps,actor_loss,critic_loss,entropy,h_energy,learning_rate\n";

// A divergence message as result.cfg holds it: one line without a comment character (config.hpp's
// format), never empty (a key needs a value).
inline std::string one_line_message(std::string message) {
  for (char& c : message)
    if (c == '\n' || c == '\r' || c == '#') c = ' ';
  const std::size_t first = message.find_first_not_of(" \t"), last = message.find_last_not_of(" \t");
  return first == std::string::npos ? std::string("(no message)") : message.substr(first, last - first + 1);
}

// A seed that finished in an earlier run, read back from its result.cfg and evaluation log.
// result.cfg is what write_finished_seed writes: the keys seed, final_return, environment_steps,
// episodes and seconds (and, for a diverged seed, status = non_finite, diverged_at_steps and
// divergence), each once and of its type. A missing, unknown or malformed key, another seed's
// number or a final return that is not the log's last evaluation is refused by name
// (std::invalid_argument): a damaged result is not taken for the seed's.
inline SeedResult read_finished_seed(const SeedFiles& files, std::uint64_t seed) {
  SeedResult result;
  result.seed = seed;
  const std::string where = files.done.string();
  const ConfigFile finished = read_config(where);
  result.evaluations = read_evaluations(files.evaluations_csv);
  require(!result.evaluations.empty(), files.evaluations_csv.string(), "a finished seed has no evaluations");
  result.final_evaluation = result.evaluations.back();
  double final_return = 0;
  bool has_seed = false, has_final = false, has_steps = false, has_episodes = false, has_seconds = false;
  bool has_diverged_at = false, has_divergence = false;
  for (const ConfigEntry& e : finished.entries) {
    const std::string at = where + ":" + std::to_string(e.line);
    const auto bad = [&](const char* expected) {
      fail(at, "bad value '", e.value, "' for key '", e.key, "' (expected ", expected, ")");
    };
    Index count = 0;
    if (e.key == "seed") {
      if (!parse_config_value(e.value, count) || count < 0) bad("the seed's number");
      require(static_cast<std::uint64_t>(count) == seed, at, "the result of seed ", count, " in the directory of seed ",
              seed);
      has_seed = true;
    } else if (e.key == "final_return") {
      if (!parse_config_value(e.value, final_return)) bad("a finite number");
      has_final = true;
    } else if (e.key == "environment_steps" || e.key == "episodes" || e.key == "diverged_at_steps") {
      if (!parse_config_value(e.value, count) || count < 0) bad("an integer >= 0");
      if (e.key == "environment_steps") {
        result.environment_steps = count;
        has_steps = true;
      } else if (e.key == "episodes") {
        result.episodes = count;
        has_episodes = true;
      } else {
        has_diverged_at = true;
      }
    } else if (e.key == "seconds") {
      if (!parse_config_value(e.value, result.seconds) || result.seconds < 0) bad("a finite number >= 0");
      has_seconds = true;
    } else if (e.key == "status") {
      if (e.value != to_string(Status::non_finite)) bad("non_finite, the one status a result records");
      result.status = Status::non_finite;
    } else if (e.key == "divergence") {
      result.divergence = one_line_message(e.value);  // as written: a '\r' inside reads back as a blank
      has_divergence = true;
    } else {
      fail(at, "unknown key '", e.key, "' in a seed's result (known keys: seed, final_return, environment_steps, ",
           "episodes, seconds, status, diverged_at_steps, divergence)");
    }
  }
  for (const auto& [present, key] : {std::pair{has_seed, "seed"}, std::pair{has_final, "final_return"},
                                     std::pair{has_steps, "environment_steps"}, std::pair{has_episodes, "episodes"},
                                     std::pair{has_seconds, "seconds"}})
    require(present, where, "a seed's result needs the key '", key, "'");
  require((result.status == Status::non_finite) == has_diverged_at &&
              (result.status == Status::non_finite) == has_divergence,
          where, "status = non_finite, diverged_at_steps and divergence go together");
  // written with 17 significant digits (10 before 2026-12-25: within 1e-9 of the log's value)
  const double logged = result.final_evaluation.mean_return;
  require(std::abs(final_return - logged) <= 1e-9 * std::max(1.0, std::abs(logged)), where, "final_return ",
          final_return, " is not the last evaluation's return in ", files.evaluations_csv.string(), " (", logged, ")");
  result.resumed = true;
  return result;
}

// Writes result.cfg (atomically: a killed run leaves the old file or none), what
// read_finished_seed reads back.
inline void write_finished_seed(const SeedFiles& files, const SeedResult& result) {
  std::ostringstream text;
  text << std::setprecision(17) << "seed = " << result.seed << "\nfinal_return = " << result.final_evaluation.mean_return
       << "\nenvironment_steps = " << result.environment_steps << "\nepisodes = " << result.episodes
       << "\nseconds = " << result.seconds << "\n";
  if (result.status == Status::non_finite) {
    const std::string message = one_line_message(result.divergence);
    text << "status = " << to_string(result.status) << "\ndiverged_at_steps = " << result.environment_steps
         << "\ndivergence = " << message << "\n";
  }
  write_text_file_atomically(files.done, text.str(), "cannot write the seed's result");
}

// Continues a seed from its checkpoint: loads the trainer, the time and episodes of the earlier
// sessions, drops the CSV rows written after the checkpoint (so the run goes on exactly as an
// uninterrupted one) and reads back the evaluations made; returns the next evaluation's index.
template <class T>
Index resume_from_checkpoint(const SeedFiles& files, const RunParameters& p, const std::string& kind, T& trainer,
                             double& previous_seconds, SeedResult& result) {
  CheckpointReader in(files.checkpoint.string(), kind);
  load_state(in, trainer);
  std::int64_t episodes = 0;
  in.read("runner.seconds", previous_seconds);
  in.read("runner.episodes", episodes);
  result.episodes = episodes;
  in.finish();
  result.resumed = true;
  const std::int64_t at = environment_steps(trainer);
  truncate_csv(files.episodes_csv, at);
  truncate_csv(files.evaluations_csv, at);
  truncate_csv(files.iterations_csv, at);
  if (!std::filesystem::exists(files.iterations_csv))  // a run started before this log existed
    write_text_file(files.iterations_csv, iterations_header, "cannot write the CSV log");
  result.evaluations = read_evaluations(files.evaluations_csv);
  Index next_evaluation = 1;
  while (next_evaluation <= p.evaluations && evaluation_target(p, next_evaluation) <= at) ++next_evaluation;
  require(static_cast<Index>(result.evaluations.size()) == next_evaluation - 1, files.evaluations_csv.string(),
          "does not match the checkpoint (expected ", next_evaluation - 1, " evaluations)");
  return next_evaluation;
}

// One seed (run_seed's work). report(progress) is called after every evaluation and returns true
// to stop; `stop` (may be null) is polled after every iteration: another seed asked to stop.
template <class MakeTrainer, class Env, class Report>
SeedResult run_one_seed(MakeTrainer& make_trainer, const Env& env, const RunParameters& p, std::uint64_t seed,
                        const std::string& kind, const std::filesystem::path& directory, Report&& report,
                        const StopToken* stop) {
  using T = std::decay_t<decltype(make_trainer(seed))>;
  static_assert(Trainer<T>, "kspin: run_seed needs a trainer type that satisfies kspin::rl::Trainer (training.hpp)");
  p.validate();
  namespace fs = std::filesystem;
  const Stopwatch session;  // this session's time; earlier sessions' comes from the checkpoint
  SeedResult result;
  result.seed = seed;
  const bool writing = !directory.empty();
  const SeedFiles files(directory);
  if (writing && fs::exists(files.done)) return read_finished_seed(files, seed);
  T trainer = make_trainer(seed);
  double previous_seconds = 0;
  Index next_evaluation = 1;
  if (writing) {
    create_output_directory(directory);
    if (fs::exists(files.checkpoint)) {
      next_evaluation = resume_from_checkpoint(files, p, kind, trainer, previous_seconds, result);
    } else {
      write_text_file(files.episodes_csv, episodes_header, "cannot write the CSV log");
      write_text_file(files.evaluations_csv, evaluations_header, "cannot write the CSV log");
      write_text_file(files.iterations_csv, iterations_header, "cannot write the CSV log");
    }
  }
  std::ofstream episodes_out, evaluations_out, iterations_out;
  if (writing) {
    episodes_out.open(files.episodes_csv, std::ios::app);
    evaluations_out.open(files.evaluations_csv, std::ios::app);
    iterations_out.open(files.iterations_csv, std::ios::app);
    episodes_out << std::setprecision(10);
    iterations_out << std::setprecision(10);
    if (!episodes_out || !evaluations_out || !iterations_out) fail_io(directory.string(), "cannot write the CSV logs");
  }
  const auto elapsed = [&] { return previous_seconds + session.elapsed_s(); };
  Stopwatch since_checkpoint;
  const auto save = [&] {
    episodes_out.flush();
    evaluations_out.flush();
    iterations_out.flush();
    if (!episodes_out || !evaluations_out || !iterations_out) fail_io(directory.string(), "cannot write the CSV logs");
    CheckpointWriter out(files.checkpoint.string(), kind);
    save_state(out, static_cast<const T&>(trainer));
    out.write("runner.seconds", elapsed());
    out.write("runner.episodes", static_cast<std::int64_t>(result.episodes));
    out.commit();
    since_checkpoint.restart();
  };
  const auto act = [&](InMatrix<double> observations, OutMatrix<double> actions) {
    act_deterministic(trainer, observations, actions);
  };
  bool stopped = false, diverged = false;
  const auto training_left = [&] { return !diverged && environment_steps(trainer) < p.steps; };
  while (!stopped && (training_left() || next_evaluation <= p.evaluations)) {
    if (training_left()) {
      try {
        train_iteration(trainer);
      } catch (const TrainingDiverged& error) {
        diverged = true;
        result.status = Status::non_finite;
        result.divergence = error.what();
      }
      if (writing && !diverged) {
        const UpdateStatistics& u = trainer.last_update;
        iterations_out << environment_steps(trainer) << ',' << u.actor_loss << ',' << u.critic_loss << ',' << u.entropy
                       << ',' << u.h_energy << ',' << u.learning_rate << '\n';
      }
    }
    for (const EpisodeRecord& e : trainer.episode_log) {
      if (writing)
        episodes_out << e.environment_steps << ',' << e.episode_return << ',' << e.length << ',' << (e.terminated ? 1 : 0)
                     << '\n';
      ++result.episodes;
    }
    trainer.episode_log.clear();
    // after a divergence every remaining evaluation is due now, each at its scheduled step count
    const std::int64_t at = diverged ? p.steps : environment_steps(trainer);
    while (!stopped && next_evaluation <= p.evaluations && evaluation_target(p, next_evaluation) <= at) {
      EvaluationRecord record = evaluate_policy(env, p.evaluation_episodes,
                                                mix_seed(seed, 0x5EED0000ULL + static_cast<std::uint64_t>(next_evaluation)), act);
      record.environment_steps = diverged ? evaluation_target(p, next_evaluation) : at;
      result.evaluations.push_back(record);
      if (writing) evaluations_out << format_evaluation_row(record);
      stopped = report(RunProgress{seed, at, next_evaluation, record, elapsed()});
      ++next_evaluation;
    }
    stopped = stopped || (stop != nullptr && stop->stop_requested());
    // a stopped seed that is not done checkpoints now, so that a later run resumes it; a diverged
    // trainer is saved once, at the end (below)
    const bool unfinished = training_left() || next_evaluation <= p.evaluations;
    if (writing && !diverged &&
        ((stopped && unfinished) || since_checkpoint.elapsed_s() >= p.checkpoint_interval_s))
      save();
    if (stopped && unfinished) result.status = interrupt_requested() ? Status::interrupted : Status::stopped_by_callback;
  }
  result.environment_steps = environment_steps(trainer);
  if (!result.evaluations.empty()) result.final_evaluation = result.evaluations.back();
  result.seconds = elapsed();
  if (writing && (result.status == Status::completed || result.status == Status::non_finite)) {
    save();  // a diverged seed's: the last finite policy, the one its evaluations measured
    write_finished_seed(files, result);
  }
  return result;
}

// The callbacks' on_step, in order, none skipped: whether one asked to stop.
template <class... Callbacks> bool report_step(const RunProgress& progress, Callbacks&... callbacks) {
  bool stop = false;
  ((stop = hooks::step(callbacks, progress) || stop), ...);
  return stop;
}
}  // namespace detail

// Trains one seed to p.steps. make_trainer(seed) builds a fresh trainer; kind names the
// algorithm and environment in checkpoints. `directory` empty: nothing is written. Callbacks:
// on_begin(p), on_step(progress) (true stops: the seed checkpoints and ends with status
// stopped_by_callback), on_end(result); see the top of this file.
template <class MakeTrainer, class Env, class... Callbacks>
SeedResult run_seed(MakeTrainer&& make_trainer, const Env& env, const RunParameters& p, std::uint64_t seed,
                    const std::string& kind, const std::filesystem::path& directory, Callbacks&&... callbacks) {
  p.validate();
  (hooks::begin(callbacks, p), ...);
  const SeedResult result = detail::run_one_seed(
      make_trainer, env, p, seed, kind, directory,
      [&](const RunProgress& progress) { return detail::report_step(progress, callbacks...); }, nullptr);
  (hooks::end(callbacks, result), ...);
  return result;
}

// Creates the output directory `out` and records `config_text` in out/config.cfg, or, when the
// directory has one, requires it to be the same (a directory of another configuration is
// refused). run_seeds does this first; a caller that splits a run (kspin-rl's MPI ranks) does
// it once before the parts start.
inline void prepare_output_directory(const std::filesystem::path& out, const std::string& config_text) {
  namespace fs = std::filesystem;
  detail::create_output_directory(out);
  const fs::path config = out / "config.cfg";
  if (fs::exists(config)) {
    const std::string previous = detail::read_text_file(config, "cannot read the recorded configuration");
    detail::require(previous == config_text, config.string(),
                    "this output directory was started with another configuration; use a new --out or remove it");
  } else {
    detail::write_text_file(config, config_text, "cannot write the configuration");
  }
}

// Trains seeds first_seed .. first_seed + seeds - 1 on p.threads threads (kspin/core/worker_pool.hpp);
// results are in seed order. When a seed throws, no further seed starts, the running ones stop
// after their current iteration (saving a checkpoint, as after a callback's stop), and the error
// of the lowest seed is rethrown (on_end is not called). `config_text` (the configuration as
// key = value lines) goes to <out>/config.cfg; an existing directory with a different one is
// refused. Callbacks: on_begin(p), on_step(progress) under a lock (true stops the run),
// on_end(results); see the top of this file.
template <class MakeTrainer, class Env, class... Callbacks>
std::vector<SeedResult> run_seeds(MakeTrainer&& make_trainer, const Env& env, const RunParameters& p,
                                  const std::string& kind, const std::string& config_text,
                                  const std::filesystem::path& out, Callbacks&&... callbacks) {
  p.validate();
  namespace fs = std::filesystem;
  if (!out.empty()) prepare_output_directory(out, config_text);
  (hooks::begin(callbacks, p), ...);
  std::vector<SeedResult> results(static_cast<std::size_t>(p.seeds));
  for (std::size_t i = 0; i < results.size(); ++i) {  // what a seed that never starts reports
    results[i].seed = static_cast<std::uint64_t>(p.first_seed) + i;
    results[i].status = Status::stopped_by_callback;
  }
  std::mutex lock;
  const Stopwatch clock;
  const PoolOptions pool{static_cast<int>(std::min<Index>(p.threads, p.seeds)), static_cast<std::int64_t>(p.seeds)};
  const PoolReport pool_report = run_pool(pool, clock, [&](std::int64_t i, const StopToken& token) {
    const std::uint64_t seed = static_cast<std::uint64_t>(p.first_seed + i);
    const auto report = [&](const RunProgress& progress) {
      std::lock_guard guard(lock);
      if (detail::report_step(progress, callbacks...)) token.request_stop();
      return token.stop_requested();
    };
    const fs::path directory = out.empty() ? fs::path() : out / ("seed-" + std::to_string(seed));
    results[static_cast<std::size_t>(i)] = detail::run_one_seed(make_trainer, env, p, seed, kind, directory, report, &token);
  });
  if (pool_report.interrupted)  // the seeds an interrupt kept from starting
    for (SeedResult& r : results)
      if (r.status == Status::stopped_by_callback && r.evaluations.empty() && r.environment_steps == 0)
        r.status = Status::interrupted;
  (hooks::end(callbacks, static_cast<const std::vector<SeedResult>&>(results)), ...);
  return results;
}

// The evaluation curve across seeds: for each evaluation index, the mean step count and the
// mean, std (population), min and max of the seeds' returns (what the plot script draws).
inline void write_curve_csv(const std::vector<SeedResult>& results, const std::filesystem::path& path) {
  detail::require(!results.empty(), "write_curve_csv", "no results");
  std::ostringstream out;  // written whole and replaced atomically (write_text_file)
  out << "environment_steps,mean_return,std_return,min_return,max_return,seeds\n" << std::setprecision(10);
  const std::size_t count = results.front().evaluations.size();
  for (std::size_t k = 0; k < count; ++k) {
    double steps = 0, sum = 0, squares = 0, low = 1e300, high = -1e300;
    for (const SeedResult& r : results) {
      detail::require(r.evaluations.size() == count, "write_curve_csv", "the seeds have different evaluation counts");
      const double v = r.evaluations[k].mean_return;
      steps += static_cast<double>(r.evaluations[k].environment_steps);
      sum += v;
      squares += v * v;
      low = std::min(low, v);
      high = std::max(high, v);
    }
    const double n = static_cast<double>(results.size()), mean = sum / n;
    out << static_cast<std::int64_t>(std::llround(steps / n)) << ',' << mean << ','
        << std::sqrt(std::max(0.0, squares / n - mean * mean)) << ',' << low << ',' << high << ',' << results.size() << '\n';
  }
  detail::write_text_file(path, out.str(), "cannot write the curve");
}

}  // namespace kspin::rl
