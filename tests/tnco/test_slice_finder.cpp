// Tests for kspin/tnco/slice_finder.hpp and find_plan (find_path.hpp): every plan meets its
// target (width, min_slices, outputs only when allowed) and needs each of its slices, more
// repeats never cost more, the same seed gives the same plan, slice_and_reconfigure's path still
// contracts the network to the right tensor, anneal_while_slicing's plans meet their target and
// beat a fixed tree's on a lattice, memory targets in bytes, and the impossible targets refused
// with their reason.
#include "support/helpers.hpp"
#include "tnco/support.hpp"

#include "kspin/tnco/contract.hpp"
#include "kspin/tnco/find_path.hpp"
#include "kspin/tnco/greedy.hpp"
#include "kspin/tnco/slice_finder.hpp"
#include "kspin/tnco/slicing.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace kspin;
using namespace kspin::tnco;

namespace {

// Whether `plan` meets `target` and every one of its slices is needed (unslicing any one of them
// breaks the target).
bool meets_minimally(const Network& network, const SlicedPlan& plan, const SliceTarget& target) {
  if (!meets_target(sliced_cost(network, plan), target)) return false;
  for (std::size_t k = 0; k < plan.sliced.size(); ++k) {
    SlicedPlan fewer = plan;
    fewer.sliced.erase(fewer.sliced.begin() + static_cast<std::ptrdiff_t>(k));
    if (meets_target(sliced_cost(network, fewer), target)) return false;
  }
  return true;
}

bool slices_an_output(const Network& network, const SlicedPlan& plan) {
  for (const Index i : plan.sliced)
    if (std::find(network.output.begin(), network.output.end(), i) != network.output.end()) return true;
  return false;
}

// The largest input tensor, in log2 elements.
double largest_input(const Network& network) {
  double largest = 0;
  const std::vector<double> w = log2_dimensions(network);
  for (const auto& tensor : network.tensors) {
    double size = 0;
    for (const Index i : tensor) size += w[static_cast<std::size_t>(i)];
    largest = std::max(largest, size);
  }
  return largest;
}

}  // namespace

TEST_CASE("memory targets in bytes and the dtypes", "[tnco][slicing]") {
  CHECK(bytes_per_element(Dtype::float32) == 4);
  CHECK(bytes_per_element(Dtype::float64) == 8);
  CHECK(bytes_per_element(Dtype::complex64) == 8);
  CHECK(bytes_per_element(Dtype::complex128) == 16);
  for (const Dtype dtype : {Dtype::float32, Dtype::float64, Dtype::complex64, Dtype::complex128})
    CHECK(parse_dtype(to_string(dtype)) == dtype);
  REQUIRE_INVALID(parse_dtype("half"), "dtype must be float32, float64, complex64 or complex128, got 'half'");
  CHECK(log2_width_for_memory(std::exp2(30), Dtype::complex64) == 27);    // 1 GiB of complex64
  CHECK(log2_width_for_memory(std::exp2(30), Dtype::float32) == 28);
  CHECK(log2_width_for_memory(1000, Dtype::complex128) == Approx(std::log2(62.0)));  // floor(1000 / 16)
  CHECK(log2_width_for_memory(16, Dtype::complex128) == 0);
  REQUIRE_INVALID(log2_width_for_memory(15, Dtype::complex128), "log2_width_for_memory", "hold one complex128 element");
  REQUIRE_INVALID(log2_width_for_memory(std::nan(""), Dtype::float32), "bytes must be finite");
}

