// kspin/maxcut/maxcut.hpp - graph Max-Cut with K-spin replicas (App. D): graph and partition
// files, the Ising form, 1-flip local search, Breakout Local Search and the anytime solver; QUBO
// problems through the same solver (their file formats and the exact reductions).
#pragma once

#include "kspin/maxcut/common.hpp"
#include "kspin/maxcut/graph_io.hpp"
#include "kspin/maxcut/cut.hpp"
#include "kspin/maxcut/dense_cut.hpp"
#include "kspin/maxcut/dense_integer.hpp"
#include "kspin/maxcut/search.hpp"
#include "kspin/maxcut/elite.hpp"
#include "kspin/maxcut/reduction.hpp"
#include "kspin/maxcut/replica.hpp"
#include "kspin/maxcut/solver.hpp"
#include "kspin/maxcut/qubo.hpp"
#include "kspin/maxcut/qubo_io.hpp"
#include "kspin/maxcut/qubo_generators.hpp"
