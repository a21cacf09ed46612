// kspin-maxcut: Max-Cut of a graph file with K-spin replicas and Breakout Local Search, and QUBO
// problems through the same solver (kspin/maxcut/qubo.hpp).
//   kspin-maxcut FILE [options]              solve, print progress and the final cut (objective)
//   kspin-maxcut FILE --evaluate SOLUTION    recount the cut of a partition (objective of a 0/1 file)
//   mpirun -n R kspin-maxcut FILE [options]  a portfolio of R x --threads searches (built with
//                                            MPI) that exchange their best partition every
//                                            --exchange-every seconds; rank 0 prints and writes
//                                            the best
#include <kspin/core/cli.hpp>
#include <kspin/core/interrupt.hpp>
#include <kspin/core/mpi.hpp>
#include <kspin/maxcut/maxcut.hpp>

#include <kspin/core/clock.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace mc = kspin::maxcut;

const char* const usage =
    "usage: kspin-maxcut FILE [options]\n"
    "       kspin-maxcut FILE --evaluate SOLUTION\n"
    "       kspin-maxcut --palubeckis NAME|N:DENSITY:SEED [options]\n"
    "  FILE                 a graph (Gset format: \"n m\", then \"i j w\", 1-based) or a QUBO, as --format says\n"
    "  --format F           graphs: gset (the default), edges0 or edges1 (lines \"i j [w]\", 0- or 1-based ids);\n"
    "                       QUBOs: orlib (Beasley's OR-Library), mqlib, qubo (qbsolv's; the default for a\n"
    "                       .qubo file) or coo (dimod's); see include/kspin/maxcut/qubo_io.hpp\n"
    "  --problem N          the problem of an OR-Library file, 1-based (default 1)\n"
    "  --palubeckis P       instead of FILE: a QUBO of Palubeckis's generator (maximized), one of the\n"
    "                       published p3000.1 .. p7000.3, or N:DENSITY:SEED (density in percent)\n"
    "  --write-problem OUT  write the QUBO in MQLib's format (1-based \"i j q\", x'Qx) before solving\n"
    "  --sense S            min or max: the QUBO's sense (default: the format's; orlib, mqlib max; qubo, coo min)\n"
    "  --time-limit S       wall-clock seconds (default 10); the best cut so far is returned, also on\n"
    "                       Ctrl-C (SIGINT or SIGTERM; status interrupted; a second one ends it at once)\n"
    "  --seed N             seed of every random choice (default 1)\n"
    "  --replicas K         K-spin replicas per trial, 1..4096 (default 8; 1 = no replica coupling)\n"
    "  --threads T          independent searches in parallel, 1..1024 (default 1)\n"
    "  --exchange-every S   under mpirun: every S seconds the ranks' best partition joins every\n"
    "                       rank's elite pool (default 5; 0 = independent ranks; off by default\n"
    "                       with --move-limit or --trial-limit, whose results it would make depend on timing)\n"
    "  --solution OUT       write the best partition, one -1/1 per line in vertex order (a QUBO: one 0/1\n"
    "                       per line in variable order)\n"
    "  --json               print one final JSON line (progress goes to stderr)\n"
    "  --quiet              no progress lines\n"
    "ablations and budgets:\n"
    "  --polish P           none (relaxed replicas only), local (+1-flip local search), tabu (default)\n"
    "  --start S            auto (default: kspin, random on the dense path), kspin or random: where\n"
    "                       the partitions come from\n"
    "  --move-limit N       flips of the tabu phase per thread (deterministic budget; 0 = none)\n"
    "  --trial-limit N      trials per thread for --polish none/local (0 = until the time limit)\n"
    "  --initial-trials N   trials before the tabu phase, per thread (default 4)\n"
    "  --batch N            K-spin trials per engine call, as N disjoint copies of the graph (default 4)\n"
    "  --steps N            Adam steps per trial (default 200)\n"
    "  --gamma G            gamma of the replica coupling, in (0, 1] (default 0.9)\n"
    "  --no-reduce          search the whole graph (default: the kernel without degree <= 2 vertices)\n"
    "  --path P             auto (default), sparse or dense: the search's data structure (dense: an\n"
    "                       n x n matrix, O(n) per flip; auto takes it from 40% of the pairs as edges)\n"
    "  --no-dense-integer   the dense path keeps integer weights as floats too (default: an int8/16/32\n"
    "                       matrix and 8-lane integer kernels; the same moves either way)\n"
    "  --restart-after N    end a tabu run after N local optima without a new best; the next starts\n"
    "                       from a crossover of the elite pool (default 100000; 0 = one run)\n"
    "  --restart-after-min N  draw each run's limit log-uniformly from [N, --restart-after]\n"
    "                       (default 20000; 0 = always --restart-after)\n"
    "  --pool N             elite pool size, >= 2 (default 10)\n"
    "Breakout Local Search, on both search paths (see include/kspin/maxcut/search.hpp):\n"
    "  --bls-paper          the settings of Benlic & Hao 2013 (set before the options below)\n"
    "  --jump F             initial jump L0 as a fraction of n (default 0.01)\n"
    "  --max-jump F         strong-perturbation jump Lmax as a fraction of n (default 0.1)\n"
    "  --stagnation N       T: non-improving local optima before a strong perturbation (default 1000)\n"
    "  --directed P         P0: least probability of a directed perturbation (default 0.8)\n"
    "  --tenure F           largest tabu tenure as a fraction of n (default 0.15; 0.08 on the dense path)\n"
    "  --min-tenure F       lower end of the log-uniform tenure portfolio (default 0.01; 0 = fixed)\n"
    "  --tabu-descent-below N  the descent respects the tabu list on kernels of fewer than N vertices\n"
    "                       only (default 10000; 0 = never, as in Benlic & Hao)\n";

