// The CLI's own numeric flags and JSON files (cli/cli.hpp): one message style for every bad value.
#include <string>
#include <vector>

#include "cli/cli.hpp"
#include "core/error.hpp"
#include "core/parse.hpp"

namespace gaintune::cli {

CLI::Option* add_uint_flag(CLI::App* cmd, const std::string& flag, std::uint64_t& target, std::uint64_t lo,
                           std::uint64_t hi, const std::string& help) {
  return cmd
      ->add_option_function<std::string>(
          flag, [&target, flag, lo, hi](const std::string& v) { target = parse_uint_in(v, flag, lo, hi); }, help)
      ->default_str(std::to_string(target))
      ->type_name("INT");
}

CLI::Option* add_real_flag(CLI::App* cmd, const std::string& flag, double& target, double lo, double hi,
                           const std::string& help) {
  return cmd
      ->add_option_function<std::string>(
          flag, [&target, flag, lo, hi](const std::string& v) { target = parse_double_in(v, flag, lo, hi); }, help)
      ->default_str(format_exact(target))
      ->type_name("REAL");
}

CLI::Option* add_real_flag(CLI::App* cmd, const std::string& flag, std::optional<double>& target, double lo, double hi,
                           const std::string& help) {
  return cmd
      ->add_option_function<std::string>(
          flag, [&target, flag, lo, hi](const std::string& v) { target = parse_double_in(v, flag, lo, hi); }, help)
      ->type_name("REAL");
}

}  // namespace gaintune::cli
