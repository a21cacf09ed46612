// kspin/rl/algo/runner.hpp - runs one training configuration over S seeds (in threads), with
// periodic deterministic evaluations, per-episode CSV logs, checkpoints, and resumption.
//
// With an output directory, seed s writes into <out>/seed-<s>/:
//   episodes.csv     environment_steps,episode_return,length,terminated   (training episodes)
//   evaluations.csv  environment_steps,mean_return,std_return,goal_fraction,episodes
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
#pragma once

#include "kspin/rl/algo/checkpoint.hpp"
#include "kspin/rl/algo/config.hpp"
#include "kspin/rl/algo/training.hpp"
#include "kspin/rl/common.hpp"
#include "kspin/rl/random.hpp"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <mutex>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace kspin::rl {

struct RunParameters {
  Index steps = 100000;               // environment steps per seed (the last iteration may overshoot), >= 1
  Index seeds = 1;                    // S seeds: first_seed, first_seed + 1, ..., >= 1
  Index first_seed = 1;               // >= 0
  Index threads = 1;                  // seeds trained at once, >= 1
  Index evaluation_episodes = 10;     // deterministic episodes per evaluation, >= 1
  Index evaluations = 10;             // evenly spaced over the run; the last gives the final return, >= 1
  double checkpoint_interval_s = 30;  // between checkpoints (with an output directory); 0: every iteration

  void validate() const {
    constexpr const char* where = "RunParameters";
    detail::require(steps >= 1, where, "steps must be >= 1, got ", steps);
    detail::require(seeds >= 1, where, "seeds must be >= 1, got ", seeds);
    detail::require(first_seed >= 0, where, "first_seed must be >= 0, got ", first_seed);
    detail::require(threads >= 1, where, "threads must be >= 1, got ", threads);
    detail::require(evaluation_episodes >= 1, where, "evaluation_episodes must be >= 1, got ", evaluation_episodes);
    detail::require(evaluations >= 1, where, "evaluations must be >= 1, got ", evaluations);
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
};

// What the runner reports while it works (called under a lock, from the seed's thread).
struct RunProgress {
  std::uint64_t seed = 0;
  std::int64_t environment_steps = 0;
  Index evaluation = 0;  // 1-based index of the evaluation just made
  EvaluationRecord record;
  double seconds = 0;
};

namespace detail {
inline std::int64_t evaluation_target(const RunParameters& p, Index k) {
  return (static_cast<std::int64_t>(k) * p.steps + p.evaluations - 1) / p.evaluations;
}

// Keeps the header and the rows whose first column is <= max_steps.
inline void truncate_csv(const std::filesystem::path& path, std::int64_t max_steps) {
  if (!std::filesystem::exists(path)) return;
  std::ifstream in(path);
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
  in.close();
  std::ofstream(path, std::ios::trunc) << kept;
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
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line))
    if (!line.empty()) records.push_back(parse_evaluation_row(line, path.string()));
  return records;
}
}  // namespace detail

