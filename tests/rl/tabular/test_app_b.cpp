// The tabular check of App. B (kspin/rl/tabular/): value iteration and Q-learning without and
// with the H-term on the three MDPs of Fig. 3 (gamma = 1) and Fig. 4 (gamma < 1), from a sweep of
// initial values. Each TEST_CASE names the paper's statement it checks; where a statement fails,
// the test asserts the failure and says exactly where.
//
// Defaults: b = 1, lambda = 2^-3, K = 16 (Table 4).
#include "support/helpers.hpp"

#include <kspin/rl/rl.hpp>

#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::rl;

namespace {

ValueIterationParameters vi(double gamma, HTermMode mode, Index max_iterations = 20000) {
  ValueIterationParameters p;
  p.gamma = gamma;
  p.h_term.mode = mode;
  p.max_iterations = max_iterations;
  return p;
}

TabularResult solve(const FiniteMdp& mdp, double initial_value, const ValueIterationParameters& p) {
  return value_iteration(mdp, Vector<double>::Constant(mdp.state_count, initial_value), p);
}

// The K-step segment return G^pi_K(s, a) = E[sum_{k<K} gamma^k R_k | s, a, then pi] by dynamic
// programming: what bellman.hpp computed before the H-term went through the engine, kept as the
// reference of TabularSegmentHamiltonian (H^pi = -G^pi_K). States x actions, 0 at terminal states.
Matrix<double> dp_segment_returns(const FiniteMdp& mdp, const std::vector<Index>& policy, double gamma, Index k_steps) {
  const auto backup = [&](Index s, Index a, const Vector<double>& values) {
    double total = 0;
    for (const FiniteTransition& t : mdp.outcomes(s, a)) total += t.probability * (t.reward + gamma * values[t.next]);
    return total;
  };
  Vector<double> to_go = Vector<double>::Zero(mdp.state_count);  // G^pi_k(s)
  Vector<double> next(mdp.state_count);
  for (Index k = 1; k < k_steps; ++k) {  // G^pi_{K-1}
    for (Index s = 0; s < mdp.state_count; ++s)
      next[s] = mdp.is_terminal(s) ? 0.0 : backup(s, policy[static_cast<std::size_t>(s)], to_go);
    to_go.swap(next);
  }
  Matrix<double> result = Matrix<double>::Zero(mdp.state_count, mdp.action_count);
  for (Index s = 0; s < mdp.state_count; ++s)
    if (!mdp.is_terminal(s))
      for (Index a = 0; a < mdp.action_count; ++a) result(s, a) = backup(s, a, to_go);
  return result;
}

constexpr Index stay = ShortestPathParameters::stay;
constexpr Index go = ShortestPathParameters::go;
const std::vector<double> sweep{-5.0, 0.0, 0.5, 0.99, 1.0, 1.1, 1.2, 2.0, 10.0, 1000.0};

}  // namespace

// ---------------------------------------------------------------- (a) shortest path
TEST_CASE("App. B.1 (a): without H the fixed point depends on V0 - stay iff V0(1) >= b", "[rl][tabular][app-b]") {
  const FiniteMdp mdp = shortest_path_mdp(ShortestPathParameters{});  // b = 1, c = 0
  for (double v0 : sweep) {
    const TabularResult r = solve(mdp, v0, vi(1.0, HTermMode::none));
    INFO("V0(1) = " << v0);
    REQUIRE(r.status == Status::converged);
    if (v0 >= 1.0) {
      CHECK(r.policy[1] == stay);
      CHECK(r.values[1] == v0);  // every V(1) >= b is a fixed point of V(1) = max{V(1), b}
      CHECK_FALSE(policy_terminates(mdp, r.policy, 1));
    } else {
      CHECK(r.policy[1] == go);
      CHECK(r.values[1] == 1.0);
      CHECK(policy_terminates(mdp, r.policy, 1));
    }
  }
}

