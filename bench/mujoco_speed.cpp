// mujoco_speed: what the MuJoCo adapter (examples/mujoco/mujoco_env.hpp) costs on top of MuJoCo
// itself, and how it scales to two threads (markdown table on stdout; with --json one JSON line
// per task after it).
//   mujoco_speed [--tasks a,b,...] [--steps N] [--repeats R] [--seed S] [--json] [--smoke]
// Per task (swimmer, hopper, walker2d, halfcheetah, ant, humanoid by default), N environment
// steps with the same pre-drawn actions (uniform in the actuators' ctrlrange, kspin::Rng from
// --seed and the task's index), three measurements, each the best (least time) of R repeats:
//   adapter    kspin_mujoco::step through the full adapter (action checks, ctrl, frame_skip
//              mj_step with the warning checks, mj_rnePostConstraint, reward, health check,
//              observation), kspin_mujoco::reset when an episode is terminated or truncated.
//              Runs first: the step indices at which its episodes end are recorded.
//   bare       the minimum an environment step needs on the same compiled model, one mjData:
//              ctrl = action, mj_step frame_skip times, mj_rnePostConstraint; mj_resetData +
//              mj_forward (no reset noise) after exactly the steps at which the adapter's
//              episodes ended. Resets matter: with random actions Hopper, Walker2d and Humanoid
//              fall in ~20 steps, Ant in ~100, so the bare loop resets at the same indices rather than
//              every 1000 steps, and both loops do the same number of resets and episodes of the
//              same lengths. The trajectories are not identical (the bare loop starts every
//              episode from qpos0 without noise), so the mean contact count per step (ncon after
//              the step) is printed for both: it shows how alike the simulated work was.
//   2 threads  two std::threads, each stepping its own MujocoState through the adapter on the
//              shared model, each exactly the 1-thread adapter workload (same seed, same
//              actions); both start together after a latch. Aggregate steps/s = 2N / (last end -
//              first start).
// Times: wall (steady_clock) and CPU time of the stepping thread (CLOCK_THREAD_CPUTIME_ID); the
// minimum over repeats is taken for each separately (for 2 threads: the slower thread's CPU
// time). The initial reset of each run is not timed; resets during the run are.
//   overhead = adapter time / bare time - 1 (= bare steps/s / adapter steps/s - 1), in %
//   scaling  = 2 threads' aggregate steps/s / 1 thread's adapter steps/s (wall: 2 t1 / t2;
//              CPU: 2 cpu1 / the slower thread's cpu2, the scaling with a core per thread)
// Run it on a quiet machine with >= 2 free cores; the 2-thread columns mean nothing otherwise. The
// defaults take about 2.5 minutes (humanoid and ant, ~5000 steps/s, take most of it).
// --smoke: --steps 200 --repeats 1 unless given (CI: proves it runs, times nothing useful).
//
//   mujoco_speed --ddpg [--tasks a,b,...] [--configs a.cfg,b.cfg] [--updates U] [--repeats R] [--smoke]
// The cost of one DDPG (and DDPG+H) gradient update on each task (default hopper) with each
// config of bench/configs (default mujoco-ddpg-table4.cfg, the paper's Table 4 3x256 networks,
// and mujoco-ddpg.cfg, CleanRL's 256x256): a float trainer as kspin-mujoco train builds it, warm
// (one iteration of 1000 warm-up steps and min(1000, U) steps with updates, so the replay and D2
// hold data), then U = 200 calls of kspin::rl::ddpg_update timed, best of R; ms per update and the
// hours one seed's updates take at 300k and 1M steps (one update per step, one core).
// uses examples/mujoco/mujoco_env.hpp
#include "mujoco_env.hpp"

#include <kspin/core/cli.hpp>
#include <kspin/core/random.hpp>
#include <kspin/rl/rl.hpp>

#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <exception>
#include <iostream>
#include <latch>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace {

using kspin::Index;
using kspin::Matrix;
using kspin::Vector;
using kspin_mujoco::MujocoParameters;
using kspin_mujoco::MujocoState;
using kspin_mujoco::Task;

