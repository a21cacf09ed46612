// kspin/rl/nn/serialize.hpp - an Mlp's architecture and parameters as a versioned text file.
//
//     kspin-mlp 1                      <- format name and version
//     layers 2
//     dense 3 64 tanh                  <- inputs outputs activation, one line per layer
//     dense 64 1 identity
//     parameters 321                   <- parameter_count(), then one value per line
//     0.123...                            (shortest round-trip decimal: exact on reload)
//     end
//
// Loading checks every line; a wrong version, a shape that does not chain, a count that does not
// match, a malformed or non-finite number or a missing line raises std::invalid_argument with
// "kspin: load_mlp: <file>:<line>: ...". load_mlp_parameters() also requires the file's
// architecture to equal the given network's.
#pragma once

#include "kspin/core/text_io.hpp"
#include "kspin/rl/common.hpp"
#include "kspin/rl/nn/mlp.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <istream>
#include <ostream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

namespace kspin::rl {

inline constexpr int mlp_file_version = 1;

template <class S> void write_mlp(std::ostream& out, const Mlp<S>& mlp) {
  out << "kspin-mlp " << mlp_file_version << '\n' << "layers " << mlp.layers.size() << '\n';
  for (const DenseLayer& layer : mlp.layers)
    out << "dense " << layer.inputs << ' ' << layer.outputs << ' ' << to_string(layer.activation) << '\n';
  out << "parameters " << mlp.parameter_count() << '\n';
  char buffer[64];
  for (Index i = 0; i < mlp.parameter_count(); ++i) {
    const std::to_chars_result result = std::to_chars(buffer, buffer + sizeof(buffer), mlp.parameters[i]);
    out.write(buffer, result.ptr - buffer);
    out.put('\n');
  }
  out << "end\n";
}

// Replaces the file atomically (write_text_file).
template <class S> void save_mlp(const Mlp<S>& mlp, const std::string& path) {
  std::ostringstream text;
  write_mlp(text, mlp);
  detail::write_text_file(path, text.str(), "save_mlp: cannot open the file for writing");
}

namespace detail {

// Reads a text file line by line and reports errors as "<source>:<line>: ...". Holds a reference
// to the caller's stream (a stream cannot be copied): a local of one read_mlp call, not to be kept.
class LineReader {
 public:
  LineReader(std::istream& in, std::string source) : in_(in), source_(std::move(source)) {}

  // The next line split into words; fails with `expected` at end of input.
  std::vector<std::string> words(const char* expected) {
    std::string line;
    if (!std::getline(in_, line)) fail_here("unexpected end of file, expected ", expected);
    ++line_;
    std::istringstream split(line);
    std::vector<std::string> result;
    for (std::string word; split >> word;) result.push_back(word);
    return result;
  }

  template <class... Parts> [[noreturn]] void fail_here(const Parts&... parts) const {
    fail("load_mlp", source_, ":", line_ + (line_ == 0 ? 1 : 0), ": ", parts...);
  }

  Index parse_count(const std::string& word, const char* name) const {
    Index value = 0;
    const std::from_chars_result result = std::from_chars(word.data(), word.data() + word.size(), value);
    if (result.ec != std::errc() || result.ptr != word.data() + word.size() || value < 1)
      fail_here(name, " must be an integer >= 1, got '", word, "'");
    return value;
  }

  template <class S> S parse_value(const std::string& word) const {
    double value = 0;
    const std::from_chars_result result = std::from_chars(word.data(), word.data() + word.size(), value);
    if (result.ec != std::errc() || result.ptr != word.data() + word.size())
      fail_here("expected a number, got '", word, "'");
    if (!std::isfinite(value)) fail_here("parameter value '", word, "' is not finite");
    return static_cast<S>(value);
  }

 private:
  std::istream& in_;
  std::string source_;
  Index line_ = 0;
};

}  // namespace detail

// Reads a network written by write_mlp; `source` names the input in error messages.
template <class S = double> Mlp<S> read_mlp(std::istream& in, const std::string& source) {
  detail::LineReader reader(in, source);
  std::vector<std::string> words = reader.words("'kspin-mlp <version>'");
  if (words.size() != 2 || words[0] != "kspin-mlp") reader.fail_here("not a kspin-mlp file (expected 'kspin-mlp <version>')");
  if (words[1] != std::to_string(mlp_file_version))
    reader.fail_here("unsupported kspin-mlp version '", words[1], "' (this build reads version ", mlp_file_version, ")");
  words = reader.words("'layers <count>'");
  if (words.size() != 2 || words[0] != "layers") reader.fail_here("expected 'layers <count>'");
  const Index count = reader.parse_count(words[1], "the layer count");
  std::vector<DenseLayer> layers;
  for (Index l = 0; l < count; ++l) {
    words = reader.words("'dense <inputs> <outputs> <activation>'");
    if (words.size() != 4 || words[0] != "dense") reader.fail_here("expected 'dense <inputs> <outputs> <activation>'");
    DenseLayer layer;
    layer.inputs = reader.parse_count(words[1], "inputs");
    layer.outputs = reader.parse_count(words[2], "outputs");
    if (!parse_activation(words[3], layer.activation))
      reader.fail_here("unknown activation '", words[3], "' (expected identity, tanh or relu)");
    if (!layers.empty() && layers.back().outputs != layer.inputs)
      reader.fail_here("layer ", l, " has ", layer.inputs, " inputs but the previous layer has ", layers.back().outputs,
                       " outputs");
    layers.push_back(layer);
  }
  Mlp<S> mlp = make_mlp<S>(layers);
  words = reader.words("'parameters <count>'");
  if (words.size() != 2 || words[0] != "parameters") reader.fail_here("expected 'parameters <count>'");
  const Index stored = reader.parse_count(words[1], "the parameter count");
  if (stored != mlp.parameter_count())
    reader.fail_here("the layers need ", mlp.parameter_count(), " parameters but the file says ", stored);
  for (Index i = 0; i < stored; ++i) {
    words = reader.words("a parameter value");
    if (words.size() != 1) reader.fail_here("expected one parameter value per line");
    mlp.parameters[i] = reader.parse_value<S>(words[0]);
  }
  words = reader.words("'end'");
  if (words.size() != 1 || words[0] != "end") reader.fail_here("expected 'end' after the parameters");
  return mlp;
}

template <class S = double> Mlp<S> load_mlp(const std::string& path) {
  std::ifstream file(path);
  if (!file) detail::fail_io("load_mlp", "cannot open '", path, "'");
  return read_mlp<S>(file, path);
}

// Loads a file's parameters into `mlp`, whose architecture must equal the file's.
template <class S> void load_mlp_parameters(Mlp<S>& mlp, const std::string& path) {
  Mlp<S> loaded = load_mlp<S>(path);
  bool same = loaded.layers.size() == mlp.layers.size();
  for (std::size_t l = 0; same && l < mlp.layers.size(); ++l) {
    same = loaded.layers[l].inputs == mlp.layers[l].inputs && loaded.layers[l].outputs == mlp.layers[l].outputs &&
           loaded.layers[l].activation == mlp.layers[l].activation;
  }
  detail::require(same, "load_mlp_parameters", "'", path, "' holds a different architecture than the network");
  mlp.parameters = loaded.parameters;
}

}  // namespace kspin::rl
