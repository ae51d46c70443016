/// File helpers shared by the tests: a file's whole text, and the file sets that sweep tests
/// compare.
#pragma once

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace viomc::testing {

/// The whole content of the file at `path`, byte for byte; "" when it cannot be read.
inline std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The files of a sweep folder that must be byte-identical between equivalent sweeps (any
/// thread count, shards merged, resumed): manifest.json, trials.csv, summary.csv and stats/*,
/// by path relative to `dir`.
inline std::map<std::string, std::string> DeterministicSweepFiles(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const char* name : {"manifest.json", "trials.csv", "summary.csv"}) {
    files[name] = ReadText(std::filesystem::path(dir) / name);
  }
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(dir) / "stats")) {
    files["stats/" + e.path().filename().string()] = ReadText(e.path());
  }
  return files;
}

/// Every regular file under `dir` with its content, by full path (for "nothing was touched").
inline std::map<std::string, std::string> AllFiles(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) files[e.path().string()] = ReadText(e.path());
  }
  return files;
}

}  // namespace viomc::testing
