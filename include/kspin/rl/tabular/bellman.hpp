// kspin/rl/tabular/bellman.hpp - value iteration and Q-learning on a FiniteMdp, without and with
// the H-term, for the check of App. B (Bellman's equation has several fixed points; the H-term is
// claimed to select the terminating policy from every initial value).
//
// The H-term comes in two readings (TabularHTerm::mode):
//   segment_return  - the H-term exactly as Eq. 4-6 define it and the library's estimator
//                     computes it: H^pi(s, a) = -E[sum_{k<K} gamma^k R(mu_k) | s, a, then pi], the
//                     negated K-step segment return. The actor maximizes J - lambda H, i.e. picks
//                         pi_{t+1}(s) = argmax_a  Q_t(s, a) - lambda H^{pi_t}(s, a),
//                     and the critic evaluates it: V_{t+1}(s) = Q_t(s, pi_{t+1}(s)) with the plain
//                     Q_t(s, a) = sum P (R + gamma V_t(s')) (Eq. 6's critic has no H).
//                     H^pi is computed by the engine (TabularSegmentHamiltonian below): the
//                     segment Hamiltonian of Eq. 2-3 over the MDP's transitions (core's
//                     connected_segment_tensor) with the policy's probabilities as the spins; H^pi(s, a)
//                     is its gradient along the first step of (s, a)'s transitions.
//   paper_divergent - App. B's own computation: every live (non-terminal) state has H = -infinity
//                     (H(1) = -sum_{k>=1} b in B.1 (a)) and the terminal state H = 0, and lambda H
//                     is added to the successor's value inside Bellman's operator,
//                         V_{t+1}(s) = max_a sum P (R + gamma (V_t(s') + lambda H(s'))).
//                     Truncated at K steps: H(live) = -K r_max with r_max the largest |R| of the
//                     MDP (= -K b in (a), the paper's sum cut at K).
// Ties between actions keep the previous policy's action (policy iteration's rule, so that a
// policy changes only for a strictly better action); the first policy breaks ties toward index 0.
#pragma once

#include "kspin/core/hamiltonian.hpp"
#include "kspin/core/status.hpp"
#include "kspin/core/tensor.hpp"
#include "kspin/rl/common.hpp"
#include "kspin/rl/random.hpp"
#include "kspin/rl/tabular/finite_mdp.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

namespace kspin::rl {

enum class HTermMode { none, segment_return, paper_divergent };

struct TabularHTerm {
  HTermMode mode = HTermMode::none;
  double lambda = 0.125;      // importance of the H-term (Table 4: 2^-3), > 0
  Index segment_length = 16;  // K (Table 4: 16), >= 1

  void validate() const {
    constexpr const char* where = "TabularHTerm";
    detail::require(std::isfinite(lambda) && lambda > 0, where, "lambda must be finite and > 0");
    detail::require(segment_length >= 1, where, "segment_length must be >= 1");
  }
};

struct ValueIterationParameters {
  double gamma = 1.0;             // discount, in (0, 1]
  Index max_iterations = 100000;  // sweeps before giving up (>= 1)
  double tolerance = 1e-12;       // converged: max |V_{t+1} - V_t| <= tolerance and the policy unchanged
  double tie_tolerance = 1e-12;   // actions within this of the best count as tied (relative to 1 + |best|)
  TabularHTerm h_term;

