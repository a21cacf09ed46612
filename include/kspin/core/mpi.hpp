// kspin/core/mpi.hpp - the programs' place in an MPI job, for work spread over ranks (RL seed
// sweeps, Max-Cut search portfolios): one session, its exit, and the few collectives the
// families use. Not part of <kspin/kspin.hpp>: a program includes it, and defines KSPIN_WITH_MPI=1
// and links MPI::MPI_CXX when built with MPI (Debian's libopenmpi-dev; CMake's KSPIN_WITH_MPI).
//
// A program started by mpirun / srun (detected from the launcher's environment:
// OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK) calls MPI_Init through session() once, and
// MPI_Finalize runs at exit. Started without a launcher it is rank 0 of 1, with or without MPI
// support; a build without MPI support refuses a launch by mpirun (every rank would do all the
// work).
#pragma once

#include "kspin/core/interrupt.hpp"

#include <complex>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <type_traits>
#include <vector>

#if KSPIN_WITH_MPI
#include <mpi.h>
#endif

namespace kspin::mpi {

namespace detail {
template <class T> struct RealPart { using type = T; };
template <class T> struct RealPart<std::complex<T>> { using type = T; };
}  // namespace detail

// The process's place in the job (rank 0 of 1 without one).
struct Session {
  int rank = 0;
  int size = 1;
  bool active = false;  // MPI_Init ran
};

inline bool launched_by_mpi() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr ||
         std::getenv("PMIX_RANK") != nullptr;
}

// The session, started on first use.
inline const Session& session() {
  static const Session started = [] {
    Session s;
#if KSPIN_WITH_MPI
    if (launched_by_mpi()) {
      // FUNNELED: a program may run threads beside the one that calls MPI (kspin-maxcut searches on
      // one thread while its main thread exchanges), as long as only that one calls it.
      int provided = MPI_THREAD_SINGLE;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      if (provided < MPI_THREAD_FUNNELED)
        throw std::runtime_error("this MPI library does not allow threads beside the one calling it "
                                 "(MPI_THREAD_FUNNELED)");
      MPI_Comm_rank(MPI_COMM_WORLD, &s.rank);
      MPI_Comm_size(MPI_COMM_WORLD, &s.size);
      s.active = true;
      std::atexit([] { MPI_Finalize(); });
    }
#else
    if (launched_by_mpi())
      throw std::invalid_argument("started by an MPI launcher, but this build has no MPI support "
                                  "(rebuild with libopenmpi-dev installed, -DKSPIN_WITH_MPI=ON)");
#endif
    return s;
  }();
  return started;
}

// A program's exit code on every rank; under MPI a failing rank takes the job down with it
// (MPI_Abort), so that the other ranks do not wait for it forever. An interrupt's exit code
// (kspin/core/interrupt.hpp: the run ended with its best result written) is not a failure: the
// ranks finish normally.
inline int finish(int code) {
#if KSPIN_WITH_MPI
  const Session& s = session();
  // 130 / 143 also on a rank whose own flag is unset: its status came from another rank's stop
  const bool interrupted = code == 128 + SIGINT || code == 128 + SIGTERM;
  if (s.active && s.size > 1 && code != 0 && !interrupted) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  return code;
}

// The rank holding the largest `value` (the lowest such rank on ties), on every rank; 0 alone.
inline int rank_of_largest(double value) {
#if KSPIN_WITH_MPI
  const Session& s = session();
  if (s.active && s.size > 1) {
    struct {
      double value;
      int rank;
    } mine{value, s.rank}, best{};
    MPI_Allreduce(&mine, &best, 1, MPI_DOUBLE_INT, MPI_MAXLOC, MPI_COMM_WORLD);
    return best.rank;
  }
#endif
  (void)value;
  return 0;
}

// Rank `root`'s values on every rank (`values` has the same size everywhere); T is copied as bytes.
template <class T> void broadcast(std::vector<T>& values, int root) {
  static_assert(std::is_trivially_copyable_v<T>, "kspin::mpi::broadcast copies the values as bytes");
#if KSPIN_WITH_MPI
  const Session& s = session();
  if (s.active && s.size > 1)
    MPI_Bcast(values.data(), static_cast<int>(values.size() * sizeof(T)), MPI_BYTE, root, MPI_COMM_WORLD);
#endif
  (void)values;
  (void)root;
}

// Waits until every rank has called it (no-op on one rank).
inline void barrier() {
#if KSPIN_WITH_MPI
  const Session& s = session();
  if (s.active && s.size > 1) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

// The largest `value` over the ranks, on every rank.
inline double max(double value) {
#if KSPIN_WITH_MPI
  const Session& s = session();
  if (s.active && s.size > 1) {
    double largest = 0;
    MPI_Allreduce(&value, &largest, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    return largest;
  }
#endif
  return value;
}

// The sum of `value` over the ranks, on every rank.
inline std::int64_t sum(std::int64_t value) {
#if KSPIN_WITH_MPI
  const Session& s = session();
  if (s.active && s.size > 1) {
    std::int64_t total = 0;
    MPI_Allreduce(&value, &total, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
    return total;
  }
#endif
  return value;
}

// The element-wise sum of `values` over the ranks, into rank `root`'s `values` (the others' are
// left as they were); float, double and std::complex of them (`values` has the same size on
// every rank). One MPI_Reduce: the order of the additions is MPI's, fixed for a given job size.
template <class T> void sum_to_root(std::vector<T>& values, int root) {
  using Real = typename detail::RealPart<T>::type;
  static_assert(std::is_same_v<Real, float> || std::is_same_v<Real, double>,
                "kspin::mpi::sum_to_root sums float, double or std::complex of them");
#if KSPIN_WITH_MPI
  const Session& s = session();
  if (s.active && s.size > 1) {
    const int count = static_cast<int>(values.size() * (sizeof(T) / sizeof(Real)));
    const MPI_Datatype type = std::is_same_v<Real, float> ? MPI_FLOAT : MPI_DOUBLE;
    if (s.rank == root) MPI_Reduce(MPI_IN_PLACE, values.data(), count, type, MPI_SUM, root, MPI_COMM_WORLD);
    else MPI_Reduce(values.data(), nullptr, count, type, MPI_SUM, root, MPI_COMM_WORLD);
  }
#endif
  (void)values;
  (void)root;
}

}  // namespace kspin::mpi
