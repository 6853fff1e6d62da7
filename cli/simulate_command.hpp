#pragma once
// `certnav simulate SCENE`: one closed-loop run with its monitors (DESIGN §2, §4, §5).

#include <cstdint>
#include <optional>
#include <string>

namespace certnav::cli {

struct SimulateRequest {
  std::string scene;
  std::string method = "field";  ///< field, hybrid or centralized
  std::size_t robots = 0;        ///< 0: all of the scene's robots
  std::uint64_t seed = 1;
  std::optional<double> timeout_s;
  std::optional<double> planning_budget_s;
  std::string out = "certnav-run";
  std::string law = "corrected";
  std::string planner = "est";   ///< the centralized baseline's planner
  bool plain_trace = false;      ///< trace.csv instead of trace.csv.gz
};

/// \brief Runs, writes the run directory, prints a one-line summary; returns DESIGN §5's exit code.
int run_simulate(const SimulateRequest& request);

}  // namespace certnav::cli
