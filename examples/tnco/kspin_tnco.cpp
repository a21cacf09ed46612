// kspin-tnco: a cheap contraction order for a tensor network (App. E).
//   kspin-tnco FILE [options]              search, print each improvement and the final cost
//   kspin-tnco --tensor-train N [options]  the same on the paper's Table 10 networks
//   kspin-tnco FILE --evaluate PATH        recount the cost of a path file (or of a sliced plan)
//   kspin-tnco FILE --max-width W ...      a sliced plan within 2^W elements per intermediate
//   kspin-tnco FILE ... --contract         then contract the network along it (the slices over
//                                          --threads, and over MPI ranks under mpirun)
#include <kspin/core/budget.hpp>
#include <kspin/core/cli.hpp>
#include <kspin/core/interrupt.hpp>
#include <kspin/core/json.hpp>
#include <kspin/core/mpi.hpp>
#include <kspin/core/random.hpp>
#include <kspin/tnco/tnco.hpp>
#include <kspin/tnco/formats.hpp>
#include <kspin/tnco/qsim.hpp>
#include <kspin/tnco/plan_io.hpp>
#include <kspin/tnco/simplify.hpp>
#include <kspin/tnco/executor.hpp>
#include <kspin/tnco/npy_io.hpp>
#include <kspin/core/text_io.hpp>

#include <cmath>
#include <complex>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>  // sysconf: the machine's memory, for --contract

