// kspin/kspin.hpp - the whole library: #include <kspin/kspin.hpp>.
#pragma once

#include "kspin/core/core.hpp"
#include "kspin/maxcut/maxcut.hpp"
#include "kspin/mimo/mimo.hpp"
#include "kspin/rl/rl.hpp"
#include "kspin/tnco/tnco.hpp"
