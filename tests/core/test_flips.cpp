// Single-flip deltas (kspin/core/flips.hpp) against recomputed energies.
#include "support/helpers.hpp"

#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::testing;

TEST_CASE("single-flip deltas equal recomputed energies after the flip", "[domains][flips]") {
  Rng rng(4);
  for (Index n = 2; n <= 7; ++n) {
    const auto edges = random_edges(n, 0.5, rng, true);
    GraphCouplingParameters parameters;
    parameters.gamma = 0.7;
    const auto tensor = graph_replica_tensor(n, edges, parameters);
    const auto hamiltonian =
        make_hamiltonian(tensor, IsingQuadratic<double>(tensor.adjacency(), 0.5), LinearField<double>(random_vector<double>(n, rng)));
    for (Index replicas = 1; replicas <= 4; ++replicas) {
      // Ising
      const Matrix<double> s = random_ising(n, replicas, rng);
      const Matrix<double> deltas = single_flip_deltas(hamiltonian, Ising<double>{}, s);
      const double base = energy(hamiltonian, s);
      // Binary, on a factored tensor with random factors
      Matrix<double> b = (s.array() + 1.0).matrix() / 2.0;
      const auto random_tensor = FactoredPathTensor<DenseTransfer<double>>(
          DenseTransfer<double>(random_matrix<double>(n, n, rng)), random_vector<double>(replicas, rng),
          random_vector<double>(n, rng), random_matrix<double>(n, replicas, rng));
      const auto binary_h = make_hamiltonian(random_tensor);
      const Matrix<double> binary_deltas = single_flip_deltas(binary_h, Binary<double>{}, b);
      const double binary_base = energy(binary_h, b);
      for (Index k = 0; k < replicas; ++k) {
        for (Index j = 0; j < n; ++j) {
          Matrix<double> flipped = s;
          flipped(j, k) = -flipped(j, k);
          CHECK(deltas(j, k) == Approx(energy(hamiltonian, flipped) - base).margin(1e-12));
          Matrix<double> binary_flipped = b;
          binary_flipped(j, k) = 1.0 - binary_flipped(j, k);
          CHECK(binary_deltas(j, k) == Approx(energy(binary_h, binary_flipped) - binary_base).margin(1e-12));
        }
      }
    }
  }
  const auto tensor = graph_replica_tensor(2, {{0, 1, 1.0}});
  REQUIRE_INVALID(single_flip_deltas(make_hamiltonian(tensor), Ising<double>{}, Matrix<double>::Zero(2, 2)),
                  "Ising", "{-1, +1}");
}
