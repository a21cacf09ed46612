// kspin/tnco/common.hpp - what every header of kspin/tnco/ shares: its private namespace
// kspin::tnco::detail sees kspin::detail (require, fail, fail_io, ...), as the other families do.
#pragma once

#include "kspin/core/error.hpp"
#include "kspin/core/status.hpp"
#include "kspin/core/types.hpp"

namespace kspin::tnco::detail {
using namespace ::kspin::detail;
}  // namespace kspin::tnco::detail
