// python/src/module.cpp - kspin._kspin, the extension of the Python package kspin (python/kspin/):
// the library's one-call entry points on plain Python lists and numpy arrays. The package's
// modules (kspin.tnco, kspin.maxcut, kspin.rl, kspin.core) check the arguments' types and shapes
// and wrap these functions; the values are checked here by the library itself.
//
// Errors: kspin's std::invalid_argument becomes ValueError with the library's message, naming the
// field ("kspin: <where>: <field> ..."); kspin's I/O failures (std::runtime_error, fail_io)
// become OSError. No C++ exception reaches the interpreter untranslated.
//
// Interrupts: the searches run on a thread of their own with the GIL released (run_interruptible);
// the calling thread runs Python's signal handlers every 50 ms, and a KeyboardInterrupt asks the
// search to stop through kspin/core/interrupt.hpp, then is raised. kspin's interrupt flag is one
// per process: a Ctrl-C stops every search running at that moment, in any Python thread.
#include <kspin/core/hamiltonian.hpp>
#include <kspin/core/interrupt.hpp>
#include <kspin/core/local_terms.hpp>
#include <kspin/core/tensor.hpp>
#include <kspin/maxcut/graph_io.hpp>
#include <kspin/maxcut/qubo.hpp>
#include <kspin/maxcut/solver.hpp>
#include <kspin/rl/hterm/h_gradient.hpp>
#include <kspin/tnco/einsum.hpp>
#include <kspin/tnco/executor.hpp>
#include <kspin/tnco/find_path.hpp>
#include <kspin/tnco/slice_finder.hpp>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/complex.h>
#include <pybind11/stl.h>

#include <chrono>
#include <complex>
#include <memory>
#include <span>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <initializer_list>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

namespace py = pybind11;
namespace mc = kspin::maxcut;
namespace tn = kspin::tnco;
using kspin::Index;

namespace {

// numpy arrays as the library reads them: float64, column-major (a C-ordered (N', K) array is the
// K x N' column-major matrix of the same memory); other layouts and integer dtypes are converted.
using RealArray = py::array_t<double, py::array::f_style | py::array::forcecast>;
using IdArray = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

// ---------------------------------------------------------------- interrupts
// Runs work() on a thread of its own with the GIL released and returns its result. The calling
// thread wakes every 50 ms and runs Python's signal handlers; when one raises (KeyboardInterrupt
// on Ctrl-C), the search is asked to stop (request_interrupt), the thread is joined and the
// Python exception is raised. An exception of work() is rethrown on the calling thread.
template <class Work> auto run_interruptible(Work&& work) -> decltype(work()) {
  using Result = decltype(work());
  std::optional<Result> result;
  std::exception_ptr error;
  std::mutex mutex;
  std::condition_variable finished;
  bool done = false;
  bool interrupted = false;
  kspin::clear_interrupt();
  {
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        result.emplace(work());
      } catch (...) {
        error = std::current_exception();
      }
      std::lock_guard lock(mutex);
      done = true;
      finished.notify_one();
    });
    std::unique_lock lock(mutex);
    while (!finished.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; })) {
      if (interrupted) {
        kspin::request_interrupt();  // again: another thread's search may have cleared the flag meanwhile
        continue;
      }
      lock.unlock();
      {
        py::gil_scoped_acquire acquire;
        interrupted = PyErr_CheckSignals() != 0;  // the exception stays set until it is raised below
      }
      if (interrupted) kspin::request_interrupt();
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  kspin::clear_interrupt();
  if (interrupted) throw py::error_already_set();
  if (error) std::rethrow_exception(error);
  return std::move(*result);
}

// ---------------------------------------------------------------- options by name
// The value named `text` among `choices`; std::invalid_argument naming the field otherwise.
template <class T>
T parse_choice(std::string_view where, std::string_view field, std::string_view text,
               std::initializer_list<std::pair<std::string_view, T>> choices) {
  std::string names;
  for (const auto& [name, value] : choices) {
    if (text == name) return value;
    names += names.empty() ? "'" : ", '";
    names += name;
    names += "'";
  }
  kspin::detail::fail(where, field, " must be one of ", names, ", got '", text, "'");
}

