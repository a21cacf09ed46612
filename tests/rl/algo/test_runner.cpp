// Tests for kspin/rl/algo/runner.hpp: multi-seed runs, their files, and resumption after a kill.
#include "rl/algo/support.hpp"
#include "support/helpers.hpp"

#include <kspin/rl/rl.hpp>

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <fstream>
#include <sstream>
#include <thread>

#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

using namespace kspin;
using namespace kspin::rl;

namespace {
using Env = reach_target::Parameters;

PpoParameters tiny_ppo() {
  PpoParameters p;
  p.hidden = {4};
  p.environments = 2;
  p.steps_per_environment = 20;
  p.minibatch_size = 20;
  p.epochs = 1;
  p.total_steps = 400;
  return p;
}

// tiny_ppo with the H-term on short segments, so that the runs below also checkpoint D2.
PpoParameters tiny_ppo_with_h() {
  PpoParameters p = tiny_ppo();
  p.h_term.enabled = true;
  p.h_term.buffer.segment_length = 4;
  p.h_term.segments_per_update = 2;
  return p;
}

RunParameters tiny_run() {
  RunParameters run;
  run.steps = 400;  // 10 iterations of 40 steps
  run.seeds = 3;
  run.evaluations = 4;
  run.evaluation_episodes = 3;
  run.checkpoint_interval_s = 0;  // after every iteration
  return run;
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Collects the runner's on_step reports (kspin::hooks style); stops the run at seed
// `stop_seed`'s evaluation `stop_at` (0: never).
struct Recorder {
  std::vector<std::uint64_t> seeds;
  std::uint64_t stop_seed = 0;
  Index stop_at = 0;
  int begun = 0, ended = 0;
  void on_begin(const RunParameters&) { ++begun; }
  bool on_step(const RunProgress& r) {
    seeds.push_back(r.seed);
    return r.seed == stop_seed && r.evaluation == stop_at;
  }
  void on_end(const std::vector<SeedResult>&) { ++ended; }
};

// A PPO trainer whose training diverges (throws TrainingDiverged, as a NaN gradient does) on the
// first iteration at or past `diverge_at` environment steps (0: never).
struct DivergingTrainer {
  PpoTrainer<Env, float> inner;
  std::int64_t diverge_at = 0;
  bool fails = false;  // throws std::runtime_error (a broken environment, a full disk) instead
  std::vector<EpisodeRecord> episode_log;
  UpdateStatistics last_update;
  // When set: every iteration counts itself here, and a failing trainer first waits (up to a
  // minute) until some other trainer has counted one, so that the other has surely started.
  std::atomic<int>* iterations = nullptr;
};
void train_iteration(DivergingTrainer& t) {
  if (t.iterations != nullptr && !(t.diverge_at > 0 && environment_steps(t.inner) >= t.diverge_at)) ++*t.iterations;
  if (t.diverge_at > 0 && environment_steps(t.inner) >= t.diverge_at) {
    for (int wait = 0; t.iterations != nullptr && *t.iterations < 2 && wait < 60000; ++wait)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (t.fails) throw std::runtime_error("kspin: DivergingTrainer: the environment failed");
    throw TrainingDiverged("kspin: DivergingTrainer: the gradient is not finite");
  }
  train_iteration(t.inner);
  t.episode_log.insert(t.episode_log.end(), t.inner.episode_log.begin(), t.inner.episode_log.end());
  t.inner.episode_log.clear();
  t.last_update = t.inner.last_update;
}
std::int64_t environment_steps(const DivergingTrainer& t) { return environment_steps(t.inner); }
void act_deterministic(DivergingTrainer& t, InMatrix<double> observations, OutMatrix<double> actions) {
  act_deterministic(t.inner, observations, actions);
}
void save_state(CheckpointWriter& out, const DivergingTrainer& t) { save_state(out, t.inner); }
void load_state(CheckpointReader& in, DivergingTrainer& t) { load_state(in, t.inner); }

// The files of one seed's run, compared byte for byte.
void check_same_logs(const std::filesystem::path& resumed, const std::filesystem::path& straight, std::size_t seeds) {
  for (std::size_t i = 0; i < seeds; ++i) {
    const std::string seed = "seed-" + std::to_string(i + 1);
    for (const char* file : {"episodes.csv", "evaluations.csv", "iterations.csv"}) {
      INFO(seed << "/" << file);
      CHECK(read_file(resumed / seed / file) == read_file(straight / seed / file));
    }
  }
}
}  // namespace

TEST_CASE("the runner trains every seed, evaluates on schedule and writes its files", "[rl][runner]") {
  testing::TemporaryDirectory dir("runner_files");
  const PpoParameters p = tiny_ppo();
  RunParameters run = tiny_run();
  run.threads = 2;
  const auto make = [&](std::uint64_t seed) { return make_ppo_trainer(Env{}, p, seed); };
  Recorder recorder;
  const std::vector<SeedResult> results = run_seeds(make, Env{}, run, "ppo ReachTarget", format_config(p), dir.path, recorder);
  REQUIRE(results.size() == 3);
  CHECK(recorder.seeds.size() == 12);  // 4 evaluations x 3 seeds
  CHECK(recorder.begun == 1);
  CHECK(recorder.ended == 1);
  for (std::size_t i = 0; i < 3; ++i) {
    const SeedResult& r = results[i];
    CHECK(r.seed == i + 1);
    CHECK(r.status == Status::completed);
    CHECK(r.environment_steps == 400);
    CHECK(r.episodes == 2 * 400 / 40);  // 20-step episodes on 2 copies
    REQUIRE(r.evaluations.size() == 4);
    CHECK(r.evaluations[0].environment_steps == 120);  // first iteration at or past ceil(400 / 4)
    CHECK(r.evaluations.back().environment_steps == 400);
    CHECK(r.final_evaluation.mean_return == r.evaluations.back().mean_return);
    CHECK(r.final_evaluation.episodes == 3);
    const std::filesystem::path seed_dir = dir.path / ("seed-" + std::to_string(r.seed));
    CHECK(std::filesystem::exists(seed_dir / "checkpoint.bin"));
    CHECK(std::filesystem::exists(seed_dir / "result.cfg"));
    const std::string episodes = read_file(seed_dir / "episodes.csv");
    CHECK(episodes.rfind("environment_steps,episode_return,length,terminated\n", 0) == 0);
    CHECK(std::count(episodes.begin(), episodes.end(), '\n') == 1 + 20);
    const std::string iterations = read_file(seed_dir / "iterations.csv");
    CHECK(iterations.rfind("environment_steps,actor_loss,critic_loss,entropy,h_energy,learning_rate\n40,", 0) == 0);
    CHECK(std::count(iterations.begin(), iterations.end(), '\n') == 1 + 10);  // 10 iterations of 40 steps
  }
  CHECK(results[0].final_evaluation.mean_return != results[1].final_evaluation.mean_return);
  write_curve_csv(results, dir.path / "curve.csv");
  const std::string curve = read_file(dir.path / "curve.csv");
  CHECK(std::count(curve.begin(), curve.end(), '\n') == 1 + 4);
  // threads do not change results: one thread, no files, no callbacks, same numbers
  run.threads = 1;
  const std::vector<SeedResult> serial = run_seeds(make, Env{}, run, "ppo ReachTarget", "", {});
  for (std::size_t i = 0; i < 3; ++i)
    CHECK(serial[i].final_evaluation.mean_return == results[i].final_evaluation.mean_return);
  // run_seed: one seed, the same hooks (its on_end gets the SeedResult)
  struct SeedHooks {
    int steps = 0;
    Status ended = Status::failed;
    void on_step(const RunProgress&) { ++steps; }  // void: never stops
    void on_end(const SeedResult& r) { ended = r.status; }
  } hooks;
  const SeedResult one = run_seed(make, Env{}, run, 2, "ppo ReachTarget", {}, hooks);
  CHECK(hooks.steps == 4);
  CHECK(hooks.ended == Status::completed);
  CHECK(one.final_evaluation.mean_return == results[1].final_evaluation.mean_return);
}

TEST_CASE("a hook's on_step stops the run, and running again resumes it exactly", "[rl][runner][checkpoint]") {
  testing::TemporaryDirectory straight_dir("runner_hook_straight"), stopped_dir("runner_hook_stopped");
  const PpoParameters p = tiny_ppo_with_h();
  const RunParameters run = tiny_run();
  const auto make = [&](std::uint64_t seed) { return make_ppo_trainer(Env{}, p, seed); };
  const std::string config = format_config(p);
  const std::vector<SeedResult> straight = run_seeds(make, Env{}, run, "ppo+h ReachTarget", config, straight_dir.path);
  // the first session stops at seed 2's third evaluation; seed 1 finished, seed 3 never started
  Recorder stop_at_seed_2;
  stop_at_seed_2.stop_seed = 2;
  stop_at_seed_2.stop_at = 3;
  const std::vector<SeedResult> first =
      run_seeds(make, Env{}, run, "ppo+h ReachTarget", config, stopped_dir.path, stop_at_seed_2);
  CHECK(stop_at_seed_2.seeds.size() == 4 + 3);
  CHECK(stop_at_seed_2.ended == 1);
  CHECK(first[0].status == Status::completed);
  CHECK(first[1].status == Status::stopped_by_callback);
  CHECK(first[1].evaluations.size() == 3);
  CHECK(first[1].environment_steps < run.steps);
  CHECK(first[2].status == Status::stopped_by_callback);
  CHECK(first[2].evaluations.empty());
  CHECK(std::filesystem::exists(stopped_dir.path / "seed-1" / "result.cfg"));
  CHECK_FALSE(std::filesystem::exists(stopped_dir.path / "seed-2" / "result.cfg"));
  CHECK_FALSE(std::filesystem::exists(stopped_dir.path / "seed-3"));
  const std::vector<SeedResult> resumed = run_seeds(make, Env{}, run, "ppo+h ReachTarget", config, stopped_dir.path);
  CHECK(resumed[0].resumed);
  CHECK(resumed[1].resumed);
  CHECK_FALSE(resumed[2].resumed);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(resumed[i].status == Status::completed);
    CHECK(resumed[i].final_evaluation.mean_return == straight[i].final_evaluation.mean_return);
    CHECK(resumed[i].episodes == straight[i].episodes);
  }
  check_same_logs(stopped_dir.path, straight_dir.path, 3);
  // a directory started with another configuration is refused
  PpoParameters other = p;
  other.learning_rate *= 2;
  REQUIRE_INVALID(run_seeds(make, Env{}, run, "ppo+h ReachTarget", format_config(other), stopped_dir.path),
                  "config.cfg", "another configuration");
}

