// Tests for kspin/rl/algo/checkpoint.hpp and state_io.hpp: named, shape-checked records.
#include "rl/algo/support.hpp"
#include "support/helpers.hpp"
#include "support/processes.hpp"

#include <kspin/rl/rl.hpp>

#include <catch2/catch.hpp>

#include <fstream>
#include <iterator>
#include <string>


using namespace kspin;
using namespace kspin::rl;

TEST_CASE("a checkpoint reads back every record bit for bit", "[rl][checkpoint]") {
  testing::TemporaryDirectory dir("checkpoint_roundtrip");
  const std::string path = (dir.path / "state.bin").string();
  Matrix<double> m(2, 3);
  m << 1, 2, 3, 4, 5, 0.1 + 0.2;
  const Vector<float> v = Vector<float>::LinSpaced(5, -1.0f, 1.0f);
  Rng rng(42);
  rng();
  const std::vector<Index> counts{3, 1, 4};
  {
    CheckpointWriter out(path, "test");
    out.write("matrix", m);
    out.write("vector", v);
    out.write("real", 2.5);
    out.write("count", std::int64_t{-7});
    out.write("flag", true);
    out.write_bytes("rng", rng);
    out.write_bytes("counts", counts);
    out.commit();
  }
  CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
  CheckpointReader in(path, "test");
  Matrix<double> m2;
  Vector<float> v2;
  double real = 0;
  std::int64_t count = 0;
  bool flag = false;
  Rng rng2(0);
  std::vector<Index> counts2;
  in.read("matrix", m2, 2, 3);
  in.read("vector", v2, 5);
  in.read("real", real);
  in.read("count", count);
  in.read("flag", flag);
  in.read_bytes("rng", rng2);
  in.read_bytes("counts", counts2, 3);
  in.finish();
  CHECK(m2 == m);
  CHECK(v2 == v);
  CHECK(real == 2.5);
  CHECK(count == -7);
  CHECK(flag);
  CHECK(rng2() == rng());  // the stream continues where it was saved
  CHECK(counts2 == counts);
}

