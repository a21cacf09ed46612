// kspin/core/hamiltonian.hpp - the engine: energy and gradient of the K-spin Hamiltonian
//     H(s^0..s^{K-1}) = sum_{k=0}^{K-1} sum_{j0..jk} L^{(k)}_{j0..jk} s^0_{j0} ... s^k_{jk}
//                       + sum_k w_k sum_terms E_term(s^k)
// (Eq. 2-3 for RL segments, Eq. 15 and 22 for graph replicas), by message passing along the
// chain in O(K * cost(T)) time and O(K * N) memory.
//
// Spins are an N x K matrix, column k = replica k, taken as ConstMatrixRef: a plain column-major
// matrix or a block of one binds without a copy; a row-major matrix or an expression is first
// evaluated into a temporary (Eigen's Ref rule), so pass plain matrices in hot loops. With the
// factorization
// L^{(k)} = c_k a_{j0} T(j0,j1)...T(j_{k-1},j_k) b_k(j_k) (kspin/core/tensor.hpp):
//   forward   u_0 = a,  f_k = u_k o s^k,  u_{k+1} = T^T f_k,    H_chain = sum_k c_k <f_k, b_k>
//   backward  g_last = c_last b_last,  g_k = c_k b_k + T (s^{k+1} o g_{k+1}),
//             dH/ds^k = g_k o u_k
// where o is the elementwise product and <f, b> = sum_j f_j b_j (bilinear, no conjugation).
// For complex spins the chain energy is the real part Re(H_chain) and the gradient follows the
// Wirtinger convention of local_terms.hpp: grad = d/dRe + i d/dIm = conj(dH_chain/ds).
#pragma once

#include "kspin/core/error.hpp"
#include "kspin/core/local_terms.hpp"
#include "kspin/core/tensor.hpp"
#include "kspin/core/types.hpp"

#include <cmath>
#include <string>
#include <tuple>
#include <utility>

