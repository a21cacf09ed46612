// kspin/core/domains.hpp - spin domains: where spins live, how parameters map to spins, how a
// gradient with respect to the spins is pulled back to the parameters, and how relaxed spins are
// rounded to a discrete set.
//
// A user type is a spin domain when it has (see SpinDomain below)
//     using Scalar = ...;
//     void to_spins(ConstMatrixRef<Scalar> parameters, MatrixRef<Scalar> spins) const;
//     void pull_back(ConstMatrixRef<Scalar> parameters, ConstMatrixRef<Scalar> spins,
//                    ConstMatrixRef<Scalar> spin_gradient, MatrixRef<Scalar> parameter_gradient) const;
// and optionally
//     using RoundingTarget = ...;  void round(ConstMatrixRef<Scalar> spins, MatrixRef<Scalar> out) const;
//     static bool contains(Scalar v);  static Scalar flip(Scalar v);     // a discrete domain
//     void project(MatrixRef<Scalar> parameters) const;                  // projected gradient
// Matrices are N x K (column k = replica k) and are never resized by a domain.
#pragma once

#include "kspin/core/error.hpp"
#include "kspin/core/transfer.hpp"  // HasScalarType
#include "kspin/core/types.hpp"

#include <cmath>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

namespace kspin {

// ---------------------------------------------------------------- concepts, one need each
template <class D>
concept HasToSpins = HasScalarType<D> &&
    requires(const D& d, ConstMatrixRef<typename D::Scalar> p, MatrixRef<typename D::Scalar> s) { d.to_spins(p, s); };

template <class D>
concept HasPullBack = HasScalarType<D> &&
    requires(const D& d, ConstMatrixRef<typename D::Scalar> p, MatrixRef<typename D::Scalar> gp) {
      d.pull_back(p, p, p, gp);
    };

template <class D>
concept SpinDomain = HasScalarType<D> && HasToSpins<D> && HasPullBack<D>;

template <class D>
concept RoundingDomain = SpinDomain<D> && requires(const D& d, ConstMatrixRef<typename D::Scalar> s,
                                                   MatrixRef<typename D::Scalar> out) {
  typename D::RoundingTarget;
  d.round(s, out);
};

template <class D>
concept DiscreteDomain = SpinDomain<D> && requires(typename D::Scalar v) {
  { D::contains(v) } -> std::convertible_to<bool>;
  { D::flip(v) } -> std::convertible_to<typename D::Scalar>;
};

template <class D>
concept ProjectingDomain = SpinDomain<D> && requires(const D& d, MatrixRef<typename D::Scalar> p) { d.project(p); };

template <class D> constexpr bool check_spin_domain() {
  static_assert(HasScalarType<D>, "kspin: a spin domain needs `using Scalar = float|double|std::complex<...>;`");
  static_assert(HasToSpins<D>,
                "kspin: a spin domain needs `void to_spins(ConstMatrixRef<Scalar> parameters, "
                "MatrixRef<Scalar> spins) const`");
  static_assert(HasPullBack<D>,
                "kspin: a spin domain needs `void pull_back(ConstMatrixRef<Scalar> parameters, "
                "ConstMatrixRef<Scalar> spins, ConstMatrixRef<Scalar> spin_gradient, "
                "MatrixRef<Scalar> parameter_gradient) const`");
  return true;
}

namespace detail {
template <class S>
void require_same_shape(ConstMatrixRef<S> a, ConstMatrixRef<S> b, const char* where, const char* a_name,
                        const char* b_name) {
  require(a.rows() == b.rows() && a.cols() == b.cols(), where, b_name, " must have the shape of ", a_name, " (",
          a.rows(), " x ", a.cols(), ")");
}

// Shared by the two discrete domains: spins are the parameters, checked to lie in the set.
template <class Domain, class S>
void discrete_to_spins(ConstMatrixRef<S> parameters, MatrixRef<S> spins, const char* where, const char* set) {
  require_same_shape<S>(parameters, spins, where, "parameters", "spins");
  for (Index k = 0; k < parameters.cols(); ++k) {
    for (Index j = 0; j < parameters.rows(); ++j) {
      if (!Domain::contains(parameters(j, k))) {
        fail(where, "spins(", j, ", ", k, ") = ", static_cast<double>(parameters(j, k)), " is not in ", set);
      }
    }
  }
  spins = parameters;
}
}  // namespace detail

// ---------------------------------------------------------------- Ising {-1, +1}
// The spins of Eq. 3 and 12. Parameters are the spins themselves (validated); the gradient is the
// spin gradient. H is multilinear, so flipping s -> -s changes it by exactly -2 s dH/ds.
template <RealSpinScalar S = double> struct Ising {
  using Scalar = S;
  static bool contains(S value) { return value == S(1) || value == S(-1); }
  static S flip(S value) { return -value; }
  void to_spins(ConstMatrixRef<S> parameters, MatrixRef<S> spins) const {
    detail::discrete_to_spins<Ising, S>(parameters, spins, "Ising::to_spins", "{-1, +1}");
  }
  void pull_back(ConstMatrixRef<S>, ConstMatrixRef<S>, ConstMatrixRef<S> spin_gradient,
                 MatrixRef<S> parameter_gradient) const {
    detail::require_same_shape<S>(spin_gradient, parameter_gradient, "Ising::pull_back", "spin_gradient",
                                  "parameter_gradient");
    parameter_gradient = spin_gradient;
  }
};

// ---------------------------------------------------------------- Binary {0, 1}
// pi*(mu) in {0, 1} of Table 1 and the x in {0,1}^{N^2} of the TNCO encoding (Table 9).
template <RealSpinScalar S = double> struct Binary {
  using Scalar = S;
  static bool contains(S value) { return value == S(0) || value == S(1); }
  static S flip(S value) { return S(1) - value; }
  void to_spins(ConstMatrixRef<S> parameters, MatrixRef<S> spins) const {
    detail::discrete_to_spins<Binary, S>(parameters, spins, "Binary::to_spins", "{0, 1}");
  }
  void pull_back(ConstMatrixRef<S>, ConstMatrixRef<S>, ConstMatrixRef<S> spin_gradient,
                 MatrixRef<S> parameter_gradient) const {
    detail::require_same_shape<S>(spin_gradient, parameter_gradient, "Binary::pull_back", "spin_gradient",
                                  "parameter_gradient");
    parameter_gradient = spin_gradient;
  }
};

// ---------------------------------------------------------------- relaxed Binary (0, 1) via tanh
// Relaxed binary spins x = (1 + tanh theta) / 2 in (0, 1): Box's tanh mapped affinely onto [0, 1].
// dH/dtheta = dH/dx * 2 x (1 - x). Rounds to Binary by x >= 1/2 (theta >= 0).
template <RealSpinScalar S = double> struct LogisticBinary {
  using Scalar = S;
  using RoundingTarget = Binary<S>;
  void to_spins(ConstMatrixRef<S> parameters, MatrixRef<S> spins) const {
    detail::require_same_shape<S>(parameters, spins, "LogisticBinary::to_spins", "parameters", "spins");
    spins = (S(0.5) * (S(1) + parameters.array().tanh())).matrix();
  }
  void pull_back(ConstMatrixRef<S> parameters, ConstMatrixRef<S> spins, ConstMatrixRef<S> spin_gradient,
                 MatrixRef<S> parameter_gradient) const {
    constexpr const char* where = "LogisticBinary::pull_back";
    detail::require_same_shape<S>(parameters, spins, where, "parameters", "spins");
    detail::require_same_shape<S>(parameters, spin_gradient, where, "parameters", "spin_gradient");
    detail::require_same_shape<S>(parameters, parameter_gradient, where, "parameters", "parameter_gradient");
    parameter_gradient = (spin_gradient.array() * S(2) * spins.array() * (S(1) - spins.array())).matrix();
  }
  void round(ConstMatrixRef<S> spins, MatrixRef<S> out) const {
    detail::require_same_shape<S>(spins, out, "LogisticBinary::round", "spins", "out");
    detail::require_finite(spins, "LogisticBinary::round", "spins");
    out = spins.unaryExpr([](S x) { return x >= S(0.5) ? S(1) : S(0); });
  }
};

// ---------------------------------------------------------------- Box [-1, 1] via tanh
// Relaxed Ising spins x = tanh(theta) in (-1, 1) (Table 6: x in [-1, +1]^N).
// dH/dtheta = dH/dx * (1 - x^2). Rounds to Ising by sign, with x = 0 rounding to +1.
template <RealSpinScalar S = double> struct Box {
  using Scalar = S;
  using RoundingTarget = Ising<S>;

  void to_spins(ConstMatrixRef<S> parameters, MatrixRef<S> spins) const {
    detail::require_same_shape<S>(parameters, spins, "Box::to_spins", "parameters", "spins");
    spins = parameters.array().tanh().matrix();
  }
  void pull_back(ConstMatrixRef<S> parameters, ConstMatrixRef<S> spins, ConstMatrixRef<S> spin_gradient,
                 MatrixRef<S> parameter_gradient) const {
    constexpr const char* where = "Box::pull_back";
    detail::require_same_shape<S>(parameters, spins, where, "parameters", "spins");
    detail::require_same_shape<S>(parameters, spin_gradient, where, "parameters", "spin_gradient");
    detail::require_same_shape<S>(parameters, parameter_gradient, where, "parameters", "parameter_gradient");
    parameter_gradient = (spin_gradient.array() * (S(1) - spins.array().square())).matrix();
  }
  void round(ConstMatrixRef<S> spins, MatrixRef<S> out) const {
    detail::require_same_shape<S>(spins, out, "Box::round", "spins", "out");
    detail::require_finite(spins, "Box::round", "spins");
    out = spins.unaryExpr([](S x) { return x >= S(0) ? S(1) : S(-1); });
  }
};

// ---------------------------------------------------------------- Simplex via softmax
// Probability vectors pi(s, .) through logits: within each block of consecutive rows,
// x = softmax(theta). Blocks default to the whole column (one distribution per replica); give
// block_sizes to hold one distribution per state, e.g. the next-state distribution pi(s, .) of
// every s. dH/dtheta = x o (g - <x, g>) per block. Rounds to the one-hot argmax (Binary),
// ties to the lowest index.
template <RealSpinScalar S = double> class Simplex {
 public:
  using Scalar = S;
  using RoundingTarget = Binary<S>;

  Simplex() = default;
  explicit Simplex(std::vector<Index> block_sizes) : block_sizes_(std::move(block_sizes)) {
    detail::require(!block_sizes_.empty(), "Simplex", "block_sizes must not be empty");
    for (Index size : block_sizes_) detail::require(size >= 1, "Simplex", "every entry of block_sizes must be >= 1");
  }

  const std::vector<Index>& block_sizes() const { return block_sizes_; }

  void to_spins(ConstMatrixRef<S> parameters, MatrixRef<S> spins) const {
    detail::require_same_shape<S>(parameters, spins, "Simplex::to_spins", "parameters", "spins");
    for_each_block(parameters.rows(), "Simplex::to_spins", [&](Index start, Index size) {
      for (Index k = 0; k < parameters.cols(); ++k) {
        const ConstVectorRef<S> logits = parameters.col(k).segment(start, size);
        const S shift = logits.maxCoeff();  // subtracting the max keeps exp() from overflowing
        VectorRef<S> out = spins.col(k).segment(start, size);
        out = (logits.array() - shift).exp().matrix();
        out /= out.sum();
      }
    });
  }
  void pull_back(ConstMatrixRef<S> parameters, ConstMatrixRef<S> spins, ConstMatrixRef<S> spin_gradient,
                 MatrixRef<S> parameter_gradient) const {
    constexpr const char* where = "Simplex::pull_back";
    detail::require_same_shape<S>(parameters, spins, where, "parameters", "spins");
    detail::require_same_shape<S>(parameters, spin_gradient, where, "parameters", "spin_gradient");
    detail::require_same_shape<S>(parameters, parameter_gradient, where, "parameters", "parameter_gradient");
    for_each_block(parameters.rows(), where, [&](Index start, Index size) {
      for (Index k = 0; k < parameters.cols(); ++k) {
        const ConstVectorRef<S> x = spins.col(k).segment(start, size);
        const ConstVectorRef<S> g = spin_gradient.col(k).segment(start, size);
        const S mean = x.dot(g);
        parameter_gradient.col(k).segment(start, size) = (x.array() * (g.array() - mean)).matrix();
      }
    });
  }
  void round(ConstMatrixRef<S> spins, MatrixRef<S> out) const {
    detail::require_same_shape<S>(spins, out, "Simplex::round", "spins", "out");
    detail::require_finite(spins, "Simplex::round", "spins");
    out.setZero();
    for_each_block(spins.rows(), "Simplex::round", [&](Index start, Index size) {
      for (Index k = 0; k < spins.cols(); ++k) {
        Index best = 0;
        spins.col(k).segment(start, size).maxCoeff(&best);
        out(start + best, k) = S(1);
      }
    });
  }

 private:
  template <class F> void for_each_block(Index rows, const char* where, F&& body) const {
    if (block_sizes_.empty()) {
      detail::require(rows >= 1, where, "spins must have N >= 1 rows");
      body(Index(0), rows);
      return;
    }
    const Index total = std::accumulate(block_sizes_.begin(), block_sizes_.end(), Index(0));
    detail::require(total == rows, where,
                    "block_sizes sum to ", total, " but N = ", rows);
    Index start = 0;
    for (Index size : block_sizes_) {
      body(start, size);
      start += size;
    }
  }

  std::vector<Index> block_sizes_;  // empty: one block per column
};

// ---------------------------------------------------------------- complex power ball
// Complex beamformers W in C^{N x M} with Tr(W W^H) = |W|_F^2 <= P (Eq. 23), one vec(W) per column
// (replica), so a column has N*M entries. Two ways to stay feasible:
//   * parametrization (to_spins / pull_back): W = rho(V) with
//       Rescale::outside_only  rho(V) = V * min(1, sqrt(P)/|V|)   (the ball; default)
//       Rescale::always        rho(V) = V * sqrt(P)/|V|            (the sphere |W|^2 = P)
//     and, where the rescaling is active with s = sqrt(P)/|V|,
//       dH/dV = s * (G - V * Re<V, G> / |V|^2),   Re<V, G> = Re sum conj(V_i) G_i;
//   * projected gradient: optimize W directly and call project(W) after each step; wrap the
//     problem as projected(problem) (kspin/core/problem.hpp) and the optimizers do it.
// The parametrization works with any optimizer (outside_only reaches optima inside the ball and
// on its boundary; always keeps |W|^2 = P, right when the optimum uses the whole budget, as the
// sum-rate's does). Projection suits MomentumSgd, whose projected fixed points are the
// constrained optima; after an Adam step, whose size is rescaled per coordinate, they are in
// general not.
// Gradients follow the Wirtinger convention G = dH/dRe W + i dH/dIm W (local_terms.hpp), under
// which the real inner product Re<A, B> = Re tr(A^H B) of the formulas above is the right one.
template <class S = std::complex<double>> class ComplexPowerBall {
  static_assert(is_complex_v<S> && SpinScalar<S>,
                "kspin: ComplexPowerBall needs a complex Scalar (std::complex<float|double>)");

 public:
  using Scalar = S;
  using Real = RealOf<S>;
  enum class Rescale { outside_only, always };

  explicit ComplexPowerBall(double power, Rescale rescale = Rescale::outside_only)
      : power_(power), rescale_(rescale) {
    detail::require(std::isfinite(power) && power > 0.0, "ComplexPowerBall",
                    "power (P) must be finite and > 0, got ", power);
  }

  double power() const { return power_; }
  Rescale rescale() const { return rescale_; }

  // The factor s applied to a column of squared norm `squared_norm` (1 when inside the ball).
  Real scale_for(Real squared_norm) const {
    detail::require(std::isfinite(squared_norm), "ComplexPowerBall", "a column contains NaN or Inf");
    const Real budget = static_cast<Real>(power_);
    if (rescale_ == Rescale::outside_only && squared_norm <= budget) return Real(1);
    detail::require(squared_norm > Real(0), "ComplexPowerBall",
                    "a zero column cannot be rescaled onto the power sphere");
    return std::sqrt(budget / squared_norm);
  }

  void to_spins(ConstMatrixRef<S> parameters, MatrixRef<S> spins) const {
    detail::require_same_shape<S>(parameters, spins, "ComplexPowerBall::to_spins", "parameters", "spins");
    for (Index k = 0; k < parameters.cols(); ++k) {
      spins.col(k) = scale_for(parameters.col(k).squaredNorm()) * parameters.col(k);
    }
  }
  void pull_back(ConstMatrixRef<S> parameters, ConstMatrixRef<S> spins, ConstMatrixRef<S> spin_gradient,
                 MatrixRef<S> parameter_gradient) const {
    constexpr const char* where = "ComplexPowerBall::pull_back";
    detail::require_same_shape<S>(parameters, spins, where, "parameters", "spins");
    detail::require_same_shape<S>(parameters, spin_gradient, where, "parameters", "spin_gradient");
    detail::require_same_shape<S>(parameters, parameter_gradient, where, "parameters", "parameter_gradient");
    for (Index k = 0; k < parameters.cols(); ++k) {
      const Real squared_norm = parameters.col(k).squaredNorm();
      const Real s = scale_for(squared_norm);
      const bool active = rescale_ == Rescale::always || squared_norm > static_cast<Real>(power_);
      if (!active) {
        parameter_gradient.col(k) = spin_gradient.col(k);
        continue;
      }
      const Real radial = parameters.col(k).dot(spin_gradient.col(k)).real() / squared_norm;
      parameter_gradient.col(k) = s * (spin_gradient.col(k) - radial * parameters.col(k));
    }
  }
  // Euclidean projection onto the ball (or the sphere for Rescale::always), column by column.
  void project(MatrixRef<S> parameters) const {
    for (Index k = 0; k < parameters.cols(); ++k) parameters.col(k) *= scale_for(parameters.col(k).squaredNorm());
  }

 private:
  double power_;
  Rescale rescale_;
};

// Rounds relaxed spins to the domain's discrete target (Box -> Ising, Simplex -> one-hot Binary).
template <RoundingDomain D>
Matrix<typename D::Scalar> round_spins(const D& domain, ConstMatrixRef<typename D::Scalar> spins) {
  Matrix<typename D::Scalar> out(spins.rows(), spins.cols());
  domain.round(spins, out);
  return out;
}

static_assert(DiscreteDomain<Ising<double>> && DiscreteDomain<Binary<float>>);
static_assert(RoundingDomain<Box<double>> && RoundingDomain<Simplex<double>>);
static_assert(ProjectingDomain<ComplexPowerBall<>> && !RoundingDomain<ComplexPowerBall<>>);

}  // namespace kspin