constexpr const char* usage =
    "usage: mujoco_speed [--tasks a,b,...] [--steps N] [--repeats R] [--seed S] [--json] [--smoke]\n"
    "  --tasks     comma-separated, of swimmer, hopper, walker2d, halfcheetah, ant, humanoid (default all)\n"
    "  --steps N   environment steps per measurement (default 20000)\n"
    "  --repeats R repeats of each measurement, the best is reported (default 3)\n"
    "  --seed S    seed of the actions and the adapter's reset noise (default 1)\n"
    "  --json      one JSON line per task after the table\n"
    "  --smoke     --steps 200 --repeats 1 unless given (CI); with --ddpg: --updates 2 --repeats 1\n"
    "       mujoco_speed --ddpg [--tasks a,b,...] [--configs a.cfg,b.cfg] [--updates U] [--repeats R] [--smoke]\n"
    "  --ddpg      the cost of one DDPG and DDPG+H update per config (default task hopper)\n"
    "  --configs   files of bench/configs (default mujoco-ddpg-table4.cfg,mujoco-ddpg.cfg)\n"
    "  --updates U updates per measurement (default 200)\n";

struct Options {
  std::vector<Task> tasks;
  Index steps = 20000;
  int repeats = 3;
  std::uint64_t seed = 1;
  bool json = false;
  bool ddpg = false;
  std::vector<std::string> configs{"mujoco-ddpg-table4.cfg", "mujoco-ddpg.cfg"};
  Index updates = 200;
};

Options parse(int argc, char** argv) {
  Options o;
  bool steps_given = false, repeats_given = false, smoke = false, updates_given = false;
  kspin::cli::ArgumentCursor args(argc, argv);
  while (!args.done()) {
    const std::string flag = args.next();
    if (flag == "--help" || flag == "-h") {
      std::cout << usage;
      std::exit(0);
    } else if (flag == "--json") {
      o.json = true;
    } else if (flag == "--smoke") {
      smoke = true;
    } else if (flag == "--ddpg") {
      o.ddpg = true;
    } else if (flag == "--updates") {
      o.updates = static_cast<Index>(kspin::cli::parse_integer(flag, args.value_of(flag), 1, 1000000));
      updates_given = true;
    } else if (flag == "--configs") {
      o.configs.clear();
      std::stringstream list(args.value_of(flag));
      std::string name;
      while (std::getline(list, name, ','))
        if (!name.empty()) o.configs.push_back(name);
      if (o.configs.empty()) kspin::cli::bad_argument("--configs needs at least one file");
    } else if (flag == "--steps") {
      o.steps = static_cast<Index>(kspin::cli::parse_integer(flag, args.value_of(flag), 1, 1000000000));
      steps_given = true;
    } else if (flag == "--repeats") {
      o.repeats = static_cast<int>(kspin::cli::parse_integer(flag, args.value_of(flag), 1, 1000));
      repeats_given = true;
    } else if (flag == "--seed") {
      o.seed = kspin::cli::parse_seed(flag, args.value_of(flag));
    } else if (flag == "--tasks") {
      std::stringstream list(args.value_of(flag));
      std::string name;
      while (std::getline(list, name, ',')) {
        const std::optional<Task> found = kspin_mujoco::find_task(name);
        if (!found)
          kspin::cli::bad_argument("--tasks: unknown task '" + name +
                                   "' (swimmer, hopper, walker2d, halfcheetah, ant, humanoid)");
        if (std::find(o.tasks.begin(), o.tasks.end(), *found) == o.tasks.end()) o.tasks.push_back(*found);
      }
      if (o.tasks.empty()) kspin::cli::bad_argument("--tasks needs at least one task");
    } else {
      kspin::cli::bad_argument("unknown option " + flag);
    }
  }
  if (smoke) {
    if (!steps_given) o.steps = 200;
    if (!updates_given) o.updates = 2;
    if (!repeats_given) o.repeats = 1;
  }
  if (o.tasks.empty() && o.ddpg) o.tasks.push_back(Task::hopper);
  if (o.tasks.empty())
    for (const kspin_mujoco::TaskDefinition& row : kspin_mujoco::task_table)
      if (row.task != Task::custom) o.tasks.push_back(row.task);
  return o;
}