struct Options {
  std::string file;
  std::string palubeckis;  // a generated QUBO instead of a file
  std::string write_problem_path;
  std::string format;  // empty: by the file's extension
  kspin::Index problem = 1;
  std::string sense;   // empty: the format's
  std::string solution_path;
  std::string evaluate_path;
  bool json = false;
  bool quiet = false;
  double exchange_every_s = -1;  // < 0: the default (5, or 0 with a deterministic budget)
  mc::MaxCutSolverParameters solver;
};

bool is_qubo_format(const std::string& format) {
  return format == "orlib" || format == "mqlib" || format == "qubo" || format == "coo" || format == "palubeckis";
}

using kspin::cli::bad_argument;
using kspin::cli::parse_integer;
using kspin::cli::parse_real;

Options parse(int argc, char** argv) {
  Options o;
  kspin::cli::ArgumentCursor arguments(argc, argv);
  while (!arguments.done()) {
    const std::string flag = arguments.next();
    kspin::cli::exit_with_usage_on_help(flag, usage);
    if (flag == "--json") { o.json = true; continue; }
    if (flag == "--quiet") { o.quiet = true; continue; }
    if (flag == "--bls-paper") {
      o.solver.breakout = o.solver.dense_breakout = mc::BreakoutParameters::benlic_hao_2013();
      continue;
    }
    if (flag == "--no-reduce") { o.solver.reduce = false; continue; }
    if (flag == "--no-dense-integer") { o.solver.dense_integer = false; continue; }
    if (!kspin::cli::ArgumentCursor::is_flag(flag)) {
      if (!o.file.empty()) bad_argument("more than one graph file: '" + o.file + "' and '" + flag + "'");
      o.file = flag;
      continue;
    }
    const std::string value = arguments.value_of(flag);
    mc::MaxCutSolverParameters& s = o.solver;
    // A Breakout Local Search option sets the tabu phase of both search paths.
    const auto both_paths = [&s](auto&& set) {
      set(s.breakout);
      set(s.dense_breakout);
    };
    if (flag == "--format") {
      if (value != "gset" && value != "edges0" && value != "edges1" && !is_qubo_format(value))
        bad_argument("--format must be gset, edges0, edges1, orlib, mqlib, qubo or coo, got '" + value + "'");
      o.format = value;
    } else if (flag == "--palubeckis") {
      o.palubeckis = value;
    } else if (flag == "--write-problem") {
      o.write_problem_path = value;
    } else if (flag == "--path") {
      if (value == "auto") s.path = mc::SearchPath::automatic;
      else if (value == "sparse") s.path = mc::SearchPath::sparse;
      else if (value == "dense") s.path = mc::SearchPath::dense;
      else bad_argument("--path must be auto, sparse or dense, got '" + value + "'");
    } else if (flag == "--exchange-every") {
      o.exchange_every_s = parse_real(flag, value, 0.0, 1e7);
    } else if (flag == "--problem") {
      o.problem = static_cast<kspin::Index>(parse_integer(flag, value, 1, 1000000));
    } else if (flag == "--sense") {
      if (value != "min" && value != "max") bad_argument("--sense must be min or max, got '" + value + "'");
      o.sense = value;
    } else if (flag == "--time-limit") {
      s.budget.time_limit_s = parse_real(flag, value, 1e-3, 1e7);
    } else if (flag == "--seed") {
      s.budget.seed = kspin::cli::parse_seed(flag, value);
    } else if (flag == "--replicas") {
      s.relaxation.replicas = static_cast<kspin::Index>(parse_integer(flag, value, 1, 4096));
    } else if (flag == "--threads") {
      s.budget.threads = static_cast<int>(parse_integer(flag, value, 1, 1024));
    } else if (flag == "--solution") {
      o.solution_path = value;
    } else if (flag == "--evaluate") {
      o.evaluate_path = value;
    } else if (flag == "--polish") {
      if (value == "none") s.polish = mc::PolishKind::none;
      else if (value == "local") s.polish = mc::PolishKind::local_search;
      else if (value == "tabu") s.polish = mc::PolishKind::tabu;
      else bad_argument("--polish must be none, local or tabu, got '" + value + "'");
    } else if (flag == "--start") {
      if (value == "auto") s.start = mc::StartKind::automatic;
      else if (value == "kspin") s.start = mc::StartKind::kspin;
      else if (value == "random") s.start = mc::StartKind::random;
      else bad_argument("--start must be auto, kspin or random, got '" + value + "'");
    } else if (flag == "--move-limit") {
      s.move_limit = parse_integer(flag, value, 0, std::numeric_limits<long long>::max());
    } else if (flag == "--trial-limit") {
      s.budget.trial_limit = parse_integer(flag, value, 0, std::numeric_limits<long long>::max());
    } else if (flag == "--initial-trials") {
      s.initial_trials = static_cast<kspin::Index>(parse_integer(flag, value, 1, 1000000));
    } else if (flag == "--batch") {
      s.relaxation.batch = static_cast<kspin::Index>(parse_integer(flag, value, 1, 65536));
    } else if (flag == "--steps") {
      s.relaxation.steps = static_cast<kspin::Index>(parse_integer(flag, value, 1, 1000000));
    } else if (flag == "--gamma") {
      s.relaxation.gamma = parse_real(flag, value, 1e-12, 1.0);
    } else if (flag == "--jump") {
      const auto parsed = parse_real(flag, value, 1e-9, 1.0);
      both_paths([&](mc::BreakoutParameters& b) { b.initial_jump_fraction = parsed; });
    } else if (flag == "--max-jump") {
      const auto parsed = parse_real(flag, value, 1e-9, 1.0);
      both_paths([&](mc::BreakoutParameters& b) { b.max_jump_fraction = parsed; });
    } else if (flag == "--stagnation") {
      const auto parsed = static_cast<kspin::Index>(parse_integer(flag, value, 1, 1LL << 40));
      both_paths([&](mc::BreakoutParameters& b) { b.stagnation_limit = parsed; });
    } else if (flag == "--directed") {
      const auto parsed = parse_real(flag, value, 0.0, 1.0);
      both_paths([&](mc::BreakoutParameters& b) { b.min_directed_probability = parsed; });
    } else if (flag == "--restart-after") {
      s.restart_after = parse_integer(flag, value, 0, std::numeric_limits<long long>::max());
    } else if (flag == "--restart-after-min") {
      s.restart_after_min = parse_integer(flag, value, 0, std::numeric_limits<long long>::max());
    } else if (flag == "--pool") {
      s.pool_size = static_cast<kspin::Index>(parse_integer(flag, value, 2, 1000000));
    } else if (flag == "--min-tenure") {
      const auto parsed = parse_real(flag, value, 0.0, 1.0);
      both_paths([&](mc::BreakoutParameters& b) { b.min_tenure_fraction = parsed; });
    } else if (flag == "--tabu-descent-below") {
      const auto parsed = static_cast<kspin::Index>(parse_integer(flag, value, 0, 1LL << 40));
      both_paths([&](mc::BreakoutParameters& b) { b.tabu_descent_below_vertices = parsed; });
    } else if (flag == "--tenure") {
      const auto parsed = parse_real(flag, value, 0.0, 1.0);
      both_paths([&](mc::BreakoutParameters& b) { b.max_tabu_tenure_fraction = parsed; });
    } else {
      bad_argument("unknown option " + flag + " (see --help)");
    }
  }
  if (o.exchange_every_s < 0)
    o.exchange_every_s = o.solver.move_limit > 0 || o.solver.budget.trial_limit > 0 ? 0.0 : 5.0;
  if (!o.palubeckis.empty()) {
    if (!o.file.empty()) bad_argument("--palubeckis replaces FILE; both were given ('" + o.file + "')");
    if (!o.format.empty()) bad_argument("--palubeckis generates its problem: --format does not apply");
    o.format = "palubeckis";
    if (!o.sense.empty()) bad_argument("--sense does not apply to --palubeckis (its problems are maximized)");
    if (o.problem != 1) bad_argument("--problem applies to --format orlib only");
    return o;
  }
  if (o.file.empty()) bad_argument("no graph file given");
  if (o.format.empty()) o.format = std::filesystem::path(o.file).extension() == ".qubo" ? "qubo" : "gset";
  if (!o.write_problem_path.empty() && !is_qubo_format(o.format))
    bad_argument("--write-problem applies to QUBOs only (--format " + o.format + ")");
  if (!is_qubo_format(o.format) && !o.sense.empty()) bad_argument("--sense applies to QUBO formats only (--format " + o.format + ")");
  if (o.format != "orlib" && o.problem != 1) bad_argument("--problem applies to --format orlib only");
  return o;
}

