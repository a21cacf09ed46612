// kspin/maxcut/search.hpp - combinatorial polish of a partition: greedy 1-flip local search and
// Breakout Local Search (Benlic & Hao 2013), both on CutState's O(degree) gain updates.
#pragma once

#include "kspin/core/random.hpp"
#include "kspin/maxcut/common.hpp"
#include "kspin/maxcut/cut.hpp"
#include "kspin/maxcut/dense_cut.hpp"
#include "kspin/maxcut/dense_integer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace kspin::maxcut {

// ---------------------------------------------------------------- gain indexes
// Finds a vertex of largest gain among the allowed ones. Two implementations: buckets for
// integer weights (O(1) updates and an amortized short walk from the top bucket), and a linear
// scan for real weights. Both are per-search scratch state (BucketGainIndex draws tie-breaks from
// its own Rng): one per search, never shared between threads.
class BucketGainIndex {
 public:
  static constexpr bool needs_updates = true;  // flips must report every changed gain
  // Every gain must be an integer with |gain| <= max_abs_gain.
  BucketGainIndex(const CutState& state, Index max_abs_gain, std::uint64_t seed)
      : offset_(max_abs_gain), next_(static_cast<std::size_t>(state.adjacency().vertex_count)),
        prev_(next_.size()), bucket_of_(next_.size()), head_(2 * static_cast<std::size_t>(max_abs_gain) + 1, -1),
        tail_(head_.size(), -1), rng_(seed) {
    for (Index v = 0; v < state.adjacency().vertex_count; ++v) insert(v, key(state.gain(v)));
  }

  void update(Index v, double /*old_gain*/, double new_gain) {
    const Index k = key(new_gain);
    if (k == bucket_of_[v]) return;
    remove(v);
    insert(v, k);
  }

  // The allowed vertex of largest gain (ties in bucket order, which is randomized), or -1.
  // `allowed(v, gain)` decides; the walk goes down the buckets from the top.
  template <class Allowed> Index best(Allowed&& allowed) {
    while (top_ >= 0 && head_[top_] < 0) --top_;
    for (Index k = top_; k >= 0; --k) {
      for (Index v = head_[k]; v >= 0; v = next_[v])
        if (allowed(v, static_cast<double>(k - offset_))) return v;
    }
    return -1;
  }
  // The largest gain of all (no restriction); requires a non-empty graph.
  double top_gain() {
    while (top_ >= 0 && head_[top_] < 0) --top_;
    return static_cast<double>(top_ - offset_);
  }
  Index top_vertex() {
    while (top_ >= 0 && head_[top_] < 0) --top_;
    return head_[top_];
  }

 private:
  Index key(double gain) const { return static_cast<Index>(std::lround(gain)) + offset_; }
  void insert(Index v, Index k) {
    bucket_of_[v] = k;
    // Head or tail at random: ties between equal gains are broken at random.
    if (head_[k] < 0) {
      head_[k] = tail_[k] = v;
      next_[v] = prev_[v] = -1;
    } else if ((rng_() >> 63) != 0) {
      next_[v] = head_[k];
      prev_[v] = -1;
      prev_[head_[k]] = v;
      head_[k] = v;
    } else {
      prev_[v] = tail_[k];
      next_[v] = -1;
      next_[tail_[k]] = v;
      tail_[k] = v;
    }
    top_ = std::max(top_, k);
  }
  void remove(Index v) {
    const Index k = bucket_of_[v];
    if (prev_[v] >= 0) next_[prev_[v]] = next_[v]; else head_[k] = next_[v];
    if (next_[v] >= 0) prev_[next_[v]] = prev_[v]; else tail_[k] = prev_[v];
  }

  Index offset_;
  std::vector<Index> next_, prev_, bucket_of_, head_, tail_;
  Index top_ = -1;
  Rng rng_;
};

