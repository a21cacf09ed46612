// kspin/mimo/sum_rate.hpp - SINR (Eq. 24), the sum-rate (Eq. 23) and its exact gradient.
//
// With A = S^H W (A_mi = s_m^H w_i), T_m = sum_i |A_mi|^2 + sigma^2 (everything user m receives)
// and I_m = T_m - |A_mm|^2 (interference plus noise):
//     SINR_m = |A_mm|^2 / I_m,      R(W) = sum_m log2(1 + SINR_m) = sum_m log2(T_m / I_m).
// Gradient in the Wirtinger convention of kspin (G = dR/dRe W + i dR/dIm W = 2 dR/d conj W):
//     G = (2 / ln 2) S B,   B_mi = c_mi A_mi,   c_mi = 1/T_m - [m != i] / I_m,
// two N x M x M products. W + eta G is the steepest-ascent step on (Re W, Im W).
#pragma once

#include "kspin/mimo/channel.hpp"
#include "kspin/mimo/common.hpp"

#include <cmath>
#include <numbers>

namespace kspin::mimo {

// Scratch of the sum-rate; keep one per thread so that repeated calls do not allocate.
struct SumRateWorkspace {
  ComplexMatrix products;        // A = S^H W, M x M
  ComplexMatrix weighted;        // B, M x M
  Vector<double> total;          // T_m
  Vector<double> interference;   // I_m
};

namespace detail {

// T and I from the products A already in work.products; no checks.
inline void powers_from_products(double noise_variance, SumRateWorkspace& work) {
  const Index users = work.products.rows();
  work.total.resize(users);
  work.interference.resize(users);
  for (Index m = 0; m < users; ++m) {
    double interference = noise_variance;
    for (Index i = 0; i < users; ++i) {
      if (i != m) interference += std::norm(work.products(m, i));
    }
    work.interference[m] = interference;
    work.total[m] = interference + std::norm(work.products(m, m));
  }
}

// Fills A, T and I; no checks (callers validate once).
inline void received_powers(ConstMatrixRef<Complex> channel, ConstMatrixRef<Complex> beamformer,
                            double noise_variance, SumRateWorkspace& work) {
  work.products.resize(channel.cols(), channel.cols());
  work.products.noalias() = channel.adjoint() * beamformer;
  powers_from_products(noise_variance, work);
}

inline double rate_from_powers(const SumRateWorkspace& work) {
  double rate = 0.0;
  for (Index m = 0; m < work.total.size(); ++m) rate += std::log2(work.total[m] / work.interference[m]);
  return rate;
}

inline double sum_rate_unchecked(ConstMatrixRef<Complex> channel, ConstMatrixRef<Complex> beamformer,
                                 double noise_variance, SumRateWorkspace& work) {
  received_powers(channel, beamformer, noise_variance, work);
  return rate_from_powers(work);
}

// R(W), and `scale * G` added to `gradient` (N x M).
inline double add_sum_rate_gradient_unchecked(ConstMatrixRef<Complex> channel, ConstMatrixRef<Complex> beamformer,
                                              double noise_variance, double scale, MatrixRef<Complex> gradient,
                                              SumRateWorkspace& work) {
  received_powers(channel, beamformer, noise_variance, work);
  const Index users = channel.cols();
  work.weighted.resize(users, users);
  for (Index i = 0; i < users; ++i) {
    for (Index m = 0; m < users; ++m) {
      const double c = 1.0 / work.total[m] - (m != i ? 1.0 / work.interference[m] : 0.0);
      work.weighted(m, i) = c * work.products(m, i);
    }
  }
  gradient.noalias() += (scale * 2.0 / std::numbers::ln2) * channel * work.weighted;
  return rate_from_powers(work);
}

inline void require_rate_input(ConstMatrixRef<Complex> channel, ConstMatrixRef<Complex> beamformer,
                               double noise_variance, const char* where) {
  require_channel(channel, where);
  require_beamformer(channel, beamformer, where);
  detail::require(std::isfinite(noise_variance) && noise_variance > 0.0, where, "noise_variance must be finite and > 0");
}

}  // namespace detail

// SINR_m of Eq. 24 for every user, into `sinr` (size M).
inline void sinr(ConstMatrixRef<Complex> channel, ConstMatrixRef<Complex> beamformer, double noise_variance,
                 VectorRef<double> sinr_out) {
  constexpr const char* where = "sinr";
  detail::require_rate_input(channel, beamformer, noise_variance, where);
  detail::require(sinr_out.size() == channel.cols(), where, "sinr must have M = ", channel.cols(), " entries");
  SumRateWorkspace work;
  detail::received_powers(channel, beamformer, noise_variance, work);
  for (Index m = 0; m < channel.cols(); ++m) sinr_out[m] = std::norm(work.products(m, m)) / work.interference[m];
}

// The sum-rate of Eq. 23 in bit/s/Hz.
inline double sum_rate(ConstMatrixRef<Complex> channel, ConstMatrixRef<Complex> beamformer, double noise_variance,
                       SumRateWorkspace& work) {
  constexpr const char* where = "sum_rate";
  detail::require_rate_input(channel, beamformer, noise_variance, where);
  return detail::sum_rate_unchecked(channel, beamformer, noise_variance, work);
}

inline double sum_rate(ConstMatrixRef<Complex> channel, ConstMatrixRef<Complex> beamformer,
                       double noise_variance = 1.0) {
  SumRateWorkspace work;
  return sum_rate(channel, beamformer, noise_variance, work);
}

// The sum-rate and its Wirtinger gradient G (written into `gradient`, N x M).
inline double sum_rate_with_gradient(ConstMatrixRef<Complex> channel, ConstMatrixRef<Complex> beamformer,
                                     double noise_variance, MatrixRef<Complex> gradient, SumRateWorkspace& work) {
  constexpr const char* where = "sum_rate_with_gradient";
  detail::require_rate_input(channel, beamformer, noise_variance, where);
  detail::require(gradient.rows() == channel.rows() && gradient.cols() == channel.cols(), where,
                  "gradient must be N x M = ", channel.rows(), " x ", channel.cols());
  gradient.setZero();
  return detail::add_sum_rate_gradient_unchecked(channel, beamformer, noise_variance, 1.0, gradient, work);
}

inline double sum_rate_with_gradient(ConstMatrixRef<Complex> channel, ConstMatrixRef<Complex> beamformer,
                                     double noise_variance, MatrixRef<Complex> gradient) {
  SumRateWorkspace work;
  return sum_rate_with_gradient(channel, beamformer, noise_variance, gradient, work);
}

// Sum of the users' minimum mean square errors, sum_m 1 / (1 + SINR_m) = sum_m I_m / T_m: the
// MMSE criterion, used as the warm-up objective of the learned beamformer's curriculum (App. F.2).
inline double sum_mse(ConstMatrixRef<Complex> channel, ConstMatrixRef<Complex> beamformer, double noise_variance,
                      SumRateWorkspace& work) {
  constexpr const char* where = "sum_mse";
  detail::require_rate_input(channel, beamformer, noise_variance, where);
  detail::received_powers(channel, beamformer, noise_variance, work);
  return (work.interference.array() / work.total.array()).sum();
}

// |W|_F^2 = Tr(W W^H), the transmit power of Eq. 23.
inline double transmit_power(ConstMatrixRef<Complex> beamformer) { return beamformer.squaredNorm(); }

}  // namespace kspin::mimo
