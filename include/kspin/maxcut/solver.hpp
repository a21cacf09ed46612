// kspin/maxcut/solver.hpp - the anytime Max-Cut solver: K-spin replica trials (App. D) rounded to
// +-1, then 1-flip local search and Breakout Local Search from the best rounded replica, under a
// time limit and/or a deterministic move budget, on one or several threads.
#pragma once

#include "kspin/core/budget.hpp"
#include "kspin/core/callbacks.hpp"
#include "kspin/core/clock.hpp"
#include "kspin/core/random.hpp"
#include "kspin/core/status.hpp"
#include "kspin/core/worker_pool.hpp"
#include "kspin/maxcut/common.hpp"
#include "kspin/maxcut/cut.hpp"
#include "kspin/maxcut/dense_cut.hpp"
#include "kspin/maxcut/dense_integer.hpp"
#include "kspin/maxcut/replica.hpp"
#include "kspin/maxcut/search.hpp"
#include "kspin/maxcut/elite.hpp"
#include "kspin/maxcut/reduction.hpp"

#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <string_view>
#include <type_traits>
#include <vector>

namespace kspin::maxcut {

// Where the partitions that the polish starts from come from.
enum class StartKind {
  // kspin on the sparse search path, random on the dense one (SearchPath): on a dense graph the
  // relaxation's sparse engine costs 12 bytes per edge per batch copy and n^2 K work per Adam
  // step (on Palubeckis's p3000.4, 4.5 M couplings: its four trials took 38 s and 2.5 GB, where
  // random starts reached the best known value in 6 s; bench/README.md).
  automatic,
  kspin,   // rounded replicas of the relaxed K-spin minimization (the paper's method)
  random,  // uniform random partitions (an ablation: what the replicas contribute)
};

// What follows the rounding (the ablations of the benchmark).
enum class PolishKind {
  none,          // the relaxed replica gradient alone: trials until the budget, best rounded replica
  local_search,  // each rounded replica climbs to a 1-flip local optimum
  tabu,          // then Breakout Local Search from the best of the first trials (the default)
};

inline std::string_view to_string(PolishKind polish) {
  switch (polish) {
    case PolishKind::none: return "none";
    case PolishKind::local_search: return "local";
    case PolishKind::tabu: return "tabu";
  }
  return "?";
}
inline std::string_view to_string(StartKind start) {
  return start == StartKind::automatic ? "auto" : start == StartKind::kspin ? "kspin" : "random";
}

// Which data structure the combinatorial search flips on (kspin/maxcut/cut.hpp's adjacency lists,
// or dense_cut.hpp's matrix). The two give the same gains; the partitions they reach differ
// (ties among equal gains are broken differently).
enum class SearchPath {
  automatic,  // dense when the kernel's density and size say so (see MaxCutSolverParameters)
  sparse,     // adjacency lists and gain buckets: O(degree) per flip
  dense,      // an n x n matrix and a gain scan: O(n) per flip, 4 or 8 bytes per vertex pair
};

inline std::string_view to_string(SearchPath path) {
  switch (path) {
    case SearchPath::automatic: return "auto";
    case SearchPath::sparse: return "sparse";
    case SearchPath::dense: return "dense";
  }
  return "?";
}

struct MaxCutSolverParameters {
  ReplicaRelaxationParameters relaxation{};  // the K-spin trials
  BreakoutParameters breakout{};             // the tabu phase on the sparse path
  // ... and on the dense path (SearchPath), whose graphs are QUBOs' reductions: the largest tabu
  // tenure is 0.08 n there, not 0.15 n. On Palubeckis's hardest p5000-p7000 instances the
  // Gset-tuned 0.15 n left the search up to 0.02% below the best known values at 30 s; 0.05 and
  // 0.08 n were closer, and 0.08 n had the smaller mean and largest gap over seeds 1-3 (chosen
  // after those runs; bench/README.md, "Palubeckis's p3000-p7000").
  BreakoutParameters dense_breakout = BreakoutParameters::dense_defaults();
  StartKind start = StartKind::automatic;
  PolishKind polish = PolishKind::tabu;
  // budget.time_limit_s: wall-clock seconds (> 0; infinity for none). The solver is anytime: it
  // returns the best cut found when the budget runs out.
  // budget.threads independent searches run in parallel, search w on the seed stream
  // search_stream(budget.seed, w).
  // Deterministic budgets, per search (thread), 0 for none: budget.trial_limit trials for the
  // polish kinds none and local_search (rounded up to whole batches of relaxation.batch), and
  // move_limit flips of the tabu phase. With the one that applies (and a time limit that does not
  // bind) the same seed and thread count give the same cut and partition on every run.
  Budget budget{.time_limit_s = 10, .trial_limit = 0, .threads = 1, .seed = 1};
  std::int64_t move_limit = 0;
  // K-spin (or random) trials before the tabu phase, per thread (>= 1; rounded up to whole
  // batches); the best rounded replica after local search starts Breakout Local Search.
  Index initial_trials = 4;
  // The tabu phase is a sequence of Breakout Local Search runs; each run ends after
  // restart_after local optima in a row without a new best of its own (0: one run until the
  // budget, plain BLS). Its best partition joins an elite pool of pool_size distinct partitions
  // (seeded with the rounded replicas), and the next run starts from a crossover of two pool
  // members or, with probability fresh_start_probability, from the best replica of a new batch
  // of trials.
  std::int64_t restart_after = 100000;
  // When > 0 (and restart_after > 0), each run draws its own limit log-uniformly from
  // [restart_after_min, restart_after]:
  // some graphs (G70) gain from short runs, others (G14) from long ones.
  std::int64_t restart_after_min = 20000;
  Index pool_size = 10;
  double fresh_start_probability = 0.025;
  // The index of this call's first search in a larger portfolio: its budget.threads searches are
  // first_search .. first_search + threads - 1, each on search_stream(budget.seed, index), and
  // ties between equal cuts go to the lowest index. An MPI rank r of a job with T threads per rank
  // sets r * T, so that the job's best is the one a single process with all the threads finds.
  int first_search = 0;
  // Solve the exact kernel of reduce_graph (vertices of degree <= 2 eliminated) and lift the
  // result; on sparse graphs the kernel is much smaller. Off: the search sees the whole graph.
  bool reduce = true;
  // The search's data structure. automatic takes the dense path when the kernel has at least
  // dense_min_density of its n (n - 1) / 2 vertex pairs as edges and its matrix takes at most
  // dense_max_bytes (floats; doubles where a weight is not exactly a float).
  SearchPath path = SearchPath::automatic;
  // 0.4 was chosen after measuring both paths at 10-100% density (bench/README.md, "The dense
  // search path"): the dense path's moves cost the same at every density, the sparse path's grow
  // with it; they meet near 50%, and from 40% the matrix takes less memory than the lists. (A
  // QUBO of density d reduces to a graph of density just under d: p3000.1's 50% is 49.97%.)
  double dense_min_density = 0.4;                   // in [0, 1]
  std::int64_t dense_max_bytes = std::int64_t(4) << 30;  // >= 0
  // The dense path keeps integer weights (weighted degrees below 2^30) in dense_integer.hpp's
  // int8/16/32 matrix with 8-lane kernels; off, or for real weights, in dense_cut.hpp's float or
  // double matrix. Both make the same moves (an ablation: what the integer kernels are worth).
  bool dense_integer = true;

