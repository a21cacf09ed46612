// kspin/core/transfer.hpp - transfer operators T of the factored path-reward tensor.
//
// The paper's path rewards L_{j0..jk} (Eq. 2, 3) and J_{i1..ik} (Eq. 15, 22) are never stored:
// both factor along the path as
//     L_{j0..jk} = c_k * a_{j0} * T(j0,j1) * T(j1,j2) * ... * T(j_{k-1},j_k) * b_k(j_k),
// so the engine only ever needs y = T x and y = T^T x for an N x N operator T.
// The transpose is the plain transpose, never the conjugate transpose, also for complex T.
//
// A user type is a transfer operator when it has (see TransferOperator below)
//     using Scalar = ...;                                    // float, double, std::complex<...>
//     Index size() const;                                    // N
//     void apply(ConstVectorRef<Scalar> x, VectorRef<Scalar> y) const;            // y = T x
//     void apply_transpose(ConstVectorRef<Scalar> x, VectorRef<Scalar> y) const;  // y = T^T x
// `y` is overwritten and never aliases `x`.
#pragma once

#include "kspin/core/error.hpp"
#include "kspin/core/types.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

namespace kspin {

// ---------------------------------------------------------------- the concept, one need each
template <class T>
concept HasScalarType = requires { typename T::Scalar; } && SpinScalar<typename T::Scalar>;

template <class T>
concept HasOperatorSize = requires(const T& op) {
  { op.size() } -> std::convertible_to<Index>;
};

template <class T>
concept HasApply = HasScalarType<T> &&
    requires(const T& op, ConstVectorRef<typename T::Scalar> x, VectorRef<typename T::Scalar> y) {
      op.apply(x, y);
    };

template <class T>
concept HasApplyTranspose = HasScalarType<T> &&
    requires(const T& op, ConstVectorRef<typename T::Scalar> x, VectorRef<typename T::Scalar> y) {
      op.apply_transpose(x, y);
    };

template <class T>
concept TransferOperator = HasScalarType<T> && HasOperatorSize<T> && HasApply<T> && HasApplyTranspose<T>;

// Instantiated by the engine so that a type that is not a transfer operator gets one readable
// message per missing member instead of a page of template errors.
template <class T> constexpr bool check_transfer_operator() {
  static_assert(HasScalarType<T>,
                "kspin: a transfer operator needs `using Scalar = float|double|std::complex<...>;`");
  static_assert(HasOperatorSize<T>, "kspin: a transfer operator needs `Index size() const` (N)");
  static_assert(HasApply<T>,
                "kspin: a transfer operator needs "
                "`void apply(ConstVectorRef<Scalar> x, VectorRef<Scalar> y) const` computing y = T x");
  static_assert(HasApplyTranspose<T>,
                "kspin: a transfer operator needs "
                "`void apply_transpose(ConstVectorRef<Scalar> x, VectorRef<Scalar> y) const` "
                "computing y = T^T x (plain transpose)");
  return true;
}

// Optional capability: the largest absolute row sum max_i sum_j |T(i,j)| (the infinity norm,
// an upper bound on the spectral radius). Used by CouplingNormalization::max_degree.
template <class T>
concept HasMaxAbsRowSum = requires(const T& op) {
  { op.max_abs_row_sum() } -> std::convertible_to<RealOf<typename T::Scalar>>;
};

// ---------------------------------------------------------------- dense
template <SpinScalar S> class DenseTransfer {
 public:
  using Scalar = S;

  explicit DenseTransfer(Matrix<S> matrix)
      : matrix_(std::make_shared<const Matrix<S>>(std::move(matrix))) {
    constexpr const char* where = "DenseTransfer";
    detail::require(matrix_->rows() > 0, where, "matrix must not be empty (N >= 1)");
    detail::require(matrix_->rows() == matrix_->cols(), where, "matrix must be square (N x N)");
    detail::require_finite(*matrix_, where, "matrix");
  }

  Index size() const { return matrix_->rows(); }
  const Matrix<S>& matrix() const { return *matrix_; }

  void apply(ConstVectorRef<S> x, VectorRef<S> y) const { y.noalias() = *matrix_ * x; }
  void apply_transpose(ConstVectorRef<S> x, VectorRef<S> y) const {
    y.noalias() = matrix_->transpose() * x;
  }
  RealOf<S> max_abs_row_sum() const { return matrix_->cwiseAbs().rowwise().sum().maxCoeff(); }

 private:
  std::shared_ptr<const Matrix<S>> matrix_;  // shared: copies of the operator are cheap
};

// ---------------------------------------------------------------- sparse
// Stores the matrix row-major so that both products are gathers. A symmetric matrix (every
// undirected graph) is stored once; otherwise its transpose is stored beside it.
template <SpinScalar S> class SparseTransfer {
 public:
  using Scalar = S;

  template <int Options, class StorageIndex>
  explicit SparseTransfer(const Eigen::SparseMatrix<S, Options, StorageIndex>& matrix) {
    constexpr const char* where = "SparseTransfer";
    detail::require(matrix.rows() > 0, where, "matrix must not be empty (N >= 1)");
    detail::require(matrix.rows() == matrix.cols(), where, "matrix must be square (N x N)");
    auto stored = std::make_shared<SparseMatrix<S>>(matrix);
    stored->makeCompressed();
    for (Index k = 0; k < stored->nonZeros(); ++k) {
      detail::require_finite_scalar(std::abs(stored->valuePtr()[k]), where, "matrix entries");
    }
    const SparseMatrix<S> transposed = stored->transpose();
    symmetric_ = (SparseMatrix<S>(*stored - transposed)).norm() == RealOf<S>(0);
    matrix_ = stored;
    if (!symmetric_) transposed_ = std::make_shared<const SparseMatrix<S>>(transposed);
  }

  Index size() const { return matrix_->rows(); }
  const SparseMatrix<S>& matrix() const { return *matrix_; }
  // The same immutable matrix, for another object that must keep it alive (shared, not copied).
  std::shared_ptr<const SparseMatrix<S>> shared_matrix() const { return matrix_; }
  bool symmetric() const { return symmetric_; }

  void apply(ConstVectorRef<S> x, VectorRef<S> y) const { y.noalias() = *matrix_ * x; }
  void apply_transpose(ConstVectorRef<S> x, VectorRef<S> y) const {
    y.noalias() = (symmetric_ ? *matrix_ : *transposed_) * x;
  }
  RealOf<S> max_abs_row_sum() const {
    RealOf<S> best = 0;
    for (Index row = 0; row < matrix_->outerSize(); ++row) {
      RealOf<S> sum = 0;
      for (typename SparseMatrix<S>::InnerIterator it(*matrix_, row); it; ++it) sum += std::abs(it.value());
      best = std::max(best, sum);
    }
    return best;
  }

 private:
  std::shared_ptr<const SparseMatrix<S>> matrix_;
  std::shared_ptr<const SparseMatrix<S>> transposed_;  // null when symmetric
  bool symmetric_ = false;
};

// ---------------------------------------------------------------- all-ones
// T(i,j) = 1 for every pair: the RL factorization L = gamma^k R(mu_k) of Eq. 2, where every
// transition may follow every other. y = T x = (sum_i x_i) * 1, in O(N).
template <SpinScalar S> class AllOnesTransfer {
 public:
  using Scalar = S;

  explicit AllOnesTransfer(Index size) : size_(size) {
    detail::require(size > 0, "AllOnesTransfer", "size must be >= 1");
  }
  Index size() const { return size_; }
  void apply(ConstVectorRef<S> x, VectorRef<S> y) const { y.setConstant(x.sum()); }
  void apply_transpose(ConstVectorRef<S> x, VectorRef<S> y) const { y.setConstant(x.sum()); }
  RealOf<S> max_abs_row_sum() const { return static_cast<RealOf<S>>(size_); }

 private:
  Index size_;
};

// ---------------------------------------------------------------- identity
// T = I: a path stays on the same index j through every replica.
template <SpinScalar S> class IdentityTransfer {
 public:
  using Scalar = S;

  explicit IdentityTransfer(Index size) : size_(size) {
    detail::require(size > 0, "IdentityTransfer", "size must be >= 1");
  }
  Index size() const { return size_; }
  void apply(ConstVectorRef<S> x, VectorRef<S> y) const { y = x; }
  void apply_transpose(ConstVectorRef<S> x, VectorRef<S> y) const { y = x; }
  RealOf<S> max_abs_row_sum() const { return RealOf<S>(1); }

 private:
  Index size_;
};

// ---------------------------------------------------------------- scaled
// factor * T. A normalization lives here, inside every message-passing step, so that the
// messages stay bounded (scaling only the path coefficients would leave them to overflow).
template <class Op> class ScaledTransfer {
  static_assert(check_transfer_operator<Op>());

 public:
  using Scalar = typename Op::Scalar;

  ScaledTransfer(Op base, RealOf<Scalar> factor) : base_(std::move(base)), factor_(factor) {
    detail::require(std::isfinite(factor), "ScaledTransfer", "factor must be finite");
  }
  Index size() const { return base_.size(); }
  const Op& base() const { return base_; }
  RealOf<Scalar> factor() const { return factor_; }
  void apply(ConstVectorRef<Scalar> x, VectorRef<Scalar> y) const {
    base_.apply(x, y);
    if (factor_ != RealOf<Scalar>(1)) y *= factor_;
  }
  void apply_transpose(ConstVectorRef<Scalar> x, VectorRef<Scalar> y) const {
    base_.apply_transpose(x, y);
    if (factor_ != RealOf<Scalar>(1)) y *= factor_;
  }
  RealOf<Scalar> max_abs_row_sum() const
    requires HasMaxAbsRowSum<Op>
  {
    return std::abs(factor_) * base_.max_abs_row_sum();
  }

 private:
  Op base_;
  RealOf<Scalar> factor_;
};

static_assert(TransferOperator<DenseTransfer<double>>);
static_assert(TransferOperator<SparseTransfer<double>>);
static_assert(TransferOperator<AllOnesTransfer<double>>);
static_assert(TransferOperator<IdentityTransfer<std::complex<double>>>);

}  // namespace kspin
