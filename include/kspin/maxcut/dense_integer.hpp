// kspin/maxcut/dense_integer.hpp - the dense search path for integer weights (every QUBO
// benchmark: Beasley's, Palubeckis's, the Gset graphs): the weight matrix in the narrowest integer
// type that holds it, the vertex fields in 32-bit integers, and a flip and a tabu scan that run on
// 8 lanes at a time (AVX2 where the CPU has it, chosen at run time; kspin/core/cpu.hpp).
//
// Against dense_cut.hpp's float matrix and double gains: a QUBO's reduction has weights in
// [-100, 100] except at its extra vertex, so a row is n bytes instead of 4 n, and the fields and
// tabu times take 4 bytes instead of 8. The weights of a few vertices (the QUBO's extra vertex,
// whose weights are row sums) may not fit the narrow type: those are kept as whole 32-bit rows
// apart ("wide" vertices), and their columns of the narrow matrix hold zeros. bench/README.md
// ("The dense search path") measures both forms.
#pragma once

#include "kspin/core/cpu.hpp"
#include "kspin/maxcut/common.hpp"
#include "kspin/maxcut/cut.hpp"
#include "kspin/maxcut/graph_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <vector>

#if KSPIN_HAS_AVX2_DISPATCH
#include <immintrin.h>
#endif

namespace kspin::maxcut {

// W as a dense symmetric matrix of integers with a zero diagonal. Needs integer weights whose
// largest weighted degree (sum_j |w_ij|) is below 2^30, so that every field and twice every
// weight fit an int32.
struct DenseIntegerAdjacency {
  static constexpr bool integer_weights = true;
  static constexpr double max_supported_weighted_degree = double((1 << 30) - 1);
  // At most this many wide vertices; a graph that needs more for a type takes the next wider one.
  static constexpr Index max_wide_vertices = 16;

  Index vertex_count = 0;
  std::int64_t edge_count = 0;     // pairs with a nonzero weight
  double total_weight = 0;         // sum of w_ij over the edges
  double max_weighted_degree = 0;  // max_i sum_j |w_ij|
  int narrow_bytes = 1;            // 1, 2 or 4: the matrix is int8, int16 or int32
  // The matrix holds w_ij / weight_scale, the greatest common divisor of the weights (a QUBO's
  // reduction has even weights: Palubeckis's fit int8 only halved); fields, gains and the cut are
  // kept in these units and reported times weight_scale.
  std::int64_t weight_scale = 1;
  // n x n, row-major; the one of the three that narrow_bytes names is filled. Rows and columns of
  // the wide vertices are zero there.
  std::vector<std::int8_t> narrow8;
  std::vector<std::int16_t> narrow16;
  std::vector<std::int32_t> narrow32;
  std::vector<Index> wide_vertices;     // ascending
  std::vector<std::int32_t> wide_rows;  // wide_vertices.size() x n: the whole row of each wide vertex
  std::vector<Index> wide_slot;         // per vertex: its row in wide_rows, or -1
  std::vector<std::int64_t> weight_sum; // per vertex: sum_j w_ij / weight_scale