// ---------------------------------------------------------------- clocks
double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
using WallClock = std::chrono::steady_clock;
double seconds(WallClock::duration d) { return std::chrono::duration<double>(d).count(); }

// One timed run of N steps.
struct Run {
  WallClock::time_point start, end;
  double cpu_s = 0;
  Index episodes_ended = 0;
  double contacts = 0;  // sum over steps of ncon after the step
  double wall_s() const { return seconds(end - start); }
};

// ---------------------------------------------------------------- the two loops
// The adapter loop: the state after its untimed first reset, then run() times the N steps;
// `ends` (when not null) receives the step indices after which an episode ended.
struct AdapterLoop {
  const MujocoParameters& p;
  MujocoState s;
  Vector<double> observation;

  AdapterLoop(const MujocoParameters& parameters, std::uint64_t seed)
      : p(parameters), observation(kspin_mujoco::observation_size(parameters)) {
    s.rng.reseed(seed);
    kspin_mujoco::reset(p, s, observation);
  }

  Run run(const Matrix<double>& actions, std::vector<Index>* ends) {
    Run result;
    const Index steps = actions.cols();
    result.start = WallClock::now();
    const double cpu_start = thread_cpu_seconds();
    for (Index i = 0; i < steps; ++i) {
      const kspin::rl::StepResult outcome = kspin_mujoco::step(p, s, actions.col(i), observation);
      result.contacts += s.simulation.get()->ncon;
      if (outcome.terminated || outcome.truncated) {
        if (ends != nullptr) ends->push_back(i);
        ++result.episodes_ended;
        kspin_mujoco::reset(p, s, observation);
      }
    }
    result.cpu_s = thread_cpu_seconds() - cpu_start;
    result.end = WallClock::now();
    return result;
  }
};

// The bare loop: resets after the steps listed in `ends` (ascending).
Run bare_run(const MujocoParameters& p, const Matrix<double>& actions, const std::vector<Index>& ends) {
  const mjModel* m = p.model.get();
  kspin_mujoco::SimulationData simulation(p.model);
  mjData* d = simulation.get();
  mj_resetData(m, d);
  mj_forward(m, d);
  const Index steps = actions.cols();
  const Index frame_skip = p.frame_skip;
  const int nu = m->nu;
  std::size_t next_end = 0;
  Run run;
  run.start = WallClock::now();
  const double cpu_start = thread_cpu_seconds();
  for (Index i = 0; i < steps; ++i) {
    std::copy_n(actions.col(i).data(), nu, d->ctrl);
    for (Index k = 0; k < frame_skip; ++k) mj_step(m, d);
    mj_rnePostConstraint(m, d);
    run.contacts += d->ncon;
    if (next_end < ends.size() && ends[next_end] == i) {
      ++next_end;
      ++run.episodes_ended;
      mj_resetData(m, d);
      mj_forward(m, d);
    }
  }
  run.cpu_s = thread_cpu_seconds() - cpu_start;
  run.end = WallClock::now();
  return run;
}

// Two threads, each the 1-thread adapter workload; wall = last end - first start, cpu = the
// slower thread's.
struct PairRun {
  double wall_s = 0, cpu_s = 0;
};
PairRun two_thread_run(const MujocoParameters& p, const Matrix<double>& actions, std::uint64_t seed) {
  constexpr int threads = 2;
  std::latch start(threads);
  Run runs[threads];
  std::exception_ptr errors[threads];
  std::vector<std::thread> workers;
  for (int t = 0; t < threads; ++t)
    workers.emplace_back([&, t] {
      std::unique_ptr<AdapterLoop> loop;
      try {
        loop = std::make_unique<AdapterLoop>(p, seed);
      } catch (...) {
        errors[t] = std::current_exception();
        start.count_down();  // do not leave the other thread waiting
        return;
      }
      start.arrive_and_wait();
      try {
        runs[t] = loop->run(actions, nullptr);
      } catch (...) {
        errors[t] = std::current_exception();
      }
    });
  for (std::thread& worker : workers) worker.join();
  for (const std::exception_ptr& error : errors)
    if (error) std::rethrow_exception(error);
  PairRun pair;
  pair.wall_s = seconds(std::max(runs[0].end, runs[1].end) - std::min(runs[0].start, runs[1].start));
  pair.cpu_s = std::max(runs[0].cpu_s, runs[1].cpu_s);
  return pair;
}

