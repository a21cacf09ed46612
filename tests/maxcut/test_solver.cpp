// Tests for kspin/maxcut/solver.hpp: optimal cuts against enumeration, the ablations, the
// recounted result, determinism under a move budget, the status, the callback hooks, and bad
// parameters.
#include "maxcut/support.hpp"

#include <catch2/catch.hpp>

#include <limits>
#include <string>
#include <utility>
#include <vector>

using namespace kspin;
using namespace kspin::maxcut;

namespace {
MaxCutSolverParameters deterministic(std::int64_t moves) {
  MaxCutSolverParameters p;
  p.budget.time_limit_s = 1e6;  // never binds: the move budget decides
  p.move_limit = moves;
  p.relaxation.steps = 50;
  p.relaxation.replicas = 4;
  return p;
}
struct Recorder {
  std::vector<double> cuts;
  void on_step(const MaxCutProgress& progress) {
    CHECK(progress.elapsed_s >= 0);
    cuts.push_back(progress.cut);
  }
};
}  // namespace

TEST_CASE("the solver finds the brute-force maximum cut on random graphs (N <= 20)", "[maxcut][solver]") {
  for (const auto weights : {testing::Weights::unit, testing::Weights::small_integers, testing::Weights::reals}) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const Index n = static_cast<Index>(8 + 3 * seed);  // 11, 14, 17, 20
      const Graph graph = testing::random_graph(n, 0.4, seed * 31, weights);
      const double optimum = testing::brute_force_max_cut(graph);
      Recorder recorder;
      const MaxCutResult result = solve_max_cut(graph, deterministic(5000), recorder);
      INFO("n = " << n << ", weights " << static_cast<int>(weights));
      CHECK(result.cut == Approx(optimum).margin(1e-9));
      CHECK(result.cut == Approx(cut_value(graph, result.spins)).margin(1e-12));
      REQUIRE(!recorder.cuts.empty());
      CHECK(recorder.cuts.back() == Approx(result.cut).margin(1e-9));
      CHECK(std::is_sorted(recorder.cuts.begin(), recorder.cuts.end()));
      CHECK(result.status == Status::iteration_limit);  // the move budget, not the clock, ended it
    }
  }
}

TEST_CASE("every ablation returns a valid partition and the cut it claims", "[maxcut][solver]") {
  const Graph graph = testing::random_graph(120, 0.06, 77, testing::Weights::unit);
  double cuts[4] = {0, 0, 0, 0};
  int i = 0;
  for (const PolishKind polish : {PolishKind::none, PolishKind::local_search, PolishKind::tabu}) {
    MaxCutSolverParameters p = deterministic(20000);
    p.polish = polish;
    p.budget.trial_limit = 3;
    const MaxCutResult result = solve_max_cut(graph, p);
    CHECK(result.cut == cut_value(graph, result.spins));
    CHECK(result.trials == 4);  // one batch of relaxation.batch = 4 trials in every case
    CHECK(result.moves == (polish == PolishKind::tabu ? 20000 : 0));
    CHECK(result.status == Status::iteration_limit);
    cuts[i++] = result.cut;
  }
  CHECK(cuts[1] >= cuts[0]);  // the same rounded replicas, then climbed
  CHECK(cuts[2] >= cuts[1]);
  MaxCutSolverParameters p = deterministic(20000);
  p.start = StartKind::random;
  p.relaxation.replicas = 1;
  // Random starts reach the cut of the K-spin starts here: on 120 vertices 20000 tabu moves (~170
  // per vertex) find 328 from each of the random-start seeds 1..9 tried, as from the K-spin start.
  // (The old bound cuts[1] - 5 had no reason behind its 5.)
  CHECK(solve_max_cut(graph, p).cut == cuts[2]);
}

