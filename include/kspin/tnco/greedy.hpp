// kspin/tnco/greedy.hpp - the greedy contraction order (opt_einsum's rule) and its randomized
// form (cotengra's random-greedy): at each step contract the pair of connected tensors with the
// smallest score
//     score(a, b) = size(a b) / costmod - costmod * (size(a) + size(b))
// where a b is the result (cotengra's form). costmod = 1 and no noise is opt_einsum's "memory
// removed" rule, with its tie order (the pair whose larger SSA id is smallest first); where many
// pairs tie, as on networks whose dimensions are all 2, the order of the candidates still can
// make the two differ. With a
// temperature T > 0 the pair minimizes sign(score) ln(1 + |score|) - T * g with g a fresh Gumbel
// variate per candidate: a Boltzmann choice among the good pairs, as cotengra does (its key is
// sign(score) ln|score|; the ln(1 + .) here keeps the key monotone in the score). Sizes are
// handled in log space, so trains of 20000 cores do not overflow. Disconnected parts are joined
// at the end by outer products, smallest tensors first.
#pragma once

#include "kspin/core/random.hpp"
#include "kspin/tnco/common.hpp"
#include "kspin/tnco/cost.hpp"
#include "kspin/tnco/network.hpp"
#include "kspin/tnco/path.hpp"
#include "kspin/tnco/search.hpp"

#include <cmath>
#include <cstdint>
#include <functional>
#include <queue>
#include <tuple>
#include <vector>

namespace kspin::tnco {

struct GreedyParameters {
  double costmod = 1.0;      // the score's costmod; 1 = opt_einsum (finite, > 0)
  double temperature = 0.0;  // Gumbel noise scale on the score's signed log; 0 = deterministic (>= 0)

  void validate() const {
    constexpr const char* where = "GreedyParameters";
    detail::require(std::isfinite(costmod) && costmod > 0, where, "costmod must be finite and > 0");
    detail::require(std::isfinite(temperature) && temperature >= 0, where, "temperature must be finite and >= 0");
  }
};

namespace detail {

// sign(score) ln(1 + |score|) for score = 2^l12 - costmod (2^l1 + 2^l2), computed without
// overflow for any log2 sizes.
inline double greedy_key(double log2_result, double log2_a, double log2_b, double costmod) {
  const double top = std::max(log2_result, std::max(log2_a, log2_b));
  if (top < 1000) {
    const double score = std::exp2(log2_result) / costmod - costmod * (std::exp2(log2_a) + std::exp2(log2_b));
    return score >= 0 ? std::log1p(score) : -std::log1p(-score);
  }
  // score = 2^top * scaled; ln(1 + |score|) = ln|score| to double precision at this size.
  const double scaled = std::exp2(log2_result - top) / costmod - costmod * (std::exp2(log2_a - top) + std::exp2(log2_b - top));
  if (scaled == 0) return 0;
  const double log_abs = std::log(std::abs(scaled)) + top * 0.69314718055994530942;
  return scaled > 0 ? log_abs : -log_abs;
}

// The tensors that carry each index, kept current as tensors are contracted.
class CarrierLists {
 public:
  explicit CarrierLists(const Network& network) : carriers_(network.dimensions.size()) {
    for (Index t = 0; t < network.tensor_count(); ++t)
      for (const Index i : network.tensors[static_cast<std::size_t>(t)]) carriers_[static_cast<std::size_t>(i)].push_back(t);
  }
  const std::vector<Index>& of(Index index) const { return carriers_[static_cast<std::size_t>(index)]; }
  // a and b became `result`, which carries `kept`.
  void replace(Index a, Index b, Index result, const std::vector<Index>& union_indices, const std::vector<Index>& kept) {
    for (const Index i : union_indices) {
      std::vector<Index>& list = carriers_[static_cast<std::size_t>(i)];
      std::erase_if(list, [&](Index t) { return t == a || t == b; });
    }
    for (const Index i : kept) carriers_[static_cast<std::size_t>(i)].push_back(result);
  }

