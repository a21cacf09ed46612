// kspin/maxcut/qubo.hpp - QUBO (quadratic unconstrained binary optimization) through the Max-Cut
// engine: the problem type with an explicit sense, its objective (exact in integers where the
// input is integral), the exact reductions QUBO -> Max-Cut and Max-Cut -> QUBO with the mapping of
// solutions both ways, and solve_qubo.
//
// The QUBO here is
//     f(x) = offset + sum_i a_i x_i + sum_{i<j} w_ij x_i x_j,   x in {0, 1}^n,
// with each pair's coefficient w_ij listed once. Files that hold a symmetric matrix Q (x'Qx, as
// Beasley's OR-Library and MQLib write it) have a_i = q_ii and w_ij = 2 q_ij; qbsolv's .qubo and
// dimod's COO files hold a_i and w_ij themselves (kspin/maxcut/qubo_io.hpp reads all four).
#pragma once

#include "kspin/core/budget.hpp"
#include "kspin/core/callbacks.hpp"
#include "kspin/maxcut/common.hpp"
#include "kspin/maxcut/cut.hpp"
#include "kspin/maxcut/graph_io.hpp"
#include "kspin/maxcut/solver.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string_view>
#include <utility>
#include <vector>

namespace kspin::maxcut {

enum class Sense { minimize, maximize };

inline std::string_view to_string(Sense sense) { return sense == Sense::minimize ? "minimize" : "maximize"; }

// The coefficient w of x_i x_j (i != j); a problem lists each pair once.
struct QuboCoupling {
  Index i = 0;
  Index j = 0;
  double weight = 0;
};

struct Qubo {
  Index variable_count = 0;
  std::vector<double> linear;            // a_i, one per variable
  std::vector<QuboCoupling> couplings;   // w_ij, each pair once (either order)
  double offset = 0;                     // a constant (from spin variables, or a shift)
  Sense sense = Sense::maximize;
};

// x_i in {0, 1}, in variable order.
using Assignment = std::vector<std::uint8_t>;

namespace detail {

__extension__ typedef __int128 ExactSum;  // GCC's and Clang's 128-bit integer

// |offset| + sum |a_i| + sum |w_ij| (non-finite weights left out: validate_qubo names them)
inline double absolute_sum(const Qubo& qubo) {
  double total = std::abs(qubo.offset);
  for (const double a : qubo.linear) total += std::abs(a);
  for (const QuboCoupling& q : qubo.couplings) total += std::isfinite(q.weight) ? std::abs(q.weight) : 0.0;
  return total;
}
// The one check of that sum against max_total_weight, for validate_qubo and the readers
inline void require_bounded_sum(const Qubo& qubo, std::string_view where) {
  require(absolute_sum(qubo) <= max_total_weight, where,
          "the coefficients' absolute sum exceeds 1e307 (f(x) would overflow; scale them down)");
}

// Integers up to 2^53 are exact in a double.
inline bool is_exact_integer(double value) { return value == std::round(value) && std::abs(value) <= 9007199254740992.0; }

}  // namespace detail

// Throws std::invalid_argument naming the problem: a variable count < 1, linear of another size,
// a coupling with an id out of range or i == j, a pair listed twice, a NaN or infinite number,
// coefficients whose absolute sum exceeds max_total_weight (1e307: f(x) or the Max-Cut reduction's
// weights would overflow).
inline void validate_qubo(const Qubo& qubo) {
  constexpr const char* where = "Qubo";
  detail::require(qubo.variable_count >= 1, where, "variable_count must be >= 1, got ", qubo.variable_count);
  detail::require(qubo.variable_count <= detail::max_vertex_count - 1, where, "variable_count must be <= ",
                  detail::max_vertex_count - 1, " (one more vertex for the Max-Cut reduction), got ",
                  qubo.variable_count);
  detail::require(static_cast<Index>(qubo.linear.size()) == qubo.variable_count, where, "linear has ",
                  qubo.linear.size(), " entries, variable_count is ", qubo.variable_count);
  detail::require(std::isfinite(qubo.offset), where, "offset must be finite");
  for (std::size_t i = 0; i < qubo.linear.size(); ++i)
    detail::require(std::isfinite(qubo.linear[i]), where, "linear[", i, "] must be finite");
  detail::require_bounded_sum(qubo, where);
  std::vector<std::pair<Index, Index>> pairs;
  pairs.reserve(qubo.couplings.size());
  for (std::size_t c = 0; c < qubo.couplings.size(); ++c) {
    const QuboCoupling& q = qubo.couplings[c];
    detail::require(q.i >= 0 && q.i < qubo.variable_count && q.j >= 0 && q.j < qubo.variable_count, where,
                    "couplings[", c, "] = (", q.i, ", ", q.j, ") has an id outside [0, ", qubo.variable_count, ")");
    detail::require(q.i != q.j, where, "couplings[", c, "] couples variable ", q.i,
                    " with itself (a diagonal term belongs in linear)");
    detail::require(std::isfinite(q.weight), where, "couplings[", c, "] has a weight that is not finite");
    pairs.emplace_back(std::min(q.i, q.j), std::max(q.i, q.j));
  }
  std::sort(pairs.begin(), pairs.end());
  const auto repeated = std::adjacent_find(pairs.begin(), pairs.end());
  detail::require(repeated == pairs.end(), where, "the pair (", repeated == pairs.end() ? 0 : repeated->first, ", ",
                  repeated == pairs.end() ? 0 : repeated->second, ") is listed twice");
}

// Whether every coefficient and the offset is an integer of at most 2^53 in magnitude, so that
// qubo_objective sums in exact integer arithmetic.
inline bool is_integral(const Qubo& qubo) {
  if (!detail::is_exact_integer(qubo.offset)) return false;
  for (const double a : qubo.linear)
    if (!detail::is_exact_integer(a)) return false;
  for (const QuboCoupling& q : qubo.couplings)
    if (!detail::is_exact_integer(q.weight)) return false;
  return true;
}

namespace detail {
inline void require_assignment(const Qubo& qubo, const Assignment& x, const char* where) {
  require(static_cast<Index>(x.size()) == qubo.variable_count, where, "the assignment has ", x.size(),
          " values, the problem has ", qubo.variable_count, " variables");
  for (std::size_t i = 0; i < x.size(); ++i) require(x[i] <= 1, where, "x[", i, "] must be 0 or 1");
}
}  // namespace detail

// f(x). Integral problems (is_integral) are summed in 128-bit integers, so the value is exact
// (and exactly representable whenever |f(x)| <= 2^53); others in long double.
inline double qubo_objective(const Qubo& qubo, const Assignment& x) {
  detail::require_assignment(qubo, x, "qubo_objective");
  if (is_integral(qubo)) {
    detail::ExactSum sum = static_cast<std::int64_t>(qubo.offset);
    for (std::size_t i = 0; i < x.size(); ++i)
      if (x[i]) sum += static_cast<std::int64_t>(qubo.linear[i]);
    for (const QuboCoupling& q : qubo.couplings)
      if (x[static_cast<std::size_t>(q.i)] && x[static_cast<std::size_t>(q.j)]) sum += static_cast<std::int64_t>(q.weight);
    return static_cast<double>(sum);
  }
  long double sum = qubo.offset;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (x[i]) sum += qubo.linear[i];
  for (const QuboCoupling& q : qubo.couplings)
    if (x[static_cast<std::size_t>(q.i)] && x[static_cast<std::size_t>(q.j)]) sum += q.weight;
  return static_cast<double>(sum);
}

// ------------------------------------------------------------------ QUBO -> Max-Cut
// MQLib's reduction, doubled so that integral problems give integer weights: one more vertex r
// (id n); s = +1 to maximize, -1 to minimize;
//     edge (i, j) of weight -s w_ij,    edge (i, r) of weight s (2 a_i + sum_{j != i} w_ij).
// With x_i = 1 exactly when vertex i lies on the other side from r, every cut is
//     cut = 2 s (f(x) - offset)
// (expand cut = sum over cut edges: (i, r) is cut when x_i = 1, (i, j) when x_i + x_j - 2 x_i x_j
// = 1), so a maximum cut is an optimal x. Zero-weight edges are left out.
struct QuboMaxCut {
  Graph graph;                    // n + 1 vertices; vertex n is the reference r
  Sense sense = Sense::maximize;  // of the problem it came from
  double offset = 0;              // of the problem it came from

