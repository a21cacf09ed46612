// The H-term in an agent: PPO+H (Sec. 3.2) with the recommended preset, trained for a few
// iterations on Pendulum; kspin::rl::run_seeds trains many seeds with logs and checkpoints.
#include <kspin/rl/rl.hpp>

#include <iostream>

void train_ppo_with_the_h_term() {
  namespace rl = kspin::rl;
  rl::PpoParameters ppo;
  ppo.hidden = {32, 32};
  ppo.steps_per_environment = 256;
  ppo.minibatch_size = 64;
  ppo.total_steps = 1024;
  ppo.h_term = rl::HTermParameters::recommended_for_ppo();  // paper_literal() is Table 4's setting
  rl::PpoTrainer<rl::PendulumParameters> trainer = rl::make_ppo_trainer(rl::PendulumParameters{}, ppo, /*seed=*/1);
  while (rl::environment_steps(trainer) < ppo.total_steps) rl::train_iteration(trainer);
  std::cout << "PPO+H: " << rl::environment_steps(trainer) << " steps, H^ of the last segments "
            << trainer.last_update.h_energy << '\n';
}