// Reads the live gains of the state it indexes (a CutState or a DenseCutState; so it needs no
// updates): it must point to that state, not hold a copy, and the state must outlive it.
template <class State = CutState> class ScanGainIndex {
 public:
  static constexpr bool needs_updates = false;
  ScanGainIndex(const State& state, Index /*max_abs_gain*/, std::uint64_t /*seed*/) : state_(&state) {}
  void update(Index, double, double) {}
  template <class Allowed> Index best(Allowed&& allowed) {
    Index best_vertex = -1;
    double best_gain = -std::numeric_limits<double>::infinity();
    const std::vector<double>& gains = state_->gains();
    for (Index v = 0; v < static_cast<Index>(gains.size()); ++v)
      if (gains[v] > best_gain && allowed(v, gains[v])) {
        best_gain = gains[v];
        best_vertex = v;
      }
    return best_vertex;
  }
  double top_gain() { return state_->gains()[top_vertex()]; }
  Index top_vertex() {
    const std::vector<double>& gains = state_->gains();
    return static_cast<Index>(std::max_element(gains.begin(), gains.end()) - gains.begin());
  }

  // best(allowed) for the tabu rule of Breakout Local Search below,
  //     allowed(u, g) = tabu_until[u] <= iteration || g > aspiration || (non_improving && g <= tolerance),
  // the same vertex (the lowest index among the largest allowed gains), or -1 when none is
  // allowed. A first pass finds the largest allowed gain of each block of 64 vertices without
  // branches, two gains at a time with SSE2 where the target has it; then the first block that
  // holds the largest is searched for its first vertex. On the dense path the scan is most of a
  // move's cost (bench/README.md, "The dense search path").
  Index best_under_tabu(const double* tabu_until, double iteration, double aspiration, double tolerance,
                        bool non_improving) {
    const std::vector<double>& gains = state_->gains();
    const double* g = gains.data();
    const auto n = static_cast<Index>(gains.size());
    constexpr double none = -std::numeric_limits<double>::infinity();
    constexpr Index block = 64;
    // Gains are finite: g <= -inf allows nothing, so non_improving off is a threshold of -inf.
    const double low = non_improving ? tolerance : none;
    const auto allowed = [&](Index u) { return tabu_until[u] <= iteration || g[u] > aspiration || g[u] <= low; };
    // The largest allowed gain of [begin, end).
    const auto block_top = [&](Index begin, Index end) {
      double top = none;
      Index u = begin;
#if defined(__SSE2__)
      const __m128d vit = _mm_set1_pd(iteration), vasp = _mm_set1_pd(aspiration), vlow = _mm_set1_pd(low),
                    vnone = _mm_set1_pd(none);
      const auto key = [&](Index at) {
        const __m128d vg = _mm_loadu_pd(g + at);
        const __m128d mask = _mm_or_pd(
            _mm_or_pd(_mm_cmple_pd(_mm_loadu_pd(tabu_until + at), vit), _mm_cmpgt_pd(vg, vasp)), _mm_cmple_pd(vg, vlow));
        return _mm_or_pd(_mm_and_pd(mask, vg), _mm_andnot_pd(mask, vnone));
      };
      __m128d top0 = vnone, top1 = vnone;
      for (; u + 4 <= end; u += 4) {
        top0 = _mm_max_pd(top0, key(u));
        top1 = _mm_max_pd(top1, key(u + 2));
      }
      double lanes[2];
      _mm_storeu_pd(lanes, _mm_max_pd(top0, top1));
      top = std::max(lanes[0], lanes[1]);
#endif
      for (; u < end; ++u)
        if (allowed(u)) top = std::max(top, g[u]);
      return top;
    };
    block_tops_.resize(static_cast<std::size_t>((n + block - 1) / block));
    double top = none;
    for (std::size_t b = 0; b < block_tops_.size(); ++b) {
      const Index begin = static_cast<Index>(b) * block;
      block_tops_[b] = block_top(begin, std::min(n, begin + block));
      top = std::max(top, block_tops_[b]);
    }
    if (top == none) return -1;
    for (std::size_t b = 0; b < block_tops_.size(); ++b) {
      if (block_tops_[b] != top) continue;
      const Index begin = static_cast<Index>(b) * block;
      for (Index v = begin; v < std::min(n, begin + block); ++v)
        if (g[v] == top && allowed(v)) return v;
    }
    return -1;
  }

 private:
  const State* state_;
  std::vector<double> block_tops_;  // best_under_tabu's scratch
};

