// kspin-mujoco: PPO and DDPG (with or without the H-term) on MuJoCo locomotion tasks through
// kspin::rl, with Gymnasium v4 semantics (examples/mujoco/mujoco_env.hpp).
//
//   kspin-mujoco train (--task T | --model FILE.xml --body NAME) --algo {ppo,ppo+h,ddpg,ddpg+h}
//                      --steps N --seeds S [--threads T] [--config FILE] [--out DIR] [--first-seed K]
//                      [--checkpoint-every S] [--json]
//       kspin::rl's multi-seed runner and file layout (as kspin-rl train); `env_*` keys of the
//       config set the task's parameters (reward weights, healthy range, reset noise, frame skip,
//       clip_actions, ...). Prints kspin-rl's JSON line plus "task" and "simulation_failures" (steps
//       that MuJoCo's divergence reset or a full contact buffer ended; each is also logged in
//       <out>/mujoco-warnings.log and on stderr). Under `mpirun -n R` the ranks split the seeds.
//   kspin-mujoco evaluate (--task T | --model FILE --body NAME) --run DIR [--seed N] --episodes E
//                      [--trajectory OUT.csv] [--frames OUT.csv [--frame-every N]] [--gait] [--json]
//       The deterministic policy of each finished seed of DIR (or of seed N): returns and episode
//       lengths; --trajectory writes time, qpos, qvel and the reward terms of each step of every
//       seed's first episode; --frames writes that episode's stick figure every N steps (for
//       scripts/plot_filmstrip.sh); --gait names each episode's gait mode and each seed's (the
//       majority of its episodes) by the rules of examples/mujoco/gait.hpp, counts the seeds per
//       mode and writes the labels to DIR/gait.json.
//   kspin-mujoco info (--task T | --model FILE --body NAME) [--json]
//       Sizes, masses, dt and reward weights.
// Tasks: swimmer, hopper, walker2d, halfcheetah, ant, humanoid. Exit codes (kspin/core/cli.hpp): 0
// success; 2 bad input (unknown task, algorithm, option or config key; a missing or malformed
// model file, an unknown body, --model without --body, a run directory of another task, NaN in an
// action); 1 a failure while running (a file that cannot be written, a MuJoCo error).
#include "gait.hpp"
#include "mujoco_env.hpp"
#include "task_choice.hpp"

#include <kspin/core/cli.hpp>
#include <kspin/rl/algo/train_program.hpp>
#include <kspin/rl/rl.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace rl = kspin::rl;
namespace mj = kspin_mujoco;
namespace fs = std::filesystem;
using kspin::Index;
using kspin::cli::bad_argument;

const std::string usage = std::string(
    "usage: kspin-mujoco train (--task T | --model FILE.xml --body NAME) --algo A --steps N --seeds S\n"
    "                          [--threads T] [--config FILE] [--out DIR] [--first-seed K] [--checkpoint-every S] [--json]\n"
    "       kspin-mujoco evaluate (--task T | --model FILE --body NAME) --run DIR [--seed N] --episodes E\n"
    "                          [--trajectory OUT.csv] [--frames OUT.csv [--frame-every N]] [--gait] [--json]\n"
    "       kspin-mujoco info (--task T | --model FILE --body NAME) [--json]\n"
    "  --task T        swimmer, hopper, walker2d, halfcheetah, ant or humanoid (Gymnasium v4)\n"
    "  --model FILE    your own MJCF model: forward locomotion of the body named by --body\n"
    "  --run DIR       (evaluate) the --out directory of a train run\n"
    "  --seed N        (evaluate) only this seed (default: every finished seed)\n"
    "  --episodes E    (evaluate) deterministic episodes per seed\n"
    "  --trajectory F  (evaluate) CSV of each seed's first episode: time, qpos, qvel, reward terms\n"
    "  --frames F      (evaluate) stick-figure frames of each seed's first episode, every --frame-every\n"
    "                  steps (default 25): the model's capsules, spheres and boxes as segments, for\n"
    "                  scripts/plot_filmstrip.sh\n"
    "  --gait          (evaluate) each episode's gait mode (examples/mujoco/gait.hpp), a label per seed\n"
    "                  (its episodes' majority), the counts, and DIR/gait.json\n") +
    kspin::rl::program::train_options_usage;

