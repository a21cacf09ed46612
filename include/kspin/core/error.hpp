// kspin/core/error.hpp - the one error convention of kspin.
//
// Every piece of bad input (wrong sizes, K < 1, gamma outside (0, 1], NaN or Inf, an empty
// graph, an out-of-range parameter) raises std::invalid_argument. The message always reads
//     kspin: <where>: <parameter> <what is wrong>
// so that it names the function or struct and the parameter at fault.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

namespace kspin::detail {

[[noreturn]] inline void fail(std::string_view where, std::string_view message) {
  std::string text = "kspin: ";
  text.append(where);
  text.append(": ");
  text.append(message);
  throw std::invalid_argument(text);
}

inline void require(bool ok, std::string_view where, std::string_view message) {
  if (!ok) fail(where, message);
}

// Throws when any coefficient of `values` is NaN or +-Inf; `name` is the parameter's name.
template <class Derived>
void require_finite(const Eigen::DenseBase<Derived>& values, std::string_view where,
                    std::string_view name) {
  if (!values.allFinite()) {
    fail(where, std::string(name) + " contains NaN or Inf");
  }
}

template <class Real>
void require_finite_scalar(Real value, std::string_view where, std::string_view name) {
  if (!std::isfinite(value)) fail(where, std::string(name) + " is NaN or Inf");
}

}  // namespace kspin::detail
