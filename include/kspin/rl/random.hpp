// kspin/rl/random.hpp - the random draws of kspin::rl: core's seeded generator and draws
// (kspin::Rng, kspin/core/random.hpp) under kspin::rl's names.
#pragma once

#include "kspin/core/random.hpp"
#include "kspin/rl/common.hpp"


namespace kspin::rl {

using Rng = ::kspin::Rng;

// The draws are core's (kspin/core/random.hpp); these names keep `rl::standard_normal` etc. valid.
using ::kspin::fill_standard_normal;
using ::kspin::mix_seed;
using ::kspin::standard_normal;
using ::kspin::uniform;
using ::kspin::uniform01;
using ::kspin::uniform_index;

}  // namespace kspin::rl
