// Graphs (kspin/core/graph.hpp): symmetric adjacency from edges and its validation.
#include "support/helpers.hpp"

#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::testing;

TEST_CASE("symmetric_adjacency builds W(u v) = W(v u) = w", "[graph]") {
  const auto w = symmetric_adjacency(4, {{0, 1, 2.0}, {3, 1, -0.5}});
  CHECK(w.nonZeros() == 4);
  CHECK(w.coeff(0, 1) == 2.0);
  CHECK(w.coeff(1, 0) == 2.0);
  CHECK(w.coeff(1, 3) == -0.5);
  CHECK(w.coeff(2, 2) == 0.0);
  CHECK(symmetric_adjacency(3, {}).nonZeros() == 0);  // isolated vertices only
}

TEST_CASE("bad graphs throw std::invalid_argument naming the edge", "[graph][errors]") {
  REQUIRE_INVALID(symmetric_adjacency(0, {}), "vertex_count", "empty");
  REQUIRE_INVALID(symmetric_adjacency(3, {{0, 3, 1.0}}), "edges[0]", "vertex id");
  REQUIRE_INVALID(symmetric_adjacency(3, {{0, 1, 1.0}, {-1, 1, 1.0}}), "edges[1]", "vertex id");
  REQUIRE_INVALID(symmetric_adjacency(3, {{2, 2, 1.0}}), "edges[0]", "self-loop");
  REQUIRE_INVALID(symmetric_adjacency(3, {{0, 1, 1.0}, {1, 2, 1.0}, {1, 0, 1.0}}), "edges[2]", "duplicates edges[0]");
  REQUIRE_INVALID(symmetric_adjacency(3, {{0, 1, std::nan("")}}), "edges[0]", "NaN");
  // Finite weights whose sum overflows (a CLI probe's finding: kspin-maxcut printed "cut inf")
  REQUIRE_INVALID(symmetric_adjacency(3, {{0, 1, 6e306}, {1, 2, -6e306}}), "symmetric_adjacency",
                  "the weights' absolute sum exceeds 1e307 at edges[1]");
  CHECK(symmetric_adjacency(3, {{0, 1, 5e306}, {1, 2, -5e306}}).nonZeros() == 4);
}

TEST_CASE("spectral_radius_estimate reports its iterations and convergence", "[graph]") {
  const SparseTransfer<double> path(symmetric_adjacency(4, {{0, 1, 1.0}, {1, 2, 1.0}, {2, 3, 1.0}}));
  const auto estimate = spectral_radius_estimate(path);
  CHECK(estimate.status == Status::converged);
  CHECK(estimate.iterations > 1);
  CHECK(estimate.value == Approx((1.0 + std::sqrt(5.0)) / 2.0).epsilon(1e-8));
  PowerIterationParameters short_run;
  short_run.max_iterations = 2;
  const auto cut_short = spectral_radius_estimate(path, short_run);
  CHECK(cut_short.status == Status::iteration_limit);
  CHECK(cut_short.iterations == 2);
  CHECK(cut_short.value <= estimate.value + 1e-12);  // a lower bound for a symmetric operator
  CHECK(spectral_radius(SparseTransfer<double>(symmetric_adjacency(3, {{0, 1, 0.0}}))) == 0.0);
  // A deadline: asked after each product, it ends the iteration with the estimate so far.
  int asked = 0;
  const auto stopped = spectral_radius_estimate(path, PowerIterationParameters{}, [&] { return ++asked == 3; });
  CHECK(stopped.status == Status::stopped_by_callback);
  CHECK(stopped.iterations == 3);
  CHECK(asked == 3);
  CHECK(stopped.value > 0);
  CHECK(stopped.value <= estimate.value + 1e-12);
  // Never stopping is the estimate without a predicate, to the last bit.
  const auto never = spectral_radius_estimate(path, PowerIterationParameters{}, [] { return false; });
  CHECK(never.value == estimate.value);
  CHECK(never.iterations == estimate.iterations);
}
