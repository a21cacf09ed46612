// Must not compile: a transfer operator without apply_transpose.
#include <kspin/core/core.hpp>

struct HalfOperator {
  using Scalar = double;
  kspin::Index size() const { return 3; }
  void apply(kspin::ConstVectorRef<double> x, kspin::VectorRef<double> y) const { y = x; }
};

int main() {
  kspin::GraphReplicaTensor<HalfOperator> tensor(HalfOperator{});
  return static_cast<int>(tensor.size());
}
