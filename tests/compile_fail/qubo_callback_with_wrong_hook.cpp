// Must not compile: a solve_qubo callback whose on_step takes the Max-Cut progress, not the QUBO's:
// it would never be called, so the solver refuses it with a message naming the three hooks.
#include <kspin/maxcut/qubo.hpp>

struct PrintsCuts {
  void on_step(const kspin::maxcut::MaxCutProgress&) {}
};

int main() {
  kspin::maxcut::Qubo qubo;
  qubo.variable_count = 1;
  qubo.linear = {1.0};
  return static_cast<int>(kspin::maxcut::solve_qubo(qubo, kspin::Budget{}, PrintsCuts{}).objective);
}