TEST_CASE("same seed same result, on one thread or several", "[maxcut][solver]") {
  const Graph graph = testing::random_graph(150, 0.05, 5, testing::Weights::small_integers);
  MaxCutSolverParameters p = deterministic(30000);
  const MaxCutResult a = solve_max_cut(graph, p), b = solve_max_cut(graph, p);
  CHECK(a.spins == b.spins);
  CHECK(a.cut == b.cut);
  p.budget.threads = 3;
  const MaxCutResult c = solve_max_cut(graph, p), d = solve_max_cut(graph, p);
  CHECK(c.spins == d.spins);
  CHECK(c.moves == 3 * 30000);
  CHECK(c.cut >= a.cut);  // thread 0 is the one-thread search; the others can only add
}

TEST_CASE("a portfolio split over calls (first_search), as MPI ranks split it, is the threads' result", "[maxcut][solver]") {
  const Graph graph = testing::random_graph(120, 0.05, 9, testing::Weights::small_integers);
  MaxCutSolverParameters all = deterministic(3000);
  all.budget.threads = 3;
  const MaxCutResult together = solve_max_cut(graph, all);
  // Searches 0, 1, 2 one by one, the best kept (ties to the lowest search).
  MaxCutResult best;
  for (int search = 0; search < 3; ++search) {
    MaxCutSolverParameters one = deterministic(3000);
    one.first_search = search;
    const MaxCutResult result = solve_max_cut(graph, one);
    if (search == 0 || result.cut > best.cut) best = result;
  }
  CHECK(best.cut == together.cut);
  CHECK(best.spins == together.spins);
}

TEST_CASE("the time limit makes the solver anytime", "[maxcut][solver]") {
  const Graph graph = testing::random_graph(300, 0.03, 6, testing::Weights::unit);
  MaxCutSolverParameters p;
  p.budget.time_limit_s = 0.2;
  const MaxCutResult result = solve_max_cut(graph, p);
  CHECK(result.status == Status::time_limit);
  CHECK(result.time_s < 5);
  CHECK(result.cut == cut_value(graph, result.spins));
  CHECK(result.time_to_best_s <= result.time_s);
}

namespace {
struct EndOnly {
  int calls = 0;
  MaxCutResult seen;
  void on_end(const MaxCutResult& result) {
    ++calls;
    seen = result;
  }
};
struct StopAtFirst {
  std::vector<double> cuts;
  bool on_step(const MaxCutProgress& progress) {
    cuts.push_back(progress.cut);
    return true;
  }
};
struct Journal {
  std::vector<std::string> calls;
  Index vertices = 0;
  double last_cut = -1;
  void on_begin(const Graph& graph) {
    calls.emplace_back("begin");
    vertices = graph.vertex_count;
  }
  void on_step(const MaxCutProgress& progress) {  // void: never stops the solver
    calls.emplace_back("step");
    last_cut = progress.cut;
  }
  void on_end(const MaxCutResult& result) {
    calls.emplace_back("end");
    CHECK(result.cut == last_cut);  // the last improvement reported is the result
  }
};
}  // namespace

TEST_CASE("solver callbacks: on_end alone, a stop from on_step, and the order of the hooks", "[maxcut][solver]") {
  const Graph graph = testing::random_graph(150, 0.05, 5, testing::Weights::small_integers);
  const MaxCutSolverParameters p = deterministic(30000);
  EndOnly end_only;
  const MaxCutResult full = solve_max_cut(graph, p, end_only);
  CHECK(end_only.calls == 1);
  CHECK(end_only.seen.cut == full.cut);
  CHECK(end_only.seen.spins == full.spins);
  CHECK(end_only.seen.status == Status::iteration_limit);

  for (const int threads : {1, 3}) {
    MaxCutSolverParameters q = p;
    q.budget.threads = threads;
    StopAtFirst stopper;
    const MaxCutResult stopped = solve_max_cut(graph, q, stopper);
    INFO("threads = " << threads);
    CHECK(stopped.status == Status::stopped_by_callback);
    REQUIRE(stopper.cuts.size() == 1);  // no on_step after the stop request, on any thread
    CHECK(stopped.cut == stopper.cuts[0]);  // the result is the best at the stop
    CHECK(stopped.cut == cut_value(graph, stopped.spins));
    CHECK(stopped.moves < q.budget.threads * q.move_limit);  // the tabu budget was not spent
    CHECK(stopped.cut <= full.cut);
  }

  Journal journal;
  const MaxCutResult logged = solve_max_cut(graph, p, journal);
  REQUIRE(journal.calls.size() >= 3);
  CHECK(journal.calls.front() == "begin");
  CHECK(journal.calls.back() == "end");
  for (std::size_t i = 1; i + 1 < journal.calls.size(); ++i) CHECK(journal.calls[i] == "step");
  CHECK(journal.vertices == graph.vertex_count);  // on_begin sees the input graph, not the kernel
  CHECK(logged.cut == full.cut);                  // hooks change nothing in a deterministic run
  CHECK(logged.status == Status::iteration_limit);
}

