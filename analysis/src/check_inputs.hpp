#pragma once
// The first claims of `certnav check`: the run directory is what its manifest says it wrote, and the
// scene it ran is the scene file it names (its bytes, and the scene that file resolves to with the
// run's invocation, against scene.resolved.json).

#include "certnav/analysis/check_verdict.hpp"
#include "certnav/analysis/run_record.hpp"
#include "certnav/lib/scene.hpp"

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace certnav {

struct InputClaims {
  std::optional<RunManifest> manifest;
  std::vector<ClaimVerdict> verdicts;
  /// The directory holds the run's regular files only (claim run_directory): nothing else may be read from it
  /// otherwise (a link out of it, a FIFO that would block).
  bool directory_sound = true;
  std::optional<std::string> scene_file;     ///< where the scene is now, when every input has its bytes
  std::optional<std::string> scene_sha256;   ///< the scene input's recorded SHA-256
  std::map<std::string, std::string> moved;  ///< recorded path -> where it is now (when it moved)
};

/// \brief The directory's entries (regular files a run writes, only), the manifest's outputs against them,
/// and its inputs against their bytes (none inside the directory; the scene pinned by options.pinned_scene).
InputClaims check_inputs(const std::filesystem::path& dir, const CheckOptions& options);

/// \brief scene.resolved.json (its map at where it is now, `inputs.moved`) against the scene file
/// re-resolved with the run's invocation.
ClaimVerdict check_resolved_scene(const InputClaims& inputs, const Scene& resolved);

/// \brief What the verdict is about, for a reader: the scene's name, file, SHA-256, whether it is a bundled
/// scene (options.bundled_scenes holds a file of its name with its bytes), and every parameter that differs
/// from its default.
std::string describe_scene(const InputClaims& inputs, const Scene& resolved, const CheckOptions& options);

}  // namespace certnav