using mj::TaskChoice;  // --task or --model/--body: which environment (task_choice.hpp)

mj::MujocoParameters make_environment(const TaskChoice& choice) {
  if (const std::optional<mj::Task> task = mj::find_task(choice.task)) return mj::make_task(*task);
  const mj::Model model = mj::load_model_file(choice.model);
  return mj::make_custom_task(model, choice.body, "custom:" + fs::path(choice.model).stem().string());
}

// ---------------------------------------------------------------- train
struct TrainOptions {
  TaskChoice choice;
  kspin::rl::program::TrainOptions common;
};

TrainOptions parse_train(int argc, char** argv) {
  TrainOptions o;
  kspin::rl::program::parse_train_arguments(argc, argv, 2, o.common,
                                            [&](const std::string& flag, kspin::cli::ArgumentCursor& arguments) {
                                              return o.choice.parse(flag, arguments);
                                            });
  o.choice.check_recordable();
  return o;
}

int run_train(const TrainOptions& o) {
  rl::ConfigFile file{"(no config)", {}};
  if (!o.common.config.empty()) file = rl::read_config(o.common.config);
  mj::MujocoParameters env = make_environment(o.choice);
  rl::apply_config(env, file, [](std::string_view key) { return !mj::is_environment_key(key); });
  const fs::path warnings = o.common.out.empty() ? fs::path() : fs::path(o.common.out) / "mujoco-warnings.log";
  env.log->file = warnings;
  kspin::rl::program::TrainContext context;
  context.program = "kspin-mujoco";
  const std::string task = o.choice.task.empty() ? "custom" : o.choice.task;
  context.json_fields.add("env", env.name).add("task", task);
  context.config_lines = o.choice.config_lines() + rl::format_config(env);
  context.other_key = mj::is_environment_key;
  context.json_after = [&] {
    const std::int64_t failures = warnings.empty() ? env.log->total() : mj::count_logged_events(warnings);
    return kspin::json::JsonObject().add("simulation_failures", failures);
  };
  return kspin::rl::program::train_on(o.common, context, env, file);
}

// ---------------------------------------------------------------- evaluate
struct EvaluateOptions {
  TaskChoice choice;
  std::string run, trajectory, frames;
  Index frame_every = 25;
  Index episodes = 0;
  long long seed = -1;
  bool json = false;
  bool gait = false;
};

EvaluateOptions parse_evaluate(int argc, char** argv) {
  EvaluateOptions o;
  kspin::cli::ArgumentCursor arguments(argc, argv, 2);
  while (!arguments.done()) {
    const std::string flag = arguments.next();
    if (o.choice.parse(flag, arguments)) continue;
    if (flag == "--json") {
      o.json = true;
    } else if (flag == "--gait") {
      o.gait = true;
    } else if (flag == "--run") {
      o.run = arguments.value_of(flag);
    } else if (flag == "--trajectory") {
      o.trajectory = arguments.value_of(flag);
    } else if (flag == "--frames") {
      o.frames = arguments.value_of(flag);
    } else if (flag == "--frame-every") {
      o.frame_every = static_cast<Index>(kspin::cli::parse_integer(flag, arguments.value_of(flag), 1, 1000000));
    } else if (flag == "--episodes") {
      o.episodes = static_cast<Index>(kspin::cli::parse_integer(flag, arguments.value_of(flag), 1, 1000000));
    } else if (flag == "--seed") {
      o.seed = kspin::cli::parse_integer(flag, arguments.value_of(flag), 0, 1LL << 40);
    } else {
      bad_argument("unknown option: " + flag);
    }
  }
  o.choice.check_recordable();
  if (o.run.empty()) bad_argument("evaluate needs --run DIR");
  if (o.episodes == 0) bad_argument("evaluate needs --episodes E");
  return o;
}

