// kspin/tnco/path_io.hpp - contraction paths as text: one list of pairs, [[0, 1], [2, 0], ...]
// (JSON, and a Python literal opt_einsum takes as optimize=); reading also takes
// [(0, 1), (2, 0)]. Errors as in formats.hpp.
#pragma once

#include "kspin/core/text_io.hpp"
#include "kspin/tnco/common.hpp"
#include "kspin/tnco/literal.hpp"
#include "kspin/tnco/path.hpp"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace kspin::tnco {

namespace detail {
inline std::vector<PathStep> parse_steps(std::string_view text, std::string_view source) {
  const LiteralNode root = parse_literal(text, source);
  if (!root.is_sequence) fail_at(source, root.line, "expected a list of pairs, found the number ", root.value);
  std::vector<PathStep> steps;
  for (std::size_t t = 0; t < root.items.size(); ++t) {
    const LiteralNode& step = root.items[t];
    if (!step.is_sequence) fail_at(source, step.line, "step ", t, " must be a pair, found the number ", step.value);
    if (step.items.size() != 2)
      fail_at(source, step.line, "step ", t, " has ", step.items.size(),
              " entries; only pairwise steps (two tensors) are supported");
    PathStep pair{};
    for (std::size_t k = 0; k < 2; ++k) {
      const LiteralNode& id = step.items[k];
      if (id.is_sequence) fail_at(source, id.line, "step ", t, " holds a nested list where a tensor was expected");
      if (id.value < 0 || id.value > std::numeric_limits<std::int32_t>::max())
        fail_at(source, id.line, "step ", t, " names tensor ", id.value, ", outside [0, 2^31)");
      pair[k] = static_cast<Index>(id.value);
    }
    steps.push_back(pair);
  }
  return steps;
}

inline std::string format_steps(const std::vector<PathStep>& steps) {
  std::string out = "[";
  for (std::size_t t = 0; t < steps.size(); ++t) {
    if (t > 0) out += ", ";
    out += '[';
    out += std::to_string(steps[t][0]);
    out += ", ";
    out += std::to_string(steps[t][1]);
    out += ']';
  }
  out += "]\n";
  return out;
}
}  // namespace detail

// Reads a path written as one list of pairs, [[0, 1], [2, 0]] or [(0, 1), (2, 0)], over any
// number of lines ('#' starts a comment). Throws std::invalid_argument ("<source>:<line>: ...")
// for a malformed list, a step that is not a pair (opt_einsum's steps of one or three tensors
// are not supported) or a negative id. With tensor_count >= 0 the path is also checked to be
// complete for that many tensors (validate_ssa_path / linear_to_ssa, the message naming source).
inline LinearPath parse_linear_path(std::string_view text, std::string_view source = "path", Index tensor_count = -1) {
  LinearPath path{detail::parse_steps(text, source)};
  if (tensor_count >= 0) linear_to_ssa(tensor_count, path, source);
  return path;
}
inline SsaPath parse_ssa_path(std::string_view text, std::string_view source = "path", Index tensor_count = -1) {
  SsaPath path{detail::parse_steps(text, source)};
  if (tensor_count >= 0) validate_ssa_path(tensor_count, path, source);
  return path;
}
inline LinearPath read_linear_path_file(const std::filesystem::path& path, Index tensor_count = -1) {
  return parse_linear_path(detail::read_text_file(path), path.string(), tensor_count);
}
inline SsaPath read_ssa_path_file(const std::filesystem::path& path, Index tensor_count = -1) {
  return parse_ssa_path(detail::read_text_file(path), path.string(), tensor_count);
}

// "[[0, 1], [2, 0]]\n": valid JSON, and a Python literal opt_einsum takes as optimize= (for a
// linear path).
inline std::string format_path(const LinearPath& path) { return detail::format_steps(path.steps); }
inline std::string format_path(const SsaPath& path) { return detail::format_steps(path.steps); }
inline void write_path_file(const std::filesystem::path& file, const LinearPath& path) {
  detail::write_text_file(file, format_path(path));
}
inline void write_path_file(const std::filesystem::path& file, const SsaPath& path) {
  detail::write_text_file(file, format_path(path));
}

}  // namespace kspin::tnco