  double mean_degree() const {
    return vertex_count > 0 ? 2.0 * static_cast<double>(edge_count) / static_cast<double>(vertex_count) : 0.0;
  }
  // w_uv / weight_scale, as stored.
  std::int32_t scaled_weight(Index u, Index v) const {
    const auto n = static_cast<std::size_t>(vertex_count);
    if (wide_slot[u] >= 0) return wide_rows[static_cast<std::size_t>(wide_slot[u]) * n + static_cast<std::size_t>(v)];
    if (wide_slot[v] >= 0) return wide_rows[static_cast<std::size_t>(wide_slot[v]) * n + static_cast<std::size_t>(u)];
    const std::size_t at = static_cast<std::size_t>(u) * n + static_cast<std::size_t>(v);
    return narrow_bytes == 1 ? narrow8[at] : narrow_bytes == 2 ? narrow16[at] : narrow32[at];
  }
  double weight(Index u, Index v) const { return static_cast<double>(scaled_weight(u, v) * weight_scale); }
  std::size_t bytes() const {
    return narrow8.size() + narrow16.size() * 2 + narrow32.size() * 4 + wide_rows.size() * 4;
  }
};

// Whether make_dense_integer_adjacency accepts the graph: integer weights, weighted degrees at
// most 2^30 - 1.
inline bool dense_integer_eligible(const Graph& graph) {
  std::vector<double> degree(static_cast<std::size_t>(std::max<Index>(graph.vertex_count, 0)), 0.0);
  for (const WeightedEdge& e : graph.edges) {
    if (!(e.weight == std::round(e.weight)) || !(std::abs(e.weight) <= DenseIntegerAdjacency::max_supported_weighted_degree))
      return false;
    if (e.u < 0 || e.v < 0 || e.u >= graph.vertex_count || e.v >= graph.vertex_count) return false;
    degree[e.u] += std::abs(e.weight);
    degree[e.v] += std::abs(e.weight);
  }
  for (const double d : degree)
    if (d > DenseIntegerAdjacency::max_supported_weighted_degree) return false;
  return true;
}

namespace detail {

// The wide vertices that a matrix of entries at most `limit` in magnitude needs: a greedy cover of
// the edges with a larger weight (each such edge needs one wide end), largest count first, ties to
// the lowest id. Returns false when more than `max_wide` would be needed.
inline bool cover_large_weights(const Graph& graph, double limit, Index max_wide, std::vector<Index>& wide) {
  wide.clear();
  std::vector<std::size_t> large;
  for (std::size_t i = 0; i < graph.edges.size(); ++i)
    if (std::abs(graph.edges[i].weight) > limit) large.push_back(i);
  std::vector<char> is_wide(static_cast<std::size_t>(graph.vertex_count), 0);
  std::vector<std::int64_t> count(static_cast<std::size_t>(graph.vertex_count), 0);
  while (true) {
    std::fill(count.begin(), count.end(), 0);
    bool uncovered = false;
    for (const std::size_t i : large) {
      const WeightedEdge& e = graph.edges[i];
      if (is_wide[e.u] || is_wide[e.v]) continue;
      uncovered = true;
      ++count[e.u];
      ++count[e.v];
    }
    if (!uncovered) break;
    if (static_cast<Index>(wide.size()) >= max_wide) return false;
    const auto chosen = static_cast<Index>(std::max_element(count.begin(), count.end()) - count.begin());
    is_wide[chosen] = 1;
    wide.push_back(chosen);
  }
  std::sort(wide.begin(), wide.end());
  return true;
}

}  // namespace detail

// Validates the graph (as make_adjacency) and fills the matrix in the narrowest of int8, int16 and
// int32 that needs at most max_wide_vertices wide vertices. Throws std::invalid_argument when the
// graph is not dense_integer_eligible.
inline DenseIntegerAdjacency make_dense_integer_adjacency(const Graph& graph) {
  validate_graph(graph);
  detail::require(dense_integer_eligible(graph), "make_dense_integer_adjacency",
                  "needs integer weights whose weighted degrees are at most 2^30 - 1 (use make_dense_adjacency)");
  const Index n = graph.vertex_count;
  const auto cells = static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
  DenseIntegerAdjacency dense;
  dense.vertex_count = n;
  std::int64_t scale = 0;
  for (const WeightedEdge& e : graph.edges) scale = std::gcd(scale, static_cast<std::int64_t>(std::abs(e.weight)));
  dense.weight_scale = std::max<std::int64_t>(scale, 1);
  const auto limit = [&](double bound) { return bound * static_cast<double>(dense.weight_scale); };
  std::vector<Index> wide;
  if (detail::cover_large_weights(graph, limit(127), DenseIntegerAdjacency::max_wide_vertices, wide)) dense.narrow_bytes = 1;
  else if (detail::cover_large_weights(graph, limit(32767), DenseIntegerAdjacency::max_wide_vertices, wide)) dense.narrow_bytes = 2;
  else {
    wide.clear();
    dense.narrow_bytes = 4;
  }
  if (dense.narrow_bytes == 1) dense.narrow8.assign(cells, 0);
  else if (dense.narrow_bytes == 2) dense.narrow16.assign(cells, 0);
  else dense.narrow32.assign(cells, 0);
  dense.wide_vertices = wide;
  dense.wide_slot.assign(static_cast<std::size_t>(n), -1);
  for (std::size_t k = 0; k < wide.size(); ++k) dense.wide_slot[wide[k]] = static_cast<Index>(k);
  dense.wide_rows.assign(wide.size() * static_cast<std::size_t>(n), 0);
  dense.weight_sum.assign(static_cast<std::size_t>(n), 0);
  std::vector<double> degree(static_cast<std::size_t>(n), 0.0);
  const auto at = [n](Index u, Index v) { return static_cast<std::size_t>(u) * static_cast<std::size_t>(n) + static_cast<std::size_t>(v); };
  for (const WeightedEdge& e : graph.edges) {
    const auto w = static_cast<std::int32_t>(static_cast<std::int64_t>(e.weight) / dense.weight_scale);
    const Index su = dense.wide_slot[e.u], sv = dense.wide_slot[e.v];
    if (su >= 0) dense.wide_rows[at(su, e.v)] = w;
    if (sv >= 0) dense.wide_rows[at(sv, e.u)] = w;
    if (su < 0 && sv < 0) {
      if (dense.narrow_bytes == 1) dense.narrow8[at(e.u, e.v)] = dense.narrow8[at(e.v, e.u)] = static_cast<std::int8_t>(w);
      else if (dense.narrow_bytes == 2) dense.narrow16[at(e.u, e.v)] = dense.narrow16[at(e.v, e.u)] = static_cast<std::int16_t>(w);
      else dense.narrow32[at(e.u, e.v)] = dense.narrow32[at(e.v, e.u)] = w;
    }
    dense.total_weight += e.weight;
    dense.edge_count += w != 0 ? 1 : 0;
    dense.weight_sum[e.u] += w;
    dense.weight_sum[e.v] += w;
    degree[e.u] += std::abs(e.weight);
    degree[e.v] += std::abs(e.weight);
  }
  for (const double d : degree) dense.max_weighted_degree = std::max(dense.max_weighted_degree, d);
  return dense;
}

namespace detail::dense_kernels {

// field += ((row << shift) ^ negate) - negate, i.e. field += c row with c = +-1 or +-2 (shift 0 or
// 1, negate 0 or -1). The portable form is a plain loop for the compiler to vectorize.
template <class Weight>
void add_row_portable(std::int32_t* __restrict field, const Weight* __restrict row, Index n, int shift,
                      std::int32_t negate) {
  const std::int32_t factor = std::int32_t(1) << shift;
  for (Index u = 0; u < n; ++u) field[u] += ((static_cast<std::int32_t>(row[u]) * factor) ^ negate) - negate;
}

#if defined(__GNUC__) || defined(__clang__)
// Eight int32 lanes (two SSE2 operations each without AVX2), for the portable scan.
typedef std::int32_t i32x8 __attribute__((vector_size(32)));
#define KSPIN_DENSE_VECTOR_SCAN 1
#else
#define KSPIN_DENSE_VECTOR_SCAN 0
#endif

// The lowest vertex among those of largest key, where gain_u = (field_u ^ negative_u) - negative_u
// (negative_u = -1 where x_u = -1, else 0) and key_u = gain_u for an allowed vertex,
//     allowed(u) = tabu_u <= now || gain_u > aspiration || gain_u <= low      (WithTabu)
//     allowed(u) = true                                                        (otherwise);
// -1 when none is allowed. A first pass keeps the largest key of each block of 64 vertices without
// branches (`block_top(begin)`, 8 lanes at a time); then the first block that holds the overall
// largest is searched for its first vertex. Gains lie in (-2^30, 2^30), so INT32_MIN marks "not
// allowed".
template <bool WithTabu, class BlockTop>
KSPIN_ALWAYS_INLINE Index best_of_blocks(const std::int32_t* field, const std::int32_t* negative,
                                         const std::int32_t* tabu, Index n, std::int32_t now, std::int32_t aspiration,
                                         std::int32_t low, BlockTop&& block_top) {
  constexpr std::int32_t none = std::numeric_limits<std::int32_t>::min();
  constexpr Index block = 64;
  const auto gain_of = [&](Index u) { return (field[u] ^ negative[u]) - negative[u]; };
  const auto allowed = [&](Index u, std::int32_t gain) {
    if constexpr (WithTabu) return tabu[u] <= now || gain > aspiration || gain <= low;
    else return true;
  };
  std::int32_t best = none;
  Index best_begin = -1;
  Index begin = 0;
  for (; begin + block <= n; begin += block) {
    const std::int32_t top = block_top(begin);
    if (top > best) {
      best = top;
      best_begin = begin;
    }
  }
  for (Index u = begin; u < n; ++u) {
    const std::int32_t gain = gain_of(u);
    if (gain > best && allowed(u, gain)) {
      best = gain;
      best_begin = u;
    }
  }
  if (best == none) return -1;
  for (Index u = best_begin;; ++u) {
    const std::int32_t gain = gain_of(u);
    if (gain == best && allowed(u, gain)) return u;
  }
}

template <bool WithTabu>
Index best_portable(const std::int32_t* field, const std::int32_t* negative, const std::int32_t* tabu, Index n,
                    std::int32_t now, std::int32_t aspiration, std::int32_t low) {
  constexpr std::int32_t none = std::numeric_limits<std::int32_t>::min();
#if !KSPIN_DENSE_VECTOR_SCAN
  return best_of_blocks<WithTabu>(field, negative, tabu, n, now, aspiration, low, [&](Index begin) {
    std::int32_t top = none;
    for (Index u = begin; u < begin + 64; ++u) {
      const std::int32_t gain = (field[u] ^ negative[u]) - negative[u];
      const bool ok = !WithTabu || tabu[u] <= now || gain > aspiration || gain <= low;
      top = ok && gain > top ? gain : top;
    }
    return top;
  });
#else
  const i32x8 none_v = i32x8{} + none, now_v = i32x8{} + now, aspiration_v = i32x8{} + aspiration, low_v = i32x8{} + low;
  return best_of_blocks<WithTabu>(field, negative, tabu, n, now, aspiration, low, [&](Index begin) {
    i32x8 top = none_v;
    for (Index u = begin; u < begin + 64; u += 8) {
      i32x8 f, m;
      std::memcpy(&f, field + u, sizeof f);
      std::memcpy(&m, negative + u, sizeof m);
      const i32x8 gain = (f ^ m) - m;
      i32x8 key = gain;
      if constexpr (WithTabu) {
        i32x8 t;
        std::memcpy(&t, tabu + u, sizeof t);
        const i32x8 ok = (t <= now_v) | (gain > aspiration_v) | (gain <= low_v);
        key = (gain & ok) | (none_v & ~ok);
      }
      const i32x8 greater = key > top;
      top = (key & greater) | (top & ~greater);
    }
    std::int32_t block_top = top[0];
    for (int lane = 1; lane < 8; ++lane) block_top = top[lane] > block_top ? top[lane] : block_top;
    return block_top;
  });
#endif
}

#if KSPIN_HAS_AVX2_DISPATCH
// The AVX2 forms, in intrinsics (GCC 12 widens int8 vectors lane by lane otherwise).
template <class Weight> KSPIN_TARGET_AVX2 inline __m256i load_widened_avx2(const Weight* row) {
  if constexpr (sizeof(Weight) == 1)
    return _mm256_cvtepi8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(row)));
  else if constexpr (sizeof(Weight) == 2)
    return _mm256_cvtepi16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(row)));
  else
    return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(row));
}

