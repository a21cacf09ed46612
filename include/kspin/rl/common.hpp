// kspin/rl/common.hpp - what every kspin::rl header shares: core's error convention.
#pragma once

#include "kspin/core/error.hpp"
#include "kspin/core/types.hpp"

#include <type_traits>

namespace kspin::rl {

// Argument types of the function templates of kspin::rl. The scalar is taken from another
// argument (the network, the state) and never deduced from these, so a plain Matrix, a block or
// an expression converts (Eigen::Ref: no copy for plain storage).
template <class S> using InMatrix = Eigen::Ref<const Matrix<std::type_identity_t<S>>>;
template <class S> using OutMatrix = Eigen::Ref<Matrix<std::type_identity_t<S>>>;
template <class S> using InVector = Eigen::Ref<const Vector<std::type_identity_t<S>>>;
template <class S> using OutVector = Eigen::Ref<Vector<std::type_identity_t<S>>>;
namespace detail {
// kspin::rl::detail extends kspin::detail: `detail::require(...)` (and validate_nested) inside
// kspin::rl finds core's.
using namespace ::kspin::detail;

}  // namespace detail
}  // namespace kspin::rl
