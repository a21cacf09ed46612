// kspin/rl/env/env.hpp - environments: the interface, vectorized stepping, classic control and
// the App. B MDPs.
#pragma once

#include "kspin/rl/env/environment.hpp"
#include "kspin/rl/env/classic_control.hpp"
#include "kspin/rl/env/toy_mdps.hpp"
