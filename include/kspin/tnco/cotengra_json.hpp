// kspin/tnco/cotengra_json.hpp - networks as cotengra's JSON, {"inputs": [...], "output": [...],
// "size_dict": {...}}: read through json_value.hpp, written with kspin/core/json.hpp. Errors as
// in formats.hpp.
#pragma once

#include "kspin/core/json.hpp"
#include "kspin/core/text_io.hpp"
#include "kspin/tnco/common.hpp"
#include "kspin/tnco/json_value.hpp"
#include "kspin/tnco/network.hpp"
#include "kspin/tnco/text_scan.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

namespace kspin::tnco {

namespace detail {
// index_label(network, i), built without `"i" + std::to_string(i)` (GCC 12 warns falsely there).
inline std::string label_text(const Network& network, Index i) {
  if (!network.index_names.empty()) return network.index_names[static_cast<std::size_t>(i)];
  std::string label = "i";
  label += std::to_string(i);
  return label;
}
}  // namespace detail

// Reads cotengra's {"inputs": [...], "output": [...], "size_dict": {...}}:
//   inputs:    one entry per tensor, a list of index names (strings), or one string whose every
//              code point is a name ("abcd", as in quimb/cotengra's equation form);
//   output:    the same form (optional: absent means closed);
//   size_dict: every name -> its dimension (an integer >= 1).
// Other keys are ignored. Index ids follow the first appearance in the inputs; index_names
// keep the names. Throws std::invalid_argument ("<source>:<line>: ...") for malformed JSON, a
// missing or mistyped field, an empty name, a name repeated within one tensor (a trace), a name
// without a size, a size_dict entry no input uses, an output name on no input or repeated.
inline Network parse_cotengra_json(std::string_view text, std::string_view source = "cotengra JSON") {
  using detail::JsonValue;
  const JsonValue root = detail::parse_json(text, source);
  if (root.kind != JsonValue::Kind::object)
    detail::fail_at(source, root.line, "expected a JSON object with inputs, output and size_dict, found ",
                    detail::json_kind_name(root.kind));
  const JsonValue* inputs = root.find("inputs");
  const JsonValue* output = root.find("output");
  const JsonValue* sizes = root.find("size_dict");
  if (inputs == nullptr) detail::fail_at(source, root.line, "the object has no \"inputs\"");
  if (sizes == nullptr) detail::fail_at(source, root.line, "the object has no \"size_dict\"");
  if (inputs->kind != JsonValue::Kind::array)
    detail::fail_at(source, inputs->line, "\"inputs\" must be an array, found ", detail::json_kind_name(inputs->kind));
  if (sizes->kind != JsonValue::Kind::object)
    detail::fail_at(source, sizes->line, "\"size_dict\" must be an object, found ", detail::json_kind_name(sizes->kind));

  // The names of one term, with their lines.
  const auto names_of = [&](const JsonValue& term, std::string_view what) {
    std::vector<std::pair<std::string, std::size_t>> names;
    if (term.kind == JsonValue::Kind::string) {
      for (std::size_t p = 0; p < term.text.size();) {
        const std::size_t start = p;
        char32_t code = 0;
        detail::next_code_point(term.text, p, code);  // the JSON reader checked the UTF-8
        names.emplace_back(term.text.substr(start, p - start), term.line);
      }
    } else if (term.kind == JsonValue::Kind::array) {
      for (const JsonValue& name : term.items) {
        if (name.kind != JsonValue::Kind::string)
          detail::fail_at(source, name.line, what, " holds ", detail::json_kind_name(name.kind),
                          " where an index name (a string) was expected");
        if (name.text.empty()) detail::fail_at(source, name.line, what, " holds an empty index name");
        names.emplace_back(name.text, name.line);
      }
    } else {
      detail::fail_at(source, term.line, what, " must be a list of names or a string, found ",
                      detail::json_kind_name(term.kind));
    }
    return names;
  };

  Network network;
  std::unordered_map<std::string, Index> id_of;
  std::vector<std::size_t> first_line;
  for (std::size_t t = 0; t < inputs->items.size(); ++t) {
    const std::string what = "input " + std::to_string(t);
    std::vector<Index> tensor;
    for (auto& [name, name_line] : names_of(inputs->items[t], what)) {
      auto [it, inserted] = id_of.emplace(name, network.index_count());
      if (inserted) {
        network.index_names.push_back(name);
        network.dimensions.push_back(0);
        first_line.push_back(name_line);
      }
      if (std::find(tensor.begin(), tensor.end(), it->second) != tensor.end())
        detail::fail_at(source, name_line, what, " repeats index \"", name, "\" (a trace; sum it out first)");
      tensor.push_back(it->second);
    }
    network.tensors.push_back(std::move(tensor));
  }
  if (network.tensors.empty()) detail::fail_at(source, inputs->line, "\"inputs\" is empty (no tensors)");
  if (output != nullptr) {
    for (auto& [name, name_line] : names_of(*output, "\"output\"")) {
      const auto it = id_of.find(name);
      if (it == id_of.end()) detail::fail_at(source, name_line, "output index \"", name, "\" is on no input");
      if (std::find(network.output.begin(), network.output.end(), it->second) != network.output.end())
        detail::fail_at(source, name_line, "the output repeats index \"", name, "\"");
      network.output.push_back(it->second);
    }
  }
  for (std::size_t m = 0; m < sizes->member_names.size(); ++m) {
    const std::string& name = sizes->member_names[m];
    const detail::JsonValue& size = sizes->member_values[m];
    const auto it = id_of.find(name);
    if (it == id_of.end())
      detail::fail_at(source, size.line, "size_dict gives a size to \"", name, "\", which no input uses");
    network.dimensions[static_cast<std::size_t>(it->second)] = detail::json_integer(
        size, source, "the size of \"" + name + "\"", 1, std::numeric_limits<std::int64_t>::max());
  }
  for (Index i = 0; i < network.index_count(); ++i)
    if (network.dimensions[static_cast<std::size_t>(i)] == 0)
      detail::fail_at(source, first_line[static_cast<std::size_t>(i)], "index \"",
                      network.index_names[static_cast<std::size_t>(i)], "\" has no entry in size_dict");
  validate(network, source);
  return network;
}

inline Network read_cotengra_json_file(const std::filesystem::path& path) {
  return parse_cotengra_json(detail::read_text_file(path), path.string());
}

// Writes the cotengra form, one tensor per line, names from index_label (the index_names, or
// "i<id>"): parse_cotengra_json reads it back to the same network.
inline std::string format_cotengra_json(const Network& network) {
  validate(network, "format_cotengra_json");
  for (Index i = 0; i < network.index_count(); ++i)
    detail::require(detail::valid_utf8(detail::label_text(network, i)), "format_cotengra_json", "index ", i,
                    " has a name that is not valid UTF-8");
  const auto name_list = [&](const std::vector<Index>& indices) {
    std::string out = "[";
    for (std::size_t k = 0; k < indices.size(); ++k) {
      if (k > 0) out += ", ";
      json::append_string(out, detail::label_text(network, indices[k]));
    }
    out += ']';
    return out;
  };
  std::string out = "{\n  \"inputs\": [\n";
  for (std::size_t t = 0; t < network.tensors.size(); ++t) {
    out += "    " + name_list(network.tensors[t]);
    out += t + 1 < network.tensors.size() ? ",\n" : "\n";
  }
  out += "  ],\n  \"output\": " + name_list(network.output) + ",\n  \"size_dict\": {\n";
  for (Index i = 0; i < network.index_count(); ++i) {
    out += "    ";
    json::append_string(out, detail::label_text(network, i));
    out += ": " + std::to_string(network.dimensions[static_cast<std::size_t>(i)]);
    out += i + 1 < network.index_count() ? ",\n" : "\n";
  }
  out += "  }\n}\n";
  return out;
}

inline void write_cotengra_json_file(const std::filesystem::path& path, const Network& network) {
  detail::write_text_file(path, format_cotengra_json(network));
}

}  // namespace kspin::tnco
