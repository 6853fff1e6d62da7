// certnav: safe multi-robot navigation with evidence. The command-line contract is DESIGN.md §5.
#include "commands.hpp"

#include "certnav/lib/input_error.hpp"
#include "certnav/lib/nearest_name.hpp"
#include "certnav/version.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

namespace {

// A command name that is none of certnav's: "unknown command 'X'; did you mean 'Y'?" (exit 2), before
// CLI11, which would say only that a subcommand is required (or print the top help for `help X`).
std::optional<std::string> unknown_command(const CLI::App& app, const std::vector<std::string>& args) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    if (a.empty() || a[0] == '-') continue;  // (-q, --quiet, --version, --help)
    if (a == "help" && k == 0) continue;
    if (std::find(names.begin(), names.end(), a) != names.end()) return std::nullopt;
    const auto near = certnav::nearest_name(a, names);
    return fmt::format("unknown command '{}'{} (the commands: {}; certnav --help)", a,
                       near ? fmt::format("; did you mean '{}'?", *near) : std::string(), fmt::join(names, ", "));
  }
  return std::nullopt;
}

// Each option of the command line that `command` does not have, with the nearest one it has.
std::string option_suggestions(const CLI::App& command, const std::vector<std::string>& args) {
  std::vector<std::string> names;
  for (const CLI::Option* option : command.get_options()) {
    for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
  }
  std::string out;
  for (const std::string& a : args) {
    if (a.rfind("--", 0) != 0) continue;
    const std::string typed = a.substr(0, a.find('='));
    if (std::find(names.begin(), names.end(), typed) != names.end()) continue;
    if (const auto near = certnav::nearest_name(typed, names)) {
      out += fmt::format("\ncertnav: {} is not an option of {}; did you mean {}?", typed, command.get_name(), *near);
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  certnav::cli::die_with_parent_if_asked();
  CLI::App app{
      "certnav " + std::string(certnav::kVersion) +
      ": certified multi-robot navigation - disc covers of real floor plans, closed-loop runs "
      "with monitors, certified escapes, reports.\nExit codes (DESIGN.md 5): 0 everything asked for achieved and "
      "holding; "
      "1 ran but not achieved (a run that did not succeed - a safe deadlock too, see summary.json's status -, a "
      "violation, a claim failing or not checked, an uncertified cover); 2 bad input or usage; 3 internal or "
      "integrator failure."};
  app.name("certnav");  // (parse() of an argument list does not take it from argv[0])
  app.set_version_flag("--version", std::string(certnav::kVersion));
  bool quiet = false;
  app.add_flag("-q,--quiet", quiet, "No progress lines on stderr");
  app.require_subcommand(1);
  app.fallthrough();  // global flags such as --quiet may follow the subcommand
  std::vector<std::pair<CLI::App*, certnav::cli::Runner>> commands;
  const auto add = [&](certnav::cli::Runner (*adder)(CLI::App&)) {
    const std::size_t before = app.get_subcommands({}).size();
    certnav::cli::Runner runner = adder(app);
    commands.emplace_back(app.get_subcommands({})[before], std::move(runner));
  };
  add(certnav::cli::add_approx_command);
  add(certnav::cli::add_scene_command);
  add(certnav::cli::add_simulate_command);
  add(certnav::cli::add_check_command);
  add(certnav::cli::add_demo_command);
  add(certnav::cli::add_bench_command);
  add(certnav::cli::add_report_command);
  add(certnav::cli::add_falsify_command);
  add(certnav::cli::add_export_command);
  // `certnav help [CMD]` is `certnav [CMD] --help`.
  std::vector<std::string> args(argv + 1, argv + argc);
  if (const auto unknown = unknown_command(app, args)) {
    std::cerr << "certnav: error: " << *unknown << '\n';
    return 2;
  }
  const std::vector<std::string> typed = args;
  if (!args.empty() && args[0] == "help") {
    args.erase(args.begin());
    args.emplace_back("--help");
  }
  std::reverse(args.begin(), args.end());  // (CLI11 takes them last first)
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    const CLI::App* command = &app;
    for (const CLI::App* sub : app.get_subcommands({})) {
      if (sub->parsed()) command = sub;
    }
    std::cerr << "certnav: error: " << e.what() << option_suggestions(*command, typed) << "\ncertnav: see certnav "
              << (command == &app ? std::string() : command->get_name() + " ") << "--help\n";
    return 2;
  }
  certnav::cli::set_quiet(quiet);
  try {
    for (auto& [command, run] : commands) {
      if (command->parsed()) return run();
    }
  } catch (const certnav::InputError& e) {
    std::cerr << "certnav: error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "certnav: internal error: " << e.what() << '\n';
    return 3;
  }
  return 2;
}
