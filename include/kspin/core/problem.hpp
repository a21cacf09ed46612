// kspin/core/problem.hpp - a Hamiltonian on a spin domain, as a problem for the optimizers:
// f(theta) = H(to_spins(theta)) and grad f = pull_back(theta, spins, grad H).
#pragma once

#include "kspin/core/domains.hpp"
#include "kspin/core/hamiltonian.hpp"

#include <utility>

namespace kspin {

// Holds scratch memory, so evaluating it is not const and one problem must not be shared
// between threads (copy it per thread instead; copies share the immutable graph data).
template <class H, class Domain> class SpinProblem {
  static_assert(check_spin_domain<Domain>());
  static_assert(std::same_as<typename Domain::Scalar, typename H::Scalar>,
                "kspin: the domain's Scalar must match the Hamiltonian's");

 public:
  using Scalar = typename H::Scalar;
  using Real = RealOf<Scalar>;

  SpinProblem(H hamiltonian, Domain domain) : hamiltonian_(std::move(hamiltonian)), domain_(std::move(domain)) {}

  Real evaluate(ConstMatrixRef<Scalar> parameters) {
    map(parameters);
    return energy(hamiltonian_, spins_, work_);
  }

  Real evaluate_with_gradient(ConstMatrixRef<Scalar> parameters, MatrixRef<Scalar> gradient) {
    map(parameters);
    spin_gradient_.resize(parameters.rows(), parameters.cols());
    const Real value = energy_with_gradient(hamiltonian_, spins_, spin_gradient_, work_);
    domain_.pull_back(parameters, spins_, spin_gradient_, gradient);
    return value;
  }

  // The spins of the last evaluation.
  const Matrix<Scalar>& spins() const { return spins_; }
  const H& hamiltonian() const { return hamiltonian_; }
  const Domain& domain() const { return domain_; }

 private:
  void map(ConstMatrixRef<Scalar> parameters) {
    detail::require(parameters.rows() == hamiltonian_.size(), "SpinProblem",
                    "parameters must have N = ", hamiltonian_.size(), " rows");
    detail::require(parameters.cols() >= 1, "SpinProblem", "parameters must have K >= 1 columns");
    detail::require_finite(parameters, "SpinProblem", "parameters");
    spins_.resize(parameters.rows(), parameters.cols());
    domain_.to_spins(parameters, spins_);
  }

  H hamiltonian_;
  Domain domain_;
  Matrix<Scalar> spins_;
  Matrix<Scalar> spin_gradient_;
  ChainWorkspace<Scalar> work_;
};

template <class H, class Domain> SpinProblem<H, Domain> make_problem(H hamiltonian, Domain domain) {
  return SpinProblem<H, Domain>(std::move(hamiltonian), std::move(domain));
}

// Projected gradient instead of the domain's parametrization: the optimizer calls the domain's
// project() after every step (a SpinProblem alone never projects). Use it with MomentumSgd, whose
// projected fixed points are the constrained optima; with ComplexPowerBall::Rescale::outside_only
// the parametrization is the identity inside the ball, so the iterates are plain projected
// gradient steps. Holds its own copy of the problem (a SpinProblem copy shares the immutable
// graph data and has its own scratch memory), so it never dangles; read the last spins through
// problem().
template <class Problem> class ProjectedProblem {
 public:
  using Scalar = typename Problem::Scalar;
  using Real = typename Problem::Real;
  static_assert(ProjectingDomain<std::decay_t<decltype(std::declval<Problem&>().domain())>>,
                "kspin: projected() needs a SpinProblem whose domain has `void project(MatrixRef<Scalar>) const`");

  explicit ProjectedProblem(Problem problem) : problem_(std::move(problem)) {}
  Real evaluate(ConstMatrixRef<Scalar> parameters) { return problem_.evaluate(parameters); }
  Real evaluate_with_gradient(ConstMatrixRef<Scalar> parameters, MatrixRef<Scalar> gradient) {
    return problem_.evaluate_with_gradient(parameters, gradient);
  }
  void project(MatrixRef<Scalar> parameters) const { problem_.domain().project(parameters); }
  const Problem& problem() const { return problem_; }

 private:
  Problem problem_;
};

template <class Problem> ProjectedProblem<std::decay_t<Problem>> projected(Problem&& problem) {
  return ProjectedProblem<std::decay_t<Problem>>(std::forward<Problem>(problem));
}

}  // namespace kspin
