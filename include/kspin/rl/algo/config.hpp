// kspin/rl/algo/config.hpp - hyperparameters from plain `key = value` files.
//
// A parameters struct exposes its fields by one free function found by argument-dependent lookup:
//     template <class Visitor> void visit_fields(PpoParameters& p, Visitor&& visit) {
//       visit("learning_rate", p.learning_rate);  // double, Index, bool, std::vector<Index>, enums
//       ...
//     }
// apply_config() sets the fields named in a file; format_config() writes every field back in the
// same syntax (what a run records beside its results, so that it can be repeated).
//
// File syntax: one `key = value` per line; `#` starts a comment; blank lines are skipped. Values:
// numbers (`3e-4`, `256`), booleans (`true` / `false`), integer lists (`64, 64`, or `none` for an
// empty list), enum names (`most_recent`). An unknown key, a key given twice, a malformed line or
// a bad value raises std::invalid_argument naming the file, the line and the key; a file that
// cannot be opened or read, std::runtime_error (kspin/core/error.hpp's fail_io).
#pragma once

#include "kspin/rl/common.hpp"
#include "kspin/rl/hterm/h_gradient.hpp"
#include "kspin/rl/hterm/segment_buffer.hpp"
#include "kspin/rl/nn/mlp.hpp"

#include <charconv>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace kspin::rl {

struct ConfigEntry {
  std::string key;
  std::string value;
  Index line = 0;  // 1-based line in the source
};

// The entries of a config file (source names it in messages).
struct ConfigFile {
  std::string source;
  std::vector<ConfigEntry> entries;
};

namespace detail {
inline std::string_view trim(std::string_view text) {
  const std::size_t first = text.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const std::size_t last = text.find_last_not_of(" \t\r");
  return text.substr(first, last - first + 1);
}
}  // namespace detail

inline ConfigFile parse_config(std::istream& in, const std::string& source) {
  ConfigFile file{source, {}};
  std::string line;
  Index number = 0;
  while (std::getline(in, line)) {
    ++number;
    std::string_view text(line);
    if (const std::size_t hash = text.find('#'); hash != std::string_view::npos) text = text.substr(0, hash);
    text = detail::trim(text);
    if (text.empty()) continue;
    const std::size_t equals = text.find('=');
    const std::string where = source + ":" + std::to_string(number);
    detail::require(equals != std::string_view::npos, where, "expected `key = value`, got '", text, "'");
    const std::string_view key = detail::trim(text.substr(0, equals));
    const std::string_view value = detail::trim(text.substr(equals + 1));
    detail::require(!key.empty(), where, "the key before '=' is empty");
    detail::require(!value.empty(), where, "key '", key, "' has no value");
    for (const ConfigEntry& seen : file.entries)
      detail::require(seen.key != key, where, "key '", key, "' is given twice (first on line ", seen.line, ")");
    file.entries.push_back({std::string(key), std::string(value), number});
  }
  return file;
}

// A file that cannot be opened or read raises std::runtime_error (detail::fail_io); malformed
// content std::invalid_argument.
inline ConfigFile read_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) detail::fail_io(path, "cannot open the config file");
  ConfigFile file = parse_config(in, path);
  if (in.bad()) detail::fail_io(path, "cannot read the config file");
  return file;
}