// The scan index of the integer dense path: the same choices as the generic scan (the lowest index
// among the largest allowed gains), made by the 8-lane kernels of dense_integer.hpp on the int32
// fields; tabu times are int32 too (Breakout Local Search keeps them relative to a base that it
// moves before they could overflow).
template <> class ScanGainIndex<DenseIntegerCutState> {
 public:
  static constexpr bool needs_updates = false;
  using tabu_time = std::int32_t;
  ScanGainIndex(const DenseIntegerCutState& state, Index /*max_abs_gain*/, std::uint64_t /*seed*/) : state_(&state) {}
  void update(Index, double, double) {}
  template <class Allowed> Index best(Allowed&& allowed) {
    Index best_vertex = -1;
    double best_gain = -std::numeric_limits<double>::infinity();
    for (Index v = 0; v < state_->adjacency().vertex_count; ++v) {
      const double gain = state_->gain(v);
      if (gain > best_gain && allowed(v, gain)) {
        best_gain = gain;
        best_vertex = v;
      }
    }
    return best_vertex;
  }
  double top_gain() { return state_->gain(top_vertex()); }
  Index top_vertex() {
    return state_->kernels().best(state_->fields(), state_->negative_masks(), nullptr, state_->adjacency().vertex_count,
                                  0, 0, 0);
  }
  // As ScanGainIndex<State>::best_under_tabu, on the gains in units of the weight scale s, with
  // the thresholds divided by s and rounded down (gains are integers: s g > a exactly when
  // g > floor(a / s), and s g <= t exactly when g <= floor(t / s)).
  Index best_under_tabu(const std::int32_t* tabu_until, std::int32_t iteration, double aspiration, double tolerance,
                        bool non_improving) {
    constexpr std::int32_t lowest = std::numeric_limits<std::int32_t>::min(), highest = std::numeric_limits<std::int32_t>::max();
    const auto scale = static_cast<double>(state_->adjacency().weight_scale);
    // A NaN threshold compares false, as in the generic scan: it aspirates nothing and allows no
    // gain as non-improving.
    const std::int32_t low = non_improving ? threshold(tolerance / scale, lowest) : lowest;
    return state_->kernels().best_under_tabu(state_->fields(), state_->negative_masks(), tabu_until,
                                             state_->adjacency().vertex_count, iteration,
                                             threshold(aspiration / scale, highest), low);
  }

 private:
  // floor(x) clamped to int32 (gains lie in (-2^30, 2^30), so the clamp changes no comparison);
  // `if_nan` for NaN.
  static std::int32_t threshold(double x, std::int32_t if_nan) {
    if (std::isnan(x)) return if_nan;
    if (x >= 2147483647.0) return std::numeric_limits<std::int32_t>::max();
    if (x < -2147483648.0) return std::numeric_limits<std::int32_t>::min();
    return static_cast<std::int32_t>(std::floor(x));
  }
  const DenseIntegerCutState* state_;
};

// Gain buckets need integer gains and one bucket per possible gain value: integer weights whose
// largest weighted degree is at most 2^22 (otherwise the linear scan is used).
// The dense path (DenseCutState) always scans: a flip there changes up to n gains, which a scan
// of n costs no more than.
inline bool use_gain_buckets(const Adjacency& adjacency) {
  return adjacency.integer_weights && adjacency.max_weighted_degree <= double(1 << 22);
}
inline bool use_gain_buckets(const DenseAdjacency&) { return false; }
inline bool use_gain_buckets(const DenseIntegerAdjacency&) { return false; }

// A flip must gain more than this to count as an improvement: 0 for integer weights, a relative
// tolerance for real weights so that rounding noise cannot make the search cycle.
template <class AnyAdjacency> double improvement_tolerance(const AnyAdjacency& adjacency) {
  return adjacency.integer_weights ? 0.5 : 1e-12 * std::max(1.0, adjacency.max_weighted_degree);
}

namespace detail {
// Flips v in `state`, telling `index` of every changed gain when it keeps its own copy of them.
template <class State, class GainIndex> void flip_indexed(State& state, GainIndex& index, Index v) {
  if constexpr (GainIndex::needs_updates)
    state.flip(v, [&](Index u, double old_gain, double new_gain) { index.update(u, old_gain, new_gain); });
  else
    state.flip(v);
}
}  // namespace detail

// ---------------------------------------------------------------- greedy 1-flip local search
// Steepest ascent: flips the vertex of largest positive gain until none is left (a 1-flip local
// optimum). Each flip costs O(degree) plus the gain-index update. Returns the number of flips.
template <class State> Index one_flip_local_search(State& state, std::uint64_t seed = 0) {
  const auto& adjacency = state.adjacency();
  const double tolerance = improvement_tolerance(adjacency);
  Index flips = 0;
  const auto run = [&](auto& index) {
    while (true) {
      const Index v = index.top_vertex();
      if (!(state.gain(v) > tolerance)) break;
      detail::flip_indexed(state, index, v);
      ++flips;
    }
  };
  if constexpr (std::is_same_v<State, CutState>) {
    if (use_gain_buckets(adjacency)) {
      BucketGainIndex index(state, static_cast<Index>(std::lround(adjacency.max_weighted_degree)), seed);
      run(index);
      return flips;
    }
  }
  ScanGainIndex<State> index(state, 0, seed);
  run(index);
  return flips;
}

