// kspin/maxcut/common.hpp - what every header of kspin/maxcut/ shares: its private namespace
// kspin::maxcut::detail sees kspin::detail (require, fail, fail_io, ...), so that maxcut code
// writes detail::require(...) as the rest of kspin does (kspin/rl/common.hpp does the same).
#pragma once

#include "kspin/core/error.hpp"
#include "kspin/core/status.hpp"
#include "kspin/core/types.hpp"

namespace kspin::maxcut::detail {
using namespace ::kspin::detail;
}  // namespace kspin::maxcut::detail
