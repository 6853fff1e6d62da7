#include "check_inputs.hpp"

#include "certnav/analysis/run_check.hpp"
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
  if (m.invocation.robots > 0) keep_first_robots(scene, m.invocation.robots);
  if (m.invocation.timeout_s) scene.parameters.executive.timeout_s = *m.invocation.timeout_s;
  if (m.invocation.planning_budget_s) scene.parameters.executive.planning_budget_s = *m.invocation.planning_budget_s;
  const nlohmann::json a = resolved_scene_json(scene), b = resolved_scene_json(resolved);
  if (a == b) return std::nullopt;
  for (const auto& [key, value] : a.items()) {
    if (!b.contains(key) || b[key] != value) return fmt::format("'{}' differs from scene.resolved.json", key);
  }
  return std::string("scene.resolved.json has fields the scene does not");
}

}  // namespace

std::optional<std::filesystem::path> locate_input(const RunManifest::Input& recorded, const CheckOptions& options) {
  const auto has_bytes = [&](const std::filesystem::path& file) {
    const auto digest = file_sha256(file);
    return digest && *digest == recorded.sha256;
  };
  if (has_bytes(recorded.path)) return std::filesystem::path(recorded.path);
  if (!options.inputs_root) return std::nullopt;
  const std::filesystem::path path(recorded.path);
  const std::vector<std::filesystem::path> parts(path.begin(), path.end());
  for (std::size_t first = 1; first < parts.size(); ++first) {  // (parts[0] is the root)
    std::filesystem::path candidate = *options.inputs_root;
    for (std::size_t k = first; k < parts.size(); ++k) candidate /= parts[k];
    if (has_bytes(candidate)) return candidate.lexically_normal();
  }
  return std::nullopt;
}

InputClaims check_inputs(const std::filesystem::path& dir, const CheckOptions& options) {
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
  std::string damaged, absent;
  for (const auto& [name, digest] : m.outputs) {
    listed.insert(name);
    if (!std::filesystem::exists(dir / name)) {
      absent += (absent.empty() ? "" : ", ") + name;
      continue;
    }
    const auto actual = file_sha256(dir / name);
    if (!actual || *actual != digest) damaged += (damaged.empty() ? "" : ", ") + name;
  }
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    const std::string name = std::filesystem::relative(entry.path(), dir).generic_string();
    if (entry.is_regular_file() && name != run_files::kManifest && !listed.contains(name)) damaged += (damaged.empty() ? "" : ", ") + name + " (not the run's)";
  }
  add("manifest.outputs", damaged.empty() && absent.empty(),
      damaged.empty() && absent.empty() ? fmt::format("{} files, every byte as the run wrote it (SHA-256)", m.outputs.size())
                                        : (damaged.empty() ? "" : "changed: " + damaged + (absent.empty() ? "" : "; ")) +
                                              (absent.empty() ? "" : "absent: " + absent + " (check --rerun regenerates them)"));
  // Every input: the bytes the run read, where the run read them or under options.inputs_root.
  bool inputs_ok = !m.inputs.empty();
  std::optional<std::string> scene_file;
  for (const RunManifest::Input& in : m.inputs) {
    const auto now = locate_input(in, options);
    inputs_ok = inputs_ok && now.has_value();
    // (not found anywhere: a file at the recorded path has other bytes — a finding — or there is none — not checked)
    const bool changed = !now && file_sha256(in.path).has_value();
    std::string detail;
    if (!now) {
      detail = changed ? in.path + ": changed since the run" : in.path + ": not found (check --scenes DIR looks elsewhere), not checked";
    } else {
      detail = now->string() + ": the bytes the run read";
      if (now->string() != in.path) {
        out.moved[in.path] = now->string();
        detail += " (recorded at " + in.path + ")";
      }
    }
    add("inputs." + in.role, now.has_value(), detail, now.has_value() || changed);
    if (in.role == "scene" && now) scene_file = now->string();
  }
  if (inputs_ok) out.scene_file = scene_file;
  return out;
}

ClaimVerdict check_resolved_scene(const InputClaims& inputs, const Scene& resolved) {
  if (!inputs.manifest || !inputs.scene_file) {
    return {"inputs.resolved_scene", false, "the scene file is not available as the run read it: not checked", false};
  }
  const auto mismatch = reresolve_mismatch(*inputs.manifest, *inputs.scene_file, resolved);
  return {"inputs.resolved_scene", !mismatch,
          mismatch ? *mismatch : fmt::format("{} with the run's invocation resolves to scene.resolved.json, every parameter", *inputs.scene_file)};
}

}  // namespace certnav
