#pragma once
// Helpers of the in-process CLI tests: run `gaintune ARGS` and capture its streams, temporary
// directories, whole-file reads.
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "experiments/cli.hpp"

namespace cli_test {

struct Result {
  int status;
  std::string out, err;
};

inline Result cli(std::vector<std::string> args) {
  std::ostringstream out, err;
  const int status = gaintune::cli::run(args, out, err);
  return {status, out.str(), err.str()};
}

inline bool one_line(const std::string& s) { return !s.empty() && s.find('\n') == s.size() - 1; }

inline std::filesystem::path temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace cli_test