kspin::Budget make_budget(double time_limit_s, std::int64_t trial_limit, int threads, std::uint64_t seed) {
  kspin::Budget budget;
  budget.time_limit_s = time_limit_s;
  budget.trial_limit = trial_limit;
  budget.threads = threads;
  budget.seed = seed;
  return budget;
}

template <class T> py::array_t<T> to_numpy(const std::vector<T>& values) {
  return py::array_t<T>(static_cast<py::ssize_t>(values.size()), values.data());
}

// ---------------------------------------------------------------- tnco
tn::Network make_network(std::vector<std::vector<Index>> tensors, std::vector<std::int64_t> dimensions,
                         std::vector<Index> output) {
  tn::Network network;
  network.tensors = std::move(tensors);
  network.dimensions = std::move(dimensions);
  network.output = std::move(output);
  tn::validate(network, "kspin.tnco");
  return network;
}

py::list path_list(const std::vector<tn::PathStep>& steps) {
  py::list list;
  for (const tn::PathStep& step : steps) list.append(py::make_tuple(step[0], step[1]));
  return list;
}

// find_plan (kspin/tnco/find_path.hpp) with the default slice finder; max_log2_width infinite and
// min_slices 1 give find_path's unsliced path.
py::dict find_plan(const tn::Network& network, const std::string& method, double time_limit_s, std::int64_t trial_limit,
                   int threads, std::uint64_t seed, double max_log2_width, std::int64_t min_slices,
                   const std::string& minimize) {
  constexpr std::string_view where = "kspin.tnco.plan";
  const tn::Method chosen = tn::parse_method(method);
  const tn::Objective objective = parse_choice<tn::Objective>(
      where, "minimize", minimize, {{"flops", tn::Objective::flops}, {"width", tn::Objective::width}});
  const kspin::Budget budget = make_budget(time_limit_s, trial_limit, threads, seed);
  tn::SliceTarget target;
  target.max_log2_width = max_log2_width;
  target.min_slices = min_slices;
  target.validate();
  const tn::PlanResult found = run_interruptible(
      [&] { return tn::find_plan(network, chosen, budget, target, tn::SliceFinderParameters{}, objective); });
  const tn::ContractionCost total = found.cost.total();
  py::dict result;
  result["ssa_path"] = path_list(found.plan.path.steps);
  result["path"] = path_list(tn::ssa_to_linear(network.tensor_count(), found.plan.path).steps);
  result["sliced"] = found.plan.sliced;
  result["log10_flops"] = total.log10_flops();
  result["log10_opt_einsum_cost"] = total.log10_opt_einsum_cost();
  result["opt_einsum_cost"] = total.opt_einsum_cost.to_double();
  result["log10_total_write"] = total.log10_total_write();
  result["width"] = found.cost.log2_width();
  result["slices"] = found.cost.slice_count ? py::object(py::int_(*found.cost.slice_count))
                                            : py::object(py::float_(found.cost.slices.to_double()));
  result["log10_flops_per_slice"] = found.cost.log10_flops_per_slice();
  result["method"] = std::string(tn::to_string(found.search.method));
  result["trials"] = found.search.trials;
  result["sliced_trials"] = found.sliced_trials;
  result["status"] = std::string(kspin::to_string(found.search.status));
  result["time_s"] = found.time_s;
  result["time_to_best_s"] = found.search.time_to_best_s;
  return result;
}

// The executor (kspin/tnco/executor.hpp) on numpy arrays of one element type T, read in place
// (the package makes them C-contiguous of that type first); the output moves into the returned
// array without a copy. The GIL is released while it runs; Ctrl-C raises KeyboardInterrupt.
template <class T>
py::array contract_typed(const tn::Network& network, const tn::SlicedPlan& plan, const std::vector<py::array>& arrays,
                         int threads) {
  std::vector<std::span<const T>> inputs;
  for (std::size_t t = 0; t < arrays.size(); ++t) {
    const py::array& array = arrays[t];
    kspin::detail::require(py::isinstance<py::array_t<T>>(array) && (array.flags() & py::array::c_style), "kspin.tnco.contract",
                           "operand ", t, " must be a C-contiguous array of the common dtype");
    inputs.emplace_back(static_cast<const T*>(array.data()), static_cast<std::size_t>(array.size()));
  }
  tn::ExecutorParameters parameters;
  parameters.threads = threads;
  auto values = std::make_unique<std::vector<T>>(
      run_interruptible([&] { return tn::contract(network, inputs, plan, parameters).values; }));
  std::vector<py::ssize_t> shape;
  for (const Index i : network.output) shape.push_back(static_cast<py::ssize_t>(network.dimensions[static_cast<std::size_t>(i)]));
  T* data = values->data();
  py::capsule owner(values.release(), [](void* held) { delete static_cast<std::vector<T>*>(held); });
  return py::array_t<T>(shape, data, owner);
}