TEST_CASE("App. B.1 (a): with the paper's H(1) = -sum b the policy goes to 0 from every V0", "[rl][tabular][app-b]") {
  const FiniteMdp mdp = shortest_path_mdp(ShortestPathParameters{});
  for (double v0 : sweep) {
    const TabularResult r = solve(mdp, v0, vi(1.0, HTermMode::paper_divergent));
    INFO("V0(1) = " << v0);
    REQUIRE(r.status == Status::converged);
    CHECK(r.policy[1] == go);
    CHECK(r.values[1] == 1.0);
  }
  // with H truncated at K the first policy still stays when V0(1) - lambda K b > b: for V0 = 1000
  // it goes at sweep ceil((V0 - b) / (lambda K b)) = ceil(999 / 2) = 500 (the paper's K -> infinity
  // makes that the first sweep)
  const TabularResult slow = solve(mdp, 1000.0, vi(1.0, HTermMode::paper_divergent));
  REQUIRE(slow.policy_change_iterations.size() == 2);
  CHECK(slow.policy_change_iterations[1] == 500);
}

TEST_CASE("App. B.1 (a) fails for Eq. 4-6's H-term when V0(1) > (1 + lambda) b", "[rl][tabular][app-b]") {
  // The H-term of Eq. 4-6 is minus the K-step segment return: staying earns 0, going earns b, so
  // the actor's score is V(1) for staying and b + lambda b for going: it goes only from
  // V0(1) < (1 + lambda) b = 1.125. Above that, staying is a fixed point as without H.
  const FiniteMdp mdp = shortest_path_mdp(ShortestPathParameters{});
  for (double v0 : sweep) {
    const TabularResult r = solve(mdp, v0, vi(1.0, HTermMode::segment_return));
    INFO("V0(1) = " << v0);
    REQUIRE(r.status == Status::converged);
    CHECK(r.policy[1] == (v0 < 1.125 ? go : stay));
    CHECK(policy_terminates(mdp, r.policy, 1) == (v0 < 1.125));
  }
}

TEST_CASE("App. B.2 (a) fails: for gamma < 1 Bellman's equation has one fixed point and it stays", "[rl][tabular][app-b]") {
  // Fig. 4a: c = 0.2 > (1 - gamma) b = 0.1. The paper says every V(1) >= (b - c) / gamma solves
  // V(1) = max{c + gamma V(1), b} and V0(1) < b leads to the terminal state; but the operator is
  // a gamma-contraction, so from every V0 value iteration reaches V*(1) = c / (1 - gamma) = 2 > b
  // with the staying policy. Neither H-term reading changes what the true optimum is; only the
  // paper's divergent H overrides it.
  ShortestPathParameters parameters;
  parameters.c = 0.2;
  const FiniteMdp mdp = shortest_path_mdp(parameters);
  for (double v0 : sweep) {
    INFO("V0(1) = " << v0);
    const TabularResult plain = solve(mdp, v0, vi(0.9, HTermMode::none));
    REQUIRE(plain.status == Status::converged);
    CHECK(plain.values[1] == Approx(2.0).epsilon(1e-10));
    CHECK(plain.policy[1] == stay);
    const TabularResult segment = solve(mdp, v0, vi(0.9, HTermMode::segment_return));
    REQUIRE(segment.status == Status::converged);
    CHECK(segment.policy[1] == stay);
    const TabularResult paper = solve(mdp, v0, vi(0.9, HTermMode::paper_divergent));
    REQUIRE(paper.status == Status::converged);
    CHECK(paper.policy[1] == go);  // App. B.2 (a)'s conclusion, with H(1) = -infinity
  }
  // The paper's "if V0(1) >= b the agent stays; otherwise it drives to 0" holds for the first sweep only.
  CHECK(solve(mdp, 0.0, vi(0.9, HTermMode::none, 1)).policy[1] == go);
  CHECK(solve(mdp, 1.0, vi(0.9, HTermMode::none, 1)).policy[1] == stay);
}