TEST_CASE("impossible targets are refused with their reason", "[tnco][slicing]") {
  // A(a b) B(b c) C(c d), dimensions 2 3 4 5, output a d: the inputs are 6, 12 and 20 elements.
  const Network network = test::chain_of_three();
  const SsaPath path{{{0, 1}, {3, 2}}};
  Rng rng(1);
  const auto target = [](double width, std::int64_t min_slices, bool outputs) {
    SliceTarget t;
    t.max_log2_width = width;
    t.min_slices = min_slices;
    t.slice_outputs = outputs;
    return t;
  };
  REQUIRE_INVALID(check_slice_target(network, target(4, 1, false)), "input tensor 2 has log2 size 4.32",
                  "above the target width 4.0", "slicing shrinks the intermediates, not the inputs");
  // A(a b) B(b c), dimensions 4 2 4, output a c: inputs of 2^3, the output 2^4; width 3 only by
  // slicing an output index.
  Network open;
  open.tensors = {{0, 1}, {1, 2}};
  open.dimensions = {4, 2, 4};
  open.output = {0, 2};
  REQUIRE_INVALID(slice_path(open, SsaPath{{{0, 1}}}, target(3, 1, false), {}, rng), "slice_path",
                  "the output has log2 size 4.0", "above the target width 3.0", "only slicing output indices could meet it");
  const SlicedPlan blocks = slice_path(open, SsaPath{{{0, 1}}}, target(3, 1, true), {}, rng);
  CHECK(sliced_cost(open, blocks).log2_width() <= 3);
  CHECK(blocks.sliced.size() == 1);
  // Without the outputs, b and c give 12 slices at most.
  REQUIRE_INVALID(slice_and_reconfigure(network, path, target(10, 13, false), {}, rng), "slice_and_reconfigure",
                  "min_slices 13 is more than the 12 slices of every sliceable index together");
  CHECK_NOTHROW(check_slice_target(network, target(10, 12, false)));
  CHECK_NOTHROW(check_slice_target(network, target(10, 120, true)));
  REQUIRE_INVALID(check_slice_target(network, target(-1, 1, false)), "target: SliceTarget: max_log2_width must be >= 0");
  REQUIRE_INVALID(check_slice_target(network, target(10, 0, false)), "min_slices must be >= 1");
  SliceFinderParameters bad;
  bad.repeats = 0;
  REQUIRE_INVALID(slice_path(network, path, target(10, 2, false), bad, rng), "parameters: SliceFinderParameters: repeats must be >= 1");
  bad = {};
  bad.subtree_size = 2;
  REQUIRE_INVALID(slice_and_reconfigure(network, path, target(10, 2, false), bad, rng), "subtree_size must be 0 or lie in [3, 12]");
  REQUIRE_INVALID(slice_path(network, SsaPath{{{0, 1}}}, target(10, 2, false), {}, rng), "slice_path: path");
  Budget budget;
  budget.trial_limit = 2;
  REQUIRE_INVALID(find_plan(network, Method::random_greedy, budget, target(4, 1, false), {}, Objective::flops), "find_plan",
                  "input tensor 2");
}

TEST_CASE("slice_path meets every target with slices it needs, the cheapest of its repeats", "[tnco][slicing]") {
  Rng rng(77);
  for (int trial = 0; trial < 25; ++trial) {
    const Index tensors = 6 + static_cast<Index>(uniform_index(rng, 20));
    const Network network = test::random_network(rng, tensors, tensors / 2, 3, static_cast<Index>(uniform_index(rng, 3)));
    const SsaPath path = greedy_path(network);
    const double width = contraction_cost(network, path).log2_width;
    SliceTarget target;
    target.slice_outputs = rng.bernoulli(0.5);
    // Between the largest input (and the output unless it may be sliced) and the path's width.
    double low = largest_input(network);
    if (!target.slice_outputs) {
      double output = 0;
      for (const Index i : network.output) output += std::log2(static_cast<double>(network.dimensions[static_cast<std::size_t>(i)]));
      low = std::max(low, output);
    }
    target.max_log2_width = low + uniform01(rng) * std::max(0.0, width - low);
    target.min_slices = rng.bernoulli(0.3) ? 1 + static_cast<std::int64_t>(uniform_index(rng, 50)) : 1;
    INFO("trial " << trial << ": width " << width << ", target " << target.max_log2_width << ", min_slices " << target.min_slices);
    SliceFinderParameters one;
    one.repeats = 1;
    SliceFinderParameters eight;
    eight.repeats = 8;
    const std::uint64_t seed = 100 + static_cast<std::uint64_t>(trial);
    Rng a(seed), b(seed), c(seed);
    const SlicedPlan single = slice_path(network, path, target, one, a);
    const SlicedPlan best = slice_path(network, path, target, eight, b);
    CHECK(meets_minimally(network, single, target));
    CHECK(meets_minimally(network, best, target));
    CHECK((target.slice_outputs || !slices_an_output(network, best)));
    CHECK(best.path.steps == path.steps);  // slice_path keeps the path
    // The noise-free first run is among the eight: never more expensive.
    CHECK(sliced_cost(network, best).total_flops() <= sliced_cost(network, single).total_flops());
    CHECK(slice_path(network, path, target, eight, c).sliced == best.sliced);  // same seed, same plan
    // An inactive target slices nothing.
    CHECK(slice_path(network, path, SliceTarget{}, eight, a).sliced.empty());
  }
}