  void validate() const {
    constexpr const char* where = "ValueIterationParameters";
    detail::require(std::isfinite(gamma) && gamma > 0 && gamma <= 1, where, "gamma must lie in (0, 1]");
    detail::require(max_iterations >= 1, where, "max_iterations must be >= 1");
    detail::require(std::isfinite(tolerance) && tolerance >= 0, where, "tolerance must be finite and >= 0");
    detail::require(std::isfinite(tie_tolerance) && tie_tolerance >= 0, where, "tie_tolerance must be finite and >= 0");
    if (h_term.mode != HTermMode::none) detail::validate_nested(h_term, where, "h_term");
  }
};

struct TabularResult {
  Vector<double> values;            // V per state (0 at terminal states)
  std::vector<Index> policy;        // the actor's action per state (-1 at terminal states)
  Index iterations = 0;             // sweeps done
  // converged: a sweep changed no action and no value by more than the tolerance;
  // iteration_limit: max_iterations sweeps without that.
  Status status = Status::iteration_limit;
  std::vector<Index> policy_change_iterations;  // sweeps at which the policy changed (the first policy: 0)
};

namespace detail {

inline double largest_reward(const FiniteMdp& mdp) {
  double largest = 0;
  for (const std::vector<FiniteTransition>& outcomes : mdp.transitions)
    for (const FiniteTransition& t : outcomes) largest = std::max(largest, std::abs(t.reward));
  return largest;
}

// sum_{s'} P(s'|s,a) (R + gamma (V(s') + penalty(s')))
template <class Penalty>
double backup(const FiniteMdp& mdp, Index s, Index a, const Vector<double>& values, double gamma, Penalty&& penalty) {
  double total = 0;
  for (const FiniteTransition& t : mdp.outcomes(s, a))
    total += t.probability * (t.reward + gamma * (values[t.next] + penalty(t.next)));
  return total;
}

// The argmax of score(a); ties (within tie_tolerance) keep `previous` if it is among the best,
// else the lowest index.
template <class Score> Index greedy_action(Index actions, Index previous, double tie_tolerance, Score&& score) {
  double best = score(0);
  Index best_action = 0;
  for (Index a = 1; a < actions; ++a) {
    const double value = score(a);
    if (value > best) {
      best = value;
      best_action = a;
    }
  }
  const double slack = tie_tolerance * (1.0 + std::abs(best));
  if (previous >= 0 && score(previous) >= best - slack) return previous;
  for (Index a = 0; a < actions; ++a)
    if (score(a) >= best - slack) return a;
  return best_action;
}

}  // namespace detail

// ---------------------------------------------------------------- the segment Hamiltonian
// The H-term of Eq. 4-6 on a FiniteMdp, through the engine. One spin per transition
// mu = (s, a, s') of a live state (terminal states have none, so a chain ends there); K = segment_length
// replicas; the connected tensor (kspin/core/tensor.hpp) with T(mu, mu') = [s'(mu) = s(mu')],
// a(mu) = 1 (every state starts a segment), R(mu) the reward and the Ising sign -1 (Eq. 3):
//     H(s) = -sum_k gamma^k sum_{mu_0..mu_k} a(mu_0) s^0_{mu_0} T s^1_{mu_1} ... T s^k_{mu_k} R(mu_k).
// With the spins s^k_mu = pi(a|s) P(s'|s, a) (the policy's probabilities; pi deterministic here),
// energy(H) = -sum_s E[sum_{k<K} gamma^k R_k | s, then pi], and the gradient along the first step,
// dH/ds^0_mu = -(R(mu) + E[sum_{1<=k<K} gamma^k R_k | mu, then pi]), gives the H-term of (s, a):
//     H^pi(s, a) = sum_{s'} P(s'|s, a) dH/ds^0_{(s,a,s')} = -E[sum_{k<K} gamma^k R_k | s, a, then pi].
// A plain value (copies of the MDP's transitions, no reference to the MDP); evaluate() keeps its
// scratch in locals, so one object may be shared between threads.
class TabularSegmentHamiltonian {
 public:
  TabularSegmentHamiltonian(const FiniteMdp& mdp, double gamma, Index segment_length)
      : states_(mdp.state_count), actions_(mdp.action_count), segment_length_(segment_length),
        hamiltonian_(make_hamiltonian(build_tensor(mdp, gamma))) {
    detail::require(segment_length >= 1, "TabularSegmentHamiltonian", "segment_length must be >= 1, got ", segment_length);
  }

  Index transition_count() const { return static_cast<Index>(steps_.size()); }
  Index segment_length() const { return segment_length_; }

  // The spins of a deterministic policy (one action per state, -1 or anything at terminal
  // states): s^k_mu = [a(mu) = policy(s(mu))] P(mu) on every replica k. transitions x K.
  Matrix<double> policy_spins(const std::vector<Index>& policy) const {
    detail::require(static_cast<Index>(policy.size()) == states_, "TabularSegmentHamiltonian",
                    "policy must have one action per state (", states_, "), got ", policy.size());
    Matrix<double> spins(transition_count(), segment_length_);
    for (Index m = 0; m < transition_count(); ++m) {
      const Step& step = steps_[static_cast<std::size_t>(m)];
      const bool taken = policy[static_cast<std::size_t>(step.state)] == step.action;
      spins.row(m).setConstant(taken ? step.probability : 0.0);
    }
    return spins;
  }

