// kspin/core/tensor.hpp - path-reward tensors: the L of Eq. 2-3 and the J of Eq. 15, 22,
// always in factored form and never materialized.
//
// A path-reward tensor describes, for a chain of K replicas, the coefficient of every path
// (j0, ..., jk), k = 0..K-1, of the K-spin Hamiltonian
//     H_chain(s^0..s^{K-1}) = sum_k sum_{j0..jk} L^{(k)}_{j0..jk} s^0_{j0} s^1_{j1} ... s^k_{jk}
// through the factorization
//     L^{(k)}_{j0..jk} = c_k * a_{j0} * T(j0,j1) * ... * T(j_{k-1},j_k) * b_k(j_k).
// A user type is a path-reward tensor when it has (see PathRewardTensor below)
//     using Scalar = ...;  using Transfer = ...;                 // Transfer: a TransferOperator
//     Index size() const;                                        // N
//     const Transfer& transfer() const;                          // T
//     Scalar coefficient(Index k, Index K) const;                // c_k of a K-replica chain
//     const Vector<Scalar>& initial_weights() const;             // a
//     const Vector<Scalar>& final_weights(Index k) const;        // b_k
#pragma once

#include "kspin/core/error.hpp"
#include "kspin/core/graph.hpp"
#include "kspin/core/transfer.hpp"
#include "kspin/core/types.hpp"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace kspin {

// ---------------------------------------------------------------- the concept, one need each
template <class T>
concept HasTransferType = requires { typename T::Transfer; } && TransferOperator<typename T::Transfer>;

template <class T>
concept HasTensorSize = requires(const T& t) {
  { t.size() } -> std::convertible_to<Index>;
};

template <class T>
concept HasTransferAccess = HasTransferType<T> && requires(const T& t) {
  { t.transfer() } -> std::convertible_to<const typename T::Transfer&>;
};

template <class T>
concept HasPathCoefficient = HasScalarType<T> && requires(const T& t, Index k) {
  { t.coefficient(k, k) } -> std::convertible_to<typename T::Scalar>;
};

template <class T>
concept HasInitialWeights = HasScalarType<T> && requires(const T& t) {
  { t.initial_weights() } -> std::convertible_to<const Vector<typename T::Scalar>&>;
};

template <class T>
concept HasFinalWeights = HasScalarType<T> && requires(const T& t, Index k) {
  { t.final_weights(k) } -> std::convertible_to<const Vector<typename T::Scalar>&>;
};

template <class T>
concept PathRewardTensor = HasScalarType<T> && HasTransferType<T> && HasTensorSize<T> &&
                           HasTransferAccess<T> && HasPathCoefficient<T> && HasInitialWeights<T> &&
                           HasFinalWeights<T>;

template <class T> constexpr bool check_path_reward_tensor() {
  static_assert(HasScalarType<T>,
                "kspin: a path-reward tensor needs `using Scalar = float|double|std::complex<...>;`");
  static_assert(HasTransferType<T>,
                "kspin: a path-reward tensor needs `using Transfer = ...;` naming a TransferOperator "
                "(see kspin/core/transfer.hpp)");
  static_assert(HasTensorSize<T>, "kspin: a path-reward tensor needs `Index size() const` (N)");
  static_assert(HasTransferAccess<T>,
                "kspin: a path-reward tensor needs `const Transfer& transfer() const` (the T of "
                "L = c_k a T...T b_k)");
  static_assert(HasPathCoefficient<T>,
                "kspin: a path-reward tensor needs `Scalar coefficient(Index k, Index K) const` (c_k)");
  static_assert(HasInitialWeights<T>,
                "kspin: a path-reward tensor needs `const Vector<Scalar>& initial_weights() const` (a)");
  static_assert(HasFinalWeights<T>,
                "kspin: a path-reward tensor needs `const Vector<Scalar>& final_weights(Index k) const` "
                "(b_k)");
  return true;
}

namespace detail {
inline void require_gamma(double gamma, const char* where) {
  require(std::isfinite(gamma) && gamma > 0.0 && gamma <= 1.0, where,
          "gamma must lie in (0, 1], got ", gamma);
}
}  // namespace detail

