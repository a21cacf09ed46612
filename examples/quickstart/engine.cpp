// The engine: relaxed K-replica Max-Cut on a 4-cycle (Eq. 12-15), and the H-term gradient of Eq. 5.
#include <kspin/core/core.hpp>

#include <iostream>

void use_the_engine() {
  // A 4-cycle 0-1-2-3-0; its maximum cut (4) puts 0, 2 on one side and 1, 3 on the other.
  const std::vector<kspin::WeightedEdge> edges{{0, 1, 1.0}, {1, 2, 1.0}, {2, 3, 1.0}, {3, 0, 1.0}};
  kspin::GraphCouplingParameters coupling;
  coupling.gamma = 0.9;
  coupling.normalization = kspin::CouplingNormalization::spectral_radius;
  const auto tensor = kspin::graph_replica_tensor(4, edges, coupling);  // J of Eq. 15
  const auto hamiltonian = kspin::make_hamiltonian(tensor, kspin::IsingQuadratic<double>(tensor.adjacency()));

  // K = 3 replicas of relaxed spins x = tanh(theta), minimized with Adam.
  auto problem = kspin::make_problem(hamiltonian, kspin::Box<double>{});
  kspin::Matrix<double> theta(4, 3);
  theta << 0.1, -0.2, 0.05, -0.1, 0.1, 0.2, 0.2, 0.1, -0.1, 0.1, -0.05, 0.1;
  const kspin::OptimizationResult result = kspin::Adam().optimize(problem, theta);
  problem.evaluate(theta);
  const kspin::Matrix<double> spins = kspin::round_spins(kspin::Box<double>{}, problem.spins());
  std::cout << "H = " << result.value << " (" << kspin::to_string(result.status) << "), replica 0 spins: "
            << spins.col(0).transpose() << '\n';

  // The H-term gradient of Eq. 5 from N' = 2 segments of K = 3 steps (rewards K x N', scores d x KN').
  kspin::Matrix<double> rewards(3, 2);
  rewards << 1.0, 0.5, 0.0, 1.0, 2.0, 0.0;
  kspin::Matrix<double> scores(2, 6);  // column i*K + j: grad log pi of step j of segment i
  scores << 0.5, -0.5, 0.1, 0.3, -0.2, 0.0, -0.5, 0.5, 0.2, -0.3, 0.2, 0.4;
  std::cout << "grad H = " << kspin::hamiltonian_policy_gradient(rewards, scores, 0.99).transpose() << '\n';
}