std::string number(double value) {
  std::ostringstream out;
  out << std::setprecision(std::abs(value) == std::floor(std::abs(value)) ? 17 : 10) << value;
  return out.str();
}

// Prints every new best cut (solve_max_cut calls on_step one call at a time).
struct Progress {
  std::ostream* out;
  void on_step(const mc::MaxCutProgress& progress) {
    if (out) *out << "best cut " << number(progress.cut) << " at " << std::fixed << std::setprecision(3)
                  << progress.elapsed_s << " s" << std::defaultfloat << std::endl;
  }
};

// --evaluate's answer: `line` (the instance) with `name` added, or "name value".
int print_evaluation(const Options& o, kspin::json::JsonObject line, const char* name, double value) {
  if (o.json) {
    line.add(name, value);
    std::cout << line.str() << '\n';
  } else {
    std::cout << name << ' ' << number(value) << '\n';
  }
  return 0;
}

// Progress lines go to stdout, or to stderr when stdout carries the JSON line; none with --quiet
// or on MPI ranks other than 0.
std::ostream* progress_stream_of(const Options& o) {
  if (o.quiet || kspin::mpi::session().rank != 0) return nullptr;
  return o.json ? &std::cerr : &std::cout;
}

// The solver's parameters for this process: under MPI, rank r runs searches r T .. r T + T - 1 of
// the job's portfolio (T = --threads), so that the job's best is the best of R T searches run
// one by one on their seed streams.
mc::MaxCutSolverParameters rank_parameters(const Options& o) {
  mc::MaxCutSolverParameters parameters = o.solver;
  parameters.first_search = kspin::mpi::session().rank * parameters.budget.threads;
  parameters.validate();
  return parameters;
}