// ---------------------------------------------------------------- one task
struct TaskResult {
  std::string task, name;
  Index nu = 0, observation_size = 0, frame_skip = 0;
  Index episodes = 0;  // episodes ended during the N steps
  double bare_wall_s = 1e300, bare_cpu_s = 1e300;
  double adapter_wall_s = 1e300, adapter_cpu_s = 1e300;
  double pair_wall_s = 1e300, pair_cpu_s = 1e300;
  double bare_contacts = 0, adapter_contacts = 0;  // mean ncon per step
  std::int64_t simulation_events = 0;              // MuJoCo warnings that ended an episode (SimulationLog)
};

TaskResult measure(Task task, const Options& o) {
  const MujocoParameters p = kspin_mujoco::make_task(task);
  p.validate();
  const mjModel* m = p.model.get();
  TaskResult r;
  r.task = kspin_mujoco::task_name(task);
  r.name = p.name;
  r.nu = m->nu;
  r.observation_size = kspin_mujoco::observation_size(p);
  r.frame_skip = p.frame_skip;

  // the actions: column i is step i's, uniform in [ctrl low, ctrl high)
  kspin::Rng rng(kspin::mix_seed(o.seed, static_cast<std::uint64_t>(task)));
  Matrix<double> actions(m->nu, o.steps);
  for (Index i = 0; i < o.steps; ++i)
    for (int a = 0; a < m->nu; ++a)
      actions(a, i) = kspin::uniform(rng, m->actuator_ctrlrange[2 * a], m->actuator_ctrlrange[2 * a + 1]);
  const std::uint64_t env_seed = kspin::mix_seed(o.seed, 1000 + static_cast<std::uint64_t>(task));
  const auto steps = static_cast<double>(o.steps);

  std::vector<Index> ends;
  for (int repeat = 0; repeat < o.repeats; ++repeat) {
    std::vector<Index> these;
    these.reserve(static_cast<std::size_t>(o.steps));  // no allocation inside the timed loop
    const Run run = AdapterLoop(p, env_seed).run(actions, &these);
    if (repeat == 0) {
      ends = std::move(these);
      r.episodes = run.episodes_ended;
      r.adapter_contacts = run.contacts / steps;
    } else if (these != ends) {
      std::cerr << "mujoco_speed: " << r.task << ": the adapter's episodes ended at other steps in repeat " << repeat
                << " (MuJoCo is not deterministic here?); the bare loop uses the first repeat's\n";
    }
    r.adapter_wall_s = std::min(r.adapter_wall_s, run.wall_s());
    r.adapter_cpu_s = std::min(r.adapter_cpu_s, run.cpu_s);
  }
  for (int repeat = 0; repeat < o.repeats; ++repeat) {
    const Run run = bare_run(p, actions, ends);
    r.bare_contacts = run.contacts / steps;
    r.bare_wall_s = std::min(r.bare_wall_s, run.wall_s());
    r.bare_cpu_s = std::min(r.bare_cpu_s, run.cpu_s);
  }
  for (int repeat = 0; repeat < o.repeats; ++repeat) {
    const PairRun run = two_thread_run(p, actions, env_seed);
    r.pair_wall_s = std::min(r.pair_wall_s, run.wall_s);
    r.pair_cpu_s = std::min(r.pair_cpu_s, run.cpu_s);
  }
  r.simulation_events = p.log->total();
  return r;
}

