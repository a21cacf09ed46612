// kspin/rl/tabular/finite_mdp.hpp - finite MDPs given by their model, and the App. B examples
// (Fig. 3 for gamma = 1, Fig. 4 for gamma < 1) as such models for value iteration and Q-learning.
#pragma once

#include "kspin/rl/common.hpp"
#include "kspin/rl/env/toy_mdps.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

namespace kspin::rl {

struct FiniteTransition {
  Index next = 0;
  double probability = 0;
  double reward = 0;  // R(s, a, s')
};

// States 0..state_count-1; a terminal state is absorbing with value 0 and takes no actions. Every
// live state has every action; outcomes(s, a) lists the successors with their probabilities.
struct FiniteMdp {
  std::string name;
  Index state_count = 0;
  Index action_count = 0;
  std::vector<bool> terminal;
  std::vector<std::vector<FiniteTransition>> transitions;  // index s * action_count + a
  std::vector<double> action_values;                       // what action index a stands for (e.g. the demand)
  Index start_state = 0;                                   // where Q-learning episodes start

  const std::vector<FiniteTransition>& outcomes(Index s, Index a) const {
    return transitions[static_cast<std::size_t>(s * action_count + a)];
  }
  std::vector<FiniteTransition>& outcomes(Index s, Index a) {
    return transitions[static_cast<std::size_t>(s * action_count + a)];
  }
  bool is_terminal(Index s) const { return terminal[static_cast<std::size_t>(s)]; }