TEST_CASE("a checkpoint on a full file system (RLIMIT_FSIZE, as ulimit -f) is a clear error, the old one intact",
          "[rl][checkpoint]") {
  testing::TemporaryDirectory dir("checkpoint_full");
  const std::string path = (dir.path / "checkpoint.bin").string();
  {
    CheckpointWriter out(path, "test");
    out.write("real", 1.5);
    out.commit();
  }
  const auto bytes_of = [](const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::string old = bytes_of(path);
  // 8 MB of records past a 64 KiB limit. Exit 0: commit() raised a runtime_error naming the
  // checkpoint; 1: it did not.
  const int code = testing::exit_code_with_file_size_limit(64 << 10, [&] {
    try {
      CheckpointWriter out(path, "test");
      out.write("large", Matrix<double>::Ones(1000, 1000).eval());
      out.commit();
    } catch (const std::runtime_error& error) {
      return std::string(error.what()).find("checkpoint") != std::string::npos ? 0 : 2;
    }
    return 1;
  });
  CHECK(code == 0);
  CHECK(bytes_of(path) == old);  // the old checkpoint, whole
  CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
  CheckpointReader in(path, "test");
  double real = 0;
  in.read("real", real);
  in.finish();
  CHECK(real == 1.5);
}

TEST_CASE("a checkpoint of another kind, shape or length is refused", "[rl][checkpoint]") {
  testing::TemporaryDirectory dir("checkpoint_refused");
  const std::string path = (dir.path / "state.bin").string();
  {
    CheckpointWriter out(path, "ppo Pendulum-v1");
    out.write("weights", Vector<double>::Ones(4).eval());
    out.write("steps", std::int64_t{10});
    out.commit();
  }
  REQUIRE_INVALID(CheckpointReader(path, "ddpg Pendulum-v1"), path, "not a checkpoint of this kind", "ppo Pendulum-v1");
  Vector<double> w;
  {
    CheckpointReader in(path, "ppo Pendulum-v1");
    REQUIRE_INVALID(in.read("weights", w, 5), "record 'weights' has shape 4 x 1", "expected 5 x 1", "another configuration");
  }
  {
    CheckpointReader in(path, "ppo Pendulum-v1");
    REQUIRE_INVALID(in.read("bias", w, 4), "expected record 'bias', found 'weights'");
  }
  {
    CheckpointReader in(path, "ppo Pendulum-v1");
    in.read("weights", w, 4);
    REQUIRE_INVALID(in.finish(), "more records than this configuration reads");
  }
  {
    CheckpointReader in(path, "ppo Pendulum-v1");
    Vector<float> as_float;
    REQUIRE_INVALID(in.read("weights", as_float, 4), "type");
  }
  // bytes after the end marker (two files run together, say)
  {
    std::ofstream(path, std::ios::binary | std::ios::app) << "x";
    CheckpointReader in(path, "ppo Pendulum-v1");
    std::int64_t steps = 0;
    in.read("weights", w, 4);
    in.read("steps", steps);
    REQUIRE_INVALID(in.finish(), path, "the checkpoint has bytes after its end marker");
    std::filesystem::resize_file(path, std::filesystem::file_size(path) - 1);
  }
  // truncated files (a kill can not make one, but a disk can)
  const std::uintmax_t size = std::filesystem::file_size(path);
  // (longest first: resize_file to more bytes than the file has pads it with zeros)
  for (const std::uintmax_t keep : {size - 4, size / 2, std::uintmax_t{5}}) {
    std::filesystem::resize_file(path, keep);
    // 5 bytes leave only part of the header: "found 'kspin'" where the kind and version should be
    const char* expected = keep == 5 ? "not a checkpoint of this kind and version" : "truncated";
    const auto read_all = [&] {
      CheckpointReader in(path, "ppo Pendulum-v1");
      std::int64_t steps = 0;
      in.read("weights", w, 4);
      in.read("steps", steps);
      in.finish();
    };
    REQUIRE_INVALID(read_all(), path, expected);
  }
  REQUIRE_RUNTIME_ERROR(CheckpointReader((dir.path / "missing.bin").string(), "x"), "cannot open the checkpoint");
  // a checkpoint that cannot be created is an I/O failure too
  REQUIRE_RUNTIME_ERROR(CheckpointWriter((dir.path / "no-such-dir" / "state.bin").string(), "x"),
                        "no-such-dir", "cannot write the checkpoint");
}

TEST_CASE("a record's shape from the file is checked against the bytes left before anything is sized by it",
          "[rl][checkpoint]") {
  testing::TemporaryDirectory dir("checkpoint_corrupt_shape");
  const std::string path = (dir.path / "state.bin").string();
  const std::vector<std::int64_t> log{4, 5, 6};
  {
    CheckpointWriter out(path, "test");
    out.write_bytes("log", log);
    out.commit();
  }
  // The first record's rows field: after the header line, the name's length and name, the type.
  const std::streamoff rows_at = static_cast<std::streamoff>(std::string("kspin-checkpoint 1 test\n").size() + 4 + 3 + 1);
  const auto set_rows = [&](std::int64_t rows) {
    std::fstream file(path, std::ios::binary | std::ios::in | std::ios::out);
    file.seekp(rows_at);
    file.write(reinterpret_cast<const char*>(&rows), sizeof rows);
  };
  std::vector<std::int64_t> back;
  {
    CheckpointReader in(path, "test");
    in.read_bytes("log", back, in.peek_rows("log"));
    in.finish();
    CHECK(back == log);
  }
  set_rows(std::int64_t(1) << 40);  // 2^40 entries of 8 bytes: would be 8 TB
  {
    CheckpointReader in(path, "test");
    REQUIRE_INVALID(in.read_bytes("log", back, in.peek_rows("log")), "record 'log' of shape 1099511627776 x 8",
                    "needs more bytes than the file holds");
  }
  set_rows(-1);
  {
    CheckpointReader in(path, "test");
    REQUIRE_INVALID(in.peek_rows("log"), "record 'log' has a negative shape -1 x 8");
  }
  set_rows(4);  // one entry more than written: the end marker's bytes are not enough
  {
    CheckpointReader in(path, "test");
    REQUIRE_INVALID(in.read_bytes("log", back, in.peek_rows("log")), "needs more bytes than the file holds");
  }
}

TEST_CASE("next_record_is looks at the next record's name without consuming it", "[rl][checkpoint]") {
  testing::TemporaryDirectory dir("checkpoint_next_record");
  const std::string path = (dir.path / "state.bin").string();
  {
    CheckpointWriter out(path, "test");
    out.write("first", 1.5);
    out.write("optional", std::int64_t{9});
    out.commit();
  }
  CheckpointReader in(path, "test");
  CHECK_FALSE(in.next_record_is("optional"));
  CHECK(in.next_record_is("first"));
  double first = 0;
  in.read("first", first);
  CHECK(first == 1.5);
  CHECK_FALSE(in.next_record_is("optiona"));
  CHECK(in.next_record_is("optional"));
  std::int64_t optional = 0;
  in.read("optional", optional);
  CHECK(optional == 9);
  CHECK_FALSE(in.next_record_is("optional"));  // the end marker is no record
  in.finish();
}

TEST_CASE("an unfinished checkpoint writer leaves no file", "[rl][checkpoint]") {
  testing::TemporaryDirectory dir("checkpoint_unfinished");
  const std::string path = (dir.path / "state.bin").string();
  { CheckpointWriter out(path, "test"); out.write("x", 1.0); }  // destroyed without commit()
  CHECK_FALSE(std::filesystem::exists(path));
  CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
}

TEST_CASE("state_io round-trips a segment buffer and a vector environment", "[rl][checkpoint]") {
  testing::TemporaryDirectory dir("checkpoint_state_io");
  const std::string path = (dir.path / "state.bin").string();
  SegmentBufferParameters sp;
  sp.segment_length = 3;
  sp.capacity = 4;
  SegmentBuffer buffer = make_segment_buffer(sp, 0.99, 1, 1, 2);
  VectorEnvironment<reach_target::Parameters> env = make_vector_environment(reach_target::Parameters{}, 2);
  reset(env, 9);
  for (int t = 0; t < 7; ++t) {
    const Matrix<double> actions = Matrix<double>::Constant(1, 2, 0.1 * t - 0.3);
    for (Index c = 0; c < 2; ++c)
      record_step(buffer, c, env.observations.col(c), actions.col(c), -0.5 * t, false, -1.0 * t);
    step(env, actions);
  }
  {
    CheckpointWriter out(path, "io");
    save_segment_buffer(out, "d2", buffer);
    save_vector_environment(out, "env", env);
    out.commit();
  }
  SegmentBuffer loaded_buffer = make_segment_buffer(sp, 0.99, 1, 1, 2);
  VectorEnvironment<reach_target::Parameters> loaded_env = make_vector_environment(reach_target::Parameters{}, 2);
  CheckpointReader in(path, "io");
  load_segment_buffer(in, "d2", loaded_buffer);
  load_vector_environment(in, "env", loaded_env);
  in.finish();
  CHECK(loaded_buffer.size == buffer.size);
  CHECK(loaded_buffer.rewards == buffer.rewards);
  CHECK(loaded_buffer.staging[1].count == buffer.staging[1].count);
  CHECK(loaded_buffer.staging[1].actions == buffer.staging[1].actions);
  CHECK(loaded_env.observations == env.observations);
  // both continue identically: same observations and rewards step after step
  for (int t = 0; t < 30; ++t) {
    const Matrix<double> actions = Matrix<double>::Constant(1, 2, 0.05 * t - 0.7);
    step(env, actions);
    step(loaded_env, actions);
    REQUIRE(loaded_env.observations == env.observations);
    REQUIRE(loaded_env.rewards == env.rewards);
  }
}
