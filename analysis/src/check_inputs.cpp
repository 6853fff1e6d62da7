#include "check_inputs.hpp"

#include "certnav/analysis/run_check.hpp"
#include "certnav/lib/file_digest.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <set>

namespace certnav {
namespace {

// The scene file re-read and resolved as the run resolved it: its first N robots, the command line's limits.
std::optional<std::string> reresolve_mismatch(const RunManifest& m, const std::string& scene_file,
                                              const Scene& resolved) {
  Scene scene = load_scene(scene_file, m.invocation.parameter_defaults);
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

// The run directory's entries, walked once: what it may hold is the run's own files, each a regular file (no
// symbolic link, FIFO or device), and no folder but certificates/ — so that every file the check reads is the
// run's, inside the directory.
struct DirectoryEntries {
  std::vector<std::string> files;  ///< every entry but the folders, relative to the directory
  std::string foreign;             ///< what the directory holds that a run does not write ("" when nothing)
};

DirectoryEntries directory_entries(const std::filesystem::path& dir) {
  DirectoryEntries out;
  const auto note = [&](const std::string& what) { out.foreign += (out.foreign.empty() ? "" : ", ") + what; };
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    const std::string name = std::filesystem::relative(entry.path(), dir).generic_string();
    if (!entry.is_symlink() && entry.is_directory()) {
      if (name != "certificates") note(name + "/ (a folder a run does not write)");
      continue;
    }
    out.files.push_back(name);
    if (entry.is_symlink()) {
      note(name + " (a symbolic link)");
    } else if (!entry.is_regular_file()) {
      note(name + " (not a regular file)");
    } else if (!run_files::is_output_name(name)) {
      note(name + " (not a name a run writes)");
    }
  }
  return out;
}

// Whether `file` lies inside the run directory `dir` (after symbolic links are resolved).
bool inside(const std::filesystem::path& file, const std::filesystem::path& dir) {
  std::error_code error;
  const std::filesystem::path f = std::filesystem::weakly_canonical(file, error);
  const std::filesystem::path d = std::filesystem::weakly_canonical(dir, error);
  const auto [end, unused] = std::mismatch(d.begin(), d.end(), f.begin(), f.end());
  return end == d.end();
}

}  // namespace

std::optional<std::filesystem::path> locate_input(const RunManifest::Input& recorded, const CheckOptions& options) {
  const auto has_bytes = [&](const std::filesystem::path& file) {
    const auto digest = file_sha256(file);
    return digest && *digest == recorded.sha256;
  };
  if (has_bytes(recorded.path)) return std::filesystem::path(recorded.path);
  // A file at the recorded path with other bytes is the input changed, not moved: looking elsewhere for
  // the recorded bytes would let a doctored copy stand beside a file that happens to match.
  std::error_code error;
  if (!options.inputs_root || std::filesystem::exists(std::filesystem::symlink_status(recorded.path, error)))
    return std::nullopt;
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
  const DirectoryEntries entries = directory_entries(dir);
  out.directory_sound = entries.foreign.empty();
  add("run_directory", out.directory_sound,
      out.directory_sound ? "regular files only, each a file a run writes, certificates in certificates/"
                          : "holds " + entries.foreign);
  std::set<std::string> listed;
  std::string damaged, absent;
  for (const auto& [name, digest] : m.outputs) {
    listed.insert(name);
    std::error_code error;
    const auto status = std::filesystem::symlink_status(dir / name, error);
    if (!run_files::is_output_name(name)) {
      damaged += (damaged.empty() ? "" : ", ") + name + " (not a name a run writes)";
      continue;
    }
    if (!std::filesystem::exists(status)) {
      absent += (absent.empty() ? "" : ", ") + name;
      continue;
    }
    // (never read what is not a regular file: a FIFO would block the check)
    const auto actual = std::filesystem::is_regular_file(status) ? file_sha256(dir / name) : std::nullopt;
    if (!actual || *actual != digest) damaged += (damaged.empty() ? "" : ", ") + name;
  }
  for (const std::string& name : entries.files) {
    if (name != run_files::kManifest && !listed.contains(name))
      damaged += (damaged.empty() ? "" : ", ") + name + " (not the run's)";
  }
  add("manifest.outputs", damaged.empty() && absent.empty(),
      damaged.empty() && absent.empty()
          ? fmt::format("{} files, every byte as the run wrote it (SHA-256)", m.outputs.size())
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
      detail = changed ? in.path + ": changed since the run"
                       : in.path + ": not found (check --scenes DIR looks elsewhere), not checked";
    } else {
      detail = now->string() + ": the bytes the run read";
      if (now->string() != in.path) {
        out.moved[in.path] = now->string();
        detail += " (recorded at " + in.path + ")";
      }
    }
    // An input inside the run directory is the run's own output or a file put beside it, never an input.
    const bool own = now && inside(*now, dir);
    if (own) detail = now->string() + ": inside the run directory, so not an input the run read";
    add("inputs." + in.role, now.has_value() && !own, detail, now.has_value() || changed);
    inputs_ok = inputs_ok && !own;
    if (in.role == "scene" && now) {
      scene_file = now->string();
      out.scene_sha256 = in.sha256;
    }
  }
  if (inputs_ok) out.scene_file = scene_file;
  if (options.pinned_scene) {
    const auto pinned = file_sha256(*options.pinned_scene);
    const bool same = pinned && out.scene_sha256 && *pinned == *out.scene_sha256;
    add("inputs.pinned_scene", same,
        same ? fmt::format("the run read {}'s bytes", options.pinned_scene->string())
             : fmt::format("the run's scene input is not {}'s bytes ({} there, {} recorded)",
                           options.pinned_scene->string(), pinned ? pinned->substr(0, 12) : "nothing readable",
                           out.scene_sha256 ? out.scene_sha256->substr(0, 12) : "none"));
  }
  return out;
}