TEST_CASE("slice_and_reconfigure meets the target and its path still contracts the network", "[tnco][slicing]") {
  Rng rng(2026);
  for (int trial = 0; trial < 12; ++trial) {
    const Index tensors = 5 + static_cast<Index>(uniform_index(rng, 4));  // small enough to contract directly
    const Network network = test::random_network(rng, tensors, 3, 2, static_cast<Index>(uniform_index(rng, 2)));
    const SsaPath path = test::random_ssa_path(rng, tensors);  // a poor path: reconfiguration has work to do
    const ContractionCost unsliced = contraction_cost(network, path);
    SliceTarget target;
    target.max_log2_width = std::max({largest_input(network), static_cast<double>(network.output.size()), unsliced.log2_width - 2});
    target.min_slices = trial % 3 == 0 ? 4 : 1;
    Rng draw(static_cast<std::uint64_t>(trial));
    const SlicedPlan plan = slice_and_reconfigure(network, path, target, {}, draw);
    INFO("trial " << trial);
    CHECK(meets_target(sliced_cost(network, plan), target));
    CHECK_FALSE(slices_an_output(network, plan));
    const NetworkValues values = test::random_values(rng, network);
    CHECK(test::relative_difference(contract_along(network, values, plan.path), contract_directly(network, values)) < 1e-10);
    SliceFinderParameters none;
    none.subtree_size = 0;  // no reconfiguration: the path stays
    Rng again(static_cast<std::uint64_t>(trial));
    const SlicedPlan fixed = slice_and_reconfigure(network, path, target, none, again);
    CHECK(fixed.path.steps == path.steps);
    CHECK(meets_target(sliced_cost(network, fixed), target));
  }
}