TEST_CASE("the solver handles graphs without edges and rejects bad parameters", "[maxcut][solver]") {
  const MaxCutResult empty = solve_max_cut(Graph{5, {}}, deterministic(10));
  CHECK(empty.cut == 0);
  CHECK(empty.spins.size() == 5);
  CHECK(empty.status == Status::completed);  // the reduction eliminated every vertex
  MaxCutSolverParameters p;
  p.budget.time_limit_s = 0;
  REQUIRE_INVALID(solve_max_cut(Graph{2, {{0, 1, 1.0}}}, p), "MaxCutSolverParameters", "time_limit_s");
  p = {};
  p.budget.time_limit_s = std::numeric_limits<double>::infinity();
  REQUIRE_INVALID(p.validate(), "no budget");
  p.budget.trial_limit = 5;  // the tabu phase ignores trial_limit: still no budget
  REQUIRE_INVALID(p.validate(), "no budget");
  p.polish = PolishKind::local_search;
  p.validate();
  p.budget.trial_limit = 0;
  p.move_limit = 5;  // local search ignores move_limit
  REQUIRE_INVALID(p.validate(), "no budget");
  p = {};
  p.budget.threads = 0;
  REQUIRE_INVALID(p.validate(), "threads");
  p = {};
  p.initial_trials = 0;
  REQUIRE_INVALID(p.validate(), "initial_trials");
  p = {};
  p.first_search = -1;
  REQUIRE_INVALID(p.validate(), "first_search must lie in [0, ");
  p = {};
  p.restart_after_min = p.restart_after + 1;
  REQUIRE_INVALID(p.validate(), "restart_after_min");
  p.restart_after = 0;  // one run: the lower end does not matter
  p.validate();
  p = {};
  p.move_limit = -1;
  REQUIRE_INVALID(p.validate(), "move_limit");
  p = {};
  p.relaxation.replicas = 0;
  REQUIRE_INVALID(p.validate(), "ReplicaRelaxationParameters", "replicas");
  REQUIRE_INVALID(solve_max_cut(Graph{2, {{0, 1, std::nan("")}}}, deterministic(10)), "NaN");
}

TEST_CASE("the result reports the kernel searched and whether its descent was tabu", "[maxcut][solver]") {
  // A 6 x 6 torus with +-1 weights: 4-regular, so nothing is eliminated and the mean degree is 4,
  // below tabu_descent_min_mean_degree: the plain descent.
  Graph torus;
  torus.vertex_count = 36;
  Rng rng(5);
  for (Index r = 0; r < 6; ++r)
    for (Index c = 0; c < 6; ++c) {
      const Index v = 6 * r + c;
      torus.edges.push_back({v, 6 * r + (c + 1) % 6, rng.bernoulli(0.5) ? 1.0 : -1.0});
      torus.edges.push_back({v, 6 * ((r + 1) % 6) + c, rng.bernoulli(0.5) ? 1.0 : -1.0});
    }
  MaxCutResult result = solve_max_cut(torus, deterministic(2000));
  CHECK(result.kernel_vertices == 36);
  CHECK(result.kernel_edges == 72);
  CHECK_FALSE(result.tabu_descent);
  MaxCutSolverParameters always = deterministic(2000);
  always.breakout.tabu_descent_min_mean_degree = 0;
  CHECK(solve_max_cut(torus, always).tabu_descent);
  // A dense random graph keeps the tabu descent; a path is eliminated completely.
  const Graph dense = testing::random_graph(20, 0.5, 3, testing::Weights::unit);
  result = solve_max_cut(dense, deterministic(2000));
  CHECK(result.kernel_vertices == 20);
  CHECK(result.tabu_descent);
  Graph path;
  path.vertex_count = 4;
  path.edges = {{0, 1, 1.0}, {1, 2, 1.0}, {2, 3, 1.0}};
  result = solve_max_cut(path, deterministic(100));
  CHECK(result.kernel_vertices == 0);
  CHECK(result.cut == 3);
  CHECK_FALSE(result.tabu_descent);
}