// ---------------------------------------------------------------- output
struct Derived {
  double bare_wall, bare_cpu, adapter_wall, adapter_cpu, pair_wall;  // steps/s
  double overhead_wall, overhead_cpu;                                // %
  double scaling_wall, scaling_cpu;
};
Derived derive(const TaskResult& r, Index steps) {
  const auto n = static_cast<double>(steps);
  Derived d{};
  d.bare_wall = n / r.bare_wall_s;
  d.bare_cpu = n / r.bare_cpu_s;
  d.adapter_wall = n / r.adapter_wall_s;
  d.adapter_cpu = n / r.adapter_cpu_s;
  d.pair_wall = 2 * n / r.pair_wall_s;
  d.overhead_wall = 100.0 * (r.adapter_wall_s / r.bare_wall_s - 1);
  d.overhead_cpu = 100.0 * (r.adapter_cpu_s / r.bare_cpu_s - 1);
  d.scaling_wall = 2 * r.adapter_wall_s / r.pair_wall_s;
  d.scaling_cpu = 2 * r.adapter_cpu_s / r.pair_cpu_s;
  return d;
}

std::string json_line(const TaskResult& r, const Options& o) {
  const Derived d = derive(r, o.steps);
  std::ostringstream out;
  out.precision(6);
  out << "{\"task\": " << kspin::cli::json_string(r.task) << ", \"name\": " << kspin::cli::json_string(r.name)
      << ", \"steps\": " << o.steps << ", \"repeats\": " << o.repeats << ", \"seed\": " << o.seed
      << ", \"mujoco\": " << kspin::cli::json_string(mj_versionString()) << ", \"nu\": " << r.nu
      << ", \"observation_size\": " << r.observation_size << ", \"frame_skip\": " << r.frame_skip
      << ", \"episodes\": " << r.episodes << ", \"bare_wall_s\": " << r.bare_wall_s << ", \"bare_cpu_s\": " << r.bare_cpu_s
      << ", \"adapter_wall_s\": " << r.adapter_wall_s << ", \"adapter_cpu_s\": " << r.adapter_cpu_s
      << ", \"threads2_wall_s\": " << r.pair_wall_s << ", \"threads2_cpu_s\": " << r.pair_cpu_s
      << ", \"bare_steps_per_s_wall\": " << d.bare_wall << ", \"bare_steps_per_s_cpu\": " << d.bare_cpu
      << ", \"adapter_steps_per_s_wall\": " << d.adapter_wall << ", \"adapter_steps_per_s_cpu\": " << d.adapter_cpu
      << ", \"threads2_steps_per_s_wall\": " << d.pair_wall << ", \"overhead_wall_pct\": " << d.overhead_wall
      << ", \"overhead_cpu_pct\": " << d.overhead_cpu << ", \"scaling_wall\": " << d.scaling_wall
      << ", \"scaling_cpu\": " << d.scaling_cpu << ", \"bare_contacts_per_step\": " << r.bare_contacts
      << ", \"adapter_contacts_per_step\": " << r.adapter_contacts
      << ", \"simulation_events\": " << r.simulation_events << "}";
  return out.str();
}

