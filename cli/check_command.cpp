// `certnav check DIR [--rerun]`: re-checks a run directory offline (analysis/run_check.hpp) and prints a
// verdict per claim; with --rerun it also runs the manifest's invocation again and compares every byte.
#include "commands.hpp"
#include "simulate_command.hpp"

#include "certnav/analysis/run_check.hpp"
#include "certnav/analysis/run_summary.hpp"
#include "certnav/lib/cores.hpp"
#include "certnav/lib/file_digest.hpp"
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

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = 0; (at = text.find(from, at)) != std::string::npos; at += to.size())
    text.replace(at, from.size(), to);
  return text;
}

RunManifest read_manifest(const fs::path& dir) {
  const std::string file = (dir / run_files::kManifest).string();
  return manifest_from_json(parse_json_file(file), file);
}

// The outputs the manifest lists that `dir` lacks (a trace left out to keep a published sample small).
std::vector<std::string> absent_outputs(const RunManifest& m, const fs::path& dir) {
  std::vector<std::string> absent;
  for (const auto& output : m.outputs) {
    if (!fs::exists(dir / output.first)) absent.push_back(output.first);
  }
  return absent;
}

// Runs the manifest's invocation into `again` and compares it with `dir`, file by file: a file the
// directory holds byte for byte, one it lacks against the manifest's SHA-256 of it.
ClaimVerdict rerun(const fs::path& dir, const RunManifest& m, const fs::path& again, const CheckOptions& options) {
  SimulateRequest request;
  std::vector<std::pair<std::string, std::string>> moved;  // recorded path, where it is now
  for (const RunManifest::Input& in : m.inputs) {
    const auto now = locate_input(in, options);
    if (!now)
      return {"rerun", false, in.path + ": not available with the bytes the run read (check --scenes DIR)", false};
    if (now->string() != in.path) moved.emplace_back(in.path, now->string());
    if (in.role == "scene") request.scene = now->string();
  }
  if (request.scene.empty()) return {"rerun", false, "the manifest names no scene file", false};
  const Invocation& call = m.invocation;
  request.method = call.method;
  request.law = call.law;
  request.planner = call.planner_that_ran();
  request.seed = call.seed;
  request.robots = call.robots;
  request.timeout_s = call.timeout_s;
  request.planning_budget_s = call.planning_budget_s;
  request.parameter_defaults = call.parameter_defaults;
  request.plain_trace =
      std::any_of(m.outputs.begin(), m.outputs.end(), [](const auto& o) { return o.first == run_files::kPlainTrace; });
  request.out = again.string();
  progress(fmt::format("re-running {} ({}, seed {}) into {}", request.scene, to_string(request.method), call.seed,
                       request.out));
  (void)run_simulate(request);
  std::string differs;
  std::string versions;
  std::size_t regenerated = 0;
  for (const auto& [name, digest] : m.outputs) {
    bool same = false;
    if (name == run_files::kManifest) {
      same = true;
    } else if (name == run_files::kSummary) {
      // (costs aside, and the library versions: a measurement of the program that ran, which the command
      // line reports with one more entry, versions.tbb, than a run from Python; said apart below)
      nlohmann::json before = summary_without_costs(parse_json_file((dir / name).string()));
      nlohmann::json now = summary_without_costs(parse_json_file((again / name).string()));
      if (before.value("versions", nlohmann::json()) != now.value("versions", nlohmann::json())) {
        versions = fmt::format("; library versions differ (recorded {}, now {})",
                               before.value("versions", nlohmann::json()).dump(),
                               now.value("versions", nlohmann::json()).dump());
      }
      before.erase("versions");
      now.erase("versions");
      same = before == now;
    } else if (!fs::exists(dir / name)) {
      same = file_sha256(again / name) == digest;
      regenerated += same ? 1 : 0;
    } else {
      // (scene.resolved.json names the map by its absolute path: where the inputs are now)
      std::string original = bytes_of(dir / name);
      for (const auto& [from, to] : moved)
        original = replace_all(std::move(original), nlohmann::json(from).dump(), nlohmann::json(to).dump());
      same = original == bytes_of(again / name);
    }
    if (!same) differs += (differs.empty() ? "" : ", ") + name;
  }
  return {
      "rerun", differs.empty(),
      differs.empty()
          ? fmt::format("re-run: every one of {} files the same, wall clocks aside{}", m.outputs.size(),
                        regenerated > 0
                            ? fmt::format(" ({} absent from the directory, regenerated with the manifest's SHA-256)",
                                          regenerated)
                            : "") +
                versions
          : "re-run differs: " + differs + versions};
}

// `dir` with the files it lacks taken from the re-run `again`, whose digests rerun() found to be the
// manifest's: the directory the run wrote, to check whole.
fs::path completed_copy(const fs::path& dir, const std::vector<std::string>& absent, const fs::path& again,
                        const fs::path& into) {
  fs::copy(dir, into, fs::copy_options::recursive);
  for (const std::string& name : absent) {
    fs::create_directories((into / name).parent_path());
    fs::copy_file(again / name, into / name);
  }
  return into;
}

// Temporary directories removed however check ends.
struct Scratch {
  fs::path root = fs::temp_directory_path() / fmt::format("certnav-check-{}", std::random_device{}());
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(root, ec);
  }
};

