#include "support/helpers.hpp"

#include <kspin/mimo/mimo.hpp>

using namespace kspin;
using namespace kspin::mimo;

TEST_CASE("MRT ZF MMSE give every user P / M", "[mimo][baselines]") {
  Rng rng(4);
  const LinkBudget budget = LinkBudget::from_snr_db(10.0);
  const ComplexMatrix s = random_channel(6, 4, rng);
  for (const ComplexMatrix& w : {mrt_beamformer(s, budget), zf_beamformer(s, budget), mmse_beamformer(s, budget)}) {
    REQUIRE(w.rows() == 6);
    REQUIRE(w.cols() == 4);
    for (Index m = 0; m < 4; ++m) CHECK(w.col(m).squaredNorm() == Approx(budget.power / 4.0));
    CHECK(transmit_power(w) <= budget.power);
  }
  // MRT points each user's beam along its own channel.
  const ComplexMatrix mrt = mrt_beamformer(s, budget);
  for (Index m = 0; m < 4; ++m) CHECK(std::abs(s.col(m).dot(mrt.col(m))) == Approx(s.col(m).norm() * mrt.col(m).norm()));
  // MMSE is the regularized inverse, here in its N x N form (S S^H + (M sigma^2 / P) I)^-1 S (the
  // library solves the M x M form S (S^H S + ...)^-1), each column scaled to P / M.
  const double regularization = 4.0 * budget.noise_variance / budget.power;
  ComplexMatrix transmit_gram = s * s.adjoint();
  transmit_gram.diagonal().array() += regularization;
  ComplexMatrix expected = transmit_gram.inverse() * s;
  for (Index m = 0; m < 4; ++m) expected.col(m) *= std::sqrt(budget.power / 4.0) / expected.col(m).norm();
  CHECK((mmse_beamformer(s, budget) - expected).norm() < 1e-10 * expected.norm());
}

TEST_CASE("ZF and ZF-WF null the interference", "[mimo][baselines]") {
  Rng rng(8);
  const LinkBudget budget = LinkBudget::from_snr_db(20.0);
  for (Index n : {4, 8}) {
    const ComplexMatrix s = random_channel(n, 4, rng);
    for (const ComplexMatrix& w : {zf_beamformer(s, budget), zf_water_filling_beamformer(s, budget)}) {
      const ComplexMatrix a = s.adjoint() * w;
      double worst = 0.0;
      for (Index m = 0; m < 4; ++m) {
        for (Index i = 0; i < 4; ++i) {
          if (i != m) worst = std::max(worst, std::norm(a(m, i)));
        }
      }
      CHECK(worst < 1e-9);
      CHECK(transmit_power(w) == Approx(budget.power));
      CHECK(transmit_power(w) <= budget.power);
    }
    // Water-filling is the best power split over the ZF directions.
    CHECK(sum_rate(s, zf_water_filling_beamformer(s, budget)) >= sum_rate(s, zf_beamformer(s, budget)) - 1e-12);
    // Its powers are water_filling's over the noise levels sigma^2 |d_m|^2 of the ZF directions
    // d_m, the columns of the pseudo-inverse of S^H (computed here by a rank-revealing QR).
    const ComplexMatrix directions = s.adjoint().completeOrthogonalDecomposition().pseudoInverse();
    Vector<double> noise_levels(4);
    for (Index m = 0; m < 4; ++m) noise_levels[m] = budget.noise_variance * directions.col(m).squaredNorm();
    const Vector<double> powers = water_filling(noise_levels, budget.power);
    const ComplexMatrix wf = zf_water_filling_beamformer(s, budget);
    for (Index m = 0; m < 4; ++m) {
      CHECK(wf.col(m).squaredNorm() == Approx(powers[m]).margin(1e-12));
      if (powers[m] > 0) CHECK(std::abs(wf.col(m).dot(directions.col(m))) == Approx(wf.col(m).norm() * directions.col(m).norm()));
    }
  }
}

TEST_CASE("water_filling fills to one level", "[mimo][baselines]") {
  Vector<double> noise(4);
  noise << 0.5, 3.0, 1.0, 10.0;
  const Vector<double> p = water_filling(noise, 4.0);
  CHECK(p.sum() == Approx(4.0));
  // Active users share the level (0.5 + 1 + 3 + 4) / 3 = 2.8333; the 3.0 and 10.0 channels stay off.
  CHECK(p[0] + 0.5 == Approx(p[2] + 1.0));
  CHECK(p[1] == 0.0);
  CHECK(p[3] == 0.0);
  CHECK(water_filling(noise, 1000.0).minCoeff() > 0.0);
  REQUIRE_INVALID(water_filling(noise, -1.0), "water_filling", "power");
  REQUIRE_INVALID(water_filling(Vector<double>(0), 1.0), "water_filling", "noise_levels must not be empty");
}

TEST_CASE("baselines reject bad input", "[mimo][baselines][errors]") {
  Rng rng(1);
  const LinkBudget budget = LinkBudget::from_snr_db(10.0);
  const ComplexMatrix wide = random_channel(2, 4, rng);
  REQUIRE_INVALID(zf_beamformer(wide, budget), "zf_beamformer", "needs N >= M");
  REQUIRE_INVALID(zf_water_filling_beamformer(wide, budget), "needs N >= M");
  CHECK(transmit_power(mmse_beamformer(wide, budget)) == Approx(budget.power));  // MMSE works for M > N
  ComplexMatrix dependent = random_channel(4, 2, rng);
  dependent.col(1) = dependent.col(0);
  REQUIRE_INVALID(zf_beamformer(dependent, budget), "singular");
  REQUIRE_INVALID(mrt_beamformer(wide, LinkBudget{-2.0, 1.0}), "LinkBudget", "power");
  ComplexMatrix nan_channel = wide;
  nan_channel(0, 0) = Complex(0.0, std::nan(""));
  REQUIRE_INVALID(mmse_beamformer(nan_channel, budget), "mmse_beamformer", "NaN");
}