// ---------------------------------------------------------------- (b) blackmailer
TEST_CASE("App. B.1 (b): without H demands stay minimal from V0(1) > 1 and a = 1 from V0(1) <= 1", "[rl][tabular][app-b]") {
  const FiniteMdp mdp = blackmailer_mdp(BlackmailerParameters{});  // demands 1 ... 0.001
  const double smallest = mdp.action_values.back();
  for (double v0 : sweep) {
    INFO("V0(1) = " << v0);
    const TabularResult r = solve(mdp, v0, vi(1.0, HTermMode::none, 5000));
    if (v0 <= 1.0) {
      REQUIRE(r.status == Status::converged);
      CHECK(mdp.action_values[static_cast<std::size_t>(r.policy[1])] == 1.0);
      CHECK(r.values[1] == Approx(1.0).epsilon(1e-12));
    } else {
      // V_t(1) = 1 + (V0 - 1)(1 - a_min)^t > 1: the greedy demand stays at the smallest one
      CHECK(mdp.action_values[static_cast<std::size_t>(r.policy[1])] == smallest);
      CHECK(r.values[1] == Approx(1.0 + (v0 - 1.0) * std::pow(1.0 - smallest, 5000.0)).epsilon(1e-9));
    }
  }
}

TEST_CASE("App. B.1 (b): with either H-term the demand becomes a = 1 from every V0", "[rl][tabular][app-b]") {
  const FiniteMdp mdp = blackmailer_mdp(BlackmailerParameters{});
  for (double v0 : sweep) {
    INFO("V0(1) = " << v0);
    for (HTermMode mode : {HTermMode::paper_divergent, HTermMode::segment_return}) {
      const TabularResult r = solve(mdp, v0, vi(1.0, mode, 200000));
      REQUIRE(r.status == Status::converged);
      CHECK(mdp.action_values[static_cast<std::size_t>(r.policy[1])] == 1.0);
    }
  }
  // Eq. 4-6's H-term switches only once V_t(1) < 1 + lambda (1 - G), G ~ 15 a_min: from V0 = 5 that
  // takes thousands of sweeps (it holds on a grid because a_min > 0; with the paper's a -> 0 never)
  const TabularResult slow = solve(mdp, 5.0, vi(1.0, HTermMode::segment_return, 200000));
  REQUIRE(slow.policy_change_iterations.size() == 2);
  CHECK(slow.policy_change_iterations[1] > 3000);
}

TEST_CASE("App. B.2 (b): from V0(1) = c > 1 the demand is a -> 0 for k <= -ceil(log_gamma c)", "[rl][tabular][app-b]") {
  // gamma = 0.9, c = 5: -log_gamma c = 15.28. The greedy demand at sweep k uses V_{k-1} ~ c gamma^(k-1)
  // and becomes 1 once c gamma^k <= 1, i.e. at k = 16 = -ceil(log_gamma c) + 1: the first bullet's
  // K0 = -ceil(log_gamma c) is right, the later paragraph's K0 = -floor(log_gamma c) = 16 is one too late.
  BlackmailerParameters parameters;
  parameters.min_demand = 1e-9;
  const FiniteMdp mdp = blackmailer_mdp(parameters);
  const double c = 5.0, gamma = 0.9;
  const double log_gamma_c = std::log(c) / std::log(gamma);
  const TabularResult r = solve(mdp, c, vi(gamma, HTermMode::none, 1000));
  REQUIRE(r.status == Status::converged);
  REQUIRE(r.policy_change_iterations.size() == 2);
  CHECK(r.policy_change_iterations[1] == static_cast<Index>(-std::ceil(log_gamma_c)) + 1);
  CHECK(r.policy_change_iterations[1] != static_cast<Index>(-std::floor(log_gamma_c)) + 1);
  CHECK(mdp.action_values[static_cast<std::size_t>(r.policy[1])] == 1.0);
  // and from c <= 1 it demands a = 1 from the first sweep
  const TabularResult low = solve(mdp, 1.0, vi(gamma, HTermMode::none, 1000));
  REQUIRE(low.policy_change_iterations.size() == 1);
  CHECK(mdp.action_values[static_cast<std::size_t>(low.policy[1])] == 1.0);
  // App. B.2 (b) with H: "the policy always drives to terminal state 0 at step 1" needs H(1) = -infinity;
  // truncated at K it holds at step 1 for gamma (V0 + lambda H(1)) <= 1, i.e. V0 <= 1/gamma + 2
  const TabularResult h_small = solve(mdp, 3.0, vi(gamma, HTermMode::paper_divergent, 1000));
  REQUIRE(h_small.policy_change_iterations.size() == 1);
  const TabularResult h_large = solve(mdp, 10.0, vi(gamma, HTermMode::paper_divergent, 1000));
  CHECK(h_large.policy_change_iterations.size() == 2);
  CHECK(mdp.action_values[static_cast<std::size_t>(h_large.policy[1])] == 1.0);
}

