#pragma once
// The output of `certnav falsify` as typed records (DESIGN §5): runs.jsonl, one FalsifyRunRecord a line in
// the order the search ran them, and falsify.json, the FalsifyRecord of the whole search. The command line
// writes them and `certnav report` reads them through the one pair of to_json / ..._from_json below, so
// the writer and its reader cannot drift (reports does not link sim, where the search lives: the records
// are the run record's, here).

#include "certnav/analysis/run_record.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace certnav {

/// \brief A margin that nothing monitored (no robot pair, no escape row): written null.
inline constexpr double kNoMargin = std::numeric_limits<double>::infinity();

/// \brief One run of the search (a line of runs.jsonl).
struct FalsifyRunRecord {
  std::size_t run = 0;        ///< numbered in order from 0
  std::string phase;          ///< explore, refine, gradient or local
  std::vector<double> z;      ///< the search point (falsify.hpp's FalsifySpace coordinates)
  double margin = kNoMargin;  ///< the objective's margin (< 0: violated)
  double between_steps_bound = kNoMargin;
  bool violation = false;
  bool admissible = true;
  std::string status;              ///< the run's summary status
  std::size_t left_workspace = 0;  ///< robots pushed out of the workspace box (0 in outputs older than the count)
  std::string scene;               ///< "scenes/run-NNNN.json", the point as a scene
};
nlohmann::json to_json(const FalsifyRunRecord& run);
/// \throws InputError naming `where` (FILE:LINE) and the field.
FalsifyRunRecord falsify_run_from_json(const nlohmann::json& line, const std::string& where);
/// \brief Every line of a runs.jsonl, checked to be numbered in order from 0.
std::vector<FalsifyRunRecord> read_falsify_runs(const std::filesystem::path& file);

/// \brief falsify.json: what was searched and what was found.
struct FalsifyRecord {
  static constexpr const char* kFormat = "certnav-falsify/1";
  std::string scene;  ///< the scene file, absolute
  Method method = Method::kHybrid;
  ControlLaw law = ControlLaw::kCorrected;
  std::size_t robots = 0;
  std::uint64_t seed = 1;
  std::string objective;  ///< clearance, funnel or lyapunov
  std::string search;     ///< falsify or random
  std::size_t budget_runs = 0;
  std::size_t runs = 0;
  bool stress =
      false;  ///< "mode": stress (inputs beyond λ or a law's funnel wider than the certified one) or admissible
  double stress_lambda_factor = 1.0;
  double stress_funnel_factor = 1.0;
  struct Space {
    std::size_t harmonics = 0;
    double omega_rad_s = 0.0;
    double amplitude = 0.0;  ///< the searched bound on ‖f_i‖/‖v_i‖ (λ, or F·λ in stress)
    double lambda = 0.0;
    std::size_t dimension = 0;
    double start_radius_m = 0.0;  ///< 0: starts not searched
    double gain_mismatch = 0.0;   ///< 0: plant gains not searched
  } space;
  std::optional<double> timeout_s;
  std::optional<std::size_t> first_violation_run;
  struct Worst {
    std::size_t run = 0;
    double margin = kNoMargin;
    double between_steps_bound = kNoMargin;
    std::string status;
    std::size_t left_workspace = 0;
  } worst;
  double wall_time_s = 0.0;
  [[nodiscard]] bool violation() const { return first_violation_run.has_value(); }
};
nlohmann::json to_json(const FalsifyRecord& record);
/// \throws InputError naming `file` and the field (older outputs without the stress, start, gain and exit
/// fields read with those off).
FalsifyRecord falsify_record_from_json(const nlohmann::json& document, const std::string& file);

}  // namespace certnav
