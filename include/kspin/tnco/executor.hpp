// kspin/tnco/executor.hpp - contracting real data along a sliced plan (slicing.hpp): the job a
// contraction order is for. Each slice fixes the values of the sliced indices, contracts the
// network along the plan's path and adds its result into the output (a summed sliced index) or
// into its block of the output (a sliced output index).
//
// One pairwise step is a permutation of (at most) each operand plus matrix products (Eigen's
// GEMM): with X the larger operand and Y the other, every index of the two is
//   batch       on both and kept (a Hadamard index: a hyperedge another tensor still carries, or
//               an output on both),
//   contracted  on both and summed,
//   free        on one only and kept,
//   summed      on one only and summed (summed out of that operand first).
// X stays where it is when its layout already ends in the contracted block and a block of free
// indices (either order), so the product is one GEMM per value of the leading indices; otherwise
// X is permuted to [batch, free, contracted]. Y is permuted to [batch, contracted, free] unless it
// already has that shape (or [batch, free, contracted]). The result's layout is X's leading
// indices, X's free block, Y's free indices; the next step reads whatever layout it gets, and only
// the final tensor is put in the output's order. So a chain that grows one large tensor by small
// gates permutes the large tensor only when the contracted indices are not together at its end.
//
// Memory: an intermediate is released as soon as its step has read it, into a per-thread pool of
// buffers that the next slices reuse (every slice has the same sizes, so after the first slice
// nothing is allocated). ContractionResult::peak_bytes is the most bytes the pools and the
// accumulators held; predicted_peak_elements (below) is the live peak the plan implies.
//
// Work is split over `threads` threads and over `workers` (MPI ranks, kspin-tnco --contract under
// mpirun): worker w takes the slices s with s % workers == w, and thread task k of it every
// threads-th of those, in a fixed assignment, each task adding into an accumulator of its own
// (the output's size) that are summed in task order at the end; so the sum over slices is the
// same for the same threads and workers (floating-point addition is not associative: other counts
// round otherwise).
//
// Sliced output indices split the output into blocks (one per value of them), each the sum of
// the slices of the summed sliced indices. Where every task gets a fair share of whole blocks
// (see owns_output_blocks), the unit of work is the block instead: worker w takes the blocks
// b % workers == w, a task every threads-th of those, and adds its slices into the block in the
// output itself, one after another. The blocks are disjoint, so no task needs an accumulator of
// its own (the output is held once, not threads + 1 times), and each block is summed in the same
// order on every count of threads and workers where this split applies: the same bits.
#pragma once

#include "kspin/core/callbacks.hpp"
#include "kspin/core/clock.hpp"
#include "kspin/core/worker_pool.hpp"
#include "kspin/tnco/common.hpp"
#include "kspin/tnco/contract.hpp"
#include "kspin/tnco/network.hpp"
#include "kspin/tnco/path.hpp"
#include "kspin/tnco/slicing.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <complex>
#include <concepts>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string_view>
#include <type_traits>
#include <vector>

namespace kspin::tnco {

// The element types the executor contracts (Dtype of slice_finder.hpp names them).
template <class T>
concept ContractionScalar = std::same_as<T, float> || std::same_as<T, double> || std::same_as<T, std::complex<float>> ||
                            std::same_as<T, std::complex<double>>;

// Real floating-point operations in one multiply-add: 2 for real types, 8 for complex ones (4
// multiplications, 4 additions). GFLOP/s figures count these.
template <ContractionScalar T>
constexpr int real_flops_per_multiply_add = std::same_as<T, float> || std::same_as<T, double> ? 2 : 8;

struct ExecutorParameters {
  int threads = 1;             // threads contracting slices side by side, in [1, 1024]
  std::uint64_t worker = 0;    // this worker's number, < workers (an MPI rank)
  std::uint64_t workers = 1;   // workers sharing the slices (>= 1): worker w takes slices s % workers == w
                               // (or output blocks b % workers == w: see this file's first comment)
  // Refuse a plan whose predicted peak (predicted_peak_elements x threads, plus the output once
  // and, unless the work is split by output blocks, an accumulator per thread) is above
  // this many bytes, before allocating anything (0: no limit; >= 0).
  double memory_limit_bytes = 0;
  double progress_interval_s = 1.0;  // on_step at most this often (0: after every slice; >= 0)