// ---------------------------------------------------------------- (c) optimal stopping
namespace {
OptimalStoppingGrid stopping_grid(double radius) {
  OptimalStoppingGrid grid;
  grid.directions = 8;  // ray 0 (angle 0) lies in the cone of half-width pi/8, the others do not
  grid.depth = 12;
  grid.radius = radius;
  return grid;
}
}  // namespace

TEST_CASE("App. B.1 (c): without H continue inside radius (1 - alpha) c and stop outside and in the cone", "[rl][tabular][app-b]") {
  const OptimalStoppingParameters parameters;  // alpha = 0.5, c = 1: radius 0.5
  const OptimalStoppingGrid grid = stopping_grid(1.9);  // points 1.9, 0.95, 0.475, ...
  const FiniteMdp mdp = optimal_stopping_mdp(parameters, grid);
  const TabularResult r = solve(mdp, 0.0, vi(1.0, HTermMode::none));
  REQUIRE(r.status == Status::converged);
  for (Index ray = 0; ray < grid.directions; ++ray) {
    for (Index point = 0; point < grid.depth; ++point) {
      const double norm = grid.radius * std::pow(parameters.alpha, static_cast<double>(point));
      const Index expected = (ray == 0 || norm > 0.5) ? OptimalStoppingParameters::stop_action
                                                      : OptimalStoppingParameters::continue_action;
      INFO("ray " << ray << " |x| = " << norm);
      CHECK(r.policy[static_cast<std::size_t>(optimal_stopping_state(grid, ray, point))] == expected);
    }
  }
  // the continuing policy never terminates, the cone's does
  CHECK_FALSE(policy_terminates(mdp, r.policy, optimal_stopping_state(grid, 1, 2)));
  CHECK(policy_terminates(mdp, r.policy, optimal_stopping_state(grid, 0, 2)));
  // Bellman's equation has more fixed points: V0 = 2 at every live state (the never-reached limit
  // point keeps it) moves the continuation region out to |x| < (1 - alpha)(c + 2) = 1.5
  const TabularResult shifted = solve(mdp, 2.0, vi(1.0, HTermMode::none));
  REQUIRE(shifted.status == Status::converged);
  CHECK(shifted.policy[static_cast<std::size_t>(optimal_stopping_state(grid, 1, 1))] ==
        OptimalStoppingParameters::continue_action);  // |x| = 0.95
  CHECK(shifted.policy[static_cast<std::size_t>(optimal_stopping_state(grid, 1, 0))] ==
        OptimalStoppingParameters::stop_action);  // |x| = 1.9
  CHECK(shifted.policy[static_cast<std::size_t>(optimal_stopping_state(grid, 0, 1))] ==
        OptimalStoppingParameters::stop_action);  // the cone: unique fixed point
}

TEST_CASE("App. B.1 (c): the paper's H makes every point jump to 0 but Eq. 4-6's H-term does not", "[rl][tabular][app-b]") {
  const OptimalStoppingParameters parameters;
  const OptimalStoppingGrid grid = stopping_grid(1.9);
  const FiniteMdp mdp = optimal_stopping_mdp(parameters, grid);
  for (double v0 : {0.0, 2.0, 10.0}) {
    INFO("V0 = " << v0);
    const TabularResult paper = solve(mdp, v0, vi(1.0, HTermMode::paper_divergent));
    REQUIRE(paper.status == Status::converged);
    for (Index s = 1; s < mdp.state_count; ++s) CHECK(paper.policy[static_cast<std::size_t>(s)] == OptimalStoppingParameters::stop_action);
    // Continuing inside the disk has the higher K-step segment return (-|x| (1 - alpha^K) / (1 - alpha)
    // > -c), so the segment-return H-term keeps the non-terminating policy there.
    const TabularResult segment = solve(mdp, v0, vi(1.0, HTermMode::segment_return));
    REQUIRE(segment.status == Status::converged);
    CHECK_FALSE(policy_terminates(mdp, segment.policy, optimal_stopping_state(grid, 1, 2)));
  }
}

