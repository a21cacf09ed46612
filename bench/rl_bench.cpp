// kspin_rl_bench: microbenchmarks of kspin::rl (Google Benchmark). Keep the names: results are
// compared over time (bench/README.md).
//
//   mlp_forward_backward/<B>        3 -> 64 -> 64 -> 1 tanh network (the Pendulum PPO size),
//                                   forward + backward (parameter and input gradients), batch B, double
//   mlp_forward_backward_float/<B>  the same in float
//   mlp_gemm_reference/<B>          the products alone (3 forward, 5 backward) with plain Eigen
//                                   matrices of the same shapes, double: what the MLP adds on top
//   pendulum_step                   one Pendulum-v1 step
//   vector_pendulum_step/<N>        one step of N Pendulum copies (with auto-reset)
//   h_term_gradient/<K>             lambda grad H^ of a 64x64 Gaussian policy over N' = 32 segments of K
//   ppo_iteration_pendulum/<H>      one PPO rollout + update with bench/configs/pendulum-ppo.cfg's
//                                   settings (4 x 1024 steps, 2 epochs of 16 minibatches of 256),
//                                   float networks; H = 1: PPO+H. items/s = environment steps/s,
//                                   counter updates/s = minibatch steps/s
//   ddpg_update_pendulum/<H>        one DDPG update with bench/configs/pendulum-ddpg.cfg's settings
//                                   (64x64, batch 128, PER), float; H = 1: DDPG+H (items/s = updates/s)
#include <kspin/rl/rl.hpp>

#include <benchmark/benchmark.h>

#include <string>