// Every rank ends with the result of the rank whose `score` is largest (ties to the lowest rank,
// as ties within a rank go to the lowest search): its solution, value, time to best and status;
// moves and trials are summed over the ranks. Nothing changes in a single process.
template <class Value>
void take_the_best_rank(double score, std::vector<Value>& solution, double& value, double& time_to_best_s,
                        kspin::Status& status, std::int64_t& moves, std::int64_t& trials) {
  if (kspin::mpi::session().size == 1) return;
  const int owner = kspin::mpi::rank_of_largest(score);
  kspin::mpi::broadcast(solution, owner);
  std::vector<double> numbers{value, time_to_best_s, static_cast<double>(static_cast<int>(status))};
  kspin::mpi::broadcast(numbers, owner);
  value = numbers[0];
  time_to_best_s = numbers[1];
  status = static_cast<kspin::Status>(static_cast<int>(numbers[2]));
  moves = kspin::mpi::sum(moves);
  trials = kspin::mpi::sum(trials);
}

// Hands the solver the mailbox that the ranks' exchange fills (kspin/maxcut/elite.hpp).
struct ExchangeHook {
  mc::EliteExchange* box;
  mc::EliteExchange& elite_exchange() { return *box; }
};

// What the exchange between the ranks did.
struct ExchangeReport {
  std::int64_t rounds = 0;      // exchanges (every rank took part in each)
  std::int64_t deliveries = 0;  // partitions this rank received from another
};