// ---------------------------------------------------------------- general factored tensor
// Every factor given explicitly: c_k for k < coefficients.size() (so K <= coefficients.size()),
// a, and either one b for every k or one column b_k per k.
template <class Op> class FactoredPathTensor {
  static_assert(check_transfer_operator<Op>());

 public:
  using Scalar = typename Op::Scalar;
  using Transfer = Op;

  // coefficients: c_0..c_{Kmax-1}; initial: a (size N); finals: N x 1 (the same b for every k)
  // or N x Kmax (column k = b_k).
  FactoredPathTensor(Op op, Vector<Scalar> coefficients, Vector<Scalar> initial, const Matrix<Scalar>& finals)
      : transfer_(std::move(op)), coefficients_(std::move(coefficients)), initial_(std::move(initial)) {
    constexpr const char* where = "FactoredPathTensor";
    const Index n = transfer_.size();
    detail::require(coefficients_.size() >= 1, where,
                    "coefficients must hold c_k for k = 0..Kmax-1 (Kmax >= 1)");
    detail::require(initial_.size() == n, where, "initial (a) must have size N = transfer.size()");
    detail::require(finals.rows() == n, where, "finals (b) must have N = transfer.size() rows");
    detail::require(finals.cols() == 1 || finals.cols() == coefficients_.size(), where,
                    "finals (b) must have 1 column or one column per coefficient");
    detail::require_finite(coefficients_, where, "coefficients");
    detail::require_finite(initial_, where, "initial");
    detail::require_finite(finals, where, "finals");
    finals_.reserve(static_cast<std::size_t>(finals.cols()));
    for (Index k = 0; k < finals.cols(); ++k) finals_.emplace_back(finals.col(k));
  }

  Index size() const { return transfer_.size(); }
  const Op& transfer() const { return transfer_; }
  Scalar coefficient(Index k, Index replicas) const {
    detail::require(replicas <= coefficients_.size(), "FactoredPathTensor",
                    "K = ", replicas, " replicas exceeds the ", coefficients_.size(), " coefficients given");
    return coefficients_[k];
  }
  const Vector<Scalar>& initial_weights() const { return initial_; }
  const Vector<Scalar>& final_weights(Index k) const {
    return finals_[finals_.size() == 1 ? 0 : static_cast<std::size_t>(k)];
  }

 private:
  Op transfer_;
  Vector<Scalar> coefficients_;
  Vector<Scalar> initial_;
  std::vector<Vector<Scalar>> finals_;
};

// ---------------------------------------------------------------- RL segment reward (Eq. 2)
// L_{mu_0..mu_k} = sign * gamma^k * a(mu_0) * T(mu_0,mu_1) ... T(mu_{k-1},mu_k) * R(mu_k), b_k = R,
// c_k = sign * gamma^k. sign = +1 is Eq. 2 as written; sign = -1 is the Ising convention of
// Eq. 3 (H = -sum L s...s), the sign of Theorem 1 / Eq. 5.
//
// Two transfers:
//  * all-ones (the constructor without a transfer): Eq. 2 literally, a = 1 and every transition
//    may follow every other. It is the expected segment return only when the spins are the
//    probabilities of independently drawn transitions; nothing ties mu_k's end to mu_{k+1}'s start.
//  * connected (connected_segment_tensor below): T(mu, mu') = [to(mu) = from(mu')] and
//    a(mu) = d_0(from(mu)). With spins s^k_mu = pi(a|s) P(s'|s,a), the probability of taking
//    transition mu = (s, a, s') from s, the chain energy is exactly sign * E[sum_k gamma^k R(mu_k)]
//    over K-step trajectories from d_0: the objective whose gradient Eq. 5 estimates (with sign -1).
template <SpinScalar S = double, class Op = AllOnesTransfer<S>> class SegmentRewardTensor {
  static_assert(check_transfer_operator<Op>());

 public:
  using Scalar = S;
  using Transfer = Op;

  // Eq. 2 literally: all-ones T, a = 1.
  SegmentRewardTensor(const Vector<S>& rewards, double gamma, double sign = +1.0)
    requires std::same_as<Op, AllOnesTransfer<S>>
      : SegmentRewardTensor(AllOnesTransfer<S>(rewards.size() > 0 ? rewards.size() : 1),
                            Vector<S>::Ones(rewards.size()), rewards, gamma, sign) {}

  // Any transfer T and initial weights a (both of size N = rewards.size()).
  SegmentRewardTensor(Op transfer, Vector<S> initial, Vector<S> rewards, double gamma, double sign = +1.0)
      : rewards_(std::move(rewards)), initial_(std::move(initial)), transfer_(std::move(transfer)), gamma_(gamma),
        sign_(sign) {
    constexpr const char* where = "SegmentRewardTensor";
    detail::require(rewards_.size() >= 1, where, "rewards must hold one R(mu) per transition (N >= 1)");
    detail::require_finite(rewards_, where, "rewards");
    detail::require(initial_.size() == rewards_.size(), where, "initial weights must have N = rewards.size() entries");
    detail::require_finite(initial_, where, "initial weights");
    detail::require(transfer_.size() == rewards_.size(), where, "the transfer must have size N = rewards.size()");
    detail::require_gamma(gamma, where);
    detail::require(sign == 1.0 || sign == -1.0, where, "sign must be +1 (Eq. 2) or -1 (Eq. 3)");
  }

  Index size() const { return rewards_.size(); }
  const Transfer& transfer() const { return transfer_; }
  Scalar coefficient(Index k, Index /*replicas*/) const {
    return static_cast<Scalar>(sign_ * std::pow(gamma_, static_cast<double>(k)));
  }
  const Vector<S>& initial_weights() const { return initial_; }
  const Vector<S>& final_weights(Index /*k*/) const { return rewards_; }
  double gamma() const { return gamma_; }

 private:
  Vector<S> rewards_;
  Vector<S> initial_;
  Transfer transfer_;
  double gamma_;
  double sign_;
};