  void validate() const {
    constexpr const char* where = "FiniteMdp";
    detail::require(state_count >= 1 && action_count >= 1, where, "state_count and action_count must be >= 1");
    detail::require(static_cast<Index>(terminal.size()) == state_count, where, "terminal must have state_count entries");
    detail::require(static_cast<Index>(transitions.size()) == state_count * action_count, where,
                    "transitions must have state_count * action_count entries");
    detail::require(static_cast<Index>(action_values.size()) == action_count, where,
                    "action_values must have action_count entries");
    detail::require(start_state >= 0 && start_state < state_count, where, "start_state out of range");
    for (Index s = 0; s < state_count; ++s) {
      if (is_terminal(s)) continue;
      for (Index a = 0; a < action_count; ++a) {
        double total = 0;
        for (const FiniteTransition& t : outcomes(s, a)) {
          detail::require(t.next >= 0 && t.next < state_count, where, "state ", s, " action ", a,
                          " leads to a state out of range");
          detail::require(std::isfinite(t.probability) && t.probability >= 0, where, "state ", s, " action ", a,
                          " has a negative or non-finite probability");
          detail::require(std::isfinite(t.reward), where, "state ", s, " action ", a, " has a non-finite reward");
          total += t.probability;
        }
        detail::require(std::abs(total - 1.0) <= 1e-12, where, "the probabilities of state ", s, " action ", a,
                        " sum to ", total, ", not 1");
      }
    }
  }
};

inline FiniteMdp make_finite_mdp(std::string name, Index state_count, Index action_count) {
  FiniteMdp mdp;
  mdp.name = std::move(name);
  mdp.state_count = state_count;
  mdp.action_count = action_count;
  mdp.terminal.assign(static_cast<std::size_t>(state_count), false);
  mdp.transitions.resize(static_cast<std::size_t>(state_count * action_count));
  mdp.action_values.resize(static_cast<std::size_t>(action_count));
  for (Index a = 0; a < action_count; ++a) mdp.action_values[static_cast<std::size_t>(a)] = static_cast<double>(a);
  return mdp;
}

// Fig. 3a / 4a: state 0 terminal, state 1 live; action 0 stays (reward c), action 1 goes to 0
// (reward b). The same model as ShortestPathParameters.
inline FiniteMdp shortest_path_mdp(const ShortestPathParameters& p) {
  p.validate();
  FiniteMdp mdp = make_finite_mdp("shortest-path", 2, 2);
  mdp.terminal[0] = true;
  mdp.outcomes(1, ShortestPathParameters::stay) = {{1, 1.0, p.c}};
  mdp.outcomes(1, ShortestPathParameters::go) = {{0, 1.0, p.b}};
  mdp.start_state = 1;
  return mdp;
}

// Fig. 3b / 4b: state 1 demands a from a grid and receives a; the victim refuses (terminal 0)
// with probability a, stays with 1 - a (BlackmailerParameters). The grid holds `demands` values
// 1, 1 - h, ..., min_demand (h = (1 - min_demand) / (demands - 1)), largest first, so that
// value iteration's tie-break (lowest index) prefers a = 1 where all demands are equally good.
inline FiniteMdp blackmailer_mdp(const BlackmailerParameters& p, Index demands = 11) {
  p.validate();
  detail::require(demands >= 2, "blackmailer_mdp", "demands must be >= 2");
  FiniteMdp mdp = make_finite_mdp("blackmailer", 2, demands);
  mdp.terminal[0] = true;
  for (Index a = 0; a < demands; ++a) {
    const double demand = 1.0 - (1.0 - p.min_demand) * static_cast<double>(a) / static_cast<double>(demands - 1);
    mdp.action_values[static_cast<std::size_t>(a)] = demand;
    mdp.outcomes(1, a) = {{0, demand, demand}, {1, 1.0 - demand, demand}};
  }
  mdp.start_state = 1;
  return mdp;
}

// Fig. 3c / 4c on finitely many points: `directions` rays at angles 2 pi j / directions, each with
// the points x_i = radius * alpha^i (i < depth) and a limit state that stands for the rest of the
// ray (the points alpha^depth x and below, never reaching 0). From x_i: stop -> terminal 0 with
// reward -c; continue -> x_{i+1} with reward -|x_i| (-c on a ray in the cone). From the last
// point, continue reaches the ray's limit state with the whole remaining reward of continuing
// forever outside the cone, -|x| / (1 - alpha) (-c inside the cone); the limit state continues to
// itself with reward 0 (-c inside the cone) or stops at -c. State 0 is terminal; ray j occupies
// states 1 + j (depth + 1) ... (depth + 1) (j + 1). Action 0 continues, action 1 stops.
struct OptimalStoppingGrid {
  Index directions = 8;
  Index depth = 12;
  double radius = 2.0;  // |x_0| on every ray
};

inline Index optimal_stopping_state(const OptimalStoppingGrid& grid, Index ray, Index point) {
  return 1 + ray * (grid.depth + 1) + point;  // point == depth: the limit state
}

inline double optimal_stopping_ray_angle(const OptimalStoppingGrid& grid, Index ray) {
  return 2.0 * std::numbers::pi * static_cast<double>(ray) / static_cast<double>(grid.directions);
}

inline FiniteMdp optimal_stopping_mdp(const OptimalStoppingParameters& p, const OptimalStoppingGrid& grid,
                                      double gamma = 1.0) {
  p.validate();
  constexpr const char* where = "optimal_stopping_mdp";
  detail::require(std::isfinite(gamma) && gamma > 0 && gamma <= 1, where, "gamma must lie in (0, 1]");
  detail::require(grid.directions >= 1 && grid.depth >= 1, where, "directions and depth must be >= 1");
  detail::require(std::isfinite(grid.radius) && grid.radius > 0, where, "radius must be finite and > 0");
  constexpr Index continue_action = OptimalStoppingParameters::continue_action;
  constexpr Index stop_action = OptimalStoppingParameters::stop_action;
  FiniteMdp mdp = make_finite_mdp("optimal-stopping", 1 + grid.directions * (grid.depth + 1), 2);
  mdp.terminal[0] = true;
  for (Index ray = 0; ray < grid.directions; ++ray) {
    const double angle = optimal_stopping_ray_angle(grid, ray);
    const bool cone = in_cone(p, std::cos(angle), std::sin(angle));
    for (Index point = 0; point <= grid.depth; ++point) {
      const Index s = optimal_stopping_state(grid, ray, point);
      mdp.outcomes(s, stop_action) = {{0, 1.0, -p.c}};
      if (point == grid.depth) {
        mdp.outcomes(s, continue_action) = {{s, 1.0, cone ? -p.c : 0.0}};
        continue;
      }
      const double norm = grid.radius * std::pow(p.alpha, static_cast<double>(point));
      const double reward = cone ? -p.c : (point + 1 == grid.depth ? -norm / (1.0 - gamma * p.alpha) : -norm);
      mdp.outcomes(s, continue_action) = {{s + 1, 1.0, reward}};
    }
  }
  mdp.start_state = optimal_stopping_state(grid, 0, 0);
  return mdp;
}

// The App. B examples by name ("shortest-path", "blackmailer", "optimal-stopping") with the
// figures' parameters: b = 1 and c = 0 for gamma = 1 (Fig. 3a), c = 2 (1 - gamma) b > (1 - gamma) b
// for gamma < 1 (Fig. 4a); demands 1, 0.9001, ..., 0.001; alpha = 0.5, c = 1, a cone of
// half-width pi/8 around angle 0, 8 rays of 12 points from radius 1.9.
inline FiniteMdp app_b_mdp(std::string_view problem, double gamma) {
  constexpr const char* where = "app_b_mdp";
  detail::require(std::isfinite(gamma) && gamma > 0 && gamma <= 1, where, "gamma must lie in (0, 1], got ", gamma);
  if (problem == "shortest-path") {
    ShortestPathParameters p;
    p.c = gamma < 1 ? 2.0 * (1.0 - gamma) * p.b : 0.0;
    return shortest_path_mdp(p);
  }
  if (problem == "blackmailer") return blackmailer_mdp(BlackmailerParameters{});
  if (problem == "optimal-stopping") {
    OptimalStoppingGrid grid;
    grid.radius = 1.9;
    return optimal_stopping_mdp(OptimalStoppingParameters{}, grid, gamma);
  }
  detail::fail(where, "unknown problem '", problem, "' (expected shortest-path, blackmailer or optimal-stopping)");
}

}  // namespace kspin::rl