py::array contract(const tn::Network& network, const std::vector<std::pair<Index, Index>>& ssa_path,
                   const std::vector<Index>& sliced, const std::vector<py::array>& arrays, const std::string& dtype, int threads) {
  tn::SlicedPlan plan;
  for (const auto& [a, b] : ssa_path) plan.path.steps.push_back({a, b});
  plan.sliced = sliced;
  switch (tn::parse_dtype(dtype)) {
    case tn::Dtype::float32: return contract_typed<float>(network, plan, arrays, threads);
    case tn::Dtype::float64: return contract_typed<double>(network, plan, arrays, threads);
    case tn::Dtype::complex64: return contract_typed<std::complex<float>>(network, plan, arrays, threads);
    case tn::Dtype::complex128: break;
  }
  return contract_typed<std::complex<double>>(network, plan, arrays, threads);
}

void bind_tnco(py::module_& m) {
  py::class_<tn::Network>(m, "Network", "A tensor network (kspin/tnco/network.hpp), validated on construction")
      .def(py::init(&make_network), py::arg("tensors"), py::arg("dimensions"), py::arg("output"))
      .def_property_readonly("tensor_count", &tn::Network::tensor_count)
      .def_property_readonly("index_count", &tn::Network::index_count)
      .def_readonly("tensors", &tn::Network::tensors)
      .def_readonly("dimensions", &tn::Network::dimensions)
      .def_readonly("output", &tn::Network::output)
      .def_readonly("index_names", &tn::Network::index_names);
  m.def(
      "einsum_network",
      [](const std::string& equation, const std::vector<std::vector<long long>>& shapes) {
        return tn::parse_einsum(equation, shapes);
      },
      py::arg("equation"), py::arg("shapes"), "The network of an einsum equation and its operands' shapes (tnco/einsum.hpp)");
  m.def("find_plan", &find_plan, py::arg("network"), py::arg("method"), py::arg("time_limit"), py::arg("trial_limit"),
        py::arg("threads"), py::arg("seed"), py::arg("max_log2_width"), py::arg("min_slices"), py::arg("minimize"));
  m.def("contract", &contract, py::arg("network"), py::arg("ssa_path"), py::arg("sliced"), py::arg("arrays"),
        py::arg("dtype"), py::arg("threads"));
  m.def(
      "log2_width_for_memory",
      [](double bytes, const std::string& dtype) { return tn::log2_width_for_memory(bytes, tn::parse_dtype(dtype)); },
      py::arg("bytes"), py::arg("dtype"));
}

// ---------------------------------------------------------------- maxcut
mc::Graph make_graph(Index vertex_count, const IdArray& u, const IdArray& v, const RealArray& w) {
  constexpr const char* where = "kspin.maxcut";
  kspin::detail::require(u.ndim() == 1 && v.ndim() == 1 && w.ndim() == 1 && u.size() == v.size() && u.size() == w.size(),
                         where, "the edge arrays must be 1-D and of one length");
  mc::Graph graph{vertex_count, {}};
  graph.edges.reserve(static_cast<std::size_t>(u.size()));
  const auto us = u.unchecked<1>();
  const auto vs = v.unchecked<1>();
  const auto ws = w.unchecked<1>();
  for (py::ssize_t e = 0; e < u.size(); ++e) graph.edges.push_back({us(e), vs(e), ws(e)});
  return graph;
}

