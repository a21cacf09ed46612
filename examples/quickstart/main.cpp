// The README's snippets, one per family and job (engine.cpp, maxcut.cpp, qubo.cpp, tnco.cpp,
// contract.cpp, rl.cpp, mimo.cpp), run in turn; the tests check their output and that README.md shows each
// file verbatim.
void use_the_engine();
void solve_a_max_cut();
void solve_a_qubo();
void find_a_contraction_path();
void contract_in_slices();
void train_ppo_with_the_h_term();
void beamform_one_channel();

int main() {
  use_the_engine();
  solve_a_max_cut();
  solve_a_qubo();
  find_a_contraction_path();
  contract_in_slices();
  train_ppo_with_the_h_term();
  beamform_one_channel();
  return 0;
}
