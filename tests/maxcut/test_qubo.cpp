// Tests for kspin/maxcut/qubo.hpp: the reductions against direct evaluation on every assignment,
// solve_qubo against brute force (both senses), exact integer objectives, validation, callbacks.
#include "maxcut/support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace kspin;
using namespace kspin::maxcut;

namespace {

// A random QUBO on n variables with pair probability p: integer coefficients in [-9, 9] or reals
// in [-1, 1], and an offset.
Qubo random_qubo(Index n, double p, std::uint64_t seed, bool integral, Sense sense) {
  Rng rng(seed);
  const auto draw = [&] { return integral ? static_cast<double>(rng.uniform_int(-9, 9)) : uniform(rng, -1.0, 1.0); };
  Qubo qubo;
  qubo.variable_count = n;
  qubo.sense = sense;
  qubo.offset = draw();
  for (Index i = 0; i < n; ++i) qubo.linear.push_back(draw());
  for (Index i = 0; i < n; ++i)
    for (Index j = i + 1; j < n; ++j)
      if (rng.bernoulli(p)) {
        // both orders occur: a problem may list a pair either way round
        if (rng.bernoulli(0.5)) qubo.couplings.push_back({i, j, draw()});
        else qubo.couplings.push_back({j, i, draw()});
      }
  return qubo;
}

// f(x) straight from the definition, in long double (the reference for real coefficients).
long double direct_objective(const Qubo& qubo, const Assignment& x) {
  long double f = qubo.offset;
  for (Index i = 0; i < qubo.variable_count; ++i) f += qubo.linear[i] * x[i];
  for (const QuboCoupling& c : qubo.couplings) f += c.weight * x[c.i] * x[c.j];
  return f;
}

Assignment bits(std::uint64_t code, Index n) {
  Assignment x(static_cast<std::size_t>(n));
  for (Index i = 0; i < n; ++i) x[i] = (code >> i) & 1u;
  return x;
}

// The optimum in the problem's sense by a Gray-code walk over all 2^n assignments: one flip per
// step, its change a_k + sum_j w_kj x_j (n <= 24).
double brute_force_optimum(const Qubo& qubo) {
  const Index n = qubo.variable_count;
  std::vector<double> field(qubo.linear.begin(), qubo.linear.end());  // the change when x_k goes 0 -> 1
  std::vector<std::vector<std::pair<Index, double>>> neighbours(static_cast<std::size_t>(n));
  for (const QuboCoupling& c : qubo.couplings) {
    neighbours[c.i].push_back({c.j, c.weight});
    neighbours[c.j].push_back({c.i, c.weight});
  }
  Assignment x(static_cast<std::size_t>(n), 0);
  double f = qubo.offset, best = f;
  const bool maximize = qubo.sense == Sense::maximize;
  for (std::uint64_t step = 1; step < (std::uint64_t{1} << n); ++step) {
    const auto k = static_cast<Index>(__builtin_ctzll(step));
    const double sign = x[k] ? -1.0 : 1.0;
    f += sign * field[k];
    x[k] ^= 1u;
    for (const auto& [j, w] : neighbours[k]) field[j] += sign * w;
    best = maximize ? std::max(best, f) : std::min(best, f);
  }
  return best;
}

MaxCutSolverParameters fixed_moves(std::uint64_t seed) {
  MaxCutSolverParameters p;
  p.budget.time_limit_s = 1e9;
  p.budget.seed = seed;
  p.move_limit = 5000;
  return p;
}

}  // namespace

