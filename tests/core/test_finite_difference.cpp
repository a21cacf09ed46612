// Central differences (kspin/core/finite_difference.hpp), the yardstick of every gradient test.
#include "support/helpers.hpp"

#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::testing;

TEST_CASE("central differences recover real and Wirtinger gradients", "[finite_difference]") {
  Rng rng(1);
  const Matrix<double> a = random_matrix<double>(3, 3, rng);
  const Matrix<double> x = random_matrix<double>(3, 2, rng);
  // f(X) = sum(A X) + |X|^2 / 2: gradient A^T 1 + X (central differences are exact for quadratics).
  auto f = [&](const Matrix<double>& p) { return (a * p).sum() + 0.5 * p.squaredNorm(); };
  const Matrix<double> expected = a.transpose() * Matrix<double>::Ones(3, 2) + x;
  CHECK((central_difference_gradient(f, x) - expected).norm() <= 1e-8);

  // |z|^2 = u^2 + v^2: d/du + i d/dv = 2u + 2iv = 2z.
  using C = std::complex<double>;
  const Matrix<C> z = random_matrix<C>(2, 2, rng);
  const Matrix<C> numeric = central_difference_gradient([](const Matrix<C>& p) { return p.squaredNorm(); }, z);
  CHECK((numeric - 2.0 * z).norm() <= 1e-8);
  REQUIRE_INVALID(central_difference_gradient(f, x, 0.0), "central_difference_gradient", "step");
}
