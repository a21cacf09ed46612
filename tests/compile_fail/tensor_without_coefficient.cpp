// Must not compile: a path-reward tensor without coefficient(k, K).
#include <kspin/core/core.hpp>

struct NoCoefficients {
  using Scalar = double;
  using Transfer = kspin::IdentityTransfer<double>;
  Transfer identity{3};
  kspin::Vector<double> ones = kspin::Vector<double>::Ones(3);
  kspin::Index size() const { return 3; }
  const Transfer& transfer() const { return identity; }
  const kspin::Vector<double>& initial_weights() const { return ones; }
  const kspin::Vector<double>& final_weights(kspin::Index) const { return ones; }
};

int main() {
  auto hamiltonian = kspin::make_hamiltonian(NoCoefficients{});
  return static_cast<int>(hamiltonian.size());
}