TEST_CASE("an interrupt stops the run as a hook does, with status interrupted, and running again resumes it exactly",
          "[rl][runner][checkpoint]") {
  testing::TemporaryDirectory straight_dir("runner_interrupt_straight"), stopped_dir("runner_interrupt_stopped");
  const PpoParameters p = tiny_ppo_with_h();
  const RunParameters run = tiny_run();
  const auto make = [&](std::uint64_t seed) { return make_ppo_trainer(Env{}, p, seed); };
  const std::string config = format_config(p);
  const std::vector<SeedResult> straight = run_seeds(make, Env{}, run, "ppo+h ReachTarget", config, straight_dir.path);
  // Ctrl-C during seed 2's third evaluation (the flag set as the handler sets it; the hook itself
  // asks nothing)
  struct InterruptAt {
    bool on_step(const RunProgress& r) const {
      if (r.seed == 2 && r.evaluation == 3) kspin::request_interrupt();
      return false;
    }
  };
  kspin::clear_interrupt();
  const std::vector<SeedResult> first =
      run_seeds(make, Env{}, run, "ppo+h ReachTarget", config, stopped_dir.path, InterruptAt{});
  kspin::clear_interrupt();
  CHECK(first[0].status == Status::completed);
  CHECK(first[1].status == Status::interrupted);
  CHECK(first[1].evaluations.size() == 3);
  CHECK(first[2].status == Status::interrupted);  // never started
  CHECK(first[2].evaluations.empty());
  CHECK(std::filesystem::exists(stopped_dir.path / "seed-2" / "checkpoint.bin"));
  CHECK_FALSE(std::filesystem::exists(stopped_dir.path / "seed-2" / "result.cfg"));
  const std::vector<SeedResult> resumed = run_seeds(make, Env{}, run, "ppo+h ReachTarget", config, stopped_dir.path);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(resumed[i].status == Status::completed);
    CHECK(resumed[i].final_evaluation.mean_return == straight[i].final_evaluation.mean_return);
  }
  check_same_logs(stopped_dir.path, straight_dir.path, 3);
}

