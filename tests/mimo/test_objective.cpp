#include "support/helpers.hpp"

#include <kspin/mimo/mimo.hpp>

using namespace kspin;
using namespace kspin::mimo;

TEST_CASE("the Eq. 28 Hamiltonian is minus the sum of the replicas' sum-rates", "[mimo][objective]") {
  Rng rng(9);
  const LinkBudget budget = LinkBudget::from_snr_db(10.0);
  const ComplexMatrix s = random_channel(4, 3, rng);
  const BeamformingHamiltonian hamiltonian = beamforming_hamiltonian(s, budget);
  const Index replicas = 3;
  ComplexMatrix iterates(12, replicas);
  double expected = 0.0;
  for (Index k = 0; k < replicas; ++k) {
    const ComplexMatrix w = random_beamformer(4, 3, budget.power, rng);
    iterates.col(k) = vectorized(w);
    expected += sum_rate(s, w);
  }
  ChainWorkspace<Complex> work;
  CHECK(k_iterate_sum_rate(hamiltonian, iterates, work) == Approx(expected).epsilon(1e-12));
  // The engine's gradient is -G per replica, and matches central differences of H.
  const ComplexMatrix g = gradient(hamiltonian, iterates);
  for (Index k = 0; k < replicas; ++k) {
    const ComplexMatrix w = Eigen::Map<const ComplexMatrix>(iterates.col(k).data(), 4, 3);
    ComplexMatrix expected_gradient(4, 3);
    sum_rate_with_gradient(s, w, 1.0, expected_gradient);
    CHECK((g.col(k) + vectorized(expected_gradient)).norm() <= 1e-12 * expected_gradient.norm());
  }
  const ComplexMatrix numeric =
      central_difference_gradient([&](const ComplexMatrix& x) { return energy(hamiltonian, x); }, iterates, 1e-6);
  CHECK((g - numeric).norm() <= 1e-6 * (1.0 + numeric.norm()));
}

TEST_CASE("the power-ball problem stays feasible and its pulled-back gradient is exact", "[mimo][objective]") {
  Rng rng(10);
  const LinkBudget budget = LinkBudget::from_snr_db(20.0);
  const ComplexMatrix s = random_channel(3, 3, rng);
  auto problem = make_problem(beamforming_hamiltonian(s, budget), beamforming_domain(budget));
  ComplexMatrix parameters = testing::random_matrix<Complex>(9, 2, rng);
  ComplexMatrix g(9, 2);
  problem.evaluate_with_gradient(parameters, g);
  for (Index k = 0; k < 2; ++k) CHECK(problem.spins().col(k).squaredNorm() == Approx(budget.power));
  const ComplexMatrix numeric =
      central_difference_gradient([&](const ComplexMatrix& x) { return problem.evaluate(x); }, parameters, 1e-6);
  CHECK((g - numeric).norm() <= 1e-6 * (1.0 + numeric.norm()));
}

TEST_CASE("the beamforming Hamiltonian rejects bad input", "[mimo][objective][errors]") {
  Rng rng(1);
  const ComplexMatrix s = random_channel(3, 2, rng);
  REQUIRE_INVALID(beamforming_hamiltonian(s, LinkBudget{-1.0, 1.0}), "LinkBudget", "power");
  ComplexMatrix nan_channel = s;
  nan_channel(2, 1) = Complex(std::nan(""), 0.0);
  REQUIRE_INVALID(beamforming_hamiltonian(nan_channel, LinkBudget{}), "channel (S) contains NaN");
  const BeamformingHamiltonian hamiltonian = beamforming_hamiltonian(s, LinkBudget{});
  REQUIRE_INVALID(energy(hamiltonian, ComplexMatrix::Ones(5, 2)), "spins must have N = 6 rows");
}