TEST_CASE("anneal_while_slicing meets the target, its path contracts the network, the same seed the same plan",
          "[tnco][slicing]") {
  Rng rng(2027);
  for (int trial = 0; trial < 10; ++trial) {
    const Index tensors = 6 + static_cast<Index>(uniform_index(rng, 4));  // small enough to contract directly
    const Network network = test::random_network(rng, tensors, 3, 2, static_cast<Index>(uniform_index(rng, 2)));
    const SsaPath path = test::random_ssa_path(rng, tensors);
    SliceTarget target;
    target.max_log2_width =
        std::max({largest_input(network), static_cast<double>(network.output.size()), contraction_cost(network, path).log2_width - 3});
    target.min_slices = trial % 3 == 0 ? 4 : 1;
    SliceFinderParameters parameters;
    parameters.slicing_anneal.levels = 40;
    parameters.slicing_anneal.sweeps = 4;
    parameters.swap_slices = trial % 2 == 0;
    parameters.slice_every = 1 + trial % 3;
    INFO("trial " << trial);
    Rng a(static_cast<std::uint64_t>(trial)), b(static_cast<std::uint64_t>(trial));
    const SlicedPlan plan = anneal_while_slicing(network, path, target, parameters, a, [] { return false; });
    CHECK(meets_target(sliced_cost(network, plan), target));
    CHECK_FALSE(slices_an_output(network, plan));
    const NetworkValues values = test::random_values(rng, network);
    CHECK(test::relative_difference(contract_along(network, values, plan.path), contract_directly(network, values)) < 1e-10);
    const SlicedPlan again = anneal_while_slicing(network, path, target, parameters, b, [] { return false; });
    CHECK(again.path.steps == plan.path.steps);
    CHECK(again.sliced == plan.sliced);
    // Going on from the plan (find_plan's continuation): its target still met.
    Rng d(static_cast<std::uint64_t>(trial));
    const SlicedPlan onward = anneal_while_slicing(network, plan, target, parameters, d, [] { return false; });
    CHECK(meets_target(sliced_cost(network, onward), target));
    CHECK(test::relative_difference(contract_along(network, values, onward.path), contract_directly(network, values)) < 1e-10);
    // Stopped at once: no annealing, yet the finish meets the target.
    Rng c(static_cast<std::uint64_t>(trial));
    CHECK(meets_target(sliced_cost(network, anneal_while_slicing(network, path, target, parameters, c, [] { return true; })), target));
  }
  // Output slicing only where allowed.
  // A ring of 8 matrices (2 x 2), each with an open leg of 2: inputs of log2 3, the output of 8.
  Network open;
  for (Index t = 0; t < 8; ++t) open.tensors.push_back({t, (t + 1) % 8, 8 + t});
  open.dimensions.assign(16, 2);
  for (Index t = 0; t < 8; ++t) open.output.push_back(8 + t);
  SliceTarget outputs;
  outputs.max_log2_width = 3;
  REQUIRE_INVALID(anneal_while_slicing(open, greedy_path(open), outputs, {}, rng, [] { return false; }), "the output has log2 size");
  outputs.slice_outputs = true;
  CHECK(meets_target(sliced_cost(open, anneal_while_slicing(open, greedy_path(open), outputs, {}, rng, [] { return false; })), outputs));
  SliceFinderParameters bad;
  bad.slice_every = 0;
  REQUIRE_INVALID(bad.validate(), "slice_every must be >= 1");
  bad.slice_every = 1;
  bad.continuation_share = 1;
  REQUIRE_INVALID(bad.validate(), "continuation_share must lie in [0, 1)");
  // A start plan that slices an output index where the target does not allow it.
  REQUIRE_INVALID(anneal_while_slicing(open, SlicedPlan{greedy_path(open), {8}}, SliceTarget{.max_log2_width = 8}, {}, rng,
                                       [] { return false; }),
                  "is an output index");
}

TEST_CASE("anneal_while_slicing slices a grid network with fewer flops than slicing its greedy tree", "[tnco][slicing]") {
  // A 6 x 6 lattice of bond dimension 2 has a greedy tree of width about 8; sliced to width 4
  // the fixed tree must slice more than the tree that anneals while it slices. Deterministic:
  // fixed seeds, checked once to hold with a margin (the numbers in the INFO).
  Network grid;
  const Index side = 6;
  auto bond = [&](Index a, Index b) { return std::min(a, b) * side * side + std::max(a, b); };
  std::vector<Index> ids;
  for (Index r = 0; r < side; ++r)
    for (Index c = 0; c < side; ++c) {
      std::vector<Index> tensor;
      const Index v = r * side + c;
      for (const Index u : {r > 0 ? v - side : -1, r + 1 < side ? v + side : -1, c > 0 ? v - 1 : -1, c + 1 < side ? v + 1 : -1})
        if (u >= 0) tensor.push_back(bond(u, v));
      grid.tensors.push_back(tensor);
    }
  std::vector<Index> relabel(static_cast<std::size_t>(side * side * side * side), -1);
  for (auto& tensor : grid.tensors)
    for (Index& i : tensor) {
      if (relabel[static_cast<std::size_t>(i)] < 0) {
        relabel[static_cast<std::size_t>(i)] = static_cast<Index>(grid.dimensions.size());
        grid.dimensions.push_back(2);
      }
      i = relabel[static_cast<std::size_t>(i)];
    }
  const SsaPath path = greedy_path(grid);
  SliceTarget target;
  target.max_log2_width = 4;
  Rng a(1), b(1);
  const SlicedCost fixed = sliced_cost(grid, slice_and_reconfigure(grid, path, target, {}, a));
  const SlicedCost annealed = sliced_cost(grid, anneal_while_slicing(grid, path, target, {}, b, [] { return false; }));
  INFO("fixed tree: log10 F " << fixed.log10_flops() << ", annealed while slicing: " << annealed.log10_flops());
  CHECK(annealed.log2_width() <= 4 + 1e-9);
  CHECK(annealed.log10_flops() < fixed.log10_flops());
}