// ---------------------------------------------------------------- Breakout Local Search
// Benlic & Hao, "Breakout local search for the max-cut problem", Eng. Appl. of AI 26 (2013).
// Descent to a 1-flip local optimum, then a perturbation of L moves whose kind adapts to the
// search history: directed (best non-tabu move, with aspiration), recency-based (the least
// recently moved vertex) or random; L grows when the search falls back into the same local
// optimum, and a strong random perturbation of Lmax moves follows T non-improving local optima.
// The defaults differ from the paper's in three places that the Gset benchmark favours (see
// bench/README.md): the descent respects the tabu list, each perturbation draws its tenure range
// from a log-uniform portfolio, and the largest tenure is 0.15 n. benlic_hao_2013() gives the
// paper's settings.
struct BreakoutParameters {
  double initial_jump_fraction = 0.01;     // L0 = max(1, round(fraction * n)), in (0, 1]
  double max_jump_fraction = 0.1;          // Lmax = max(L0, round(fraction * n), min(n, 10)), in (0, 1]
  Index stagnation_limit = 1000;           // T: local optima without a new best before a strong perturbation (>= 1)
  double min_directed_probability = 0.8;   // P0: directed perturbations have probability max(exp(-w/T), P0), in [0, 1]
  double recency_probability = 0.5;        // Q: recency-based (else random) for the other perturbations, in [0, 1]
  Index min_tabu_tenure = 3;               // a moved vertex stays tabu for uniform[min, max] moves (>= 0)
  double max_tabu_tenure_fraction = 0.15;  // max tenure = max(min, round(fraction * n)), in [0, 1] (paper: 0.1)
  // When > 0: each perturbation draws its own max tenure fraction log-uniformly from
  // [min_tenure_fraction, max_tabu_tenure_fraction], a portfolio of tenures (paper: 0, fixed).
  double min_tenure_fraction = 0.01;       // in [0, max_tabu_tenure_fraction]
  bool tabu_descent = true;                // the descent also skips tabu vertices, unless aspirated (paper: false)
  // ... on graphs with fewer vertices than this only (0: on none). On the 10000-20000-vertex
  // tori (G70-G81) the tabu descent cannot repair the perturbation's random flips and the search
  // stalls ~4% below its best (G81 in 20 s: 13578 with it, 13914 without); on G14 (800 vertices)
  // it diversifies. The threshold was chosen after those measurements (bench/README.md).
  Index tabu_descent_below_vertices = 10000;  // >= 0
  // ... and on graphs whose mean degree (2 m / n, of the kernel when reducing) is at least this
  // only. On the Gset tori (4-regular, +-1 weights) the descent without the tabu list was as good
  // or better at every size, 800 to 9000 vertices (60 s, seed 1: G33 1380 against 1374, G57 3476
  // against 3422, G62 4844 against 4754, G66 6320 against 6200), while on denser graphs the tabu
  // descent helped more often than not (G14, G39, G59, G64). Chosen after those measurements
  // (bench/README.md, "Whole Gset").
  double tabu_descent_min_mean_degree = 4.5;  // finite, >= 0

  // The dense path's defaults (MaxCutSolverParameters::dense_breakout): tenures up to 0.08 n.
  static BreakoutParameters dense_defaults() {
    BreakoutParameters p;
    p.max_tabu_tenure_fraction = 0.08;
    return p;
  }
  static BreakoutParameters benlic_hao_2013() {
    BreakoutParameters p;
    p.max_tabu_tenure_fraction = 0.1;
    p.min_tenure_fraction = 0;
    p.tabu_descent = false;
    return p;
  }

