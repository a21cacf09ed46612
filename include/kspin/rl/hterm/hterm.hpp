// kspin/rl/hterm/hterm.hpp - the H-term for actors: the segment buffer D2 and the Eq. 5 gradient.
#pragma once

#include "kspin/rl/hterm/segment_buffer.hpp"
#include "kspin/rl/hterm/h_gradient.hpp"