TEST_CASE("find_plan returns a plan within the target, or the unsliced search when there is none", "[tnco][slicing]") {
  Rng rng(9);
  const Network network = test::random_network(rng, 30, 25, 2, 2);
  Budget budget;
  budget.trial_limit = 8;
  budget.time_limit_s = 1e9;
  budget.seed = 4;
  const PlanResult free = find_plan(network, Method::random_greedy, budget, SliceTarget{}, {}, Objective::flops);
  CHECK(free.plan.sliced.empty());
  CHECK(free.plan.path.steps == free.search.path.steps);
  CHECK(free.cost.total_flops() == free.search.cost.flops);
  SliceTarget target;
  target.max_log2_width = std::max({largest_input(network), 2.0, free.cost.log2_width() - 3});  // 2 open legs of 2
  target.min_slices = 16;
  const PlanResult sliced = find_plan(network, Method::random_greedy, budget, target, {}, Objective::flops);
  CHECK(meets_target(sliced.cost, target));
  CHECK(sliced.cost.slice_count.value_or(0) >= 16);
  CHECK(sliced.cost.total_flops() == sliced_cost(network, sliced.plan).total_flops());
  CHECK(sliced.search.cost.flops == free.search.cost.flops);  // the same search
  // Never worse than slicing greedy's path the same way.
  Rng stream(mix_seed(budget.seed, 0x511ce));
  anneal_while_slicing(network, sliced.search.path, target, {}, stream, [] { return false; });
  const SlicedPlan greedy = slice_and_reconfigure(network, greedy_path(network), target, {}, stream);
  CHECK(sliced.cost.total_flops() <= sliced_cost(network, greedy).total_flops());
}

namespace {
// A width 4 below greedy's path (and at least the largest input), for find_plan to slice to.
SliceTarget four_below_greedy(const Network& network) {
  SliceTarget target;
  target.max_log2_width = std::max(largest_input(network), contraction_cost(network, greedy_path(network)).log2_width - 4);
  return target;
}
}  // namespace

TEST_CASE("find_plan stops its slicing walks at an interrupt: a plan within the target, status interrupted",
          "[tnco][slicing]") {
  Rng rng(14);
  const Network network = test::random_network(rng, 40, 30, 2, 1);
  const SliceTarget target = four_below_greedy(network);
  const Budget budget{.time_limit_s = 1e9, .seed = 5};  // only the interrupt ends it
  SliceFinderParameters endless;
  endless.slicing_anneal.levels = endless.continuation_anneal.levels = 100000000;  // hours, were they walked
  for (const Method method : {Method::random_greedy, Method::partition}) {
    request_interrupt();
    const Stopwatch clock;
    const PlanResult plan = find_plan(network, method, budget, target, endless, Objective::flops);
    const double seconds = clock.elapsed_s();
    clear_interrupt();
    CHECK(seconds < 30);  // one level of each walk, not 10^8
    CHECK(plan.search.status == Status::interrupted);
    CHECK(meets_target(plan.cost, target));
    CHECK(plan.cost.total_flops() == sliced_cost(network, plan.plan).total_flops());
  }
}

