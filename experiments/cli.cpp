#include "experiments/cli.hpp"

#include <iostream>
#include <map>

#include "core/error.hpp"
#include "core/plugin.hpp"

namespace gaintune::cli {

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
  add(add_simulate);
  add(add_list);
  add(add_tune);
  add(add_optimizers);
  add(add_problems);
  // Plugins: --plugin FILE, --plugin-dir DIR (both repeatable) and $GAINTUNE_PLUGIN_PATH.
  std::vector<std::string> plugins, plugin_dirs;
  app.add_option("--plugin", plugins, "Load an optimizer plugin (.so) before running the command")->type_name("FILE");
  app.add_option("--plugin-dir", plugin_dirs, "Load every *.so plugin in this directory")->type_name("DIR");
  app.fallthrough();  // global options may follow the command name

  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 parses a reversed vector
  try {
    app.parse(reversed);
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
    std::string msg = e.what();
    for (auto& ch : msg)
      if (ch == '\n') ch = ' ';
    err << "gaintune: error: " << msg << " (see 'gaintune --help')\n";
    return kExitBadInput;
  }
  for (auto* sub : app.get_subcommands()) {
    try {
      for (const auto& dir : plugin_dirs_from_env()) load_plugin_dir(dir);
      for (const auto& dir : plugin_dirs) load_plugin_dir(dir);
      for (const auto& file : plugins) load_plugin(file);
      return actions.at(sub)(out, err);
    } catch (const InputError& e) {
      err << "gaintune: error: " << e.what() << "\n";
      return kExitBadInput;
    } catch (const std::exception& e) {
      err << "gaintune: error: " << e.what() << "\n";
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
