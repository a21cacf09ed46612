// The hot path allocates nothing once a ChainWorkspace (or a SpinProblem) has warmed up: neither
// Eigen heap memory (EIGEN_RUNTIME_NO_MALLOC turns any into an exception here) nor operator new
// (error messages, std::vector, ...), which this executable counts. Built as its own test program
// because both hooks are global.
#include "support/allocation_probe.hpp"

using namespace kspin;
using namespace kspin::testing;

TEST_CASE("the engine and SpinProblem allocate nothing after warm-up", "[allocations]") {
  Rng rng(1);
  const Index n = 50, replicas = 8;
  GraphCouplingParameters parameters;
  parameters.gamma = 0.9;
  parameters.normalization = CouplingNormalization::max_degree;
  const auto tensor = graph_replica_tensor(n, random_edges(n, 0.2, rng, true), parameters);
  auto user = make_local_energy<double>(n, [](ConstVectorRef<double> x, VectorRef<double> g) {
    g = 2.0 * x;
    return x.squaredNorm();
  });
  const auto hamiltonian = make_hamiltonian(tensor, IsingQuadratic<double>(tensor.adjacency()),
                                            LinearField<double>(random_vector<double>(n, rng)), user);
  const Matrix<double> spins = random_matrix<double>(n, replicas, rng);
  Matrix<double> grad(n, replicas);
  ChainWorkspace<double> work;
  CHECK(allocations_of([&] { energy_with_gradient(hamiltonian, spins, grad, work); }) == 0);
  CHECK(allocations_of([&] { energy(hamiltonian, spins, work); }) == 0);

  const auto factored = make_hamiltonian(FactoredPathTensor<DenseTransfer<double>>(
      DenseTransfer<double>(random_matrix<double>(n, n, rng)), random_vector<double>(replicas, rng),
      random_vector<double>(n, rng), random_matrix<double>(n, replicas, rng)));
  CHECK(allocations_of([&] { energy_with_gradient(factored, spins, grad, work); }) == 0);

  const auto segment = make_hamiltonian(SegmentRewardTensor<double>(random_vector<double>(n, rng), 0.99));
  CHECK(allocations_of([&] { energy_with_gradient(segment, spins, grad, work); }) == 0);

  auto problem = make_problem(hamiltonian, Box<double>{});
  CHECK(allocations_of([&] { problem.evaluate_with_gradient(spins, grad); }) == 0);
}

TEST_CASE("the allocation probe itself detects allocations", "[allocations]") {
  CHECK_THROWS_AS(allocations_of([] { Matrix<double> m(10, 10); }), EigenAllocation);
  if (counts_operator_new) CHECK(allocations_of([] { std::vector<int> v(3); }) == 1);
}