// The README's "kills one midway": a child process runs the runner into a scratch directory and
// is SIGKILLed by this process midway (at seed 2's third evaluation, where the child waits to be
// killed, so the kill lands at the same point on every machine; its CSV streams hold unflushed
// rows and its last checkpoint is one iteration old). This process then resumes the directory
// and checks that the logs are byte-identical to an uninterrupted run's.
TEST_CASE("a SIGKILLed run resumes and ends exactly as the uninterrupted one", "[rl][runner][checkpoint]") {
  testing::TemporaryDirectory straight_dir("runner_straight"), killed_dir("runner_killed");
  const PpoParameters p = tiny_ppo_with_h();
  const RunParameters run = tiny_run();
  const auto make = [&](std::uint64_t seed) { return make_ppo_trainer(Env{}, p, seed); };
  const std::string config = format_config(p);
  const std::vector<SeedResult> straight = run_seeds(make, Env{}, run, "ppo+h ReachTarget", config, straight_dir.path);
  const std::filesystem::path marker = killed_dir.path / "child-waits";
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {  // the child: no Catch macros, and _exit so that nothing of the parent's unwinds here
    struct WaitForTheKill {
      std::filesystem::path marker;
      void on_step(const RunProgress& r) const {
        if (r.seed != 2 || r.evaluation != 3) return;
        std::ofstream(marker) << "killed here\n";
        while (true) std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    };
    try {
      run_seeds(make, Env{}, run, "ppo+h ReachTarget", config, killed_dir.path, WaitForTheKill{marker});
    } catch (...) {
      _exit(3);
    }
    _exit(4);  // not killed: the run ended by itself
  }
  // the parent: wait for the child to reach the point, then kill it
  int status = 0;
  bool exited = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (!std::filesystem::exists(marker) && std::chrono::steady_clock::now() < deadline) {
    if (waitpid(child, &status, WNOHANG) == child) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!exited) {
    kill(child, SIGKILL);
    REQUIRE(waitpid(child, &status, 0) == child);
  }
  INFO("child exit status " << (WIFEXITED(status) ? WEXITSTATUS(status) : -1));
  REQUIRE(WIFSIGNALED(status));
  REQUIRE(WTERMSIG(status) == SIGKILL);
  CHECK(std::filesystem::exists(killed_dir.path / "seed-1" / "result.cfg"));
  CHECK_FALSE(std::filesystem::exists(killed_dir.path / "seed-2" / "result.cfg"));
  CHECK(std::filesystem::exists(killed_dir.path / "seed-2" / "checkpoint.bin"));
  const std::vector<SeedResult> resumed = run_seeds(make, Env{}, run, "ppo+h ReachTarget", config, killed_dir.path);
  CHECK(resumed[0].resumed);
  CHECK(resumed[1].resumed);
  CHECK_FALSE(resumed[2].resumed);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(resumed[i].final_evaluation.mean_return == straight[i].final_evaluation.mean_return);
    CHECK(resumed[i].episodes == straight[i].episodes);
  }
  check_same_logs(killed_dir.path, straight_dir.path, 3);
}

