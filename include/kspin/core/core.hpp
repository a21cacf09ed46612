// kspin/core/core.hpp - the core engine: spin domains, transfer operators, path-reward tensors,
// local terms, the energy/gradient engine, the Eq. 5 estimator and the optimizers; and what every
// family shares: the clock, the budget, the worker pool, the annealing schedule, text files, JSON.
#pragma once

#include "kspin/core/types.hpp"
#include "kspin/core/error.hpp"
#include "kspin/core/status.hpp"
#include "kspin/core/callbacks.hpp"
#include "kspin/core/transfer.hpp"
#include "kspin/core/graph.hpp"
#include "kspin/core/tensor.hpp"
#include "kspin/core/local_terms.hpp"
#include "kspin/core/hamiltonian.hpp"
#include "kspin/core/domains.hpp"
#include "kspin/core/flips.hpp"
#include "kspin/core/problem.hpp"
#include "kspin/core/estimator.hpp"
#include "kspin/core/optimize.hpp"
#include "kspin/core/finite_difference.hpp"
#include "kspin/core/random.hpp"
#include "kspin/core/entropy.hpp"
#include "kspin/core/clock.hpp"
#include "kspin/core/budget.hpp"
#include "kspin/core/worker_pool.hpp"
#include "kspin/core/interrupt.hpp"
#include "kspin/core/schedule.hpp"
#include "kspin/core/text_io.hpp"
#include "kspin/core/json.hpp"
