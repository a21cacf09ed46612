// Path-reward tensors (kspin/core/tensor.hpp): coefficients, normalization, validation.
#include "support/helpers.hpp"

#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>

using namespace kspin;
using namespace kspin::testing;

TEST_CASE("graph replica coefficients are gamma^{K-1-k} with c_0 = 0 and T = W / s", "[tensor]") {
  GraphCouplingParameters parameters;
  parameters.gamma = 0.5;
  parameters.normalization = CouplingNormalization::custom;
  parameters.custom_scale = 2.0;
  const auto tensor = graph_replica_tensor(3, {{0, 1, 1.0}}, parameters);
  CHECK(tensor.coefficient(0, 4) == 0.0);
  CHECK(tensor.coefficient(1, 4) == Approx(0.25));
  CHECK(tensor.coefficient(3, 4) == Approx(1.0));
  CHECK(tensor.initial_weights() == Vector<double>::Ones(3));
  CHECK(tensor.scale() == 2.0);
  // The normalization sits in T: T x = W x / s, and adjacency() is W itself.
  Vector<double> x(3), y(3);
  x << 1.0, 2.0, 3.0;
  tensor.transfer().apply(x, y);
  CHECK(y == Vector<double>((tensor.adjacency().matrix() * x) / 2.0));
  CHECK(tensor.adjacency().matrix().coeff(0, 1) == 1.0);
}

TEST_CASE("normalizations: max degree and spectral radius", "[tensor]") {
  Rng rng(2);
  for (bool signed_weights : {false, true}) {
    const auto edges = random_edges(30, 0.2, rng, signed_weights);
    const auto adjacency = symmetric_adjacency(30, edges);
    const Matrix<double> dense(adjacency);
    Eigen::SelfAdjointEigenSolver<Matrix<double>> eigen(dense);
    const double rho = eigen.eigenvalues().cwiseAbs().maxCoeff();
    GraphCouplingParameters parameters;
    parameters.normalization = CouplingNormalization::spectral_radius;
    CHECK(graph_replica_tensor(30, edges, parameters).scale() == Approx(rho).epsilon(1e-6));
    parameters.normalization = CouplingNormalization::max_degree;
    const double degree = dense.cwiseAbs().rowwise().sum().maxCoeff();
    CHECK(graph_replica_tensor(30, edges, parameters).scale() == Approx(degree));
    CHECK(degree >= rho - 1e-9);
  }
  // A bipartite graph has eigenvalues +rho and -rho; power iteration must still find rho.
  const std::vector<WeightedEdge> path{{0, 1, 1.0}, {1, 2, 1.0}, {2, 3, 1.0}};
  CHECK(spectral_radius(SparseTransfer<double>(symmetric_adjacency(4, path))) ==
        Approx((1.0 + std::sqrt(5.0)) / 2.0).epsilon(1e-8));
}

TEST_CASE("normalization keeps the chain energy bounded on dense graphs", "[tensor]") {
  // K-regular-ish dense graph: without normalization the K = 8 coupling grows like degree^7.
  Rng rng(3);
  const auto edges = random_edges(40, 0.9, rng, false);
  const Matrix<double> spins = Matrix<double>::Ones(40, 8);
  GraphCouplingParameters parameters;
  const double literal = chain_energy(graph_replica_tensor(40, edges, parameters), spins);
  parameters.normalization = CouplingNormalization::spectral_radius;
  const double normalized = chain_energy(graph_replica_tensor(40, edges, parameters), spins);
  CHECK(literal > 1e12);
  CHECK(normalized <= 7 * 40 + 1e-9);  // each of the 7 path lengths contributes <= N for unit spins
}

TEST_CASE("bad tensor parameters throw std::invalid_argument naming the parameter", "[tensor][errors]") {
  const Vector<double> rewards = Vector<double>::Ones(3);
  REQUIRE_INVALID(SegmentRewardTensor<double>(rewards, 0.0), "gamma", "(0, 1]");
  REQUIRE_INVALID(SegmentRewardTensor<double>(rewards, 1.5), "gamma", "(0, 1]");
  REQUIRE_INVALID(SegmentRewardTensor<double>(rewards, std::nan("")), "gamma");
  REQUIRE_INVALID(SegmentRewardTensor<double>(Vector<double>(0), 0.9), "rewards", "N >= 1");
  Vector<double> bad = rewards;
  bad[2] = std::numeric_limits<double>::infinity();
  REQUIRE_INVALID(SegmentRewardTensor<double>(bad, 0.9), "rewards", "Inf");
  REQUIRE_INVALID(SegmentRewardTensor<double>(rewards, 0.9, 2.0), "sign");

  GraphCouplingParameters parameters;
  parameters.gamma = -0.1;
  REQUIRE_INVALID(parameters.validate(), "GraphCouplingParameters", "gamma");
  REQUIRE_INVALID(graph_replica_tensor(3, {{0, 1, 1.0}}, parameters), "gamma");
  parameters.gamma = 1.0;
  parameters.custom_scale = 0.0;
  REQUIRE_INVALID(parameters.validate(), "custom_scale");
  parameters.custom_scale = 1.0;
  parameters.power_iteration.max_iterations = 0;
  REQUIRE_INVALID(parameters.validate(), "max_iterations");
  parameters.power_iteration.max_iterations = 10;
  parameters.normalization = CouplingNormalization::spectral_radius;
  REQUIRE_INVALID(graph_replica_tensor(3, {}, parameters), "GraphReplicaTensor", "no edges");
  parameters.normalization = CouplingNormalization::max_degree;
  REQUIRE_INVALID(graph_replica_tensor(3, {}, parameters), "GraphReplicaTensor", "no edges");
  REQUIRE_INVALID(graph_replica_tensor(0, {}), "empty");
  // An edgeless graph without normalization is valid: its coupling is zero.
  CHECK(chain_energy(graph_replica_tensor(3, {}), Matrix<double>::Ones(3, 3)) == 0.0);
}