// One transition mu of an MDP, from state `from` to state `to` (several may share the pair, one
// per action).
struct Transition {
  Index from = 0;
  Index to = 0;
};

// The connected segment reward: T(mu, mu') = [to(mu) = from(mu')], a(mu) = start(from(mu)).
// `start` is the initial state distribution d_0 (non-negative; usually summing to 1), rewards
// holds R(mu) per transition.
template <RealSpinScalar S = double>
SegmentRewardTensor<S, SparseTransfer<S>> connected_segment_tensor(const std::vector<Transition>& transitions,
                                                                  const std::type_identity_t<Vector<S>>& start,
                                                                  std::type_identity_t<Vector<S>> rewards,
                                                                  double gamma, double sign = +1.0) {
  constexpr const char* where = "connected_segment_tensor";
  const Index states = start.size();
  const Index n = static_cast<Index>(transitions.size());
  detail::require(n >= 1, where, "transitions must not be empty");
  detail::require(states >= 1, where, "start must hold the initial probability of every state (>= 1 state)");
  detail::require_finite(start, where, "start");
  detail::require(start.minCoeff() >= S(0), where, "start must be non-negative");
  detail::require(rewards.size() == n, where, "rewards must have one entry per transition (", n, "), got ",
                  rewards.size());
  std::vector<std::vector<Index>> leaving(static_cast<std::size_t>(states));
  for (Index m = 0; m < n; ++m) {
    const Transition& t = transitions[static_cast<std::size_t>(m)];
    detail::require(t.from >= 0 && t.from < states && t.to >= 0 && t.to < states, where, "transitions[", m,
                    "] has a state outside [0, start.size())");
    leaving[static_cast<std::size_t>(t.from)].push_back(m);
  }
  std::vector<Eigen::Triplet<S>> triplets;
  Vector<S> initial(n);
  for (Index m = 0; m < n; ++m) {
    const Transition& t = transitions[static_cast<std::size_t>(m)];
    initial[m] = start[t.from];
    for (Index next : leaving[static_cast<std::size_t>(t.to)]) {
      triplets.emplace_back(static_cast<int>(m), static_cast<int>(next), S(1));
    }
  }
  Eigen::SparseMatrix<S> connectivity(n, n);
  connectivity.setFromTriplets(triplets.begin(), triplets.end());
  return SegmentRewardTensor<S, SparseTransfer<S>>(SparseTransfer<S>(connectivity), std::move(initial),
                                                   std::move(rewards), gamma, sign);
}

// ---------------------------------------------------------------- graph replica coupling (Eq. 15)
// How the chain product w(i1,i2)...w(i_{k-1},i_k), which grows like degree^(k-1), is scaled.
enum class CouplingNormalization {
  none,             // the paper's literal J (Eq. 15, 22)
  max_degree,       // divide T by the largest weighted degree max_i sum_j |w_ij| (>= rho)
  spectral_radius,  // divide T by rho(W) from power iteration (W symmetric)
  custom,           // divide T by GraphCouplingParameters::custom_scale
};

struct GraphCouplingParameters {
  // gamma of J = gamma^{K-k} w(i1,i2)...w(i_{k-1},i_k). Default 1: every path length counts fully.
  double gamma = 1.0;
  // Default none: the literal J of the paper. With max_degree or spectral_radius each factor
  // w(i,j) becomes w(i,j)/s, so a path of k spins (k-1 edges) is scaled by s^{-(k-1)} and
  // the coupling energy stays O(N) instead of O(N * s^(K-1)); use it for large or dense graphs.
  CouplingNormalization normalization = CouplingNormalization::none;
  // The scale s for CouplingNormalization::custom; must be finite and > 0.
  double custom_scale = 1.0;
  // Only used by CouplingNormalization::spectral_radius.
  PowerIterationParameters power_iteration{};

  void validate() const {
    constexpr const char* where = "GraphCouplingParameters";
    detail::require_gamma(gamma, where);
    detail::require(std::isfinite(custom_scale) && custom_scale > 0.0, where,
                    "custom_scale must be finite and > 0");
    power_iteration.validate();
  }
};

