// kspin/rl/nn/mlp.hpp - multilayer perceptrons on Eigen with a hand-written batched backward pass.
//
// Batches are column-major: an input is features x batch, one column per sample. Layer l maps
// a_l (n_l x B) to a_{l+1} = act_l(W_l a_l + b_l 1^T). All weights and biases live in one flat
// vector `parameters` (layer by layer: W_l column-major, then b_l), so a gradient, an Adam state
// or a saved file is one vector with the same layout (parameter_count() entries).
//
// forward() and backward() use an MlpWorkspace; once it has seen the largest batch, neither
// allocates (tests/rl/test_allocations.cpp checks it). backward() ADDS into the gradient, so
// several losses can be accumulated before one optimizer step.
#pragma once

#include "kspin/rl/common.hpp"
#include "kspin/rl/random.hpp"

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace kspin::rl {

enum class Activation { identity, tanh, relu };

inline std::string_view to_string(Activation activation) {
  switch (activation) {
    case Activation::identity: return "identity";
    case Activation::tanh: return "tanh";
    case Activation::relu: return "relu";
  }
  return "unknown";
}

// "identity", "tanh" or "relu"; returns false for anything else.
inline bool parse_activation(std::string_view text, Activation& activation) {
  for (Activation candidate : {Activation::identity, Activation::tanh, Activation::relu}) {
    if (text == to_string(candidate)) {
      activation = candidate;
      return true;
    }
  }
  return false;
}

struct DenseLayer {
  Index inputs = 0;
  Index outputs = 0;
  Activation activation = Activation::identity;
  Index offset = 0;  // first entry of W (then b at offset + inputs * outputs) in the flat vector
};

// What make_mlp builds: inputs -> hidden[0] -> ... -> outputs.
namespace detail {
// The widest hidden layer a network may have: a width past it is a typo (a config's
// "hidden = 64, 214748364864"), refused here rather than failing to allocate.
constexpr Index max_layer_width = Index{1} << 16;

// Every width of `widths` (the parameter `name` of `where`) in [1, max_layer_width].
inline void require_layer_widths(const char* where, const char* name, const std::vector<Index>& widths) {
  for (std::size_t l = 0; l < widths.size(); ++l)
    require(widths[l] >= 1 && widths[l] <= max_layer_width, where, name, "[", l, "] must lie in [1, ",
            max_layer_width, "], got ", widths[l]);
}
}  // namespace detail

struct MlpArchitecture {
  Index inputs = 1;                                  // features of one sample (>= 1)
  std::vector<Index> hidden{64, 64};                 // widths of the hidden layers (each >= 1; may be empty)
  Index outputs = 1;                                 // outputs of one sample (>= 1)
  Activation hidden_activation = Activation::tanh;   // after every hidden layer
  Activation output_activation = Activation::identity;

  void validate() const {
    constexpr const char* where = "MlpArchitecture";
    detail::require(inputs >= 1, where, "inputs must be >= 1, got ", inputs);
    detail::require(outputs >= 1, where, "outputs must be >= 1, got ", outputs);
    detail::require(inputs <= detail::max_layer_width && outputs <= detail::max_layer_width, where,
                    "inputs and outputs must be <= ", detail::max_layer_width);
    detail::require_layer_widths(where, "hidden", hidden);
  }
};

template <class S = double> struct Mlp {
  static_assert(RealSpinScalar<S>, "kspin: an Mlp's Scalar must be float or double");
  using Scalar = S;
  std::vector<DenseLayer> layers;
  Vector<S> parameters;

  Index input_size() const { return layers.front().inputs; }
  Index output_size() const { return layers.back().outputs; }
  Index parameter_count() const { return parameters.size(); }
  Index max_width() const {
    Index width = input_size();
    for (const DenseLayer& layer : layers) width = std::max(width, layer.outputs);
    return width;
  }
};

// Builds the layer list of a validated layer sequence (consecutive sizes must chain).
template <class S = double> Mlp<S> make_mlp(const std::vector<DenseLayer>& layers) {
  constexpr const char* where = "make_mlp";
  detail::require(!layers.empty(), where, "an Mlp needs at least one layer");
  Mlp<S> mlp;
  Index offset = 0;
  for (std::size_t l = 0; l < layers.size(); ++l) {
    DenseLayer layer = layers[l];
    detail::require(layer.inputs >= 1 && layer.outputs >= 1, where, "layer ", l, " must have inputs and outputs >= 1");
    if (l > 0)
      detail::require(layer.inputs == layers[l - 1].outputs, where, "layer ", l, " has ", layer.inputs,
                      " inputs but layer ", l - 1, " has ", layers[l - 1].outputs, " outputs");
    layer.offset = offset;
    offset += layer.inputs * layer.outputs + layer.outputs;
    mlp.layers.push_back(layer);
  }
  mlp.parameters = Vector<S>::Zero(offset);
  return mlp;
}

template <class S = double> Mlp<S> make_mlp(const MlpArchitecture& architecture) {
  architecture.validate();
  std::vector<DenseLayer> layers;
  Index width = architecture.inputs;
  for (Index next : architecture.hidden) {
    layers.push_back({width, next, architecture.hidden_activation, 0});
    width = next;
  }
  layers.push_back({width, architecture.outputs, architecture.output_activation, 0});
  return make_mlp<S>(layers);
}

// W_l and b_l viewed inside any flat vector with the Mlp's layout (its parameters or a gradient).
template <class S, class Flat> Eigen::Map<Matrix<S>> layer_weights(const Mlp<S>& mlp, Flat& flat, Index l) {
  const DenseLayer& layer = mlp.layers[static_cast<std::size_t>(l)];
  return Eigen::Map<Matrix<S>>(flat.data() + layer.offset, layer.outputs, layer.inputs);
}
template <class S, class Flat> Eigen::Map<Vector<S>> layer_bias(const Mlp<S>& mlp, Flat& flat, Index l) {
  const DenseLayer& layer = mlp.layers[static_cast<std::size_t>(l)];
  return Eigen::Map<Vector<S>>(flat.data() + layer.offset + layer.inputs * layer.outputs, layer.outputs);
}
template <class S> Eigen::Map<const Matrix<S>> layer_weights(const Mlp<S>& mlp, Index l) {
  const DenseLayer& layer = mlp.layers[static_cast<std::size_t>(l)];
  return Eigen::Map<const Matrix<S>>(mlp.parameters.data() + layer.offset, layer.outputs, layer.inputs);
}
template <class S> Eigen::Map<const Vector<S>> layer_bias(const Mlp<S>& mlp, Index l) {
  const DenseLayer& layer = mlp.layers[static_cast<std::size_t>(l)];
  return Eigen::Map<const Vector<S>>(mlp.parameters.data() + layer.offset + layer.inputs * layer.outputs,
                                     layer.outputs);
}

// Orthogonal initialization (Saxe et al. 2014, as in PyTorch's orthogonal_): W_l = gain * Q with Q
// from the QR decomposition of a standard normal matrix, signs fixed by diag(R) so that Q is
// Haar-distributed; rows (or columns, whichever are fewer) of W_l are orthonormal times gain.
// Biases are zero. Hidden layers use hidden_gain, the last layer output_gain (PPO's reference
// implementations: sqrt(2) hidden, 0.01 for the policy mean, 1 for the value).
template <class S>
void initialize_orthogonal(Mlp<S>& mlp, std::uint64_t seed, double hidden_gain = std::sqrt(2.0), double output_gain = 1.0) {
  constexpr const char* where = "initialize_orthogonal";
  detail::require(std::isfinite(hidden_gain) && hidden_gain >= 0, where, "hidden_gain must be finite and >= 0");
  detail::require(std::isfinite(output_gain) && output_gain >= 0, where, "output_gain must be finite and >= 0");
  Rng rng(seed);
  const Index count = static_cast<Index>(mlp.layers.size());
  for (Index l = 0; l < count; ++l) {
    const DenseLayer& layer = mlp.layers[static_cast<std::size_t>(l)];
    const Index tall = std::max(layer.outputs, layer.inputs), wide = std::min(layer.outputs, layer.inputs);
    Matrix<double> gaussian(tall, wide);
    fill_standard_normal(rng, gaussian);
    const Eigen::HouseholderQR<Matrix<double>> qr(gaussian);
    Matrix<double> q = qr.householderQ() * Matrix<double>::Identity(tall, wide);
    for (Index j = 0; j < wide; ++j) {
      if (qr.matrixQR()(j, j) < 0) q.col(j) = -q.col(j);
    }
    const double gain = (l + 1 == count) ? output_gain : hidden_gain;
    Eigen::Map<Matrix<S>> weights = layer_weights(mlp, mlp.parameters, l);
    if (layer.outputs >= layer.inputs) {
      weights = (gain * q).template cast<S>();
    } else {
      weights = (gain * q.transpose()).template cast<S>();
    }
    layer_bias(mlp, mlp.parameters, l).setZero();
  }
}

// Buffers of one forward/backward pass; sized on first use for a batch and reused afterwards.
template <class S = double> struct MlpWorkspace {
  std::vector<Matrix<S>> activations;  // [0]: the input, [l + 1]: the output of layer l (capacity columns)
  Matrix<S> delta, delta_next;         // max_width x capacity, for backward
  Index capacity = 0;                  // columns available
  Index batch = 0;                     // columns used by the last forward (0 before any)
};

namespace detail {

template <class S> void reserve_workspace(const Mlp<S>& mlp, MlpWorkspace<S>& ws, Index batch) {
  const std::size_t count = mlp.layers.size() + 1;
  bool fits = ws.activations.size() == count && batch <= ws.capacity &&
              ws.activations[0].rows() == mlp.input_size() && ws.delta.rows() == mlp.max_width();
  for (std::size_t l = 1; fits && l < count; ++l) fits = ws.activations[l].rows() == mlp.layers[l - 1].outputs;
  if (fits) return;
  const Index capacity = std::max(batch, ws.capacity);
  ws.activations.resize(count);
  ws.activations[0].resize(mlp.input_size(), capacity);
  for (std::size_t l = 1; l < count; ++l) ws.activations[l].resize(mlp.layers[l - 1].outputs, capacity);
  ws.delta.resize(mlp.max_width(), capacity);
  ws.delta_next.resize(mlp.max_width(), capacity);
  ws.capacity = capacity;
}

template <class Block> void apply_activation(Activation activation, Block&& values) {
  switch (activation) {
    case Activation::identity: break;
    case Activation::tanh: values = values.array().tanh().matrix(); break;
    case Activation::relu: values = values.cwiseMax(typename std::decay_t<Block>::Scalar(0)); break;
  }
}

// delta <- delta * act'(z), with act' written in terms of the activation's output a = act(z).
template <class Delta, class Output> void multiply_activation_derivative(Activation activation, Delta&& delta, const Output& output) {
  using S = typename std::decay_t<Delta>::Scalar;
  switch (activation) {
    case Activation::identity: break;
    case Activation::tanh: delta.array() *= S(1) - output.array().square(); break;
    case Activation::relu: delta.array() *= (output.array() > S(0)).template cast<S>(); break;
  }
}

}  // namespace detail

// Evaluates the network on a batch (inputs x B) and returns the outputs (outputs x B), a view into
// the workspace valid until the next forward with it.
template <class S>
Eigen::Ref<const Matrix<S>> forward(const Mlp<S>& mlp, MlpWorkspace<S>& ws, const InMatrix<S>& input) {
  constexpr const char* where = "forward (Mlp)";
  detail::require(input.rows() == mlp.input_size(), where, "input must have ", mlp.input_size(),
                  " rows (features), got ", input.rows());
  detail::require(input.cols() >= 1, where, "input must have at least one column (sample)");
  detail::require_finite(input, where, "input");
  const Index batch = input.cols();
  detail::reserve_workspace(mlp, ws, batch);
  ws.batch = batch;
  ws.activations[0].leftCols(batch) = input;
  for (std::size_t l = 0; l < mlp.layers.size(); ++l) {
    const Index li = static_cast<Index>(l);
    Eigen::Block<Matrix<S>, Eigen::Dynamic, Eigen::Dynamic, true> out = ws.activations[l + 1].leftCols(batch);
    out.noalias() = layer_weights(mlp, li) * ws.activations[l].leftCols(batch);
    out.colwise() += layer_bias(mlp, li);
    detail::apply_activation(mlp.layers[l].activation, out);
  }
  return ws.activations.back().leftCols(batch);
}

// Backpropagates dLoss/dOutput (outputs x B, for the batch of the last forward with `ws`):
// ADDS dLoss/dParameters into `gradient` (parameter_count() entries) and, when given, WRITES
// dLoss/dInput (inputs x B) into input_gradient (the overload with that argument).
namespace detail {
template <class S>
void backward_pass(const Mlp<S>& mlp, MlpWorkspace<S>& ws, const InMatrix<S>& output_gradient,
                   OutVector<S> gradient, OutMatrix<S>* input_gradient) {
  constexpr const char* where = "backward (Mlp)";
  detail::require(ws.batch >= 1 && ws.activations.size() == mlp.layers.size() + 1, where,
                  "call forward with this workspace first");
  const Index batch = ws.batch;
  detail::require(output_gradient.rows() == mlp.output_size() && output_gradient.cols() == batch, where,
                  "output_gradient must be ", mlp.output_size(), " x ", batch, " (outputs x batch of the last forward), got ",
                  output_gradient.rows(), " x ", output_gradient.cols());
  detail::require(gradient.size() == mlp.parameter_count(), where, "gradient must have ", mlp.parameter_count(),
                  " entries (parameter_count()), got ", gradient.size());
  detail::require_finite(output_gradient, where, "output_gradient");
  if (input_gradient != nullptr) {
    detail::require(input_gradient->rows() == mlp.input_size() && input_gradient->cols() == batch, where,
                    "input_gradient must be ", mlp.input_size(), " x ", batch, ", got ", input_gradient->rows(), " x ",
                    input_gradient->cols());
  }
  const Index count = static_cast<Index>(mlp.layers.size());
  Matrix<S>* delta = &ws.delta;
  Matrix<S>* next = &ws.delta_next;
  {
    const DenseLayer& last = mlp.layers.back();
    Eigen::Block<Matrix<S>> d = delta->topLeftCorner(last.outputs, batch);
    d = output_gradient;
    detail::multiply_activation_derivative(last.activation, d, ws.activations.back().leftCols(batch));
  }
  for (Index l = count - 1; l >= 0; --l) {
    const DenseLayer& layer = mlp.layers[static_cast<std::size_t>(l)];
    const Eigen::Block<Matrix<S>> d = delta->topLeftCorner(layer.outputs, batch);
    const Eigen::Block<Matrix<S>, Eigen::Dynamic, Eigen::Dynamic, true> a_in =
        ws.activations[static_cast<std::size_t>(l)].leftCols(batch);
    layer_weights(mlp, gradient, l).noalias() += d * a_in.transpose();
    layer_bias(mlp, gradient, l).noalias() += d.rowwise().sum();
    if (l == 0 && input_gradient == nullptr) break;
    Eigen::Block<Matrix<S>> d_in = next->topLeftCorner(layer.inputs, batch);
    d_in.noalias() = layer_weights(mlp, l).transpose() * d;
    if (l == 0) {
      *input_gradient = d_in;
      break;
    }
    detail::multiply_activation_derivative(mlp.layers[static_cast<std::size_t>(l - 1)].activation, d_in, a_in);
    std::swap(delta, next);
  }
}
}  // namespace detail

template <class S>
void backward(const Mlp<S>& mlp, MlpWorkspace<S>& ws, const InMatrix<S>& output_gradient,
              OutVector<S> gradient) {
  detail::backward_pass(mlp, ws, output_gradient, gradient, nullptr);
}

template <class S>
void backward(const Mlp<S>& mlp, MlpWorkspace<S>& ws, const InMatrix<S>& output_gradient,
              OutVector<S> gradient, OutMatrix<S> input_gradient) {
  detail::backward_pass(mlp, ws, output_gradient, gradient, &input_gradient);
}

}  // namespace kspin::rl
