// kspin/core/local_terms.hpp - per-replica local energies: the sum_k H(x^k) of Eq. 15.
//
// A local term is an energy E(x) of one replica x = s^k (a column of the N x K spin matrix),
// added on every replica. A user type is a local term when it has (see LocalTerm below)
//     using Scalar = ...;
//     RealOf<Scalar> energy(ConstVectorRef<Scalar> x) const;
//     void add_gradient(ConstVectorRef<Scalar> x, RealOf<Scalar> weight, VectorRef<Scalar> g) const;
//                                                        // g += weight * grad E(x)
// and optionally
//     RealOf<Scalar> add_energy_and_gradient(x, weight, g) const;  // both in one pass
//     RealOf<Scalar> energy(x, Vector<Scalar>& scratch) const;      // with the engine's scratch
//     RealOf<Scalar> add_energy_and_gradient(x, weight, g, Vector<Scalar>& scratch) const;
//                    // (the engine lends a reusable buffer, so the term need not allocate)
//     Index size() const;                                          // checked against N
//     static constexpr bool multilinear = true;  // E is affine in each single coordinate, so
//                                                // single-flip deltas follow from the gradient
//
// Gradient convention for complex x (Wirtinger): the gradient of a real E is
//     grad E = dE/d(Re x) + i dE/d(Im x)  (= 2 dE/d conj(x)),
// so that x - eta * grad E is the steepest-descent step on (Re x, Im x), exactly as for reals.
#pragma once

#include "kspin/core/error.hpp"
#include "kspin/core/transfer.hpp"
#include "kspin/core/types.hpp"

#include <string>
#include <utility>

