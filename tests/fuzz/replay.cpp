// Replays files through a fuzz target (targets.hpp), as ctest does for every corpus file:
//     kspin_fuzz_replay [--expect MANIFEST | --print] TARGET FILE_OR_DIRECTORY...
//     kspin_fuzz_replay --write-seed TARGET FILE     (a target's own seed input, where it has one)
// Exit 0 when every file was read, parsed or refused with std::invalid_argument, and every check
// held; 1 with the file's name on the first finding; 2 for a bad command line. With --expect,
// each file must also have the outcome MANIFEST gives it (lines `TARGET/FILE parsed` or
// `TARGET/FILE refused FRAGMENT`, the fragment a part of the message; # comments): a reader that
// starts accepting a bad file, or refusing a good one, fails, as does a file without a line.
// --print writes each file's line in that form (to review and add to the manifest).
#include "targets.hpp"

#include <algorithm>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace {
// MANIFEST's lines: "TARGET/FILE" -> ("parsed" or "refused", the message fragment).
std::map<std::string, std::pair<std::string, std::string>> read_manifest(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read the manifest " + path);
  std::map<std::string, std::pair<std::string, std::string>> expected;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string key, outcome, fragment;
    fields >> key >> outcome;
    std::getline(fields >> std::ws, fragment);
    if ((outcome != "parsed" && outcome != "refused") || (outcome == "refused" && fragment.empty()) ||
        !expected.emplace(key, std::make_pair(outcome, fragment)).second)
      throw std::runtime_error(path + ":" + std::to_string(number) +
                               ": expected `TARGET/FILE parsed` or `TARGET/FILE refused FRAGMENT`, once per file");
  }
  return expected;
}
}  // namespace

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
  int first = 1;
  std::string manifest;
  bool print = false;
  if (argc >= 2 && std::string(argv[1]) == "--print") {
    print = true;
    first = 2;
  } else if (argc >= 3 && std::string(argv[1]) == "--expect") {
    manifest = argv[2];
    first = 3;
  }
  const kspin::fuzz::Target target = argc >= first + 2 ? kspin::fuzz::find_target(argv[first]) : nullptr;
  if (target == nullptr) {
    std::cerr << "usage: kspin_fuzz_replay [--expect MANIFEST | --print] TARGET FILE_OR_DIRECTORY...\ntargets:";
    for (const kspin::fuzz::NamedTarget& t : kspin::fuzz::all_targets()) std::cerr << ' ' << t.name;
    std::cerr << '\n';
    return 2;
  }
  const std::string target_name = argv[first];
  std::map<std::string, std::pair<std::string, std::string>> expected;
  try {
    if (!manifest.empty()) expected = read_manifest(manifest);
  } catch (const std::exception& error) {
    std::cerr << "kspin_fuzz_replay: " << error.what() << '\n';
    return 2;
  }
  std::vector<fs::path> files;
  for (int a = first + 1; a < argc; ++a) {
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
    std::string outcome = "parsed", message;
    try {
      target(bytes);
      ++parsed;
    } catch (const std::invalid_argument& error) {
      ++refused;  // bad input, refused by name: the reader doing its job
      outcome = "refused";
      message = error.what();
    } catch (const std::exception& error) {
      std::cerr << "kspin_fuzz_replay: " << file << ": finding: " << error.what() << '\n';
      return 1;
    }
    const std::string key = target_name + "/" + file.filename().string();
    if (print) std::cout << key << ' ' << outcome << (message.empty() ? "" : " ") << message << '\n';
    if (manifest.empty()) continue;
    const auto it = expected.find(key);
    if (it == expected.end()) {
      std::cerr << "kspin_fuzz_replay: " << manifest << " has no line for " << key << " (it was " << outcome
                << (message.empty() ? "" : ": ") << message << ")\n";
      return 1;
    }
    if (it->second.first != outcome || message.find(it->second.second) == std::string::npos) {
      std::cerr << "kspin_fuzz_replay: " << file.string() << ": " << outcome << (message.empty() ? "" : " (") << message
                << (message.empty() ? "" : ")") << ", but " << manifest << " expects " << it->second.first
                << (it->second.second.empty() ? "" : " with '" + it->second.second + "'") << '\n';
      return 1;
    }
  }
  std::cout << target_name << ": " << files.size() << " files, " << parsed << " parsed, " << refused << " refused"
            << (manifest.empty() ? "" : ", each as expected") << '\n';
  return files.empty() ? 1 : 0;
}
