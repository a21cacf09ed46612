// kspin/rl/policy/policy.hpp - policies: the diagonal Gaussian (PPO) and the tanh actor (DDPG).
#pragma once

#include "kspin/rl/policy/gaussian.hpp"
#include "kspin/rl/policy/deterministic.hpp"
