#pragma once
// Helpers of the in-process CLI tests: run `gaintune ARGS` and capture its streams, temporary
// directories, whole-file reads.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli.hpp"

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

/// `gaintune ARGS` refused as bad input: exit 2, one line "gaintune: error: ...", holding `message`.
inline void expect_refused(const std::vector<std::string>& args, const std::string& message) {
  std::string joined;
  for (const auto& a : args) joined += a + " ";
  INFO(joined);
  const auto r = cli(args);
  INFO(r.err);
  CHECK(r.status == 2);
  CHECK(one_line(r.err));
  CHECK(r.err.rfind("gaintune: error: ", 0) == 0);
  CHECK(r.err.find(message) != std::string::npos);
}

}  // namespace cli_test