  void validate() const {
    constexpr const char* where = "BreakoutParameters";
    const auto fraction = [](double f) { return std::isfinite(f) && f > 0 && f <= 1; };
    detail::require(fraction(initial_jump_fraction), where, "initial_jump_fraction must lie in (0, 1]");
    detail::require(fraction(max_jump_fraction), where, "max_jump_fraction must lie in (0, 1]");
    detail::require(stagnation_limit >= 1, where, "stagnation_limit must be >= 1");
    detail::require(min_directed_probability >= 0 && min_directed_probability <= 1, where,
                    "min_directed_probability must lie in [0, 1]");
    detail::require(recency_probability >= 0 && recency_probability <= 1, where,
                    "recency_probability must lie in [0, 1]");
    detail::require(min_tabu_tenure >= 0 && min_tabu_tenure <= (std::int64_t(1) << 29), where,
                    "min_tabu_tenure must lie in [0, 2^29]");
    detail::require(std::isfinite(max_tabu_tenure_fraction) && max_tabu_tenure_fraction >= 0 &&
                        max_tabu_tenure_fraction <= 1,
                    where, "max_tabu_tenure_fraction must lie in [0, 1]");
    detail::require(std::isfinite(min_tenure_fraction) && min_tenure_fraction >= 0 &&
                        min_tenure_fraction <= max_tabu_tenure_fraction,
                    where, "min_tenure_fraction must lie in [0, max_tabu_tenure_fraction]");
    detail::require(tabu_descent_below_vertices >= 0, where, "tabu_descent_below_vertices must be >= 0");
    detail::require(std::isfinite(tabu_descent_min_mean_degree) && tabu_descent_min_mean_degree >= 0, where,
                    "tabu_descent_min_mean_degree must be finite and >= 0");
  }
  // Whether the descent respects the tabu list on a graph of n vertices and this mean degree.
  bool uses_tabu_descent(Index n, double mean_degree) const {
    return tabu_descent && n < tabu_descent_below_vertices && mean_degree >= tabu_descent_min_mean_degree;
  }
};

// When to stop a search: after `move_limit` flips (deterministic; 0 = no limit), after
// `stall_limit` local optima in a row without a new best of this search (0 = no limit), or when
// `should_stop()` says so (checked once per local optimum, e.g. a clock).
struct BreakoutLimits {
  std::int64_t move_limit = 0;
  std::int64_t stall_limit = 0;
};

struct BreakoutOutcome {
  Spins best_spins;
  double best_cut = -std::numeric_limits<double>::infinity();
  std::int64_t moves = 0;           // flips made
  std::int64_t local_optima = 0;    // descents completed
};

namespace detail {

// Least-recently-moved order: a doubly linked list, the front is the oldest move.
class RecencyList {
 public:
  explicit RecencyList(Index n) : next_(n), prev_(n) {
    for (Index v = 0; v < n; ++v) {
      prev_[v] = v - 1;
      next_[v] = v + 1 < n ? v + 1 : -1;
    }
    front_ = n > 0 ? 0 : -1;
    back_ = n - 1;
  }
  Index oldest() const { return front_; }
  void touch(Index v) {
    if (v == back_) return;
    if (prev_[v] >= 0) next_[prev_[v]] = next_[v]; else front_ = next_[v];
    prev_[next_[v]] = prev_[v];
    prev_[v] = back_;
    next_[v] = -1;
    next_[back_] = v;
    back_ = v;
  }