// ---------------------------------------------------------------- values
// parse_config_value(text, field) returns false when text is not a valid value of the field's
// type; format_config_value(field) writes it back. Enums add overloads next to their definition
// (here for those of kspin::rl).
inline bool parse_config_value(std::string_view text, double& value) {
  double parsed = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), parsed);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(parsed)) return false;
  value = parsed;
  return true;
}
inline bool parse_config_value(std::string_view text, Index& value) {
  Index parsed = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), parsed);
  if (error != std::errc() || end != text.data() + text.size()) return false;
  value = parsed;
  return true;
}
inline bool parse_config_value(std::string_view text, bool& value) {
  if (text == "true") value = true;
  else if (text == "false") value = false;
  else return false;
  return true;
}
inline bool parse_config_value(std::string_view text, std::vector<Index>& value) {
  std::vector<Index> parsed;
  if (text != "none") {
    while (true) {
      const std::size_t comma = text.find(',');
      Index item = 0;
      if (!parse_config_value(detail::trim(text.substr(0, comma)), item)) return false;
      parsed.push_back(item);
      if (comma == std::string_view::npos) break;
      text = text.substr(comma + 1);
    }
  }
  value = std::move(parsed);
  return true;
}
inline std::string format_config_value(double value) {
  std::ostringstream out;
  out << std::setprecision(17) << value;
  return out.str();
}
inline std::string format_config_value(Index value) { return std::to_string(value); }
inline std::string format_config_value(bool value) { return value ? "true" : "false"; }
inline std::string format_config_value(const std::vector<Index>& value) {
  if (value.empty()) return "none";
  std::string text;
  for (std::size_t i = 0; i < value.size(); ++i) text += (i ? ", " : "") + std::to_string(value[i]);
  return text;
}

namespace detail {
// Enum <-> name through a table of {name, value} pairs.
template <class E, std::size_t N>
bool parse_enum(std::string_view text, E& value, const std::pair<const char*, E> (&names)[N]) {
  for (const auto& [name, candidate] : names)
    if (text == name) {
      value = candidate;
      return true;
    }
  return false;
}
template <class E, std::size_t N> std::string format_enum(E value, const std::pair<const char*, E> (&names)[N]) {
  for (const auto& [name, candidate] : names)
    if (value == candidate) return name;
  return "unknown";
}
template <class E, std::size_t N> std::string enum_names(const std::pair<const char*, E> (&names)[N]) {
  std::string text;
  for (std::size_t i = 0; i < N; ++i) text += (i ? ", " : "") + std::string(names[i].first);
  return text;
}
inline constexpr std::pair<const char*, Activation> activation_names[] = {
    {"identity", Activation::identity}, {"tanh", Activation::tanh}, {"relu", Activation::relu}};
inline constexpr std::pair<const char*, SegmentSelection> segment_selection_names[] = {
    {"most_recent", SegmentSelection::most_recent}, {"highest_return", SegmentSelection::highest_return}};
inline constexpr std::pair<const char*, RewardNormalization> reward_normalization_names[] = {
    {"none", RewardNormalization::none}, {"min_max", RewardNormalization::min_max},
    {"running_std", RewardNormalization::running_std}, {"running_standardize", RewardNormalization::running_standardize}};
inline constexpr std::pair<const char*, OffPolicyCorrection> off_policy_correction_names[] = {
    {"none", OffPolicyCorrection::none}, {"clipped_importance", OffPolicyCorrection::clipped_importance}};
}  // namespace detail

inline bool parse_config_value(std::string_view t, Activation& v) { return detail::parse_enum(t, v, detail::activation_names); }
inline std::string format_config_value(Activation v) { return detail::format_enum(v, detail::activation_names); }
inline std::string config_value_hint(Activation) { return "one of " + detail::enum_names(detail::activation_names); }
inline bool parse_config_value(std::string_view t, SegmentSelection& v) {
  return detail::parse_enum(t, v, detail::segment_selection_names);
}
inline std::string format_config_value(SegmentSelection v) { return detail::format_enum(v, detail::segment_selection_names); }
inline std::string config_value_hint(SegmentSelection) { return "one of " + detail::enum_names(detail::segment_selection_names); }
inline bool parse_config_value(std::string_view t, RewardNormalization& v) {
  return detail::parse_enum(t, v, detail::reward_normalization_names);
}
inline std::string format_config_value(RewardNormalization v) {
  return detail::format_enum(v, detail::reward_normalization_names);
}
inline std::string config_value_hint(RewardNormalization) {
  return "one of " + detail::enum_names(detail::reward_normalization_names);
}
inline bool parse_config_value(std::string_view t, OffPolicyCorrection& v) {
  return detail::parse_enum(t, v, detail::off_policy_correction_names);
}
inline std::string format_config_value(OffPolicyCorrection v) {
  return detail::format_enum(v, detail::off_policy_correction_names);
}
inline std::string config_value_hint(OffPolicyCorrection) {
  return "one of " + detail::enum_names(detail::off_policy_correction_names);
}
inline std::string config_value_hint(double) { return "a finite number"; }
inline std::string config_value_hint(Index) { return "an integer"; }
inline std::string config_value_hint(bool) { return "true or false"; }
inline std::string config_value_hint(const std::vector<Index>&) { return "a comma-separated list of integers, or none"; }

