// The paper's worked example: the Fig. 7 graph, its Ising energy (Eq. 13) and the two-replica
// K-spin energy (Eq. 16), for every spin configuration.
//
// The graph is the one of Eq. 13: E = {(1,2), (1,4), (2,3), (2,4), (3,5), (4,5)}. (The sentence
// before Eq. 13 lists (3,4) instead of (4,5) and then names seven weights; Eq. 13 and Eq. 16
// both use the six edges above, so those are the graph.) Eq. 16 as printed has 11 cross terms
// but the six edges give 12 ordered pairs: x_4^1 x_1^2 is missing. The tests below check the
// engine against Eq. 16 with that term restored, and that the printed form differs from the
// engine by exactly that term.
#include "support/helpers.hpp"

#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::testing;

namespace {
const std::vector<WeightedEdge> fig7_edges{{0, 1, 1.0}, {0, 3, 1.0}, {1, 2, 1.0}, {1, 3, 1.0}, {2, 4, 1.0}, {3, 4, 1.0}};

// Eq. 13, with the paper's 1-based names x1..x5.
double eq13(const Vector<double>& x) {
  const double x1 = x[0], x2 = x[1], x3 = x[2], x4 = x[3], x5 = x[4];
  return x1 * x2 + x1 * x4 + x2 * x3 + x2 * x4 + x3 * x5 + x4 * x5;
}

// The cross terms of Eq. 16 exactly as printed (11 of them).
double eq16_printed_cross(const Matrix<double>& x) {
  auto a = [&](int i) { return x(i - 1, 0); };  // x_i^1
  auto b = [&](int i) { return x(i - 1, 1); };  // x_i^2
  return a(1) * b(2) + a(1) * b(4) + a(2) * b(1) + a(2) * b(3) + a(2) * b(4) + a(3) * b(2) + a(3) * b(5) +
         a(4) * b(2) + a(4) * b(5) + a(5) * b(3) + a(5) * b(4);
}

Matrix<double> configuration(unsigned mask, Index n, Index replicas) {
  Matrix<double> x(n, replicas);
  for (Index i = 0; i < n * replicas; ++i) x(i) = ((mask >> i) & 1u) ? 1.0 : -1.0;
  return x;
}
}  // namespace

TEST_CASE("Fig. 7 - Eq. 13: the engine's one-replica energy is the printed polynomial", "[paper]") {
  const auto tensor = graph_replica_tensor(5, fig7_edges);
  const auto hamiltonian = make_hamiltonian(tensor, IsingQuadratic<double>(tensor.adjacency()));
  double lowest = 1e9;
  for (unsigned mask = 0; mask < 32; ++mask) {
    const Matrix<double> x = configuration(mask, 5, 1);
    CHECK(energy(hamiltonian, x) == eq13(x.col(0)));
    lowest = std::min(lowest, energy(hamiltonian, x));
  }
  // The ground state: 1 uncut - 5 cut edges (the triangle 1-2-4 keeps one edge uncut).
  CHECK(lowest == -4.0);
  Rng rng(7);
  const Matrix<double> relaxed = random_matrix<double>(5, 1, rng);
  CHECK(energy(hamiltonian, relaxed) == Approx(eq13(relaxed.col(0))).epsilon(1e-15));
}

TEST_CASE("Fig. 7 - Eq. 16: the two-replica K-spin energy - with the missing term x_4^1 x_1^2 restored", "[paper]") {
  for (double gamma : {1.0, 0.5}) {  // K = 2: gamma^{K-k} = gamma^0 for the only path length k = 2
    GraphCouplingParameters parameters;
    parameters.gamma = gamma;
    const auto tensor = graph_replica_tensor(5, fig7_edges, parameters);
    const auto hamiltonian = make_hamiltonian(tensor, IsingQuadratic<double>(tensor.adjacency()));
    for (unsigned mask = 0; mask < 1024; ++mask) {
      const Matrix<double> x = configuration(mask, 5, 2);
      const double missing = x(3, 0) * x(0, 1);  // x_4^1 x_1^2
      const double eq16 = eq13(x.col(0)) + eq13(x.col(1)) + eq16_printed_cross(x) + missing;
      CHECK(energy(hamiltonian, x) == eq16);
      CHECK(energy(hamiltonian, x) - (eq13(x.col(0)) + eq13(x.col(1)) + eq16_printed_cross(x)) == missing);
    }
  }
}
