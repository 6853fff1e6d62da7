#pragma once
// The first claims of `certnav check`: the run directory is what its manifest says it wrote, and the
// scene it ran is the scene file it names (its bytes, and the scene that file resolves to with the
// run's invocation, against scene.resolved.json).

#include "certnav/analysis/run_check.hpp"

#include <filesystem>
#include <optional>
#include <vector>

namespace certnav {

struct InputClaims {
  std::optional<RunManifest> manifest;
  std::vector<ClaimVerdict> verdicts;
};

InputClaims check_inputs(const std::filesystem::path& dir, const Scene& resolved);

}  // namespace certnav