template <class Weight>
KSPIN_TARGET_AVX2 void add_row_avx2(std::int32_t* __restrict field, const Weight* __restrict row, Index n, int shift,
                                    std::int32_t negate) {
  const __m256i flip_sign = _mm256_set1_epi32(negate);
  const __m128i count = _mm_cvtsi32_si128(shift);
  Index u = 0;
  for (; u + 16 <= n; u += 16) {
    const __m256i w0 = _mm256_sub_epi32(_mm256_xor_si256(_mm256_sll_epi32(load_widened_avx2(row + u), count), flip_sign), flip_sign);
    const __m256i w1 = _mm256_sub_epi32(_mm256_xor_si256(_mm256_sll_epi32(load_widened_avx2(row + u + 8), count), flip_sign), flip_sign);
    __m256i* f = reinterpret_cast<__m256i*>(field + u);
    _mm256_storeu_si256(f, _mm256_add_epi32(_mm256_loadu_si256(f), w0));
    _mm256_storeu_si256(f + 1, _mm256_add_epi32(_mm256_loadu_si256(f + 1), w1));
  }
  const std::int32_t factor = std::int32_t(1) << shift;
  for (; u < n; ++u) field[u] += ((static_cast<std::int32_t>(row[u]) * factor) ^ negate) - negate;
}