// One frame of a stick figure: every capsule, sphere and box of the model as a segment in world
// coordinates (a capsule's two end points, a sphere's or box's centre twice) with its radius,
// and the torso's x (body 1) so that a filmstrip can draw the frames side by side.
void write_frame(std::ofstream& out, std::uint64_t seed, Index step, const mjModel* m, const mjData* d) {
  for (int g = 0; g < m->ngeom; ++g) {
    const int type = m->geom_type[g];
    if (type != mjGEOM_CAPSULE && type != mjGEOM_SPHERE && type != mjGEOM_BOX && type != mjGEOM_CYLINDER) continue;
    const mjtNum* centre = d->geom_xpos + 3 * g;
    const mjtNum* axis = d->geom_xmat + 9 * g;  // row-major: column 2 is the local z axis
    const double half = (type == mjGEOM_CAPSULE || type == mjGEOM_CYLINDER) ? m->geom_size[3 * g + 1] : 0.0;
    out << seed << ',' << step << ',' << d->time << ',' << g << ',' << d->xpos[3];
    for (double sign : {-1.0, 1.0})
      for (int k = 0; k < 3; ++k) out << ',' << centre[k] + sign * half * axis[3 * k + 2];
    out << ',' << m->geom_size[3 * g] << '\n';
  }
}

struct EpisodeOutcome {
  double episode_return = 0;
  Index length = 0;
  std::string gait;  // examples/mujoco/gait.hpp's mode of the episode
};

// Rebuilds a seed's trainer from the run's config.cfg and checkpoint, and runs the deterministic
// policy; the trajectory of episode 0 goes to `trajectory` when it is open.
template <class Trainer>
std::vector<EpisodeOutcome> evaluate_trainer(Trainer& trainer, const mj::MujocoParameters& env, std::uint64_t seed,
                                             Index episodes, std::ofstream* trajectory, std::ofstream* frames,
                                             Index frame_every) {
  const rl::EnvironmentSpec s = mj::spec(env);
  const mjModel* m = env.model.get();
  std::vector<EpisodeOutcome> outcomes;
  kspin::Matrix<double> observation(s.observation_size, 1), action(s.action_size, 1);
  for (Index e = 0; e < episodes; ++e) {
    mj::MujocoState state;
    // evaluation episodes are seeded apart from training's (the runner's evaluations use 0x5EED....)
    mj::reset(env, state, rl::mix_seed(seed, 0xE7A10000ULL + static_cast<std::uint64_t>(e)),
              rl::OutVector<double>(observation.col(0)));
    EpisodeOutcome outcome;
    mj::GaitRecorder gait(env);
    if (frames != nullptr && e == 0) write_frame(*frames, seed, 0, m, state.simulation.get());
    for (bool done = false; !done;) {
      act_deterministic(trainer, rl::InMatrix<double>(observation), rl::OutMatrix<double>(action));
      const rl::StepResult r = mj::step(env, state, rl::InVector<double>(action.col(0)), rl::OutVector<double>(observation.col(0)));
      outcome.episode_return += r.reward;
      ++outcome.length;
      done = r.terminated || r.truncated;
      gait.record(state.simulation.get(), r, state.last_terms);
      if (frames != nullptr && e == 0 && outcome.length % frame_every == 0)
        write_frame(*frames, seed, outcome.length, m, state.simulation.get());
      if (trajectory != nullptr && e == 0) {
        const mjData* d = state.simulation.get();
        const mj::RewardTerms& t = state.last_terms;
        *trajectory << seed << ',' << outcome.length << ',' << d->time << ',' << r.reward << ',' << t.forward_velocity << ','
                    << t.forward_reward << ',' << t.healthy_reward << ',' << t.control_cost << ',' << t.contact_cost << ','
                    << (r.terminated ? 1 : 0);
        for (int i = 0; i < m->nq; ++i) *trajectory << ',' << d->qpos[i];
        for (int i = 0; i < m->nv; ++i) *trajectory << ',' << d->qvel[i];
        *trajectory << '\n';
      }
    }
    outcome.gait = mj::classify_gait(env.task, gait.descriptors());
    outcomes.push_back(outcome);
  }
  return outcomes;
}

// The value of `key` in a config file, or "".
std::string config_value(const rl::ConfigFile& file, std::string_view key) {
  for (const rl::ConfigEntry& e : file.entries)
    if (e.key == key) return e.value;
  return "";
}

