// kspin/core/entropy.hpp - the entropy annealing term of the relaxed Ising replicas: the
// relaxation minimizes H(x) - T S(x) with T falling during the run, so that the replicas stay
// near x = 0 first and are pushed to +-1 at the end. Max-Cut's replicas (App. D) and the
// tensor-network partition search's bisections (App. E) both use it.
#pragma once

#include "kspin/core/types.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

namespace kspin {

// -T sum_i S((1 + x_i) / 2), S(p) = -p ln p - (1-p) ln(1-p); d/dx_i = T atanh(x_i). T is read
// through a pointer, so the schedule can change it between optimizer steps. This shared mutable
// state is intended: copies of the term (the one inside the Hamiltonian) all read the same T, and
// reading it from several threads is safe only while nobody writes it.
class EntropyAnnealingTerm {
 public:
  using Scalar = double;
  explicit EntropyAnnealingTerm(std::shared_ptr<const double> temperature) : temperature_(std::move(temperature)) {}

  double energy(ConstVectorRef<double> x) const {
    const double t = *temperature_;
    if (t == 0) return 0;
    double negative_entropy = 0;
    for (Index i = 0; i < x.size(); ++i) {
      const double p = std::clamp(0.5 * (1 + x[i]), 0.0, 1.0);
      negative_entropy += xlogx(p) + xlogx(1 - p);
    }
    return t * negative_entropy;
  }
  void add_gradient(ConstVectorRef<double> x, double weight, VectorRef<double> g) const {
    const double t = *temperature_;
    if (t == 0) return;
    constexpr double edge = 1 - 1e-15;
    for (Index i = 0; i < x.size(); ++i) g[i] += weight * t * std::atanh(std::clamp(x[i], -edge, edge));
  }

 private:
  static double xlogx(double p) { return p > 0 ? p * std::log(p) : 0.0; }
  std::shared_ptr<const double> temperature_;
};

// The same for spins in [0, 1] (LogisticBinary): T sum_i [x ln x + (1 - x) ln(1 - x)], minus T times
// the binary entropy; d/dx_i = T ln(x_i / (1 - x_i)). T is read through a pointer, as above. The
// TNCO K-spin formulation (App. E, Eq. 20-22) uses it.
class BinaryEntropyAnnealingTerm {
 public:
  using Scalar = double;
  explicit BinaryEntropyAnnealingTerm(std::shared_ptr<const double> temperature) : temperature_(std::move(temperature)) {}
  double energy(ConstVectorRef<double> x) const {
    const double t = *temperature_;
    if (t == 0) return 0;
    double total = 0;
    for (Index i = 0; i < x.size(); ++i) {
      const double p = std::clamp(x[i], 0.0, 1.0);
      total += xlogx(p) + xlogx(1 - p);
    }
    return t * total;
  }
  void add_gradient(ConstVectorRef<double> x, double weight, VectorRef<double> g) const {
    const double t = *temperature_;
    if (t == 0) return;
    constexpr double edge = 1e-15;
    for (Index i = 0; i < x.size(); ++i) {
      const double p = std::clamp(x[i], edge, 1 - edge);
      g[i] += weight * t * std::log(p / (1 - p));
    }
  }

 private:
  static double xlogx(double p) { return p > 0 ? p * std::log(p) : 0.0; }
  std::shared_ptr<const double> temperature_;
};

}  // namespace kspin