// Trains one seed to p.steps. make_trainer(seed) builds a fresh trainer; kind names the
// algorithm and environment in checkpoints. `directory` empty: nothing is written.
template <class MakeTrainer, class Env, class Progress>
SeedResult run_seed(MakeTrainer&& make_trainer, const Env& env, const RunParameters& p, std::uint64_t seed,
                    const std::string& kind, const std::filesystem::path& directory, Progress&& progress) {
  using T = std::decay_t<decltype(make_trainer(seed))>;
  static_assert(Trainer<T>, "kspin: run_seed needs a trainer type that satisfies kspin::rl::Trainer (training.hpp)");
  p.validate();
  namespace fs = std::filesystem;
  const auto started = std::chrono::steady_clock::now();
  SeedResult result;
  result.seed = seed;
  const bool writing = !directory.empty();
  const fs::path checkpoint = directory / "checkpoint.bin", done = directory / "result.cfg";
  const fs::path episodes_csv = directory / "episodes.csv", evaluations_csv = directory / "evaluations.csv";
  if (writing && fs::exists(done)) {
    const ConfigFile finished = read_config(done.string());
    result.evaluations = detail::read_evaluations(evaluations_csv);
    detail::require(!result.evaluations.empty(), evaluations_csv.string(), "a finished seed has no evaluations");
    result.final_evaluation = result.evaluations.back();
    for (const ConfigEntry& e : finished.entries) {
      if (e.key == "seconds") parse_config_value(e.value, result.seconds);
      if (e.key == "episodes") parse_config_value(e.value, result.episodes);
      if (e.key == "environment_steps") parse_config_value(e.value, result.environment_steps);
    }
    result.resumed = true;
    return result;
  }
  T trainer = make_trainer(seed);
  double previous_seconds = 0;
  Index next_evaluation = 1;
  if (writing) {
    fs::create_directories(directory);
    if (fs::exists(checkpoint)) {
      CheckpointReader in(checkpoint.string(), kind);
      load_state(in, trainer);
      std::int64_t episodes = 0;
      in.read("runner.seconds", previous_seconds);
      in.read("runner.episodes", episodes);
      result.episodes = episodes;
      in.finish();
      result.resumed = true;
      const std::int64_t at = environment_steps(trainer);
      detail::truncate_csv(episodes_csv, at);
      detail::truncate_csv(evaluations_csv, at);
      result.evaluations = detail::read_evaluations(evaluations_csv);
      while (next_evaluation <= p.evaluations && detail::evaluation_target(p, next_evaluation) <= at) ++next_evaluation;
      detail::require(static_cast<Index>(result.evaluations.size()) == next_evaluation - 1, evaluations_csv.string(),
                      "does not match the checkpoint (expected ", next_evaluation - 1, " evaluations)");
    } else {
      std::ofstream(episodes_csv, std::ios::trunc) << "environment_steps,episode_return,length,terminated\n";
      std::ofstream(evaluations_csv, std::ios::trunc) << "environment_steps,mean_return,std_return,goal_fraction,episodes\n";
    }
  }
  std::ofstream episodes_out, evaluations_out;
  if (writing) {
    episodes_out.open(episodes_csv, std::ios::app);
    evaluations_out.open(evaluations_csv, std::ios::app);
    episodes_out << std::setprecision(10);
    detail::require(episodes_out && evaluations_out, directory.string(), "cannot write the CSV logs");
  }
  const auto elapsed = [&] {
    return previous_seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  };
  auto last_checkpoint = std::chrono::steady_clock::now();
  const auto save = [&] {
    episodes_out.flush();
    evaluations_out.flush();
    CheckpointWriter out(checkpoint.string(), kind);
    save_state(out, static_cast<const T&>(trainer));
    out.write("runner.seconds", elapsed());
    out.write("runner.episodes", static_cast<std::int64_t>(result.episodes));
    out.commit();
    last_checkpoint = std::chrono::steady_clock::now();
  };
  const auto act = [&](InMatrix<double> observations, OutMatrix<double> actions) {
    act_deterministic(trainer, observations, actions);
  };
  while (environment_steps(trainer) < p.steps || next_evaluation <= p.evaluations) {
    if (environment_steps(trainer) < p.steps) train_iteration(trainer);
    for (const EpisodeRecord& e : trainer.episode_log) {
      if (writing)
        episodes_out << e.environment_steps << ',' << e.episode_return << ',' << e.length << ',' << (e.terminated ? 1 : 0)
                     << '\n';
      ++result.episodes;
    }
    trainer.episode_log.clear();
    const std::int64_t at = environment_steps(trainer);
    while (next_evaluation <= p.evaluations && detail::evaluation_target(p, next_evaluation) <= at) {
      EvaluationRecord record = evaluate_policy(env, p.evaluation_episodes,
                                                mix_seed(seed, 0x5EED0000ULL + static_cast<std::uint64_t>(next_evaluation)), act);
      record.environment_steps = at;
      result.evaluations.push_back(record);
      if (writing) evaluations_out << detail::format_evaluation_row(record);
      progress(RunProgress{seed, at, next_evaluation, record, elapsed()});
      ++next_evaluation;
    }
    if (writing && std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint).count() >=
                       p.checkpoint_interval_s)
      save();
  }
  result.environment_steps = environment_steps(trainer);
  result.final_evaluation = result.evaluations.back();
  result.seconds = elapsed();
  if (writing) {
    save();
    std::ofstream out(done.string() + ".tmp", std::ios::trunc);
    out << std::setprecision(10) << "seed = " << seed << "\nfinal_return = " << result.final_evaluation.mean_return
        << "\nenvironment_steps = " << result.environment_steps << "\nepisodes = " << result.episodes
        << "\nseconds = " << result.seconds << "\n";
    out.close();
    fs::rename(done.string() + ".tmp", done);
  }
  return result;
}