TEST_CASE("the runner's files: I/O failures are runtime errors, bad content invalid arguments", "[rl][runner]") {
  testing::TemporaryDirectory dir("runner_errors");
  const PpoParameters p = tiny_ppo();
  RunParameters run = tiny_run();
  run.seeds = 1;
  const auto make = [&](std::uint64_t seed) { return make_ppo_trainer(Env{}, p, seed); };
  // an output directory under a regular file cannot be created
  std::ofstream(dir.path / "a-file") << "x\n";
  REQUIRE_RUNTIME_ERROR(run_seeds(make, Env{}, run, "ppo ReachTarget", "", dir.path / "a-file" / "out"), "a-file",
                        "cannot create the output directory");
  REQUIRE_RUNTIME_ERROR(write_curve_csv({SeedResult{}}, dir.path / "a-file" / "curve.csv"), "cannot write the curve");
  // a malformed evaluation log is bad input
  run_seeds(make, Env{}, run, "ppo ReachTarget", "", dir.path / "run");
  std::filesystem::remove(dir.path / "run" / "seed-1" / "result.cfg");
  std::ofstream(dir.path / "run" / "seed-1" / "evaluations.csv", std::ios::app) << "400,x,1,0,3\n";
  REQUIRE_INVALID(run_seeds(make, Env{}, run, "ppo ReachTarget", "", dir.path / "run"), "evaluations.csv", "malformed row");
  // a checkpoint of another kind is bad input
  REQUIRE_INVALID(run_seeds(make, Env{}, run, "ddpg ReachTarget", "", dir.path / "run"), "checkpoint.bin",
                  "not a checkpoint of this kind");
  // a damaged result.cfg is bad input, not taken for the seed's result
  const std::vector<SeedResult> done = run_seeds(make, Env{}, run, "ppo ReachTarget", "", dir.path / "done");
  const std::filesystem::path result_cfg = dir.path / "done" / "seed-1" / "result.cfg";
  const std::string good = read_file(result_cfg);
  const auto rerun_with = [&](const std::string& text) {
    std::ofstream(result_cfg, std::ios::trunc) << text;
    return run_seeds(make, Env{}, run, "ppo ReachTarget", "", dir.path / "done");
  };
  CHECK(rerun_with(good)[0].final_evaluation.mean_return == done[0].final_evaluation.mean_return);
  REQUIRE_INVALID(rerun_with(good + "bogus = 1\n"), "result.cfg", "unknown key 'bogus'");
  const std::size_t seconds = good.find("seconds = ");
  REQUIRE(seconds != std::string::npos);
  REQUIRE_INVALID(rerun_with(good.substr(0, seconds)), "result.cfg", "needs the key 'seconds'");
  REQUIRE_INVALID(rerun_with(good.substr(0, seconds) + "seconds = nan\n"), "result.cfg:5", "bad value 'nan' for key 'seconds'");
  std::string other_return = good;
  const std::size_t final_line = other_return.find("final_return = ");
  other_return.replace(final_line, other_return.find('\n', final_line) - final_line, "final_return = 12345");
  REQUIRE_INVALID(rerun_with(other_return), "result.cfg", "is not the last evaluation's return");
  std::string other_seed = good;
  other_seed.replace(0, other_seed.find('\n'), "seed = 9");
  REQUIRE_INVALID(rerun_with(other_seed), "the result of seed 9 in the directory of seed 1");
}

