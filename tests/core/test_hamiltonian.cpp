// The engine (kspin/core/hamiltonian.hpp) against the literal sums over every index tuple.
#include "support/helpers.hpp"

#include <catch2/catch.hpp>

#include <complex>

using namespace kspin;
using namespace kspin::testing;

namespace {

// A user-defined operator (not one of kspin's): the non-symmetric band T(i,i) = 0.5,
// T(i,i+1) = 2, T(i+1,i) = -1, written with raw loops.
template <class S> struct BandTransfer {
  using Scalar = S;
  Index n;
  Index size() const { return n; }
  void apply(ConstVectorRef<S> x, VectorRef<S> y) const {
    for (Index i = 0; i < n; ++i) {
      y[i] = S(0.5) * x[i];
      if (i + 1 < n) y[i] += S(2) * x[i + 1];
      if (i > 0) y[i] += S(-1) * x[i - 1];
    }
  }
  void apply_transpose(ConstVectorRef<S> x, VectorRef<S> y) const {
    for (Index i = 0; i < n; ++i) {
      y[i] = S(0.5) * x[i];
      if (i > 0) y[i] += S(2) * x[i - 1];
      if (i + 1 < n) y[i] += S(-1) * x[i + 1];
    }
  }
  Matrix<S> dense() const {
    Matrix<S> m = Matrix<S>::Zero(n, n);
    for (Index i = 0; i < n; ++i) {
      m(i, i) = S(0.5);
      if (i + 1 < n) m(i, i + 1) = S(2);
      if (i > 0) m(i, i - 1) = S(-1);
    }
    return m;
  }
};

template <class S> double tolerance() {
  return std::is_same_v<RealOf<S>, float> ? 2e-5 : 1e-12;
}

// The literal energy of a factored tensor: sum over every path of
// c_k a_{j0} T(j0,j1)...T(j_{k-1},j_k) b_k(j_k) s^0_{j0}...s^k_{jk}, with T given densely.
template <class S>
LiteralSum<S> literal_factored(const Matrix<S>& dense_t, const Vector<S>& c, const Vector<S>& a, const Matrix<S>& b,
                               const Matrix<S>& spins) {
  return literal_chain<S>(spins, [&](const std::vector<Index>& path) {
    const Index k = static_cast<Index>(path.size()) - 1;
    S reward = c[k] * a[path[0]] * b(path.back(), k);
    for (std::size_t m = 0; m + 1 < path.size(); ++m) reward *= dense_t(path[m], path[m + 1]);
    return reward;
  });
}

// Checks energy against the literal sum and the gradient against central differences for one
// operator, over N = 1..5 and K = 1..4.
template <class Op>
void check_operator(const std::function<Op(Index, Rng&)>& make, const std::function<Matrix<typename Op::Scalar>(const Op&)>& dense,
                    std::uint64_t seed) {
  using S = typename Op::Scalar;
  using Real = RealOf<S>;
  Rng rng(seed);
  ChainWorkspace<S> work;  // reused across every size: it must resize itself correctly
  for (Index n = 1; n <= 5; ++n) {
    for (Index replicas = 1; replicas <= 4; ++replicas) {
      Op op = make(n, rng);
      const Vector<S> c = random_vector<S>(replicas, rng);
      const Vector<S> a = random_vector<S>(n, rng);
      const Matrix<S> b = random_matrix<S>(n, replicas, rng);
      FactoredPathTensor<Op> tensor(op, c, a, b);
      const auto hamiltonian = make_hamiltonian(tensor);
      const Matrix<S> spins = random_matrix<S>(n, replicas, rng);
      const LiteralSum<S> literal = literal_factored<S>(dense(op), c, a, b, spins);
      INFO("N = " << n << ", K = " << replicas);

      const Real value = energy(hamiltonian, spins, work);
      // Rounding error scales with the terms' magnitude; single precision can lose all digits of a
      // small sum of large terms, so its scale is the magnitude itself.
      const double reference = std::abs(static_cast<double>(real_part(literal.value)));
      const double scale = std::is_same_v<Real, float> ? std::max(reference, literal.magnitude)
                                                       : std::max(reference, 1e-3 * literal.magnitude);
      CHECK(std::abs(static_cast<double>(value - real_part(literal.value))) <= tolerance<S>() * scale);

      Matrix<S> grad(n, replicas);
      const Real value_again = energy_with_gradient(hamiltonian, spins, grad, work);
      CHECK(value_again == Approx(static_cast<double>(value)).epsilon(1e-12));
      // The chain energy is affine in each single spin, so central differences are exact up to
      // rounding for any step: float uses a large one.
      constexpr bool single = std::is_same_v<Real, float>;
      const Matrix<S> numeric = central_difference_gradient(
          [&](const Matrix<S>& x) { return static_cast<double>(energy(hamiltonian, x)); }, spins, single ? 0.25 : 1e-6);
      CHECK(static_cast<double>((grad - numeric).norm()) <=
            (single ? 1e-4 : 1e-7) * std::max(1.0, static_cast<double>(numeric.norm())));
    }
  }
}

}  // namespace