// J_{i1..ik} = gamma^{K-k} w(i1,i2)...w(i_{k-1},i_k) for paths of k = 2..K spins that start at the
// first replica (Eq. 15; Eq. 22 for tensor networks). In the engine's 0-based chain, a path
// s^0_{j0}..s^k_{jk} has k+1 spins, so c_0 = 0 (no single-spin term) and c_k = gamma^{K-1-k}
// for k >= 1; a = b_k = 1; T = W / scale (a ScaledTransfer, so that normalized messages stay
// bounded). adjacency() is W itself, e.g. for the IsingQuadratic local term of the same graph.
template <class Op> class GraphReplicaTensor {
  static_assert(check_transfer_operator<Op>());

 public:
  using Scalar = typename Op::Scalar;
  using Transfer = ScaledTransfer<Op>;

  explicit GraphReplicaTensor(Op adjacency, GraphCouplingParameters parameters = {})
      : parameters_(parameters), scale_(normalization_scale(adjacency, parameters_)),
        transfer_(std::move(adjacency), static_cast<RealOf<Scalar>>(1.0 / scale_)),
        ones_(Vector<Scalar>::Ones(transfer_.size())) {}

  Index size() const { return transfer_.size(); }
  const Transfer& transfer() const { return transfer_; }
  const Op& adjacency() const { return transfer_.base(); }
  Scalar coefficient(Index k, Index replicas) const {
    if (k == 0) return Scalar(0);
    return static_cast<Scalar>(std::pow(parameters_.gamma, static_cast<double>(replicas - 1 - k)));
  }
  const Vector<Scalar>& initial_weights() const { return ones_; }
  const Vector<Scalar>& final_weights(Index /*k*/) const { return ones_; }

  const GraphCouplingParameters& parameters() const { return parameters_; }
  // The s that divides each edge weight (1 for CouplingNormalization::none).
  double scale() const { return scale_; }

 private:
  // Validates the parameters and the graph and returns the s of the chosen normalization.
  static double normalization_scale(const Op& adjacency, const GraphCouplingParameters& parameters) {
    constexpr const char* where = "GraphReplicaTensor";
    parameters.validate();
    detail::require(adjacency.size() >= 1, where, "adjacency must have at least one vertex (empty graph)");
    double scale = 1.0;
    switch (parameters.normalization) {
      case CouplingNormalization::none: break;
      case CouplingNormalization::custom: scale = parameters.custom_scale; break;
      case CouplingNormalization::max_degree:
        if constexpr (HasMaxAbsRowSum<Op>) {
          scale = static_cast<double>(adjacency.max_abs_row_sum());
        } else {
          detail::fail(where, "normalization max_degree needs an adjacency with max_abs_row_sum(); "
                              "use spectral_radius or custom");
        }
        break;
      case CouplingNormalization::spectral_radius:
        scale = static_cast<double>(spectral_radius(adjacency, parameters.power_iteration));
        break;
    }
    detail::require(scale > 0.0 && std::isfinite(scale), where,
                    "the graph has no edges (or zero weights): normalization is undefined; use "
                    "normalization = none");
    return scale;
  }

  GraphCouplingParameters parameters_;
  double scale_;
  Transfer transfer_;
  Vector<Scalar> ones_;
};

// The graph replica coupling of an undirected weighted graph (vertex ids 0-based).
template <RealSpinScalar S = double>
GraphReplicaTensor<SparseTransfer<S>> graph_replica_tensor(Index vertex_count,
                                                           const std::vector<WeightedEdge>& edges,
                                                           GraphCouplingParameters parameters = {}) {
  return GraphReplicaTensor<SparseTransfer<S>>(SparseTransfer<S>(symmetric_adjacency<S>(vertex_count, edges)),
                                               parameters);
}

// ---------------------------------------------------------------- no coupling
// A chain with every c_k = 0: the Hamiltonian is its local terms only (for example the sum of
// per-iterate sum-rates of Eq. 28). The engine applies no transfer operator for it.
template <SpinScalar S = double> class NoCoupling {
 public:
  using Scalar = S;
  using Transfer = IdentityTransfer<S>;

  explicit NoCoupling(Index size) : transfer_(size), zeros_(Vector<S>::Zero(size)) {}
  Index size() const { return transfer_.size(); }
  const Transfer& transfer() const { return transfer_; }
  Scalar coefficient(Index, Index) const { return Scalar(0); }
  const Vector<S>& initial_weights() const { return zeros_; }
  const Vector<S>& final_weights(Index) const { return zeros_; }

 private:
  Transfer transfer_;
  Vector<S> zeros_;
};

static_assert(PathRewardTensor<SegmentRewardTensor<double>>);
static_assert(PathRewardTensor<GraphReplicaTensor<SparseTransfer<double>>>);
static_assert(PathRewardTensor<FactoredPathTensor<DenseTransfer<float>>>);
static_assert(PathRewardTensor<NoCoupling<std::complex<double>>>);

}  // namespace kspin
