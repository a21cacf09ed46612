// kspin/rl/common.hpp - what every kspin::rl header shares: core's error convention.
#pragma once

#include "kspin/core/error.hpp"
#include "kspin/core/types.hpp"

#include <stdexcept>
#include <string_view>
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
// kspin::rl::detail extends kspin::detail: `detail::require(...)` inside kspin::rl finds core's.
using namespace ::kspin::detail;

// The one way a parameters struct validates a nested one: nested.validate() is the single source
// of truth for its fields, and its std::invalid_argument is rethrown with the field path, e.g.
//     "kspin: DdpgParameters: h_term: HTermParameters: lambda must be finite and > 0".
template <class Nested> void validate_nested(const Nested& nested, std::string_view where, std::string_view field) {
  try {
    nested.validate();
  } catch (const std::invalid_argument& error) {
    std::string_view message = error.what();
    if (message.starts_with("kspin: ")) message.remove_prefix(7);
    fail(where, field, ": ", message);
  }
}
}  // namespace detail
}  // namespace kspin::rl