TEMPLATE_TEST_CASE("energy equals the literal sum and the gradient central differences - for every transfer operator",
                   "[hamiltonian]", double, float, std::complex<double>, std::complex<float>) {
  using S = TestType;
  SECTION("dense") {
    check_operator<DenseTransfer<S>>(
        [](Index n, Rng& rng) { return DenseTransfer<S>(random_matrix<S>(n, n, rng)); },
        [](const DenseTransfer<S>& op) { return op.matrix(); }, 11);
  }
  SECTION("sparse, non-symmetric") {
    check_operator<SparseTransfer<S>>(
        [](Index n, Rng& rng) {
          Matrix<S> m = random_matrix<S>(n, n, rng);
          for (Index i = 0; i < m.size(); ++i)
            if (rng.bernoulli(0.4)) m(i) = S(0);
          return SparseTransfer<S>(Eigen::SparseMatrix<S>(m.sparseView()));
        },
        [](const SparseTransfer<S>& op) { return Matrix<S>(op.matrix()); }, 12);
  }
  SECTION("sparse, symmetric") {
    check_operator<SparseTransfer<S>>(
        [](Index n, Rng& rng) {
          Matrix<S> m = random_matrix<S>(n, n, rng);
          Matrix<S> sym = m + m.transpose();
          return SparseTransfer<S>(Eigen::SparseMatrix<S>(sym.sparseView()));
        },
        [](const SparseTransfer<S>& op) {
          REQUIRE(op.symmetric());
          return Matrix<S>(op.matrix());
        },
        13);
  }
  SECTION("all-ones") {
    check_operator<AllOnesTransfer<S>>([](Index n, Rng&) { return AllOnesTransfer<S>(n); },
                                       [](const AllOnesTransfer<S>& op) { return Matrix<S>(Matrix<S>::Ones(op.size(), op.size())); },
                                       14);
  }
  SECTION("identity") {
    check_operator<IdentityTransfer<S>>([](Index n, Rng&) { return IdentityTransfer<S>(n); },
                                        [](const IdentityTransfer<S>& op) { return Matrix<S>(Matrix<S>::Identity(op.size(), op.size())); },
                                        15);
  }
  SECTION("a user type") {
    check_operator<BandTransfer<S>>([](Index n, Rng&) { return BandTransfer<S>{n}; },
                                    [](const BandTransfer<S>& op) { return op.dense(); }, 16);
  }
}

TEMPLATE_TEST_CASE("Eq. 2 and Eq. 3: the RL segment reward gamma^k R(mu_k) summed over every transition tuple",
                   "[hamiltonian][paper]", double, float) {
  using S = TestType;
  Rng rng(21);
  for (Index n = 1; n <= 5; ++n) {
    for (Index replicas = 1; replicas <= 4; ++replicas) {
      const Vector<S> rewards = random_vector<S>(n, rng, -2.0, 3.0);
      const double gamma = uniform(rng, 0.5, 1.0);
      // pi(mu) for every transition mu and step k: probabilities in [0, 1].
      const Matrix<S> policy = random_matrix<S>(n, replicas, rng, 0.0, 1.0);

      // Eq. 2 written as nested sums: sum_k sum_{mu_0..mu_k} gamma^k R(mu_k) pi(mu_0)...pi(mu_k).
      LiteralSum<S> eq2;
      for (Index k = 0; k < replicas; ++k) {
        for_each_path(n, k, [&](const std::vector<Index>& mu) {
          S term = static_cast<S>(std::pow(gamma, static_cast<double>(k))) * rewards[mu.back()];
          for (std::size_t m = 0; m < mu.size(); ++m) term *= policy(mu[m], static_cast<Index>(m));
          eq2.add(term);
        });
      }
      INFO("N = " << n << ", K = " << replicas);
      const auto plus = make_hamiltonian(SegmentRewardTensor<S>(rewards, gamma));
      const auto minus = make_hamiltonian(SegmentRewardTensor<S>(rewards, gamma, -1.0));
      const double scale = std::max(std::abs(static_cast<double>(eq2.value)), 1e-3 * eq2.magnitude);
      CHECK(std::abs(static_cast<double>(energy(plus, policy) - eq2.value)) <= tolerance<S>() * scale);
      CHECK(std::abs(static_cast<double>(energy(minus, policy) + eq2.value)) <= tolerance<S>() * scale);
    }
  }
}

