// Tests of kspin/tnco/find_path.hpp: one call for every method, never worse than greedy, and the
// callbacks of search.hpp (on_begin, on_step, on_end) on every method.
#include "support/helpers.hpp"
#include "tnco/support.hpp"

#include "kspin/tnco/find_path.hpp"
#include "kspin/tnco/formats.hpp"

#include <catch2/catch.hpp>

#include <vector>

using namespace kspin;
using namespace kspin::tnco;

namespace {

Budget trial_budget(std::int64_t trials, std::uint64_t seed) {
  Budget budget;
  budget.trial_limit = trials;
  budget.time_limit_s = 1e9;
  budget.seed = seed;
  return budget;
}

// Records every hook call, holding the progress by value.
struct Recorder {
  std::vector<char> calls;  // 'b', 's', 'e' in the order of the calls
  std::vector<PathProgress> steps;
  SearchResult end;
  Index begin_tensors = -1;
  void on_begin(const Network& network) {
    calls.push_back('b');
    begin_tensors = network.tensor_count();
  }
  void on_step(const PathProgress& progress) {
    calls.push_back('s');
    steps.push_back(progress);
  }
  void on_end(const SearchResult& result) {
    calls.push_back('e');
    end = result;
  }
};

struct EndOnly {
  int calls = 0;
  ContractionCost cost;
  void on_end(const SearchResult& result) {
    ++calls;
    cost = result.cost;
  }
};

}  // namespace

TEST_CASE("find_path: every method returns a valid path, one result type, never worse than greedy", "[tnco][find_path]") {
  Rng rng(5);
  const Network network = test::random_network(rng, 9, 6, 3, 2);
  const ContractionCost greedy = contraction_cost(network, greedy_path(network));
  const ContractionCost optimum = contraction_cost(network, optimal_path(network));
  for (const Method method : {Method::greedy, Method::random_greedy, Method::optimal, Method::kspin, Method::partition,
                              Method::automatic}) {
    INFO(to_string(method));
    const SearchResult result = find_path(network, method, trial_budget(3, 2));
    REQUIRE_NOTHROW(validate_ssa_path(network.tensor_count(), result.path));
    CHECK(result.cost.flops == contraction_cost(network, result.path).flops);
    CHECK_FALSE(better(greedy, result.cost, Objective::flops));
    CHECK_FALSE(better(result.cost, optimum, Objective::flops));
    CHECK(result.method == resolve_method(network, method));
    CHECK(parse_method(to_string(method)) == method);
  }
  CHECK(find_path(network, Method::automatic, trial_budget(1, 1)).method == Method::optimal);  // 9 tensors
  CHECK(resolve_method(tensor_train(6000), Method::automatic) == Method::greedy);
  CHECK(resolve_method(tensor_train(200), Method::automatic) == Method::partition);
  const SearchResult width = find_path(network, Method::optimal, trial_budget(1, 1), Objective::width);
  CHECK(width.cost.log2_width <= optimum.log2_width);
  REQUIRE_INVALID(parse_method("best"), "method must be greedy, random-greedy, optimal, kspin, partition or auto, got 'best'");
}

TEST_CASE("find_path: a partition search cut short by its time limit still returns greedy's optimum of a train",
          "[tnco][find_path]") {
  // Before the greedy floor, --method auto on a 1000-core train with 0.2 s gave log10 F 303.67
  // against greedy's optimum 301.33: the partition search's first trial, cut short, was kept.
  const Network train = tensor_train(1000);
  const ContractionCost greedy = contraction_cost(train, greedy_path(train));
  Budget budget;
  budget.time_limit_s = 0.2;  // one partition trial on 1000 tensors takes seconds: this one is cut short
  for (const Method method : {Method::partition, Method::automatic}) {
    INFO(to_string(method));
    const SearchResult result = find_path(train, method, budget);
    CHECK(result.method == Method::partition);
    CHECK(result.cost.flops == greedy.flops);
  }
}

TEST_CASE("find_path and the searches call on_begin, on_step and on_end on every method", "[tnco][find_path][callbacks]") {
  Rng rng(8);
  const Network network = test::random_network(rng, 10, 8, 3, 1);
  for (const Method method : {Method::greedy, Method::random_greedy, Method::optimal, Method::kspin, Method::partition}) {
    INFO(to_string(method));
    Recorder recorder;
    EndOnly end_only;
    const SearchResult result = find_path(network, method, trial_budget(4, 3), recorder, end_only);
    REQUIRE(recorder.calls.size() >= 3);
    CHECK(recorder.calls.front() == 'b');
    CHECK(recorder.calls.back() == 'e');
    CHECK(std::count(recorder.calls.begin(), recorder.calls.end(), 'b') == 1);
    CHECK(std::count(recorder.calls.begin(), recorder.calls.end(), 'e') == 1);
    CHECK(recorder.begin_tensors == network.tensor_count());
    // The stored progress owns its cost: the last one is the result's.
    CHECK(recorder.steps.back().cost.flops == result.cost.flops);
    for (std::size_t k = 1; k < recorder.steps.size(); ++k)
      CHECK(better(recorder.steps[k].cost, recorder.steps[k - 1].cost, Objective::flops));
    CHECK(recorder.end.path.steps == result.path.steps);
    CHECK(end_only.calls == 1);
    CHECK(end_only.cost.flops == result.cost.flops);
  }
  // The searches called directly, too.
  EndOnly a, b, c;
  const SearchResult direct_greedy = random_greedy(network, {}, trial_budget(3, 1), Objective::flops, a);
  const SearchResult direct_partition = partition_search(network, {}, trial_budget(3, 1), Objective::flops, b).search;
  KSpinOrderParameters kspin;
  kspin.steps = 20;
  const SearchResult direct_kspin = kspin_order_search(network, kspin, trial_budget(2, 1), Objective::width, c);
  CHECK((a.calls == 1 && a.cost.flops == direct_greedy.cost.flops));
  CHECK((b.calls == 1 && b.cost.flops == direct_partition.cost.flops));
  CHECK((c.calls == 1 && c.cost.flops == direct_kspin.cost.flops));
}
