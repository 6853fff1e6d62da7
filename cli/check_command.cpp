// `certnav check DIR [--rerun]`: re-checks a run directory offline (analysis/run_check.hpp) and prints a
// verdict per claim; with --rerun it also runs the manifest's invocation again and compares every byte.
#include "commands.hpp"
#include "simulate_command.hpp"

#include "certnav/analysis/run_check.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <random>

namespace certnav::cli {
namespace {

namespace fs = std::filesystem;

std::string bytes_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Runs the manifest's invocation into a fresh directory and compares it with `dir`, file by file.
ClaimVerdict rerun(const fs::path& dir) {
  const RunManifest m = manifest_from_json(parse_json_file((dir / run_files::kManifest).string()), (dir / run_files::kManifest).string());
  SimulateRequest request;
  for (const RunManifest::Input& in : m.inputs) {
    if (in.role == "scene") request.scene = in.path;
  }
  request.method = std::string(to_string(m.method));
  request.law = m.law;
  request.planner = m.planner.empty() ? "est" : m.planner;
  request.seed = m.seed;
  request.robots = m.robots;
  request.timeout_s = m.timeout_s;
  request.planning_budget_s = m.planning_budget_s;
  request.plain_trace = std::any_of(m.outputs.begin(), m.outputs.end(), [](const auto& o) { return o.first == run_files::kPlainTrace; });
  const fs::path again = fs::temp_directory_path() / fmt::format("certnav-rerun-{}", std::random_device{}());
  request.out = again.string();
  progress("re-running " + request.scene + " (" + request.method + ", seed " + std::to_string(m.seed) + ") into " + request.out);
  (void)run_simulate(request);
  std::string differs;
  for (const auto& [name, digest] : m.outputs) {
    const bool same = name == run_files::kSummary
                          ? summary_without_wall_clocks(parse_json_file((dir / name).string())) ==
                                summary_without_wall_clocks(parse_json_file((again / name).string()))
                      : name == run_files::kManifest ? true
                                                     : bytes_of(dir / name) == bytes_of(again / name);
    if (!same) differs += (differs.empty() ? "" : ", ") + name;
  }
  std::error_code ec;
  fs::remove_all(again, ec);
  return {"rerun", differs.empty(),
          differs.empty() ? fmt::format("re-run: every one of {} files the same, wall clocks aside", m.outputs.size()) : "re-run differs: " + differs};
}

}  // namespace

Runner add_check_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("check",
                                 "Re-check a run directory offline: every claim recomputed from the scene, the seed and the trace; "
                                 "exit 0 only when every claim holds and the run succeeded");
  auto dir = std::make_shared<std::string>();
  auto again = std::make_shared<bool>(false);
  cmd->add_option("DIR", *dir, "A run directory written by certnav simulate")->required();
  cmd->add_flag("--rerun", *again, "Also run the manifest's invocation again and compare every output byte (runs are deterministic)");
  return [dir, again]() -> int {
    RunCheckReport report = check_run(*dir);
    if (*again) report.verdicts.push_back(rerun(*dir));
    std::size_t failing = 0, unchecked = 0;
    for (const ClaimVerdict& v : report.verdicts) {
      std::cout << fmt::format("{:<40} {}  {}\n", v.claim, !v.checked ? "NOT CHECKED" : (v.holds ? "holds" : "FAILS"), v.detail);
      failing += v.checked && !v.holds ? 1 : 0;
      unchecked += v.checked ? 0 : 1;
    }
    const std::string status = report.status ? std::string(to_string(*report.status)) : "unknown";
    if (report.passed()) {
      std::cout << fmt::format("check: every claim holds, all {} recomputed; status success\n", report.verdicts.size());
    } else {
      std::cout << fmt::format("check: FAILED: {} claims fail, {} not checked; status {}\n", failing, unchecked, status);
    }
    return report.passed() ? 0 : 1;
  };
}

}  // namespace certnav::cli
