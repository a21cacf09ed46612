// kspin/mimo/common.hpp - what every kspin::mimo header includes: core's error convention, the
// one random source (kspin::Rng), the one status type, and the family's private namespace.
#pragma once

#include "kspin/core/error.hpp"
#include "kspin/core/random.hpp"
#include "kspin/core/status.hpp"
#include "kspin/core/types.hpp"

// kspin::mimo::detail is the family's private namespace; it sees core's kspin::detail helpers
// (require, fail, fail_io, require_finite), so `detail::require` works inside kspin::mimo.
namespace kspin::mimo::detail {
using namespace ::kspin::detail;
}  // namespace kspin::mimo::detail