// Runs `solve` (which gives the solver an ExchangeHook on `box`). Under MPI with several ranks and
// interval_s > 0, it runs on a thread of its own while this, the main, thread (the only one that
// calls MPI) exchanges every interval_s seconds: the rank with the largest posted cut (the lowest
// on ties) broadcasts its partition, which every other rank delivers to its searches. The rounds
// go on until no rank's solve is running, each rank taking part in every one (a rank whose solve
// has ended answers with its final best, at once and then on its own clock).
template <class Solve> auto solve_exchanging(double interval_s, mc::EliteExchange& box, ExchangeReport& report,
                                             Solve&& solve) -> decltype(solve()) {
  const kspin::mpi::Session& session = kspin::mpi::session();
  if (!(interval_s > 0) || session.size == 1) return solve();
  std::atomic<bool> done{false};
  std::optional<decltype(solve())> result;
  std::exception_ptr error;
  std::thread searcher([&] {
    try {
      result.emplace(solve());
    } catch (...) {
      error = std::current_exception();
    }
    done = true;
  });
  const kspin::Stopwatch clock;
  bool reported_done = false;
  for (std::int64_t round = 1;; ++round) {
    while (clock.elapsed_s() < static_cast<double>(round) * interval_s && !(done && !reported_done))
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const bool running = !done;
    reported_done = !running;
    double cut = -std::numeric_limits<double>::infinity();
    mc::Spins spins;
    box.best_posted(cut, spins);
    const int owner = kspin::mpi::rank_of_largest(cut);
    std::vector<std::int64_t> size{static_cast<std::int64_t>(spins.size())};
    kspin::mpi::broadcast(size, owner);
    if (size[0] > 0) {
      spins.resize(static_cast<std::size_t>(size[0]));
      kspin::mpi::broadcast(spins, owner);
      if (owner != session.rank) {
        box.deliver(spins);
        ++report.deliveries;
      }
    }
    ++report.rounds;
    if (kspin::mpi::sum(running ? 1 : 0) == 0) break;
  }
  searcher.join();
  if (error) std::rethrow_exception(error);
  return std::move(*result);
}

struct QuboProgressPrinter {
  std::ostream* out;
  void on_step(const mc::QuboProgress& progress) {
    if (out) *out << "best objective " << number(progress.objective) << " at " << std::fixed << std::setprecision(3)
                  << progress.elapsed_s << " s" << std::defaultfloat << std::endl;
  }
};

mc::QuboFormat qubo_format(const std::string& name) {
  if (name == "orlib") return mc::QuboFormat::orlib;
  if (name == "mqlib") return mc::QuboFormat::mqlib;
  if (name == "coo") return mc::QuboFormat::coo;
  return mc::QuboFormat::qbsolv;
}

// --palubeckis: a published instance by name, or N:DENSITY:SEED.
mc::PalubeckisInstance palubeckis_instance(const std::string& spec) {
  if (const auto published = mc::find_palubeckis_instance(spec)) return *published;
  mc::PalubeckisInstance instance;
  std::istringstream in(spec);
  std::string n, density, seed, rest;
  if (!std::getline(in, n, ':') || !std::getline(in, density, ':') || !std::getline(in, seed, ':') ||
      std::getline(in, rest))
    bad_argument("--palubeckis must be a published instance (p3000.1 .. p7000.3) or N:DENSITY:SEED, got '" + spec + "'");
  instance.name = "palubeckis";
  instance.parameters.variable_count = static_cast<kspin::Index>(parse_integer("--palubeckis N", n, 1, 100000));
  instance.parameters.density_percent = static_cast<int>(parse_integer("--palubeckis DENSITY", density, 0, 100));
  instance.parameters.seed = parse_integer("--palubeckis SEED", seed, 1, 2147483646);
  instance.best_known = std::numeric_limits<double>::quiet_NaN();
  return instance;
}