  void validate(std::string_view where = "ExecutorParameters") const {
    detail::require(threads >= 1 && threads <= 1024, where, "threads must lie in [1, 1024], got ", threads);
    detail::require(workers >= 1, where, "workers must be >= 1");
    detail::require(worker < workers, where, "worker must be < workers (", workers, "), got ", worker);
    detail::require(memory_limit_bytes >= 0 && !std::isnan(memory_limit_bytes), where,
                    "memory_limit_bytes must be >= 0 (0: no limit)");
    detail::require(progress_interval_s >= 0 && std::isfinite(progress_interval_s), where,
                    "progress_interval_s must be finite and >= 0");
  }
};

// What on_step reports while slices are contracted (from the thread running task 0).
struct ContractionProgress {
  std::uint64_t slices_done = 0;  // by this worker so far
  std::uint64_t slices = 0;       // this worker's share
  double elapsed_s = 0;
  double slices_per_s = 0;
  double seconds_left = 0;  // at the rate so far
};

template <ContractionScalar T>
struct ContractionResult {
  // The output over network.output in that order, row-major (one value for a closed network).
  // With workers > 1 it is this worker's share of the sum: add the workers' results (one reduction).
  std::vector<T> values;
  Status status = Status::completed;  // completed, or interrupted / stopped_by_callback (values partial)
  std::uint64_t slices_done = 0;      // by this worker
  std::uint64_t slices = 0;           // this worker's share of the slices
  double seconds = 0;                 // wall time of the contraction
  double multiply_adds = 0;           // done: F per slice x slices_done (cost.hpp's F)
  double gflops = 0;                  // real floating-point operations (real_flops_per_multiply_add) per ns
  double permute_seconds = 0;         // thread-seconds in permutations, slice extraction and accumulation
  double product_seconds = 0;         // thread-seconds in the matrix products
  std::int64_t peak_bytes = 0;        // the most bytes held by the buffer pools and accumulators (by output
                                      // blocks: the output itself, its one accumulator)
};

namespace detail {

// At most this many (non-trivial) dimensions in one tensor: 2^62 elements already overflow.
constexpr std::size_t max_executor_rank = 64;

// dst (row-major over `extents`) = src at `base` + sum_k j_k strides[k], summed over every
// assignment of the `summed` dimensions (src strides `summed_strides`).
struct GatherKernel {
  std::vector<std::int64_t> extents;
  std::vector<std::int64_t> strides;
  std::vector<std::int64_t> summed_extents;
  std::vector<std::int64_t> summed_strides;
  std::int64_t size = 1;
  bool identity = false;  // a contiguous copy of `size` elements (no summation)
};

// The kernel that reads a tensor laid out over `source` (row-major) into `target` order (a
// subset of `source`): the indices of `source` in neither `target` nor `fixed` are summed, those
// in `fixed` take the value the caller's base offset gives them.
inline GatherKernel make_gather(const std::vector<Index>& source, const std::vector<Index>& target,
                                const std::vector<std::int64_t>& dimensions, const std::vector<char>& fixed) {
  std::vector<std::int64_t> source_strides(source.size(), 1);
  for (std::size_t k = source.size(); k-- > 1;)
    source_strides[k - 1] = source_strides[k] * dimensions[static_cast<std::size_t>(source[k])];
  const auto stride_of = [&](Index index) {
    for (std::size_t k = 0; k < source.size(); ++k)
      if (source[k] == index) return source_strides[k];
    return std::int64_t{-1};
  };
  GatherKernel kernel;
  for (const Index index : target) {
    const std::int64_t extent = dimensions[static_cast<std::size_t>(index)];
    kernel.size *= extent;
    if (extent == 1) continue;
    const std::int64_t stride = stride_of(index);
    // Merge with the previous dimension when both run contiguously in the source.
    if (!kernel.extents.empty() && kernel.strides.back() == stride * extent) {
      kernel.extents.back() *= extent;
      kernel.strides.back() = stride;
    } else {
      kernel.extents.push_back(extent);
      kernel.strides.push_back(stride);
    }
  }
  for (std::size_t k = 0; k < source.size(); ++k) {
    const Index index = source[k];
    if (fixed[static_cast<std::size_t>(index)] || dimensions[static_cast<std::size_t>(index)] == 1) continue;
    if (std::find(target.begin(), target.end(), index) != target.end()) continue;
    kernel.summed_extents.push_back(dimensions[static_cast<std::size_t>(index)]);
    kernel.summed_strides.push_back(source_strides[k]);
  }
  kernel.identity = kernel.summed_extents.empty() &&
                    (kernel.extents.empty() || (kernel.extents.size() == 1 && kernel.strides[0] == 1));
  return kernel;
}

template <class T> T summed_entry(const GatherKernel& kernel, const T* source) {
  const std::size_t r = kernel.summed_extents.size();
  std::array<std::int64_t, max_executor_rank> digit{};
  T sum{};
  std::int64_t offset = 0;
  for (;;) {
    sum += source[offset];
    std::size_t k = r;
    for (; k-- > 0;) {
      offset += kernel.summed_strides[k];
      if (++digit[k] < kernel.summed_extents[k]) break;
      offset -= kernel.summed_strides[k] * kernel.summed_extents[k];
      digit[k] = 0;
    }
    if (k == static_cast<std::size_t>(-1)) return sum;
  }
}

// Runs a gather. Transposes (the fastest target dimension strided in the source while another
// one is contiguous there) go by 16 x 16 tiles, so that both sides stay in cache.
template <class T> void run_gather(const GatherKernel& kernel, const T* source, T* target) {
  if (kernel.identity) {
    std::copy(source, source + kernel.size, target);
    return;
  }
  const std::size_t r = kernel.extents.size();
  if (!kernel.summed_extents.empty() || r == 0) {
    std::array<std::int64_t, max_executor_rank> digit{};
    std::int64_t offset = 0;
    for (std::int64_t j = 0; j < kernel.size; ++j) {
      target[j] = kernel.summed_extents.empty() ? source[offset] : summed_entry(kernel, source + offset);
      for (std::size_t k = r; k-- > 0;) {
        offset += kernel.strides[k];
        if (++digit[k] < kernel.extents[k]) break;
        offset -= kernel.strides[k] * kernel.extents[k];
        digit[k] = 0;
      }
    }
    return;
  }
  // The target dimension that is contiguous in the source, if any other than the last.
  std::size_t tile = r;
  if (kernel.strides[r - 1] != 1)
    for (std::size_t k = 0; k + 1 < r; ++k)
      if (kernel.strides[k] == 1) tile = k;
  std::array<std::int64_t, max_executor_rank> target_strides{};
  target_strides[r - 1] = 1;
  for (std::size_t k = r - 1; k-- > 0;) target_strides[k] = target_strides[k + 1] * kernel.extents[k + 1];
  const std::int64_t inner = kernel.extents[r - 1];
  const std::int64_t inner_stride = kernel.strides[r - 1];
  // An odometer over the dimensions before the last, except `tile`.
  std::array<std::int64_t, max_executor_rank> digit{};
  std::int64_t source_offset = 0, target_offset = 0;
  for (;;) {
    if (tile == r) {
      const T* s = source + source_offset;
      T* t = target + target_offset;
      if (inner_stride == 1) {
        std::copy(s, s + inner, t);
      } else {
        for (std::int64_t j = 0; j < inner; ++j) t[j] = s[j * inner_stride];
      }
    } else {
      constexpr std::int64_t block = 16;
      const std::int64_t rows = kernel.extents[tile];
      const std::int64_t row_stride = target_strides[tile];
      for (std::int64_t i0 = 0; i0 < rows; i0 += block)
        for (std::int64_t j0 = 0; j0 < inner; j0 += block) {
          const std::int64_t i1 = std::min(rows, i0 + block), j1 = std::min(inner, j0 + block);
          for (std::int64_t j = j0; j < j1; ++j) {
            const T* s = source + source_offset + j * inner_stride;
            T* t = target + target_offset + j;
            for (std::int64_t i = i0; i < i1; ++i) t[i * row_stride] = s[i];
          }
        }
    }
    std::size_t k = r - 1;
    for (; k-- > 0;) {
      if (k == tile) continue;
      source_offset += kernel.strides[k];
      target_offset += target_strides[k];
      if (++digit[k] < kernel.extents[k]) break;
      source_offset -= kernel.strides[k] * kernel.extents[k];
      target_offset -= target_strides[k] * kernel.extents[k];
      digit[k] = 0;
    }
    if (k == static_cast<std::size_t>(-1)) return;
  }
}

// One pairwise step, decided once for every slice (the layouts are the same in each).
struct StepKernel {
  Index x = 0, y = 0;        // SSA ids: x the operand read in place when it can be, y the other
  bool permute_x = false, permute_y = false;
  GatherKernel x_gather, y_gather;  // used when permute_x / permute_y
  // After the permutations, X is [loop dims][M x K block, or K x M when x_transposed] and Y is
  // [batch dims][K x N block, or N x K when y_transposed]; the loop dims are X's leading indices,
  // batch or free, and each value of them gives one product C_block (M x N) = X_block Y_block.
  std::vector<std::int64_t> loop_extents;
  std::vector<std::int64_t> loop_y_strides;  // 0 for a free index of X
  std::int64_t loop_count = 1;
  std::int64_t m = 1, k = 1, n = 1;
  bool x_transposed = false, y_transposed = false;
  std::int64_t result_size = 1;
  // Or, when Y is small (a gate: k n <= 256, n <= 16), no GEMM and no permutation of X: for every
  // value of X's kept indices (in X's order, strides kept_x_strides into X and kept_y_strides into
  // Y's batch blocks), C[..., j] = sum_l X[... + contracted_offsets[l]] Y[l, j], reading X once.
  // When X's last kept dimension is a long contiguous run of free indices (split_inner), the
  // result puts Y's free indices before that run, so that C[..., j, e] = sum_l Y[l, j] X_l[e] is a
  // vector operation over e (Eigen's vectorized axpy) instead of n interleaved sums.
  bool small_y = false;
  bool split_inner = false;
  std::vector<std::int64_t> kept_extents, kept_x_strides, kept_y_strides;
  std::vector<std::int64_t> contracted_offsets;
};

// The compiled plan: per input how a slice is read out of it, per step its kernel, and how the
// final tensor is added into the output.
struct ExecutionProgram {
  std::vector<std::int64_t> dimensions;            // of the network
  std::vector<Index> sliced;                       // the sliced index ids
  std::vector<std::int64_t> input_sizes;           // elements of each input (unsliced)
  std::vector<std::vector<std::int64_t>> input_sliced_strides;  // per input, per sliced index (0: not on it)
  std::vector<char> input_extracted;               // the input carries a sliced index: copy its slice
  std::vector<GatherKernel> input_gathers;         // the copy (from the slice's base offset)
  std::vector<StepKernel> steps;
  GatherKernel final_gather;                       // last tensor -> the unsliced output indices, in order
  bool final_in_place = false;                     // the last tensor is already that
  std::vector<std::int64_t> output_sliced_strides; // per sliced index, its stride in the output (0: summed)
  GatherKernel accumulate;                         // slice result -> its place in the output (a scatter)
  std::int64_t output_size = 1;
  std::int64_t slice_result_size = 1;
  std::vector<std::int64_t> tensor_sizes;          // every SSA id's size within one slice
  std::int64_t predicted_peak_elements = 0;        // live elements at the peak of one slice
  double multiply_adds_per_slice = 0;
  std::uint64_t slice_count = 1;
  std::uint64_t output_blocks = 1;                 // values of the sliced output indices (1: none)
};

// Whether contract() splits the work by output blocks (see the file's comment): there are sliced
// output indices, and either each block is one slice (no summed sliced index: the same balance
// as slices) or the blocks share out evenly over the tasks (a multiple of threads x workers, or
// at least 8 per task: at most 1/8 more than the mean on one task).
inline bool owns_output_blocks(const ExecutionProgram& program, std::uint64_t threads, std::uint64_t workers) {
  if (program.output_blocks <= 1) return false;
  if (program.output_blocks == program.slice_count) return true;
  const std::uint64_t tasks = threads * workers;
  return program.output_blocks % tasks == 0 || program.output_blocks / tasks >= 8;
}

inline std::int64_t layout_size(const std::vector<Index>& layout, const std::vector<std::int64_t>& dimensions,
                                std::string_view where) {
  std::int64_t size = 1;
  for (const Index i : layout) {
    const std::int64_t d = dimensions[static_cast<std::size_t>(i)];
    require(d <= std::numeric_limits<std::int64_t>::max() / 4 / size, where,
            "a tensor of one slice would have more than 2^60 elements");
    size *= d;
  }
  return size;
}

// Decides one step: the operands' layouts in, the result's layout out.
inline StepKernel compile_step(Index a, Index b, const std::vector<Index>& layout_a, const std::vector<Index>& layout_b,
                               const std::vector<char>& kept, const std::vector<std::int64_t>& dimensions,
                               const std::vector<char>& no_fixed, std::vector<Index>& result_layout) {
  StepKernel step;
  const bool a_larger = layout_size(layout_a, dimensions, "contract") >= layout_size(layout_b, dimensions, "contract");
  step.x = a_larger ? a : b;
  step.y = a_larger ? b : a;
  const std::vector<Index>& lx = a_larger ? layout_a : layout_b;
  const std::vector<Index>& ly = a_larger ? layout_b : layout_a;
  const auto on = [](const std::vector<Index>& layout, Index i) {
    return std::find(layout.begin(), layout.end(), i) != layout.end();
  };
  enum Role : char { batch, free, contracted, summed };
  const auto role = [&](Index i, const std::vector<Index>& other) {
    const bool both = on(other, i);
    const bool keep = kept[static_cast<std::size_t>(i)] != 0;
    return both ? (keep ? batch : contracted) : (keep ? free : summed);
  };
  const auto dim = [&](Index i) { return dimensions[static_cast<std::size_t>(i)]; };
  // The indices of `layout` of role r (against `other`), in the layout's order.
  const auto with_role = [&](const std::vector<Index>& layout, const std::vector<Index>& other, Role r) {
    std::vector<Index> chosen;
    for (const Index i : layout)
      if (role(i, other) == r) chosen.push_back(i);
    return chosen;
  };
  // A small Y against a large X: the strided kernel, X read where it lies.
  {
    std::int64_t k = 1, n = 1, y_batch = 1, x_size = 1;
    bool x_summed = false;
    for (const Index i : lx) {
      x_size *= dim(i);
      const Role r = role(i, ly);
      if (r == contracted) k *= dim(i);
      if (r == summed) x_summed = true;
    }
    for (const Index i : ly) {
      const Role r = role(i, lx);
      if (r == free) n *= dim(i);
      if (r == batch) y_batch *= dim(i);
    }
    if (!x_summed && k * n <= 256 && n <= 16 && x_size >= 64 * k * y_batch) {
      step.small_y = true;
      step.k = k;
      step.n = n;
      std::vector<std::int64_t> x_strides(lx.size(), 1);
      for (std::size_t p = lx.size(); p-- > 1;) x_strides[p - 1] = x_strides[p] * dim(lx[p]);
      const std::vector<Index> batch_order = with_role(lx, ly, batch), contracted_order = with_role(lx, ly, contracted);
      const std::vector<Index> y_free = with_role(ly, lx, free);
      std::vector<Index> y_target = batch_order;
      y_target.insert(y_target.end(), contracted_order.begin(), contracted_order.end());
      y_target.insert(y_target.end(), y_free.begin(), y_free.end());
      if (ly != y_target) {
        step.permute_y = true;
        step.y_gather = make_gather(ly, y_target, dimensions, no_fixed);
      }
      std::vector<std::int64_t> batch_strides(batch_order.size(), k * n);
      for (std::size_t p = batch_order.size(); p-- > 1;) batch_strides[p - 1] = batch_strides[p] * dim(batch_order[p]);
      // The offsets into X of every value of the contracted indices (the first slowest).
      step.contracted_offsets.assign(1, 0);
      for (const Index i : contracted_order) {
        const std::int64_t stride = x_strides[static_cast<std::size_t>(std::find(lx.begin(), lx.end(), i) - lx.begin())];
        std::vector<std::int64_t> next;
        for (const std::int64_t offset : step.contracted_offsets)
          for (std::int64_t v = 0; v < dim(i); ++v) next.push_back(offset + v * stride);
        step.contracted_offsets = std::move(next);
      }
      result_layout.clear();
      std::size_t run_start = 0;  // where the last merged kept dimension starts in result_layout
      for (std::size_t p = 0; p < lx.size(); ++p) {
        const Index i = lx[p];
        if (role(i, ly) == contracted) continue;
        result_layout.push_back(i);
        if (dim(i) == 1) continue;
        const auto batch_position = std::find(batch_order.begin(), batch_order.end(), i);
        const std::int64_t y_stride = batch_position == batch_order.end() ? 0 : batch_strides[static_cast<std::size_t>(batch_position - batch_order.begin())];
        // Merge with the previous kept dimension when both run contiguously in X and in Y.
        if (!step.kept_extents.empty() && step.kept_x_strides.back() == x_strides[p] * dim(i) &&
            step.kept_y_strides.back() == y_stride * dim(i)) {
          step.kept_extents.back() *= dim(i);
          step.kept_x_strides.back() = x_strides[p];
          step.kept_y_strides.back() = y_stride;
        } else {
          step.kept_extents.push_back(dim(i));
          step.kept_x_strides.push_back(x_strides[p]);
          step.kept_y_strides.push_back(y_stride);
          run_start = result_layout.size() - 1;
        }
      }
      step.split_inner = !step.kept_extents.empty() && step.kept_extents.back() >= 16 && step.kept_x_strides.back() == 1 &&
                         step.kept_y_strides.back() == 0;
      if (step.split_inner) {
        result_layout.insert(result_layout.begin() + static_cast<std::ptrdiff_t>(run_start), y_free.begin(), y_free.end());
        step.result_size = x_size / k * n;
        return step;
      }
      result_layout.insert(result_layout.end(), y_free.begin(), y_free.end());
      step.result_size = x_size / k * n;
      return step;
    }
  }
  // X in place: [prefix][K][F] or [prefix][F][K], with every K together, no summed index.
  std::vector<Index> prefix, x_free_block, contracted_order;
  bool in_place = true;
  for (const Index i : lx) in_place = in_place && role(i, ly) != summed;
  if (in_place) {
    std::vector<std::size_t> k_positions;
    for (std::size_t p = 0; p < lx.size(); ++p)
      if (role(lx[p], ly) == contracted) k_positions.push_back(p);
    const std::size_t first_k = k_positions.empty() ? lx.size() : k_positions.front();
    const std::size_t end_k = k_positions.empty() ? lx.size() : k_positions.back() + 1;
    in_place = end_k - first_k == k_positions.size();
    if (in_place) {
      bool free_after = end_k < lx.size();
      for (std::size_t p = end_k; p < lx.size(); ++p) free_after = free_after && role(lx[p], ly) == free;
      std::size_t block_start = first_k;  // [K][F]: the free block after K
      if (free_after) {
        step.x_transposed = true;
        x_free_block.assign(lx.begin() + static_cast<std::ptrdiff_t>(end_k), lx.end());
      } else if (end_k == lx.size()) {  // [F][K]: the run of free indices just before K
        while (block_start > 0 && role(lx[block_start - 1], ly) == free) --block_start;
        x_free_block.assign(lx.begin() + static_cast<std::ptrdiff_t>(block_start),
                            lx.begin() + static_cast<std::ptrdiff_t>(first_k));
      } else {
        in_place = false;
      }
      if (in_place) {
        prefix.assign(lx.begin(), lx.begin() + static_cast<std::ptrdiff_t>(block_start));
        contracted_order.assign(lx.begin() + static_cast<std::ptrdiff_t>(first_k),
                                lx.begin() + static_cast<std::ptrdiff_t>(end_k));
      }
    }
    // Many small products cost more in calls than one permutation: then permute X.
    if (in_place) {
      std::int64_t block = 1, loops = 1;
      for (const Index i : x_free_block) block *= dim(i);
      for (const Index i : contracted_order) block *= dim(i);
      for (const Index i : prefix)
        if (role(i, ly) == free) loops *= dim(i);
      in_place = loops == 1 || block >= 256;
    }
  }
  if (!in_place) {  // permute X to [batch][free][contracted]
    step.x_transposed = false;
    prefix = with_role(lx, ly, batch);
    x_free_block = with_role(lx, ly, free);
    contracted_order = with_role(lx, ly, contracted);
    std::vector<Index> target = prefix;
    target.insert(target.end(), x_free_block.begin(), x_free_block.end());
    target.insert(target.end(), contracted_order.begin(), contracted_order.end());
    step.permute_x = true;
    step.x_gather = make_gather(lx, target, dimensions, no_fixed);
  }
  // Y: [batch in X's order][K][F_y] or [batch][F_y][K], else permuted to the first.
  const std::vector<Index> batch_order = with_role(prefix, ly, batch), y_free = with_role(ly, lx, free);
  std::vector<Index> y_kn = batch_order, y_nk = batch_order;
  y_kn.insert(y_kn.end(), contracted_order.begin(), contracted_order.end());
  y_kn.insert(y_kn.end(), y_free.begin(), y_free.end());
  y_nk.insert(y_nk.end(), y_free.begin(), y_free.end());
  y_nk.insert(y_nk.end(), contracted_order.begin(), contracted_order.end());
  if (ly == y_kn) {
    step.y_transposed = false;
  } else if (ly == y_nk) {
    step.y_transposed = true;
  } else {
    step.permute_y = true;
    step.y_gather = make_gather(ly, y_kn, dimensions, no_fixed);
  }
  for (const Index i : x_free_block) step.m *= dim(i);
  for (const Index i : contracted_order) step.k *= dim(i);
  for (const Index i : y_free) step.n *= dim(i);
  // Strides of Y's batch dims (row-major over the batch, blocks of k n).
  std::vector<std::int64_t> batch_strides(batch_order.size(), step.k * step.n);
  for (std::size_t p = batch_order.size(); p-- > 1;) batch_strides[p - 1] = batch_strides[p] * dim(batch_order[p]);
  for (const Index i : prefix) {
    if (dim(i) == 1) continue;
    step.loop_extents.push_back(dim(i));
    const auto it = std::find(batch_order.begin(), batch_order.end(), i);
    step.loop_y_strides.push_back(it == batch_order.end() ? 0 : batch_strides[static_cast<std::size_t>(it - batch_order.begin())]);
    step.loop_count *= dim(i);
  }
  result_layout = prefix;
  result_layout.insert(result_layout.end(), x_free_block.begin(), x_free_block.end());
  result_layout.insert(result_layout.end(), y_free.begin(), y_free.end());
  step.result_size = step.loop_count * step.m * step.n;
  return step;
}

// sum += a b, for complex types by the schoolbook formula: the compiler's complex product checks
// for NaN and calls a library routine (C's Annex G), which costs more than the product.
template <class T> inline void multiply_add(T& sum, const T& a, const T& b) {
  if constexpr (std::is_floating_point_v<T>) {
    sum += a * b;
  } else {
    using Real = typename T::value_type;
    const Real re = sum.real() + a.real() * b.real() - a.imag() * b.imag();
    const Real im = sum.imag() + a.real() * b.imag() + a.imag() * b.real();
    sum = T(re, im);
  }
}

// C (m x n, row-major) = X Y, X m x k (or k x m when XT) and Y k x n (or n x k when YT), row-major.
template <bool XT, bool YT, class T>
void small_product(const T* x, const T* y, T* c, std::int64_t m, std::int64_t k, std::int64_t n) {
  for (std::int64_t i = 0; i < m; ++i) {
    T* row = c + i * n;
    std::fill(row, row + n, T{});
    for (std::int64_t l = 0; l < k; ++l) {
      const T xv = XT ? x[l * m + i] : x[i * k + l];
      if constexpr (YT) {
        for (std::int64_t j = 0; j < n; ++j) multiply_add(row[j], xv, y[j * k + l]);
      } else {
        const T* yrow = y + l * n;
        for (std::int64_t j = 0; j < n; ++j) multiply_add(row[j], xv, yrow[j]);
      }
    }
  }
}

template <class T>
void block_product(const T* x, const T* y, T* c, const StepKernel& step) {
  const std::int64_t m = step.m, k = step.k, n = step.n;
  if (m * k * n < 4096) {  // Eigen's GEMM setup costs more than these few multiply-adds
    if (step.x_transposed) {
      if (step.y_transposed) small_product<true, true>(x, y, c, m, k, n); else small_product<true, false>(x, y, c, m, k, n);
    } else {
      if (step.y_transposed) small_product<false, true>(x, y, c, m, k, n); else small_product<false, false>(x, y, c, m, k, n);
    }
    return;
  }
  using RowMajor = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::Map<RowMajor> result(c, m, n);
  const Eigen::Map<const RowMajor> xm(x, step.x_transposed ? k : m, step.x_transposed ? m : k);
  const Eigen::Map<const RowMajor> ym(y, step.y_transposed ? n : k, step.y_transposed ? k : n);
  if (step.x_transposed) {
    if (step.y_transposed) result.noalias() = xm.transpose() * ym.transpose();
    else result.noalias() = xm.transpose() * ym;
  } else {
    if (step.y_transposed) result.noalias() = xm * ym.transpose();
    else result.noalias() = xm * ym;
  }
}

// Advances the odometer over a small-Y step's kept dimensions but the last (the last fastest),
// moving the offsets into X and Y along; false once every position has been visited.
inline bool next_outer_position(const StepKernel& step, std::array<std::int64_t, max_executor_rank>& digit,
                                std::int64_t& x_offset, std::int64_t& y_offset) {
  for (std::size_t d = step.kept_extents.size() - 1; d-- > 0;) {
    x_offset += step.kept_x_strides[d];
    y_offset += step.kept_y_strides[d];
    if (++digit[d] < step.kept_extents[d]) return true;
    x_offset -= step.kept_x_strides[d] * step.kept_extents[d];
    y_offset -= step.kept_y_strides[d] * step.kept_extents[d];
    digit[d] = 0;
  }
  return false;
}

// The small-Y step (StepKernel::small_y), N = n when it is 1, 2, 4, 8 or 16 (the compiler then
// keeps the sums in registers), else 0 and n from the step.
template <int N, class T>
void run_small_y_step(const StepKernel& step, const T* x, const T* y, T* c) {
  const std::int64_t k = step.k, n = N > 0 ? N : step.n;
  const std::size_t r = step.kept_extents.size();
  const std::int64_t* offsets = step.contracted_offsets.data();
  const std::int64_t inner = r == 0 ? 1 : step.kept_extents[r - 1];
  const std::int64_t inner_x = r == 0 ? 0 : step.kept_x_strides[r - 1];
  const std::int64_t inner_y = r == 0 ? 0 : step.kept_y_strides[r - 1];
  std::array<std::int64_t, max_executor_rank> digit{};
  std::int64_t x_offset = 0, y_offset = 0;
  T* out = c;
  for (;;) {
    for (std::int64_t e = 0; e < inner; ++e) {
      const T* xp = x + x_offset + e * inner_x;
      const T* yp = y + y_offset + e * inner_y;
      std::array<T, (N > 0 ? N : 16)> sum{};
      for (std::int64_t l = 0; l < k; ++l) {
        const T xv = xp[offsets[l]];
        const T* yrow = yp + l * n;
        for (std::int64_t j = 0; j < n; ++j) multiply_add(sum[static_cast<std::size_t>(j)], xv, yrow[j]);
      }
      std::copy(sum.begin(), sum.begin() + n, out);
      out += n;
    }
    if (r <= 1 || !next_outer_position(step, digit, x_offset, y_offset)) return;
  }
}

// The small-Y step with split_inner: per value of the outer kept indices, C[j, e] = sum_l
// Y[l, j] X[offset_l + e] over the inner run e, in chunks that stay in the first-level cache.
template <class T>
void run_split_small_y_step(const StepKernel& step, const T* x, const T* y, T* c) {
  using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;
  const std::int64_t k = step.k, n = step.n;
  const std::size_t r = step.kept_extents.size();
  const std::int64_t run = step.kept_extents[r - 1];
  constexpr std::int64_t chunk = 512;
  std::array<std::int64_t, max_executor_rank> digit{};
  std::int64_t x_offset = 0, y_offset = 0;
  T* out = c;
  for (;;) {
    const T* yp = y + y_offset;
    for (std::int64_t start = 0; start < run; start += chunk) {
      const std::int64_t length = std::min(chunk, run - start);
      const T* base = x + x_offset + start;
      for (std::int64_t j = 0; j < n; ++j) {
        Eigen::Map<Vector> target(out + j * run + start, length);
        target.noalias() = yp[j] * Eigen::Map<const Vector>(base + step.contracted_offsets[0], length);
        for (std::int64_t l = 1; l < k; ++l)
          target.noalias() += yp[l * n + j] * Eigen::Map<const Vector>(base + step.contracted_offsets[static_cast<std::size_t>(l)], length);
      }
    }
    out += n * run;
    if (!next_outer_position(step, digit, x_offset, y_offset)) return;
  }
}

template <class T>
void run_step(const StepKernel& step, const T* x, const T* y, T* c) {
  if (step.split_inner) {
    run_split_small_y_step(step, x, y, c);
    return;
  }
  if (step.small_y) {
    switch (step.n) {
      case 1: run_small_y_step<1>(step, x, y, c); return;
      case 2: run_small_y_step<2>(step, x, y, c); return;
      case 4: run_small_y_step<4>(step, x, y, c); return;
      case 8: run_small_y_step<8>(step, x, y, c); return;
      case 16: run_small_y_step<16>(step, x, y, c); return;
      default: run_small_y_step<0>(step, x, y, c); return;
    }
  }
  const std::int64_t x_block = step.m * step.k, c_block = step.m * step.n;
  const std::size_t r = step.loop_extents.size();
  std::array<std::int64_t, max_executor_rank> digit{};
  std::int64_t y_offset = 0;
  for (std::int64_t loop = 0; loop < step.loop_count; ++loop) {
    block_product(x + loop * x_block, y + y_offset, c + loop * c_block, step);
    for (std::size_t k = r; k-- > 0;) {
      y_offset += step.loop_y_strides[k];
      if (++digit[k] < step.loop_extents[k]) break;
      y_offset -= step.loop_y_strides[k] * step.loop_extents[k];
      digit[k] = 0;
    }
  }
}

// dst += the slice result, scattered along `kernel` (target offsets per source element).
template <class T> void run_accumulate(const GatherKernel& kernel, const T* source, T* target) {
  const std::size_t r = kernel.extents.size();
  std::array<std::int64_t, max_executor_rank> digit{};
  std::int64_t offset = 0;
  for (std::int64_t j = 0; j < kernel.size; ++j) {
    target[offset] += source[j];
    for (std::size_t k = r; k-- > 0;) {
      offset += kernel.strides[k];
      if (++digit[k] < kernel.extents[k]) break;
      offset -= kernel.strides[k] * kernel.extents[k];
      digit[k] = 0;
    }
  }
}

inline ExecutionProgram compile_program(const Network& network, const SlicedPlan& plan) {
  constexpr std::string_view where = "contract";
  ExecutionProgram program;
  program.dimensions = network.dimensions;
  program.sliced = plan.sliced;
  const std::size_t index_count = network.dimensions.size();
  std::vector<char> is_sliced(index_count, 0), no_fixed(index_count, 0);
  for (const Index i : plan.sliced) is_sliced[static_cast<std::size_t>(i)] = 1;
  const std::optional<std::uint64_t> slices = exact_slice_count(network, plan.sliced);
  require(slices.has_value(), where, "the plan has 2^64 slices or more");
  program.slice_count = *slices;
  // Per slice, a sliced index is gone: one value of it. Its dimension stays in `dimensions` for
  // the offsets into the inputs and the output; the layouts below leave it out.
  std::vector<std::int64_t> slice_dimensions = network.dimensions;
  for (const Index i : plan.sliced) slice_dimensions[static_cast<std::size_t>(i)] = 1;
  std::vector<std::vector<Index>> layouts;
  layouts.reserve(2 * network.tensors.size());
  for (const std::vector<Index>& tensor : network.tensors) {
    std::vector<std::int64_t> strides(plan.sliced.size(), 0);
    std::vector<std::int64_t> row(tensor.size(), 1);
    for (std::size_t k = tensor.size(); k-- > 1;) row[k - 1] = row[k] * network.dimensions[static_cast<std::size_t>(tensor[k])];
    std::vector<Index> layout;
    bool extracted = false;
    for (std::size_t k = 0; k < tensor.size(); ++k) {
      const Index i = tensor[k];
      if (is_sliced[static_cast<std::size_t>(i)]) {
        extracted = true;
        const auto at = std::find(plan.sliced.begin(), plan.sliced.end(), i) - plan.sliced.begin();
        strides[static_cast<std::size_t>(at)] = row[k];
      } else {
        layout.push_back(i);
      }
    }
    program.input_sizes.push_back(layout_size(tensor, network.dimensions, where));
    program.input_sliced_strides.push_back(std::move(strides));
    program.input_extracted.push_back(extracted ? 1 : 0);
    program.input_gathers.push_back(extracted ? make_gather(tensor, layout, network.dimensions, is_sliced) : GatherKernel{});
    program.tensor_sizes.push_back(layout_size(layout, slice_dimensions, where));
    layouts.push_back(std::move(layout));
  }
  // Live elements over one slice: the extracted inputs, then each step's operands, their
  // permuted copies and the result.
  std::int64_t live = 0;
  for (std::size_t t = 0; t < layouts.size(); ++t)
    if (program.input_extracted[t]) live += program.tensor_sizes[t];
  program.predicted_peak_elements = live;
  std::vector<char> owned(layouts.size(), 0);
  for (std::size_t t = 0; t < layouts.size(); ++t) owned[t] = program.input_extracted[t];
  // Which indices a step keeps, and its multiply-adds: the cost model's rule (cost.hpp), on one
  // slice's network (the sliced indices of dimension 1, so the counts are one slice's).
  ContractionState state(slice_network(network, plan.sliced));
  std::vector<char> kept(index_count, 0);
  for (const PathStep& pair : plan.path.steps) {
    const Index a = pair[0], b = pair[1];
    const std::vector<Index>& la = layouts[static_cast<std::size_t>(a)];
    const std::vector<Index>& lb = layouts[static_cast<std::size_t>(b)];
    program.multiply_adds_per_slice += state.union_product(a, b).to_double();
    for (const std::vector<Index>* layout : {&la, &lb})
      for (const Index i : *layout) kept[static_cast<std::size_t>(i)] = 0;
    for (const Index i : state.indices(state.contract(a, b))) kept[static_cast<std::size_t>(i)] = 1;
    std::vector<Index> result;
    StepKernel step = compile_step(a, b, la, lb, kept, slice_dimensions, no_fixed, result);
    const std::int64_t result_size = layout_size(result, slice_dimensions, where);
    std::int64_t temporaries = result_size;
    if (step.permute_x) temporaries += step.x_gather.size;
    if (step.permute_y) temporaries += step.y_gather.size;
    program.predicted_peak_elements = std::max(program.predicted_peak_elements, live + temporaries);
    for (const Index id : {a, b})
      if (owned[static_cast<std::size_t>(id)]) live -= program.tensor_sizes[static_cast<std::size_t>(id)];
    live += result_size;
    program.steps.push_back(std::move(step));
    program.tensor_sizes.push_back(result_size);
    owned.push_back(1);
    layouts.push_back(std::move(result));
  }
  // The final tensor, in output order without the sliced outputs, then into the output.
  std::vector<Index> slice_output;
  for (const Index i : network.output)
    if (!is_sliced[static_cast<std::size_t>(i)]) slice_output.push_back(i);
  program.output_size = layout_size(network.output, network.dimensions, where);
  program.slice_result_size = layout_size(slice_output, slice_dimensions, where);
  program.final_gather = make_gather(layouts.back(), slice_output, slice_dimensions, no_fixed);
  program.final_in_place = layouts.back() == slice_output;
  if (!program.final_in_place)
    program.predicted_peak_elements = std::max(program.predicted_peak_elements, live + program.slice_result_size);
  std::vector<std::int64_t> output_row(network.output.size(), 1);
  for (std::size_t k = network.output.size(); k-- > 1;)
    output_row[k - 1] = output_row[k] * network.dimensions[static_cast<std::size_t>(network.output[k])];
  program.output_sliced_strides.assign(plan.sliced.size(), 0);
  std::vector<std::int64_t> scatter_strides;
  for (std::size_t k = 0; k < network.output.size(); ++k) {
    const Index i = network.output[k];
    if (is_sliced[static_cast<std::size_t>(i)]) {
      const auto at = std::find(plan.sliced.begin(), plan.sliced.end(), i) - plan.sliced.begin();
      program.output_sliced_strides[static_cast<std::size_t>(at)] = output_row[k];
      program.output_blocks *= static_cast<std::uint64_t>(network.dimensions[static_cast<std::size_t>(i)]);
    }
  }
  // The scatter: the slice result (row-major over slice_output) into the output's strides.
  GatherKernel& scatter = program.accumulate;
  scatter.size = program.slice_result_size;
  for (std::size_t k = 0; k < network.output.size(); ++k) {
    const Index i = network.output[k];
    if (is_sliced[static_cast<std::size_t>(i)] || network.dimensions[static_cast<std::size_t>(i)] == 1) continue;
    scatter.extents.push_back(network.dimensions[static_cast<std::size_t>(i)]);
    scatter.strides.push_back(output_row[k]);
  }
  return program;
}

// A thread's buffers, kept across slices: a released buffer serves the next request it fits
// (the smallest such), so that every slice after the first allocates nothing.
template <class T> class BufferPool {
 public:
  explicit BufferPool(std::atomic<std::int64_t>& held_bytes) : held_bytes_(&held_bytes) {}
  BufferPool(const BufferPool&) = delete;
  BufferPool& operator=(const BufferPool&) = delete;
  ~BufferPool() { held_bytes_->fetch_sub(bytes_); }

  struct Buffer {
    std::unique_ptr<T[]> data;
    std::int64_t capacity = 0;
  };
  Buffer acquire(std::int64_t size) {
    std::size_t best = free_.size();
    for (std::size_t k = 0; k < free_.size(); ++k)
      if (free_[k].capacity >= size && (best == free_.size() || free_[k].capacity < free_[best].capacity)) best = k;
    if (best < free_.size()) {
      Buffer buffer = std::move(free_[best]);
      free_.erase(free_.begin() + static_cast<std::ptrdiff_t>(best));
      return buffer;
    }
    Buffer buffer{std::unique_ptr<T[]>(new T[static_cast<std::size_t>(size)]), size};
    const std::int64_t bytes = size * static_cast<std::int64_t>(sizeof(T));
    bytes_ += bytes;
    held_bytes_->fetch_add(bytes);
    return buffer;
  }
  void release(Buffer&& buffer) {
    if (buffer.data) free_.push_back(std::move(buffer));
  }

 private:
  std::vector<Buffer> free_;
  std::int64_t bytes_ = 0;
  std::atomic<std::int64_t>* held_bytes_;
};

}  // namespace detail

// `values` (contract.hpp's complex<double> entries, as qsim.hpp and simplify.hpp give them) as
// the executor's element type T: the real parts for float and double.
template <ContractionScalar T> std::vector<std::vector<T>> entries_as(const NetworkValues& values) {
  std::vector<std::vector<T>> entries;
  entries.reserve(values.size());
  for (const TensorValues& tensor : values) {
    std::vector<T> converted;
    converted.reserve(tensor.size());
    for (const std::complex<double>& v : tensor) {
      if constexpr (std::is_floating_point_v<T>) {
        converted.push_back(static_cast<T>(v.real()));
      } else {
        using Real = typename T::value_type;
        converted.emplace_back(static_cast<Real>(v.real()), static_cast<Real>(v.imag()));
      }
    }
    entries.push_back(std::move(converted));
  }
  return entries;
}

// Elements alive at the peak of one slice of `plan` (extracted inputs, intermediates and the
// permuted copies of a step's operands; the inputs themselves are read in place): the memory a
// thread needs, times the element size. Throws std::invalid_argument for a plan that does not fit
// `network`.
inline std::int64_t predicted_peak_elements(const Network& network, const SlicedPlan& plan) {
  validate_plan(network, plan, true, "predicted_peak_elements");
  return detail::compile_program(network, plan).predicted_peak_elements;
}

// Contracts `network` with the entries `inputs` (inputs[t] row-major over network.tensors[t], the
// last index fastest, as contract.hpp lays them out) along `plan`, returning the output over
// network.output. Callbacks (kspin/core/callbacks.hpp): on_begin(const ExecutorParameters&),
// on_step(const ContractionProgress&) (true stops: status stopped_by_callback) every
// progress_interval_s, on_end(const ContractionResult<T>&). An interrupt (Ctrl-C once a program
// installed kspin/core/interrupt.hpp's handler) ends it after the running slices' current step,
// status interrupted; the values then hold the slices done only. Throws std::invalid_argument
// for a bad network, plan (validate_plan; output indices may be sliced), input sizes, parameters
// or a predicted peak above memory_limit_bytes.
template <ContractionScalar T, class... Callbacks>
ContractionResult<T> contract(const Network& network, const std::vector<std::span<const T>>& inputs,
                              const SlicedPlan& plan, const ExecutorParameters& parameters, Callbacks&&... callbacks) {
  static_assert((hooks::HasAnyHook<std::remove_cvref_t<Callbacks>, ExecutorParameters, ContractionProgress,
                                   ContractionResult<T>> && ...),
                "a contract() callback needs on_begin(const ExecutorParameters&), on_step(const "
                "ContractionProgress&) or on_end(const ContractionResult<T>&)");
  constexpr std::string_view where = "contract";
  parameters.validate();
  validate_plan(network, plan, true, where);
  detail::require(inputs.size() == network.tensors.size(), where, "there are ", inputs.size(), " input arrays for ",
                  network.tensors.size(), " tensors");
  const detail::ExecutionProgram program = detail::compile_program(network, plan);
  for (std::size_t t = 0; t < inputs.size(); ++t)
    detail::require(static_cast<std::int64_t>(inputs[t].size()) == program.input_sizes[t], where, "input ", t, " has ",
                    inputs[t].size(), " values, its indices call for ", program.input_sizes[t]);
  const double element = static_cast<double>(sizeof(T));
  const bool by_blocks = detail::owns_output_blocks(program, static_cast<std::uint64_t>(parameters.threads),
                                                    parameters.workers);
  const double output_copies = by_blocks ? 1.0 : parameters.threads + 1.0;  // the output, and accumulators
  const double predicted = static_cast<double>(program.predicted_peak_elements) * element * parameters.threads +
                           static_cast<double>(program.output_size) * element * output_copies;
  const auto whole = [](double bytes) { return static_cast<std::int64_t>(std::min(bytes, 9e18)); };
  detail::require(parameters.memory_limit_bytes == 0 || predicted <= parameters.memory_limit_bytes, where,
                  "the plan needs about ", whole(predicted), " bytes on ", parameters.threads,
                  parameters.threads == 1 ? " thread" : " threads", ", above memory_limit_bytes ",
                  whole(parameters.memory_limit_bytes));
  (hooks::begin(callbacks, parameters), ...);

  // The units of work: slices, or output blocks of `per_unit` slices each. Unit u's sliced
  // values: u in mixed radix over `unit_positions` (the first slowest), then the unit's r-th
  // slice r over `inner_positions` (the summed sliced indices of a block).
  const std::size_t sliced_count = plan.sliced.size();
  std::vector<std::size_t> unit_positions, inner_positions;
  for (std::size_t k = 0; k < sliced_count; ++k)
    (by_blocks && program.output_sliced_strides[k] == 0 ? inner_positions : unit_positions).push_back(k);
  const std::uint64_t units = by_blocks ? program.output_blocks : program.slice_count;
  const std::uint64_t per_unit = program.slice_count / units;
  const std::uint64_t my_units = units / parameters.workers + (parameters.worker < units % parameters.workers ? 1 : 0);
  const std::uint64_t mine = my_units * per_unit;  // this worker's slices
  const auto threads = static_cast<std::uint64_t>(parameters.threads);
  const std::int64_t tasks =
      static_cast<std::int64_t>(std::min<std::uint64_t>(threads, std::max<std::uint64_t>(my_units, 1)));
  std::atomic<std::int64_t> held_bytes{0}, peak_bytes{0};
  const auto note_peak = [&] {
    const std::int64_t now = held_bytes.load();
    std::int64_t peak = peak_bytes.load();
    while (now > peak && !peak_bytes.compare_exchange_weak(peak, now)) {}
  };
  std::vector<std::vector<T>> accumulators(static_cast<std::size_t>(tasks));  // by slices: one per task
  ContractionResult<T> result;
  if (by_blocks) {  // the tasks add into the output itself
    result.values.assign(static_cast<std::size_t>(program.output_size), T{});
    held_bytes.fetch_add(program.output_size * static_cast<std::int64_t>(sizeof(T)));
    note_peak();
  }
  std::vector<double> permute_seconds(static_cast<std::size_t>(tasks), 0), product_seconds(static_cast<std::size_t>(tasks), 0);
  std::atomic<std::uint64_t> done{0};
  std::atomic<bool> stopped_by_callback{false};
  std::mutex callback_mutex;
  const Stopwatch clock;
  double next_report = parameters.progress_interval_s;

  const auto task = [&](std::int64_t task_index, const StopToken& token) {
    detail::BufferPool<T> pool(held_bytes);
    T* accumulator = result.values.data();  // by blocks: the task's blocks of the output itself
    if (!by_blocks) {
      std::vector<T>& own = accumulators[static_cast<std::size_t>(task_index)];
      own.assign(static_cast<std::size_t>(program.output_size), T{});
      held_bytes.fetch_add(program.output_size * static_cast<std::int64_t>(sizeof(T)));
      accumulator = own.data();
    }
    using Buffer = typename detail::BufferPool<T>::Buffer;
    std::vector<Buffer> owned(program.tensor_sizes.size());
    std::vector<const T*> data(program.tensor_sizes.size(), nullptr);
    std::vector<std::int64_t> value(sliced_count, 0);
    double permuting = 0, multiplying = 0;
    const auto decode = [&](std::uint64_t rest, const std::vector<std::size_t>& positions) {
      for (std::size_t p = positions.size(); p-- > 0;) {
        const std::size_t k = positions[p];
        const auto d = static_cast<std::uint64_t>(network.dimensions[static_cast<std::size_t>(plan.sliced[k])]);
        value[k] = static_cast<std::int64_t>(rest % d);
        rest /= d;
      }
    };
    for (std::uint64_t q = 0;; ++q) {
      // The task's q-th slice: the r-th slice of unit u = worker + j * workers.
      const std::uint64_t j = static_cast<std::uint64_t>(task_index) + (q / per_unit) * threads, r = q % per_unit;
      if (j >= my_units || token.stop_requested()) break;
      decode(parameters.worker + j * parameters.workers, unit_positions);
      decode(r, inner_positions);
      Stopwatch timer;
      for (std::size_t t = 0; t < inputs.size(); ++t) {
        if (!program.input_extracted[t]) {
          data[t] = inputs[t].data();
          continue;
        }
        std::int64_t base = 0;
        for (std::size_t k = 0; k < sliced_count; ++k) base += value[k] * program.input_sliced_strides[t][k];
        owned[t] = pool.acquire(program.tensor_sizes[t]);
        detail::run_gather(program.input_gathers[t], inputs[t].data() + base, owned[t].data.get());
        data[t] = owned[t].data.get();
      }
      note_peak();
      permuting += timer.elapsed_s();
      bool abandoned = false;
      for (std::size_t s = 0; s < program.steps.size(); ++s) {
        if (token.stop_requested()) {
          abandoned = true;
          break;
        }
        const detail::StepKernel& step = program.steps[s];
        const std::size_t created = inputs.size() + s;
        timer.restart();
        const T* x = data[static_cast<std::size_t>(step.x)];
        const T* y = data[static_cast<std::size_t>(step.y)];
        Buffer x_copy, y_copy;
        if (step.permute_x) {
          x_copy = pool.acquire(step.x_gather.size);
          detail::run_gather(step.x_gather, x, x_copy.data.get());
          x = x_copy.data.get();
        }
        if (step.permute_y) {
          y_copy = pool.acquire(step.y_gather.size);
          detail::run_gather(step.y_gather, y, y_copy.data.get());
          y = y_copy.data.get();
        }
        owned[created] = pool.acquire(step.result_size);
        note_peak();
        permuting += timer.elapsed_s();
        timer.restart();
        detail::run_step(step, x, y, owned[created].data.get());
        multiplying += timer.elapsed_s();
        data[created] = owned[created].data.get();
        pool.release(std::move(x_copy));
        pool.release(std::move(y_copy));
        for (const Index id : {step.x, step.y}) {
          pool.release(std::move(owned[static_cast<std::size_t>(id)]));
          data[static_cast<std::size_t>(id)] = nullptr;
        }
      }
      if (abandoned) {
        for (Buffer& buffer : owned) pool.release(std::move(buffer));
        break;
      }
      timer.restart();
      const std::size_t last = program.tensor_sizes.size() - 1;
      const T* slice_result = data[last] != nullptr ? data[last] : inputs[last].data();
      Buffer ordered;
      if (!program.final_in_place) {
        ordered = pool.acquire(program.slice_result_size);
        note_peak();
        detail::run_gather(program.final_gather, slice_result, ordered.data.get());
        slice_result = ordered.data.get();
      }
      std::int64_t base = 0;
      for (std::size_t k = 0; k < sliced_count; ++k) base += value[k] * program.output_sliced_strides[k];
      detail::run_accumulate(program.accumulate, slice_result, accumulator + base);
      pool.release(std::move(ordered));
      for (Buffer& buffer : owned) pool.release(std::move(buffer));
      permuting += timer.elapsed_s();
      const std::uint64_t finished = done.fetch_add(1) + 1;
      if (task_index == 0) {
        const double elapsed = clock.elapsed_s();
        if (elapsed >= next_report && sizeof...(Callbacks) > 0) {
          next_report = elapsed + parameters.progress_interval_s;
          ContractionProgress progress;
          progress.slices_done = finished;
          progress.slices = mine;
          progress.elapsed_s = elapsed;
          progress.slices_per_s = elapsed > 0 ? static_cast<double>(finished) / elapsed : 0;
          progress.seconds_left = progress.slices_per_s > 0 ? static_cast<double>(mine - finished) / progress.slices_per_s : 0;
          std::lock_guard lock(callback_mutex);
          bool stop = false;
          ((stop = hooks::step(callbacks, progress) || stop), ...);
          if (stop) {
            stopped_by_callback = true;
            token.request_stop();
          }
        }
      }
    }
    permute_seconds[static_cast<std::size_t>(task_index)] = permuting;
    product_seconds[static_cast<std::size_t>(task_index)] = multiplying;
  };
  PoolOptions pool_options;
  pool_options.threads = static_cast<int>(tasks);
  pool_options.task_limit = tasks;
  const PoolReport report = run_pool(pool_options, clock, task);

  if (!by_blocks) result.values.assign(static_cast<std::size_t>(program.output_size), T{});
  for (const std::vector<T>& accumulator : accumulators)  // in task order: the same sum every run
    if (!accumulator.empty())
      for (std::size_t e = 0; e < accumulator.size(); ++e) result.values[e] += accumulator[e];
  result.slices = mine;
  result.slices_done = done.load();
  result.seconds = clock.elapsed_s();
  result.multiply_adds = program.multiply_adds_per_slice * static_cast<double>(result.slices_done);
  result.gflops = result.seconds > 0 ? result.multiply_adds * real_flops_per_multiply_add<T> / result.seconds / 1e9 : 0;
  for (std::size_t k = 0; k < permute_seconds.size(); ++k) {
    result.permute_seconds += permute_seconds[k];
    result.product_seconds += product_seconds[k];
  }
  result.peak_bytes = peak_bytes.load();
  if (result.slices_done < mine)
    result.status = stopped_by_callback.load() ? Status::stopped_by_callback
                    : report.interrupted       ? Status::interrupted
                                               : Status::stopped_by_callback;
  (hooks::end(callbacks, result), ...);
  return result;
}

// The same with each input as a std::vector.
template <ContractionScalar T, class... Callbacks>
ContractionResult<T> contract(const Network& network, const std::vector<std::vector<T>>& inputs, const SlicedPlan& plan,
                              const ExecutorParameters& parameters, Callbacks&&... callbacks) {
  std::vector<std::span<const T>> views;
  views.reserve(inputs.size());
  for (const std::vector<T>& values : inputs) views.emplace_back(values.data(), values.size());
  return contract(network, views, plan, parameters, std::forward<Callbacks>(callbacks)...);
}

}  // namespace kspin::tnco
