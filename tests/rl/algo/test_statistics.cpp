// Tests for kspin/rl/algo/statistics.hpp: summaries of final returns over seeds.
#include "support/helpers.hpp"

#include <kspin/rl/rl.hpp>

#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::rl;

TEST_CASE("summaries match values computed by hand", "[rl][statistics]") {
  const std::vector<double> values{4, -2, 10, 0, 3, 1, 100, -50};
  const SampleSummary s = summarize(values, 1);
  CHECK(s.count == 8);
  CHECK(s.mean == Approx(8.25));
  double squares = 0;
  for (double v : values) squares += (v - 8.25) * (v - 8.25);
  CHECK(s.variance == Approx(squares / 7));
  CHECK(s.std == Approx(std::sqrt(squares / 7)));
  // sorted: -50 -2 0 1 3 4 10 100; drop 2 from each end: 0 1 3 4
  CHECK(s.iqm == Approx(2.0));
  CHECK(interquartile_mean({5.0}) == 5.0);
  CHECK(interquartile_mean({1, 2, 3}) == Approx(2.0));        // n < 4: the plain mean
  CHECK(interquartile_mean({1, 2, 3, 1000, -1000}) == Approx(2.0));  // drops 1 from each end
}

TEST_CASE("the bootstrap interval is seeded, brackets the mean and narrows with more seeds", "[rl][statistics]") {
  Rng rng(5);
  std::vector<double> few, many;
  for (int i = 0; i < 10; ++i) few.push_back(standard_normal(rng));
  for (int i = 0; i < 400; ++i) many.push_back(standard_normal(rng));
  const SampleSummary a = summarize(few, 3), b = summarize(few, 3), c = summarize(few, 4);
  CHECK(a.ci95_low == b.ci95_low);
  CHECK(a.ci95_high == b.ci95_high);
  CHECK(a.ci95_low != c.ci95_low);
  CHECK(a.ci95_low < a.mean);
  CHECK(a.mean < a.ci95_high);
  const SampleSummary m = summarize(many, 3);
  CHECK(m.ci95_high - m.ci95_low < a.ci95_high - a.ci95_low);
  // about 2 * 1.96 / sqrt(n) wide for unit-variance data
  CHECK((m.ci95_high - m.ci95_low) == Approx(2 * 1.96 * m.std / std::sqrt(400.0)).epsilon(0.15));
  const SampleSummary one = summarize({-3.0}, 1);
  CHECK(one.std == 0);
  CHECK(one.ci95_low == -3.0);
  CHECK(one.ci95_high == -3.0);
}

TEST_CASE("variance reduction compares variances; bad input is refused", "[rl][statistics]") {
  const SampleSummary base = summarize({0, 2, 4, 6}, 1), treated = summarize({1, 2, 3, 4}, 1);
  CHECK(variance_reduction_percent(base, treated) == Approx(100.0 * (1.0 - treated.variance / base.variance)));
  CHECK(variance_reduction_percent(base, treated) == Approx(75.0));
  CHECK(std::isnan(variance_reduction_percent(summarize({1, 1}, 1), treated)));
  REQUIRE_INVALID(summarize({}, 1), "summarize", "empty");
  REQUIRE_INVALID(summarize({1.0, std::nan("")}, 1), "summarize", "NaN");
  REQUIRE_INVALID(bootstrap_ci95({1.0}, 1, 1), "resamples");
}