// A folder another command wrote, named for what it is and where its runs are (`check` reads one run).
void refuse_other_outputs(const std::string& dir) {
  const std::filesystem::path d(dir);
  if (std::filesystem::exists(d / run_files::kSummary)) return;
  if (std::filesystem::exists(d / "falsify.json")) {
    throw InputError(
        dir, "(directory)",
        "a run directory (this is certnav falsify's output: check its worst case, " + (d / "worst").string() + ")");
  }
  if (std::filesystem::exists(d / "sweep.json")) {
    throw InputError(dir, "(directory)",
                     "a run directory (this is certnav bench's output: its runs are the directories under " +
                         (d / "runs").string() + ", each checked by the sweep; their traces stay with --keep-traces)");
  }
}

}  // namespace

Runner add_check_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "check",
      "Re-check a run directory offline: every claim recomputed from the scene, the seed and the trace; "
      "exit 0 only when every claim holds and the run succeeded");
  auto dir = std::make_shared<std::string>();
  auto again = std::make_shared<bool>(false);
  auto scenes = std::make_shared<std::string>();
  auto pinned = std::make_shared<std::string>();
  cmd->add_option("DIR", *dir, "A run directory written by certnav simulate")->required();
  cmd->add_option("--scene", *pinned,
                  "The scene file you trust: the check fails (claim inputs.pinned_scene) unless the run read exactly "
                  "its bytes as its scene")
      ->check(CLI::ExistingFile);
  cmd->add_flag(
      "--rerun", *again,
      "Also run the manifest's invocation again and compare every output byte (runs are deterministic); files the "
      "directory lacks (a published sample without its traces) are regenerated, compared with the manifest's SHA-256 "
      "and checked");
  cmd->add_option(
         "--scenes", *scenes,
         "Where the run's inputs are now, when not at the paths its manifest records (a moved or published run): "
         "the recorded path's trailing parts under DIR, accepted only with the recorded SHA-256 and only for an "
         "input whose recorded path no longer exists")
      ->check(CLI::ExistingDirectory);
  auto skip_proof = std::make_shared<bool>(false);
  cmd->add_flag(
      "--skip-proof", *skip_proof,
      "Leave out the interval-arithmetic proof that the trajectory solves the recorded closed loop (DESIGN "
      "4, claim closed_loop.solution; it takes 1-3x the run's wall time on two cores): every other claim is checked, "
      "and the check cannot pass");
  auto proof_from = std::make_shared<double>(-1.0);
  cmd->add_option("--proof-from", *proof_from,
                  "A diagnostic: start the closed-loop proof at the first knot at or after T seconds, from the row "
                  "there, so that a refusal late in a long run is reached quickly; the claim is then NOT CHECKED "
                  "and the check cannot pass")
      ->check(CLI::NonNegativeNumber)
      ->excludes("--skip-proof");
  auto jobs = std::make_shared<unsigned>(available_cores());
  cmd->add_option("--jobs", *jobs,
                  "Threads the closed-loop proof runs on (default: the machine's cores; the verdict is the same for "
                  "any number)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  return [dir, again, scenes, pinned, skip_proof, proof_from, jobs]() -> int {
    refuse_other_outputs(*dir);
    CheckOptions options;
    options.prove_closed_loop = !*skip_proof;
    options.proof_threads = *jobs;
    if (*proof_from >= 0.0) options.proof_from_s = *proof_from;
    if (!scenes->empty()) options.inputs_root = fs::path(*scenes);
    if (!pinned->empty()) options.pinned_scene = fs::path(*pinned);
    Scratch scratch;
    fs::path checked = *dir;
    std::optional<ClaimVerdict> reran;
    if (*again) {
      const RunManifest manifest = read_manifest(*dir);
      reran = rerun(*dir, manifest, scratch.root / "rerun", options);
      const std::vector<std::string> absent = absent_outputs(manifest, *dir);
      if (reran->holds && !absent.empty())
        checked = completed_copy(*dir, absent, scratch.root / "rerun", scratch.root / "completed");
    }
    options.bundled_scenes = fs::path(scenes_dir());
    RunCheckReport report = check_run(checked, options);
    if (reran) report.verdicts.push_back(*reran);
    if (!report.scene.empty()) std::cout << report.scene << "\n";
    std::size_t failing = 0, unchecked = 0;
    for (const ClaimVerdict& v : report.verdicts) {
      std::cout << fmt::format("{:<40} {}  {}\n", v.claim, !v.checked ? "NOT CHECKED" : (v.holds ? "holds" : "FAILS"),
                               v.detail);
      failing += v.checked && !v.holds ? 1 : 0;
      unchecked += v.checked ? 0 : 1;
    }
    for (const std::string& line : report.measurements) std::cout << "measured (not a claim): " << line << "\n";
    const std::string status = report.status ? std::string(to_string(*report.status)) : "unknown";
    if (report.passed()) {
      std::cout << fmt::format("check: every claim holds, all {} recomputed; status success\n", report.verdicts.size());
    } else if (failing == 0 && unchecked == 0) {  // (a safe deadlock or timeout: true claims, no success)
      std::cout << fmt::format(
          "check: every claim holds, all {} recomputed; the run did not reach its goals (status {})\n",
          report.verdicts.size(), status);
    } else {
      std::cout << fmt::format("check: FAILED: {} claims fail, {} not checked; status {}\n", failing, unchecked,
                               status);
    }
    return report.passed() ? 0 : 1;
  };
}

}  // namespace certnav::cli
