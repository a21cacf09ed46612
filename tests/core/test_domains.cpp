// Spin domains (kspin/core/domains.hpp): maps, pulled-back gradients (through SpinProblem), rounding.
#include "support/helpers.hpp"

#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::testing;

namespace {
// f(theta) = H(to_spins(theta)) and its gradient through SpinProblem, against central differences.
template <class Problem, class S>
void check_problem_gradient(Problem& problem, const Matrix<S>& theta, double tolerance = 1e-7) {
  Matrix<S> grad(theta.rows(), theta.cols());
  const double value = problem.evaluate_with_gradient(theta, grad);
  CHECK(value == Approx(problem.evaluate(theta)).epsilon(1e-14));
  const Matrix<S> numeric =
      central_difference_gradient([&](const Matrix<S>& p) { return problem.evaluate(p); }, theta, 1e-6);
  CHECK((grad - numeric).norm() <= tolerance * std::max(1.0, numeric.norm()));
}
}  // namespace

TEST_CASE("Box: x = tanh(theta) - gradient pulled back through (1 - x^2) - rounding by sign", "[domains]") {
  Rng rng(1);
  const auto edges = random_edges(6, 0.6, rng, true);
  const auto tensor = graph_replica_tensor(6, edges, {0.9});
  auto problem = make_problem(make_hamiltonian(tensor, IsingQuadratic<double>(tensor.adjacency())), Box<double>{});
  const Matrix<double> theta = random_matrix<double>(6, 3, rng, -2.0, 2.0);
  problem.evaluate(theta);
  CHECK((problem.spins() - theta.array().tanh().matrix()).norm() == 0.0);
  check_problem_gradient(problem, theta);

  Matrix<double> relaxed(2, 2);
  relaxed << 0.3, -0.0, -0.7, 0.0;
  Matrix<double> rounded(2, 2);
  rounded << 1, 1, -1, 1;
  CHECK(round_spins(Box<double>{}, relaxed) == rounded);
}

TEST_CASE("LogisticBinary: x = (1 + tanh(theta)) / 2 - gradient through 2 x (1 - x) - rounding at 1/2", "[domains]") {
  Rng rng(12);
  const Vector<double> field = random_vector<double>(5, rng);
  auto problem = make_problem(make_hamiltonian(NoCoupling<double>(5), LinearField<double>(field)), LogisticBinary<double>{});
  const Matrix<double> theta = random_matrix<double>(5, 3, rng, -2.0, 2.0);
  problem.evaluate(theta);
  CHECK((problem.spins().array() > 0).all());
  CHECK((problem.spins().array() < 1).all());
  CHECK(problem.spins()(0, 0) == Approx(0.5 * (1 + std::tanh(theta(0, 0)))));
  check_problem_gradient(problem, theta);
  Matrix<double> relaxed(3, 1), rounded(3, 1);
  relaxed << 0.2, 0.5, 0.9;
  rounded << 0, 1, 1;
  CHECK(round_spins(LogisticBinary<double>{}, relaxed) == rounded);
  Matrix<double> with_nan = relaxed;
  with_nan(1, 0) = std::nan("");
  REQUIRE_INVALID(round_spins(LogisticBinary<double>{}, with_nan), "LogisticBinary::round", "NaN");
}

TEST_CASE("Simplex: softmax per block - pulled-back gradient - argmax rounding", "[domains]") {
  Rng rng(2);
  // A policy over 3 states with 2, 3 and 1 next states; Eq. 2 energy of its transitions.
  const Simplex<double> blocks({2, 3, 1});
  const Vector<double> rewards = random_vector<double>(6, rng);
  auto problem = make_problem(make_hamiltonian(SegmentRewardTensor<double>(rewards, 0.9)), blocks);
  const Matrix<double> logits = random_matrix<double>(6, 4, rng, -3.0, 3.0);
  problem.evaluate(logits);
  const Matrix<double>& pi = problem.spins();
  for (Index k = 0; k < 4; ++k) {
    CHECK(pi.col(k).segment(0, 2).sum() == Approx(1.0));
    CHECK(pi.col(k).segment(2, 3).sum() == Approx(1.0));
    CHECK(pi(5, k) == Approx(1.0));
  }
  check_problem_gradient(problem, logits);

  const Simplex<double> whole;  // one distribution per column
  Matrix<double> huge(3, 1);
  huge << 1000.0, 999.0, -1000.0;  // exp(1000) overflows without the max shift
  Matrix<double> probabilities(3, 1);
  whole.to_spins(huge, probabilities);
  CHECK(probabilities.allFinite());
  CHECK(probabilities(0, 0) == Approx(1.0 / (1.0 + std::exp(-1.0))));

  Matrix<double> relaxed(6, 1), one_hot(6, 1);
  relaxed << 0.4, 0.6, 0.2, 0.5, 0.3, 1.0;
  one_hot << 0, 1, 0, 1, 0, 1;
  CHECK(round_spins(blocks, relaxed) == one_hot);
  Matrix<double> tie(2, 1);
  tie << 0.5, 0.5;
  CHECK(round_spins(whole, tie)(0, 0) == 1.0);  // ties go to the lowest index

  REQUIRE_INVALID(Simplex<double>({2, 0}), "block_sizes");
  Matrix<double> out(5, 1);
  REQUIRE_INVALID(blocks.to_spins(Matrix<double>::Zero(5, 1), out), "block_sizes sum to 6", "N = 5");
}

