// Transfer operators (kspin/core/transfer.hpp): products against their dense matrices.
#include "support/helpers.hpp"

#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::testing;

namespace {
template <class Op> void check_products(const Op& op, const Matrix<typename Op::Scalar>& dense, Rng& rng) {
  using S = typename Op::Scalar;
  const Vector<S> x = random_vector<S>(op.size(), rng);
  Vector<S> y(op.size());
  op.apply(x, y);
  CHECK((y - dense * x).norm() <= 1e-12 * (1.0 + (dense * x).norm()));
  op.apply_transpose(x, y);
  CHECK((y - dense.transpose() * x).norm() <= 1e-12 * (1.0 + (dense.transpose() * x).norm()));
}
}  // namespace

TEST_CASE("transfer operators compute T x and the plain transpose T^T x", "[transfer]") {
  Rng rng(1);
  using C = std::complex<double>;
  const Matrix<C> complex_dense = random_matrix<C>(6, 6, rng);
  check_products(DenseTransfer<C>(complex_dense), complex_dense, rng);  // no conjugation in T^T

  Matrix<double> sparse_source = random_matrix<double>(7, 7, rng);
  sparse_source(0, 3) = 0;
  sparse_source(5, 1) = 0;
  const SparseTransfer<double> general{Eigen::SparseMatrix<double>(sparse_source.sparseView())};
  CHECK_FALSE(general.symmetric());
  check_products(general, sparse_source, rng);

  const auto adjacency = symmetric_adjacency(5, {{0, 1, 2.0}, {1, 2, -1.0}, {3, 4, 0.5}});
  const SparseTransfer<double> symmetric(adjacency);
  CHECK(symmetric.symmetric());
  check_products(symmetric, Matrix<double>(adjacency), rng);
  CHECK(symmetric.max_abs_row_sum() == 3.0);

  check_products(AllOnesTransfer<double>(4), Matrix<double>::Ones(4, 4), rng);
  check_products(IdentityTransfer<C>(3), Matrix<C>::Identity(3, 3), rng);
  CHECK(AllOnesTransfer<double>(4).max_abs_row_sum() == 4.0);
  CHECK(DenseTransfer<double>(sparse_source).max_abs_row_sum() ==
        Approx(sparse_source.cwiseAbs().rowwise().sum().maxCoeff()));
}

TEST_CASE("copies of sparse and dense operators share one matrix", "[transfer]") {
  const SparseTransfer<double> original(symmetric_adjacency(4, {{0, 1, 1.0}, {2, 3, 1.0}}));
  const SparseTransfer<double> copy = original;
  CHECK(&copy.matrix() == &original.matrix());
}

TEST_CASE("bad transfer operators throw std::invalid_argument naming the parameter", "[transfer][errors]") {
  REQUIRE_INVALID(DenseTransfer<double>(Matrix<double>(0, 0)), "DenseTransfer", "empty");
  REQUIRE_INVALID(DenseTransfer<double>(Matrix<double>::Ones(2, 3)), "DenseTransfer", "square");
  Matrix<double> with_nan = Matrix<double>::Ones(2, 2);
  with_nan(0, 1) = std::nan("");
  REQUIRE_INVALID(DenseTransfer<double>(with_nan), "matrix", "NaN");
  Eigen::SparseMatrix<double> rectangular(2, 3);
  REQUIRE_INVALID(SparseTransfer<double>(rectangular), "SparseTransfer", "square");
  Eigen::SparseMatrix<double> with_inf(2, 2);
  with_inf.insert(0, 1) = std::numeric_limits<double>::infinity();
  REQUIRE_INVALID(SparseTransfer<double>(with_inf), "SparseTransfer", "matrix entries");
  REQUIRE_INVALID(AllOnesTransfer<double>(0), "AllOnesTransfer", "size");
  REQUIRE_INVALID(IdentityTransfer<double>(-1), "IdentityTransfer", "size");
}