 private:
  std::vector<Index> next_, prev_;
  Index front_, back_;
};

// The move at which each vertex stops being tabu, in the type its gain index compares (doubles,
// exact below 2^53 moves, unless the index names a `tabu_time`). An integer type keeps the times
// relative to a base that moves forward (every time at least 2^29 moves old is set to 0) before
// `now` could pass half its range, so that a long search cannot overflow it.
template <class GainIndex> struct TabuTimeOf {
  using type = double;
};
template <class GainIndex>
  requires requires { typename GainIndex::tabu_time; }
struct TabuTimeOf<GainIndex> {
  using type = typename GainIndex::tabu_time;
};

template <class Time> class TabuList {
 public:
  explicit TabuList(Index n) : until_(static_cast<std::size_t>(n), Time{0}) {}
  // `iteration` in the list's time, moving the base first where needed.
  Time now(std::int64_t iteration) {
    if constexpr (std::is_integral_v<Time>) {
      constexpr std::int64_t rebase_after = std::int64_t(1) << 29;
      if (iteration - base_ >= 2 * rebase_after) {
        const std::int64_t shift = iteration - base_ - rebase_after;
        for (Time& t : until_) t = static_cast<Time>(std::max<std::int64_t>(0, std::int64_t(t) - shift));
        base_ += shift;
      }
    }
    return static_cast<Time>(iteration - base_);
  }
  // v stays tabu for `tenure` more moves (for an integer Time at most 2^29 of them, which
  // BreakoutParameters::validate bounds min_tabu_tenure by; the others are at most n).
  void forbid(Index v, std::int64_t iteration, std::int64_t tenure) {
    now(iteration);
    if constexpr (std::is_integral_v<Time>) tenure = std::min<std::int64_t>(tenure, std::int64_t(1) << 29);
    until_[v] = static_cast<Time>(iteration - base_ + tenure);
  }
  bool allows(Index u, std::int64_t iteration) const {
    if constexpr (std::is_integral_v<Time>) return std::int64_t(until_[u]) <= iteration - base_;
    else return until_[u] <= static_cast<Time>(iteration - base_);
  }
  const Time* data() const { return until_.data(); }

 private:
  std::vector<Time> until_;
  std::int64_t base_ = 0;
};

template <class State, class GainIndex, class ShouldStop, class OnImprovement>
void breakout_local_search(State& state, GainIndex& index, const BreakoutParameters& p, Rng& rng,
                           const BreakoutLimits& budget, ShouldStop& should_stop, OnImprovement& on_improvement,
                           BreakoutOutcome& out) {
  const auto& adjacency = state.adjacency();
  const Index n = adjacency.vertex_count;
  const double tolerance = improvement_tolerance(adjacency);
  const auto rounded = [&](double fraction) { return static_cast<Index>(std::llround(fraction * static_cast<double>(n))); };
  const Index jump_initial = std::max<Index>(1, rounded(p.initial_jump_fraction));
  // At least min(n, 10) moves, so that a strong perturbation of a small graph is not a single flip
  // that the next descent undoes.
  const Index jump_max = std::max({jump_initial, rounded(p.max_jump_fraction), std::min<Index>(n, 10)});
  Index tenure_max = std::max(p.min_tabu_tenure, rounded(p.max_tabu_tenure_fraction));
  // In the scan index's own type (doubles, or int32 on the integer dense path), so that it compares
  // them several at a time.
  using TabuTime = typename TabuTimeOf<GainIndex>::type;
  TabuList<TabuTime> tabu(n);
  constexpr bool scans_under_tabu = requires(GainIndex& i, const TabuTime* t) {
    i.best_under_tabu(t, TabuTime{}, 0.0, 0.0, true);
  };
  RecencyList recency(n);
  // Zobrist hash of the partition, to recognise a return to the previous local optimum.
  std::vector<std::uint64_t> zobrist(static_cast<std::size_t>(n));
  for (std::uint64_t& z : zobrist) z = rng();
  std::uint64_t hash = 0;
  for (Index v = 0; v < n; ++v)
    if (state.spin(v) < 0) hash ^= zobrist[v];

  std::int64_t& iteration = out.moves;
  const auto flip = [&](Index v) {
    flip_indexed(state, index, v);
    hash ^= zobrist[v];
    recency.touch(v);
    ++iteration;
  };
  const auto out_of_moves = [&] { return budget.move_limit > 0 && iteration >= budget.move_limit; };
  // With tabu_descent the climb may not move a tabu vertex either (unless it beats the best),
  // so that it cannot simply undo the perturbation.
  const bool tabu_descent = p.uses_tabu_descent(n, adjacency.mean_degree());
  const auto descend = [&] {
    while (!out_of_moves()) {
      Index v = -1;
      if (tabu_descent) {
        const double aspiration = out.best_cut - state.cut() + tolerance;
        if constexpr (scans_under_tabu) {
          v = index.best_under_tabu(tabu.data(), tabu.now(iteration), aspiration, tolerance, true);
        } else {
          v = index.best([&](Index u, double gain) {
            return !(gain > tolerance) || tabu.allows(u, iteration) || gain > aspiration;
          });
        }
      } else {
        v = index.top_vertex();
      }
      if (v < 0 || !(state.gain(v) > tolerance)) break;
      flip(v);
    }
  };

  Index jump = jump_initial;
  std::int64_t stagnation = 0;  // omega: local optima since the last new best
  std::int64_t stall = 0;       // the same, but not reset by strong perturbations
  std::uint64_t previous_hash = hash ^ 1;
  double previous_cut = std::numeric_limits<double>::quiet_NaN();
  // Keeps the partition if it beats the best so far; returns whether it did.
  const auto record_if_better = [&] {
    if (!(state.cut() > out.best_cut + tolerance)) return false;
    out.best_cut = state.cut();
    out.best_spins = state.spins();
    stagnation = 0;
    stall = 0;
    on_improvement(out.best_cut, state.spins());
    return true;
  };
  while (true) {
    descend();
    ++out.local_optima;
    if (!record_if_better()) {
      ++stagnation;
      ++stall;
    }
    if (out_of_moves() || (budget.stall_limit > 0 && stall >= budget.stall_limit) || should_stop()) break;
    // The jump magnitude L.
    const bool same_optimum = hash == previous_hash && state.cut() == previous_cut;
    previous_hash = hash;
    previous_cut = state.cut();
    bool strong = false;
    if (stagnation > p.stagnation_limit) {
      strong = true;
      stagnation = 0;
      jump = jump_max;
    } else if (same_optimum) {
      jump = std::min(jump + 1, jump_max);
    } else {
      jump = jump_initial;
    }
    // The perturbation kind.
    enum class Kind { directed, least_recent, random } kind = Kind::random;
    if (!strong) {
      const double directed_probability =
          std::max(std::exp(-static_cast<double>(stagnation) / static_cast<double>(p.stagnation_limit)),
                   p.min_directed_probability);
      if (rng.bernoulli(directed_probability)) kind = Kind::directed;
      else kind = rng.bernoulli(p.recency_probability) ? Kind::least_recent : Kind::random;
    }
    if (p.min_tenure_fraction > 0) {
      const double low = std::log(p.min_tenure_fraction), high = std::log(p.max_tabu_tenure_fraction);
      tenure_max = std::max(p.min_tabu_tenure, rounded(std::exp(low + (high - low) * rng.uniform01())));
    }
    for (Index move = 0; move < jump && !out_of_moves(); ++move) {
      Index v = -1;
      switch (kind) {
        case Kind::directed: {
          const double aspiration = out.best_cut - state.cut() + tolerance;
          if constexpr (scans_under_tabu) {
            v = index.best_under_tabu(tabu.data(), tabu.now(iteration), aspiration, tolerance, false);
          } else {
            v = index.best([&](Index u, double gain) {
              return tabu.allows(u, iteration) || gain > aspiration;
            });
          }
          if (v < 0) v = static_cast<Index>(rng.uniform_index(static_cast<std::uint64_t>(n)));
          break;
        }
        case Kind::least_recent: v = recency.oldest(); break;
        case Kind::random: v = static_cast<Index>(rng.uniform_index(static_cast<std::uint64_t>(n))); break;
      }
      flip(v);
      tabu.forbid(v, iteration, rng.uniform_int(p.min_tabu_tenure, tenure_max));
      record_if_better();  // a perturbation move may beat every local optimum so far
    }
  }
}

}  // namespace detail