TEST_CASE("QUBO -> Max-Cut: every cut of the reduction is 2 s (f(x) - offset) of its assignment", "[maxcut][qubo]") {
  for (const bool integral : {true, false})
    for (const Sense sense : {Sense::maximize, Sense::minimize})
      for (std::uint64_t seed = 1; seed <= 6; ++seed) {
        const Index n = static_cast<Index>(1 + seed * 2);  // 3 .. 13 variables
        const Qubo qubo = random_qubo(n, 0.5, seed, integral, sense);
        const QuboMaxCut reduction = qubo_to_max_cut(qubo);
        REQUIRE(reduction.graph.vertex_count == n + 1);
        REQUIRE(reduction.reference_vertex() == n);
        for (std::uint64_t code = 0; code < (std::uint64_t{1} << n); ++code) {
          const Assignment x = bits(code, n);
          Spins spins = spins_from_assignment(x);
          const double cut = cut_value(reduction.graph, spins);
          const double f = qubo_objective(qubo, x);
          if (integral) {
            REQUIRE(reduction.objective_of_cut(cut) == f);
            REQUIRE(f == static_cast<double>(direct_objective(qubo, x)));
          } else {
            REQUIRE(reduction.objective_of_cut(cut) == Approx(f).margin(1e-12));
            REQUIRE(f == Approx(static_cast<double>(direct_objective(qubo, x))).margin(1e-12));
          }
          REQUIRE(assignment_from_cut(reduction, spins) == x);
          for (std::int8_t& s : spins) s = static_cast<std::int8_t>(-s);  // the mirror partition, the same x
          REQUIRE(assignment_from_cut(reduction, spins) == x);
        }
      }
}

TEST_CASE("Max-Cut -> QUBO: f of a partition's assignment is its cut", "[maxcut][qubo]") {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Graph graph = testing::random_graph(12, 0.4, seed, seed % 2 ? testing::Weights::small_integers : testing::Weights::reals);
    const Qubo qubo = max_cut_to_qubo(graph);
    CHECK(qubo.sense == Sense::maximize);
    for (std::uint64_t code = 0; code < (std::uint64_t{1} << 12); ++code) {
      Spins spins(12);
      for (int i = 0; i < 12; ++i) spins[i] = (code >> i) & 1u ? -1 : 1;
      REQUIRE(qubo_objective(qubo, assignment_from_partition(spins)) == Approx(cut_value(graph, spins)).margin(1e-12));
    }
    CHECK(brute_force_optimum(qubo) == Approx(testing::brute_force_max_cut(graph)).margin(1e-9));
  }
}

TEST_CASE("solve_qubo reaches the brute-force optimum up to 20 variables, in both senses", "[maxcut][qubo]") {
  for (const Sense sense : {Sense::maximize, Sense::minimize})
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const Index n = seed <= 2 ? 20 : 12;
      const Qubo qubo = random_qubo(n, seed % 2 ? 0.3 : 0.9, 100 + seed, /*integral=*/seed != 4, sense);
      const QuboResult result = solve_qubo(qubo, fixed_moves(seed));
      INFO("seed " << seed << ", " << to_string(sense));
      CHECK(result.objective == Approx(brute_force_optimum(qubo)).margin(1e-9));
      CHECK(result.objective == qubo_objective(qubo, result.x));
      CHECK(result.search.status == Status::iteration_limit);
      // the same seed, the same assignment
      if (seed == 1) CHECK(solve_qubo(qubo, fixed_moves(seed)).x == result.x);
    }
}

TEST_CASE("qubo_objective is exact on integral problems where a double sum rounds", "[maxcut][qubo]") {
  Qubo qubo;
  qubo.variable_count = 3;
  qubo.linear = {9007199254740992.0, 1.0, 1.0};  // 2^53, then +1 twice: a left-to-right double sum gives 2^53
  qubo.couplings = {{1, 2, -2.0}, {0, 2, 2.0}};
  qubo.sense = Sense::minimize;
  CHECK(is_integral(qubo));
  CHECK(qubo_objective(qubo, {1, 1, 1}) == 9007199254740994.0);  // 2^53 + 1 + 1 - 2 + 2
  CHECK(qubo_objective(qubo, {1, 1, 0}) == 9007199254740992.0);
  qubo.linear[1] = 0.5;
  CHECK_FALSE(is_integral(qubo));
  CHECK(qubo_objective(qubo, {0, 1, 0}) == 0.5);
}

