// Multilayer perceptrons (kspin/rl/nn/mlp.hpp): forward against a per-sample loop, backward
// against central finite differences, orthogonal initialization, bad input.
#include "support/helpers.hpp"

#include <kspin/rl/rl.hpp>

#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::rl;
using namespace kspin::testing;

namespace {

Mlp<double> random_mlp(const MlpArchitecture& architecture, std::uint64_t seed) {
  Mlp<double> mlp = make_mlp(architecture);
  kspin::Rng rng(seed);
  mlp.parameters = random_vector<double>(mlp.parameter_count(), rng, -0.8, 0.8);
  return mlp;
}

double activate(Activation activation, double z) {
  switch (activation) {
    case Activation::tanh: return std::tanh(z);
    case Activation::relu: return z > 0 ? z : 0.0;
    case Activation::identity: return z;
  }
  return z;
}

// The network evaluated one sample and one neuron at a time.
Vector<double> reference_forward(const Mlp<double>& mlp, const Vector<double>& input) {
  Vector<double> a = input;
  for (std::size_t l = 0; l < mlp.layers.size(); ++l) {
    const Matrix<double> w = layer_weights(mlp, static_cast<Index>(l));
    const Vector<double> b = layer_bias(mlp, static_cast<Index>(l));
    Vector<double> next(w.rows());
    for (Index i = 0; i < w.rows(); ++i) {
      double z = b[i];
      for (Index j = 0; j < w.cols(); ++j) z += w(i, j) * a[j];
      next[i] = activate(mlp.layers[l].activation, z);
    }
    a = next;
  }
  return a;
}

}  // namespace

TEST_CASE("make_mlp lays out weights and biases layer by layer", "[rl][mlp]") {
  MlpArchitecture architecture;
  architecture.inputs = 3;
  architecture.hidden = {5, 4};
  architecture.outputs = 2;
  const Mlp<double> mlp = make_mlp(architecture);
  REQUIRE(mlp.layers.size() == 3);
  CHECK(mlp.parameter_count() == 3 * 5 + 5 + 5 * 4 + 4 + 4 * 2 + 2);
  CHECK(mlp.layers[1].offset == 20);
  CHECK(mlp.layers[2].offset == 44);
  CHECK(mlp.layers[0].activation == Activation::tanh);
  CHECK(mlp.layers[2].activation == Activation::identity);
  CHECK(mlp.input_size() == 3);
  CHECK(mlp.output_size() == 2);
  CHECK(mlp.max_width() == 5);
  architecture.hidden = {};
  CHECK(make_mlp(architecture).layers.size() == 1);
}

TEST_CASE("forward equals the per-sample loop for every activation", "[rl][mlp]") {
  for (Activation hidden : {Activation::tanh, Activation::relu, Activation::identity}) {
    for (Activation output : {Activation::identity, Activation::tanh}) {
      MlpArchitecture architecture{4, {6, 3}, 2, hidden, output};
      const Mlp<double> mlp = random_mlp(architecture, 1);
      kspin::Rng rng(2);
      const Matrix<double> input = random_matrix<double>(4, 9, rng, -2.0, 2.0);
      MlpWorkspace<double> ws;
      const Matrix<double> output_batch = forward(mlp, ws, input);
      for (Index b = 0; b < input.cols(); ++b) {
        const Vector<double> expected = reference_forward(mlp, input.col(b));
        CHECK((output_batch.col(b) - expected).norm() <= 1e-12);
      }
    }
  }
}

