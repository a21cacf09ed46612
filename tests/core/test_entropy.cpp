// Tests for kspin/core/entropy.hpp: the entropy annealing term of the relaxed replicas.
#include "support/helpers.hpp"

#include <kspin/core/core.hpp>

#include <catch2/catch.hpp>

#include <memory>

using namespace kspin;

TEST_CASE("the entropy annealing term has the gradient T atanh(x)", "[core][entropy]") {
  auto temperature = std::make_shared<double>(0.7);
  const EntropyAnnealingTerm term(temperature);
  Rng rng(3);
  const Vector<double> x = testing::random_vector<double>(6, rng, -0.9, 0.9);
  Vector<double> gradient = Vector<double>::Zero(6);
  term.add_gradient(x, 1.0, gradient);
  const Vector<double> numeric =
      central_difference_gradient([&](const Vector<double>& y) { return term.energy(y); }, x, 1e-6);
  CHECK((gradient - numeric).norm() < 1e-6);
  // -T S at x = 0 is -T n ln 2; at x = +-1 the entropy vanishes.
  CHECK(term.energy(Vector<double>::Zero(6)) == Approx(-0.7 * 6 * std::log(2.0)));
  CHECK(term.energy(Vector<double>::Ones(6)) == Approx(0.0).margin(1e-12));
}

TEST_CASE("the binary entropy annealing term has the gradient T ln(x / (1 - x))", "[core][entropy]") {
  auto temperature = std::make_shared<double>(0.4);
  const BinaryEntropyAnnealingTerm term(temperature);
  Rng rng(4);
  const Vector<double> x = testing::random_vector<double>(6, rng, 0.05, 0.95);
  Vector<double> gradient = Vector<double>::Zero(6);
  term.add_gradient(x, 1.0, gradient);
  const Vector<double> numeric =
      central_difference_gradient([&](const Vector<double>& y) { return term.energy(y); }, x, 1e-6);
  CHECK((gradient - numeric).norm() < 1e-6);
  // -T S at x = 1/2 is -T n ln 2; at 0 or 1 the entropy vanishes; T = 0 switches it off.
  CHECK(term.energy(Vector<double>::Constant(6, 0.5)) == Approx(-0.4 * 6 * std::log(2.0)));
  CHECK(term.energy(Vector<double>::Zero(6)) == Approx(0.0).margin(1e-12));
  *temperature = 0;
  CHECK(term.energy(x) == 0);
}
