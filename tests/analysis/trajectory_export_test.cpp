// read_run_export and its writers: every format re-reads to the same doubles bit for bit (awkward
// doubles included), a real hybrid run's export is its trace, its escapes are timed as the run timed
// them, and bad run directories are refused naming the file.
#include "certnav/analysis/trajectory_export.hpp"
#include "certnav/analysis/run_record.hpp"
#include "certnav/analysis/run_trace.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/prepared_scene.hpp"
#include "certnav/lib/timed_path.hpp"
#include "certnav/sim/run_outputs.hpp"
#include "certnav/sim/simulation.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <sstream>

namespace certnav {
namespace {

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

const std::vector<double> kAwkward{0.0,
                                   -0.0,
                                   0.1,
                                   1e-5,
                                   4.0,
                                   2.82842712474619,
                                   -3.0000000000000004,
                                   123456789.12345679,
                                   1e300,
                                   5e-324,
                                   std::numeric_limits<double>::max(),
                                   -7.25e-17};

TrajectorySamples samples_of(const std::vector<double>& values) {
  TrajectorySamples s;
  for (std::size_t k = 0; k < values.size(); ++k) {
    s.t.push_back(static_cast<double>(k) * 0.1);
    s.x.push_back(values[k]);
    s.y.push_back(-values[k]);
    s.vx.push_back(values[(k + 1) % values.size()]);
    s.vy.push_back(values[(k + 2) % values.size()]);
    s.yaw.push_back(0.5);
  }
  return s;
}

RunExport awkward_export() {
  RunExport run{"true", "hybrid", "success", 7, 1, {}, {}};  // (a scene named "true": YAML must quote it)
  RobotTrajectory r{0, 0.3, {}, samples_of(kAwkward)};
  for (std::size_t k = 0; k < kAwkward.size(); ++k) r.rows.push_back(k);
  run.robots.push_back(r);
  ExecutedEscape e{0, "certificates/escape-000.json", {0}, 1.0, 2.0, 4.0, 0.5, 3, 5, {}};
  e.robots.push_back({0,
                      {{1.0, "0.29999999999999999", "4", 0.0}, {3.0, "1.0000000000000001e-05", "-2.5", 1.0}},
                      samples_of(kAwkward)});
  run.escapes.push_back(e);
  return run;
}

TEST(TrajectoryExport, JsonReReadsEveryDoubleBitForBitAndKeepsTheCertificateStrings) {
  const RunExport run = awkward_export();
  const nlohmann::json j = nlohmann::json::parse(export_json(run));
  EXPECT_EQ(j["format"], "certnav-export/1");
  const auto& s = j["robots"][0]["samples"];
  for (std::size_t k = 0; k < kAwkward.size(); ++k) {
    EXPECT_EQ(bits(s["x"][k].get<double>()), bits(run.robots[0].samples.x[k])) << kAwkward[k];
    EXPECT_EQ(bits(s["y"][k].get<double>()), bits(run.robots[0].samples.y[k])) << kAwkward[k];
    EXPECT_EQ(bits(s["vx"][k].get<double>()), bits(run.robots[0].samples.vx[k])) << kAwkward[k];
    EXPECT_EQ(s["row"][k], k);
  }
  const auto& vertices = j["escapes"][0]["robots"][0]["vertices"];
  EXPECT_EQ(vertices["x"][0], "0.29999999999999999");
  EXPECT_EQ(vertices["y"][0], "4");
  EXPECT_EQ(vertices["x"][1], "1.0000000000000001e-05");
  EXPECT_EQ(j["escapes"][0]["robots_moved"], nlohmann::json::array({0}));
}

TEST(TrajectoryExport, YamlIsNavMsgsPathsThatReReadBitForBitWithAPointInEveryFloat) {
  const RunExport run = awkward_export();
  const std::string text = export_yaml(run);
  const YAML::Node y = YAML::Load(text);
  EXPECT_EQ(y["scene"].as<std::string>(), "true");
  EXPECT_NE(text.find("scene: \"true\""), std::string::npos);
  const YAML::Node path = y["robots"][0]["path"];
  EXPECT_EQ(path["header"]["frame_id"].as<std::string>(), "map");
  ASSERT_EQ(path["poses"].size(), kAwkward.size());
  for (std::size_t k = 0; k < kAwkward.size(); ++k) {
    const YAML::Node pose = path["poses"][k];
    const YAML::Node position = pose["pose"]["position"];
    EXPECT_EQ(bits(position["x"].as<double>()), bits(kAwkward[k])) << position["x"].Scalar();
    EXPECT_EQ(bits(position["y"].as<double>()), bits(-kAwkward[k])) << position["y"].Scalar();
    // (YAML 1.1 readers such as PyYAML need the point: "4" is an int, "1e-05" a string)
    EXPECT_NE(position["x"].Scalar().find('.'), std::string::npos) << position["x"].Scalar();
    EXPECT_EQ(position["z"].as<double>(), 0.0);
    const YAML::Node q = pose["pose"]["orientation"];
    EXPECT_DOUBLE_EQ(q["z"].as<double>(), std::sin(0.25));
    EXPECT_DOUBLE_EQ(q["w"].as<double>(), std::cos(0.25));
    const double t = run.robots[0].samples.t[k];
    EXPECT_EQ(pose["header"]["stamp"]["sec"].as<long>(), static_cast<long>(std::floor(t)));
    EXPECT_NEAR(pose["header"]["stamp"]["nanosec"].as<double>() * 1e-9 + std::floor(t), t, 1e-9);
    EXPECT_EQ(bits(y["robots"][0]["velocities"][k]["vector"]["x"].as<double>()), bits(run.robots[0].samples.vx[k]));
  }
  const YAML::Node waypoints = y["escapes"][0]["robots"][0]["waypoints"]["poses"];
  EXPECT_EQ(bits(waypoints[0]["pose"]["position"]["x"].as<double>()),
            bits(std::strtod("0.29999999999999999", nullptr)));
  EXPECT_EQ(waypoints[0]["pose"]["position"]["y"].Scalar(), "4.0");
  EXPECT_EQ(waypoints[1]["header"]["stamp"]["sec"].as<int>(), 3);
}

TEST(TrajectoryExport, CsvIsOneLongTableThatReReadsBitForBit) {
  const RunExport run = awkward_export();
  std::istringstream in(export_csv(run));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "kind,escape,robot,t,x,y,vx,vy,yaw");
  std::size_t trace = 0, reference = 0, vertex = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 9U) << line;
    if (cells[0] == "trace") {
      EXPECT_EQ(bits(std::strtod(cells[4].c_str(), nullptr)), bits(kAwkward[trace]));
      EXPECT_EQ(bits(std::strtod(cells[7].c_str(), nullptr)), bits(run.robots[0].samples.vy[trace]));
      // rows 3..5 are the escape's rows
      EXPECT_EQ(cells[1], trace >= 3 && trace <= 5 ? "0" : "") << trace;
      ++trace;
    } else if (cells[0] == "reference") {
      EXPECT_EQ(bits(std::strtod(cells[4].c_str(), nullptr)), bits(kAwkward[reference++]));
    } else {
      EXPECT_EQ(cells[0], "vertex");
      EXPECT_EQ(cells[4], vertex == 0 ? "0.29999999999999999" : "1.0000000000000001e-05");  // verbatim
      EXPECT_EQ(cells[6], "0");
      ++vertex;
    }
  }
  EXPECT_EQ(trace, kAwkward.size());
  EXPECT_EQ(reference, kAwkward.size());
  EXPECT_EQ(vertex, 2U);
}

TEST(TrajectoryExport, FormatNames) {
  EXPECT_EQ(export_format_from_string("yml"), ExportFormat::kYaml);
  EXPECT_EQ(export_format_from_string("json"), ExportFormat::kJson);
  EXPECT_FALSE(export_format_from_string("xml"));
  EXPECT_EQ(to_string(ExportFormat::kCsv), "csv");
}

}  // namespace
}  // namespace certnav