int run_qubo(const Options& o) {
  mc::Qubo qubo;
  std::string instance;
  double best_known = std::numeric_limits<double>::quiet_NaN();
  if (o.format == "palubeckis") {
    const mc::PalubeckisInstance generated = palubeckis_instance(o.palubeckis);
    qubo = mc::palubeckis_qubo(generated.parameters);
    instance = generated.name == "palubeckis" ? "palubeckis:" + o.palubeckis : std::string(generated.name);
    best_known = generated.best_known;
  } else {
    qubo = mc::read_qubo(o.file, mc::QuboReadOptions{qubo_format(o.format), o.problem});
    instance = std::filesystem::path(o.file).stem().string();
  }
  if (!o.sense.empty()) qubo.sense = o.sense == "min" ? mc::Sense::minimize : mc::Sense::maximize;
  if (o.format == "orlib") instance += "#" + std::to_string(o.problem);
  if (!o.write_problem_path.empty() && kspin::mpi::session().rank == 0)
    mc::write_qubo_file(o.write_problem_path, qubo, mc::QuboFormat::mqlib);
  kspin::json::JsonObject line;
  line.add("instance", instance).add("format", o.format).add("n", qubo.variable_count)
      .add("couplings", qubo.couplings.size()).add("sense", mc::to_string(qubo.sense));
  if (!std::isnan(best_known)) line.add("best_known", best_known);
  if (!o.evaluate_path.empty())
    return print_evaluation(o, line, "objective",
                            mc::qubo_objective(qubo, mc::read_assignment(o.evaluate_path, qubo.variable_count)));
  const mc::MaxCutSolverParameters parameters = rank_parameters(o);
  std::ostream* progress_stream = progress_stream_of(o);
  if (progress_stream)
    *progress_stream << instance << ": QUBO, n = " << qubo.variable_count << ", " << qubo.couplings.size()
                      << " couplings, " << mc::to_string(qubo.sense) << ", time limit " << o.solver.budget.time_limit_s
                      << " s, seed " << o.solver.budget.seed << ", threads " << o.solver.budget.threads << std::endl;
  kspin::install_interrupt_handler();  // Ctrl-C: the best so far, status interrupted
  mc::EliteExchange box;
  ExchangeReport exchange;
  mc::QuboResult result = solve_exchanging(o.exchange_every_s, box, exchange, [&] {
    return mc::solve_qubo(qubo, parameters, QuboProgressPrinter{progress_stream}, ExchangeHook{&box});
  });
  take_the_best_rank(result.search.cut, result.x, result.objective, result.time_to_best_s, result.search.status,
                     result.search.moves, result.search.trials);
  if (kspin::mpi::session().rank != 0) return 0;
  if (!o.solution_path.empty()) mc::write_assignment_file(o.solution_path, result.x);
  if (o.json) {
    line.add("objective", result.objective).add("time_s", result.time_s).add("time_to_best_s", result.time_to_best_s)
        .add("seed", o.solver.budget.seed).add("replicas", o.solver.relaxation.replicas)
        .add("threads", o.solver.budget.threads).add("ranks", kspin::mpi::session().size)
        .add("moves", result.search.moves).add("trials", result.search.trials)
        .add("path", result.search.dense ? "dense" : "sparse").add("dense_integer", result.search.dense_integer)
        .add("start", mc::to_string(result.search.start))
        .add("exchanges", exchange.rounds).add("status", kspin::to_string(result.search.status))
        .add("interrupted", result.search.status == kspin::Status::interrupted);
    std::cout << line.str() << std::endl;
  } else {
    std::cout << "objective " << number(result.objective) << " (" << mc::to_string(qubo.sense) << "; best found at "
              << std::fixed << std::setprecision(3) << result.time_to_best_s << " s of " << result.time_s << " s; "
              << result.search.trials << " trials, " << result.search.moves << " tabu moves; "
              << kspin::to_string(result.search.status) << ")" << std::endl;
  }
  return kspin::cli::exit_code_of(result.search.status);  // 130 / 143 after Ctrl-C / SIGTERM
}