template <bool WithTabu>
KSPIN_TARGET_AVX2 Index best_avx2(const std::int32_t* field, const std::int32_t* negative, const std::int32_t* tabu,
                                  Index n, std::int32_t now, std::int32_t aspiration, std::int32_t low) {
  const __m256i none_v = _mm256_set1_epi32(std::numeric_limits<std::int32_t>::min());
  const __m256i after_v = _mm256_set1_epi32(now), aspiration_v = _mm256_set1_epi32(aspiration),
                above_low_v = _mm256_set1_epi32(low);
  return best_of_blocks<WithTabu>(field, negative, tabu, n, now, aspiration, low, [&](Index begin) KSPIN_TARGET_AVX2 {
    __m256i top0 = none_v, top1 = none_v;
    for (Index u = begin; u < begin + 64; u += 16) {
      __m256i key[2];
      for (int half = 0; half < 2; ++half) {
        const Index at = u + 8 * half;
        const __m256i m = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(negative + at));
        const __m256i gain =
            _mm256_sub_epi32(_mm256_xor_si256(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(field + at)), m), m);
        if constexpr (WithTabu) {
          // allowed = !(tabu > now) || gain > aspiration || !(gain > low)
          const __m256i still_tabu = _mm256_cmpgt_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(tabu + at)), after_v);
          const __m256i above_low = _mm256_cmpgt_epi32(gain, above_low_v);
          const __m256i forbidden = _mm256_andnot_si256(_mm256_cmpgt_epi32(gain, aspiration_v), _mm256_and_si256(still_tabu, above_low));
          key[half] = _mm256_blendv_epi8(gain, none_v, forbidden);
        } else {
          key[half] = gain;
        }
      }
      top0 = _mm256_max_epi32(top0, key[0]);
      top1 = _mm256_max_epi32(top1, key[1]);
    }
    __m256i top = _mm256_max_epi32(top0, top1);
    __m128i half = _mm_max_epi32(_mm256_castsi256_si128(top), _mm256_extracti128_si256(top, 1));
    half = _mm_max_epi32(half, _mm_shuffle_epi32(half, 0x4E));
    half = _mm_max_epi32(half, _mm_shuffle_epi32(half, 0xB1));
    return static_cast<std::int32_t>(_mm_cvtsi128_si32(half));
  });
}
#endif

