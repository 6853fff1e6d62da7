#pragma once
// The run directory of DESIGN §5: summary.json, trace.csv, events.jsonl, scene.resolved.json and the
// certificates, each written atomically, in the schema of analysis/run_record.hpp that `certnav check`,
// `report` and `bench` read.

#include "certnav/lib/disc_cover.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/lib/world.hpp"
#include "certnav/sim/simulation.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace certnav {

struct RunDescription {
  Method method = Method::kField;
  std::string planner;  ///< "est" or "rrt-connect" for the planning methods; empty for "field"
  std::uint64_t seed = 0;
  double wall_time_s = 0.0;
  const DiscCover* cover = nullptr;
  const CoverCertificate* cover_certificate = nullptr;
};

/// \brief summary.json's content (wall_time_s is the only field that varies between identical runs).
nlohmann::json run_summary(const Scene& scene, const SimulationResult& result, const RunDescription& run);

/// \brief The versions of certnav and of every library it was built with.
nlohmann::json library_versions();

/// \brief Writes the four files into `dir` (created if missing).
void write_run_outputs(const std::filesystem::path& dir, const Scene& scene, const World& world,
                       const SimulationResult& result, const RunDescription& run);

}  // namespace certnav
