#include "cli/cli.hpp"

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <thread>
#include <map>
#include <set>

#include "util/files.hpp"
#include "core/error.hpp"
#include "core/evaluation.hpp"
#include "core/parse.hpp"
#include "core/plugin.hpp"
#include "problems/closed_loop/simd.hpp"

namespace gaintune::cli {
namespace {

/// CLI11's message on one line, cut to a readable length (an argument can be 100 KB).
std::string one_line(std::string msg, std::size_t max = 300) {
  for (auto& ch : msg)
    if (ch == '\n' || ch == '\r') ch = ' ';
  if (msg.size() > max) msg = msg.substr(0, max) + "... (" + std::to_string(msg.size()) + " characters)";
  return msg;
}

/// The first word that is neither an option nor the value of a global option: the command the
/// user meant ("" if there is none).
std::string command_word(const std::vector<std::string>& args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--plugin" || a == "--plugin-dir") {
      ++i;
      continue;
    }
    if (!a.starts_with("-")) return a;
  }
  return "";
}

/// True in an MPI rank other than 0 (mpirun's environment): every rank validates the same
/// input, and rank 0 says what is wrong, so an error is one line, not one per rank.
bool silent_rank() {
  for (const char* var : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"})
    if (const char* v = std::getenv(var); v && *v && std::string(v) != "0") return true;
  return false;
}

/// Prints an input error's line and returns the bad-input status. Rank 0 (or a process outside
/// MPI) prints at once. Another rank prints only if it is still alive 3 s later: when rank 0
/// failed too (the same input), mpirun has ended the job by then, so the user reads one line;
/// when only this rank failed (a file another machine lacks), its line is the only one.
int bad_input(std::ostream& err, const std::string& line) {
  if (silent_rank()) {
    std::this_thread::sleep_for(std::chrono::seconds(3));
    const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
    err << "gaintune: error: rank " << (rank ? rank : "?") << ": " << line.substr(std::string("gaintune: error: ").size());
  } else {
    err << line;
  }
  err.flush();
  return kExitBadInput;
}

std::string& command_line_storage() {
  static std::string s;
  return s;
}

}  // namespace

const std::string& current_command_line() { return command_line_storage(); }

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

nlohmann::json read_json_file(const std::string& path, const std::string& flag, const std::string& where) {
  const std::string text = read_text_file(path, flag);
  // JSON that cannot be represented as we would read it is refused, never reinterpreted: a key
  // given twice in one object (the library would keep the last silently) and numbers outside a
  // double's range (1e400). The parser's callback sees every key in document order.
  std::vector<std::set<std::string>> keys;  // one set per open object
  std::string last_key;
  const auto callback = [&](int, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using E = nlohmann::json::parse_event_t;
    if (event == E::object_start) keys.emplace_back();
    else if (event == E::object_end && !keys.empty()) keys.pop_back();
    else if (event == E::key) {
      last_key = parsed.get<std::string>();
      if (!keys.empty() && !keys.back().insert(last_key).second)
        throw InputError(where + ": key " + quote_text(last_key) + " is given twice in one object (give each key once)");
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text, callback);
  } catch (const nlohmann::json::out_of_range& e) {
    throw InputError(where + (last_key.empty() ? std::string() : ": key " + quote_text(last_key)) +
                     ": a number outside the range of a double (" + std::string(e.what()).substr(0, 120) + ")");
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(where + ": not JSON (" + std::string(e.what()).substr(0, 120) + ")");
  }
}