TEST_CASE("ComplexPowerBall: feasibility - Wirtinger pull-back - projection", "[domains]") {
  using C = std::complex<double>;
  Rng rng(3);
  const Index entries = 6;  // a 3 x 2 beamformer per replica
  const double power = 2.0;
  // A smooth non-quadratic energy: E(w) = sum |w_i|^4 + Re(h^T w), Wirtinger gradient
  // 2 |w_i|^2 * 2 w_i ... written out: d/dRe + i d/dIm of |w|^4 is 4 |w|^2 w.
  const Vector<C> h = random_vector<C>(entries, rng);
  auto quartic = make_local_energy<C>(entries, [](ConstVectorRef<C> w, VectorRef<C> g) {
    g = (4.0 * w.cwiseAbs2().array() * w.array()).matrix();
    return w.cwiseAbs2().array().square().sum();
  });
  const auto hamiltonian = make_hamiltonian(NoCoupling<C>(entries), quartic, LinearField<C>(h));

  for (auto rescale : {ComplexPowerBall<C>::Rescale::outside_only, ComplexPowerBall<C>::Rescale::always}) {
    auto problem = make_problem(hamiltonian, ComplexPowerBall<C>(power, rescale));
    Matrix<C> v = random_matrix<C>(entries, 3, rng);
    v.col(0) *= 0.1;  // inside the ball
    v.col(1) *= 3.0;  // outside
    problem.evaluate(v);
    for (Index k = 0; k < 3; ++k) CHECK(problem.spins().col(k).squaredNorm() <= power * (1 + 1e-12));
    if (rescale == ComplexPowerBall<C>::Rescale::always) {
      CHECK(problem.spins().col(0).squaredNorm() == Approx(power));
    } else {
      CHECK(problem.spins().col(0) == v.col(0));
    }
    check_problem_gradient(problem, v);

    Matrix<C> projected = v;
    problem.domain().project(projected);
    CHECK(projected.col(1).squaredNorm() == Approx(power));
    CHECK(projected.col(1).normalized().isApprox(v.col(1).normalized()));
  }
  REQUIRE_INVALID(ComplexPowerBall<C>(0.0), "power (P)");
  REQUIRE_INVALID(ComplexPowerBall<C>(-1.0), "power (P)");
  REQUIRE_INVALID(ComplexPowerBall<C>(std::nan("")), "power (P)");
  const ComplexPowerBall<C> sphere(1.0, ComplexPowerBall<C>::Rescale::always);
  Matrix<C> zero = Matrix<C>::Zero(2, 1), out(2, 1);
  REQUIRE_INVALID(sphere.to_spins(zero, out), "zero column");
}

TEST_CASE("Ising and Binary reject spins outside their set - naming the entry", "[domains][errors]") {
  Matrix<double> spins = Matrix<double>::Ones(3, 2), out(3, 2);
  spins(2, 1) = 0.5;
  REQUIRE_INVALID(Ising<double>{}.to_spins(spins, out), "Ising", "spins(2, 1)", "{-1, +1}");
  spins(2, 1) = -1.0;
  REQUIRE_INVALID(Binary<double>{}.to_spins(spins, out), "Binary", "spins(2, 1) = -1", "{0, 1}");
  Matrix<double> small(2, 2);
  REQUIRE_INVALID(Box<double>{}.to_spins(spins, small), "Box", "shape");
}


TEST_CASE("rounding and projection reject NaN and wrong shapes", "[domains][errors]") {
  Matrix<double> with_nan = Matrix<double>::Zero(3, 1);
  with_nan(1, 0) = std::nan("");
  REQUIRE_INVALID(round_spins(Box<double>{}, with_nan), "Box::round", "NaN");
  REQUIRE_INVALID(round_spins(Simplex<double>{}, with_nan), "Simplex::round", "NaN");
  using C = std::complex<double>;
  Matrix<C> complex_nan = Matrix<C>::Ones(2, 1);
  complex_nan(0, 0) = C(std::nan(""), 0.0);
  REQUIRE_INVALID(ComplexPowerBall<C>(1.0).project(complex_nan), "ComplexPowerBall", "NaN or Inf");
  Matrix<double> g = Matrix<double>::Ones(2, 2), wrong(2, 3);
  REQUIRE_INVALID(Ising<double>{}.pull_back(g, g, g, wrong), "Ising::pull_back", "shape");
  REQUIRE_INVALID(Binary<double>{}.pull_back(g, g, g, wrong), "Binary::pull_back", "shape");
}
