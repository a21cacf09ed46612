// Replays files through a fuzz target (targets.hpp), as ctest does for every corpus file:
//     kspin_fuzz_replay TARGET FILE_OR_DIRECTORY...
//     kspin_fuzz_replay --write-seed TARGET FILE     (a target's own seed input, where it has one)
// Exit 0 when every file was read, parsed or refused with std::invalid_argument, and every check
// held; 1 with the file's name on the first finding; 2 for a bad command line.
#include "targets.hpp"

#include <algorithm>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  if (argc == 4 && std::string(argv[1]) == "--write-seed") {
    const kspin::fuzz::NamedTarget* named = kspin::fuzz::find_named_target(argv[2]);
    if (named == nullptr || named->make_seed == nullptr) {
      std::cerr << "kspin_fuzz_replay: " << argv[2] << " makes no seed\n";
      return 2;
    }
    const std::string seed = named->make_seed();
    std::ofstream out(argv[3], std::ios::binary | std::ios::trunc);
    out.write(seed.data(), static_cast<std::streamsize>(seed.size()));
    return out ? 0 : 1;
  }
  const kspin::fuzz::Target target = argc >= 3 ? kspin::fuzz::find_target(argv[1]) : nullptr;
  if (target == nullptr) {
    std::cerr << "usage: kspin_fuzz_replay TARGET FILE_OR_DIRECTORY...\ntargets:";
    for (const kspin::fuzz::NamedTarget& t : kspin::fuzz::all_targets()) std::cerr << ' ' << t.name;
    std::cerr << '\n';
    return 2;
  }
  std::vector<fs::path> files;
  for (int a = 2; a < argc; ++a) {
    if (fs::is_directory(argv[a])) {
      for (const fs::directory_entry& entry : fs::directory_iterator(argv[a]))
        if (entry.is_regular_file()) files.push_back(entry.path());
    } else {
      files.emplace_back(argv[a]);
    }
  }
  std::sort(files.begin(), files.end());
  int parsed = 0, refused = 0;
  for (const fs::path& file : files) {
    std::ifstream in(file, std::ios::binary);
    if (!in) {
      std::cerr << "kspin_fuzz_replay: cannot read " << file << '\n';
      return 1;
    }
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    try {
      target(bytes);
      ++parsed;
    } catch (const std::invalid_argument&) {
      ++refused;  // bad input, refused by name: the reader doing its job
    } catch (const std::exception& error) {
      std::cerr << "kspin_fuzz_replay: " << file << ": finding: " << error.what() << '\n';
      return 1;
    }
  }
  std::cout << argv[1] << ": " << files.size() << " files, " << parsed << " parsed, " << refused << " refused\n";
  return files.empty() ? 1 : 0;
}
