// certnav: safe multi-robot navigation with evidence. The command-line contract is DESIGN.md §5.
#include "commands.hpp"

#include "certnav/lib/input_error.hpp"
#include "certnav/version.hpp"

#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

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
  if (!args.empty() && args[0] == "help") {
    args.erase(args.begin());
    args.emplace_back("--help");
  }
  std::reverse(args.begin(), args.end());  // (CLI11 takes them last first)
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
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
