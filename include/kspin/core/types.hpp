// kspin/core/types.hpp - scalar and matrix vocabulary shared by every kspin header.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <complex>
#include <concepts>
#include <type_traits>

namespace kspin {

using Index = Eigen::Index;

template <class S> using Vector = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <class S> using Matrix = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;

// Non-template entry points take these. A plain column-major Vector/Matrix, a column
// `m.col(k)` or a block `m.leftCols(k)` bind without a copy; an arbitrary expression is
// evaluated into a temporary first (Eigen's documented Ref behaviour).
template <class S> using VectorRef = Eigen::Ref<Vector<S>>;
template <class S> using ConstVectorRef = Eigen::Ref<const Vector<S>>;
template <class S> using MatrixRef = Eigen::Ref<Matrix<S>>;
template <class S> using ConstMatrixRef = Eigen::Ref<const Matrix<S>>;

// Row-major storage makes y = A x a gather (one dot product per row), the fast direction.
template <class S> using SparseMatrix = Eigen::SparseMatrix<S, Eigen::RowMajor>;

template <class T> struct is_complex : std::false_type {};
template <class T> struct is_complex<std::complex<T>> : std::true_type {};
template <class T> inline constexpr bool is_complex_v = is_complex<T>::value;

// The real type underlying a scalar: double for double and std::complex<double>.
template <class S> using RealOf = typename Eigen::NumTraits<S>::Real;

// The scalars the engine is instantiated for and tested with.
template <class S>
concept SpinScalar = std::same_as<S, float> || std::same_as<S, double> ||
                     std::same_as<S, std::complex<float>> || std::same_as<S, std::complex<double>>;

template <class S>
concept RealSpinScalar = std::same_as<S, float> || std::same_as<S, double>;

// Complex conjugate that is the identity on real scalars (keeps real code free of complex ops).
template <class S> constexpr S conjugate(const S& value) {
  if constexpr (is_complex_v<S>) {
    return std::conj(value);
  } else {
    return value;
  }
}

template <class S> constexpr RealOf<S> real_part(const S& value) {
  if constexpr (is_complex_v<S>) {
    return value.real();
  } else {
    return value;
  }
}

}  // namespace kspin
