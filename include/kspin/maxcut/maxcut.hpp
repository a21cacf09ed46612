// kspin/maxcut/maxcut.hpp - graph Max-Cut with K-spin replicas (App. D): graph and partition
// files, the Ising form, 1-flip local search, Breakout Local Search and the anytime solver.
#pragma once

#include "kspin/maxcut/common.hpp"
#include "kspin/maxcut/graph_io.hpp"
#include "kspin/maxcut/cut.hpp"
#include "kspin/maxcut/search.hpp"
#include "kspin/maxcut/elite.hpp"
#include "kspin/maxcut/reduction.hpp"
#include "kspin/maxcut/replica.hpp"
#include "kspin/maxcut/solver.hpp"
