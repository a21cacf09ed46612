// kspin/rl/tabular/tabular.hpp - finite MDPs, value iteration and Q-learning with and without the
// H-term: the check of App. B.
#pragma once

#include "kspin/rl/tabular/finite_mdp.hpp"
#include "kspin/rl/tabular/bellman.hpp"
