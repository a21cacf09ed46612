// Must not compile: an environment with a spec and resets but no step function.
#include <kspin/rl/env/environment.hpp>

namespace user {
struct Stateless {
  int elapsed = 0;
  kspin::rl::Rng rng;
};
struct NoStep {
  using State = Stateless;
  void validate() const {}
};
inline kspin::rl::EnvironmentSpec spec(const NoStep&) { return kspin::rl::box_action_spec("NoStep", 1, -1.0, 1.0, 10); }
inline void reset(const NoStep&, Stateless&, kspin::rl::OutVector<double> observation) { observation.setZero(); }
}  // namespace user

int main() {
  auto env = kspin::rl::make_vector_environment(user::NoStep{}, 2);
  return static_cast<int>(env.states.size());
}