// One level's compiled kernels.
struct Kernels {
  void (*add_row8)(std::int32_t*, const std::int8_t*, Index, int, std::int32_t);
  void (*add_row16)(std::int32_t*, const std::int16_t*, Index, int, std::int32_t);
  void (*add_row32)(std::int32_t*, const std::int32_t*, Index, int, std::int32_t);
  Index (*best_under_tabu)(const std::int32_t*, const std::int32_t*, const std::int32_t*, Index, std::int32_t,
                           std::int32_t, std::int32_t);
  Index (*best)(const std::int32_t*, const std::int32_t*, const std::int32_t*, Index, std::int32_t, std::int32_t,
                std::int32_t);
};

inline const Kernels& kernels(SimdLevel level) {
  static const Kernels portable{&add_row_portable<std::int8_t>, &add_row_portable<std::int16_t>,
                                &add_row_portable<std::int32_t>, &best_portable<true>, &best_portable<false>};
#if KSPIN_HAS_AVX2_DISPATCH
  static const Kernels avx2{&add_row_avx2<std::int8_t>, &add_row_avx2<std::int16_t>, &add_row_avx2<std::int32_t>,
                            &best_avx2<true>, &best_avx2<false>};
  if (level == SimdLevel::avx2 && cpu_supports(SimdLevel::avx2)) return avx2;
#endif
  (void)level;
  return portable;
}

}  // namespace detail::dense_kernels