mc::MaxCutSolverParameters solver_parameters(std::string_view where, double time_limit_s, std::uint64_t seed,
                                             int threads, std::int64_t move_limit, Index replicas,
                                             const std::string& path, const std::string& start) {
  mc::MaxCutSolverParameters parameters;
  parameters.budget = make_budget(time_limit_s, 0, threads, seed);
  parameters.move_limit = move_limit;
  parameters.relaxation.replicas = replicas;
  parameters.path = parse_choice<mc::SearchPath>(
      where, "path", path,
      {{"auto", mc::SearchPath::automatic}, {"sparse", mc::SearchPath::sparse}, {"dense", mc::SearchPath::dense}});
  parameters.start = parse_choice<mc::StartKind>(
      where, "start", start,
      {{"auto", mc::StartKind::automatic}, {"kspin", mc::StartKind::kspin}, {"random", mc::StartKind::random}});
  parameters.validate();
  return parameters;
}

// The statistics of a Max-Cut search, shared by the graph and the QUBO results.
py::dict search_statistics(const mc::MaxCutResult& search) {
  py::dict statistics;
  statistics["time_s"] = search.time_s;
  statistics["time_to_best_s"] = search.time_to_best_s;
  statistics["moves"] = search.moves;
  statistics["trials"] = search.trials;
  statistics["kernel_vertices"] = search.kernel_vertices;
  statistics["kernel_edges"] = search.kernel_edges;
  statistics["path"] = search.dense ? "dense" : "sparse";
  statistics["dense_integer"] = search.dense_integer;
  statistics["start"] = std::string(mc::to_string(search.start));
  statistics["status"] = std::string(kspin::to_string(search.status));
  return statistics;
}

py::dict solve_max_cut(const mc::Graph& graph, double time_limit_s, std::uint64_t seed, int threads,
                       std::int64_t move_limit, Index replicas, const std::string& path, const std::string& start) {
  const mc::MaxCutSolverParameters parameters =
      solver_parameters("kspin.maxcut.solve", time_limit_s, seed, threads, move_limit, replicas, path, start);
  const mc::MaxCutResult found = run_interruptible([&] { return mc::solve_max_cut(graph, parameters); });
  py::dict result;
  result["cut"] = found.cut;
  result["partition"] = to_numpy(found.spins);
  result["statistics"] = search_statistics(found);
  return result;
}

py::dict solve_qubo(Index variable_count, const RealArray& linear, const IdArray& i, const IdArray& j,
                    const RealArray& w, double offset, const std::string& sense, double time_limit_s, std::uint64_t seed,
                    int threads, std::int64_t move_limit, Index replicas, const std::string& path,
                    const std::string& start) {
  mc::Qubo qubo;
  qubo.variable_count = variable_count;
  qubo.sense = parse_choice<mc::Sense>("kspin.maxcut.solve_qubo", "sense", sense,
                                       {{"minimize", mc::Sense::minimize}, {"maximize", mc::Sense::maximize}});
  qubo.offset = offset;
  qubo.linear.assign(linear.data(), linear.data() + linear.size());
  const mc::Graph pairs = make_graph(variable_count, i, j, w);
  for (const kspin::WeightedEdge& e : pairs.edges) qubo.couplings.push_back({e.u, e.v, e.weight});
  const mc::MaxCutSolverParameters parameters =
      solver_parameters("kspin.maxcut.solve_qubo", time_limit_s, seed, threads, move_limit, replicas, path, start);
  const mc::QuboResult found = run_interruptible([&] { return mc::solve_qubo(qubo, parameters); });
  py::dict result;
  result["objective"] = found.objective;
  result["x"] = to_numpy(found.x);
  result["statistics"] = search_statistics(found.search);
  return result;
}

py::tuple read_graph(const std::string& path, const std::string& format, Index vertex_count) {
  mc::GraphReadOptions options;
  options.format = format == "gset" ? mc::GraphFormat::gset : mc::GraphFormat::edge_list;
  options.index_base = parse_choice<int>("kspin.maxcut.solve", "format", format, {{"gset", 1}, {"edges0", 0}, {"edges1", 1}});
  options.vertex_count = vertex_count;
  const mc::Graph graph = mc::read_graph(path, options);
  std::vector<std::int64_t> u, v;
  std::vector<double> w;
  for (const kspin::WeightedEdge& e : graph.edges) {
    u.push_back(e.u);
    v.push_back(e.v);
    w.push_back(e.weight);
  }
  return py::make_tuple(graph.vertex_count, to_numpy(u), to_numpy(v), to_numpy(w));
}

