// kspin/rl/nn/nn.hpp - neural networks for kspin::rl: Mlp, Adam, clipping, save/load.
#pragma once

#include "kspin/rl/nn/mlp.hpp"
#include "kspin/rl/nn/adam.hpp"
#include "kspin/rl/nn/serialize.hpp"