namespace {

using kspin::Index;
using kspin::Matrix;
using kspin::Vector;
namespace rl = kspin::rl;

template <class S> Matrix<S> random_matrix(Index rows, Index cols, std::uint64_t seed) {
  kspin::Rng gen(seed);
  Matrix<S> m(rows, cols);
  for (Index i = 0; i < m.size(); ++i) m(i) = static_cast<S>(kspin::uniform(gen, -1.0, 1.0));
  return m;
}

template <class S> void mlp_forward_backward_impl(benchmark::State& state) {
  const Index batch = state.range(0);
  rl::Mlp<S> mlp = rl::make_mlp<S>(rl::MlpArchitecture{3, {64, 64}, 1});
  rl::initialize_orthogonal(mlp, 1);
  const Matrix<S> input = random_matrix<S>(3, batch, 2);
  const Matrix<S> upstream = random_matrix<S>(1, batch, 3);
  Vector<S> gradient = Vector<S>::Zero(mlp.parameter_count());
  Matrix<S> input_gradient(3, batch);
  rl::MlpWorkspace<S> ws;
  for (auto _ : state) {
    rl::forward(mlp, ws, input);
    rl::backward(mlp, ws, upstream, gradient, input_gradient);
    benchmark::DoNotOptimize(gradient.data());
  }
  state.SetItemsProcessed(state.iterations() * batch);
}

void mlp_forward_backward(benchmark::State& state) { mlp_forward_backward_impl<double>(state); }
void mlp_forward_backward_float(benchmark::State& state) { mlp_forward_backward_impl<float>(state); }

void mlp_gemm_reference(benchmark::State& state) {
  const Index batch = state.range(0);
  const Matrix<double> w0 = random_matrix<double>(64, 3, 1), w1 = random_matrix<double>(64, 64, 2),
                       w2 = random_matrix<double>(1, 64, 3);
  const Matrix<double> x = random_matrix<double>(3, batch, 4), d2 = random_matrix<double>(1, batch, 5);
  Matrix<double> a1(64, batch), a2(64, batch), o(1, batch), d1(64, batch), d0(64, batch), dx(3, batch);
  Matrix<double> g0(64, 3), g1(64, 64), g2(1, 64);
  for (auto _ : state) {
    a1.noalias() = w0 * x;
    a2.noalias() = w1 * a1;
    o.noalias() = w2 * a2;
    g2.noalias() = d2 * a2.transpose();
    d1.noalias() = w2.transpose() * d2;
    g1.noalias() = d1 * a1.transpose();
    d0.noalias() = w1.transpose() * d1;
    g0.noalias() = d0 * x.transpose();
    dx.noalias() = w0.transpose() * d0;
    benchmark::DoNotOptimize(dx.data());
  }
  state.SetItemsProcessed(state.iterations() * batch);
}

void pendulum_step(benchmark::State& state) {
  const rl::PendulumParameters parameters;
  rl::PendulumState env;
  Vector<double> observation(3);
  rl::reset(parameters, env, 1, observation);
  const Vector<double> action = Vector<double>::Constant(1, 0.3);
  for (auto _ : state) {
    const rl::StepResult result = rl::step(parameters, env, action, observation);
    if (result.truncated) rl::reset(parameters, env, observation);
    benchmark::DoNotOptimize(observation.data());
  }
  state.SetItemsProcessed(state.iterations());
}

void vector_pendulum_step(benchmark::State& state) {
  const Index count = state.range(0);
  rl::VectorEnvironment<rl::PendulumParameters> env = rl::make_vector_environment(rl::PendulumParameters{}, count);
  rl::reset(env, 1);
  const Matrix<double> actions = random_matrix<double>(1, count, 2);
  for (auto _ : state) {
    rl::step(env, actions);
    env.finished.clear();
    benchmark::DoNotOptimize(env.observations.data());
  }
  state.SetItemsProcessed(state.iterations() * count);
}

void h_term_gradient(benchmark::State& state) {
  const Index k = state.range(0), segments = 32;
  const rl::GaussianPolicy<double> policy = rl::make_gaussian_policy(rl::MlpArchitecture{3, {64, 64}, 1}, 1);
  rl::SegmentBatch batch{random_matrix<double>(3, k * segments, 2), random_matrix<double>(1, k * segments, 3),
                         random_matrix<double>(k, segments, 4), Matrix<double>::Zero(k, segments)};
  rl::GaussianPolicyWorkspace<double> ws;
  rl::GaussianPolicyGradient<double> gradient = rl::zero_gradient(policy);
  const rl::HTermParameters parameters = rl::HTermParameters::paper_literal();  // Eq. 5 as written
  for (auto _ : state) {
    rl::accumulate_h_term_gradient(policy, ws, batch, parameters, 0.99, gradient);
    benchmark::DoNotOptimize(gradient.mean_network.data());
  }
  state.SetItemsProcessed(state.iterations() * k * segments);
}

// The benchmarks' configurations, read from bench/configs/ (the runner's keys, e.g. steps, skipped).
// The configuration file on the paper's literal H-term for the keys it leaves out (what
// bench/README timed), the H-term off.
template <class P> P bench_config(const char* name) {
  P p;
  p.h_term = rl::HTermParameters::paper_literal();
  p.h_term.enabled = false;
  rl::apply_config(p, rl::read_config(std::string(KSPIN_SOURCE_DIR) + "/bench/configs/" + name), rl::is_run_parameter);
  return p;
}

void ppo_iteration_pendulum(benchmark::State& state) {
  rl::PpoParameters p = bench_config<rl::PpoParameters>("pendulum-ppo.cfg");
  p.total_steps = 300000;
  p.h_term.enabled = state.range(0) == 1;
  rl::PpoTrainer<rl::PendulumParameters, float> trainer = rl::make_ppo_trainer(rl::PendulumParameters{}, p, 1);
  rl::train_iteration(trainer);  // warm: buffers sized, D2 filled
  for (auto _ : state) {
    rl::train_iteration(trainer);
    trainer.episode_log.clear();
    benchmark::DoNotOptimize(trainer.policy.mean_network.parameters.data());
  }
  state.SetItemsProcessed(state.iterations() * p.rollout_size());
  state.counters["updates/s"] = benchmark::Counter(
      static_cast<double>(state.iterations() * p.epochs * (p.rollout_size() / p.minibatch_size)), benchmark::Counter::kIsRate);
}

void ddpg_update_pendulum(benchmark::State& state) {
  rl::DdpgParameters p = bench_config<rl::DdpgParameters>("pendulum-ddpg.cfg");
  p.per_beta_steps = 50000;
  p.h_term.enabled = state.range(0) == 1;
  rl::DdpgTrainer<rl::PendulumParameters, float> trainer = rl::make_ddpg_trainer(rl::PendulumParameters{}, p, 1);
  rl::train_iteration(trainer);  // 1000 steps: replay and D2 hold data
  for (auto _ : state) {
    rl::ddpg_update(trainer);
    benchmark::DoNotOptimize(trainer.actor.network.parameters.data());
  }
  state.SetItemsProcessed(state.iterations());
}

}  // namespace

BENCHMARK(mlp_forward_backward)->Arg(64)->Arg(256)->Arg(1024)->Unit(benchmark::kMicrosecond);
BENCHMARK(mlp_forward_backward_float)->Arg(64)->Arg(256)->Arg(1024)->Unit(benchmark::kMicrosecond);
BENCHMARK(mlp_gemm_reference)->Arg(64)->Arg(256)->Arg(1024)->Unit(benchmark::kMicrosecond);
BENCHMARK(pendulum_step)->Unit(benchmark::kNanosecond);
BENCHMARK(vector_pendulum_step)->Arg(4)->Arg(64)->Unit(benchmark::kMicrosecond);
BENCHMARK(h_term_gradient)->Arg(8)->Arg(16)->Unit(benchmark::kMicrosecond);
BENCHMARK(ppo_iteration_pendulum)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(ddpg_update_pendulum)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