TEST_CASE("Eq. 15: graph replica coupling plus per-replica Ising energies - against nested loops", "[hamiltonian][paper]") {
  Rng rng(31);
  for (Index n = 2; n <= 5; ++n) {
    for (Index replicas = 1; replicas <= 4; ++replicas) {
      const auto edges = random_edges(n, 0.7, rng, true);
      if (edges.empty()) continue;
      const SparseMatrix<double> adjacency = symmetric_adjacency(n, edges);
      const Matrix<double> w = Matrix<double>(adjacency);
      const Matrix<double> x = random_matrix<double>(n, replicas, rng);  // relaxed spins in [-1, 1]
      for (auto normalization : {CouplingNormalization::none, CouplingNormalization::max_degree,
                                 CouplingNormalization::spectral_radius}) {
        GraphCouplingParameters parameters;
        parameters.gamma = 0.8;
        parameters.normalization = normalization;
        const auto tensor = graph_replica_tensor(n, edges, parameters);
        const SparseTransfer<double> couplings(adjacency);
        const auto hamiltonian = make_hamiltonian(tensor, IsingQuadratic<double>(couplings));
        const double s = tensor.scale();

        // Eq. 15 with the paper's 1-based indices: replicas x^1..x^K, path lengths k = 2..K.
        LiteralSum<double> eq15;
        for (Index k = 1; k <= replicas; ++k) {  // sum_k H(x^k), Eq. 12: each edge once
          for (Index i = 0; i < n; ++i)
            for (Index j = i + 1; j < n; ++j) eq15.add(w(i, j) * x(i, k - 1) * x(j, k - 1));
        }
        for (Index k = 2; k <= replicas; ++k) {
          for_each_path(n, k - 1, [&](const std::vector<Index>& path) {
            double term = std::pow(parameters.gamma, static_cast<double>(replicas - k));
            for (std::size_t m = 0; m + 1 < path.size(); ++m) term *= w(path[m], path[m + 1]) / s;
            for (std::size_t m = 0; m < path.size(); ++m) term *= x(path[m], static_cast<Index>(m));
            eq15.add(term);
          });
        }
        INFO("N = " << n << ", K = " << replicas << ", normalization " << static_cast<int>(normalization));
        CHECK(std::abs(energy(hamiltonian, x) - eq15.value) <=
              1e-12 * std::max(std::abs(eq15.value), 1e-3 * eq15.magnitude));
        const Matrix<double> numeric = central_difference_gradient(
            [&](const Matrix<double>& p) { return energy(hamiltonian, p); }, x);
        CHECK((gradient(hamiltonian, x) - numeric).norm() <= 1e-7 * std::max(1.0, numeric.norm()));
      }
    }
  }
}

TEST_CASE("the engine skips chain steps whose coefficient is zero but stays exact", "[hamiltonian]") {
  Rng rng(51);
  const Index n = 4, replicas = 4;
  Vector<double> c(4);
  c << 0.0, 0.7, 0.0, 0.0;  // only paths of two spins count
  const Vector<double> a = random_vector<double>(n, rng);
  const Matrix<double> b = random_matrix<double>(n, 1, rng);
  const DenseTransfer<double> op(random_matrix<double>(n, n, rng));
  const auto hamiltonian = make_hamiltonian(FactoredPathTensor<DenseTransfer<double>>(op, c, a, b));
  const Matrix<double> spins = random_matrix<double>(n, replicas, rng);
  const double expected = 0.7 * (a.cwiseProduct(spins.col(0))).dot(op.matrix() * b.col(0).cwiseProduct(spins.col(1)));
  CHECK(energy(hamiltonian, spins) == Approx(expected).epsilon(1e-13));
  const Matrix<double> grad = gradient(hamiltonian, spins);
  CHECK(grad.rightCols(2).norm() == 0.0);
  const Matrix<double> numeric =
      central_difference_gradient([&](const Matrix<double>& p) { return energy(hamiltonian, p); }, spins);
  CHECK((grad - numeric).norm() <= 1e-8);
}

