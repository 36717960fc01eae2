#include "cli/cli.hpp"

#include <iostream>
#include <map>
#include <sstream>

#include <signal.h>
#include <unistd.h>

#include "core/build_info.hpp"
#include "core/error.hpp"
#include "core/interrupt.hpp"
#include "gaintune_version.hpp"
#include "core/parse.hpp"

namespace gaintune::cli {

// The command line's own library in run manifests (core/build_info.hpp).
const ComponentRegistrar cli11_component{"cli11", CLI11_VERSION};


int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CLI::App app{"gaintune: tune controller gains with metaheuristics (PVTOL HOB-DSMC and baselines)", "gaintune"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Show the help of every command");
  app.set_version_flag("--version", std::string("gaintune ") + GAINTUNE_VERSION);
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
  GlobalOptions globals;
  globals.add(app);

  set_current_command_line(args);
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
  if (const std::string flag = empty_value_flag(app); !flag.empty()) {
    err_line << "gaintune: error: " << flag << ": an empty value (give a value, or leave the flag out)\n";
    return bad_input(err, err_line.str());
  }
  for (auto* sub : app.get_subcommands()) {
    try {
      globals.apply();
      return actions.at(sub)(out, err);
    } catch (const InputError& e) {  // our own messages: whole (lists of names are not cut)
      err_line << "gaintune: error: " << one_line(e.what(), 4096) << "\n";
      return bad_input(err, err_line.str());
    } catch (const Interrupted&) {  // Ctrl-C or SIGTERM (install_interrupt_handlers)
      err << "gaintune: interrupted: the unfinished runs kept nothing (a suite continues with run --resume)\n";
      return 130;
    } catch (const std::bad_alloc&) {
      err << "gaintune: error: out of memory (reduce the dimension, population or budget)\n";
      return 1;
    } catch (const std::exception& e) {
      err << "gaintune: error: " << one_line(e.what()) << "\n";
      return 1;
    } catch (...) {  // never an abort: whatever reached here came from code outside gaintune
      err << "gaintune: error: an exception that is not a std::exception (from a plugin or FMU?)\n";
      return 1;
    }
  }
  return kExitBadInput;
}

namespace {

/// The first SIGINT or SIGTERM asks every run to stop at its next batch (core/interrupt.hpp), so
/// run folders, their .lock and unpacked FMUs are removed as for any failed run; a second one
/// ends the process at once.
void on_interrupt(int) {
  if (interrupt_requested()) ::_exit(130);
  request_interrupt(true);
}

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace

int run(int argc, char** argv) {
  install_interrupt_handlers();
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) args.emplace_back(argv[i]);
  return run(args, std::cout, std::cerr);
}

}  // namespace gaintune::cli