// Runs Breakout Local Search from the partition in `state` (a CutState, or a DenseCutState for the
// dense path) until `budget.move_limit` flips or `should_stop()` (checked at every local optimum).
// `on_improvement(cut, spins)` sees each new best. The outcome holds the best partition; `state`
// ends wherever the search was. The same start, parameters and seed give the same search, flip by
// flip.
template <class State, class ShouldStop, class OnImprovement>
BreakoutOutcome breakout_local_search(State& state, const BreakoutParameters& parameters, std::uint64_t seed,
                                    const BreakoutLimits& budget, ShouldStop should_stop, OnImprovement on_improvement) {
  parameters.validate();
  detail::require(budget.move_limit >= 0, "breakout_local_search", "budget.move_limit must be >= 0");
  detail::require(budget.stall_limit >= 0, "breakout_local_search", "budget.stall_limit must be >= 0");
  Rng rng(seed);
  BreakoutOutcome out;
  const auto& adjacency = state.adjacency();
  if constexpr (std::is_same_v<State, CutState>) {
    if (use_gain_buckets(adjacency)) {
      BucketGainIndex index(state, static_cast<Index>(std::lround(adjacency.max_weighted_degree)), rng());
      detail::breakout_local_search(state, index, parameters, rng, budget, should_stop, on_improvement, out);
      return out;
    }
  }
  ScanGainIndex<State> index(state, 0, 0);
  detail::breakout_local_search(state, index, parameters, rng, budget, should_stop, on_improvement, out);
  return out;
}

}  // namespace kspin::maxcut