void bind_maxcut(py::module_& m) {
  py::class_<mc::Graph>(m, "Graph", "An undirected weighted graph (kspin/maxcut/graph_io.hpp)")
      .def(py::init(&make_graph), py::arg("vertex_count"), py::arg("u"), py::arg("v"), py::arg("w"))
      .def_readonly("vertex_count", &mc::Graph::vertex_count)
      .def_property_readonly("edge_count", [](const mc::Graph& graph) { return graph.edges.size(); });
  m.def("solve_max_cut", &solve_max_cut, py::arg("graph"), py::arg("time_limit"), py::arg("seed"), py::arg("threads"),
        py::arg("move_limit"), py::arg("replicas"), py::arg("path"), py::arg("start"));
  m.def("solve_qubo", &solve_qubo, py::arg("variable_count"), py::arg("linear"), py::arg("i"), py::arg("j"), py::arg("w"),
        py::arg("offset"), py::arg("sense"), py::arg("time_limit"), py::arg("seed"), py::arg("threads"),
        py::arg("move_limit"), py::arg("replicas"), py::arg("path"), py::arg("start"));
  m.def("read_graph", &read_graph, py::arg("path"), py::arg("format"), py::arg("vertex_count"));
}

// ---------------------------------------------------------------- rl: the H-term
// -lambda w^i_j of Eq. 5 for K x N' rewards, in the rewards' column order (i K + j): the
// coefficients of h_term_log_prob_weights (kspin/rl/hterm/h_gradient.hpp), with the rewards first
// corrected as `correction` says (corrected_segment_rewards). The uncorrected rewards are read in
// place, and the weights written into the result once (at N' = 2048, K = 16 the copies through a
// SegmentBatch took half the time).
RealArray hterm_weights(const RealArray& rewards, double gamma, double lambda, const std::string& correction,
                        double ratio_clip, const std::optional<RealArray>& log_probs,
                        const std::optional<RealArray>& behaviour_log_probs) {
  constexpr const char* where = "kspin.rl.hterm_weights";
  kspin::rl::HTermParameters parameters;
  parameters.lambda = lambda;
  parameters.ratio_clip = ratio_clip;
  parameters.correction = parse_choice<kspin::rl::OffPolicyCorrection>(
      where, "correction", correction,
      {{"none", kspin::rl::OffPolicyCorrection::none}, {"clipped_importance", kspin::rl::OffPolicyCorrection::clipped_importance}});
  parameters.validate();
  kspin::detail::require(rewards.ndim() == 2, where, "rewards must be a K x N' matrix");
  const auto matrix = [](const RealArray& a) {
    return Eigen::Map<const kspin::Matrix<double>>(a.data(), a.shape(0), a.ndim() == 2 ? a.shape(1) : 1);
  };
  kspin::Matrix<double> weights;
  if (parameters.correction == kspin::rl::OffPolicyCorrection::none) {
    weights = kspin::hamiltonian_step_weights(matrix(rewards), gamma);  // checks gamma and NaN
  } else {
    kspin::detail::require(log_probs && behaviour_log_probs, where,
                           "correction 'clipped_importance' needs log_probs and behaviour_log_probs");
    kspin::rl::SegmentBatch batch;
    batch.rewards = matrix(rewards);
    batch.log_probs = matrix(*behaviour_log_probs);
    kspin::detail::require(batch.log_probs.size() == batch.rewards.size() && log_probs->size() == batch.rewards.size(),
                           where, "log_probs and behaviour_log_probs must have the shape of rewards");
    batch.log_probs.resize(batch.rewards.rows(), batch.rewards.cols());
    const kspin::Vector<double> current = Eigen::Map<const kspin::Vector<double>>(log_probs->data(), log_probs->size());
    kspin::detail::require_finite(current, where, "log_probs");
    kspin::detail::require_finite(batch.log_probs, where, "behaviour_log_probs");
    weights = kspin::hamiltonian_step_weights(kspin::rl::corrected_segment_rewards(batch, parameters, current), gamma);
  }
  RealArray out(weights.size());
  Eigen::Map<kspin::Vector<double>>(out.mutable_data(), weights.size()) =
      -parameters.lambda * Eigen::Map<const kspin::Vector<double>>(weights.data(), weights.size());
  return out;
}