namespace kspin {

// A chain tensor plus local terms applied to every replica; plain data.
template <class Tensor, class... Terms> struct Hamiltonian {
  static_assert(check_path_reward_tensor<Tensor>());
  static_assert((check_local_term<Terms>() && ...));
  using Scalar = typename Tensor::Scalar;
  using Real = RealOf<Scalar>;
  static_assert((std::same_as<typename Terms::Scalar, Scalar> && ...),
                "kspin: every local term must have the same Scalar as the path-reward tensor");

  Tensor tensor;
  std::tuple<Terms...> local_terms;
  // w_k, the weight of the local terms on replica k. Empty (the default): 1 on every replica,
  // which is Eq. 15. Otherwise it must have K entries.
  Vector<Real> replica_weights;

  Index size() const { return tensor.size(); }
};

template <class Tensor, class... Terms>
Hamiltonian<Tensor, Terms...> make_hamiltonian(Tensor tensor, Terms... terms) {
  return Hamiltonian<Tensor, Terms...>{std::move(tensor), std::tuple<Terms...>(std::move(terms)...), {}};
}

// Scratch memory of the engine. Keep one per thread and pass it to repeated calls so that the
// hot loop allocates nothing; it resizes itself on the first call and when N or K change.
template <SpinScalar S> struct ChainWorkspace {
  Matrix<S> incoming;       // column k = u_k = T^T f_{k-1} (k >= 1); N x K
  Vector<S> forward;        // f_k
  Vector<S> backward;       // g_k
  Vector<S> scratch;        // s^{k+1} o g_{k+1}
  Vector<S> coefficients;   // c_0..c_{K-1}
  Vector<S> local_scratch;  // lent to local terms that need a buffer (sized by them)

  void resize(Index n, Index replicas) {
    incoming.resize(n, replicas);
    forward.resize(n);
    backward.resize(n);
    scratch.resize(n);
    coefficients.resize(replicas);
  }
};

namespace detail {

template <class Tensor>
void validate_chain_spins(const Tensor& tensor, ConstMatrixRef<typename Tensor::Scalar> spins,
                          const char* where) {
  require(spins.cols() >= 1, where, "spins must have K >= 1 columns (one per replica), got K = ", spins.cols());
  require(spins.rows() == tensor.size(), where, "spins must have N = ", tensor.size(), " rows, got ", spins.rows());
  require_finite(spins, where, "spins");
  // A user tensor whose pieces disagree on N would read out of bounds: check them too.
  require(tensor.transfer().size() == tensor.size(), where, "the tensor's transfer() has size ",
          tensor.transfer().size(), " but the tensor's size() is ", tensor.size());
  require(tensor.initial_weights().size() == tensor.size(), where, "the tensor's initial_weights() has size ",
          tensor.initial_weights().size(), " but the tensor's size() is ", tensor.size());
}

template <class H>
void validate_hamiltonian_spins(const H& hamiltonian, ConstMatrixRef<typename H::Scalar> spins,
                                const char* where) {
  validate_chain_spins(hamiltonian.tensor, spins, where);
  const Index replicas = spins.cols();
  if (hamiltonian.replica_weights.size() != 0) {
    require(hamiltonian.replica_weights.size() == replicas, where,
            "replica_weights must be empty or have K = ", replicas, " entries");
    require_finite(hamiltonian.replica_weights, where, "replica_weights");
  }
  std::apply(
      [&](const auto&... term) {
        [[maybe_unused]] auto check = [&](const auto& one) {
          if constexpr (HasLocalSize<std::decay_t<decltype(one)>>) {
            require(one.size() == spins.rows(), where, "a local term has size ", one.size(), " but N = ",
                    spins.rows());
          }
        };
        (check(term), ...);
      },
      hamiltonian.local_terms);
}

// The chain part. Writes the gradient into `gradient` when it is not null (every column).
// Throws when finite spins gave a non-finite chain energy or gradient: the chain product
// overflowed (a dense or high-degree graph without normalization, or a large K).
template <class Tensor>
RealOf<typename Tensor::Scalar> chain_pass(const Tensor& tensor, ConstMatrixRef<typename Tensor::Scalar> spins,
                                           MatrixRef<typename Tensor::Scalar>* gradient,
                                           ChainWorkspace<typename Tensor::Scalar>& work, const char* where,
                                           bool check_gradient = true) {
  using S = typename Tensor::Scalar;
  const Index n = spins.rows();
  const Index replicas = spins.cols();
  work.resize(n, replicas);
  Index last = -1;  // the longest path with a nonzero coefficient; nothing beyond it is computed
  for (Index k = 0; k < replicas; ++k) {
    work.coefficients[k] = tensor.coefficient(k, replicas);
    if (work.coefficients[k] != S(0)) {
      last = k;
      require(tensor.final_weights(k).size() == n, where, "the tensor's final_weights(", k, ") has size ",
              tensor.final_weights(k).size(), " but N = ", n);
    }
  }
  if (gradient != nullptr) gradient->setZero();
  if (last < 0) return RealOf<S>(0);

  const auto& transfer = tensor.transfer();
  S total = 0;
  for (Index k = 0; k <= last; ++k) {
    if (k == 0) {
      work.forward = tensor.initial_weights().cwiseProduct(spins.col(0));
    } else {
      transfer.apply_transpose(work.forward, work.incoming.col(k));
      work.forward = work.incoming.col(k).cwiseProduct(spins.col(k));
    }
    if (work.coefficients[k] != S(0)) {
      total += work.coefficients[k] * work.forward.cwiseProduct(tensor.final_weights(k)).sum();
    }
  }
  if (gradient != nullptr) {
    work.backward = work.coefficients[last] * tensor.final_weights(last);
    for (Index k = last;; --k) {
      if (k == 0) {
        gradient->col(0) = work.backward.cwiseProduct(tensor.initial_weights()).conjugate();
        break;
      }
      gradient->col(k) = work.backward.cwiseProduct(work.incoming.col(k)).conjugate();
      work.scratch = spins.col(k).cwiseProduct(work.backward);
      transfer.apply(work.scratch, work.backward);
      if (work.coefficients[k - 1] != S(0)) {
        work.backward += work.coefficients[k - 1] * tensor.final_weights(k - 1);
      }
    }
  }
  constexpr const char* overflow =
      " although the spins are finite: the chain product overflowed; normalize the coupling "
      "(GraphCouplingParameters::normalization) or use fewer replicas";
  require(std::isfinite(real_part(total)), where, "the chain energy is not finite", overflow);
  if (gradient != nullptr && check_gradient) {
    require(gradient->allFinite(), where, "the chain gradient is not finite", overflow);
  }
  return real_part(total);
}

template <class H>
typename H::Real hamiltonian_pass(const H& hamiltonian, ConstMatrixRef<typename H::Scalar> spins,
                                  MatrixRef<typename H::Scalar>* gradient,
                                  ChainWorkspace<typename H::Scalar>& work, const char* where) {
  using Real = typename H::Real;
  // With local terms the gradient is checked once, after they have added to it.
  constexpr bool has_local_terms = std::tuple_size_v<decltype(hamiltonian.local_terms)> > 0;
  Real total = chain_pass(hamiltonian.tensor, spins, gradient, work, where, !has_local_terms);
  const bool weighted = hamiltonian.replica_weights.size() != 0;
  for (Index k = 0; k < spins.cols(); ++k) {
    const Real weight = weighted ? hamiltonian.replica_weights[k] : Real(1);
    if (weight == Real(0)) continue;
    std::apply(
        [&](const auto&... term) {
          if (gradient != nullptr) {
            VectorRef<typename H::Scalar> column = gradient->col(k);
            ((total += weight * evaluate_local_term(term, spins.col(k), weight, &column, work.local_scratch)), ...);
          } else {
            ((total += weight * evaluate_local_term(term, spins.col(k), weight, nullptr, work.local_scratch)), ...);
          }
        },
        hamiltonian.local_terms);
  }
  if constexpr (has_local_terms) {
    require(std::isfinite(total), where, "a local term returned a NaN or Inf energy");
    if (gradient != nullptr) {
      require(gradient->allFinite(), where,
              "the gradient is not finite: a local term returned a NaN or Inf gradient, or the chain product "
              "overflowed (normalize the coupling with GraphCouplingParameters::normalization)");
    }
  }
  return total;
}

}  // namespace detail

// ---------------------------------------------------------------- chain part alone
template <class Tensor>
RealOf<typename Tensor::Scalar> chain_energy(const Tensor& tensor, ConstMatrixRef<typename Tensor::Scalar> spins,
                                             ChainWorkspace<typename Tensor::Scalar>& work) {
  static_assert(check_path_reward_tensor<Tensor>());
  detail::validate_chain_spins(tensor, spins, "chain_energy");
  return detail::chain_pass(tensor, spins, nullptr, work, "chain_energy");
}

template <class Tensor>
RealOf<typename Tensor::Scalar> chain_energy(const Tensor& tensor, ConstMatrixRef<typename Tensor::Scalar> spins) {
  ChainWorkspace<typename Tensor::Scalar> work;
  return chain_energy(tensor, spins, work);
}

// ---------------------------------------------------------------- the Hamiltonian
// H(spins). Throws std::invalid_argument on K < 1, a wrong N, NaN/Inf spins or bad weights.
template <class Tensor, class... Terms>
RealOf<typename Tensor::Scalar> energy(const Hamiltonian<Tensor, Terms...>& hamiltonian,
                                       ConstMatrixRef<typename Tensor::Scalar> spins,
                                       ChainWorkspace<typename Tensor::Scalar>& work) {
  detail::validate_hamiltonian_spins(hamiltonian, spins, "energy");
  return detail::hamiltonian_pass(hamiltonian, spins, nullptr, work, "energy");
}

template <class Tensor, class... Terms>
RealOf<typename Tensor::Scalar> energy(const Hamiltonian<Tensor, Terms...>& hamiltonian,
                                       ConstMatrixRef<typename Tensor::Scalar> spins) {
  ChainWorkspace<typename Tensor::Scalar> work;
  return energy(hamiltonian, spins, work);
}

// H(spins), and its gradient written into `gradient` (N x K, overwritten).
template <class Tensor, class... Terms>
RealOf<typename Tensor::Scalar> energy_with_gradient(const Hamiltonian<Tensor, Terms...>& hamiltonian,
                                                     ConstMatrixRef<typename Tensor::Scalar> spins,
                                                     MatrixRef<typename Tensor::Scalar> gradient,
                                                     ChainWorkspace<typename Tensor::Scalar>& work) {
  constexpr const char* where = "energy_with_gradient";
  detail::validate_hamiltonian_spins(hamiltonian, spins, where);
  detail::require(gradient.rows() == spins.rows() && gradient.cols() == spins.cols(), where,
                  "gradient must have the shape of spins (N x K)");
  return detail::hamiltonian_pass(hamiltonian, spins, &gradient, work, where);
}

template <class Tensor, class... Terms>
RealOf<typename Tensor::Scalar> energy_with_gradient(const Hamiltonian<Tensor, Terms...>& hamiltonian,
                                                     ConstMatrixRef<typename Tensor::Scalar> spins,
                                                     MatrixRef<typename Tensor::Scalar> gradient) {
  ChainWorkspace<typename Tensor::Scalar> work;
  return energy_with_gradient(hamiltonian, spins, gradient, work);
}

template <class Tensor, class... Terms>
void gradient(const Hamiltonian<Tensor, Terms...>& hamiltonian, ConstMatrixRef<typename Tensor::Scalar> spins,
              MatrixRef<typename Tensor::Scalar> gradient_out, ChainWorkspace<typename Tensor::Scalar>& work) {
  energy_with_gradient(hamiltonian, spins, gradient_out, work);
}

template <class Tensor, class... Terms>
Matrix<typename Tensor::Scalar> gradient(const Hamiltonian<Tensor, Terms...>& hamiltonian,
                                         ConstMatrixRef<typename Tensor::Scalar> spins) {
  Matrix<typename Tensor::Scalar> result(spins.rows(), spins.cols());
  ChainWorkspace<typename Tensor::Scalar> work;
  energy_with_gradient(hamiltonian, spins, result, work);
  return result;
}

}  // namespace kspin