TEST_CASE("backward equals central differences for parameters and inputs", "[rl][mlp]") {
  for (Activation hidden : {Activation::tanh, Activation::relu, Activation::identity}) {
    for (Activation output : {Activation::identity, Activation::tanh, Activation::relu}) {
      for (Index batch : {1, 5}) {
        MlpArchitecture architecture{3, {4, 5}, 2, hidden, output};
        Mlp<double> mlp = random_mlp(architecture, 3);
        kspin::Rng rng(4);
        const Matrix<double> input = random_matrix<double>(3, batch, rng, -1.5, 1.5);
        const Matrix<double> upstream = random_matrix<double>(2, batch, rng);  // loss = sum(upstream .* output)
        MlpWorkspace<double> ws;
        auto loss_of_parameters = [&](const Vector<double>& p) {
          Mlp<double> copy = mlp;
          copy.parameters = p;
          MlpWorkspace<double> local;
          return forward(copy, local, input).cwiseProduct(upstream).sum();
        };
        auto loss_of_input = [&](const Matrix<double>& x) {
          MlpWorkspace<double> local;
          return forward(mlp, local, x).cwiseProduct(upstream).sum();
        };
        forward(mlp, ws, input);
        Vector<double> gradient = Vector<double>::Zero(mlp.parameter_count());
        Matrix<double> input_gradient(3, batch);
        backward(mlp, ws, upstream, gradient, input_gradient);
        const Vector<double> numeric = central_difference_gradient(loss_of_parameters, mlp.parameters, 1e-6);
        const Matrix<double> numeric_input = central_difference_gradient(loss_of_input, input, 1e-6);
        INFO("hidden " << to_string(hidden) << ", output " << to_string(output) << ", batch " << batch);
        CHECK((gradient - numeric).norm() <= 1e-7 * std::max(1.0, numeric.norm()));
        CHECK((input_gradient - numeric_input).norm() <= 1e-7 * std::max(1.0, numeric_input.norm()));
      }
    }
  }
}

TEST_CASE("backward adds into the gradient and a workspace serves several batch sizes", "[rl][mlp]") {
  const Mlp<double> mlp = random_mlp(MlpArchitecture{2, {3}, 1, Activation::tanh, Activation::identity}, 5);
  kspin::Rng rng(6);
  const Matrix<double> large = random_matrix<double>(2, 8, rng);
  const Matrix<double> small = large.leftCols(3);
  MlpWorkspace<double> ws, fresh;
  forward(mlp, ws, large);
  const Matrix<double> reused = forward(mlp, ws, small);
  CHECK(ws.capacity == 8);
  CHECK((reused - forward(mlp, fresh, small)).norm() == 0.0);
  Vector<double> once = Vector<double>::Zero(mlp.parameter_count());
  const Matrix<double> ones = Matrix<double>::Ones(1, 3);
  backward(mlp, fresh, ones, once);
  Vector<double> twice = Vector<double>::Zero(mlp.parameter_count());
  backward(mlp, ws, ones, twice);
  backward(mlp, ws, ones, twice);
  CHECK((twice - 2.0 * once).norm() <= 1e-14);
}

TEST_CASE("float networks agree with double ones", "[rl][mlp]") {
  const Mlp<double> mlp = random_mlp(MlpArchitecture{3, {8}, 2, Activation::tanh, Activation::identity}, 7);
  Mlp<float> single = make_mlp<float>(MlpArchitecture{3, {8}, 2, Activation::tanh, Activation::identity});
  single.parameters = mlp.parameters.cast<float>();
  kspin::Rng rng(8);
  const Matrix<double> input = random_matrix<double>(3, 4, rng);
  MlpWorkspace<double> ws;
  MlpWorkspace<float> ws_single;
  const Matrix<double> out = forward(mlp, ws, input);
  const Matrix<float> input_single = input.cast<float>();
  const Matrix<float> out_single = forward(single, ws_single, input_single);
  CHECK((out_single.cast<double>() - out).norm() <= 1e-5);
}