TEST_CASE("App. B.2 (c) fails: for gamma < 1 the continuation radius is (1 - gamma alpha) c", "[rl][tabular][app-b]") {
  // V(x) = max{-c, -|x| + gamma V(alpha x)}: continuing forever is worth -|x| / (1 - gamma alpha),
  // so the boundary is |x| = (1 - gamma alpha) c = 0.55 for gamma = 0.9, not (1 - alpha) c = 0.5.
  const OptimalStoppingParameters parameters;
  const OptimalStoppingGrid grid = stopping_grid(2.08);  // points 2.08, 1.04, 0.52, ...
  const FiniteMdp mdp = optimal_stopping_mdp(parameters, grid, 0.9);
  const TabularResult r = solve(mdp, 0.0, vi(0.9, HTermMode::none));
  REQUIRE(r.status == Status::converged);
  CHECK(r.policy[static_cast<std::size_t>(optimal_stopping_state(grid, 1, 2))] == OptimalStoppingParameters::continue_action);
  CHECK(r.policy[static_cast<std::size_t>(optimal_stopping_state(grid, 1, 1))] == OptimalStoppingParameters::stop_action);
  // and the fixed point is unique: V0 = 2 gives the same policy
  CHECK(solve(mdp, 2.0, vi(0.9, HTermMode::none)).policy == r.policy);
}

// ---------------------------------------------------------------- Q-learning
TEST_CASE("Q-learning on the shortest path keeps staying from Q0 > b unless the paper's H is added", "[rl][tabular][app-b]") {
  const FiniteMdp mdp = shortest_path_mdp(ShortestPathParameters{});
  QLearningParameters p;
  p.episodes = 500;
  for (double q0 : {0.0, 0.5, 2.0, 5.0}) {
    INFO("Q0 = " << q0);
    p.seed = 11;
    p.h_term.mode = HTermMode::none;
    const QLearningResult plain = q_learning(mdp, q0, p);
    CHECK(plain.policy[1] == (q0 > 1.0 ? stay : go));
    if (q0 > 1.0) CHECK(plain.q(1, stay) == Approx(q0).epsilon(1e-12));  // target 0 + max Q(1, .) = Q0
    CHECK(plain.q(1, go) == Approx(1.0).epsilon(1e-6));
    p.h_term.mode = HTermMode::paper_divergent;
    const QLearningResult with_h = q_learning(mdp, q0, p);
    CHECK(with_h.policy[1] == go);
  }
  p.h_term.mode = HTermMode::none;
  CHECK(q_learning(mdp, 2.0, p).q == q_learning(mdp, 2.0, p).q);  // same seed, same table
}

TEST_CASE("Q-learning on the blackmailer follows value iteration's picture", "[rl][tabular][app-b]") {
  BlackmailerParameters parameters;
  parameters.min_demand = 0.05;
  const FiniteMdp mdp = blackmailer_mdp(parameters, 5);
  QLearningParameters p;
  p.episodes = 3000;
  p.seed = 3;
  // gamma = 1: Q*(1, a) = 1 for every demand (all tied), so only the optimistic start is tested there;
  // gamma = 0.9: Q*(1, a) = 0.9 + 0.1 a, a = 1 is the unique optimum
  p.gamma = 0.9;
  const QLearningResult discounted = q_learning(mdp, 0.0, p);
  CHECK(mdp.action_values[static_cast<std::size_t>(discounted.policy[1])] == 1.0);
  p.gamma = 1.0;
  p.h_term.mode = HTermMode::paper_divergent;
  const QLearningResult high_h = q_learning(mdp, 20.0, p);
  CHECK(mdp.action_values[static_cast<std::size_t>(high_h.policy[1])] == 1.0);
  // Without H at gamma = 1 every demand has Q*(1, a) = 1: sampled Q-learning ends among tied
  // actions, so which one it picks from Q0 = 20 depends on the seed and is not asserted.
}

