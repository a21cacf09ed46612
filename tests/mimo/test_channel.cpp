#include "support/helpers.hpp"

#include <kspin/mimo/mimo.hpp>

using namespace kspin;
using namespace kspin::mimo;

TEST_CASE("SNR convention: P = 10^(SNR/10) with noise variance 1", "[mimo][channel]") {
  CHECK(LinkBudget::from_snr_db(10.0).power == Approx(10.0));
  CHECK(LinkBudget::from_snr_db(20.0).power == Approx(100.0));
  CHECK(LinkBudget::from_snr_db(0.0).noise_variance == 1.0);
  REQUIRE_INVALID(LinkBudget::from_snr_db(std::nan("")), "snr_db");
  REQUIRE_INVALID((LinkBudget{-1.0, 1.0}.validate()), "LinkBudget", "power");
  REQUIRE_INVALID((LinkBudget{1.0, 0.0}.validate()), "LinkBudget", "noise_variance");
}

TEST_CASE("random_channel draws seeded CN(0 1) entries", "[mimo][channel]") {
  Rng a(5), b(5);
  const ComplexMatrix s = random_channel(40, 50, a);
  CHECK(s == random_channel(40, 50, b));
  const double mean_power = s.squaredNorm() / static_cast<double>(s.size());
  CHECK(mean_power == Approx(1.0).margin(0.08));
  CHECK(std::abs(s.sum()) / static_cast<double>(s.size()) < 0.05);
  const double real_power = s.real().squaredNorm() / static_cast<double>(s.size());
  CHECK(real_power == Approx(0.5).margin(0.05));  // circular: half the power in each part
  REQUIRE_INVALID(random_channel(0, 3, a), "random_channel", "antennas");
  REQUIRE_INVALID(random_channel(3, 0, a), "random_channel", "users");
  const ComplexMatrix w = random_beamformer(4, 3, 7.0, a);
  CHECK(w.squaredNorm() == Approx(7.0));
}

TEST_CASE("random_channel's stream is pinned", "[mimo][channel]") {
  // Printed once from the implementation (kspin::Rng(1), standard_normal, real then imaginary
  // part, column-major): a change of the generator or of the draw order fails here.
  Rng rng(1);
  const ComplexMatrix s = random_channel(2, 2, rng);
  const Complex expected[4] = {{-1.0926375465862184, -0.71675711978568601},
                               {0.67761841039601012, -0.19926960428851012},
                               {-1.3464265117287069, 1.5831913216137572},
                               {-0.79971292810422467, 0.73956645969000745}};
  for (Index i = 0; i < 4; ++i) {
    CHECK(std::abs(s(i).real() - expected[i].real()) <= 1e-15);
    CHECK(std::abs(s(i).imag() - expected[i].imag()) <= 1e-15);
  }
  // The same seed through random_beamformer: the same draws, rescaled to |W|^2 = P.
  Rng again(1);
  const ComplexMatrix w = random_beamformer(2, 2, 4.0, again);
  CHECK((w - s * (2.0 / s.norm())).norm() <= 1e-15);
}