TEST_CASE("orthogonal initialization is seeded and has orthonormal rows or columns", "[rl][mlp]") {
  Mlp<double> mlp = make_mlp(MlpArchitecture{3, {16, 16}, 2, Activation::tanh, Activation::identity});
  initialize_orthogonal(mlp, 11, std::sqrt(2.0), 0.01);
  const Matrix<double> w0 = layer_weights(mlp, 0);  // 16 x 3: orthogonal columns
  const Matrix<double> w1 = layer_weights(mlp, 1);  // 16 x 16
  const Matrix<double> w2 = layer_weights(mlp, 2);  // 2 x 16: orthogonal rows
  CHECK((w0.transpose() * w0 - 2.0 * Matrix<double>::Identity(3, 3)).norm() <= 1e-12);
  CHECK((w1 * w1.transpose() - 2.0 * Matrix<double>::Identity(16, 16)).norm() <= 1e-12);
  CHECK((w2 * w2.transpose() - 1e-4 * Matrix<double>::Identity(2, 2)).norm() <= 1e-15);
  for (Index l = 0; l < 3; ++l) CHECK(layer_bias(mlp, l).norm() == 0.0);
  Mlp<double> same = make_mlp(MlpArchitecture{3, {16, 16}, 2, Activation::tanh, Activation::identity});
  initialize_orthogonal(same, 11, std::sqrt(2.0), 0.01);
  CHECK(same.parameters == mlp.parameters);
  initialize_orthogonal(same, 12, std::sqrt(2.0), 0.01);
  CHECK(same.parameters != mlp.parameters);
  REQUIRE_INVALID(initialize_orthogonal(same, 1, -1.0), "initialize_orthogonal", "hidden_gain");
}

TEST_CASE("bad architectures and bad input are rejected", "[rl][mlp]") {
  REQUIRE_INVALID(make_mlp(MlpArchitecture{0, {4}, 1}), "MlpArchitecture", "inputs must be >= 1");
  REQUIRE_INVALID(make_mlp(MlpArchitecture{2, {4, 0}, 1}), "MlpArchitecture", "hidden[1] must lie in [1, 65536], got 0");
  REQUIRE_INVALID(make_mlp(MlpArchitecture{2, {4}, 0}), "MlpArchitecture", "outputs must be >= 1");
  REQUIRE_INVALID(make_mlp<double>(std::vector<DenseLayer>{}), "make_mlp", "at least one layer");
  REQUIRE_INVALID(make_mlp<double>(std::vector<DenseLayer>{{2, 3, Activation::tanh, 0}, {4, 1, Activation::identity, 0}}),
                  "make_mlp", "layer 1 has 4 inputs but layer 0 has 3 outputs");
  const Mlp<double> mlp = random_mlp(MlpArchitecture{2, {3}, 1}, 9);
  MlpWorkspace<double> ws;
  Vector<double> gradient = Vector<double>::Zero(mlp.parameter_count());
  REQUIRE_INVALID(backward(mlp, ws, Matrix<double>::Ones(1, 1), gradient), "backward (Mlp)", "call forward");
  REQUIRE_INVALID(forward(mlp, ws, Matrix<double>::Ones(3, 2)), "forward (Mlp)", "input must have 2 rows");
  REQUIRE_INVALID(forward(mlp, ws, Matrix<double>::Ones(2, 0)), "forward (Mlp)", "at least one column");
  Matrix<double> bad = Matrix<double>::Ones(2, 2);
  bad(1, 1) = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_INVALID(forward(mlp, ws, bad), "forward (Mlp)", "input contains NaN or Inf");
  forward(mlp, ws, Matrix<double>::Ones(2, 2));
  REQUIRE_INVALID(backward(mlp, ws, Matrix<double>::Ones(1, 3), gradient), "backward (Mlp)", "output_gradient must be 1 x 2");
  Vector<double> short_gradient(3);
  REQUIRE_INVALID(backward(mlp, ws, Matrix<double>::Ones(1, 2), short_gradient), "backward (Mlp)", "gradient must have 13");
  Matrix<double> wrong_input_gradient(1, 2);
  REQUIRE_INVALID(backward(mlp, ws, Matrix<double>::Ones(1, 2), gradient, wrong_input_gradient), "backward (Mlp)",
                  "input_gradient must be 2 x 2");
  Matrix<double> nan_upstream = Matrix<double>::Ones(1, 2);
  nan_upstream(0, 0) = std::numeric_limits<double>::infinity();
  REQUIRE_INVALID(backward(mlp, ws, nan_upstream, gradient), "backward (Mlp)", "output_gradient contains NaN or Inf");
}
