#include "support/helpers.hpp"

#include <kspin/mimo/mimo.hpp>

#include <cmath>

using namespace kspin;
using namespace kspin::mimo;

namespace {
// Eq. 24 and Eq. 23 term by term.
double literal_sum_rate(const ComplexMatrix& s, const ComplexMatrix& w, double noise) {
  double rate = 0.0;
  for (Index m = 0; m < s.cols(); ++m) {
    double interference = noise;
    for (Index i = 0; i < s.cols(); ++i) {
      if (i != m) interference += std::norm(s.col(m).dot(w.col(i)));  // dot = s_m^H w_i
    }
    rate += std::log2(1.0 + std::norm(s.col(m).dot(w.col(m))) / interference);
  }
  return rate;
}
}  // namespace

TEST_CASE("sum-rate and SINR equal Eq. 23-24 term by term", "[mimo][sum_rate]") {
  Rng rng(11);
  for (auto [n, m] : {std::pair<Index, Index>{4, 4}, {6, 3}, {3, 5}}) {
    const ComplexMatrix s = random_channel(n, m, rng);
    const ComplexMatrix w = random_beamformer(n, m, 10.0, rng);
    CHECK(sum_rate(s, w, 0.7) == Approx(literal_sum_rate(s, w, 0.7)).epsilon(1e-12));
    Vector<double> gamma(m);
    sinr(s, w, 1.0, gamma);
    CHECK((gamma.array() + 1.0).log2().sum() == Approx(sum_rate(s, w)).epsilon(1e-12));
  }
}

TEST_CASE("sum-rate gradient matches central differences (Wirtinger)", "[mimo][sum_rate]") {
  Rng rng(3);
  for (auto [n, m] : {std::pair<Index, Index>{4, 4}, {5, 3}, {2, 4}}) {
    const ComplexMatrix s = random_channel(n, m, rng);
    const ComplexMatrix w = random_beamformer(n, m, 20.0, rng);
    ComplexMatrix g(n, m);
    SumRateWorkspace work;
    const double value = sum_rate_with_gradient(s, w, 1.3, g, work);
    CHECK(value == Approx(sum_rate(s, w, 1.3)).epsilon(1e-13));
    const ComplexMatrix numeric =
        central_difference_gradient([&](const ComplexMatrix& x) { return sum_rate(s, x, 1.3); }, w, 1e-6);
    CHECK((g - numeric).norm() <= 1e-6 * (1.0 + numeric.norm()));
  }
}

TEST_CASE("sum-rate rejects bad sizes and NaN", "[mimo][sum_rate][errors]") {
  Rng rng(1);
  const ComplexMatrix s = random_channel(4, 3, rng);
  const ComplexMatrix w = random_beamformer(4, 3, 1.0, rng);
  REQUIRE_INVALID(sum_rate(s, ComplexMatrix::Ones(3, 3)), "sum_rate", "beamformer (W) must be N x M = 4 x 3");
  ComplexMatrix bad = s;
  bad(1, 1) = Complex(std::nan(""), 0.0);
  REQUIRE_INVALID(sum_rate(bad, w), "sum_rate", "channel (S) contains NaN or Inf");
  REQUIRE_INVALID(sum_rate(s, w, -1.0), "noise_variance");
  ComplexMatrix g(4, 2);
  SumRateWorkspace work;
  REQUIRE_INVALID(sum_rate_with_gradient(s, w, 1.0, g, work), "gradient must be N x M");
  Vector<double> gamma(2);
  REQUIRE_INVALID(sinr(s, w, 1.0, gamma), "sinr must have M = 3");
  REQUIRE_INVALID(sum_rate(ComplexMatrix(0, 0), ComplexMatrix(0, 0)), "channel (S) must be N x M");
}

TEST_CASE("sum_mse is the MMSE sum 1 / (1 + SINR)", "[mimo][sum_rate]") {
  Rng rng(2);
  const ComplexMatrix s = random_channel(3, 3, rng);
  const ComplexMatrix w = random_beamformer(3, 3, 5.0, rng);
  Vector<double> gamma(3);
  sinr(s, w, 1.0, gamma);
  SumRateWorkspace work;
  CHECK(sum_mse(s, w, 1.0, work) == Approx((1.0 / (1.0 + gamma.array())).sum()).epsilon(1e-12));
}
