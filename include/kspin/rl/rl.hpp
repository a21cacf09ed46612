// kspin/rl/rl.hpp - reinforcement learning with the H-term (Sections 3-4, App. A-C): neural
// networks, policies, environments, the tabular check of App. B, and the training algorithms.
#pragma once

#include "kspin/rl/common.hpp"
#include "kspin/rl/random.hpp"
#include "kspin/rl/nn/nn.hpp"
#include "kspin/rl/policy/policy.hpp"
#include "kspin/rl/env/env.hpp"
#include "kspin/rl/tabular/tabular.hpp"
#include "kspin/rl/hterm/hterm.hpp"
#include "kspin/rl/train/train.hpp"
#include "kspin/rl/algo/algo.hpp"
