#include "check_inputs.hpp"

#include "certnav/lib/file_digest.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"

#include <fmt/format.h>

#include <set>

namespace certnav {
namespace {

// The scene file re-read and resolved as the run resolved it: its first N robots, the command line's limits.
std::optional<std::string> reresolve_mismatch(const RunManifest& m, const std::string& scene_file, const Scene& resolved) {
  Scene scene = load_scene(scene_file);
  if (m.robots > 0) keep_first_robots(scene, m.robots);
  if (m.timeout_s) scene.parameters.executive.timeout_s = *m.timeout_s;
  if (m.planning_budget_s) scene.parameters.executive.planning_budget_s = *m.planning_budget_s;
  const nlohmann::json a = resolved_scene_json(scene), b = resolved_scene_json(resolved);
  if (a == b) return std::nullopt;
  for (const auto& [key, value] : a.items()) {
    if (!b.contains(key) || b[key] != value) return fmt::format("'{}' differs from scene.resolved.json", key);
  }
  return std::string("scene.resolved.json has fields the scene does not");
}

}  // namespace

InputClaims check_inputs(const std::filesystem::path& dir, const Scene& resolved) {
  InputClaims out;
  const auto add = [&](std::string claim, bool holds, std::string detail, bool checked = true) {
    out.verdicts.push_back({std::move(claim), holds, std::move(detail), checked});
  };
  const std::filesystem::path file = dir / run_files::kManifest;
  if (!std::filesystem::exists(file)) {
    add("manifest", false, "no manifest.json: the outputs' bytes and the scene's inputs are not checked", false);
    return out;
  }
  out.manifest = manifest_from_json(parse_json_file(file.string()), file.string());
  const RunManifest& m = *out.manifest;
  // Every output file: the bytes the run wrote, and nothing else in the directory.
  std::set<std::string> listed;
  std::string damaged;
  for (const auto& [name, digest] : m.outputs) {
    listed.insert(name);
    const auto actual = file_sha256(dir / name);
    if (!actual || *actual != digest) damaged += (damaged.empty() ? "" : ", ") + name;
  }
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    const std::string name = std::filesystem::relative(entry.path(), dir).generic_string();
    if (entry.is_regular_file() && name != run_files::kManifest && !listed.contains(name)) damaged += (damaged.empty() ? "" : ", ") + name + " (not the run's)";
  }
  add("manifest.outputs", damaged.empty(),
      damaged.empty() ? fmt::format("{} files, every byte as the run wrote it (SHA-256)", m.outputs.size()) : "changed: " + damaged);
  // Every input: the bytes the run read.
  std::string scene_file;
  bool inputs_ok = !m.inputs.empty();
  for (const RunManifest::Input& in : m.inputs) {
    const auto actual = file_sha256(in.path);
    const bool same = actual && *actual == in.sha256;
    inputs_ok = inputs_ok && same;
    add("inputs." + in.role, same, actual ? (same ? in.path + ": the bytes the run read" : in.path + ": changed since the run")
                                          : in.path + ": not found, not checked",
        actual.has_value());
    if (in.role == "scene") scene_file = in.path;
  }
  if (scene_file.empty() || !inputs_ok) {
    add("inputs.resolved_scene", false, "the scene file is not available as the run read it: not checked", false);
    return out;
  }
  const auto mismatch = reresolve_mismatch(m, scene_file, resolved);
  add("inputs.resolved_scene", !mismatch,
      mismatch ? *mismatch : fmt::format("{} with the run's invocation resolves to scene.resolved.json, every parameter", scene_file));
  return out;
}

}  // namespace certnav
