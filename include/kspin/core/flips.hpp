// kspin/core/flips.hpp - exact single-flip energy deltas on discrete domains.
//
// Every chain path holds at most one spin of each replica, so H is affine in each single spin
// s^k_j once the local terms are multilinear too. Then flipping s^k_j to s' changes H by exactly
//     delta_{jk} = dH/ds^k_j * (s' - s^k_j)        (Ising: -2 s dH/ds; Binary: (1 - 2 s) dH/ds),
// so one gradient evaluation gives all N*K deltas.
#pragma once

#include "kspin/core/domains.hpp"
#include "kspin/core/hamiltonian.hpp"

namespace kspin {

template <class Domain, class Tensor, class... Terms>
Matrix<typename Tensor::Scalar> single_flip_deltas(const Hamiltonian<Tensor, Terms...>& hamiltonian,
                                                   const Domain& domain,
                                                   ConstMatrixRef<typename Tensor::Scalar> spins,
                                                   ChainWorkspace<typename Tensor::Scalar>& work) {
  using S = typename Tensor::Scalar;
  static_assert(RealSpinScalar<S>, "kspin: single-flip deltas need real spins");
  static_assert(DiscreteDomain<Domain>,
                "kspin: single-flip deltas need a discrete domain (Ising or Binary): one with static "
                "contains(v) and flip(v)");
  static_assert(std::same_as<typename Domain::Scalar, S>,
                "kspin: the domain's Scalar must match the Hamiltonian's");
  static_assert((MultilinearLocalTerm<Terms> && ...),
                "kspin: single-flip deltas from the gradient are exact only for multilinear local terms; "
                "add `static constexpr bool multilinear = true;` to a local term that is affine in each "
                "single spin");
  Matrix<S> checked(spins.rows(), spins.cols());
  domain.to_spins(spins, checked);  // throws on a spin outside the domain
  Matrix<S> deltas(spins.rows(), spins.cols());
  energy_with_gradient(hamiltonian, spins, deltas, work);
  for (Index k = 0; k < spins.cols(); ++k) {
    for (Index j = 0; j < spins.rows(); ++j) deltas(j, k) *= Domain::flip(spins(j, k)) - spins(j, k);
  }
  return deltas;
}

template <class Domain, class Tensor, class... Terms>
Matrix<typename Tensor::Scalar> single_flip_deltas(const Hamiltonian<Tensor, Terms...>& hamiltonian,
                                                   const Domain& domain,
                                                   ConstMatrixRef<typename Tensor::Scalar> spins) {
  ChainWorkspace<typename Tensor::Scalar> work;
  return single_flip_deltas(hamiltonian, domain, spins, work);
}

}  // namespace kspin