  // The H-term table H^pi(s, a) (states x actions; 0 at terminal states); returns the energy
  // -sum_s E[sum_{k<K} gamma^k R_k | s, then pi].
  double evaluate(const std::vector<Index>& policy, Matrix<double>& h_term) const {
    const Matrix<double> spins = policy_spins(policy);
    Matrix<double> spin_gradient(spins.rows(), spins.cols());
    const double total = energy_with_gradient(hamiltonian_, spins, spin_gradient);
    h_term.setZero(states_, actions_);
    for (Index m = 0; m < transition_count(); ++m) {
      const Step& step = steps_[static_cast<std::size_t>(m)];
      h_term(step.state, step.action) += step.probability * spin_gradient(m, 0);
    }
    return total;
  }

 private:
  struct Step {
    Index state = 0, action = 0;
    double probability = 0;
  };
  using Tensor = SegmentRewardTensor<double, SparseTransfer<double>>;

  Tensor build_tensor(const FiniteMdp& mdp, double gamma) {
    mdp.validate();
    std::vector<Transition> transitions;
    std::vector<double> rewards;
    for (Index s = 0; s < mdp.state_count; ++s) {
      if (mdp.is_terminal(s)) continue;
      for (Index a = 0; a < mdp.action_count; ++a)
        for (const FiniteTransition& t : mdp.outcomes(s, a)) {
          transitions.push_back({s, t.next});
          rewards.push_back(t.reward);
          steps_.push_back({s, a, t.probability});
        }
    }
    detail::require(!transitions.empty(), "TabularSegmentHamiltonian", "the MDP has no live state");
    const Vector<double> start = Vector<double>::Ones(mdp.state_count);
    return connected_segment_tensor(transitions, start, Eigen::Map<const Vector<double>>(rewards.data(), rewards.size()),
                                    gamma, -1.0);
  }

