// kspin/mimo/objective.hpp - the K-iterate objective of Eq. 28 as a K-spin Hamiltonian.
//
// Eq. 28 is the sum of the sum-rates of K beamformers W^1..W^K. In the engine's layout each W^k
// is one replica: column k of an (N M) x K spin matrix holds vec(W^k) (column-major, so
// entry n + N m is W^k(n, m)). The replicas are not coupled (NoCoupling) and every replica
// carries the local term E(x) = -R(W) (sum_rate.hpp), so
//     H(W^1..W^K) = -sum_k R(W^k),
// the negative of Eq. 28 for one channel; the engine's gradient is -G per column, and the complex
// power ball (kspin/core/domains.hpp) keeps every replica within Tr(W W^H) <= P.
#pragma once

#include "kspin/core/domains.hpp"
#include "kspin/core/hamiltonian.hpp"
#include "kspin/core/tensor.hpp"
#include "kspin/mimo/common.hpp"
#include "kspin/mimo/sum_rate.hpp"

#include <memory>
#include <utility>

namespace kspin::mimo {

// The local term E(vec W) = -R(W) of one channel. Holds its own scratch (mutable), so one
// instance must not be evaluated by two threads at once; copies are independent.
class NegativeSumRate {
 public:
  using Scalar = Complex;

  NegativeSumRate(ComplexMatrix channel, double noise_variance = 1.0)
      : channel_(std::move(channel)), noise_variance_(noise_variance) {
    detail::require_channel(channel_, "NegativeSumRate");
    detail::require(std::isfinite(noise_variance) && noise_variance > 0.0, "NegativeSumRate",
                    "noise_variance must be finite and > 0");
  }

  Index size() const { return channel_.size(); }
  const ComplexMatrix& channel() const { return channel_; }
  double noise_variance() const { return noise_variance_; }

  double energy(ConstVectorRef<Complex> x) const {
    return -detail::sum_rate_unchecked(channel_, as_beamformer(x), noise_variance_, work_);
  }
  void add_gradient(ConstVectorRef<Complex> x, double weight, VectorRef<Complex> g) const {
    add_energy_and_gradient(x, weight, g);
  }
  double add_energy_and_gradient(ConstVectorRef<Complex> x, double weight, VectorRef<Complex> g) const {
    detail::require(g.size() == channel_.size(), "NegativeSumRate", "the gradient must have N M entries");
    Eigen::Map<ComplexMatrix> gradient(g.data(), channel_.rows(), channel_.cols());
    return -detail::add_sum_rate_gradient_unchecked(channel_, as_beamformer(x), noise_variance_, -weight, gradient,
                                                      work_);
  }

 private:
  Eigen::Map<const ComplexMatrix> as_beamformer(ConstVectorRef<Complex> x) const {
    detail::require(x.size() == channel_.size(), "NegativeSumRate", "a replica must have N M = ", channel_.size(),
                    " entries, got ", x.size());
    return Eigen::Map<const ComplexMatrix>(x.data(), channel_.rows(), channel_.cols());
  }

  ComplexMatrix channel_;
  double noise_variance_;
  mutable SumRateWorkspace work_;
};

// Its energy and gradient, though const, write the local term's scratch: one instance per thread.
using BeamformingHamiltonian = Hamiltonian<NoCoupling<Complex>, NegativeSumRate>;

// H(W^1..W^K) = -sum_k R(W^k) for one channel (Eq. 28 with the sign of an energy).
inline BeamformingHamiltonian beamforming_hamiltonian(ConstMatrixRef<Complex> channel, const LinkBudget& budget) {
  detail::require_channel(channel, "beamforming_hamiltonian");
  budget.validate();
  return make_hamiltonian(NoCoupling<Complex>(channel.size()), NegativeSumRate(channel, budget.noise_variance));
}

// The complex power ball of the budget: Rescale::always keeps |W|^2 = P, where the sum-rate's
// optimum lies (scaling W up raises every SINR).
inline ComplexPowerBall<Complex> beamforming_domain(
    const LinkBudget& budget, ComplexPowerBall<Complex>::Rescale rescale = ComplexPowerBall<Complex>::Rescale::always) {
  budget.validate();
  return ComplexPowerBall<Complex>(budget.power, rescale);
}

// Eq. 28 for one channel: sum_k R(W^k) over the columns of `iterates` ((N M) x K), through the engine.
inline double k_iterate_sum_rate(const BeamformingHamiltonian& hamiltonian, ConstMatrixRef<Complex> iterates,
                                 ChainWorkspace<Complex>& work) {
  return -energy(hamiltonian, iterates, work);
}

// vec(W) as a column and back (column-major, no copy needed for a plain matrix).
inline Eigen::Map<const ComplexVector> vectorized(const ComplexMatrix& beamformer) {
  return Eigen::Map<const ComplexVector>(beamformer.data(), beamformer.size());
}

}  // namespace kspin::mimo