TEST_CASE("bad input to the engine throws std::invalid_argument naming the parameter", "[hamiltonian][errors]") {
  const auto tensor = graph_replica_tensor(3, {{0, 1, 1.0}, {1, 2, 1.0}});
  const auto hamiltonian = make_hamiltonian(tensor, IsingQuadratic<double>(tensor.adjacency()));
  Matrix<double> spins = Matrix<double>::Ones(3, 2);
  Matrix<double> grad(3, 2);

  REQUIRE_INVALID(energy(hamiltonian, Matrix<double>(3, 0)), "energy", "K >= 1");
  REQUIRE_INVALID(energy(hamiltonian, Matrix<double>::Ones(4, 2)), "energy", "spins", "N = 3");
  Matrix<double> nan_spins = spins;
  nan_spins(1, 1) = std::nan("");
  REQUIRE_INVALID(energy(hamiltonian, nan_spins), "spins", "NaN");
  Matrix<double> inf_spins = spins;
  inf_spins(0, 0) = std::numeric_limits<double>::infinity();
  REQUIRE_INVALID(energy_with_gradient(hamiltonian, inf_spins, grad), "spins", "Inf");
  Matrix<double> wrong_grad(3, 3);
  REQUIRE_INVALID(energy_with_gradient(hamiltonian, spins, wrong_grad), "gradient", "shape");
  auto weighted = hamiltonian;
  weighted.replica_weights = Vector<double>::Ones(3);
  REQUIRE_INVALID(energy(weighted, spins), "replica_weights", "K = 2");
  weighted.replica_weights = Vector<double>::Constant(2, std::nan(""));
  REQUIRE_INVALID(energy(weighted, spins), "replica_weights", "NaN");
  const auto mismatched = make_hamiltonian(tensor, LinearField<double>(Vector<double>::Ones(5)));
  REQUIRE_INVALID(energy(mismatched, spins), "local term", "size 5");
  REQUIRE_INVALID(chain_energy(tensor, Matrix<double>(0, 1)), "chain_energy", "N = 3");

  SECTION("factored tensors") {
    const IdentityTransfer<double> id(3);
    REQUIRE_INVALID(FactoredPathTensor<IdentityTransfer<double>>(id, Vector<double>(0), Vector<double>::Ones(3),
                                                                 Matrix<double>::Ones(3, 1)),
                    "coefficients");
    REQUIRE_INVALID(FactoredPathTensor<IdentityTransfer<double>>(id, Vector<double>::Ones(2), Vector<double>::Ones(2),
                                                                 Matrix<double>::Ones(3, 1)),
                    "initial");
    REQUIRE_INVALID(FactoredPathTensor<IdentityTransfer<double>>(id, Vector<double>::Ones(2), Vector<double>::Ones(3),
                                                                 Matrix<double>::Ones(3, 3)),
                    "finals");
    const auto short_chain = make_hamiltonian(FactoredPathTensor<IdentityTransfer<double>>(
        id, Vector<double>::Ones(2), Vector<double>::Ones(3), Matrix<double>::Ones(3, 1)));
    REQUIRE_INVALID(energy(short_chain, Matrix<double>::Ones(3, 3)), "K = 3", "2 coefficients");
  }
}

