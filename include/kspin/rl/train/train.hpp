// kspin/rl/train/train.hpp - training-loop pieces shared by PPO and DDPG: GAE, running statistics.
#pragma once

#include "kspin/rl/train/gae.hpp"
#include "kspin/rl/train/running_stats.hpp"
