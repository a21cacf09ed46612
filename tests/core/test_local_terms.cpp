// Local terms (kspin/core/local_terms.hpp), inside a Hamiltonian and alone.
#include "support/helpers.hpp"

#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::testing;

TEST_CASE("local terms: linear fields - user energies and replica weights", "[hamiltonian]") {
  Rng rng(41);
  const Index n = 4, replicas = 3;
  const Vector<double> field = random_vector<double>(n, rng);
  auto quartic = make_local_energy<double>(n, [](ConstVectorRef<double> x, VectorRef<double> g) {
    g = 4.0 * x.array().cube().matrix();
    return x.array().pow(4).sum();
  });
  auto hamiltonian = make_hamiltonian(NoCoupling<double>(n), LinearField<double>(field), quartic);
  hamiltonian.replica_weights = Vector<double>::LinSpaced(replicas, 1.0, 0.25);
  const Matrix<double> x = random_matrix<double>(n, replicas, rng);
  double expected = 0;
  for (Index k = 0; k < replicas; ++k) {
    expected += hamiltonian.replica_weights[k] * (field.dot(x.col(k)) + x.col(k).array().pow(4).sum());
  }
  CHECK(energy(hamiltonian, x) == Approx(expected).epsilon(1e-14));
  const Matrix<double> numeric =
      central_difference_gradient([&](const Matrix<double>& p) { return energy(hamiltonian, p); }, x);
  CHECK((gradient(hamiltonian, x) - numeric).norm() <= 1e-8);

  SECTION("complex linear field: Re(h^T x), gradient conj(h)") {
    using C = std::complex<double>;
    const Vector<C> h = random_vector<C>(n, rng);
    const auto complex_h = make_hamiltonian(NoCoupling<C>(n), LinearField<C>(h));
    const Matrix<C> z = random_matrix<C>(n, 2, rng);
    CHECK(energy(complex_h, z) == Approx((h.transpose() * z).sum().real()).epsilon(1e-14));
    const Matrix<C> numeric_c =
        central_difference_gradient([&](const Matrix<C>& p) { return energy(complex_h, p); }, z);
    CHECK((gradient(complex_h, z) - numeric_c).norm() <= 1e-8);
  }
}

TEST_CASE("IsingQuadratic is scale * sum_{i<j} w_ij x_i x_j with gradient scale * W x", "[local_terms]") {
  Rng rng(42);
  const Index n = 6;
  const auto edges = random_edges(n, 0.6, rng, true);
  const SparseTransfer<double> couplings(symmetric_adjacency(n, edges));
  const IsingQuadratic<double> term(couplings, -0.5);
  const Vector<double> x = random_vector<double>(n, rng);
  double expected = 0;
  for (const auto& e : edges) expected += e.weight * x[e.u] * x[e.v];
  CHECK(term.energy(x) == Approx(-0.5 * expected).epsilon(1e-14));
  Vector<double> g = Vector<double>::Constant(n, 1.0);  // add_gradient adds to what is there
  term.add_gradient(x, 2.0, g);
  const Vector<double> wx = couplings.matrix() * x;
  CHECK((g - (Vector<double>::Ones(n) + 2.0 * -0.5 * wx)).norm() <= 1e-14);
  Vector<double> h = Vector<double>::Zero(n);
  CHECK(term.add_energy_and_gradient(x, 1.0, h) == Approx(term.energy(x)).epsilon(1e-15));
  CHECK((h + 0.5 * wx).norm() <= 1e-14);
  CHECK(term.size() == n);
}

TEST_CASE("bad local terms throw std::invalid_argument naming the parameter", "[local_terms][errors]") {
  Eigen::SparseMatrix<double> directed(3, 3);
  directed.insert(0, 1) = 1.0;
  REQUIRE_INVALID(IsingQuadratic<double>(SparseTransfer<double>(directed)), "IsingQuadratic", "symmetric");
  Eigen::SparseMatrix<double> looped(3, 3);
  looped.insert(1, 1) = 1.0;
  REQUIRE_INVALID(IsingQuadratic<double>(SparseTransfer<double>(looped)), "IsingQuadratic", "zero diagonal");
  const SparseTransfer<double> fine(symmetric_adjacency(3, {{0, 1, 1.0}}));
  REQUIRE_INVALID(IsingQuadratic<double>(fine, std::nan("")), "IsingQuadratic", "scale");
  REQUIRE_INVALID(LinearField<double>(Vector<double>(0)), "LinearField", "field");
  Vector<double> nan_field = Vector<double>::Ones(2);
  nan_field[0] = std::nan("");
  REQUIRE_INVALID(LinearField<double>(nan_field), "LinearField", "field", "NaN");
  auto zero = [](ConstVectorRef<double>, VectorRef<double> g) {
    g.setZero();
    return 0.0;
  };
  REQUIRE_INVALID(make_local_energy<double>(0, zero), "LocalEnergy", "size");
}

TEST_CASE("LocalEnergy hands the user a zeroed gradient and a NaN energy is an error", "[local_terms][errors]") {
  // A user function that only writes the first entry of the gradient.
  auto partial = make_local_energy<double>(3, [](ConstVectorRef<double> x, VectorRef<double> g) {
    g[0] = 2.0 * x[0];
    return x[0] * x[0];
  });
  const auto hamiltonian = make_hamiltonian(NoCoupling<double>(3), partial);
  Matrix<double> x = Matrix<double>::Constant(3, 2, 0.5);
  ChainWorkspace<double> work;
  work.local_scratch = Vector<double>::Constant(3, 99.0);  // stale scratch must not leak through
  Matrix<double> g(3, 2);
  CHECK(energy_with_gradient(hamiltonian, x, g, work) == Approx(0.5));
  Matrix<double> expected = Matrix<double>::Zero(3, 2);
  expected.row(0).setConstant(1.0);
  CHECK(g == expected);

  auto broken = make_local_energy<double>(3, [](ConstVectorRef<double>, VectorRef<double>) { return std::nan(""); });
  REQUIRE_INVALID(energy(make_hamiltonian(NoCoupling<double>(3), broken), x), "a local term returned a NaN or Inf energy");
  auto broken_gradient = make_local_energy<double>(3, [](ConstVectorRef<double>, VectorRef<double> g2) {
    g2[1] = std::numeric_limits<double>::infinity();
    return 0.0;
  });
  REQUIRE_INVALID(gradient(make_hamiltonian(NoCoupling<double>(3), broken_gradient), x), "NaN or Inf gradient");
}