  Index states_, actions_, segment_length_;
  std::vector<Step> steps_;  // per transition: its state, action and probability
  Hamiltonian<Tensor> hamiltonian_;
};

// The paper's truncated H per state (paper_divergent): 0 at terminal states, -K r_max elsewhere.
inline Vector<double> paper_state_energy(const FiniteMdp& mdp, Index segment_length) {
  Vector<double> energy(mdp.state_count);
  const double live = -static_cast<double>(segment_length) * detail::largest_reward(mdp);
  for (Index s = 0; s < mdp.state_count; ++s) energy[s] = mdp.is_terminal(s) ? 0.0 : live;
  return energy;
}

// Value iteration from V_0 = initial_values (terminal entries are ignored and read as 0).
inline TabularResult value_iteration(const FiniteMdp& mdp, const Vector<double>& initial_values,
                                     const ValueIterationParameters& parameters) {
  constexpr const char* where = "value_iteration";
  mdp.validate();
  parameters.validate();
  detail::require(initial_values.size() == mdp.state_count, where, "initial_values must have ", mdp.state_count,
                  " entries, got ", initial_values.size());
  detail::require_finite(initial_values, where, "initial_values");
  const double gamma = parameters.gamma;
  const HTermMode mode = parameters.h_term.mode;
  const double lambda = parameters.h_term.lambda;
  const Vector<double> energy = paper_state_energy(mdp, parameters.h_term.segment_length);
  auto no_penalty = [](Index) { return 0.0; };
  auto paper_penalty = [&](Index s) { return lambda * energy[s]; };

  TabularResult result;
  result.values = initial_values;
  std::vector<Index> policy(static_cast<std::size_t>(mdp.state_count), -1);
  for (Index s = 0; s < mdp.state_count; ++s)
    if (mdp.is_terminal(s)) result.values[s] = 0;
  Vector<double> next(mdp.state_count);
  // H^pi depends on the policy only: evaluated (through the engine) when the policy changed
  std::optional<TabularSegmentHamiltonian> segment_hamiltonian;
  if (mode == HTermMode::segment_return)
    segment_hamiltonian.emplace(mdp, gamma, parameters.h_term.segment_length);
  Matrix<double> h_term;
  std::vector<Index> h_term_policy;  // the policy h_term was evaluated for
  for (Index iteration = 1; iteration <= parameters.max_iterations; ++iteration) {
    if (mode == HTermMode::segment_return && iteration > 1 && policy != h_term_policy) {
      segment_hamiltonian->evaluate(policy, h_term);
      h_term_policy = policy;
    }
    bool policy_changed = false;
    for (Index s = 0; s < mdp.state_count; ++s) {
      const std::size_t k = static_cast<std::size_t>(s);
      if (mdp.is_terminal(s)) {
        next[s] = 0;
        continue;
      }
      auto plain = [&](Index a) { return detail::backup(mdp, s, a, result.values, gamma, no_penalty); };
      Index chosen = 0;
      if (mode == HTermMode::paper_divergent) {
        auto score = [&](Index a) { return detail::backup(mdp, s, a, result.values, gamma, paper_penalty); };
        chosen = detail::greedy_action(mdp.action_count, policy[k], parameters.tie_tolerance, score);
        next[s] = score(chosen);
      } else if (mode == HTermMode::segment_return && iteration > 1) {
        auto score = [&](Index a) { return plain(a) - lambda * h_term(s, a); };
        chosen = detail::greedy_action(mdp.action_count, policy[k], parameters.tie_tolerance, score);
        next[s] = plain(chosen);
      } else {  // plain value iteration, and the first (plain greedy) policy of segment_return
        chosen = detail::greedy_action(mdp.action_count, policy[k], parameters.tie_tolerance, plain);
        next[s] = plain(chosen);
      }
      policy_changed = policy_changed || chosen != policy[k];
      policy[k] = chosen;
    }
    if (policy_changed) result.policy_change_iterations.push_back(iteration);
    const double change = (next - result.values).cwiseAbs().maxCoeff();
    result.values.swap(next);
    result.iterations = iteration;
    detail::require(result.values.allFinite(), where, "the values diverged (NaN or Inf)");
    if (!policy_changed && change <= parameters.tolerance) {
      result.status = Status::converged;
      break;
    }
  }
  result.policy = policy;
  return result;
}

// Whether the policy reaches a terminal state with probability 1 from `state`: every state it can
// reach from there can still reach a terminal state.
inline bool policy_terminates(const FiniteMdp& mdp, const std::vector<Index>& policy, Index state) {
  detail::require(static_cast<Index>(policy.size()) == mdp.state_count, "policy_terminates",
                  "policy must have one action per state");
  const std::size_t n = static_cast<std::size_t>(mdp.state_count);
  // states that can reach a terminal state (backward closure)
  std::vector<bool> can_finish(n, false);
  for (std::size_t s = 0; s < n; ++s) can_finish[s] = mdp.terminal[s];
  for (bool grew = true; grew;) {
    grew = false;
    for (Index s = 0; s < mdp.state_count; ++s) {
      if (can_finish[static_cast<std::size_t>(s)]) continue;
      for (const FiniteTransition& t : mdp.outcomes(s, policy[static_cast<std::size_t>(s)])) {
        if (t.probability > 0 && can_finish[static_cast<std::size_t>(t.next)]) {
          can_finish[static_cast<std::size_t>(s)] = grew = true;
          break;
        }
      }
    }
  }
  // every state reachable from `state` must be able to finish
  std::vector<bool> seen(n, false);
  std::vector<Index> stack{state};
  seen[static_cast<std::size_t>(state)] = true;
  while (!stack.empty()) {
    const Index s = stack.back();
    stack.pop_back();
    if (!can_finish[static_cast<std::size_t>(s)]) return false;
    if (mdp.is_terminal(s)) continue;
    for (const FiniteTransition& t : mdp.outcomes(s, policy[static_cast<std::size_t>(s)])) {
      if (t.probability > 0 && !seen[static_cast<std::size_t>(t.next)]) {
        seen[static_cast<std::size_t>(t.next)] = true;
        stack.push_back(t.next);
      }
    }
  }
  return true;
}

// Whether the policy's action at `state` reaches a terminal state in one step with probability 1.
inline bool terminates_immediately(const FiniteMdp& mdp, const std::vector<Index>& policy, Index state) {
  if (mdp.is_terminal(state)) return true;
  for (const FiniteTransition& t : mdp.outcomes(state, policy[static_cast<std::size_t>(state)]))
    if (t.probability > 0 && !mdp.is_terminal(t.next)) return false;
  return true;
}

// The fraction of live states at which the policy terminates at once (App. B's "terminating
// policy": go to 0, demand a = 1, jump to 0).
inline double immediate_termination_fraction(const FiniteMdp& mdp, const std::vector<Index>& policy) {
  double live = 0, terminating = 0;
  for (Index s = 0; s < mdp.state_count; ++s) {
    if (mdp.is_terminal(s)) continue;
    live += 1;
    terminating += terminates_immediately(mdp, policy, s) ? 1 : 0;
  }
  return live > 0 ? terminating / live : 1.0;
}

// ---------------------------------------------------------------- Q-learning
struct QLearningParameters {
  double gamma = 1.0;           // discount, in (0, 1]
  double learning_rate = 0.1;   // alpha, in (0, 1]
  double epsilon = 0.2;         // epsilon-greedy exploration, in [0, 1]
  Index episodes = 2000;        // >= 1; each starts at a uniformly drawn live state
  Index max_episode_steps = 50; // >= 1
  std::uint64_t seed = 0;
  TabularHTerm h_term;          // none or paper_divergent (segment_return needs the model: value_iteration)

