#pragma once
// The certnav subcommands. Each registers its options on the CLI11 app and returns the exit code of
// DESIGN §5: 0 achieved and holding, 1 ran but not achieved, 2 bad input (thrown as InputError), 3 internal.

#include "certnav/lib/name_table.hpp"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace certnav::cli {

/// \brief A registered subcommand: run() is called when it was selected on the command line.
using Runner = std::function<int()>;

Runner add_approx_command(CLI::App& app);
Runner add_scene_command(CLI::App& app);
Runner add_demo_command(CLI::App& app);
Runner add_simulate_command(CLI::App& app);
Runner add_check_command(CLI::App& app);
Runner add_bench_command(CLI::App& app);
Runner add_report_command(CLI::App& app);
Runner add_falsify_command(CLI::App& app);
Runner add_export_command(CLI::App& app);

/// \brief A whole text file (an InputError naming it when it cannot be read).
std::string read_text_file(const std::string& path);

/// \brief The folder of the bundled scenes: $CERTNAV_SCENES, else an installed binary's PREFIX/share/certnav/scenes,
/// else the source tree's scenes/.
std::string scenes_dir();

/// \brief The scene file a command-line argument names, absolute and normalised — one rule for every command
/// that reads a scene: an existing file first; else the bundled scene of that name (scenes_dir()/NAME.json,
/// NAME the argument's file name without `.json`, so `scene1`, `scene1.json` and `scenes/scene1.json` outside
/// the checkout all name it; a path that is not there says so on stderr); else an InputError naming the
/// argument and the bundled names.
std::filesystem::path scene_argument(const std::string& argument);
/// \brief The same rule, for a command that records the argument as typed: an existing file is returned as
/// given (relative stays relative), anything else as scene_argument resolves it.
std::string scene_argument_as_given(const std::string& argument);
/// \brief Whether a path names a ROS map_server YAML (by its extension: .yaml or .yml).
bool is_map_yaml(const std::string& path);
/// \brief The bundled scenes' names, sorted.
std::vector<std::string> bundled_scene_names();

/// \brief Set by `certnav bench` for its child runs: the parent's pid. A child with it asks the kernel
/// to kill it when that parent dies (PR_SET_PDEATHSIG), so a killed sweep leaves no run behind.
inline constexpr const char* kParentVariable = "CERTNAV_PARENT_PID";
void die_with_parent_if_asked();

/// \brief Option checks whose messages read for people ("expected a number > 0, got 0"), unlike
/// CLI::PositiveNumber's range of doubles.
CLI::Validator positive_number();      ///< a finite number > 0
CLI::Validator non_negative_number();  ///< a finite number >= 0
CLI::Validator at_least_one();         ///< a whole number >= 1

/// \brief An option whose value is one of an enumeration's names (its name table, lib/name_table.hpp): the
/// table's names are the only ones admitted, and `target` (the enumeration or an optional of it) gets the value.
template <typename Enum, typename Target>
CLI::Option* add_named_option(CLI::App* cmd, const std::string& flag, Target& target,
                              std::span<const Named<Enum>> table, const std::string& help) {
  std::vector<std::string> names;
  for (const Named<Enum>& n : table) names.emplace_back(n.name);
  return cmd
      ->add_option_function<std::string>(
          flag, [&target, table](const std::string& text) { target = *value_in(table, text); }, help)
      ->check(CLI::IsMember(names));
}

/// \brief Progress lines on stderr (silenced by --quiet).
void progress(const std::string& line);
void set_quiet(bool quiet);

}  // namespace certnav::cli
