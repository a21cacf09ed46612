// Tests for kspin/tnco/network.hpp and scaled_number.hpp: validation messages and huge numbers.
#include "support/helpers.hpp"
#include "tnco/support.hpp"

#include "kspin/tnco/formats.hpp"
#include "kspin/tnco/scaled_number.hpp"

#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::tnco;

TEST_CASE("a network is validated with a message naming the fault", "[tnco][network]") {
  Network good;
  good.tensors = {{0, 1}, {1, 2}, {2, 0, 3}};
  good.dimensions = {2, 3, 4, 5};
  good.output = {3};
  REQUIRE_NOTHROW(validate(good));
  CHECK(index_multiplicity(good) == std::vector<Index>{2, 2, 2, 1});

  Network bad = good;
  bad.tensors.clear();
  REQUIRE_INVALID(validate(bad), "the network has no tensors");
  bad = good;
  bad.dimensions[1] = 0;
  REQUIRE_INVALID(validate(bad), "index 1 has dimension 0");
  bad = good;
  bad.tensors[2].push_back(9);
  REQUIRE_INVALID(validate(bad), "tensor 2 has index id 9 outside [0, 4)");
  bad = good;
  bad.tensors[0] = {0, 1, 0};
  REQUIRE_INVALID(validate(bad), "tensor 0 repeats index 0 (a trace");
  bad = good;
  bad.dimensions.push_back(2);
  REQUIRE_INVALID(validate(bad), "index 4 is on no tensor");
  bad = good;
  bad.output = {3, 3};
  REQUIRE_INVALID(validate(bad), "output repeats index 3");
  bad = good;
  bad.output = {7};
  REQUIRE_INVALID(validate(bad), "output index id 7 outside");
  bad = good;
  bad.index_names = {"a", "b", "c"};
  REQUIRE_INVALID(validate(bad), "index_names has 3 labels for 4 indices");
  bad.index_names = {"a", "b", "a", "d"};
  REQUIRE_INVALID(validate(bad, "file.json"), "file.json: index name 'a' is used twice");
}

TEST_CASE("random networks are connected, seeded and validated", "[tnco][network]") {
  Rng rng(8), again(8);
  const Network network = test::random_network(rng, 12, 6, 3, 2);
  REQUIRE_NOTHROW(validate(network));
  CHECK(network.tensor_count() == 12);
  CHECK(network.index_count() == 11 + 6 + 2);
  CHECK(network.output.size() == 2);
  CHECK(test::random_network(again, 12, 6, 3, 2).tensors == network.tensors);
  REQUIRE_INVALID(test::random_network(rng, 0, 0, 2), "random_network: tensors must be >= 1");
  REQUIRE_INVALID(test::random_network(rng, 3, 0, 1), "max_dimension must be >= 2");
  REQUIRE_INVALID(test::random_network(rng, 3, 0, 2, 4), "open_legs must lie in [0, tensors]");
}

TEST_CASE("scaled numbers add and multiply far beyond double's range", "[tnco][network]") {
  const ScaledNumber small(3.0);
  CHECK(small.to_double() == 3.0);
  CHECK((small * ScaledNumber(5.0)).to_double() == 15.0);
  CHECK((small + ScaledNumber(0.25)).to_double() == 3.25);
  CHECK(ScaledNumber().is_zero());
  CHECK((ScaledNumber() + small) == small);
  // sum_{t=1}^{20000} 2^t = 2^20001 - 2, about 10^6021: exact in log2 to double precision.
  ScaledNumber total;
  for (int t = 1; t <= 20000; ++t) total += ScaledNumber::power_of_two(t);
  CHECK(total.log2() == Approx(20001.0).epsilon(1e-15));
  CHECK(total.log10() == Approx(20001.0 * std::log10(2.0)).epsilon(1e-14));
  CHECK(ScaledNumber::from_log2(5000.25).log2() == Approx(5000.25).epsilon(1e-15));
  CHECK(ScaledNumber::power_of_two(3000) > ScaledNumber::power_of_two(2999));
  CHECK(ScaledNumber(1.0) < ScaledNumber(1.5));
  CHECK_FALSE(ScaledNumber(2.0) < ScaledNumber());
  CHECK(std::isinf(ScaledNumber::power_of_two(3000).to_double()));
  CHECK(std::isinf(ScaledNumber().log10()));
}
