#pragma once
// `certnav falsify` on Scene 1 for the CLI tests, and what they read of its output.

#include "test_utilities/run_certnav.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace certnav::test {

inline const std::string kFalsifyScene = std::string(CERTNAV_SCENES_DIR) + "/scene1.json";

inline nlohmann::json read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

/// \brief `certnav -q falsify scene1.json --out OUT ARGS...`
inline RunResult falsify(const std::filesystem::path& out, const std::vector<std::string>& args) {
  std::vector<std::string> all{"-q", "falsify", kFalsifyScene, "--out", out.string()};
  all.insert(all.end(), args.begin(), args.end());
  return run_certnav(all);
}

/// \brief The runs a search took to its first violation (its budget + 1 when it found none).
inline std::size_t runs_to_violation(const std::filesystem::path& out) {
  const nlohmann::json s = read_json(out / "falsify.json");
  return s.at("first_violation_run").is_null() ? s.at("budget_runs").get<std::size_t>() + 1
                                               : s.at("first_violation_run").get<std::size_t>() + 1;
}

}  // namespace certnav::test
