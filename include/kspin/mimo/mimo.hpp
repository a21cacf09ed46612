// kspin/mimo/mimo.hpp - massive-MIMO downlink beamforming with the K-spin engine (App. F,
// Eq. 23-29): the model, the classical baselines, WMMSE and the K-spin beamformer in solve and
// learned modes. The SLSQP baseline needs NLopt and is included separately:
// #include <kspin/mimo/slsqp.hpp> (see that header).
#pragma once

#include "kspin/mimo/channel.hpp"
#include "kspin/mimo/sum_rate.hpp"
#include "kspin/mimo/baselines.hpp"
#include "kspin/mimo/wmmse.hpp"
#include "kspin/mimo/objective.hpp"
#include "kspin/mimo/kspin_solve.hpp"
#include "kspin/mimo/learned.hpp"