TEST_CASE("energy equals the literal sum on spins from every domain", "[hamiltonian][domains]") {
  Rng rng(61);
  auto check_domain = [&](auto domain, auto make_parameters) {
    using D = decltype(domain);
    using S = typename D::Scalar;
    for (Index n = 1; n <= 5; ++n) {
      for (Index replicas = 1; replicas <= 4; ++replicas) {
        const Matrix<S> parameters = make_parameters(n, replicas);
        Matrix<S> spins(n, replicas);
        domain.to_spins(parameters, spins);
        const Matrix<S> t = random_matrix<S>(n, n, rng);
        const Vector<S> c = random_vector<S>(replicas, rng);
        const Vector<S> a = random_vector<S>(n, rng);
        const Matrix<S> b = random_matrix<S>(n, replicas, rng);
        const auto hamiltonian = make_hamiltonian(FactoredPathTensor<DenseTransfer<S>>(DenseTransfer<S>(t), c, a, b));
        const LiteralSum<S> literal = literal_factored<S>(t, c, a, b, spins);
        INFO("N = " << n << ", K = " << replicas);
        CHECK(std::abs(energy(hamiltonian, spins) - real_part(literal.value)) <=
              1e-12 * std::max(std::abs(real_part(literal.value)), 1e-3 * literal.magnitude));
      }
    }
  };
  check_domain(Ising<double>{}, [&](Index n, Index k) { return random_ising(n, k, rng); });
  check_domain(Binary<double>{}, [&](Index n, Index k) { return Matrix<double>((random_ising(n, k, rng).array() + 1.0) / 2.0); });
  check_domain(Box<double>{}, [&](Index n, Index k) { return random_matrix<double>(n, k, rng, -2.0, 2.0); });
  check_domain(Simplex<double>{}, [&](Index n, Index k) { return random_matrix<double>(n, k, rng, -2.0, 2.0); });
  using C = std::complex<double>;
  check_domain(ComplexPowerBall<C>(0.5), [&](Index n, Index k) { return random_matrix<C>(n, k, rng); });
}

namespace {
// A user tensor whose pieces can be given inconsistent sizes.
struct InconsistentTensor {
  using Scalar = double;
  using Transfer = IdentityTransfer<double>;
  Index n;
  Transfer identity;
  Vector<double> initial, final;
  Index size() const { return n; }
  const Transfer& transfer() const { return identity; }
  double coefficient(Index, Index) const { return 1.0; }
  const Vector<double>& initial_weights() const { return initial; }
  const Vector<double>& final_weights(Index) const { return final; }
};

InconsistentTensor inconsistent(Index transfer_size, Index initial_size, Index final_size) {
  return InconsistentTensor{3, IdentityTransfer<double>(transfer_size), Vector<double>::Ones(initial_size),
                            Vector<double>::Ones(final_size)};
}
}  // namespace

TEST_CASE("a user tensor with inconsistent sizes is rejected, not read out of bounds", "[hamiltonian][errors]") {
  const Matrix<double> spins = Matrix<double>::Ones(3, 2);
  const auto ok = make_hamiltonian(inconsistent(3, 3, 3));
  CHECK(energy(ok, spins) == 3.0 + 3.0);
  const auto wrong_transfer = make_hamiltonian(inconsistent(4, 3, 3));
  REQUIRE_INVALID(energy(wrong_transfer, spins), "transfer() has size 4");
  const auto wrong_initial = make_hamiltonian(inconsistent(3, 2, 3));
  REQUIRE_INVALID(energy(wrong_initial, spins), "initial_weights() has size 2");
  const auto wrong_final = make_hamiltonian(inconsistent(3, 3, 5));
  REQUIRE_INVALID(gradient(wrong_final, spins), "final_weights(0) has size 5");
}

TEST_CASE("finite spins whose chain product overflows throw instead of returning Inf", "[hamiltonian][errors]") {
  std::vector<WeightedEdge> complete;
  for (Index u = 0; u < 60; ++u)
    for (Index v = u + 1; v < 60; ++v) complete.push_back({u, v, 1.0});
  const Matrix<double> ones = Matrix<double>::Ones(60, 200);
  REQUIRE_INVALID(chain_energy(graph_replica_tensor(60, complete), ones), "chain energy is not finite",
                  "normalization");
  REQUIRE_INVALID(gradient(make_hamiltonian(graph_replica_tensor(60, complete)), ones), "not finite");
  GraphCouplingParameters normalized;
  normalized.normalization = CouplingNormalization::spectral_radius;
  CHECK(std::isfinite(chain_energy(graph_replica_tensor(60, complete, normalized), ones)));
  const auto float_tensor = graph_replica_tensor<float>(60, complete);
  REQUIRE_INVALID(chain_energy(float_tensor, Matrix<float>::Ones(60, 30)), "chain energy is not finite");
}
