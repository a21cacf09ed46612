// kspin/core/finite_difference.hpp - central finite differences, to check a gradient.
#pragma once

#include "kspin/core/error.hpp"
#include "kspin/core/types.hpp"

#include <cmath>

namespace kspin {

// (f(x + h e_i) - f(x - h e_i)) / 2h for every coordinate of x. For complex x both the real and
// the imaginary part are perturbed and the result is the Wirtinger gradient d/dRe + i d/dIm, the
// convention of every kspin gradient. `f` takes a plain matrix of x's type and returns a real.
template <class F, class Derived>
typename Derived::PlainObject central_difference_gradient(F&& f, const Eigen::MatrixBase<Derived>& x,
                                                          double step = 1e-6) {
  using Plain = typename Derived::PlainObject;
  using S = typename Derived::Scalar;
  using Real = RealOf<S>;
  detail::require(std::isfinite(step) && step > 0, "central_difference_gradient", "step must be finite and > 0");
  Plain point = x;
  Plain result(x.rows(), x.cols());
  const Real h = static_cast<Real>(step);
  auto partial = [&](Index i, S direction) {
    const S saved = point(i);
    point(i) = saved + direction * h;
    const Real up = static_cast<Real>(f(point));
    point(i) = saved - direction * h;
    const Real down = static_cast<Real>(f(point));
    point(i) = saved;
    return (up - down) / (Real(2) * h);
  };
  for (Index i = 0; i < point.size(); ++i) {
    if constexpr (is_complex_v<S>) {
      result(i) = S(partial(i, S(1, 0)), partial(i, S(0, 1)));
    } else {
      result(i) = partial(i, S(1));
    }
  }
  return result;
}

}  // namespace kspin