TEST_CASE("find_plan with the partition search shares its trials with sliced trials, the same plan on 1 and 2 threads",
          "[tnco][slicing]") {
  Rng rng(12);
  const Network network = test::random_network(rng, 24, 20, 2, 1);
  const SliceTarget target = four_below_greedy(network);
  Budget budget;
  budget.trial_limit = 6;
  budget.time_limit_s = 1e9;
  budget.seed = 3;
  // Shorter walks than the defaults' 4000 levels: what is checked here is how the budget is
  // shared and that threads do not change the plan, not how low the plan is.
  SliceFinderParameters finder;
  finder.slicing_anneal.levels = finder.continuation_anneal.levels = 250;
  const PlanResult one = find_plan(network, Method::partition, budget, target, finder, Objective::flops);
  budget.threads = 2;
  const PlanResult two = find_plan(network, Method::partition, budget, target, finder, Objective::flops);
  CHECK(one.sliced_trials == 4);  // sliced_trial_share (0.8) of the trial limit, rounded down
  CHECK(one.search.trials == 2);  // the rest
  CHECK(meets_target(one.cost, target));
  CHECK(one.cost.total_flops() == sliced_cost(network, one.plan).total_flops());
  CHECK(two.plan.path.steps == one.plan.path.steps);
  CHECK(two.plan.sliced == one.plan.sliced);
  CHECK(two.best_sliced_trial == one.best_sliced_trial);
  // Never worse than the search's own path sliced (the same stream as find_plan's).
  Rng stream(mix_seed(budget.seed, 0x511ce));
  const SlicedPlan searched = anneal_while_slicing(network, one.search.path, target, finder, stream, [] { return false; });
  CHECK(one.cost.total_flops() <= sliced_cost(network, searched).total_flops());
  SliceFinderParameters none = finder;
  none.sliced_trial_share = 0;
  budget.threads = 1;
  const PlanResult alone = find_plan(network, Method::partition, budget, target, none, Objective::flops);
  CHECK(alone.search.trials == 6);
  CHECK(alone.sliced_trials == 0);
  CHECK(alone.best_sliced_trial == -1);
  none.sliced_trial_share = 1;
  REQUIRE_INVALID(find_plan(network, Method::partition, budget, target, none, Objective::flops),
                  "finder: SliceFinderParameters: sliced_trial_share must lie in [0, 1)");
}

TEST_CASE("anneal_sliced_plan keeps the target and never raises the total", "[tnco][slicing]") {
  Rng rng(31);
  for (int trial = 0; trial < 8; ++trial) {
    const Network network = test::random_network(rng, 20 + static_cast<Index>(uniform_index(rng, 20)), 20, 2, 2);
    const SsaPath path = greedy_path(network);
    SliceTarget target;
    target.max_log2_width = std::max({largest_input(network), 2.0, contraction_cost(network, path).log2_width - 3});
    target.min_slices = trial % 2 == 0 ? 1 : 8;
    SliceFinderParameters parameters;
    parameters.anneal_rounds = 3;
    Rng draw(static_cast<std::uint64_t>(trial));
    const SlicedPlan start = slice_and_reconfigure(network, path, target, parameters, draw);
    const SlicedPlan annealed = anneal_sliced_plan(network, start, target, parameters, draw);
    INFO("trial " << trial);
    CHECK(meets_target(sliced_cost(network, annealed), target));
    CHECK(sliced_cost(network, annealed).total_flops() <= sliced_cost(network, start).total_flops());
    for (const Index i : annealed.sliced) CHECK(std::find(start.sliced.begin(), start.sliced.end(), i) != start.sliced.end());
  }
  SliceTarget tight;
  tight.max_log2_width = 1;
  const Network network = test::random_network(rng, 10, 5, 2, 0);
  REQUIRE_INVALID(anneal_sliced_plan(network, {greedy_path(network), {}}, tight, {}, rng), "the plan does not meet the target");
}
