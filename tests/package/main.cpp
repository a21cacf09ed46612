// Built against kspin as a consumer builds it: exits 0 only if the Fig. 7 ground-state energy
// (Eq. 13) is -4. The engine's header alone; all_headers.cpp, compiled beside it against an
// installed prefix, includes the whole library.
#include <kspin/core/core.hpp>

#include <iostream>

int main() {
  const std::vector<kspin::WeightedEdge> edges{{0, 1, 1.0}, {0, 3, 1.0}, {1, 2, 1.0},
                                               {1, 3, 1.0}, {2, 4, 1.0}, {3, 4, 1.0}};
  const auto tensor = kspin::graph_replica_tensor(5, edges);
  const auto hamiltonian = kspin::make_hamiltonian(tensor, kspin::IsingQuadratic<double>(tensor.adjacency()));
  kspin::Matrix<double> x(5, 1);
  x << 1, 1, -1, -1, 1;
  const double value = kspin::energy(hamiltonian, x);
  std::cout << "kspin consumer: H(ground state of Fig. 7) = " << value << '\n';
  return value == -4.0 ? 0 : 1;
}
