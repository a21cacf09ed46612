// kspin/mimo/channel.hpp - the downlink system of App. F.1: a base station with N antennas and
// power budget P, M single-antenna users, channel S in C^{N x M} (column m = s_m, user m).
//
// SNR convention (used by every kspin::mimo function, program and benchmark): the noise variance
// is sigma^2 = 1 and the channel entries are i.i.d. CN(0, 1) (real and imaginary parts
// independent N(0, 1/2)), so the transmit SNR in dB fixes the power budget
//     P = 10^(SNR / 10)      (SNR 10 dB -> P = 10, 20 dB -> P = 100).
#pragma once

#include "kspin/mimo/common.hpp"

#include <cmath>
#include <complex>

namespace kspin::mimo {

using Complex = std::complex<double>;
using ComplexMatrix = Matrix<Complex>;
using ComplexVector = Vector<Complex>;

// The link budget: power P of Tr(W W^H) <= P (Eq. 23) and the noise variance sigma^2 of Eq. 24.
struct LinkBudget {
  double power = 10.0;          // P (> 0, finite); 10 is SNR 10 dB
  double noise_variance = 1.0;  // sigma^2 (> 0, finite); the convention above keeps it at 1

  static LinkBudget from_snr_db(double snr_db) {
    detail::require(std::isfinite(snr_db) && snr_db >= -100.0 && snr_db <= 100.0, "LinkBudget::from_snr_db",
                    "snr_db must lie in [-100, 100], got ", snr_db);
    return LinkBudget{std::pow(10.0, snr_db / 10.0), 1.0};
  }
  void validate() const {
    constexpr const char* where = "LinkBudget";
    detail::require(std::isfinite(power) && power > 0.0, where, "power must be finite and > 0, got ", power);
    detail::require(std::isfinite(noise_variance) && noise_variance > 0.0, where,
                    "noise_variance must be finite and > 0, got ", noise_variance);
  }
};

// An N x M channel with i.i.d. CN(0, variance) entries drawn from `rng` (the caller seeds it):
// entry by entry in column-major order, the real part then the imaginary part, each
// sqrt(variance / 2) * kspin::standard_normal(rng), so a seed gives the same channel everywhere.
inline ComplexMatrix random_channel(Index antennas, Index users, Rng& rng, double variance = 1.0) {
  constexpr const char* where = "random_channel";
  detail::require(antennas >= 1, where, "antennas (N) must be >= 1, got ", antennas);
  detail::require(users >= 1, where, "users (M) must be >= 1, got ", users);
  detail::require(std::isfinite(variance) && variance > 0.0, where, "variance must be finite and > 0");
  const double deviation = std::sqrt(variance / 2.0);
  ComplexMatrix channel(antennas, users);
  for (Index i = 0; i < channel.size(); ++i) {
    const double re = deviation * standard_normal(rng);
    const double im = deviation * standard_normal(rng);
    channel(i) = Complex(re, im);
  }
  return channel;
}

// A random beamformer (CN(0, 1) entries) rescaled to use the whole budget, |W|_F^2 = P.
inline ComplexMatrix random_beamformer(Index antennas, Index users, double power, Rng& rng) {
  detail::require(std::isfinite(power) && power > 0.0, "random_beamformer", "power must be finite and > 0");
  ComplexMatrix w = random_channel(antennas, users, rng);
  w *= std::sqrt(power) / w.norm();
  return w;
}

// Scales W onto the ball Tr(W W^H) <= P when it lies outside, so that the budget holds exactly in
// floating point (a plain rescale can land one rounding step above P).
inline void fit_to_budget(MatrixRef<Complex> beamformer, double power) {
  double used = beamformer.squaredNorm();
  if (used <= power) return;
  beamformer *= std::sqrt(power / used);
  for (int attempt = 0; attempt < 8 && beamformer.squaredNorm() > power; ++attempt) beamformer *= 1.0 - 1e-15;
}

namespace detail {
inline void require_channel(ConstMatrixRef<Complex> channel, const char* where) {
  detail::require(channel.rows() >= 1 && channel.cols() >= 1, where,
                         "channel (S) must be N x M with N, M >= 1, got ", channel.rows(), " x ", channel.cols());
  detail::require_finite(channel, where, "channel (S)");
}
inline void require_beamformer(ConstMatrixRef<Complex> channel, ConstMatrixRef<Complex> beamformer,
                               const char* where) {
  detail::require(beamformer.rows() == channel.rows() && beamformer.cols() == channel.cols(), where,
                         "beamformer (W) must be N x M = ", channel.rows(), " x ", channel.cols(),
                         " like the channel, got ", beamformer.rows(), " x ", beamformer.cols());
  detail::require_finite(beamformer, where, "beamformer (W)");
}
}  // namespace detail

}  // namespace kspin::mimo
