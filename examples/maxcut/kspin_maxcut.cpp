// kspin-maxcut: Max-Cut of a graph file with K-spin replicas and Breakout Local Search.
//   kspin-maxcut FILE [options]              solve, print progress and the final cut
//   kspin-maxcut FILE --evaluate PARTITION   recount the cut of a partition file
#include <kspin/core/cli.hpp>
#include <kspin/maxcut/maxcut.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>

namespace {

namespace mc = kspin::maxcut;

const char* const usage =
    "usage: kspin-maxcut FILE [options]\n"
    "       kspin-maxcut FILE --evaluate PARTITION\n"
    "  FILE                 graph: Gset format (\"n m\", then \"i j w\", 1-based) unless --format says otherwise\n"
    "  --format F           gset (default), edges0 or edges1 (lines \"i j [w]\", 0- or 1-based ids)\n"
    "  --time-limit S       wall-clock seconds (default 10); the best cut so far is returned\n"
    "  --seed N             seed of every random choice (default 1)\n"
    "  --replicas K         K-spin replicas per trial, 1..4096 (default 8; 1 = no replica coupling)\n"
    "  --threads T          independent searches in parallel, 1..1024 (default 1)\n"
    "  --solution OUT       write the best partition, one -1/1 per line in vertex order\n"
    "  --json               print one final JSON line (progress goes to stderr)\n"
    "  --quiet              no progress lines\n"
    "ablations and budgets:\n"
    "  --polish P           none (relaxed replicas only), local (+1-flip local search), tabu (default)\n"
    "  --start S            kspin (default) or random: where the partitions come from\n"
    "  --move-limit N       flips of the tabu phase per thread (deterministic budget; 0 = none)\n"
    "  --trial-limit N      trials per thread for --polish none/local (0 = until the time limit)\n"
    "  --initial-trials N   trials before the tabu phase, per thread (default 4)\n"
    "  --batch N            K-spin trials per engine call, as N disjoint copies of the graph (default 4)\n"
    "  --steps N            Adam steps per trial (default 200)\n"
    "  --gamma G            gamma of the replica coupling, in (0, 1] (default 0.9)\n"
    "  --no-reduce          search the whole graph (default: the kernel without degree <= 2 vertices)\n"
    "  --restart-after N    end a tabu run after N local optima without a new best; the next starts\n"
    "                       from a crossover of the elite pool (default 100000; 0 = one run)\n"
    "  --restart-after-min N  draw each run's limit log-uniformly from [N, --restart-after]\n"
    "                       (default 20000; 0 = always --restart-after)\n"
    "  --pool N             elite pool size, >= 2 (default 10)\n"
    "Breakout Local Search (see include/kspin/maxcut/search.hpp):\n"
    "  --bls-paper          the settings of Benlic & Hao 2013 (set before the options below)\n"
    "  --jump F             initial jump L0 as a fraction of n (default 0.01)\n"
    "  --max-jump F         strong-perturbation jump Lmax as a fraction of n (default 0.1)\n"
    "  --stagnation N       T: non-improving local optima before a strong perturbation (default 1000)\n"
    "  --directed P         P0: least probability of a directed perturbation (default 0.8)\n"
    "  --tenure F           largest tabu tenure as a fraction of n (default 0.15)\n"
    "  --min-tenure F       lower end of the log-uniform tenure portfolio (default 0.01; 0 = fixed)\n"
    "  --tabu-descent-below N  the descent respects the tabu list on kernels of fewer than N vertices\n"
    "                       only (default 10000; 0 = never, as in Benlic & Hao)\n";

struct Options {
  std::string file;
  std::string format = "gset";
  std::string solution_path;
  std::string evaluate_path;
  bool json = false;
  bool quiet = false;
  mc::MaxCutSolverParameters solver;
};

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
    if (flag == "--bls-paper") { o.solver.breakout = mc::BreakoutParameters::benlic_hao_2013(); continue; }
    if (flag == "--no-reduce") { o.solver.reduce = false; continue; }
    if (!kspin::cli::ArgumentCursor::is_flag(flag)) {
      if (!o.file.empty()) bad_argument("more than one graph file: '" + o.file + "' and '" + flag + "'");
      o.file = flag;
      continue;
    }
    const std::string value = arguments.value_of(flag);
    mc::MaxCutSolverParameters& s = o.solver;
    if (flag == "--format") {
      if (value != "gset" && value != "edges0" && value != "edges1") bad_argument("--format must be gset, edges0 or edges1, got '" + value + "'");
      o.format = value;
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
      if (value == "kspin") s.start = mc::StartKind::kspin;
      else if (value == "random") s.start = mc::StartKind::random;
      else bad_argument("--start must be kspin or random, got '" + value + "'");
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
      s.breakout.initial_jump_fraction = parse_real(flag, value, 1e-9, 1.0);
    } else if (flag == "--max-jump") {
      s.breakout.max_jump_fraction = parse_real(flag, value, 1e-9, 1.0);
    } else if (flag == "--stagnation") {
      s.breakout.stagnation_limit = static_cast<kspin::Index>(parse_integer(flag, value, 1, 1LL << 40));
    } else if (flag == "--directed") {
      s.breakout.min_directed_probability = parse_real(flag, value, 0.0, 1.0);
    } else if (flag == "--restart-after") {
      s.restart_after = parse_integer(flag, value, 0, std::numeric_limits<long long>::max());
    } else if (flag == "--restart-after-min") {
      s.restart_after_min = parse_integer(flag, value, 0, std::numeric_limits<long long>::max());
    } else if (flag == "--pool") {
      s.pool_size = static_cast<kspin::Index>(parse_integer(flag, value, 2, 1000000));
    } else if (flag == "--min-tenure") {
      s.breakout.min_tenure_fraction = parse_real(flag, value, 0.0, 1.0);
    } else if (flag == "--tabu-descent-below") {
      s.breakout.tabu_descent_below_vertices = static_cast<kspin::Index>(parse_integer(flag, value, 0, 1LL << 40));
    } else if (flag == "--tenure") {
      s.breakout.max_tabu_tenure_fraction = parse_real(flag, value, 0.0, 1.0);
    } else {
      bad_argument("unknown option " + flag + " (see --help)");
    }
  }
  if (o.file.empty()) bad_argument("no graph file given");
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

