// `certnav scene check|sample`: validate a scene, or draw random valid starts and goals for it.
#include "commands.hpp"
#include "warnings.hpp"

#include "certnav/lib/atomic_file.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/lib/scene_sampler.hpp"
#include "certnav/lib/world.hpp"

#include <fmt/format.h>

#include <iostream>
#include <memory>

namespace certnav::cli {

Runner add_scene_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("scene", "Check a scene, or sample robots for it");
  cmd->require_subcommand(1);

  struct Options {
    std::string scene;
    std::string out;
    std::size_t robots = 0;
    SampleOptions sample;
  };
  auto opt = std::make_shared<Options>();

  auto* check = cmd->add_subcommand("check", "Parse and validate a scene; write its resolved form");
  check->add_option("SCENE", opt->scene, "Scene .json or a bundled scene's name")->required();
  check->add_option("--robots", opt->robots, "Use only the first N robots");
  check->add_option("--out", opt->out, "Write scene.resolved.json here");

  auto* sample = cmd->add_subcommand("sample", "Append seeded random valid robots (paper §II separations)");
  sample->add_option("SCENE", opt->scene, "Scene .json or a bundled scene's name (its own robots are kept first)")
      ->required();
  sample->add_option("--robots", opt->sample.robots, "Total robot count")->capture_default_str();
  sample->add_option("--seed", opt->sample.seed, "Random seed")->capture_default_str();
  sample->add_option("--radius", opt->sample.radius_m, "Radius of the new robots [m]")
      ->capture_default_str()
      ->check(positive_number());
  sample->add_option("--wall-margin", opt->sample.wall_margin_m, "Extra clearance to walls [m]")
      ->capture_default_str()
      ->check(non_negative_number());
  sample->add_option("--min-travel", opt->sample.min_travel_m, "Least start-goal distance [m]")
      ->capture_default_str()
      ->check(non_negative_number());
  sample->add_option("--out", opt->out, "Write the scene with its robots to this file (default: stdout)");

  return [opt, check, sample]() -> int {
    opt->scene = scene_argument_as_given(opt->scene);  // (a path, else a bundled scene's name)
    if (sample->parsed() && is_map_yaml(opt->scene)) {
      throw InputError(opt->scene, "(file)",
                       "a scene .json: scene sample adds robots to a scene, and a scene names its map under \"map\" "
                       "(docs/run-format.md); a map alone has no workspace or robots to keep");
    }
    Scene scene = load_scene(opt->scene);
    if (check->parsed()) {
      if (opt->robots > 0) keep_first_robots(scene, opt->robots);
      const World world = build_world(scene, {}, print_warning);
      std::cout << fmt::format("{}: valid; {} robots, {} boundary segments, workspace [{}, {}] x [{}, {}]\n",
                               opt->scene, scene.robots.size(), world.geometry.segments().size(),
                               world.workspace.min.x(), world.workspace.max.x(), world.workspace.min.y(),
                               world.workspace.max.y());
      if (!opt->out.empty()) {
        nlohmann::json resolved = scene_to_json(scene);
        resolved["resolved"] = world_to_json(world);
        write_file_atomically(std::filesystem::path(opt->out) / "scene.resolved.json", resolved.dump(2) + "\n");
      }
      return 0;
    }
    const World world = build_world(scene, {}, print_warning);  // the sampled robots are unrotated too
    sample_robots(scene, world, opt->sample);
    check_robots(scene, world);
    // The input document with its robots replaced: everything else stays as the author wrote it.
    nlohmann::json out = parse_json_file(opt->scene);
    out["robots"] = robots_to_json(scene.robots);
    if (opt->out.empty()) {
      std::cout << out.dump(2) << '\n';
    } else {
      write_file_atomically(opt->out, out.dump(2) + "\n");
      progress(fmt::format("wrote {} robots to {}", scene.robots.size(), opt->out));
    }
    return 0;
  };
}

}  // namespace certnav::cli
