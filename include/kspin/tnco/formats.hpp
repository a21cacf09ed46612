// kspin/tnco/formats.hpp - networks and paths in the formats other tools exchange, and the
// tensor train and ring of the paper's Table 10: one header per format, all included here.
//
//   einsum.hpp         opt_einsum's equation with shapes: the first non-empty line is the
//                      equation, then the shapes (see parse_einsum); opt_einsum's symbols.
//   cotengra_json.hpp  {"inputs": [...], "output": [...], "size_dict": {...}}.
//   rlsolver.hpp       RLSolver's lists: a Python list of lists, row i = the tensors adjacent to
//                      tensor i; each adjacent pair is one index (of dimension 2 by default).
//   path_io.hpp        paths: one list of pairs, [[0, 1], [2, 0], ...] (JSON and a Python
//                      literal opt_einsum takes as optimize=); reading also takes [(0, 1), (2, 0)].
//   generators.hpp     tensor_train and tensor_ring.
//
// Every reader takes the text and a `source` that names it in errors; a read_*_file wrapper
// reads a file and names it. Malformed text is bad input (std::invalid_argument,
// "kspin: <source>:<line>: <what>"); a file that cannot be opened, read or written is an I/O
// failure (std::runtime_error, "kspin: <file>: cannot open ..."), as in kspin/core/error.hpp.
#pragma once

#include "kspin/tnco/cotengra_json.hpp"
#include "kspin/tnco/einsum.hpp"
#include "kspin/tnco/generators.hpp"
#include "kspin/tnco/path_io.hpp"
#include "kspin/tnco/rlsolver.hpp"