int run_evaluate(const EvaluateOptions& o) {
  const fs::path run = o.run;
  const fs::path config_path = run / "config.cfg";
  if (!fs::exists(config_path)) kspin::detail::fail(run.string(), "not a kspin-mujoco train directory (no config.cfg)");
  const rl::ConfigFile recorded = rl::read_config(config_path.string());
  const std::string run_task = config_value(recorded, "task"), run_model = config_value(recorded, "model");
  if ((!o.choice.task.empty() && run_task != o.choice.task) ||
      (!o.choice.model.empty() && (run_model != o.choice.recorded_model() ||
                                   config_value(recorded, "body") != o.choice.body)))
    kspin::detail::fail(config_path.string(), "this run trained ",
                        run_task.empty() ? "model " + run_model : "task " + run_task, ", not the one asked for");
  const std::string algo = config_value(recorded, "algo");
  mj::MujocoParameters env = make_environment(o.choice);
  const auto own_key = [](std::string_view key) {
    return key == "task" || key == "model" || key == "body" || key == "algo";
  };
  rl::apply_config(env, recorded, [&](std::string_view key) { return !mj::is_environment_key(key); });
  rl::RunParameters run_parameters;
  rl::apply_config(run_parameters, recorded, [&](std::string_view key) { return !rl::is_run_parameter(key); });
  const auto algorithm_key = [&](std::string_view key) {
    return !(own_key(key) || mj::is_environment_key(key) || rl::is_run_parameter(key));
  };
  std::vector<std::uint64_t> seeds;
  if (o.seed >= 0) {
    seeds.push_back(static_cast<std::uint64_t>(o.seed));
    if (!fs::exists(run / ("seed-" + std::to_string(o.seed)) / "checkpoint.bin"))
      kspin::detail::fail(run.string(), "seed ", o.seed, " has no checkpoint");
  } else {
    for (const fs::directory_entry& entry : fs::directory_iterator(run)) {
      const std::string name = entry.path().filename().string();
      if (name.starts_with("seed-") && fs::exists(entry.path() / "result.cfg"))
        seeds.push_back(std::stoull(name.substr(5)));
    }
    std::sort(seeds.begin(), seeds.end());
    if (seeds.empty()) kspin::detail::fail(run.string(), "no finished seed (result.cfg) to evaluate");
  }
  std::ofstream trajectory;
  if (!o.trajectory.empty()) {
    trajectory.open(o.trajectory, std::ios::trunc);
    if (!trajectory) kspin::detail::fail_io(o.trajectory, "cannot write the trajectory");
    trajectory << std::setprecision(10)
               << "seed,step,time,reward,forward_velocity,forward_reward,healthy_reward,control_cost,contact_cost,terminated";
    for (int i = 0; i < env.model->nq; ++i) trajectory << ",qpos" << i;
    for (int i = 0; i < env.model->nv; ++i) trajectory << ",qvel" << i;
    trajectory << '\n';
  }
  std::ofstream frames;
  if (!o.frames.empty()) {
    frames.open(o.frames, std::ios::trunc);
    if (!frames) kspin::detail::fail_io(o.frames, "cannot write the frames");
    frames << std::setprecision(6) << "seed,step,time,geom,torso_x,x1,y1,z1,x2,y2,z2,radius\n";
  }
  // parameters are rebuilt with every algorithm key recorded, then the seed's checkpoint is loaded
  const auto evaluate_seed = [&](std::uint64_t seed) -> std::vector<EpisodeOutcome> {
    const std::string checkpoint = (run / ("seed-" + std::to_string(seed)) / "checkpoint.bin").string();
    const std::string kind = algo + " " + env.name;
    std::ofstream* out = trajectory.is_open() ? &trajectory : nullptr;
    std::ofstream* frame_out = frames.is_open() ? &frames : nullptr;
    if (algo == "ppo" || algo == "ppo+h") {
      rl::PpoParameters p;
      rl::apply_config(p, recorded, [&](std::string_view key) { return !algorithm_key(key); });
      rl::PpoTrainer<mj::MujocoParameters, float> trainer = rl::make_ppo_trainer<float>(env, p, seed);
      rl::CheckpointReader in(checkpoint, kind);
      rl::load_state(in, trainer);
      return evaluate_trainer(trainer, env, seed, o.episodes, out, frame_out, o.frame_every);
    }
    if (algo == "ddpg" || algo == "ddpg+h") {
      rl::DdpgParameters p;
      rl::apply_config(p, recorded, [&](std::string_view key) { return !algorithm_key(key); });
      rl::DdpgTrainer<mj::MujocoParameters, float> trainer = rl::make_ddpg_trainer<float>(env, p, seed);
      rl::CheckpointReader in(checkpoint, kind);
      rl::load_state(in, trainer);
      return evaluate_trainer(trainer, env, seed, o.episodes, out, frame_out, o.frame_every);
    }
    kspin::detail::fail(config_path.string(), "unknown algo '", algo, "'");
  };
  kspin::json::JsonObject json(kspin::rl::program::json_digits);
  json.add("env", env.name).add("task", o.choice.task.empty() ? "custom" : o.choice.task).add("algo", algo)
      .add("episodes", o.episodes);
  std::vector<kspin::json::JsonObject> seed_lines;
  std::vector<double> means;
  std::map<std::string, int> gait_counts;  // seeds per mode
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    const std::vector<EpisodeOutcome> outcomes = evaluate_seed(seeds[i]);
    std::vector<std::string> modes;
    for (const EpisodeOutcome& e : outcomes) modes.push_back(e.gait);
    const std::string label = mj::majority_gait(modes);
    double sum = 0, squares = 0, length = 0;
    for (const EpisodeOutcome& e : outcomes) {
      sum += e.episode_return;
      squares += e.episode_return * e.episode_return;
      length += static_cast<double>(e.length);
    }
    const double n = static_cast<double>(outcomes.size()), mean = sum / n;
    const double std = std::sqrt(std::max(0.0, squares / n - mean * mean));
    means.push_back(mean);
    std::printf("seed %llu: return %.2f +- %.2f over %lld episodes, mean length %.1f",
                static_cast<unsigned long long>(seeds[i]), mean, std, static_cast<long long>(o.episodes), length / n);
    if (o.gait)
      std::printf("; gait %s (%lld of %zu episodes)", label.c_str(),
                  static_cast<long long>(std::count(modes.begin(), modes.end(), label)), modes.size());
    std::printf("\n");
    ++gait_counts[label];
    kspin::json::JsonObject seed_line(kspin::rl::program::json_digits);
    seed_line.add("seed", seeds[i]).add("mean_return", mean).add("std_return", std).add("mean_length", length / n);
    if (o.gait) seed_line.add("gait", label).add_array("episode_gaits", modes);
    std::vector<double> returns;
    std::vector<Index> lengths;
    for (const EpisodeOutcome& e : outcomes) {
      returns.push_back(e.episode_return);
      lengths.push_back(e.length);
    }
    seed_line.add_array("returns", returns).add_array("lengths", lengths);
    seed_lines.push_back(seed_line);
  }
  json.add_array("seeds", seed_lines);
  const rl::SampleSummary s = rl::summarize(means, 12345);
  std::printf("%s on %s: mean return over %zu seeds %.2f, std %.2f\n", algo.c_str(), env.name.c_str(), seeds.size(), s.mean,
              s.std);
  json.add("mean", s.mean).add("std", s.std);
  if (o.gait) {
    const std::string wanted = mj::wanted_gait(env.task);
    std::printf("gaits over %zu seeds:", seeds.size());
    kspin::json::JsonObject counts;
    for (const auto& [mode, count] : gait_counts) {
      std::printf(" %s %d;", mode.c_str(), count);
      counts.add(mode, count);
    }
    std::printf(" wanted (%s): %d\n", wanted.c_str(), gait_counts.count(wanted) ? gait_counts[wanted] : 0);
    json.add("wanted_gait", wanted).add("gait_counts", counts)
        .add("seeds_with_wanted_gait", gait_counts.count(wanted) ? gait_counts[wanted] : 0);
  }
  if (o.gait) {  // the seeds' labels beside the run's summary
    const fs::path labels = run / "gait.json";
    kspin::detail::write_text_file(labels, json.str() + "\n", "cannot write the gait labels");
  }
  if (trajectory.is_open()) {
    trajectory.close();
    if (!trajectory) kspin::detail::fail_io(o.trajectory, "cannot write the trajectory");
  }
  if (frames.is_open()) {
    frames.close();
    if (!frames) kspin::detail::fail_io(o.frames, "cannot write the frames");
  }
  if (o.json) std::printf("%s\n", json.str().c_str());
  return 0;
}