  Index reference_vertex() const { return graph.vertex_count - 1; }
  // f(x) of the assignment that a cut of `cut` gives.
  double objective_of_cut(double cut) const { return offset + (sense == Sense::maximize ? 0.5 : -0.5) * cut; }
};

inline QuboMaxCut qubo_to_max_cut(const Qubo& qubo) {
  validate_qubo(qubo);
  const Index n = qubo.variable_count;
  const double s = qubo.sense == Sense::maximize ? 1.0 : -1.0;
  std::vector<double> to_reference(static_cast<std::size_t>(n));
  for (Index i = 0; i < n; ++i) to_reference[i] = 2.0 * qubo.linear[i];
  QuboMaxCut reduction;
  reduction.sense = qubo.sense;
  reduction.offset = qubo.offset;
  reduction.graph.vertex_count = n + 1;
  reduction.graph.edges.reserve(qubo.couplings.size() + static_cast<std::size_t>(n));
  for (const QuboCoupling& q : qubo.couplings) {
    to_reference[q.i] += q.weight;
    to_reference[q.j] += q.weight;
    if (q.weight != 0) reduction.graph.edges.push_back({q.i, q.j, -s * q.weight});
  }
  for (Index i = 0; i < n; ++i)
    if (to_reference[i] != 0) reduction.graph.edges.push_back({i, n, s * to_reference[i]});
  return reduction;
}

// x of a partition of the reduction's graph: x_i = 1 exactly when i and r lie on different sides.
inline Assignment assignment_from_cut(const QuboMaxCut& reduction, const Spins& spins) {
  detail::require(static_cast<Index>(spins.size()) == reduction.graph.vertex_count, "assignment_from_cut",
                  "spins has ", spins.size(), " entries, the reduction's graph has ", reduction.graph.vertex_count,
                  " vertices");
  const std::int8_t reference = spins.back();
  Assignment x(spins.size() - 1);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = spins[i] != reference ? 1 : 0;
  return x;
}

// The partition of the reduction's graph that gives x (r on side +1).
inline Spins spins_from_assignment(const Assignment& x) {
  Spins spins(x.size() + 1, 1);
  for (std::size_t i = 0; i < x.size(); ++i) spins[i] = x[i] ? -1 : 1;
  return spins;
}

// ------------------------------------------------------------------ Max-Cut -> QUBO
// cut(x) = sum over edges of w_ij (x_i + x_j - 2 x_i x_j) with x_i = 1 on one side: a QUBO to
// maximize with a_i = sum_j w_ij (the weighted degree) and w'_ij = -2 w_ij (in the symmetric-matrix
// form: linear w_i = sum_j w_ij, quadratic q_ij = -w_ij).
inline Qubo max_cut_to_qubo(const Graph& graph) {
  (void)make_adjacency(graph);  // validates the graph, naming the bad edge
  Qubo qubo;
  qubo.variable_count = graph.vertex_count;
  qubo.sense = Sense::maximize;
  qubo.linear.assign(static_cast<std::size_t>(graph.vertex_count), 0.0);
  qubo.couplings.reserve(graph.edges.size());
  for (const WeightedEdge& e : graph.edges) {
    qubo.linear[e.u] += e.weight;
    qubo.linear[e.v] += e.weight;
    qubo.couplings.push_back({e.u, e.v, -2.0 * e.weight});
  }
  return qubo;
}

// x of a partition (x_i = 1 on side -1), whose f under max_cut_to_qubo is the partition's cut.
inline Assignment assignment_from_partition(const Spins& spins) {
  Assignment x(spins.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = spins[i] < 0 ? 1 : 0;
  return x;
}

// ------------------------------------------------------------------ the solver
struct QuboResult {
  Assignment x;               // the best assignment
  double objective = 0;       // f(x), recounted from the problem (qubo_objective)
  double time_s = 0;          // total wall time
  double time_to_best_s = 0;  // when the best was first found
  MaxCutResult search;        // the Max-Cut solve of the reduction (cut, moves, trials, status)
};

// What a callback's on_step sees: the best objective so far has improved.
struct QuboProgress {
  double objective = 0;  // f of the new best assignment
  double elapsed_s = 0;  // seconds since the solve started
  int worker = 0;        // the search (thread index) that found it
};

namespace detail {

// Hands the Max-Cut solver's progress to a QUBO callback as objective values.
template <class C> struct QuboStepAdapter {
  const QuboMaxCut* reduction;
  C* callback;
  EliteExchange& elite_exchange()
    requires HasEliteExchange<C>
  {
    return callback->elite_exchange();
  }
  bool on_step(const MaxCutProgress& progress) {
    return hooks::step(*callback, QuboProgress{reduction->objective_of_cut(progress.cut), progress.elapsed_s,
                                               progress.worker});
  }
};

}  // namespace detail

// Optimizes `qubo` in its sense through the Max-Cut solver on qubo_to_max_cut(qubo): every setting,
// budget and seed of `parameters` means what it means for solve_max_cut, and the same seed gives
// the same assignment. Throws std::invalid_argument for an invalid problem or parameters.
// Callbacks (kspin/core/callbacks.hpp) have one or more of
//     void on_begin(const Qubo& qubo);
//     bool on_step(const QuboProgress& progress);  // (or void) whenever the best objective improves;
//                                                  // true stops the solver
//     void on_end(const QuboResult& result);
// with solve_max_cut's guarantees on threads and order.
template <class... Callbacks>
QuboResult solve_qubo(const Qubo& qubo, const MaxCutSolverParameters& parameters, Callbacks&&... callbacks) {
  static_assert(((hooks::HasAnyHook<std::remove_reference_t<Callbacks>, Qubo, QuboProgress, QuboResult> ||
                  detail::HasEliteExchange<std::remove_reference_t<Callbacks>>) &&
                 ...),
                "kspin: a solve_qubo callback needs at least one of `void on_begin(const Qubo&)`, "
                "`bool on_step(const QuboProgress&)` (or void), `void on_end(const QuboResult&)` and "
                "`EliteExchange& elite_exchange()`");
  parameters.validate();
  const QuboMaxCut reduction = qubo_to_max_cut(qubo);
  (hooks::begin(callbacks, qubo), ...);
  QuboResult result;
  result.search = solve_max_cut(reduction.graph, parameters,
                                detail::QuboStepAdapter<std::remove_reference_t<Callbacks>>{&reduction, &callbacks}...);
  result.x = assignment_from_cut(reduction, result.search.spins);
  result.objective = qubo_objective(qubo, result.x);
  result.time_s = result.search.time_s;
  result.time_to_best_s = result.search.time_to_best_s;
  (hooks::end(callbacks, result), ...);
  return result;
}

// The one call for the common job: optimize `qubo` within `budget` (time limit, threads, seed),
// every other setting at its default.
template <class... Callbacks> QuboResult solve_qubo(const Qubo& qubo, const Budget& budget, Callbacks&&... callbacks) {
  MaxCutSolverParameters parameters;
  parameters.budget = budget;
  return solve_qubo(qubo, parameters, std::forward<Callbacks>(callbacks)...);
}

}  // namespace kspin::maxcut