int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CLI::App app{"gaintune: tune controller gains with metaheuristics (PVTOL HOB-DSMC and baselines)", "gaintune"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Show the help of every command");
  app.set_version_flag("--version", "gaintune 0.1.0");
  std::map<CLI::App*, Action> actions;
  auto add = [&](auto adder) {
    Action action = adder(app);  // the adder creates exactly one subcommand
    actions[app.get_subcommands({}).back()] = std::move(action);
  };
  app.fallthrough();  // global options may follow the command name (set before the commands: they inherit it)
  add(add_simulate);
  add(add_list);
  add(add_tune);
  add(add_optimizers);
  add(add_problems);
  add(add_rerun);
  add(add_run);
  add(add_report);
  add(add_compare);
  add(add_results);
  // Plugins: --plugin FILE, --plugin-dir DIR (both repeatable) and $GAINTUNE_PLUGIN_PATH.
  std::vector<std::string> plugins, plugin_dirs;
  app.add_option("--plugin", plugins, "Load an optimizer plugin (.so) before running the command")->type_name("FILE");
  app.add_option("--plugin-dir", plugin_dirs, "Load every *.so plugin in this directory")->type_name("DIR");
  // Lockstep batches: the instruction set (results are the same bits on every path).
  std::string simd;
  app.add_option("--simd", simd,
                 "SIMD path of closed-loop batches: auto, scalar, sse2, avx2, avx512 (default: $GAINTUNE_SIMD, else auto)")
      ->type_name("PATH");

  // Exact capping of incumbent comparisons (docs/optimizers.md, "Capping"): same results.
  std::string capping;
  app.add_option("--capping", capping,
                 "Exact capping for random search, PSO and DE: on, off (default: $GAINTUNE_CAPPING, else on; results are the same)")
      ->type_name("on|off");

  command_line_storage() = "gaintune";
  for (const auto& a : args) command_line_storage() += " " + a;
  std::vector<std::string> names;
  for (const auto* sub : app.get_subcommands({})) names.push_back(sub->get_name());
  const std::string allowed = " (allowed: " + join(names) + "; see 'gaintune --help')";
  std::ostringstream err_line;  // the one line of an input error (bad_input)
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 parses a reversed vector
  try {
    app.parse(reversed);
  } catch (const InputError& e) {  // from our numeric flags
    err_line << "gaintune: error: " << e.what() << "\n";
    return bad_input(err, err_line.str());
  } catch (const CLI::CallForHelp&) {
    out << app.help();
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    out << app.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::CallForVersion& e) {
    out << e.what() << "\n";
    return 0;
  } catch (const CLI::ParseError& e) {
    // Override CLI11's exit codes and multi-line messages: one line, status 2.
    if (app.get_subcommands().empty()) {
      const std::string word = command_word(args);
      if (word.empty()) err_line << "gaintune: error: a command is required" << allowed << "\n";
      else err_line << "gaintune: error: unknown command " << quote_text(word) << allowed << "\n";
      return bad_input(err, err_line.str());
    }
    err_line << "gaintune: error: " << one_line(e.what()) << " (see 'gaintune " << app.get_subcommands().front()->get_name()
        << " --help')\n";
    return bad_input(err, err_line.str());
  }
  // A flag given an empty value ("--pick ''", "--front ''") is a mistake, never "not given".
  for (const CLI::App* scope : std::vector<const CLI::App*>{&app, app.get_subcommands().empty() ? nullptr : app.get_subcommands().front()})
    if (scope)
      for (const CLI::Option* opt : scope->get_options())
        if (opt->count() > 0 && opt->get_type_size_max() > 0)
          for (const auto& value : opt->results())
            if (value.empty()) {
              const std::string name = opt->get_lnames().empty() ? opt->get_name() : "--" + opt->get_lnames().front();
              err_line << "gaintune: error: " << name << ": an empty value (give a value, or leave the flag out)\n";
              return bad_input(err, err_line.str());
            }
  for (auto* sub : app.get_subcommands()) {
    try {
      if (!simd.empty()) closed_loop::set_simd_path(closed_loop::parse_simd_path(simd, "--simd"));
      if (!capping.empty() && capping != "on" && capping != "off")
        throw InputError("--capping: " + quote_text(capping) + " not allowed (allowed: on, off)");
      if (!capping.empty()) set_default_capping(capping == "on");
      if (const char* env = std::getenv("GAINTUNE_CAPPING"); capping.empty() && env && std::string(env) != "on" &&
                                                             std::string(env) != "off")
        throw InputError("GAINTUNE_CAPPING: " + quote_text(env) + " not allowed (allowed: on, off)");
      closed_loop::simd_path();  // a bad GAINTUNE_SIMD is an input error before anything runs
      for (const auto& dir : plugin_dirs_from_env()) load_plugin_dir(dir);
      for (const auto& dir : plugin_dirs) load_plugin_dir(dir);
      for (const auto& file : plugins) load_plugin(file);
      return actions.at(sub)(out, err);
    } catch (const InputError& e) {  // our own messages: whole (lists of names are not cut)
      err_line << "gaintune: error: " << one_line(e.what(), 4096) << "\n";
      return bad_input(err, err_line.str());
    } catch (const std::bad_alloc&) {
      err << "gaintune: error: out of memory (reduce the dimension, population or budget)\n";
      return 1;
    } catch (const std::exception& e) {
      err << "gaintune: error: " << one_line(e.what()) << "\n";
      return 1;
    }
  }
  return kExitBadInput;
}

int run(int argc, char** argv) {
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) args.emplace_back(argv[i]);
  return run(args, std::cout, std::cerr);
}

}  // namespace gaintune::cli
