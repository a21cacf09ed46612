// Must not compile: single-flip deltas with a local term not declared multilinear.
#include <kspin/core/core.hpp>

int main() {
  auto quartic = kspin::make_local_energy<double>(3, [](kspin::ConstVectorRef<double> x, kspin::VectorRef<double> g) {
    g = 4 * x.array().cube().matrix();
    return x.array().pow(4).sum();
  });
  auto hamiltonian = kspin::make_hamiltonian(kspin::NoCoupling<double>(3), quartic);
  kspin::Matrix<double> spins = kspin::Matrix<double>::Ones(3, 2);
  return static_cast<int>(kspin::single_flip_deltas(hamiltonian, kspin::Ising<double>{}, spins).sum());
}