// ---------------------------------------------------------------- info
struct InfoOptions {
  TaskChoice choice;
  bool json = false;
};

InfoOptions parse_info(int argc, char** argv) {
  InfoOptions o;
  kspin::cli::ArgumentCursor arguments(argc, argv, 2);
  while (!arguments.done()) {
    const std::string flag = arguments.next();
    if (o.choice.parse(flag, arguments)) continue;
    if (flag != "--json") bad_argument("unknown option: " + flag);
    o.json = true;
  }
  o.choice.check();
  return o;
}

int run_info(const InfoOptions& o) {
  const mj::MujocoParameters env = make_environment(o.choice);
  const rl::EnvironmentSpec s = mj::spec(env);
  const mjModel* m = env.model.get();
  const double total_mass = mj_getTotalmass(const_cast<mjModel*>(m));
  std::printf("%s: observation %lld, action %lld in [%g, %g]; nq %d, nv %d, nu %d, bodies %d; total mass %.6f kg; "
              "timestep %g s x frame skip %lld = dt %g s\n",
              env.name.c_str(), static_cast<long long>(s.observation_size), static_cast<long long>(s.action_size),
              s.action_low.minCoeff(), s.action_high.maxCoeff(), m->nq, m->nv, m->nu, m->nbody, total_mass,
              m->opt.timestep, static_cast<long long>(env.frame_skip), env.dt());
  std::printf("reward: %g x forward velocity + %g healthy - %g x sum(action^2)%s; healthy z in (%g, %g); episodes of "
              "at most %lld steps\n",
              env.forward_reward_weight, env.healthy_reward, env.ctrl_cost_weight,
              env.use_contact_forces ? " - contact cost" : "", env.healthy_z_low, env.healthy_z_high,
              static_cast<long long>(env.max_episode_steps));
  for (int b = 1; b < m->nbody; ++b) {
    const char* name = mj_id2name(m, mjOBJ_BODY, b);
    std::printf("  body %d %s: %.6f kg\n", b, name ? name : "(unnamed)", m->body_mass[b]);
  }
  if (o.json) {
    kspin::json::JsonObject json(kspin::rl::program::json_digits);
    json.add("env", env.name).add("task", o.choice.task.empty() ? "custom" : o.choice.task)
        .add("observation_size", s.observation_size).add("action_size", s.action_size).add("nq", m->nq)
        .add("nv", m->nv).add("nu", m->nu).add("nbody", m->nbody).add("total_mass", total_mass)
        .add("timestep", m->opt.timestep).add("frame_skip", env.frame_skip).add("dt", env.dt())
        .add("forward_reward_weight", env.forward_reward_weight).add("ctrl_cost_weight", env.ctrl_cost_weight)
        .add("healthy_reward", env.healthy_reward).add("max_episode_steps", env.max_episode_steps);
    std::printf("%s\n", json.str().c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // --help or -h anywhere (`kspin-mujoco train --help` too) prints the usage and exits 0, before any
  // other argument is checked, as in the other programs
  for (int i = 1; i < argc; ++i) kspin::cli::exit_with_usage_on_help(argv[i], usage);
  // parse first (a bad argument prints the usage), then run (its errors print the message only)
  std::function<int()> job;
  const int parsed = kspin::cli::run_program("kspin-mujoco", usage, [&] {
    if (argc < 2) bad_argument("missing command");
    const std::string command = argv[1];
    if (command == "train") job = [o = parse_train(argc, argv)] { return run_train(o); };
    else if (command == "evaluate") job = [o = parse_evaluate(argc, argv)] { return run_evaluate(o); };
    else if (command == "info") job = [o = parse_info(argc, argv)] { return run_info(o); };
    else bad_argument("unknown command '" + command + "' (commands: train, evaluate, info)");
    return 0;
  });
  if (parsed != 0) return kspin::mpi::finish(parsed);
  return kspin::mpi::finish(kspin::cli::run_program("kspin-mujoco", "", job));
}
