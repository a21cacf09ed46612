// kspin/tnco/tnco.hpp - tensor-network contraction ordering (App. E): networks and their file
// formats, exact contraction costs, a small dense contractor, qsim circuits as amplitude
// networks, the optimizers that search for cheap paths, sliced plans within a memory target, and
// the executor that contracts data along them.
#pragma once

#include "kspin/tnco/network.hpp"
#include "kspin/tnco/scaled_number.hpp"
#include "kspin/tnco/path.hpp"
#include "kspin/tnco/cost.hpp"
#include "kspin/tnco/contract.hpp"
#include "kspin/tnco/formats.hpp"
#include "kspin/tnco/qsim.hpp"
#include "kspin/tnco/simplify.hpp"
#include "kspin/tnco/search.hpp"
#include "kspin/tnco/greedy.hpp"
#include "kspin/tnco/optimal.hpp"
#include "kspin/tnco/tree.hpp"
#include "kspin/tnco/partition.hpp"
#include "kspin/tnco/kspin_order.hpp"
#include "kspin/tnco/slicing.hpp"
#include "kspin/tnco/slice_finder.hpp"
#include "kspin/tnco/plan_io.hpp"
#include "kspin/tnco/find_path.hpp"
#include "kspin/tnco/executor.hpp"
#include "kspin/tnco/npy_io.hpp"
