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
  std::optional<std::string> scene_file;                ///< where the scene is now, when every input has its bytes
  std::map<std::string, std::string> moved;             ///< recorded path -> where it is now (when it moved)
};

/// \brief The manifest's outputs against the directory and its inputs against their bytes.
InputClaims check_inputs(const std::filesystem::path& dir, const CheckOptions& options);

/// \brief scene.resolved.json (its map at where it is now, `inputs.moved`) against the scene file
/// re-resolved with the run's invocation.
ClaimVerdict check_resolved_scene(const InputClaims& inputs, const Scene& resolved);

}  // namespace certnav