int run(const Options& o) {
  mc::GraphReadOptions read;
  if (o.format != "gset") {
    read.format = mc::GraphFormat::edge_list;
    read.index_base = o.format == "edges0" ? 0 : 1;
  }
  const mc::Graph graph = mc::read_graph(o.file, read);
  const std::string instance = std::filesystem::path(o.file).stem().string();
  if (!o.evaluate_path.empty()) {
    const mc::Spins spins = mc::read_partition(o.evaluate_path, graph.vertex_count);
    const double cut = mc::cut_value(graph, spins);
    if (o.json) {
      kspin::json::JsonObject line;
      line.add("instance", instance).add("n", graph.vertex_count).add("m", graph.edges.size()).add("cut", cut);
      std::cout << line.str() << '\n';
    } else {
      std::cout << "cut " << number(cut) << '\n';
    }
    return 0;
  }
  o.solver.validate();
  std::ostream* progress_stream = o.quiet ? nullptr : (o.json ? &std::cerr : &std::cout);
  if (progress_stream)
    *progress_stream << instance << ": n = " << graph.vertex_count << ", m = " << graph.edges.size()
                      << ", time limit " << o.solver.budget.time_limit_s << " s, seed " << o.solver.budget.seed << ", K = "
                      << o.solver.relaxation.replicas << ", polish " << mc::to_string(o.solver.polish) << ", start "
                      << mc::to_string(o.solver.start) << ", threads " << o.solver.budget.threads << std::endl;
  Progress progress{progress_stream};
  const mc::MaxCutResult result = mc::solve_max_cut(graph, o.solver, progress);
  if (!o.solution_path.empty()) mc::write_partition_file(o.solution_path, result.spins);
  if (o.json) {
    kspin::json::JsonObject line;
    line.add("instance", instance).add("n", graph.vertex_count).add("m", graph.edges.size()).add("cut", result.cut)
        .add("time_s", result.time_s).add("time_to_best_s", result.time_to_best_s).add("seed", o.solver.budget.seed)
        .add("replicas", o.solver.relaxation.replicas).add("threads", o.solver.budget.threads)
        .add("polish", mc::to_string(o.solver.polish)).add("start", mc::to_string(o.solver.start))
        .add("moves", result.moves).add("trials", result.trials).add("kernel_n", result.kernel_vertices)
        .add("kernel_m", result.kernel_edges).add("tabu_descent", result.tabu_descent)
        .add("status", kspin::to_string(result.status));
    std::cout << line.str() << std::endl;
  } else {
    std::cout << "cut " << number(result.cut) << " (best found at " << std::fixed << std::setprecision(3)
              << result.time_to_best_s << " s of " << result.time_s << " s; " << result.trials << " trials, "
              << result.moves << " tabu moves; " << kspin::to_string(result.status) << ")" << std::endl;
  }
  return 0;
}

}  // namespace

// Exit codes (kspin/core/cli.hpp): 0 success, 1 a file that cannot be opened, read or written,
// 2 bad input (a bad option, a malformed graph or partition file). The usage follows only a bad
// option.
int main(int argc, char** argv) {
  return kspin::cli::parse_and_run("kspin-maxcut", usage, [&] { return parse(argc, argv); }, run);
}