namespace {

namespace tn = kspin::tnco;
using kspin::Index;

const char* const usage =
    "usage: kspin-tnco FILE [options]\n"
    "       kspin-tnco --tensor-train N | --tensor-ring N [options]\n"
    "       kspin-tnco FILE --evaluate PATH|PLAN [--contract]\n"
    "  FILE                 the network; its format from --format or the extension (.json, .qsim, .txt, .einsum)\n"
    "  --format F           json (cotengra {inputs, output, size_dict}), einsum (equation + shapes),\n"
    "                       adjacency (RLSolver's lists: each adjacent pair one index of dimension 2),\n"
    "                       qsim (a circuit: the closed amplitude network of --bitstring, simplified)\n"
    "  --bitstring B        qsim: the output bits, one 0/1 per qubit (default all 0)\n"
    "  --open-qubits LIST   qsim: leave these qubits open (comma-separated, e.g. 0,5,7): the network gives\n"
    "                       the 2^k amplitudes over their bits, the first listed the slowest\n"
    "  --tensor-train N     N cores in an open chain, bond 2, one open physical leg of 2 each\n"
    "  --tensor-ring N      the same, closed into a ring\n"
    "  --method M           greedy (opt_einsum's rule), random-greedy (cotengra's), optimal (exact, <= 16\n"
    "                       tensors), kspin (the paper's Eq. 20-22), partition (hyper-optimized\n"
    "                       bisection/greedy trees, refined), auto (default: optimal when small,\n"
    "                       greedy for very large networks, partition otherwise)\n"
    "  --time-limit S       wall-clock seconds (default 10); the best path so far is returned, also on\n"
    "                       Ctrl-C (SIGINT or SIGTERM: status interrupted; a second one ends it at once)\n"
    "  --trial-limit N      trials in all (deterministic for a seed; 0 = until the time limit)\n"
    "  --seed N             seed of every random choice (default 1)\n"
    "  --threads T          trials in parallel, 1..1024 (default 1)\n"
    "  --minimize O         flops (default) or width\n"
    "  --path OUT           write the best path (opt_einsum's linear form unless --path-format ssa)\n"
    "  --path-format P      linear (default) or ssa, for --path and --evaluate\n"
    "  --evaluate PATH      recount the cost of the path in PATH instead of searching; a sliced plan\n"
    "                       ({\"path\": [...], \"sliced_indices\": [...]}, as --plan writes it) is recounted\n"
    "                       with its slices\n"
    "  --max-width W        slice: at most 2^W elements in every intermediate of one slice (W >= 0)\n"
    "  --memory BYTES       slice: the same as at most BYTES per intermediate of --dtype\n"
    "  --dtype D            float32, float64, complex64 (default) or complex128, for --memory and --contract\n"
    "  --min-slices N       slice into at least N slices (for parallel workers; default 1)\n"
    "  --slice-outputs      output indices may be sliced (each slice then gives a block of the output)\n"
    "  --plan OUT           write the plan as JSON, {\"path\": [...], \"sliced_indices\": [...]}; the\n"
    "                       path in the --path-format form, the indices by the network's names\n"
    "  --contract           contract the network along the plan in --dtype: a qsim circuit's amplitude(s),\n"
    "                       other networks with the entries of --npy, or random ones drawn from --seed\n"
    "                       (uniform in [-1, 1], both parts when complex); slices over --threads, and over\n"
    "                       the ranks of mpirun -n R\n"
    "                       (rank 0 finds the plan, every rank contracts its share, one sum to rank 0)\n"
    "  --npy DIR            --contract: tensor t's entries from DIR/<t>.npy (t from 0, the network's order;\n"
    "                       the shape its dimensions in index order; float32/64 or complex64/128, C order)\n"
    "  --json               print one final JSON line (progress goes to stderr)\n"
    "  --quiet              no progress lines\n"
    "Costs: log10 F (F = sum of the products of all dimensions of each pairwise step, no factor 2),\n"
    "opt_einsum's cost (2F for steps that sum an index), log2 of the largest intermediate (width).\n"
    "A sliced plan reports the totals over its slices, the width of one slice, the slices, F per slice\n"
    "and the overhead (total F / F of the same path unsliced). A target no plan can meet exits 2.\n"
    "--contract adds the value(s) (at most 1024 printed), the seconds, GFLOP/s (8 real operations per\n"
    "complex multiply-add, 2 per real one) and the peak bytes of the executor's buffers.\n";

struct Options {
  std::string file;
  std::string format;
  std::string bitstring;
  std::vector<Index> open_qubits;
  std::string npy;
  Index train = 0;
  Index ring = 0;
  tn::Method method = tn::Method::automatic;
  tn::Objective minimize = tn::Objective::flops;
  std::string path_out;
  std::string path_format = "linear";
  std::string evaluate_path;
  std::string plan_out;
  double max_width = std::numeric_limits<double>::infinity();
  double memory = 0;  // bytes; 0 = none
  std::string dtype;  // empty = complex64
  std::int64_t min_slices = 1;
  bool slice_outputs = false;
  bool contract = false;
  bool json = false;
  bool quiet = false;
  kspin::Budget budget{};
};

using kspin::cli::bad_argument;
using kspin::cli::parse_integer;
using kspin::cli::parse_real;

Options parse(int argc, char** argv) {
  Options o;
  o.budget.seed = 1;
  for (kspin::cli::ArgumentCursor arguments(argc, argv); !arguments.done();) {
    const std::string flag = arguments.next();
    kspin::cli::exit_with_usage_on_help(flag, usage);
    if (flag == "--json") { o.json = true; continue; }
    if (flag == "--quiet") { o.quiet = true; continue; }
    if (flag == "--slice-outputs") { o.slice_outputs = true; continue; }
    if (flag == "--contract") { o.contract = true; continue; }
    if (flag.rfind("--", 0) != 0) {
      if (!o.file.empty()) bad_argument("more than one network file: '" + o.file + "' and '" + flag + "'");
      o.file = flag;
      continue;
    }
    if (arguments.done()) bad_argument(flag + " needs a value (or is unknown; see --help)");
    const std::string value = arguments.value_of(flag);
    if (flag == "--format") {
      if (value != "json" && value != "einsum" && value != "adjacency" && value != "qsim")
        bad_argument("--format must be json, einsum, adjacency or qsim, got '" + value + "'");
      o.format = value;
    } else if (flag == "--bitstring") {
      o.bitstring = value;
    } else if (flag == "--npy") {
      o.npy = value;
    } else if (flag == "--open-qubits") {
      o.open_qubits.clear();
      std::size_t start = 0;
      while (start <= value.size()) {
        const std::size_t comma = std::min(value.find(',', start), value.size());
        o.open_qubits.push_back(static_cast<Index>(parse_integer(flag, value.substr(start, comma - start), 0, 1 << 30)));
        start = comma + 1;
      }
    } else if (flag == "--tensor-train") {
      o.train = static_cast<Index>(parse_integer(flag, value, 2, 10000000));
    } else if (flag == "--tensor-ring") {
      o.ring = static_cast<Index>(parse_integer(flag, value, 3, 10000000));
    } else if (flag == "--method") {
      try {
        o.method = tn::parse_method(value);
      } catch (const std::invalid_argument& error) {
        bad_argument(std::string("--") + error.what());
      }
    } else if (flag == "--time-limit") {
      o.budget.time_limit_s = parse_real(flag, value, 1e-3, 1e7);
    } else if (flag == "--trial-limit") {
      o.budget.trial_limit = parse_integer(flag, value, 0, std::numeric_limits<long long>::max());
    } else if (flag == "--seed") {
      o.budget.seed = kspin::cli::parse_seed(flag, value);
    } else if (flag == "--threads") {
      o.budget.threads = static_cast<int>(parse_integer(flag, value, 1, 1024));
    } else if (flag == "--minimize") {
      if (value == "flops") o.minimize = tn::Objective::flops;
      else if (value == "width") o.minimize = tn::Objective::width;
      else bad_argument("--minimize must be flops or width, got '" + value + "'");
    } else if (flag == "--path") {
      o.path_out = value;
    } else if (flag == "--path-format") {
      if (value != "linear" && value != "ssa") bad_argument("--path-format must be linear or ssa, got '" + value + "'");
      o.path_format = value;
    } else if (flag == "--evaluate") {
      o.evaluate_path = value;
    } else if (flag == "--plan") {
      o.plan_out = value;
    } else if (flag == "--max-width") {
      o.max_width = parse_real(flag, value, 0, 1e9);
    } else if (flag == "--memory") {
      o.memory = parse_real(flag, value, 1, 1e300);
    } else if (flag == "--dtype") {
      try {
        tn::parse_dtype(value);
      } catch (const std::invalid_argument& error) {
        bad_argument(std::string("--") + error.what());
      }
      o.dtype = value;
    } else if (flag == "--min-slices") {
      o.min_slices = parse_integer(flag, value, 1, std::numeric_limits<std::int64_t>::max());
    } else {
      bad_argument("unknown option " + flag + " (see --help)");
    }
  }
  const int sources = (o.file.empty() ? 0 : 1) + (o.train > 0 ? 1 : 0) + (o.ring > 0 ? 1 : 0);
  if (sources == 0) bad_argument("no network given: a FILE, --tensor-train N or --tensor-ring N");
  if (sources > 1) bad_argument("give one network: a FILE, --tensor-train N or --tensor-ring N");
  const bool qsim = o.format == "qsim" || (o.format.empty() && o.file.ends_with(".qsim"));
  if (!o.bitstring.empty() && !qsim) bad_argument("--bitstring is for qsim circuits");
  if (!o.open_qubits.empty() && !qsim) bad_argument("--open-qubits is for qsim circuits");
  if (!o.npy.empty() && !o.contract) bad_argument("--npy is for --contract");
  if (!o.npy.empty() && qsim) bad_argument("--npy is for networks without entries (a qsim circuit has its gates)");
  if (o.memory > 0 && std::isfinite(o.max_width)) bad_argument("give --max-width or --memory, not both");
  if (!o.dtype.empty() && o.memory == 0 && !o.contract) bad_argument("--dtype is for --memory and --contract");
  if (!o.evaluate_path.empty() && (o.memory > 0 || std::isfinite(o.max_width) || o.min_slices > 1 || !o.plan_out.empty()))
    bad_argument("--evaluate recounts a path or plan; --max-width, --memory, --min-slices and --plan are for the search");
  return o;
}

std::string number(double value, int digits = 6) {
  if (!std::isfinite(value)) return "null";
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << value;
  return out.str();
}

// F itself for the JSON line, beside its log10 (which is null for F = 0, a network of one tensor),
// in 17 significant digits; null past the range of a double.
std::string flops_text(const tn::ContractionCost& cost) {
  const double flops = cost.flops.to_double();
  if (!std::isfinite(flops)) return "null";
  std::ostringstream out;
  out << std::setprecision(17) << flops;
  return out.str();
}

std::string format_of(const Options& o) {
  if (!o.format.empty()) return o.format;
  const std::string extension = std::filesystem::path(o.file).extension().string();
  if (extension == ".json") return "json";
  if (extension == ".qsim") return "qsim";
  if (extension == ".einsum" || extension == ".eq") return "einsum";
  if (extension == ".txt") return "adjacency";
  bad_argument("cannot tell the format of '" + o.file + "' from its extension; give --format");
}

struct Loaded {
  tn::Network network;
  tn::NetworkValues values;  // a qsim circuit's gate entries or --npy's; empty for random entries
  bool complex_entries = false;  // some entry has an imaginary part (a gate, a complex .npy)
  std::string instance;
  std::string note;  // what the qsim simplification left, for the progress stream
};

// Tensor t's entries from DIR/<t>.npy, its shape checked against the network's dimensions.
void load_npy(const Options& o, Loaded& loaded) {
  const tn::Network& network = loaded.network;
  for (std::size_t t = 0; t < network.tensors.size(); ++t) {
    const std::filesystem::path file = std::filesystem::path(o.npy) / (std::to_string(t) + ".npy");
    tn::NpyArray array = tn::read_npy_file(file);
    std::vector<std::int64_t> expected;
    for (const Index i : network.tensors[t]) expected.push_back(network.dimensions[static_cast<std::size_t>(i)]);
    if (array.shape != expected) {
      const auto text = [](const std::vector<std::int64_t>& dims) {
        std::string out = "(";
        for (std::size_t k = 0; k < dims.size(); ++k) {  // not ", " + to_string: GCC 12 warns falsely on it
          if (k > 0) out += ", ";
          out += std::to_string(dims[k]);
        }
        return out + ")";
      };
      kspin::detail::fail(file.string(), "the array has the shape ", text(array.shape), ", tensor ", t, " of the network ",
                          text(expected));
    }
    loaded.complex_entries = loaded.complex_entries || array.dtype == "complex64" || array.dtype == "complex128";
    loaded.values.push_back(std::move(array.values));
  }
}

Loaded load(const Options& o) {
  Loaded loaded;
  if (o.train > 0) {
    loaded.network = tn::tensor_train(o.train);
    loaded.instance = "tensor-train-" + std::to_string(o.train);
    return loaded;
  }
  if (o.ring > 0) {
    loaded.network = tn::tensor_ring(o.ring);
    loaded.instance = "tensor-ring-" + std::to_string(o.ring);
    return loaded;
  }
  loaded.instance = std::filesystem::path(o.file).stem().string();
  const std::string format = format_of(o);
  if (format == "json") {
    loaded.network = tn::read_cotengra_json_file(o.file);
  } else if (format == "einsum") {
    loaded.network = tn::read_einsum_file(o.file);
  } else if (format == "adjacency") {
    loaded.network = tn::read_rlsolver_file(o.file);
  } else {
    const tn::QsimCircuit circuit = tn::read_qsim_file(o.file);
    const std::string bits = o.bitstring.empty() ? std::string(static_cast<std::size_t>(circuit.qubit_count), '0') : o.bitstring;
    const tn::NetworkWithValues amplitude = tn::qsim_amplitude_network(circuit, bits, o.open_qubits);
    tn::SimplifiedNetwork simplified = tn::simplify(amplitude.network, amplitude.values);
    loaded.network = simplified.network;
    loaded.values = std::move(simplified.values);
    loaded.complex_entries = true;
    std::ostringstream note;
    note << "qsim amplitude network: " << simplified.report.tensors_before << " tensors, "
         << simplified.report.indices_before << " indices; simplified to " << simplified.report.tensors_after
         << " tensors, " << simplified.report.indices_after << " indices";
    loaded.note = note.str();
  }
  return loaded;
}

// Prints every new best path (the searches call on_step one call at a time).
struct Progress {
  std::ostream* out;
  bool on_step(const tn::PathProgress& progress) {
    if (out)
      *out << (progress.cost.flops.is_zero() ? "F 0" : "log10 F " + number(progress.cost.log10_flops(), 4))
           << ", width " << number(progress.cost.log2_width, 1) << ", at " << number(progress.elapsed_s, 3) << " s"
           << std::endl;
    return false;
  }
};

// The width target of the options: --max-width, or --memory in --dtype elements; infinity = none.
double target_width(const Options& o) {
  if (o.memory > 0) return tn::log2_width_for_memory(o.memory, tn::parse_dtype(o.dtype.empty() ? "complex64" : o.dtype));
  return o.max_width;
}

std::string slice_count_text(const tn::SlicedCost& sliced) {
  if (sliced.slice_count) return std::to_string(*sliced.slice_count);
  std::ostringstream out;
  out << std::setprecision(6) << sliced.slices.to_double();
  return out.str();
}

// What --contract gives, the values in double precision whatever the dtype; the counts are the
// whole job's (every rank), the times and bytes rank 0's.
struct Contracted {
  tn::Dtype dtype = tn::Dtype::complex64;
  std::vector<std::complex<double>> values;
  kspin::Status status = kspin::Status::completed;
  std::int64_t slices_done = 0;
  double seconds = 0;
  double gflops = 0;  // the job's real operations over rank 0's seconds
  double permute_share = 0;  // of the thread-seconds in permutations and products
  std::int64_t peak_bytes = 0;
  int ranks = 1;
  // Over ranks: the slowest rank's contraction, rank 0's wait for the others at a barrier after
  // its own, and then the reduction alone (one MPI_Reduce of the output into rank 0).
  double slowest_rank_seconds = 0;
  double wait_seconds = 0;
  double reduce_seconds = 0;
};

// Contraction progress on rank 0: slices done of its share, rate, time left.
struct ContractionLines {
  std::ostream* out;
  void on_step(const tn::ContractionProgress& progress) {
    if (out)
      *out << "contracted " << progress.slices_done << " of " << progress.slices << " slices, "
           << number(progress.slices_per_s, 3) << " slices/s, about " << number(progress.seconds_left, 1) << " s left"
           << std::endl;
  }
};

// The entries to contract: the circuit's or --npy's, else uniform in [-1, 1] (both parts when
// complex) from --seed, the same on every rank.
template <class T> std::vector<std::vector<T>> contraction_inputs(const Options& o, const Loaded& loaded) {
  if (!loaded.values.empty()) return tn::entries_as<T>(loaded.values);
  const tn::Network& network = loaded.network;
  std::vector<std::vector<T>> inputs(network.tensors.size());
  kspin::Rng rng(o.budget.seed);
  for (std::size_t t = 0; t < inputs.size(); ++t) {
    std::int64_t size = 1;
    for (const Index i : network.tensors[t]) size *= network.dimensions[static_cast<std::size_t>(i)];
    inputs[t].reserve(static_cast<std::size_t>(size));
    for (std::int64_t e = 0; e < size; ++e) {
      if constexpr (std::is_floating_point_v<T>) {
        inputs[t].push_back(static_cast<T>(kspin::uniform(rng, -1, 1)));
      } else {
        using Real = typename T::value_type;
        const double re = kspin::uniform(rng, -1, 1), im = kspin::uniform(rng, -1, 1);
        inputs[t].emplace_back(static_cast<Real>(re), static_cast<Real>(im));
      }
    }
  }
  return inputs;
}

template <class T>
Contracted contract_as(const Options& o, const Loaded& loaded, const tn::SlicedPlan& plan, std::ostream* progress) {
  const kspin::mpi::Session& mpi = kspin::mpi::session();
  const std::vector<std::vector<T>> inputs = contraction_inputs<T>(o, loaded);
  tn::ExecutorParameters parameters;
  parameters.threads = o.budget.threads;
  parameters.worker = static_cast<std::uint64_t>(mpi.rank);
  parameters.workers = static_cast<std::uint64_t>(mpi.size);
  // A plan beyond the machine's memory is an error before anything is allocated, not a kill.
  const long pages = sysconf(_SC_PHYS_PAGES), page_size = sysconf(_SC_PAGESIZE);
  if (pages > 0 && page_size > 0) parameters.memory_limit_bytes = static_cast<double>(pages) * static_cast<double>(page_size);
  tn::ContractionResult<T> result = tn::contract(loaded.network, inputs, plan, parameters, ContractionLines{progress});
  Contracted contracted;
  kspin::Stopwatch timer;
  kspin::mpi::barrier();
  contracted.wait_seconds = timer.elapsed_s();
  timer.restart();
  kspin::mpi::sum_to_root(result.values, 0);
  contracted.reduce_seconds = timer.elapsed_s();
  contracted.slowest_rank_seconds = kspin::mpi::max(result.seconds);
  contracted.slices_done = kspin::mpi::sum(static_cast<std::int64_t>(result.slices_done));
  const std::int64_t unfinished = kspin::mpi::sum(result.status == kspin::Status::completed ? 0 : 1);
  contracted.status = unfinished == 0 ? kspin::Status::completed : (result.status == kspin::Status::completed ? kspin::Status::interrupted : result.status);
  for (const T& v : result.values) contracted.values.emplace_back(static_cast<std::complex<double>>(v));
  contracted.seconds = result.seconds;
  const double multiply_adds = result.slices_done > 0 ? result.multiply_adds / static_cast<double>(result.slices_done) : 0;
  contracted.gflops = result.seconds > 0 ? multiply_adds * static_cast<double>(contracted.slices_done) *
                                               tn::real_flops_per_multiply_add<T> / result.seconds / 1e9
                                         : 0;
  const double busy = result.permute_seconds + result.product_seconds;
  contracted.permute_share = busy > 0 ? result.permute_seconds / busy : 0;
  contracted.peak_bytes = result.peak_bytes;
  contracted.ranks = mpi.size;
  return contracted;
}

Contracted contract_plan(const Options& o, const Loaded& loaded, const tn::SlicedPlan& plan, std::ostream* progress) {
  const tn::Dtype dtype = tn::parse_dtype(o.dtype.empty() ? "complex64" : o.dtype);
  Contracted contracted;
  switch (dtype) {
    case tn::Dtype::float32: contracted = contract_as<float>(o, loaded, plan, progress); break;
    case tn::Dtype::float64: contracted = contract_as<double>(o, loaded, plan, progress); break;
    case tn::Dtype::complex64: contracted = contract_as<std::complex<float>>(o, loaded, plan, progress); break;
    case tn::Dtype::complex128: contracted = contract_as<std::complex<double>>(o, loaded, plan, progress); break;
  }
  contracted.dtype = dtype;
  return contracted;
}

// At most this many values are printed.
constexpr std::size_t printed_values = 1024;

std::string value_text(std::complex<double> v, bool complex) {
  std::string out;
  if (complex) out += '[';
  kspin::json::append_number(out, v.real(), 17);
  if (complex) {
    out += ", ";
    kspin::json::append_number(out, v.imag(), 17);
    out += ']';
  }
  return out;
}

// `result`: the search (its time_s the whole run's), or null for --evaluate; `sliced_trials`:
// those find_plan ran, or -1 without a target.
// `contracted`: what --contract gave, or null.
void print_result(const Options& o, const Loaded& loaded, const tn::SlicedPlan& plan, const tn::SlicedCost& sliced,
                  const tn::SearchResult* result, std::int64_t sliced_trials = -1, const Contracted* contracted = nullptr) {
  const bool complex = contracted != nullptr && (contracted->dtype == tn::Dtype::complex64 || contracted->dtype == tn::Dtype::complex128);
  const tn::Network& network = loaded.network;
  const tn::ContractionCost cost = sliced.total();
  std::vector<std::string> sliced_names;
  for (const Index i : plan.sliced) sliced_names.push_back(tn::index_label(network, i));
  if (o.json) {
    kspin::json::JsonObject line;
    line.add("instance", loaded.instance)
        .add("tensors", network.tensor_count())
        .add("indices", network.index_count())
        .add_raw("log10_flops", number(cost.log10_flops()))
        .add_raw("log10_opt_einsum_cost", number(cost.log10_opt_einsum_cost()))
        .add_raw("log2_width", number(cost.log2_width, 3))
        .add_raw("log10_total_write", number(cost.log10_total_write()))
        .add_raw("flops", flops_text(cost))
        .add_array("sliced_indices", sliced_names)
        .add_raw("slices", slice_count_text(sliced))
        .add("slices_exact", sliced.slice_count.has_value())
        .add_raw("log10_flops_per_slice", number(sliced.log10_flops_per_slice()))
        .add_raw("slicing_overhead", number(sliced.overhead()));
    if (std::isfinite(o.max_width) || o.memory > 0) line.add_raw("max_log2_width", number(target_width(o), 3));
    if (result != nullptr) {
      line.add_raw("time_s", number(result->time_s))
          .add_raw("time_to_best_s", number(result->time_to_best_s))
          .add("seed", o.budget.seed)
          .add("threads", o.budget.threads)
          .add("method", tn::to_string(result->method))
          .add("minimize", tn::to_string(o.minimize))
          .add("trials", result->trials);
      if (sliced_trials >= 0) line.add("sliced_trials", sliced_trials);
      line.add("status", kspin::to_string(result->status));
    }
    if (contracted != nullptr) {
      std::string values = "[";
      for (std::size_t k = 0; k < contracted->values.size() && k < printed_values; ++k) {
        if (k > 0) values += ", ";
        values += value_text(contracted->values[k], complex);
      }
      values += ']';
      line.add("dtype", tn::to_string(contracted->dtype))
          .add("output_size", static_cast<std::int64_t>(contracted->values.size()))
          .add_raw("values", values)
          .add("values_complete", contracted->values.size() <= printed_values)
          .add("slices_contracted", contracted->slices_done)
          .add("contract_status", kspin::to_string(contracted->status))
          .add_raw("contract_seconds", number(contracted->seconds))
          .add_raw("gflops", number(contracted->gflops, 3))
          .add_raw("permute_share", number(contracted->permute_share, 3))
          .add("peak_bytes", contracted->peak_bytes)
          .add("ranks", contracted->ranks);
      if (contracted->ranks > 1)
        line.add_raw("slowest_rank_seconds", number(contracted->slowest_rank_seconds))
            .add_raw("wait_seconds", number(contracted->wait_seconds))
            .add_raw("reduce_seconds", number(contracted->reduce_seconds));
    }
    const bool interrupted = (result != nullptr && result->status == kspin::Status::interrupted) ||
                             (contracted != nullptr && contracted->status == kspin::Status::interrupted);
    line.add("interrupted", interrupted);
    std::cout << line.str() << std::endl;
  } else {
    if (cost.flops.is_zero())  // a network of one tensor: no pairwise step, log10 F undefined
      std::cout << "F 0 (no pairwise step: the network is one tensor), width " << number(cost.log2_width, 1);
    else
      std::cout << "log10 F " << number(cost.log10_flops(), 4) << " (opt_einsum's cost: log10 "
                << number(cost.log10_opt_einsum_cost(), 4) << "), width " << number(cost.log2_width, 1);
    if (!plan.sliced.empty()) {
      std::cout << "; " << slice_count_text(sliced) << " slices (";
      for (std::size_t k = 0; k < sliced_names.size(); ++k) std::cout << (k > 0 ? " " : "") << sliced_names[k];
      std::cout << "), log10 F per slice " << number(sliced.log10_flops_per_slice(), 4) << ", overhead "
                << number(sliced.overhead(), 3);
    }
    if (result != nullptr)
      std::cout << "; " << tn::to_string(result->method) << ", best found at " << number(result->time_to_best_s, 3)
                << " s of " << number(result->time_s, 3) << " s, " << result->trials << " trials, "
                << kspin::to_string(result->status);
    std::cout << std::endl;
    if (contracted != nullptr) {
      std::cout << (contracted->values.size() == 1 ? "value " : "values ");
      for (std::size_t k = 0; k < contracted->values.size() && k < 16; ++k)
        std::cout << (k > 0 ? " " : "") << value_text(contracted->values[k], complex);
      if (contracted->values.size() > 16) std::cout << " ... (" << contracted->values.size() << " in all; --json prints " << printed_values << ")";
      std::cout << "\n" << tn::to_string(contracted->dtype) << ", " << contracted->slices_done << " slices in "
                << number(contracted->seconds, 3) << " s on " << contracted->ranks << (contracted->ranks == 1 ? " rank" : " ranks")
                << " x " << o.budget.threads << (o.budget.threads == 1 ? " thread, " : " threads, ") << number(contracted->gflops, 2)
                << " GFLOP/s, " << number(100 * contracted->permute_share, 1) << "% of the time in permutations, peak "
                << contracted->peak_bytes << " bytes, " << kspin::to_string(contracted->status) << std::endl;
      if (contracted->ranks > 1)
        std::cout << "ranks: the slowest contracted for " << number(contracted->slowest_rank_seconds, 3)
                  << " s, rank 0 waited " << number(contracted->wait_seconds, 3) << " s for the others, the reduction took "
                  << number(contracted->reduce_seconds, 6) << " s" << std::endl;
    }
  }
}

// Rank 0's plan on every rank.
tn::SlicedPlan share_plan(tn::SlicedPlan plan) {
  if (kspin::mpi::session().size == 1) return plan;
  std::vector<Index> sizes = {static_cast<Index>(plan.path.steps.size()), static_cast<Index>(plan.sliced.size())};
  kspin::mpi::broadcast(sizes, 0);
  std::vector<Index> flat;
  for (const tn::PathStep& step : plan.path.steps) flat.insert(flat.end(), step.begin(), step.end());
  flat.insert(flat.end(), plan.sliced.begin(), plan.sliced.end());
  flat.resize(static_cast<std::size_t>(2 * sizes[0] + sizes[1]));
  kspin::mpi::broadcast(flat, 0);
  plan.path.steps.resize(static_cast<std::size_t>(sizes[0]));
  for (std::size_t k = 0; k < plan.path.steps.size(); ++k) plan.path.steps[k] = {flat[2 * k], flat[2 * k + 1]};
  plan.sliced.assign(flat.begin() + 2 * sizes[0], flat.end());
  return plan;
}

int run(const Options& o) {
  // Ctrl-C from here on: the search returns its best path so far, a contraction the slices done,
  // status interrupted (a second Ctrl-C ends the program at once).
  kspin::install_interrupt_handler();
  const kspin::mpi::Session& mpi = kspin::mpi::session();
  if (mpi.size > 1 && !o.contract) bad_argument("under mpirun, kspin-tnco needs --contract (the ranks share the slices)");
  const bool root = mpi.rank == 0;
  Loaded loaded = load(o);
  const tn::Network& network = loaded.network;
  tn::validate(network, loaded.instance);
  if (!o.npy.empty()) load_npy(o, loaded);
  if (o.contract && loaded.complex_entries && (o.dtype == "float32" || o.dtype == "float64"))
    bad_argument("--dtype " + o.dtype + " would drop the imaginary parts of " +
                 (o.npy.empty() ? "a circuit's gates" : "the complex entries of --npy") + "; contract in complex64 or complex128");
  const tn::PathForm form = o.path_format == "ssa" ? tn::PathForm::ssa : tn::PathForm::linear;
  if (!o.evaluate_path.empty()) {
    const std::string text = kspin::detail::read_text_file(o.evaluate_path);
    tn::SlicedPlan plan;
    if (tn::looks_like_plan(text)) {
      plan = tn::parse_plan_json(text, network, o.evaluate_path, form, o.slice_outputs);
    } else {
      plan.path = form == tn::PathForm::ssa
                      ? tn::parse_ssa_path(text, o.evaluate_path, network.tensor_count())
                      : tn::linear_to_ssa(network.tensor_count(), tn::parse_linear_path(text, o.evaluate_path, network.tensor_count()),
                                          o.evaluate_path);
    }
    const tn::SlicedCost cost = tn::sliced_cost(network, plan);
    if (!o.contract) {
      print_result(o, loaded, plan, cost, nullptr);
      return 0;
    }
    std::ostream* progress = o.quiet || !root ? nullptr : (o.json ? &std::cerr : &std::cout);
    const Contracted contracted = contract_plan(o, loaded, plan, progress);
    if (!root) return 0;
    print_result(o, loaded, plan, cost, nullptr, -1, &contracted);
    return kspin::cli::exit_code_of(contracted.status);  // 130 / 143 after Ctrl-C / SIGTERM
  }
  tn::SliceTarget target;
  target.max_log2_width = target_width(o);
  target.min_slices = o.min_slices;
  target.slice_outputs = o.slice_outputs;
  tn::check_slice_target(network, target, loaded.instance);  // an impossible target ends here, before the search
  o.budget.validate("Budget");
  std::ostream* progress_stream = o.quiet || !root ? nullptr : (o.json ? &std::cerr : &std::cout);
  if (progress_stream) {
    if (!loaded.note.empty()) *progress_stream << loaded.note << '\n';
    *progress_stream << loaded.instance << ": " << network.tensor_count() << " tensors, " << network.index_count()
                     << " indices, method " << tn::to_string(o.method) << ", time limit " << o.budget.time_limit_s << " s, seed "
                     << o.budget.seed << ", threads " << o.budget.threads << ", minimize "
                     << tn::to_string(o.minimize);
    if (target.active())
      *progress_stream << ", target width " << (std::isfinite(target.max_log2_width) ? number(target.max_log2_width, 3) : "none")
                       << ", min slices " << target.min_slices;
    *progress_stream << std::endl;
  }
  tn::PlanResult found;
  if (root) found = tn::find_plan(network, o.method, o.budget, target, tn::SliceFinderParameters{}, o.minimize, Progress{progress_stream});
  found.plan = share_plan(found.plan);
  if (!root) {  // the other ranks contract their share of rank 0's plan
    contract_plan(o, loaded, found.plan, nullptr);
    return 0;
  }
  if (progress_stream && target.active())
    *progress_stream << "sliced: " << slice_count_text(found.cost) << " slices, log10 F " << number(found.cost.log10_flops(), 4)
                     << " in all, width " << number(found.cost.log2_width(), 1) << "; " << found.sliced_trials
                     << " sliced partition trials" << (found.best_sliced_trial >= 0 ? ", the plan from one of them" : "") << std::endl;
  if (!o.path_out.empty()) {
    if (o.path_format == "ssa") tn::write_path_file(o.path_out, found.plan.path);
    else tn::write_path_file(o.path_out, tn::ssa_to_linear(network.tensor_count(), found.plan.path));
  }
  if (!o.plan_out.empty()) tn::write_plan_file(o.plan_out, network, found.plan, form);
  tn::SearchResult shown = found.search;
  shown.time_s = found.time_s;
  if (o.contract) {
    const Contracted contracted = contract_plan(o, loaded, found.plan, progress_stream);
    print_result(o, loaded, found.plan, found.cost, &shown, target.active() ? found.sliced_trials : -1, &contracted);
    return kspin::cli::exit_code_of(shown.status == kspin::Status::interrupted ? shown.status : contracted.status);
  }
  print_result(o, loaded, found.plan, found.cost, &shown, target.active() ? found.sliced_trials : -1);
  return kspin::cli::exit_code_of(shown.status);  // 130 / 143 after Ctrl-C / SIGTERM: the best plan so far written
}

}  // namespace

// Exit codes (kspin/core/cli.hpp): 0 success, 1 a file that cannot be opened, read or written,
// 2 bad input (a bad option, a malformed network or path file), 130 / 143 a SIGINT / SIGTERM ended
// the search or the contraction (the best plan so far, or the slices done, was written;
// "interrupted": true). The usage follows only a bad option.
int main(int argc, char** argv) {
  return kspin::mpi::finish(kspin::cli::parse_and_run("kspin-tnco", usage, [&] { return parse(argc, argv); }, run));
}
