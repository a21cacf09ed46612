// kspin/maxcut/elite.hpp - a pool of the best distinct partitions and the crossover that
// recombines two of them (the memetic layer above Breakout Local Search).
#pragma once

#include "kspin/core/error.hpp"
#include "kspin/core/random.hpp"
#include "kspin/maxcut/graph_io.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace kspin::maxcut {

// Partitions are stored with x_0 = +1: x and -x are the same cut.
class ElitePool {
 public:
  explicit ElitePool(Index capacity) : capacity_(capacity) {
    kspin::detail::require(capacity >= 1, "ElitePool", "capacity must be >= 1");
  }

  // Inserts unless an equal partition is held or the pool is full of better ones (then the worst
  // is replaced). Returns whether it was inserted.
  bool insert(const Spins& spins, double cut) {
    Spins normalized = spins;
    if (!normalized.empty() && normalized[0] < 0)
      for (std::int8_t& s : normalized) s = static_cast<std::int8_t>(-s);
    for (const Member& m : members_)
      if (m.cut == cut && m.spins == normalized) return false;
    if (static_cast<Index>(members_.size()) < capacity_) {
      members_.push_back({std::move(normalized), cut});
      return true;
    }
    const auto worst = std::min_element(members_.begin(), members_.end(),
                                        [](const Member& a, const Member& b) { return a.cut < b.cut; });
    if (cut <= worst->cut) return false;
    *worst = {std::move(normalized), cut};
    return true;
  }

  Index size() const { return static_cast<Index>(members_.size()); }
  const Spins& spins(Index i) const { return members_[i].spins; }
  double cut(Index i) const { return members_[i].cut; }

  // A child of two distinct random members: the vertices on which they agree keep their side,
  // the others are drawn at random (uniform crossover on aligned parents). Needs size() >= 2.
  void crossover(Rng& rng, Spins& child) const {
    kspin::detail::require(size() >= 2, "ElitePool::crossover", "needs at least 2 members");
    const auto a = static_cast<Index>(rng.uniform_index(static_cast<std::uint64_t>(size())));
    auto b = static_cast<Index>(rng.uniform_index(static_cast<std::uint64_t>(size() - 1)));
    if (b >= a) ++b;
    const Spins& x = members_[a].spins;
    const Spins& y = members_[b].spins;
    child.resize(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) child[i] = x[i] == y[i] ? x[i] : ((rng() >> 63) ? 1 : -1);
  }

 private:
  struct Member {
    Spins spins;
    double cut;
  };
  Index capacity_;
  std::vector<Member> members_;
};

}  // namespace kspin::maxcut
