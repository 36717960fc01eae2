#include "suites/inputs.hpp"

#include <filesystem>
#include <map>
#include <mutex>
#include <tuple>

#include "core/error.hpp"
#include "core/parse.hpp"
#include "core/registry.hpp"
#include "util/files.hpp"

namespace gaintune::suites {

namespace {

/// The SHA-256 of a file, cached by (path, size, modification time): a suite's runs share one
/// plant file or FMU, hashed once; a file rewritten in between is hashed again.
std::string input_sha256(const std::string& file, const std::string& where) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) throw InputError(where + ": the input file " + quote_path(file) + " does not exist or is not readable");
  const auto time = std::filesystem::last_write_time(file, ec).time_since_epoch().count();
  static std::mutex m;
  static std::map<std::tuple<std::string, std::uintmax_t, long long>, std::string> cache;
  const auto key = std::make_tuple(file, size, static_cast<long long>(time));
  {
    std::lock_guard<std::mutex> lock(m);
    if (const auto it = cache.find(key); it != cache.end()) return it->second;
  }
  const std::string h = sha256_hex(read_text_file(file, "input file", std::size_t{1} << 31, true));
  std::lock_guard<std::mutex> lock(m);
  return cache[key] = h;
}

}  // namespace

std::vector<results::InputRecord> run_inputs(const std::string& problem_spec) {
  std::vector<results::InputRecord> out;
  for (const auto& f : ProblemRegistry::global().input_files(problem_spec)) out.push_back({f, input_sha256(f, "problem")});
  return out;
}

void ensure_inputs(const std::vector<results::InputRecord>& inputs, const std::string& where) {
  for (const auto& in : inputs) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(in.file, ec))
      throw InputError(where + ": the run read the file " + quote_path(in.file) + " (sha256 " + in.sha256 + "), which does not exist any more");
    if (const std::string now = input_sha256(in.file, where); now != in.sha256)
      throw InputError(where + ": the file " + quote_path(in.file) + " has changed since the run (sha256 " + now + " now, " + in.sha256 +
                       " then): the problem would not be the run's");
  }
}

}  // namespace gaintune::suites