TEST_CASE("a seed whose training diverges stays in the results, evaluated as it was", "[rl][runner]") {
  testing::TemporaryDirectory dir("runner_diverged");
  const PpoParameters p = tiny_ppo();
  const RunParameters run = tiny_run();  // 400 steps in iterations of 40, evaluations at 100, 200, 300, 400
  const auto make = [&](std::uint64_t seed) {
    return DivergingTrainer{make_ppo_trainer<float>(Env{}, p, seed), seed == 2 ? 200 : 0, false, {}, {}, nullptr};
  };
  const std::vector<SeedResult> results = run_seeds(make, Env{}, run, "ppo ReachTarget", format_config(p), dir.path);
  REQUIRE(results.size() == 3);
  const SeedResult& diverged = results[1];
  CHECK(diverged.status == Status::non_finite);
  CHECK(diverged.environment_steps == 200);  // the 6th iteration threw
  CHECK(diverged.divergence.find("the gradient is not finite") != std::string::npos);
  REQUIRE(diverged.evaluations.size() == 4);  // every evaluation made
  CHECK(diverged.evaluations[0].environment_steps == 120);
  CHECK(diverged.evaluations[1].environment_steps == 200);
  CHECK(diverged.evaluations[2].environment_steps == 300);  // the frozen policy, at its scheduled step count
  CHECK(diverged.evaluations[3].environment_steps == 400);
  CHECK(diverged.final_evaluation.mean_return == diverged.evaluations[3].mean_return);
  // the frozen evaluations are of the policy trained for 200 steps, with evaluations 3 and 4's seeds
  PpoTrainer<Env, float> reference = make_ppo_trainer<float>(Env{}, p, 2);
  while (environment_steps(reference) < 200) train_iteration(reference);
  const auto act = [&](InMatrix<double> observations, OutMatrix<double> actions) {
    act_deterministic(reference, observations, actions);
  };
  for (Index k = 3; k <= 4; ++k) {
    const EvaluationRecord expected =
        evaluate_policy(Env{}, run.evaluation_episodes, mix_seed(2, 0x5EED0000ULL + static_cast<std::uint64_t>(k)), act);
    CHECK(diverged.evaluations[static_cast<std::size_t>(k - 1)].mean_return == expected.mean_return);
  }
  // its checkpoint holds that policy: loaded into a fresh trainer, it evaluates to the final return
  {
    PpoTrainer<Env, float> loaded = make_ppo_trainer<float>(Env{}, p, 2);
    CheckpointReader in((dir.path / "seed-2" / "checkpoint.bin").string(), "ppo ReachTarget");
    load_state(in, loaded);
    const auto act_loaded = [&](InMatrix<double> observations, OutMatrix<double> actions) {
      act_deterministic(loaded, observations, actions);
    };
    const EvaluationRecord final_again =
        evaluate_policy(Env{}, run.evaluation_episodes, mix_seed(2, 0x5EED0000ULL + 4), act_loaded);
    CHECK(final_again.mean_return == diverged.final_evaluation.mean_return);
  }
  // the other seeds are as in a run without the divergence
  const std::vector<SeedResult> plain =
      run_seeds([&](std::uint64_t seed) { return make_ppo_trainer<float>(Env{}, p, seed); }, Env{}, run, "ppo ReachTarget", "", {});
  for (std::size_t i : {std::size_t{0}, std::size_t{2}}) {
    CHECK(results[i].status == Status::completed);
    CHECK(results[i].final_evaluation.mean_return == plain[i].final_evaluation.mean_return);
  }
  CHECK(diverged.evaluations[1].mean_return == plain[1].evaluations[1].mean_return);
  // result.cfg says so, and running again reads it back
  const std::string done = read_file(dir.path / "seed-2" / "result.cfg");
  CHECK(done.find("status = non_finite\n") != std::string::npos);
  CHECK(done.find("diverged_at_steps = 200\n") != std::string::npos);
  const std::vector<SeedResult> again = run_seeds(make, Env{}, run, "ppo ReachTarget", format_config(p), dir.path);
  CHECK(again[1].resumed);
  CHECK(again[1].status == Status::non_finite);
  CHECK(again[1].environment_steps == 200);
  CHECK(again[1].divergence == diverged.divergence);
  CHECK(again[1].final_evaluation.mean_return == diverged.final_evaluation.mean_return);
  write_curve_csv(results, dir.path / "curve.csv");  // every seed has its 4 evaluations
  const std::string curve = read_file(dir.path / "curve.csv");
  CHECK(std::count(curve.begin(), curve.end(), '\n') == 1 + 4);
}