int run_table(const Options& o) {
  std::printf("MuJoCo %s; %ld environment steps per measurement, best of %d; seed %llu; %u hardware threads\n\n",
              mj_versionString(), static_cast<long>(o.steps), o.repeats, static_cast<unsigned long long>(o.seed),
              std::thread::hardware_concurrency());
  std::printf("| task | nu | obs | frame skip | episodes | ncon bare / adapter | bare steps/s wall | bare steps/s CPU |"
              " adapter steps/s wall | adapter steps/s CPU | overhead wall | overhead CPU |"
              " 2 threads steps/s wall | scaling wall | scaling CPU |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::fflush(stdout);
  std::vector<TaskResult> results;
  for (const Task task : o.tasks) {
    const TaskResult r = measure(task, o);
    const Derived d = derive(r, o.steps);
    std::printf("| %s | %ld | %ld | %ld | %ld | %.1f / %.1f | %.0f | %.0f | %.0f | %.0f | %.1f%% | %.1f%% | %.0f | %.2f | %.2f |\n",
                r.task.c_str(), static_cast<long>(r.nu), static_cast<long>(r.observation_size),
                static_cast<long>(r.frame_skip), static_cast<long>(r.episodes), r.bare_contacts, r.adapter_contacts,
                d.bare_wall, d.bare_cpu, d.adapter_wall, d.adapter_cpu, d.overhead_wall, d.overhead_cpu, d.pair_wall,
                d.scaling_wall, d.scaling_cpu);
    std::fflush(stdout);
    if (r.simulation_events > 0)
      std::fprintf(stderr, "mujoco_speed: %s: %lld episodes ended because MuJoCo reset a diverged state or ran out of buffer\n",
                   r.task.c_str(), static_cast<long long>(r.simulation_events));
    results.push_back(r);
  }
  if (o.json) {
    std::printf("\n");
    for (const TaskResult& r : results) std::printf("%s\n", json_line(r, o).c_str());
  }
  return 0;
}

// ---------------------------------------------------------------- DDPG update cost
std::string join(const std::vector<Index>& sizes) {
  std::string out;
  for (const Index size : sizes) {
    if (!out.empty()) out.push_back('x');
    out.append(std::to_string(size));
  }
  return out;
}

int run_ddpg_table(const Options& o) {
  namespace rl = kspin::rl;
  std::printf("DDPG updates, float, one thread; %ld updates per measurement, best of %d; %u hardware threads\n\n",
              static_cast<long>(o.updates), o.repeats, std::thread::hardware_concurrency());
  std::printf("| task | config | actor / critic | batch | PER | H-term | ms per update | h per seed, 300k updates |"
              " h per seed, 1M updates |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  std::fflush(stdout);
  for (const Task task : o.tasks) {
    const MujocoParameters env = kspin_mujoco::make_task(task);
    for (const std::string& config : o.configs) {
      rl::DdpgParameters base;
      // The paper's literal H-term for the keys the file leaves out (what bench/README timed).
      base.h_term = rl::HTermParameters::paper_literal();
      base.h_term.enabled = false;
      // The run's keys (steps, evaluations) and the environment's (env_*) are not DDPG's.
      rl::apply_config(base, rl::read_config(std::string(KSPIN_SOURCE_DIR) + "/bench/configs/" + config),
                       [](std::string_view key) { return rl::is_run_parameter(key) || key.substr(0, 4) == "env_"; });
      for (const bool h_term : {false, true}) {
        rl::DdpgParameters p = base;
        p.h_term.enabled = h_term;
        p.warmup_steps = 1000;
        p.steps_per_iteration = 1000 + std::min<Index>(1000, o.updates);
        rl::DdpgTrainer<MujocoParameters, float> trainer = rl::make_ddpg_trainer<float>(env, p, o.seed);
        rl::train_iteration(trainer);  // replay and D2 hold data, the optimizers are warm
        double best_s = 1e300;
        for (int repeat = 0; repeat < o.repeats; ++repeat) {
          const WallClock::time_point start = WallClock::now();
          for (Index u = 0; u < o.updates; ++u) rl::ddpg_update(trainer);
          best_s = std::min(best_s, seconds(WallClock::now() - start));
        }
        const double per_update_s = best_s / static_cast<double>(o.updates);
        std::printf("| %s | %s | %s / %s | %ld | %s | %s | %.3f | %.2f | %.2f |\n", env.name.c_str(), config.c_str(),
                    join(p.actor_hidden).c_str(), join(p.critic_hidden).c_str(), static_cast<long>(p.batch_size),
                    p.use_per ? "yes" : "no", h_term ? "yes" : "no", 1e3 * per_update_s, 3e5 * per_update_s / 3600,
                    1e6 * per_update_s / 3600);
        std::fflush(stdout);
      }
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return kspin::cli::parse_and_run("mujoco_speed", usage, [&] { return parse(argc, argv); },
                                   [](const Options& o) { return o.ddpg ? run_ddpg_table(o) : run_table(o); });
}
