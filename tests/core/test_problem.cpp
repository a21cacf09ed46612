// SpinProblem (kspin/core/problem.hpp): a Hamiltonian on a domain as an optimizer problem.
#include "support/helpers.hpp"

#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::testing;

TEST_CASE("SpinProblem evaluates H(to_spins(theta)) and pulls the gradient back", "[problem]") {
  Rng rng(1);
  const auto tensor = graph_replica_tensor(5, random_edges(5, 0.6, rng, false), {0.8});
  const auto hamiltonian = make_hamiltonian(tensor, IsingQuadratic<double>(tensor.adjacency()));
  auto problem = make_problem(hamiltonian, Box<double>{});
  const Matrix<double> theta = random_matrix<double>(5, 3, rng);
  const Matrix<double> x = theta.array().tanh().matrix();
  CHECK(problem.evaluate(theta) == energy(hamiltonian, x));
  CHECK(problem.spins() == x);
  Matrix<double> grad(5, 3);
  CHECK(problem.evaluate_with_gradient(theta, grad) == energy(hamiltonian, x));
  const Matrix<double> expected = (gradient(hamiltonian, x).array() * (1.0 - x.array().square())).matrix();
  CHECK((grad - expected).norm() <= 1e-14);
  // The same problem object handles another K: its scratch memory follows the shape.
  const Matrix<double> wider = random_matrix<double>(5, 4, rng);
  CHECK(problem.evaluate(wider) == energy(hamiltonian, Matrix<double>(wider.array().tanh().matrix())));
}

TEST_CASE("bad SpinProblem parameters throw std::invalid_argument naming them", "[problem][errors]") {
  const auto tensor = graph_replica_tensor(3, {{0, 1, 1.0}});
  auto problem = make_problem(make_hamiltonian(tensor), Box<double>{});
  REQUIRE_INVALID(problem.evaluate(Matrix<double>::Zero(4, 2)), "SpinProblem", "parameters", "N = 3");
  REQUIRE_INVALID(problem.evaluate(Matrix<double>::Zero(3, 0)), "SpinProblem", "K >= 1");
  Matrix<double> bad = Matrix<double>::Zero(3, 2);
  bad(2, 0) = std::numeric_limits<double>::quiet_NaN();
  Matrix<double> grad(3, 2);
  REQUIRE_INVALID(problem.evaluate_with_gradient(bad, grad), "SpinProblem", "parameters", "NaN");
  Matrix<double> wrong(3, 3);
  REQUIRE_INVALID(problem.evaluate_with_gradient(Matrix<double>::Zero(3, 2), wrong), "parameter_gradient", "shape");
}