TEST_CASE("the tabular H-term through the engine equals the segment-return dynamic programming", "[rl][tabular]") {
  // H^pi(s, a) from the segment Hamiltonian's gradient (connected_segment_tensor, the engine's
  // chain energy) against -G^pi_K(s, a) from the DP bellman.hpp used before, on the three App. B
  // MDPs, for gamma = 1 and 0.9, K = 1, 3, 16 and seeded random deterministic policies.
  Rng rng(11);
  for (double gamma : {1.0, 0.9}) {
    for (const char* problem : {"shortest-path", "blackmailer", "optimal-stopping"}) {
      const FiniteMdp mdp = app_b_mdp(problem, gamma);
      for (Index k : {1, 3, 16}) {
        const TabularSegmentHamiltonian hamiltonian(mdp, gamma, k);
        for (int trial = 0; trial < 5; ++trial) {
          std::vector<Index> policy(static_cast<std::size_t>(mdp.state_count), -1);
          for (Index s = 0; s < mdp.state_count; ++s)
            if (!mdp.is_terminal(s))
              policy[static_cast<std::size_t>(s)] =
                  static_cast<Index>(uniform_index(rng, static_cast<std::uint64_t>(mdp.action_count)));
          Matrix<double> h_term;
          const double total = hamiltonian.evaluate(policy, h_term);
          const Matrix<double> reference = dp_segment_returns(mdp, policy, gamma, k);
          INFO(problem << ", gamma " << gamma << ", K " << k << ", trial " << trial);
          REQUIRE(h_term.rows() == mdp.state_count);
          REQUIRE(h_term.cols() == mdp.action_count);
          const double scale = 1.0 + reference.cwiseAbs().maxCoeff();
          CHECK((h_term + reference).cwiseAbs().maxCoeff() <= 1e-13 * scale);
          // the energy is -sum_s G^pi_K(s, pi(s)) over the live states
          double expected = 0;
          for (Index s = 0; s < mdp.state_count; ++s)
            if (!mdp.is_terminal(s)) expected -= reference(s, policy[static_cast<std::size_t>(s)]);
          CHECK(total == Approx(expected).epsilon(1e-13).margin(1e-13));
        }
      }
    }
  }
  REQUIRE_INVALID(TabularSegmentHamiltonian(app_b_mdp("shortest-path", 1.0), 1.0, 0), "segment_length");
  Matrix<double> unused;
  REQUIRE_INVALID(TabularSegmentHamiltonian(app_b_mdp("shortest-path", 1.0), 1.0, 2).evaluate({0}, unused),
                  "policy must have one action per state");
}

TEST_CASE("bad tabular input is rejected", "[rl][tabular]") {
  const FiniteMdp mdp = shortest_path_mdp(ShortestPathParameters{});
  REQUIRE_INVALID(value_iteration(mdp, Vector<double>::Zero(3), ValueIterationParameters{}), "value_iteration",
                  "initial_values must have 2 entries");
  REQUIRE_INVALID(value_iteration(mdp, Vector<double>::Constant(2, std::nan("")), ValueIterationParameters{}),
                  "initial_values contains NaN");
  ValueIterationParameters bad;
  bad.gamma = 0;
  REQUIRE_INVALID(bad.validate(), "ValueIterationParameters", "gamma must lie in (0, 1]");
  bad = {};
  bad.h_term.mode = HTermMode::segment_return;
  bad.h_term.lambda = -1;
  REQUIRE_INVALID(bad.validate(), "TabularHTerm", "lambda");
  QLearningParameters q;
  q.h_term.mode = HTermMode::segment_return;
  REQUIRE_INVALID(q.validate(), "QLearningParameters", "segment_return is available in value_iteration only");
  FiniteMdp broken = mdp;
  broken.outcomes(1, 0) = {{1, 0.5, 0.0}};
  REQUIRE_INVALID(broken.validate(), "FiniteMdp", "sum to 0.5");
  REQUIRE_INVALID(blackmailer_mdp(BlackmailerParameters{}, 1), "blackmailer_mdp", "demands must be >= 2");
}