ClaimVerdict check_resolved_scene(const InputClaims& inputs, const Scene& resolved) {
  if (!inputs.manifest || !inputs.scene_file) {
    return {"inputs.resolved_scene", false, "the scene file is not available as the run read it: not checked", false};
  }
  const auto mismatch = reresolve_mismatch(*inputs.manifest, *inputs.scene_file, resolved);
  return {"inputs.resolved_scene", !mismatch,
          mismatch ? *mismatch
                   : fmt::format("{} with the run's invocation resolves to scene.resolved.json, every parameter",
                                 *inputs.scene_file)};
}

namespace {

// "a.b = v" for every leaf of `value` that differs from `defaults` (parameters_to_json's groups).
void differences(const nlohmann::json& value, const nlohmann::json& defaults, const std::string& prefix,
                 std::vector<std::string>& out) {
  if (value.is_object() && defaults.is_object()) {
    for (const auto& [key, v] : value.items()) {
      differences(v, defaults.contains(key) ? defaults[key] : nlohmann::json(),
                  prefix.empty() ? key : prefix + "." + key, out);
    }
  } else if (value != defaults) {
    out.push_back(prefix + " = " + value.dump());
  }
}

}  // namespace

std::string describe_scene(const InputClaims& inputs, const Scene& resolved, const CheckOptions& options) {
  std::string out = fmt::format("scene '{}'", resolved.name);
  if (inputs.scene_file) {
    out += fmt::format(" from {} (SHA-256 {})", *inputs.scene_file, inputs.scene_sha256.value_or("?"));
    bool bundled = false;
    if (options.bundled_scenes) {
      const std::filesystem::path twin = *options.bundled_scenes / std::filesystem::path(*inputs.scene_file).filename();
      bundled = inputs.scene_sha256 && file_sha256(twin) == inputs.scene_sha256;
    }
    out += bundled ? ", a bundled scene" : ", not a bundled scene";
  }
  // (against the defaults the run was resolved with: its manifest's edition)
  const int edition = inputs.manifest ? inputs.manifest->invocation.parameter_defaults : kParameterDefaults;
  std::vector<std::string> changed;
  differences(parameters_to_json(resolved.parameters), parameters_to_json(default_parameters(edition)), "", changed);
  out += changed.empty() ? "; every parameter at its default"
                         : fmt::format("; parameters other than their defaults: {}", fmt::join(changed, ", "));
  if (edition != kParameterDefaults)
    out += fmt::format(" (the defaults of edition {}, which the run recorded)", edition);
  return out;
}

}  // namespace certnav