namespace kspin {

// ---------------------------------------------------------------- the concept, one need each
template <class L>
concept HasLocalEnergy = HasScalarType<L> && requires(const L& term, ConstVectorRef<typename L::Scalar> x) {
  { term.energy(x) } -> std::convertible_to<RealOf<typename L::Scalar>>;
};

template <class L>
concept HasLocalGradient = HasScalarType<L> &&
    requires(const L& term, ConstVectorRef<typename L::Scalar> x, RealOf<typename L::Scalar> weight,
             VectorRef<typename L::Scalar> g) { term.add_gradient(x, weight, g); };

template <class L>
concept HasLocalEnergyAndGradient = HasScalarType<L> &&
    requires(const L& term, ConstVectorRef<typename L::Scalar> x, RealOf<typename L::Scalar> weight,
             VectorRef<typename L::Scalar> g) {
      { term.add_energy_and_gradient(x, weight, g) } -> std::convertible_to<RealOf<typename L::Scalar>>;
    };

template <class L>
concept HasScratchEnergy = HasScalarType<L> &&
    requires(const L& term, ConstVectorRef<typename L::Scalar> x, Vector<typename L::Scalar>& scratch) {
      { term.energy(x, scratch) } -> std::convertible_to<RealOf<typename L::Scalar>>;
    };

template <class L>
concept HasScratchEnergyAndGradient = HasScalarType<L> &&
    requires(const L& term, ConstVectorRef<typename L::Scalar> x, RealOf<typename L::Scalar> weight,
             VectorRef<typename L::Scalar> g, Vector<typename L::Scalar>& scratch) {
      { term.add_energy_and_gradient(x, weight, g, scratch) } -> std::convertible_to<RealOf<typename L::Scalar>>;
    };

template <class L>
concept HasLocalSize = requires(const L& term) {
  { term.size() } -> std::convertible_to<Index>;
};

template <class L>
concept LocalTerm = HasScalarType<L> && HasLocalEnergy<L> && HasLocalGradient<L>;

template <class L>
concept MultilinearLocalTerm = LocalTerm<L> && requires {
  requires L::multilinear;
};

template <class L> constexpr bool check_local_term() {
  static_assert(HasScalarType<L>,
                "kspin: a local term needs `using Scalar = float|double|std::complex<...>;`");
  static_assert(HasLocalEnergy<L>,
                "kspin: a local term needs `RealOf<Scalar> energy(ConstVectorRef<Scalar> x) const`");
  static_assert(HasLocalGradient<L>,
                "kspin: a local term needs `void add_gradient(ConstVectorRef<Scalar> x, RealOf<Scalar> "
                "weight, VectorRef<Scalar> g) const` adding weight * grad E(x) to g");
  return true;
}

// Energy of one replica and, when `gradient` is not null, weight * grad E added to it.
// `scratch` is lent to terms that can use it.
template <LocalTerm L>
RealOf<typename L::Scalar> evaluate_local_term(const L& term, ConstVectorRef<typename L::Scalar> x,
                                               RealOf<typename L::Scalar> weight,
                                               VectorRef<typename L::Scalar>* gradient,
                                               Vector<typename L::Scalar>& scratch) {
  if (gradient == nullptr) {
    if constexpr (HasScratchEnergy<L>) {
      return term.energy(x, scratch);
    } else {
      return term.energy(x);
    }
  }
  if constexpr (HasScratchEnergyAndGradient<L>) {
    return term.add_energy_and_gradient(x, weight, *gradient, scratch);
  } else if constexpr (HasLocalEnergyAndGradient<L>) {
    return term.add_energy_and_gradient(x, weight, *gradient);
  } else {
    term.add_gradient(x, weight, *gradient);
    return term.energy(x);
  }
}

// ---------------------------------------------------------------- Ising quadratic form (Eq. 12)
// E(x) = scale * sum_{i<j} w_ij x_i x_j = scale * x^T W x / 2 for a symmetric W with zero diagonal.
// With scale = 1 this is the H(x) of Eq. 12-13 (each edge counted once); minimizing it maximizes
// the cut sum w_ij (1 - x_i x_j) / 2.
template <RealSpinScalar S = double> class IsingQuadratic {
 public:
  using Scalar = S;
  static constexpr bool multilinear = true;  // zero diagonal: affine in every single x_i

  explicit IsingQuadratic(const SparseTransfer<S>& couplings, double scale = 1.0)
      : couplings_(couplings.shared_matrix()), scale_(static_cast<S>(scale)) {
    constexpr const char* where = "IsingQuadratic";
    detail::require(couplings.symmetric(), where, "couplings must be symmetric (an undirected graph)");
    detail::require(couplings_->diagonal().cwiseAbs().maxCoeff() == S(0), where,
                    "couplings must have a zero diagonal (no self-loops)");
    detail::require(std::isfinite(scale), where, "scale must be finite");
  }

  Index size() const { return couplings_->rows(); }
  S scale() const { return scale_; }

  RealOf<S> energy(ConstVectorRef<S> x) const { return pass(x, S(0), nullptr); }
  void add_gradient(ConstVectorRef<S> x, RealOf<S> weight, VectorRef<S> g) const { pass(x, weight, &g); }
  RealOf<S> add_energy_and_gradient(ConstVectorRef<S> x, RealOf<S> weight, VectorRef<S> g) const {
    return pass(x, weight, &g);
  }

 private:
  // One sweep over the rows of W: (Wx)_i gives both x_i (Wx)_i / 2 and the gradient entry.
  // Raw compressed-row arrays, so that nothing is reloaded through the Ref in the inner loop.
  S pass(ConstVectorRef<S> x, S weight, VectorRef<S>* g) const {
    const int* outer = couplings_->outerIndexPtr();
    const int* inner = couplings_->innerIndexPtr();
    const S* values = couplings_->valuePtr();
    const S* xs = x.data();
    S* gs = g != nullptr ? g->data() : nullptr;
    const S gradient_factor = weight * scale_;
    S twice_energy = 0;
    for (Index row = 0; row < couplings_->outerSize(); ++row) {
      S product = 0;
      for (int p = outer[row]; p < outer[row + 1]; ++p) product += values[p] * xs[inner[p]];
      twice_energy += xs[row] * product;
      if (gs != nullptr) gs[row] += gradient_factor * product;
    }
    return scale_ * twice_energy / S(2);
  }

  std::shared_ptr<const SparseMatrix<S>> couplings_;
  S scale_;
};

// ---------------------------------------------------------------- linear field
// E(x) = Re(h^T x) (no conjugation); its gradient is conj(h) under the Wirtinger convention.
template <SpinScalar S = double> class LinearField {
 public:
  using Scalar = S;
  static constexpr bool multilinear = true;

  explicit LinearField(Vector<S> field) : field_(std::move(field)) {
    detail::require(field_.size() >= 1, "LinearField", "field must have size N >= 1");
    detail::require_finite(field_, "LinearField", "field");
  }
  Index size() const { return field_.size(); }
  RealOf<S> energy(ConstVectorRef<S> x) const { return real_part(field_.cwiseProduct(x).sum()); }
  void add_gradient(ConstVectorRef<S> /*x*/, RealOf<S> weight, VectorRef<S> g) const {
    g += weight * field_.conjugate();
  }

 private:
  Vector<S> field_;
};

// ---------------------------------------------------------------- user energy
// Wraps a callable `RealOf<S> f(ConstVectorRef<S> x, VectorRef<S> gradient)` that returns E(x)
// and writes grad E(x) into `gradient` (Wirtinger convention for complex S), for example the
// MIMO sum-rate. `gradient` arrives zeroed, so a function may leave untouched entries at 0.
// Not assumed multilinear. Inside the engine it uses the workspace's scratch vector; alone,
// energy(x) and add_gradient() allocate one N-vector per call.
template <SpinScalar S, class F> class LocalEnergy {
 public:
  using Scalar = S;

  LocalEnergy(Index size, F function) : size_(size), function_(std::move(function)) {
    detail::require(size >= 1, "LocalEnergy", "size must be >= 1");
  }
  Index size() const { return size_; }
  RealOf<S> energy(ConstVectorRef<S> x) const {
    Vector<S> scratch;
    return energy(x, scratch);
  }
  RealOf<S> energy(ConstVectorRef<S> x, Vector<S>& scratch) const {
    scratch.setZero(size_);
    return function_(x, VectorRef<S>(scratch));
  }
  void add_gradient(ConstVectorRef<S> x, RealOf<S> weight, VectorRef<S> g) const {
    Vector<S> scratch;
    add_energy_and_gradient(x, weight, g, scratch);
  }
  RealOf<S> add_energy_and_gradient(ConstVectorRef<S> x, RealOf<S> weight, VectorRef<S> g, Vector<S>& scratch) const {
    scratch.setZero(size_);
    const RealOf<S> value = function_(x, VectorRef<S>(scratch));
    g += weight * scratch;
    return value;
  }

 private:
  Index size_;
  F function_;
};

template <SpinScalar S, class F> LocalEnergy<S, F> make_local_energy(Index size, F function) {
  return LocalEnergy<S, F>(size, std::move(function));
}

static_assert(MultilinearLocalTerm<IsingQuadratic<double>>);
static_assert(MultilinearLocalTerm<LinearField<float>>);

}  // namespace kspin