// Trains seeds first_seed .. first_seed + seeds - 1 on p.threads threads; results are in seed
// order. When a seed throws, no further seed starts, the running ones finish, and the first
// error (in seed order) is rethrown. `config_text` (the configuration as key = value lines) goes to <out>/config.cfg; an
// existing directory with a different one is refused.
template <class MakeTrainer, class Env, class Progress>
std::vector<SeedResult> run_seeds(MakeTrainer&& make_trainer, const Env& env, const RunParameters& p,
                                  const std::string& kind, const std::string& config_text,
                                  const std::filesystem::path& out, Progress&& progress) {
  p.validate();
  namespace fs = std::filesystem;
  if (!out.empty()) {
    fs::create_directories(out);
    const fs::path config = out / "config.cfg";
    if (fs::exists(config)) {
      std::ifstream in(config);
      const std::string previous((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      detail::require(previous == config_text, config.string(),
                      "this output directory was started with another configuration; use a new --out or remove it");
    } else {
      std::ofstream(config) << config_text;
    }
  }
  std::vector<SeedResult> results(static_cast<std::size_t>(p.seeds));
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(p.seeds));
  std::atomic<Index> next{0};
  std::atomic<bool> failed{false};  // after an error no new seed starts
  std::mutex lock;
  const auto locked_progress = [&](const RunProgress& r) {
    std::lock_guard guard(lock);
    progress(r);
  };
  const auto work = [&] {
    for (Index i = next++; i < p.seeds && !failed; i = next++) {
      const std::uint64_t seed = static_cast<std::uint64_t>(p.first_seed + i);
      try {
        const fs::path directory = out.empty() ? fs::path() : out / ("seed-" + std::to_string(seed));
        results[static_cast<std::size_t>(i)] = run_seed(make_trainer, env, p, seed, kind, directory, locked_progress);
      } catch (...) {
        errors[static_cast<std::size_t>(i)] = std::current_exception();
        failed = true;
      }
    }
  };
  const Index threads = std::min(p.threads, p.seeds);
  if (threads == 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    for (Index k = 0; k < threads; ++k) pool.emplace_back(work);
    for (std::thread& thread : pool) thread.join();
  }
  for (const std::exception_ptr& error : errors)
    if (error) std::rethrow_exception(error);
  return results;
}

// The evaluation curve across seeds: for each evaluation index, the mean step count and the
// mean, std (population), min and max of the seeds' returns (what the plot script draws).
inline void write_curve_csv(const std::vector<SeedResult>& results, const std::filesystem::path& path) {
  detail::require(!results.empty(), "write_curve_csv", "no results");
  std::ofstream out(path, std::ios::trunc);
  detail::require(static_cast<bool>(out), path.string(), "cannot write the curve");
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
}

}  // namespace kspin::rl