TEST_CASE("an error in one seed stops the other running seeds, which keep a checkpoint", "[rl][runner]") {
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "kspin-runner-error-stops";
  std::filesystem::remove_all(out);
  RunParameters run = tiny_run();
  run.seeds = 2;
  run.threads = 2;
  run.steps = 4000000;  // seed 1 alone would train for minutes
  PpoParameters p = tiny_ppo();
  p.total_steps = run.steps;
  std::atomic<int> iterations{0};
  const auto make = [&](std::uint64_t seed) {
    // seed 2 fails after its first iteration, once seed 1 has trained one too
    return DivergingTrainer{make_ppo_trainer<float>(Env{}, p, seed), seed == 2 ? 40 : 0, true, {}, {}, &iterations};
  };
  CHECK_THROWS_WITH(run_seeds(make, Env{}, run, "test", "config", out), "kspin: DivergingTrainer: the environment failed");
  CHECK(std::filesystem::exists(out / "seed-1" / "checkpoint.bin"));
  CHECK_FALSE(std::filesystem::exists(out / "seed-1" / "result.cfg"));  // stopped, not finished
  std::filesystem::remove_all(out);
}

TEST_CASE("RunParameters::validate names the field", "[rl][runner]") {
  RunParameters run;
  run.steps = 0;
  REQUIRE_INVALID(run.validate(), "RunParameters", "steps");
  run = {};
  run.evaluations = 0;
  REQUIRE_INVALID(run.validate(), "evaluations");
  run = {};
  run.checkpoint_interval_s = -1;
  REQUIRE_INVALID(run.validate(), "checkpoint_interval_s");
  run = {};
  run.threads = 0;
  REQUIRE_INVALID(run.validate(), "threads");
  // Upper bounds (a CLI probe's finding: --seeds 100000000 ended in std::bad_alloc)
  run = {};
  run.seeds = (Index{1} << 20) + 1;
  REQUIRE_INVALID(run.validate(), "RunParameters", "seeds must lie in [1, 2^20], got 1048577");
  run.seeds = Index{1} << 20;
  run.validate();
  run = {};
  run.threads = 4097;
  REQUIRE_INVALID(run.validate(), "threads must lie in [1, 4096], got 4097");
  run = {};
  run.evaluation_episodes = Index{1} << 40;
  REQUIRE_INVALID(run.validate(), "evaluation_episodes must lie in [1, 2^20]");
  run = {};
  run.evaluations = Index{1} << 40;
  REQUIRE_INVALID(run.validate(), "evaluations must lie in [1, 2^20]");
}