// A partition on a DenseIntegerAdjacency, with CutState's interface: the field h_u = sum_j w_uj x_j
// of every vertex as an int32 (the gain of flipping u is x_u h_u), the cut as an exact int64.
// A flip adds -2 x_v times row v to the fields: one pass of 8 lanes at a time over n narrow
// weights, plus one entry per wide vertex. It points to its adjacency (which must outlive it) and
// shares it read-only between threads, as CutState does. `level` picks the compiled kernels
// (detected_simd_level() by default; a level the CPU lacks falls back to portable); both give the
// same fields, gains and choices.
class DenseIntegerCutState {
 public:
  explicit DenseIntegerCutState(const DenseIntegerAdjacency& adjacency, SimdLevel level = detected_simd_level())
      : adjacency_(&adjacency), kernels_(&detail::dense_kernels::kernels(level)),
        level_(cpu_supports(level) ? level : SimdLevel::portable) {
    const auto n = static_cast<std::size_t>(adjacency.vertex_count);
    spins_.assign(n, 1);
    negative_.assign(n, 0);
    field_.assign(n, 0);
    recompute();
  }

  // Replaces the partition; O(n^2).
  void assign(const Spins& spins) {
    detail::require_spins(spins, adjacency_->vertex_count, "DenseIntegerCutState::assign");
    spins_ = spins;
    for (std::size_t i = 0; i < spins.size(); ++i) negative_[i] = spins[i] < 0 ? -1 : 0;
    recompute();
  }

  // Recomputes every field and the cut from the spins: h = sum_j x_j W_j, and
  // 4 cut = sum_u (sum_j w_uj - x_u h_u) (every edge has two ends; the sum is exact in int64).
  void recompute() {
    const Index n = adjacency_->vertex_count;
    std::fill(field_.begin(), field_.end(), 0);
    for (Index j = 0; j < n; ++j) add_row(j, spins_[j] > 0 ? 0 : 1, 0);  // += x_j W_j
    std::int64_t four_cut = 0;
    for (Index u = 0; u < n; ++u) four_cut += adjacency_->weight_sum[u] - gain_int(u);
    cut_ = four_cut / 4;  // in units of weight_scale
  }

