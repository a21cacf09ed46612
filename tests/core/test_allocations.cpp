// The hot path allocates nothing once a ChainWorkspace (or a SpinProblem) has warmed up: neither
// Eigen heap memory (EIGEN_RUNTIME_NO_MALLOC turns any into an exception here) nor operator new
// (error messages, std::vector, ...), which this executable counts. Built as its own test program
// because both hooks are global.
#define EIGEN_RUNTIME_NO_MALLOC
#if defined(__GNUC__) && !defined(__clang__)
// GCC flags free() in a replacement operator delete as "mismatched" with the library's new.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
#include <cstdlib>
#include <new>
#include <stdexcept>

struct EigenAllocation : std::runtime_error {
  using std::runtime_error::runtime_error;
};
#define eigen_assert(condition)                                                        \
  do {                                                                                 \
    if (!(condition)) throw EigenAllocation("Eigen assertion failed: " #condition);    \
  } while (false)

#include "support/helpers.hpp"

#include <catch2/catch.hpp>

namespace {
bool counting = false;
std::size_t news = 0;
}  // namespace

// AddressSanitizer owns operator new/delete; replacing them under it breaks its bookkeeping, so a
// sanitized build checks Eigen's allocations only.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool counts_operator_new = false;
#else
constexpr bool counts_operator_new = true;
void* operator new(std::size_t size) {
  if (counting) ++news;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif

using namespace kspin;
using namespace kspin::testing;

namespace {
// Calls f once to warm up, then again with Eigen allocation forbidden and operator new counted.
template <class F> std::size_t allocations_of(F&& f) {
  f();
  news = 0;
  counting = true;
  Eigen::internal::set_is_malloc_allowed(false);
  try {
    f();
  } catch (...) {
    Eigen::internal::set_is_malloc_allowed(true);
    counting = false;
    throw;
  }
  Eigen::internal::set_is_malloc_allowed(true);
  counting = false;
  return news;
}
}  // namespace

TEST_CASE("the engine and SpinProblem allocate nothing after warm-up", "[allocations]") {
  std::mt19937_64 rng(1);
  const Index n = 50, replicas = 8;
  GraphCouplingParameters parameters;
  parameters.gamma = 0.9;
  parameters.normalization = CouplingNormalization::max_degree;
  const auto tensor = graph_replica_tensor(n, random_edges(n, 0.2, rng, true), parameters);
  auto user = make_local_energy<double>(n, [](ConstVectorRef<double> x, VectorRef<double> g) {
    g = 2.0 * x;
    return x.squaredNorm();
  });
  const auto hamiltonian = make_hamiltonian(tensor, IsingQuadratic<double>(tensor.adjacency()),
                                            LinearField<double>(random_vector<double>(n, rng)), user);
  const Matrix<double> spins = random_matrix<double>(n, replicas, rng);
  Matrix<double> grad(n, replicas);
  ChainWorkspace<double> work;
  CHECK(allocations_of([&] { energy_with_gradient(hamiltonian, spins, grad, work); }) == 0);
  CHECK(allocations_of([&] { energy(hamiltonian, spins, work); }) == 0);

  const auto factored = make_hamiltonian(FactoredPathTensor<DenseTransfer<double>>(
      DenseTransfer<double>(random_matrix<double>(n, n, rng)), random_vector<double>(replicas, rng),
      random_vector<double>(n, rng), random_matrix<double>(n, replicas, rng)));
  CHECK(allocations_of([&] { energy_with_gradient(factored, spins, grad, work); }) == 0);

  const auto segment = make_hamiltonian(SegmentRewardTensor<double>(random_vector<double>(n, rng), 0.99));
  CHECK(allocations_of([&] { energy_with_gradient(segment, spins, grad, work); }) == 0);

  auto problem = make_problem(hamiltonian, Box<double>{});
  CHECK(allocations_of([&] { problem.evaluate_with_gradient(spins, grad); }) == 0);
}

TEST_CASE("the allocation probe itself detects allocations", "[allocations]") {
  CHECK_THROWS_AS(allocations_of([] { Matrix<double> m(10, 10); }), EigenAllocation);
  if (counts_operator_new) CHECK(allocations_of([] { std::vector<int> v(3); }) == 1);
}