  void validate() const {
    constexpr const char* where = "MaxCutSolverParameters";
    detail::validate_nested(relaxation, where, "relaxation");
    detail::validate_nested(breakout, where, "breakout");
    detail::validate_nested(dense_breakout, where, "dense_breakout");
    detail::validate_nested(budget, where, "budget");
    detail::require(move_limit >= 0, where, "move_limit must be >= 0");
    detail::require(initial_trials >= 1, where, "initial_trials must be >= 1");
    detail::require(restart_after >= 0, where, "restart_after must be >= 0");
    detail::require(restart_after_min >= 0 && (restart_after == 0 || restart_after_min <= restart_after),
                    where, "restart_after_min must lie in [0, restart_after]");
    detail::require(pool_size >= 2, where, "pool_size must be >= 2");
    detail::require(first_search >= 0 && first_search <= std::numeric_limits<int>::max() - budget.threads, where,
                    "first_search must lie in [0, ", std::numeric_limits<int>::max() - budget.threads, "]");
    detail::require(fresh_start_probability >= 0 && fresh_start_probability <= 1, where,
                    "fresh_start_probability must lie in [0, 1]");
    detail::require(std::isfinite(dense_min_density) && dense_min_density >= 0 && dense_min_density <= 1, where,
                    "dense_min_density must lie in [0, 1]");
    detail::require(dense_max_bytes >= 0, where, "dense_max_bytes must be >= 0");
    // The tabu phase spends move_limit, the other polish kinds trial_limit; the other one is ignored.
    const bool deterministic_budget = polish == PolishKind::tabu ? move_limit > 0 : budget.trial_limit > 0;
    detail::require(!(std::isinf(budget.time_limit_s) && !deterministic_budget), where,
                    "no budget: give a finite budget.time_limit_s, or a move_limit (polish tabu) or a "
                    "budget.trial_limit (polish none or local_search)");
  }
};

// status (kspin/core/status.hpp) says why the solver ended:
//   time_limit           time_limit_s passed (on some thread) before the deterministic budget ran out;
//   iteration_limit      every thread spent its deterministic budget (move_limit flips of the tabu
//                        phase, or trial_limit trials for the polish kinds none and local_search);
//   stopped_by_callback  a callback's on_step returned true (the result is the best at that call);
//   interrupted          an interrupt (Ctrl-C once the program called install_interrupt_handler, or
//                        request_interrupt(); kspin/core/interrupt.hpp): the best cut so far;
//   completed            the reduction eliminated every vertex: the lifted partition is optimal and
//                        no search ran.
struct MaxCutResult {
  Spins spins;                 // the best partition
  double cut = 0;              // its cut, recounted from the edges
  double time_s = 0;           // total wall time
  double time_to_best_s = 0;   // when the best cut was first found
  std::int64_t moves = 0;      // flips of the tabu phase, all threads
  std::int64_t trials = 0;     // K-spin (or random) trials, all threads
  Index kernel_vertices = 0;   // the graph searched (the kernel when reducing): vertices ...
  std::int64_t kernel_edges = 0;  // ... and edges
  bool tabu_descent = false;   // whether its breakout descent respected the tabu list (uses_tabu_descent)
  bool dense = false;          // whether the search ran on the dense path (SearchPath) ...
  bool dense_integer = false;  // ... on its integer matrix (dense_integer.hpp)
  StartKind start = StartKind::kspin;  // the start the search took (automatic resolved)
  Status status = Status::time_limit;
};

// What a callback's on_step sees: the best cut so far has grown.
struct MaxCutProgress {
  double cut = 0;        // the new best cut of the whole graph (a kernel cut plus the reduction's constant)
  double elapsed_s = 0;  // seconds since solve_max_cut started
  int worker = 0;        // the search that found it (its thread index plus first_search)
};

namespace detail {

// The random stream of search `worker`. The derivation (mix_seed of the seed xor a per-worker
// constant) is what every kspin-maxcut cut since the solver's first release was made with, so the
// same seed keeps giving the same cut.
inline Rng search_stream(std::uint64_t seed, int worker) {
  return Rng(mix_seed(seed ^ (0x9E3779B97F4A7C15ull * (static_cast<std::uint64_t>(worker) + 1))));
}

// The best partition over all threads; ties go to the lowest thread index, so that a
// deterministic budget gives a deterministic answer. The one object the workers share, on
// purpose: every field is guarded by `mutex`, and the callbacks' on_step is called under it.
struct SharedBest {
  std::mutex mutex;
  double cut = -std::numeric_limits<double>::infinity();
  int owner = std::numeric_limits<int>::max();
  Spins spins;
  double found_at_s = 0;
  std::int64_t moves = 0, trials = 0;
  int budget_spent = 0;  // workers that ended because their deterministic budget ran out
};

// Whether the search of a kernel of n vertices and m edges takes the dense path.
inline bool takes_dense_path(const MaxCutSolverParameters& p, Index n, std::int64_t m, bool float_weights) {
  if (p.path != SearchPath::automatic) return p.path == SearchPath::dense;
  if (n < 2) return false;
  const double pairs = 0.5 * static_cast<double>(n) * static_cast<double>(n - 1);
  return static_cast<double>(m) >= p.dense_min_density * pairs &&
         dense_adjacency_bytes(n, float_weights) <= static_cast<std::size_t>(p.dense_max_bytes);
}

// A callback that hands the solver an EliteExchange (elite.hpp).
template <class C>
concept HasEliteExchange = requires(C& callback) {
  { callback.elite_exchange() } -> std::same_as<EliteExchange&>;
};
template <class C> EliteExchange* elite_exchange_of(C& callback) {
  if constexpr (HasEliteExchange<C>) return &callback.elite_exchange();
  else return nullptr;
}
// The first callback's exchange, or null.
template <class... Callbacks> EliteExchange* find_elite_exchange(Callbacks&... callbacks) {
  EliteExchange* found = nullptr;
  ((found = found ? found : elite_exchange_of(callbacks)), ...);
  return found;
}

// One independent search on `graph` (the kernel when reducing) with `adjacency` its Adjacency
// (the sparse path) or DenseAdjacency; reported cuts add `cut_offset`. With an `exchange`, each
// new best of the solver is posted there, and each delivery joins this search's elite pool at its
// next restart.
template <class AnyAdjacency, class... Callbacks>
void search_worker(const Graph& graph, const AnyAdjacency& adjacency, const MaxCutSolverParameters& p, int worker,
                   const StopToken& token, double cut_offset, SharedBest& shared, EliteExchange* exchange,
                   Callbacks&... callbacks) {
  using State = std::conditional_t<std::is_same_v<AnyAdjacency, DenseIntegerAdjacency>, DenseIntegerCutState,
                                   std::conditional_t<std::is_same_v<AnyAdjacency, DenseAdjacency>, DenseCutState, CutState>>;
  constexpr bool dense_state = !std::is_same_v<State, CutState>;
  const double tolerance = improvement_tolerance(adjacency);
  // Out of time, or a stop: a callback asked for it, another search failed or an interrupt came.
  const auto out_of_time = [&] { return token.stop_requested() || token.elapsed_s() >= p.budget.time_limit_s; };
  double local_best = -std::numeric_limits<double>::infinity();
  const auto offer = [&](double cut, const Spins& spins) {
    if (!(cut > local_best + tolerance)) return;
    local_best = cut;
    std::lock_guard lock(shared.mutex);
    // The result is the best at the moment of the stop request, or, when an interrupt came before
    // any partition was offered, the first one offered after it (the trial's first polished replica).
    if (token.stop_requested() && shared.cut > -std::numeric_limits<double>::infinity()) return;
    const bool better = cut > shared.cut + tolerance;
    if (better || (cut >= shared.cut - tolerance && worker < shared.owner)) {
      shared.cut = cut;
      shared.owner = worker;
      shared.spins = spins;
      if (better) shared.found_at_s = token.elapsed_s();
      if (better && !token.stop_requested()) {  // no progress hook nor exchange after a stop
        if (exchange) exchange->post(cut, spins);
        [[maybe_unused]] const MaxCutProgress progress{cut + cut_offset, shared.found_at_s, worker};
        bool stop = false;
        ((stop = hooks::step(callbacks, progress) || stop), ...);
        if (stop) token.request_stop();
      }
    }
  };

  Rng seed_source = search_stream(p.budget.seed, worker);
  std::unique_ptr<ReplicaRelaxation> relaxation;
  const bool kspin_start =
      p.start == StartKind::kspin || (p.start == StartKind::automatic && !dense_state);
  if (kspin_start) relaxation = std::make_unique<ReplicaRelaxation>(graph, p.relaxation, out_of_time);
  State state(adjacency);
  std::vector<Spins> rounded;
  Spins start_spins;
  double start_cut = -std::numeric_limits<double>::infinity();
  std::int64_t trials = 0, moves = 0;
  bool budget_spent = false;
  ElitePool pool(p.pool_size);

  // One trial: K rounded replicas (or K random partitions), each polished as asked; start_spins
  // becomes the trial's best.
  const auto trial = [&] {
    start_cut = -std::numeric_limits<double>::infinity();
    const std::uint64_t trial_seed = seed_source();
    if (relaxation) {
      relaxation->run(trial_seed, rounded, out_of_time);
    } else {
      Rng rng(trial_seed);
      rounded.resize(static_cast<std::size_t>(p.relaxation.batch * p.relaxation.replicas));
      for (Spins& spins : rounded) {
        spins.resize(static_cast<std::size_t>(adjacency.vertex_count));
        for (std::int8_t& s : spins) s = (rng() >> 63) ? 1 : -1;
      }
    }
    trials += p.relaxation.batch;
    for (const Spins& spins : rounded) {
      // Out of time or stopped: the replicas already polished are the trial (at least one is, so
      // that a search that spent its limit in the relaxation, or an interrupt that came during
      // it, still returns a local optimum).
      if (start_cut > -std::numeric_limits<double>::infinity() && out_of_time()) break;
      state.assign(spins);
      if (p.polish != PolishKind::none) one_flip_local_search(state, seed_source());
      offer(state.cut(), state.spins());
      if (p.polish == PolishKind::tabu) pool.insert(state.spins(), state.cut());
      if (state.cut() > start_cut) {
        start_cut = state.cut();
        start_spins = state.spins();
      }
    }
  };

  if (p.polish == PolishKind::tabu) {
    Spins best_start;
    double best_start_cut = -std::numeric_limits<double>::infinity();
    for (Index t = 0; t < p.initial_trials && !(t > 0 && out_of_time());  // one trial at least
         t += p.relaxation.batch) {
      trial();
      if (start_cut > best_start_cut) {
        best_start_cut = start_cut;
        best_start = start_spins;
      }
    }
    Rng restart_rng(seed_source());
    bool first_run = true;
    const auto out_of_moves = [&] { return p.move_limit > 0 && moves >= p.move_limit; };
    std::uint64_t deliveries_seen = 0;
    Spins delivered;
    while (!out_of_time() && !out_of_moves()) {
      if (exchange && exchange->take_delivery(deliveries_seen, delivered)) {
        // Another process's best: into the pool (recounted here), so that crossovers see it.
        detail::require_spins(delivered, adjacency.vertex_count, "EliteExchange delivery");
        state.assign(delivered);
        pool.insert(state.spins(), state.cut());
        offer(state.cut(), state.spins());
      }
      if (first_run) {
        state.assign(best_start);  // the first run starts from the best rounded replica
      } else if (pool.size() >= 2 && !restart_rng.bernoulli(p.fresh_start_probability)) {
        pool.crossover(restart_rng, start_spins);
        state.assign(start_spins);
      } else {
        trial();
        state.assign(start_spins);
      }
      first_run = false;
      BreakoutLimits budget;
      budget.move_limit = p.move_limit > 0 ? p.move_limit - moves : 0;
      budget.stall_limit = p.restart_after;
      if (p.restart_after_min > 0 && p.restart_after > p.restart_after_min) {
        const double low = std::log(static_cast<double>(p.restart_after_min));
        const double high = std::log(static_cast<double>(p.restart_after));
        budget.stall_limit = std::llround(std::exp(low + (high - low) * restart_rng.uniform01()));
      }
      const BreakoutOutcome outcome = breakout_local_search(
          state, dense_state ? p.dense_breakout : p.breakout, restart_rng(), budget, out_of_time,
          [&](double cut, const Spins& spins) { offer(cut, spins); });
      moves += outcome.moves;
      pool.insert(outcome.best_spins, outcome.best_cut);
    }
    budget_spent = out_of_moves();
  } else {
    const auto out_of_trials = [&] { return p.budget.trial_limit > 0 && trials >= p.budget.trial_limit; };
    while (!out_of_trials() && !(trials > 0 && out_of_time())) trial();  // one trial at least
    budget_spent = out_of_trials();
  }
  std::lock_guard lock(shared.mutex);
  shared.moves += moves;
  shared.trials += trials;
  shared.budget_spent += budget_spent ? 1 : 0;
}

}  // namespace detail

// Solves Max-Cut on `graph` (any real weights; maximizes sum of w_ij over cut edges). Throws
// std::invalid_argument for an invalid graph or parameters. result.status says why it ended
// (see MaxCutResult).
//
// Callbacks follow kspin/core/callbacks.hpp: each has one or more of the hooks
//     void on_begin(const Graph& graph);              // once, before the search, with `graph`
//     bool on_step(const MaxCutProgress& progress);   // (or void) whenever the best cut grows;
//                                                     // returning true stops the solver
//                                                     // (status stopped_by_callback)
//     void on_end(const MaxCutResult& result);         // once, with the final result
//     EliteExchange& elite_exchange();                 // a mailbox (elite.hpp): the solver posts
//                                                     // its bests there and adds deliveries to
//                                                     // its searches' elite pools at restarts
// on_begin and on_end run on the calling thread. on_step runs on the worker thread that found
// the improvement (the calling thread when threads == 1), under the solver's lock: calls never
// overlap and arrive in increasing order of cut, so a callback needs no locking of its own. After
// a stop request on_step is not called again, and the result is the best cut at that call (other
// threads end at their next check of the clock).
template <class... Callbacks>
MaxCutResult solve_max_cut(const Graph& graph, const MaxCutSolverParameters& parameters, Callbacks&&... callbacks) {
  static_assert(((hooks::HasAnyHook<std::remove_reference_t<Callbacks>, Graph, MaxCutProgress, MaxCutResult> ||
                  detail::HasEliteExchange<std::remove_reference_t<Callbacks>>) &&
                 ...),
                "kspin: a solve_max_cut callback needs at least one of `void on_begin(const Graph&)`, "
                "`bool on_step(const MaxCutProgress&)` (or void), `void on_end(const MaxCutResult&)` and "
                "`EliteExchange& elite_exchange()`");
  parameters.validate();
  validate_graph(graph);  // names the bad edge
  (hooks::begin(callbacks, graph), ...);
  const Stopwatch clock;
  // A graph with nothing to eliminate is searched as it is on the dense path (whose matrix does not
  // depend on the edge order): no sorted copy of a dense graph's edges.
  const bool float_weights = weights_are_floats(graph);
  const bool reduce = parameters.reduce &&
                      !(min_nonzero_degree(graph) >= 3 &&
                        detail::takes_dense_path(parameters, graph.vertex_count,
                                                 static_cast<std::int64_t>(graph.edges.size()), float_weights));
  ReducedGraph reduced;
  if (reduce) reduced = reduce_graph(graph);
  const Graph& searched = reduce ? reduced.kernel : graph;
  const double cut_offset = reduce ? reduced.constant : 0.0;
  const bool dense = searched.vertex_count > 0 &&
                     detail::takes_dense_path(parameters, searched.vertex_count,
                                              static_cast<std::int64_t>(searched.edges.size()), float_weights);
  const bool dense_integer = dense && parameters.dense_integer && dense_integer_eligible(searched);
  detail::SharedBest shared;
  PoolReport pool;
  if (searched.vertex_count == 0) {
    // Everything was eliminated: the lifted partition is optimal.
    shared.found_at_s = clock.elapsed_s();
    [[maybe_unused]] const MaxCutProgress progress{cut_offset, shared.found_at_s, 0};
    ((void)hooks::step(callbacks, progress), ...);  // the work is done: a stop request changes nothing
  } else {
    EliteExchange* const exchange = detail::find_elite_exchange(callbacks...);
    // One task per search, all started at once: each search watches the clock itself, so that a
    // deterministic budget is spent whatever the machine; an error in one stops the others.
    const auto search = [&](const auto& adjacency) {
      const int threads = parameters.budget.threads;
      pool = run_pool(PoolOptions{threads, threads, Budget::no_time_limit}, clock,
                      [&](std::int64_t worker, const StopToken& token) {
                        detail::search_worker(searched, adjacency, parameters,
                                              parameters.first_search + static_cast<int>(worker), token, cut_offset,
                                              shared, exchange, callbacks...);
                      });
    };
    // Integer weights (every QUBO benchmark) take the integer matrix and its 8-lane kernels.
    if (dense_integer) search(make_dense_integer_adjacency(searched));
    else if (dense) search(make_dense_adjacency(searched));
    else search(make_adjacency(searched));
  }
  if (shared.spins.empty()) shared.spins.assign(static_cast<std::size_t>(searched.vertex_count), 1);  // interrupted at once
  MaxCutResult result;
  result.time_s = clock.elapsed_s();
  result.spins = reduce ? lift_partition(reduced, shared.spins) : std::move(shared.spins);
  result.cut = cut_value(graph, result.spins);  // an independent recount, not the incremental sum
  result.time_to_best_s = shared.found_at_s;
  result.moves = shared.moves;
  result.trials = shared.trials;
  result.kernel_vertices = searched.vertex_count;
  result.kernel_edges = static_cast<std::int64_t>(searched.edges.size());
  result.tabu_descent =
      searched.vertex_count > 0 &&
      (dense ? parameters.dense_breakout : parameters.breakout).uses_tabu_descent(searched.vertex_count, 2.0 * static_cast<double>(searched.edges.size()) /
                                                                       static_cast<double>(searched.vertex_count));
  result.dense = dense;
  result.dense_integer = dense_integer;
  result.start = parameters.start != StartKind::automatic ? parameters.start
                 : dense                                  ? StartKind::random
                                                          : StartKind::kspin;
  if (searched.vertex_count == 0) result.status = Status::completed;
  else if (pool.interrupted) result.status = Status::interrupted;
  else if (pool.stop_requested) result.status = Status::stopped_by_callback;
  else if (shared.budget_spent == parameters.budget.threads) result.status = Status::iteration_limit;
  else result.status = Status::time_limit;
  (hooks::end(callbacks, result), ...);
  return result;
}

// The one call for the common job: Max-Cut of `graph` within `budget` (time limit, threads, seed;
// budget.trial_limit is not used by the default tabu polish), every other setting at its default.
template <class... Callbacks>
MaxCutResult solve_max_cut(const Graph& graph, const Budget& budget, Callbacks&&... callbacks) {
  MaxCutSolverParameters parameters;
  parameters.budget = budget;
  return solve_max_cut(graph, parameters, std::forward<Callbacks>(callbacks)...);
}

}  // namespace kspin::maxcut