TEST_CASE("solver: each search's random stream is pinned (the same seed keeps its cut)", "[maxcut][solver]") {
  kspin::Rng stream = kspin::maxcut::detail::search_stream(4, 1);
  CHECK(stream() == 16894582653455632013ull);  // the stream every earlier kspin-maxcut cut used
  CHECK(kspin::maxcut::detail::search_stream(4, 0)() != kspin::maxcut::detail::search_stream(4, 1)());
}

TEST_CASE("solver: an error in one search stops the others at once and is rethrown", "[maxcut][solver]") {
  struct ThrowsOnFirstCut {
    void on_step(const MaxCutProgress&) { throw std::runtime_error("the callback failed"); }
  };
  const Graph graph = testing::random_graph(60, 0.1, 5, testing::Weights::unit);
  MaxCutSolverParameters p;
  p.budget.time_limit_s = 120;  // the other search would run this long if it were not stopped
  p.budget.threads = 2;
  p.relaxation.steps = 20;  // the first cut, and so the error, comes after one short trial
  const Stopwatch watch;
  CHECK_THROWS_WITH(solve_max_cut(graph, p, ThrowsOnFirstCut{}), "the callback failed");
  CHECK(watch.elapsed_s() < 60);
}

TEST_CASE("solver: the one-call form takes a Budget and the defaults", "[maxcut][solver]") {
  const Graph graph = testing::random_graph(14, 0.4, 3, testing::Weights::small_integers);
  MaxCutSolverParameters p;
  p.budget = Budget{.time_limit_s = 0.5, .trial_limit = 0, .threads = 1, .seed = 9};
  const MaxCutResult from_budget = solve_max_cut(graph, p.budget);
  CHECK(from_budget.cut == Approx(testing::brute_force_max_cut(graph)).margin(1e-9));
  REQUIRE_INVALID(solve_max_cut(graph, Budget{.time_limit_s = -1}), "MaxCutSolverParameters: budget: Budget: time_limit_s");
}

TEST_CASE("an interrupt ends the solver with its best cut so far and status interrupted", "[maxcut][solver]") {
  const Graph graph = testing::random_graph(60, 0.1, 8, testing::Weights::small_integers);
  struct InterruptAtSecond {
    int improvements = 0;
    double cut_at_interrupt = 0;
    void on_step(const MaxCutProgress& progress) {
      if (++improvements == 2) {
        cut_at_interrupt = progress.cut;
        request_interrupt();  // what Ctrl-C does once the program installed the handler
      }
    }
  } callback;
  MaxCutSolverParameters p;
  p.budget.time_limit_s = 60;
  p.budget.threads = 2;
  const MaxCutResult result = solve_max_cut(graph, p, callback);
  clear_interrupt();
  CHECK(result.status == Status::interrupted);
  CHECK(result.time_s < 30);
  CHECK(result.cut == callback.cut_at_interrupt);  // no improvement is taken after the interrupt
  CHECK(result.cut == cut_value(graph, result.spins));
  // Interrupted before the first partition: the first trial's first replica, polished: a local
  // optimum (no single flip gains), on either path and either start.
  for (const auto& [path, start] : {std::pair{SearchPath::sparse, StartKind::kspin}, std::pair{SearchPath::dense, StartKind::random}}) {
    MaxCutSolverParameters q = p;
    q.path = path;
    q.start = start;
    request_interrupt();
    const MaxCutResult at_once = solve_max_cut(graph, q);
    clear_interrupt();
    CHECK(at_once.status == Status::interrupted);
    REQUIRE(at_once.spins.size() == 60);
    CHECK(at_once.cut == cut_value(graph, at_once.spins));
    CHECK(at_once.cut > 0);
    const Adjacency adjacency = make_adjacency(graph);
    CutState state(adjacency);
    state.assign(at_once.spins);
    for (Index v = 0; v < 60; ++v) CHECK(state.gain(v) <= 1e-9);
  }
}

