// Generalized advantage estimation (kspin/rl/train/gae.hpp) against the explicit sum
// A_t = sum_l (gamma lambda)^l delta_{t+l} over the rest of the episode.
#include "support/helpers.hpp"

#include <kspin/rl/rl.hpp>

#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::rl;
using namespace kspin::testing;

TEST_CASE("GAE equals the discounted sum of TD errors within each episode", "[rl][gae]") {
  kspin::Rng gen(1);
  const Index steps = 9, envs = 3;
  const Matrix<double> rewards = random_matrix<double>(steps, envs, gen);
  const Matrix<double> values = random_matrix<double>(steps, envs, gen);
  const Matrix<double> next_values = random_matrix<double>(steps, envs, gen);
  BoolMatrix terminated = BoolMatrix::Constant(steps, envs, false), truncated = terminated;
  terminated(2, 0) = true;  // env 0: episode ends by termination after step 2
  truncated(5, 1) = true;   // env 1: time limit after step 5
  terminated(4, 2) = truncated(4, 2) = true;  // both at once: no bootstrap
  GaeParameters parameters{0.9, 0.8};
  Matrix<double> advantages(steps, envs), returns(steps, envs);
  compute_gae(rewards, values, next_values, terminated, truncated, parameters, advantages, returns);
  for (Index n = 0; n < envs; ++n) {
    for (Index t = 0; t < steps; ++t) {
      double expected = 0, weight = 1;
      for (Index u = t; u < steps; ++u) {
        const double bootstrap = terminated(u, n) ? 0.0 : next_values(u, n);
        expected += weight * (rewards(u, n) + 0.9 * bootstrap - values(u, n));
        if (terminated(u, n) || truncated(u, n)) break;
        weight *= 0.72;
      }
      INFO("t = " << t << ", env " << n);
      CHECK(advantages(t, n) == Approx(expected).epsilon(1e-13));
      CHECK(returns(t, n) == Approx(expected + values(t, n)).epsilon(1e-13));
    }
  }
  // lambda = 1, no episode end and V'_t = V(s_{t+1}): A_0 + V_0 telescopes to the discounted
  // return bootstrapped at the end
  GaeParameters monte_carlo{0.5, 1.0};
  const BoolMatrix none = BoolMatrix::Constant(3, 1, false);
  Matrix<double> r(3, 1), v(3, 1), nv(3, 1), a(3, 1), g(3, 1);
  r << 1, 2, 4;
  v << 3, -1, 6;
  nv << -1, 6, 8;
  compute_gae(r, v, nv, none, none, monte_carlo, a, g);
  CHECK(g(0, 0) == Approx(1 + 0.5 * 2 + 0.25 * 4 + 0.125 * 8).epsilon(1e-15));
}

TEST_CASE("bad GAE input is rejected", "[rl][gae]") {
  const Matrix<double> m = Matrix<double>::Zero(4, 2);
  const BoolMatrix flags = BoolMatrix::Constant(4, 2, false);
  Matrix<double> a(4, 2), g(4, 2), wrong(3, 2);
  REQUIRE_INVALID(compute_gae(m, Matrix<double>::Zero(4, 3), m, flags, flags, GaeParameters{}, a, g), "compute_gae",
                  "values must be 4 x 2");
  REQUIRE_INVALID(compute_gae(m, m, m, BoolMatrix::Constant(4, 1, false), flags, GaeParameters{}, a, g),
                  "terminated must be 4 x 2");
  REQUIRE_INVALID(compute_gae(m, m, m, flags, flags, GaeParameters{}, wrong, g), "advantages must be 4 x 2");
  Matrix<double> nan = m;
  nan(1, 1) = std::nan("");
  REQUIRE_INVALID(compute_gae(nan, m, m, flags, flags, GaeParameters{}, a, g), "rewards contains NaN");
  REQUIRE_INVALID(compute_gae(m, m, m, flags, flags, GaeParameters{0.9, 1.5}, a, g), "GaeParameters", "lambda");
}
