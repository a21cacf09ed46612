// kspin/mimo/mimo.hpp - massive-MIMO downlink beamforming with the K-spin engine (App. F,
// Eq. 23-29): the model, the classical baselines, WMMSE and the K-spin beamformer in solve and
// learned modes. The SLSQP baseline needs NLopt and is included separately:
// #include <kspin/mimo/slsqp.hpp> (see that header); so is the by-name registry and comparison of
// every method, <kspin/mimo/methods.hpp>, which includes slsqp.hpp when KSPIN_WITH_NLOPT is set.
// Threads: functions that take their workspace as an argument, and every free function without
// one, are safe to call concurrently; objects holding scratch (NegativeSumRate and so the
// BeamformingHamiltonian, LearnedObjective, the *Workspace structs) are one per thread.
#pragma once

#include "kspin/mimo/common.hpp"

#include "kspin/mimo/channel.hpp"
#include "kspin/mimo/sum_rate.hpp"
#include "kspin/mimo/baselines.hpp"
#include "kspin/mimo/wmmse.hpp"
#include "kspin/mimo/objective.hpp"
#include "kspin/mimo/kspin_solve.hpp"
#include "kspin/mimo/learned.hpp"