TEST_CASE("solver: the dense path finds the brute-force maximum cut and is taken by density", "[maxcut][solver][dense]") {
  for (const auto weights : {testing::Weights::unit, testing::Weights::small_integers, testing::Weights::reals}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const Index n = static_cast<Index>(10 + 3 * seed);  // 13, 16, 19
      const Graph graph = testing::random_graph(n, 0.9, seed * 7, weights);
      const double optimum = testing::brute_force_max_cut(graph);
      for (const SearchPath path : {SearchPath::automatic, SearchPath::sparse, SearchPath::dense}) {
        MaxCutSolverParameters p = deterministic(5000);
        p.path = path;
        const MaxCutResult result = solve_max_cut(graph, p);
        INFO("n = " << n << ", weights " << static_cast<int>(weights) << ", path " << to_string(path));
        CHECK(result.cut == Approx(optimum).margin(1e-9));
        CHECK(result.cut == Approx(cut_value(graph, result.spins)).margin(1e-12));
        CHECK(result.dense == (path != SearchPath::sparse));  // 90% of the pairs: automatic is dense
        // Integer weights take the integer matrix, and it makes the float matrix's moves.
        CHECK(result.dense_integer == (result.dense && weights != testing::Weights::reals));
        if (result.dense_integer) {
          MaxCutSolverParameters floats = p;
          floats.dense_integer = false;
          const MaxCutResult on_floats = solve_max_cut(graph, floats);
          CHECK_FALSE(on_floats.dense_integer);
          CHECK(on_floats.spins == result.spins);
          CHECK(on_floats.moves == result.moves);
        }
        // automatic starts the dense path from random partitions, the sparse one from K-spin trials.
        CHECK(result.start == (path == SearchPath::sparse ? StartKind::kspin : StartKind::random));
        CHECK(result.status == Status::iteration_limit);
        CHECK(result.kernel_vertices == n);
        // The same seed, the same partition.
        CHECK(solve_max_cut(graph, p).spins == result.spins);
      }
    }
  }
  // The threshold: 30% of the pairs stays sparse, and a matrix over dense_max_bytes too.
  const Graph graph = testing::random_graph(30, 0.3, 2, testing::Weights::unit);
  MaxCutSolverParameters p = deterministic(2000);
  CHECK_FALSE(solve_max_cut(graph, p).dense);
  p.dense_min_density = 0.2;
  CHECK(solve_max_cut(graph, p).dense);
  p.dense_max_bytes = 30 * 30 * 4 - 1;
  CHECK_FALSE(solve_max_cut(graph, p).dense);
  // Each path searches with its own Breakout parameters (result.tabu_descent reads them).
  {
    MaxCutSolverParameters on_dense = deterministic(3000);
    on_dense.path = SearchPath::dense;
    CHECK(solve_max_cut(graph, on_dense).tabu_descent);
    on_dense.dense_breakout.tabu_descent = false;
    const MaxCutResult without = solve_max_cut(graph, on_dense);
    CHECK(without.dense);
    CHECK_FALSE(without.tabu_descent);
    on_dense.path = SearchPath::sparse;
    CHECK(solve_max_cut(graph, on_dense).tabu_descent);  // breakout still has it
  }
  // A forced K-spin start runs on the dense path too.
  p = deterministic(2000);
  p.path = SearchPath::dense;
  p.start = StartKind::kspin;
  const MaxCutResult kspin_start = solve_max_cut(graph, p);
  CHECK(kspin_start.dense);
  CHECK(kspin_start.start == StartKind::kspin);
  CHECK(kspin_start.trials >= 4);
  CHECK(kspin_start.cut == cut_value(graph, kspin_start.spins));
}