TEST_CASE("QUBO problems, assignments and reductions are validated with a message", "[maxcut][qubo]") {
  Qubo qubo;
  qubo.variable_count = 3;
  qubo.linear = {1, 2, 3};
  qubo.couplings = {{0, 1, 1.0}};
  REQUIRE_NOTHROW(validate_qubo(qubo));
  Qubo bad = qubo;
  bad.linear.pop_back();
  REQUIRE_INVALID(validate_qubo(bad), "linear has 2 entries", "variable_count is 3");
  bad = qubo;
  bad.couplings.push_back({1, 3, 1.0});
  REQUIRE_INVALID(validate_qubo(bad), "couplings[1] = (1, 3)", "outside [0, 3)");
  bad = qubo;
  bad.couplings.push_back({2, 2, 1.0});
  REQUIRE_INVALID(validate_qubo(bad), "couplings[1] couples variable 2 with itself");
  bad = qubo;
  bad.couplings.push_back({1, 0, 5.0});
  REQUIRE_INVALID(validate_qubo(bad), "the pair (0, 1) is listed twice");
  bad = qubo;
  bad.linear[1] = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_INVALID(validate_qubo(bad), "linear[1] must be finite");
  bad = qubo;  // finite, but f(x) would overflow (kspin-maxcut --evaluate printed "objective -inf")
  bad.linear[0] = -1.7e308;
  bad.linear[1] = -1.7e308;
  REQUIRE_INVALID(validate_qubo(bad), "Qubo", "the coefficients' absolute sum exceeds 1e307");
  bad = qubo;
  bad.couplings[0].weight = 2e307;
  REQUIRE_INVALID(solve_qubo(bad, Budget{}), "absolute sum exceeds 1e307");
  bad = qubo;
  bad.couplings[0].weight = std::numeric_limits<double>::infinity();
  REQUIRE_INVALID(solve_qubo(bad, Budget{}), "couplings[0] has a weight that is not finite");
  bad = qubo;
  bad.variable_count = 0;
  bad.linear.clear();
  REQUIRE_INVALID(qubo_to_max_cut(bad), "variable_count must be >= 1");
  REQUIRE_INVALID(qubo_objective(qubo, {1, 0}), "the assignment has 2 values", "3 variables");
  REQUIRE_INVALID(qubo_objective(qubo, {1, 0, 2}), "x[2] must be 0 or 1");
  REQUIRE_INVALID(assignment_from_cut(qubo_to_max_cut(qubo), Spins{1, 1, 1}), "spins has 3 entries", "4 vertices");
  MaxCutSolverParameters parameters;
  parameters.budget.threads = 0;
  REQUIRE_INVALID(solve_qubo(qubo, parameters), "threads");
}

TEST_CASE("solve_qubo calls on_begin, on_step with improving objectives and on_end; on_step can stop it", "[maxcut][qubo]") {
  for (const Sense sense : {Sense::maximize, Sense::minimize}) {
    const Qubo qubo = random_qubo(30, 0.3, 7, true, sense);
    struct Recorder {
      const Qubo* begun = nullptr;
      std::vector<double> steps;
      double ended = std::numeric_limits<double>::quiet_NaN();
      void on_begin(const Qubo& q) { begun = &q; }
      void on_step(const QuboProgress& progress) { steps.push_back(progress.objective); }
      void on_end(const QuboResult& result) { ended = result.objective; }
    } recorder;
    const QuboResult result = solve_qubo(qubo, fixed_moves(3), recorder);
    CHECK(recorder.begun == &qubo);
    REQUIRE_FALSE(recorder.steps.empty());
    for (std::size_t s = 1; s < recorder.steps.size(); ++s) {
      if (sense == Sense::maximize) CHECK(recorder.steps[s] > recorder.steps[s - 1]);
      else CHECK(recorder.steps[s] < recorder.steps[s - 1]);
    }
    CHECK(recorder.steps.back() == result.objective);
    CHECK(recorder.ended == result.objective);

    struct StopAtFirst {
      bool on_step(const QuboProgress&) { return true; }
    } stop;
    CHECK(solve_qubo(qubo, fixed_moves(3), stop).search.status == Status::stopped_by_callback);
  }
}