// ---------------------------------------------------------------- core: the engine on a graph
// Eq. 15's Hamiltonian of a graph: the Ising energy of every replica (Eq. 12) plus the replica
// coupling J, as kspin/maxcut/replica.hpp builds it (without its annealing entropy term).
class ReplicaHamiltonian {
 public:
  ReplicaHamiltonian(const mc::Graph& graph, double gamma, const std::string& normalization, double custom_scale)
      : hamiltonian_(make(graph, gamma, normalization, custom_scale)) {}

  Index size() const { return hamiltonian_.size(); }
  double scale() const { return hamiltonian_.tensor.scale(); }

  double energy(const RealArray& spins) const {
    const auto x = view(spins);
    py::gil_scoped_release release;
    return kspin::energy(hamiltonian_, x);
  }

  py::tuple energy_and_gradient(const RealArray& spins) const {
    const auto x = view(spins);
    RealArray gradient({x.rows(), x.cols()});
    Eigen::Map<kspin::Matrix<double>> g(gradient.mutable_data(), x.rows(), x.cols());
    double value = 0;
    {
      py::gil_scoped_release release;
      value = kspin::energy_with_gradient(hamiltonian_, x, g);
    }
    return py::make_tuple(value, gradient);
  }

 private:
  using Tensor = kspin::GraphReplicaTensor<kspin::SparseTransfer<double>>;
  using Engine = kspin::Hamiltonian<Tensor, kspin::IsingQuadratic<double>>;

  static Engine make(const mc::Graph& graph, double gamma, const std::string& normalization, double custom_scale) {
    kspin::GraphCouplingParameters coupling;
    coupling.gamma = gamma;
    coupling.custom_scale = custom_scale;
    coupling.normalization = parse_choice<kspin::CouplingNormalization>(
        "kspin.core.ReplicaHamiltonian", "normalization", normalization,
        {{"none", kspin::CouplingNormalization::none},
         {"max_degree", kspin::CouplingNormalization::max_degree},
         {"spectral_radius", kspin::CouplingNormalization::spectral_radius},
         {"custom", kspin::CouplingNormalization::custom}});
    Tensor tensor = kspin::graph_replica_tensor<double>(graph.vertex_count, graph.edges, coupling);
    kspin::IsingQuadratic<double> ising(tensor.adjacency());
    return kspin::make_hamiltonian(std::move(tensor), std::move(ising));
  }

  static Eigen::Map<const kspin::Matrix<double>> view(const RealArray& spins) {
    kspin::detail::require(spins.ndim() == 2, "kspin.core.ReplicaHamiltonian", "spins must be an N x K matrix");
    return {spins.data(), spins.shape(0), spins.shape(1)};
  }

  Engine hamiltonian_;
};

void bind_engine(py::module_& m) {
  m.def("hterm_weights", &hterm_weights, py::arg("rewards"), py::arg("gamma"), py::arg("lam"), py::arg("correction"),
        py::arg("ratio_clip"), py::arg("log_probs"), py::arg("behaviour_log_probs"));
  py::class_<ReplicaHamiltonian>(m, "ReplicaHamiltonian")
      .def(py::init<const mc::Graph&, double, const std::string&, double>(), py::arg("graph"), py::arg("gamma"),
           py::arg("normalization"), py::arg("custom_scale"))
      .def_property_readonly("size", &ReplicaHamiltonian::size)
      .def_property_readonly("scale", &ReplicaHamiltonian::scale)
      .def("energy", &ReplicaHamiltonian::energy, py::arg("spins"))
      .def("energy_and_gradient", &ReplicaHamiltonian::energy_and_gradient, py::arg("spins"));
}

}  // namespace

PYBIND11_MODULE(_kspin, m) {
  m.doc() = "kspin's C++ entry points; use the package kspin (kspin.tnco, kspin.maxcut, kspin.rl, kspin.core)";
  py::register_exception_translator([](std::exception_ptr pending) {
    try {
      if (pending) std::rethrow_exception(pending);
    } catch (const py::builtin_exception&) {
      throw;  // pybind11's own (cast errors), translated by pybind11
    } catch (const std::overflow_error&) {
      throw;
    } catch (const std::range_error&) {
      throw;
    } catch (const std::runtime_error& error) {
      PyErr_SetString(PyExc_OSError, error.what());  // kspin's I/O failures (kspin/core/error.hpp)
    }
  });
  bind_tnco(m);
  bind_maxcut(m);
  bind_engine(m);
}