TEST_CASE("solver: the dense path reduces a graph that has low-degree vertices and lifts the cut", "[maxcut][solver][dense]") {
  // A dense core of 12 vertices with a pendant path of 4 vertices hung on it: the kernel is the core.
  Graph graph = testing::random_graph(12, 1.0, 4, testing::Weights::small_integers);
  graph.vertex_count = 16;
  graph.edges.push_back({3, 12, 2.0});
  graph.edges.push_back({12, 13, -1.0});
  graph.edges.push_back({13, 14, 3.0});
  graph.edges.push_back({14, 15, 1.0});
  MaxCutSolverParameters p = deterministic(5000);
  p.path = SearchPath::dense;
  const MaxCutResult result = solve_max_cut(graph, p);
  CHECK(result.dense);
  CHECK(result.kernel_vertices == 12);
  CHECK(result.cut == testing::brute_force_max_cut(graph));
  CHECK(result.cut == cut_value(graph, result.spins));
}

TEST_CASE("solver: bad path parameters are refused by name", "[maxcut][solver][dense]") {
  MaxCutSolverParameters p;
  p.dense_min_density = 1.5;
  REQUIRE_INVALID(p.validate(), "dense_min_density must lie in [0, 1]");
  p = MaxCutSolverParameters{};
  p.dense_min_density = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_INVALID(p.validate(), "dense_min_density must lie in [0, 1]");
  p = MaxCutSolverParameters{};
  p.dense_max_bytes = -1;
  REQUIRE_INVALID(p.validate(), "dense_max_bytes must be >= 0");
  p = MaxCutSolverParameters{};
  p.dense_breakout.stagnation_limit = 0;
  REQUIRE_INVALID(p.validate(), "MaxCutSolverParameters: dense_breakout: BreakoutParameters: stagnation_limit must be >= 1");
  CHECK(MaxCutSolverParameters{}.dense_breakout.max_tabu_tenure_fraction == 0.08);
  CHECK(MaxCutSolverParameters{}.breakout.max_tabu_tenure_fraction == 0.15);
  CHECK(to_string(SearchPath::automatic) == "auto");
  CHECK(to_string(SearchPath::dense) == "dense");
  CHECK(to_string(StartKind::automatic) == "auto");
}

TEST_CASE("solver: an EliteExchange gets the bests posted and its deliveries join the search", "[maxcut][solver][exchange]") {
  const Graph graph = testing::random_graph(150, 0.05, 12, testing::Weights::small_integers);
  // A good partition, from a longer search.
  const MaxCutResult strong = solve_max_cut(graph, deterministic(200000));
  // A short search alone stays below it here ...
  MaxCutSolverParameters p = deterministic(300);
  p.reduce = false;  // deliveries are partitions of the searched graph: here the graph itself
  p.initial_trials = 1;
  const MaxCutResult alone = solve_max_cut(graph, p);
  REQUIRE(alone.cut < strong.cut);
  // ... and with the strong partition delivered before it starts, it ends at least there.
  struct Hook {
    EliteExchange* box;
    EliteExchange& elite_exchange() { return *box; }
  };
  EliteExchange box;
  box.deliver(strong.spins);
  const MaxCutResult helped = solve_max_cut(graph, p, Hook{&box});
  CHECK(helped.cut >= strong.cut);
  CHECK(helped.cut == cut_value(graph, helped.spins));
  // The solver posted its bests: the last one is its result.
  double posted = 0;
  Spins posted_spins;
  REQUIRE(box.best_posted(posted, posted_spins));
  CHECK(posted == helped.cut);
  CHECK(cut_value(graph, posted_spins) == helped.cut);
  CHECK(box.deliveries() == 1);
  // A delivery of the wrong size is an error, not a silent mix-up.
  EliteExchange wrong;
  wrong.deliver(Spins(10, 1));
  REQUIRE_INVALID(solve_max_cut(graph, p, Hook{&wrong}), "EliteExchange delivery", "spins has 10 entries");
  // take_delivery hands each delivery to a search once.
  std::uint64_t seen = 0;
  Spins taken;
  CHECK(box.take_delivery(seen, taken));
  CHECK(taken == strong.spins);
  CHECK_FALSE(box.take_delivery(seen, taken));
}