 private:
  std::vector<std::vector<Index>> carriers_;
};


// greedy_path with the Gumbel noise drawn from `rng` itself.
inline SsaPath greedy_path_with_noise(const Network& network, const GreedyParameters& parameters, Rng& rng) {
  validate(network);
  parameters.validate();
  const Index n = network.tensor_count();
  detail::ContractionState state(network);
  detail::CarrierLists carriers(network);
  // (key, a, b) in a min-heap; entries of contracted tensors are skipped when popped.
  using Candidate = std::tuple<double, Index, Index>;
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<>> heap;
  std::vector<Index> last_seen(static_cast<std::size_t>(2 * n), -1);
  auto push_pair = [&](Index a, Index b) {
    const detail::ContractionState::PairSizes sizes = state.pair_sizes(a, b);
    double key = detail::greedy_key(sizes.log2_result, state.log2_size(a), state.log2_size(b), parameters.costmod);
    if (parameters.temperature > 0) {
      const double u = uniform01(rng);
      key -= parameters.temperature * -std::log(-std::log(u > 0 ? u : 0x1p-60));
    }
    // Ties go to the pair whose larger SSA id is smallest, then the smaller id: opt_einsum's order.
    heap.emplace(key, std::max(a, b), std::min(a, b));
  };
  // Every neighbour of `a` (once), paired with a; `only_larger` avoids pushing a pair twice at the start.
  auto push_neighbours = [&](Index a, bool only_larger) {
    for (const Index i : state.indices(a))
      for (const Index b : carriers.of(i)) {
        if (b == a || last_seen[static_cast<std::size_t>(b)] == a || (only_larger && b < a)) continue;
        last_seen[static_cast<std::size_t>(b)] = a;
        push_pair(a, b);
      }
  };
  for (Index a = 0; a < n; ++a) push_neighbours(a, true);

  SsaPath path;
  path.steps.reserve(static_cast<std::size_t>(n > 0 ? n - 1 : 0));
  std::vector<Index> union_indices;
  while (!heap.empty()) {
    const auto [key, b, a] = heap.top();  // a < b
    heap.pop();
    if (!state.alive(a) || !state.alive(b)) continue;
    union_indices.clear();
    state.visit_union(a, b, [&](Index i, Index) { union_indices.push_back(i); });
    const Index result = state.contract(a, b);
    carriers.replace(a, b, result, union_indices, state.indices(result));
    path.steps.push_back({a, b});
    push_neighbours(result, false);
  }
  // Disconnected parts: outer products of the two smallest live tensors until one is left.
  using Sized = std::pair<double, Index>;
  std::priority_queue<Sized, std::vector<Sized>, std::greater<>> rest;
  for (Index id = 0; id < state.id_count(); ++id)
    if (state.alive(id)) rest.emplace(state.log2_size(id), id);
  while (rest.size() > 1) {
    const Index a = rest.top().second;
    rest.pop();
    const Index b = rest.top().second;
    rest.pop();
    const Index result = state.contract(a, b);
    path.steps.push_back({a, b});
    rest.emplace(state.log2_size(result), result);
  }
  return path;
}
}  // namespace detail

// A complete greedy SSA path for `network` (validated). With temperature > 0 the Gumbel noise of
// the pair keys comes from a stream seeded by one draw of `rng` (so rng advances by exactly one
// number, however many pairs greedy scores); the path depends on rng's state and nothing else.
inline SsaPath greedy_path(const Network& network, const GreedyParameters& parameters, Rng& rng) {
  Rng noise(rng());
  return detail::greedy_path_with_noise(network, parameters, noise);
}

// The deterministic form: opt_einsum's rule by default; with temperature > 0 the noise of Rng(0).
inline SsaPath greedy_path(const Network& network, const GreedyParameters& parameters = {}) {
  Rng noise(0);
  return detail::greedy_path_with_noise(network, parameters, noise);
}

// Randomized greedy (cotengra's random-greedy): every trial draws costmod uniformly from
// [costmod_min, costmod_max] and the temperature log-uniformly from [temperature_min,
// temperature_max] (cotengra's default ranges) and runs greedy_path with them; trial 0 is the
// deterministic opt_einsum rule, so the result is never worse than greedy_path's.
struct RandomGreedyParameters {
  double costmod_min = 0.1;
  double costmod_max = 4.0;
  double temperature_min = 0.001;
  double temperature_max = 1.0;

  void validate() const {
    constexpr const char* where = "RandomGreedyParameters";
    detail::require(std::isfinite(costmod_min) && costmod_min > 0, where, "costmod_min must be finite and > 0");
    detail::require(std::isfinite(costmod_max) && costmod_max >= costmod_min, where,
                    "costmod_max must be finite and >= costmod_min");
    detail::require(std::isfinite(temperature_min) && temperature_min > 0, where,
                    "temperature_min must be finite and > 0");
    detail::require(std::isfinite(temperature_max) && temperature_max >= temperature_min, where,
                    "temperature_max must be finite and >= temperature_min");
  }

  // The greedy settings of one trial.
  GreedyParameters draw(Rng& rng) const {
    GreedyParameters drawn;
    drawn.costmod = costmod_min + (costmod_max - costmod_min) * uniform01(rng);
    drawn.temperature = temperature_min * std::pow(temperature_max / temperature_min, uniform01(rng));
    return drawn;
  }
};

// The anytime randomized greedy search under `objective`; callbacks as in search.hpp.
template <class... Callbacks>
SearchResult random_greedy(const Network& network, const RandomGreedyParameters& parameters, const Budget& budget,
                           Objective objective, Callbacks&&... callbacks) {
  static_assert(detail::check_path_callbacks<Callbacks...>());
  validate(network);
  parameters.validate();
  detail::begin_all(network, callbacks...);
  SearchResult result = detail::run_trials(
      network, budget, objective,
      [&](std::int64_t trial, Rng& rng, auto&&) {
        if (trial == 0) return greedy_path(network);
        const GreedyParameters drawn = parameters.draw(rng);
        return greedy_path(network, drawn, rng);
      },
      callbacks...);
  result.method = Method::random_greedy;
  detail::end_all(result, callbacks...);
  return result;
}

}  // namespace kspin::tnco
