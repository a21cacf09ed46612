// Saving and loading an Mlp (kspin/rl/nn/serialize.hpp): exact round trip and checked errors.
#include "support/helpers.hpp"

#include <kspin/rl/rl.hpp>

#include <catch2/catch.hpp>

#include <filesystem>

#include <unistd.h>
#include <fstream>
#include <sstream>

using namespace kspin;
using namespace kspin::rl;
using kspin::testing::TemporaryFile;

namespace {

Mlp<double> small_network() {
  Mlp<double> mlp = make_mlp(MlpArchitecture{2, {3}, 1, Activation::relu, Activation::tanh});
  initialize_orthogonal(mlp, 5);
  mlp.parameters[3] = 1.0 / 3.0;  // needs all 17 digits
  return mlp;
}

std::string saved_text() {
  std::ostringstream out;
  write_mlp(out, small_network());
  return out.str();
}

// The saved text with line `line` (1-based) replaced.
std::string with_line(int line, const std::string& replacement) {
  std::istringstream in(saved_text());
  std::string result, text;
  for (int number = 1; std::getline(in, text); ++number) result += (number == line ? replacement : text) + "\n";
  return result;
}

Mlp<double> read_text(const std::string& text) {
  std::istringstream in(text);
  return read_mlp(in, "net.txt");
}

}  // namespace

TEST_CASE("save then load gives the same network bit for bit", "[rl][serialize]") {
  const Mlp<double> mlp = small_network();
  TemporaryFile file("roundtrip.txt");
  save_mlp(mlp, file.path);
  const Mlp<double> loaded = load_mlp(file.path);
  REQUIRE(loaded.layers.size() == 2);
  CHECK(loaded.layers[0].activation == Activation::relu);
  CHECK(loaded.layers[1].activation == Activation::tanh);
  CHECK(loaded.parameters == mlp.parameters);
  Mlp<double> target = make_mlp(MlpArchitecture{2, {3}, 1, Activation::relu, Activation::tanh});
  load_mlp_parameters(target, file.path);
  CHECK(target.parameters == mlp.parameters);
  // float networks round-trip too
  Mlp<float> single = make_mlp<float>(MlpArchitecture{2, {3}, 1});
  initialize_orthogonal(single, 3);
  save_mlp(single, file.path);
  CHECK(load_mlp<float>(file.path).parameters == single.parameters);
}

TEST_CASE("the saved text starts with the format version and the layers", "[rl][serialize]") {
  const std::string text = saved_text();
  CHECK(text.rfind("kspin-mlp 1\nlayers 2\ndense 2 3 relu\ndense 3 1 tanh\nparameters 13\n", 0) == 0);
  CHECK(text.size() >= 4);
  CHECK(text.substr(text.size() - 4) == "end\n");
}

TEST_CASE("malformed files are rejected with the file and line", "[rl][serialize]") {
  REQUIRE_INVALID(read_text(with_line(1, "kspin-mlp 2")), "load_mlp: net.txt:1:", "unsupported kspin-mlp version '2'");
  REQUIRE_INVALID(read_text(with_line(1, "hello")), "net.txt:1:", "not a kspin-mlp file");
  REQUIRE_INVALID(read_text(with_line(2, "layers zero")), "net.txt:2:", "layer count must be an integer >= 1");
  REQUIRE_INVALID(read_text(with_line(3, "dense 2 3 sigmoid")), "net.txt:3:", "unknown activation 'sigmoid'");
  REQUIRE_INVALID(read_text(with_line(4, "dense 4 1 tanh")), "net.txt:4:", "layer 1 has 4 inputs");
  REQUIRE_INVALID(read_text(with_line(4, "dense 3 1")), "net.txt:4:", "expected 'dense");
  REQUIRE_INVALID(read_text(with_line(5, "parameters 12")), "net.txt:5:", "need 13 parameters but the file says 12");
  REQUIRE_INVALID(read_text(with_line(8, "0.5x")), "net.txt:8:", "expected a number, got '0.5x'");
  REQUIRE_INVALID(read_text(with_line(9, "nan")), "net.txt:9:", "is not finite");
  REQUIRE_INVALID(read_text(with_line(10, "1 2")), "net.txt:10:", "one parameter value per line");
  REQUIRE_INVALID(read_text(with_line(19, "stop")), "net.txt:19:", "expected 'end'");
  const std::string text = saved_text();
  REQUIRE_INVALID(read_text(text.substr(0, text.find("parameters"))), "net.txt:4:", "unexpected end of file");
  REQUIRE_INVALID(read_text(""), "net.txt:1:", "unexpected end of file");
  REQUIRE_RUNTIME_ERROR(load_mlp("/nonexistent/kspin.txt"), "load_mlp", "cannot open '/nonexistent/kspin.txt'");
  TemporaryFile file("other.txt");
  save_mlp(small_network(), file.path);
  Mlp<double> other = make_mlp(MlpArchitecture{2, {4}, 1});
  REQUIRE_INVALID(load_mlp_parameters(other, file.path), "load_mlp_parameters", "different architecture");
  REQUIRE_RUNTIME_ERROR(save_mlp(other, "/nonexistent/dir/x.txt"), "save_mlp", "cannot open");
}