  // Flips x_v: the cut grows by gain(v), and h_u changes by -2 x_v(before) w_uv for every u
  // (w_vv = 0 leaves h_v, so gain_v = x_v h_v changes sign with x_v).
  void flip(Index v) {
    cut_ += gain_int(v);
    add_row(v, spins_[v] > 0 ? 1 : 0, 1);
    spins_[v] = static_cast<std::int8_t>(-spins_[v]);
    negative_[v] = ~negative_[v];
  }
  // As flip(v), then `on_gain_change(u, old_gain, new_gain)` for v and every u whose gain changed
  // (for a gain index that needs updates; the scan index of search.hpp does not).
  template <class OnGainChange> void flip(Index v, OnGainChange&& on_gain_change) {
    const Index n = adjacency_->vertex_count;
    std::vector<std::int32_t>& old = scratch_;
    old = field_;
    const std::int32_t old_negative_v = negative_[v];
    flip(v);
    const auto scale = static_cast<double>(adjacency_->weight_scale);
    on_gain_change(v, scale * static_cast<double>((old[v] ^ old_negative_v) - old_negative_v), gain(v));
    for (Index u = 0; u < n; ++u)
      if (u != v && old[u] != field_[u])
        on_gain_change(u, scale * static_cast<double>((old[u] ^ negative_[u]) - negative_[u]), gain(u));
  }

  double cut() const { return static_cast<double>(cut_ * adjacency_->weight_scale); }
  double gain(Index v) const { return static_cast<double>(std::int64_t(gain_int(v)) * adjacency_->weight_scale); }
  // The gain in units of weight_scale.
  std::int32_t gain_int(Index v) const { return (field_[v] ^ negative_[v]) - negative_[v]; }
  std::int8_t spin(Index v) const { return spins_[v]; }
  const Spins& spins() const { return spins_; }
  const DenseIntegerAdjacency& adjacency() const { return *adjacency_; }
  SimdLevel simd_level() const { return level_; }
  // For the scan index: the fields, the sign masks (-1 where x_u = -1) and the kernels.
  const std::int32_t* fields() const { return field_.data(); }
  const std::int32_t* negative_masks() const { return negative_.data(); }
  const detail::dense_kernels::Kernels& kernels() const { return *kernels_; }

 private:
  // h += c W_v with c = (-1)^negate 2^shift, as one pass over v's row (its whole 32-bit row when v
  // is wide), plus the wide vertices' entries of column v, which the narrow row holds as zeros.
  void add_row(Index v, int negate, int shift) {
    const DenseIntegerAdjacency& a = *adjacency_;
    const Index n = a.vertex_count;
    const auto nn = static_cast<std::size_t>(n);
    const std::int32_t mask = negate ? -1 : 0;
    const Index slot = a.wide_slot[v];
    if (slot >= 0) {
      kernels_->add_row32(field_.data(), a.wide_rows.data() + static_cast<std::size_t>(slot) * nn, n, shift, mask);
      return;
    }
    const std::size_t offset = static_cast<std::size_t>(v) * nn;
    if (a.narrow_bytes == 1) kernels_->add_row8(field_.data(), a.narrow8.data() + offset, n, shift, mask);
    else if (a.narrow_bytes == 2) kernels_->add_row16(field_.data(), a.narrow16.data() + offset, n, shift, mask);
    else kernels_->add_row32(field_.data(), a.narrow32.data() + offset, n, shift, mask);
    for (std::size_t k = 0; k < a.wide_vertices.size(); ++k) {
      const std::int32_t w = a.wide_rows[k * nn + static_cast<std::size_t>(v)];
      field_[a.wide_vertices[k]] += ((w * (std::int32_t(1) << shift)) ^ mask) - mask;
    }
  }

  const DenseIntegerAdjacency* adjacency_;
  const detail::dense_kernels::Kernels* kernels_;
  SimdLevel level_;
  Spins spins_;
  std::vector<std::int32_t> negative_;  // -1 where x_u = -1, else 0
  std::vector<std::int32_t> field_;
  std::vector<std::int32_t> scratch_;
  std::int64_t cut_ = 0;  // in units of weight_scale
};

}  // namespace kspin::maxcut
