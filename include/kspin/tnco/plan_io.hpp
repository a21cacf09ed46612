// kspin/tnco/plan_io.hpp - sliced plans (slicing.hpp) as JSON:
//     {"path": [[0, 1], [2, 0], ...], "sliced_indices": ["a", "b"]}
// The path is one list of pairs in opt_einsum's linear form (or SSA, as the caller says, like
// path_io.hpp); the sliced indices are named by the network's labels (index_label: the names of
// cotengra's JSON or of the einsum letters, else "i<id>"), so a plan written for a cotengra
// network names cotengra's indices. Errors as in formats.hpp.
#pragma once

#include "kspin/core/json.hpp"
#include "kspin/core/text_io.hpp"
#include "kspin/tnco/common.hpp"
#include "kspin/tnco/json_value.hpp"
#include "kspin/tnco/network.hpp"
#include "kspin/tnco/path.hpp"
#include "kspin/tnco/path_io.hpp"
#include "kspin/tnco/slicing.hpp"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace kspin::tnco {

// The form of a plan's path: opt_einsum's linear positions or SSA ids (path.hpp).
enum class PathForm { linear, ssa };

// Reads a plan for `network`. Throws std::invalid_argument ("<source>:<line>: ...") for
// malformed JSON, no "path" or a mistyped one, a step that is not a pair of tensor ids, a sliced
// index that is not a string or not an index of the network, one named twice, an output index
// unless `allow_output`, and a path that is not complete for the network. Other keys are ignored;
// no "sliced_indices" means none.
inline SlicedPlan parse_plan_json(std::string_view text, const Network& network, std::string_view source = "plan",
                                  PathForm form = PathForm::linear, bool allow_output = false) {
  using detail::JsonValue;
  validate(network, source);
  const JsonValue root = detail::parse_json(text, source);
  if (root.kind != JsonValue::Kind::object)
    detail::fail_at(source, root.line, "expected a JSON object with \"path\" and \"sliced_indices\", found ",
                    detail::json_kind_name(root.kind));
  const JsonValue* path = root.find("path");
  if (path == nullptr) detail::fail_at(source, root.line, "the object has no \"path\"");
  if (path->kind != JsonValue::Kind::array)
    detail::fail_at(source, path->line, "\"path\" must be an array of pairs, found ", detail::json_kind_name(path->kind));
  std::vector<PathStep> steps;
  for (std::size_t t = 0; t < path->items.size(); ++t) {
    const JsonValue& step = path->items[t];
    if (step.kind != JsonValue::Kind::array || step.items.size() != 2)
      detail::fail_at(source, step.line, "step ", t, " must be a pair of tensors, [a, b]");
    PathStep pair{};
    for (std::size_t k = 0; k < 2; ++k)
      pair[k] = static_cast<Index>(detail::json_integer(step.items[k], source, "a tensor of step " + std::to_string(t), 0,
                                                        std::numeric_limits<std::int32_t>::max()));
    steps.push_back(pair);
  }
  SlicedPlan plan;
  plan.path = form == PathForm::ssa ? SsaPath{steps} : linear_to_ssa(network.tensor_count(), LinearPath{steps}, source);
  if (form == PathForm::ssa) validate_ssa_path(network.tensor_count(), plan.path, source);
  if (const JsonValue* sliced = root.find("sliced_indices")) {
    if (sliced->kind != JsonValue::Kind::array)
      detail::fail_at(source, sliced->line, "\"sliced_indices\" must be an array of index names, found ",
                      detail::json_kind_name(sliced->kind));
    std::unordered_map<std::string, Index> id_of;
    for (Index i = 0; i < network.index_count(); ++i) id_of.emplace(index_label(network, i), i);
    std::vector<char> is_output(static_cast<std::size_t>(network.index_count()), 0);
    for (const Index i : network.output) is_output[static_cast<std::size_t>(i)] = 1;
    for (const JsonValue& name : sliced->items) {
      if (name.kind != JsonValue::Kind::string)
        detail::fail_at(source, name.line, "\"sliced_indices\" holds ", detail::json_kind_name(name.kind),
                        " where an index name (a string) was expected");
      const auto it = id_of.find(name.text);
      if (it == id_of.end()) detail::fail_at(source, name.line, "sliced index \"", name.text, "\" is not an index of the network");
      if (std::find(plan.sliced.begin(), plan.sliced.end(), it->second) != plan.sliced.end())
        detail::fail_at(source, name.line, "sliced index \"", name.text, "\" is named twice");
      if (!allow_output && is_output[static_cast<std::size_t>(it->second)])
        detail::fail_at(source, name.line, "sliced index \"", name.text,
                        "\" is an output index; slicing it splits the output into blocks and must be allowed");
      plan.sliced.push_back(it->second);
    }
  }
  validate_plan(network, plan, allow_output, source);
  return plan;
}

inline SlicedPlan read_plan_file(const std::filesystem::path& file, const Network& network, PathForm form = PathForm::linear,
                                 bool allow_output = false) {
  return parse_plan_json(detail::read_text_file(file), network, file.string(), form, allow_output);
}

// {"path": [...], "sliced_indices": [...]} on one line; parse_plan_json reads it back (the plan
// is validated first, output indices allowed).
inline std::string format_plan_json(const Network& network, const SlicedPlan& plan, PathForm form = PathForm::linear) {
  validate_plan(network, plan, true, "format_plan_json");
  std::string steps = form == PathForm::ssa ? format_path(plan.path) : format_path(ssa_to_linear(network.tensor_count(), plan.path));
  if (!steps.empty() && steps.back() == '\n') steps.pop_back();
  std::string out = "{\"path\": " + steps + ", \"sliced_indices\": [";
  for (std::size_t k = 0; k < plan.sliced.size(); ++k) {
    if (k > 0) out += ", ";
    json::append_string(out, index_label(network, plan.sliced[k]));
  }
  out += "]}\n";
  return out;
}

inline void write_plan_file(const std::filesystem::path& file, const Network& network, const SlicedPlan& plan,
                            PathForm form = PathForm::linear) {
  detail::write_text_file(file, format_plan_json(network, plan, form));
}

// Whether `text` looks like a plan (a JSON object) rather than a bare path list: its first
// character other than white space or a '#' comment line is '{'.
inline bool looks_like_plan(std::string_view text) {
  std::size_t p = 0;
  while (p < text.size()) {
    const char c = text[p];
    if (c == '#') {
      while (p < text.size() && text[p] != '\n') ++p;
    } else if (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
      ++p;
    } else {
      return c == '{';
    }
  }
  return false;
}

}  // namespace kspin::tnco