  void validate() const {
    constexpr const char* where = "QLearningParameters";
    detail::require(std::isfinite(gamma) && gamma > 0 && gamma <= 1, where, "gamma must lie in (0, 1]");
    detail::require(std::isfinite(learning_rate) && learning_rate > 0 && learning_rate <= 1, where,
                    "learning_rate must lie in (0, 1]");
    detail::require(std::isfinite(epsilon) && epsilon >= 0 && epsilon <= 1, where, "epsilon must lie in [0, 1]");
    detail::require(episodes >= 1 && max_episode_steps >= 1, where, "episodes and max_episode_steps must be >= 1");
    detail::require(h_term.mode != HTermMode::segment_return, where,
                    "h_term.mode segment_return is available in value_iteration only (it needs the model)");
    if (h_term.mode != HTermMode::none) detail::validate_nested(h_term, where, "h_term");
  }
};

struct QLearningResult {
  Matrix<double> q;            // states x actions (0 rows at terminal states)
  std::vector<Index> policy;   // greedy action per state (-1 at terminal states; ties: lowest index)
};

// Tabular Q-learning (Watkins) on transitions sampled from the model:
//     Q(s, a) += alpha (r + gamma (max_a' Q(s', a') + lambda H(s')) - Q(s, a)),
// H(s') the paper_divergent energy (0 without the H-term, and max Q(terminal) = 0). Every live
// entry starts at initial_q.
inline QLearningResult q_learning(const FiniteMdp& mdp, double initial_q, const QLearningParameters& parameters) {
  constexpr const char* where = "q_learning";
  mdp.validate();
  parameters.validate();
  detail::require(std::isfinite(initial_q), where, "initial_q must be finite");
  std::vector<Index> live;
  for (Index s = 0; s < mdp.state_count; ++s)
    if (!mdp.is_terminal(s)) live.push_back(s);
  detail::require(!live.empty(), where, "the MDP has no live state");
  const Vector<double> energy = parameters.h_term.mode == HTermMode::paper_divergent
                                    ? Vector<double>(parameters.h_term.lambda * paper_state_energy(mdp, parameters.h_term.segment_length))
                                    : Vector<double>(Vector<double>::Zero(mdp.state_count));
  QLearningResult result;
  result.q = Matrix<double>::Zero(mdp.state_count, mdp.action_count);
  for (Index s : live) result.q.row(s).setConstant(initial_q);
  Rng rng(parameters.seed);
  auto greedy = [&](Index s) {
    Index best = 0;
    for (Index a = 1; a < mdp.action_count; ++a)
      if (result.q(s, a) > result.q(s, best)) best = a;
    return best;
  };
  for (Index episode = 0; episode < parameters.episodes; ++episode) {
    Index s = live[static_cast<std::size_t>(uniform_index(rng, live.size()))];
    for (Index t = 0; t < parameters.max_episode_steps && !mdp.is_terminal(s); ++t) {
      const Index a = uniform01(rng) < parameters.epsilon
                          ? static_cast<Index>(uniform_index(rng, static_cast<std::uint64_t>(mdp.action_count)))
                          : greedy(s);
      const std::vector<FiniteTransition>& outcomes = mdp.outcomes(s, a);
      double draw = uniform01(rng);
      const FiniteTransition* taken = &outcomes.back();
      for (const FiniteTransition& candidate : outcomes) {
        if (draw < candidate.probability) {
          taken = &candidate;
          break;
        }
        draw -= candidate.probability;
      }
      const double next_value = mdp.is_terminal(taken->next) ? 0.0 : result.q.row(taken->next).maxCoeff();
      const double target = taken->reward + parameters.gamma * (next_value + energy[taken->next]);
      result.q(s, a) += parameters.learning_rate * (target - result.q(s, a));
      s = taken->next;
    }
  }
  result.policy.assign(static_cast<std::size_t>(mdp.state_count), -1);
  for (Index s : live) result.policy[static_cast<std::size_t>(s)] = greedy(s);
  return result;
}

}  // namespace kspin::rl