// ---------------------------------------------------------------- the H-term's keys
// The config keys of the H-term (HTermParameters, prefix h_) and of the segment buffer D2
// (SegmentBufferParameters, prefix segment_): one visitor shared by PpoParameters and
// DdpgParameters. `after_segments()` is called after h_segments: where a trainer adds keys of its
// own (DDPG's h_delta), so that every key keeps its place in format_config's text (what an output
// directory's config.cfg is compared with on resume).
template <class V, class After>
void visit_h_term_fields(HTermParameters& h, V&& visit, After&& after_segments) {
  SegmentBufferParameters& s = h.buffer;
  visit("use_h_term", h.enabled);
  visit("h_lambda", h.lambda);
  visit("h_segments", h.segments_per_update);
  after_segments();
  visit("h_correction", h.correction);
  visit("h_ratio_clip", h.ratio_clip);
  visit("segment_length", s.segment_length);
  visit("segment_capacity", s.capacity);
  visit("segment_stride", s.stride);
  visit("segment_selection", s.selection);
  visit("segment_cross_episode_ends", s.cross_episode_ends);
  visit("segment_reward_normalization", s.reward_normalization);
}
template <class V> void visit_h_term_fields(HTermParameters& h, V&& visit) { visit_h_term_fields(h, visit, [] {}); }

// ---------------------------------------------------------------- applying and writing
template <class P>
concept Configurable = requires(P& p) { visit_fields(p, [](const char*, auto&) {}); };

// The names visit_fields(p) declares, comma-separated.
template <Configurable P> std::string config_keys(P& parameters) {
  std::string keys;
  visit_fields(parameters, [&](const char* name, auto&) { keys += (keys.empty() ? "" : ", ") + std::string(name); });
  return keys;
}

// Sets the fields the file names, then calls validate(); on any error `target` is left as it
// was. An entry whose key `ignore(key)` accepts is skipped (a caller's own keys, e.g. the runner's).
template <Configurable P, class Ignore>
void apply_config(P& target, const ConfigFile& file, Ignore&& ignore) {
  P parameters = target;
  for (const ConfigEntry& entry : file.entries) {
    if (ignore(std::string_view(entry.key))) continue;
    const std::string where = file.source + ":" + std::to_string(entry.line);
    bool found = false;
    visit_fields(parameters, [&](const char* name, auto& field) {
      if (found || entry.key != name) return;
      found = true;
      if (!parse_config_value(std::string_view(entry.value), field))
        detail::fail(where, "bad value '", entry.value, "' for key '", entry.key, "' (expected ", config_value_hint(field),
                     ")");
    });
    if (!found && (entry.key == "h_gamma" || entry.key == "segment_gamma"))
      detail::fail(where, "key '", entry.key, "' is not a setting: the H-term and its segment buffer discount with ",
                   "the agent's `gamma` (remove the line)");
    if (!found) detail::fail(where, "unknown key '", entry.key, "' (known keys: ", config_keys(parameters), ")");
  }
  try {
    parameters.validate();
  } catch (const std::invalid_argument& error) {
    std::string_view message = error.what();
    if (message.starts_with("kspin: ")) message.remove_prefix(7);
    detail::fail(file.source, message);
  }
  target = std::move(parameters);
}
template <Configurable P> void apply_config(P& parameters, const ConfigFile& file) {
  apply_config(parameters, file, [](std::string_view) { return false; });
}

// Every field as `key = value` lines, in visit order.
template <Configurable P> std::string format_config(const P& parameters) {
  std::string text;
  visit_fields(const_cast<P&>(parameters), [&](const char* name, const auto& field) {
    text += std::string(name) + " = " + format_config_value(field) + "\n";
  });
  return text;
}

}  // namespace kspin::rl
