// Must not compile: an optimizer problem with a value but no gradient.
#include <kspin/core/core.hpp>

struct ValueOnly {
  double evaluate(const kspin::Vector<double>& x) { return x.squaredNorm(); }
};

int main() {
  ValueOnly problem;
  kspin::Vector<double> x = kspin::Vector<double>::Ones(2);
  return static_cast<int>(kspin::Adam().optimize(problem, x).iterations);
}