int run(const Options& o) {
  if (is_qubo_format(o.format)) return run_qubo(o);
  mc::GraphReadOptions read;
  if (o.format != "gset") {
    read.format = mc::GraphFormat::edge_list;
    read.index_base = o.format == "edges0" ? 0 : 1;
  }
  const mc::Graph graph = mc::read_graph(o.file, read);
  const std::string instance = std::filesystem::path(o.file).stem().string();
  if (!o.evaluate_path.empty()) {
    kspin::json::JsonObject line;
    line.add("instance", instance).add("n", graph.vertex_count).add("m", graph.edges.size());
    return print_evaluation(o, line, "cut", mc::cut_value(graph, mc::read_partition(o.evaluate_path, graph.vertex_count)));
  }
  const mc::MaxCutSolverParameters parameters = rank_parameters(o);
  std::ostream* progress_stream = progress_stream_of(o);
  if (progress_stream)
    *progress_stream << instance << ": n = " << graph.vertex_count << ", m = " << graph.edges.size()
                      << ", time limit " << o.solver.budget.time_limit_s << " s, seed " << o.solver.budget.seed << ", K = "
                      << o.solver.relaxation.replicas << ", polish " << mc::to_string(o.solver.polish) << ", start "
                      << mc::to_string(o.solver.start) << ", threads " << o.solver.budget.threads << std::endl;
  Progress progress{progress_stream};
  kspin::install_interrupt_handler();  // Ctrl-C: the best so far, status interrupted
  mc::EliteExchange box;
  ExchangeReport exchange;
  mc::MaxCutResult result = solve_exchanging(o.exchange_every_s, box, exchange, [&] {
    return mc::solve_max_cut(graph, parameters, progress, ExchangeHook{&box});
  });
  take_the_best_rank(result.cut, result.spins, result.cut, result.time_to_best_s, result.status, result.moves,
                     result.trials);
  if (kspin::mpi::session().rank != 0) return 0;
  if (!o.solution_path.empty()) mc::write_partition_file(o.solution_path, result.spins);
  if (o.json) {
    kspin::json::JsonObject line;
    line.add("instance", instance).add("n", graph.vertex_count).add("m", graph.edges.size()).add("cut", result.cut)
        .add("time_s", result.time_s).add("time_to_best_s", result.time_to_best_s).add("seed", o.solver.budget.seed)
        .add("replicas", o.solver.relaxation.replicas).add("threads", o.solver.budget.threads)
        .add("ranks", kspin::mpi::session().size)
        .add("polish", mc::to_string(o.solver.polish)).add("start", mc::to_string(result.start))
        .add("moves", result.moves).add("trials", result.trials).add("kernel_n", result.kernel_vertices)
        .add("kernel_m", result.kernel_edges).add("tabu_descent", result.tabu_descent)
        .add("path", result.dense ? "dense" : "sparse").add("dense_integer", result.dense_integer)
        .add("exchanges", exchange.rounds)
        .add("status", kspin::to_string(result.status))
        .add("interrupted", result.status == kspin::Status::interrupted);
    std::cout << line.str() << std::endl;
  } else {
    std::cout << "cut " << number(result.cut) << " (best found at " << std::fixed << std::setprecision(3)
              << result.time_to_best_s << " s of " << result.time_s << " s; " << result.trials << " trials, "
              << result.moves << " tabu moves; " << kspin::to_string(result.status) << ")" << std::endl;
  }
  return kspin::cli::exit_code_of(result.status);  // 130 / 143 after Ctrl-C / SIGTERM
}

}  // namespace

// Exit codes (kspin/core/cli.hpp): 0 success, 1 a file that cannot be opened, read or written,
// 2 bad input (a bad option, a malformed graph or partition file), 130 / 143 a SIGINT / SIGTERM
// ended the search (the best cut so far was written, "interrupted": true; a second signal ends
// the program at once). The usage follows only a bad option.
int main(int argc, char** argv) {
  return kspin::mpi::finish(kspin::cli::parse_and_run("kspin-maxcut", usage, [&] { return parse(argc, argv); }, run));
}
