// kspin/rl/algo/algo.hpp - training algorithms and what drives them: configs, checkpoints, the
// Trainer concept, PPO(+H), DDPG(+PER, +H), the multi-seed runner and its statistics.
#pragma once

#include "kspin/rl/algo/checkpoint.hpp"
#include "kspin/rl/algo/config.hpp"
#include "kspin/rl/algo/ddpg.hpp"
#include "kspin/rl/algo/ppo.hpp"
#include "kspin/rl/algo/replay.hpp"
#include "kspin/rl/algo/runner.hpp"
#include "kspin/rl/algo/state_io.hpp"
#include "kspin/rl/algo/statistics.hpp"
#include "kspin/rl/algo/training.hpp"
