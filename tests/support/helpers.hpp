// Test support: seeded random data (from kspin::Rng, so a seed gives the same data with any
// standard library) and the literal (brute-force) sums the engine is checked against. Includes
// core only: a family's tests include their family's header.
#pragma once

#include <kspin/core/core.hpp>

#include <cmath>
#include <complex>
#include <functional>
#include <vector>

namespace kspin::testing {

template <class S> S random_scalar(Rng& rng, double low = -1.0, double high = 1.0) {
  if constexpr (is_complex_v<S>) {
    using Real = typename S::value_type;
    const Real re = static_cast<Real>(uniform(rng, low, high));
    const Real im = static_cast<Real>(uniform(rng, low, high));
    return S(re, im);
  } else {
    return static_cast<S>(uniform(rng, low, high));
  }
}

template <class S> Matrix<S> random_matrix(Index rows, Index cols, Rng& rng, double low = -1.0,
                                           double high = 1.0) {
  Matrix<S> m(rows, cols);
  for (Index i = 0; i < m.size(); ++i) m(i) = random_scalar<S>(rng, low, high);
  return m;
}

template <class S> Vector<S> random_vector(Index size, Rng& rng, double low = -1.0, double high = 1.0) {
  return random_matrix<S>(size, 1, rng, low, high);
}

inline Matrix<double> random_ising(Index rows, Index cols, Rng& rng) {
  Matrix<double> m(rows, cols);
  for (Index i = 0; i < m.size(); ++i) m(i) = rng.bernoulli(0.5) ? 1.0 : -1.0;
  return m;
}

// Erdos-Renyi style graph with edge probability p and weights drawn from {+1} or [-1, 1].
inline std::vector<WeightedEdge> random_edges(Index n, double p, Rng& rng, bool signed_weights) {
  std::vector<WeightedEdge> edges;
  for (Index u = 0; u < n; ++u) {
    for (Index v = u + 1; v < n; ++v) {
      if (rng.bernoulli(p)) edges.push_back({u, v, signed_weights ? uniform(rng, -1.0, 1.0) : 1.0});
    }
  }
  return edges;
}

// Calls visit(path) for every index tuple (j_0, ..., j_k) in [0, n)^{k+1}: k+1 nested loops.
inline void for_each_path(Index n, Index k, const std::function<void(const std::vector<Index>&)>& visit) {
  std::vector<Index> path(static_cast<std::size_t>(k + 1), 0);
  std::function<void(std::size_t)> loop = [&](std::size_t depth) {
    if (depth == path.size()) {
      visit(path);
      return;
    }
    for (Index j = 0; j < n; ++j) {
      path[depth] = j;
      loop(depth + 1);
    }
  };
  loop(0);
}

// A literal sum and the sum of the absolute values of its terms (the scale of rounding error).
template <class S> struct LiteralSum {
  S value = S(0);
  double magnitude = 0.0;
  void add(S term) {
    value += term;
    magnitude += static_cast<double>(std::abs(term));
  }
};

// sum_k sum_{j0..jk} L^{(k)}_{j0..jk} s^0_{j0} ... s^k_{jk} with L given as a callable of the path.
template <class S>
LiteralSum<S> literal_chain(const Matrix<S>& spins, const std::function<S(const std::vector<Index>&)>& path_reward) {
  LiteralSum<S> sum;
  for (Index k = 0; k < spins.cols(); ++k) {
    for_each_path(spins.rows(), k, [&](const std::vector<Index>& path) {
      S term = path_reward(path);
      for (std::size_t m = 0; m < path.size(); ++m) term *= spins(path[m], static_cast<Index>(m));
      sum.add(term);
    });
  }
  return sum;
}

}  // namespace kspin::testing

#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace kspin::testing {

// A file name under the system's temporary folder, the file removed at the end of the scope. The
// name holds the process id, so that tests run side by side (ctest -j, other checkouts) do not
// share one.
struct TemporaryFile {
  std::string path;
  explicit TemporaryFile(const std::string& name)
      : path((std::filesystem::temp_directory_path() / ("kspin_" + name + "_" + std::to_string(getpid()))).string()) {}
  ~TemporaryFile() {
    std::error_code ignored;
    std::filesystem::remove(path, ignored);
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
};

// Matches an exception of type E whose message contains every given fragment.
template <class E> class MessageContains : public Catch::MatcherBase<E> {
 public:
  explicit MessageContains(std::vector<std::string> fragments) : fragments_(std::move(fragments)) {}
  bool match(const E& error) const override {
    const std::string message = error.what();
    for (const std::string& fragment : fragments_) {
      if (message.find(fragment) == std::string::npos) return false;
    }
    return true;
  }
  std::string describe() const override {
    std::string text = "message contains";
    for (const std::string& fragment : fragments_) text += " \"" + fragment + "\"";
    return text;
  }

 private:
  std::vector<std::string> fragments_;
};

}  // namespace kspin::testing

// The expression throws std::invalid_argument (bad input) and its message names every fragment.
#define REQUIRE_INVALID(expr, ...) \
  REQUIRE_THROWS_MATCHES(expr, std::invalid_argument,     \
                         ::kspin::testing::MessageContains<std::invalid_argument>({__VA_ARGS__}))

// The expression throws std::runtime_error (a file or I/O failure, not bad input) and its message
// names every fragment. (std::invalid_argument is no runtime_error, so bad input does not match.)
#define REQUIRE_RUNTIME_ERROR(expr, ...) \
  REQUIRE_THROWS_MATCHES(expr, std::runtime_error,     \
                         ::kspin::testing::MessageContains<std::runtime_error>({__VA_ARGS__}))
