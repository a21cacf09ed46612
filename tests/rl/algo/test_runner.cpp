// Tests for kspin/rl/algo/runner.hpp: multi-seed runs, their files, and resumption after a kill.
#include "rl/algo/support.hpp"
#include "support/helpers.hpp"

#include <kspin/rl/rl.hpp>

#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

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

struct KilledRun {};  // thrown from the progress hook to stop a run midway, as a kill would
}  // namespace

TEST_CASE("the runner trains every seed, evaluates on schedule and writes its files", "[rl][runner]") {
  testing::TemporaryDirectory dir("runner_files");
  const PpoParameters p = tiny_ppo();
  RunParameters run = tiny_run();
  run.threads = 2;
  const auto make = [&](std::uint64_t seed) { return make_ppo_trainer(Env{}, p, seed); };
  std::vector<std::uint64_t> progressed;
  const std::vector<SeedResult> results =
      run_seeds(make, Env{}, run, "ppo ReachTarget", format_config(p), dir.path, [&](const RunProgress& r) {
        progressed.push_back(r.seed);
      });
  REQUIRE(results.size() == 3);
  CHECK(progressed.size() == 12);  // 4 evaluations x 3 seeds
  for (std::size_t i = 0; i < 3; ++i) {
    const SeedResult& r = results[i];
    CHECK(r.seed == i + 1);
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
  }
  CHECK(results[0].final_evaluation.mean_return != results[1].final_evaluation.mean_return);
  write_curve_csv(results, dir.path / "curve.csv");
  const std::string curve = read_file(dir.path / "curve.csv");
  CHECK(std::count(curve.begin(), curve.end(), '\n') == 1 + 4);
  // threads do not change results: one thread, no files, same numbers
  run.threads = 1;
  const std::vector<SeedResult> serial = run_seeds(make, Env{}, run, "ppo ReachTarget", "", {}, [](const RunProgress&) {});
  for (std::size_t i = 0; i < 3; ++i)
    CHECK(serial[i].final_evaluation.mean_return == results[i].final_evaluation.mean_return);
}

TEST_CASE("a killed run resumes and ends exactly as the uninterrupted one", "[rl][runner][checkpoint]") {
  testing::TemporaryDirectory straight_dir("runner_straight"), killed_dir("runner_killed");
  PpoParameters p = tiny_ppo();
  p.use_h_term = true;
  p.segments.segment_length = 4;
  p.h_term.segments = 2;
  const RunParameters run = tiny_run();
  const auto make = [&](std::uint64_t seed) { return make_ppo_trainer(Env{}, p, seed); };
  const std::string config = format_config(p);
  const std::vector<SeedResult> straight =
      run_seeds(make, Env{}, run, "ppo+h ReachTarget", config, straight_dir.path, [](const RunProgress&) {});
  // the first session dies at seed 2's third evaluation; seed 1 finished, seed 3 never started
  int evaluations = 0;
  REQUIRE_THROWS_AS(run_seeds(make, Env{}, run, "ppo+h ReachTarget", config, killed_dir.path,
                              [&](const RunProgress& r) {
                                if (r.seed == 2 && ++evaluations == 3) throw KilledRun{};
                              }),
                    KilledRun);
  CHECK(std::filesystem::exists(killed_dir.path / "seed-1" / "result.cfg"));
  CHECK_FALSE(std::filesystem::exists(killed_dir.path / "seed-2" / "result.cfg"));
  const std::vector<SeedResult> resumed =
      run_seeds(make, Env{}, run, "ppo+h ReachTarget", config, killed_dir.path, [](const RunProgress&) {});
  CHECK(resumed[0].resumed);
  CHECK(resumed[1].resumed);
  CHECK_FALSE(resumed[2].resumed);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(resumed[i].final_evaluation.mean_return == straight[i].final_evaluation.mean_return);
    CHECK(resumed[i].episodes == straight[i].episodes);
    const std::string seed = "seed-" + std::to_string(i + 1);
    for (const char* file : {"episodes.csv", "evaluations.csv"})
      CHECK(read_file(killed_dir.path / seed / file) == read_file(straight_dir.path / seed / file));
  }
  // a directory started with another configuration is refused
  PpoParameters other = p;
  other.learning_rate *= 2;
  REQUIRE_INVALID(run_seeds(make, Env{}, run, "ppo+h ReachTarget", format_config(other), killed_dir.path,
                            [](const RunProgress&) {}),
                  "config.cfg", "another configuration");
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
}
