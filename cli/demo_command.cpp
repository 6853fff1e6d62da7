// `certnav demo`: the embedded default run on a bundled floor plan. For now (issue 2) a certified disc
// cover of the Willow Garage scan with its picture; later issues add a hybrid run and its report.
#include "approx_command.hpp"
#include "commands.hpp"

#include <filesystem>
#include <iostream>
#include <memory>

namespace certnav::cli {

Runner add_demo_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("demo", "The embedded default: certified disc cover of a bundled floor plan");
  auto out = std::make_shared<std::string>("certnav-demo");
  cmd->add_option("--out", *out, "Output folder")->capture_default_str();
  return [out] {
    ApproxRequest request;
    request.input = (std::filesystem::path(scenes_dir()) / "willow-garage.json").string();
    request.out_dir = *out;
    const int code = run_approx(request);
    std::cout << "demo: open " << (std::filesystem::path(*out) / "approx.svg").string()
              << " to see the map, its exact obstacles and the certified cover\n";
    return code;
  };
}

}  // namespace certnav::cli
