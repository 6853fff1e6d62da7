// `certnav export` end to end on a hybrid run with an escape: csv, json and yaml each re-read to the
// trace's positions bit for bit, the escapes carry the run's timing and the certificate's decimals, the
// same input gives the same bytes (stdout or file), and bad input is refused with exit code 2.
#include "test_utilities/run_certnav.hpp"
#include "test_utilities/temp_dir.hpp"
#include "test_utilities/trace_text.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <sstream>

namespace certnav {
namespace {

namespace fs = std::filesystem;
using test::run_certnav;

// A head-on pair in open space: the field deadlocks them, the hybrid executive frees them with an escape
// (a run of a fraction of a second).
constexpr const char* kHeadOn = R"({
  "name": "head-on",
  "workspace": {"min": [-10, -10], "max": [10, 10]},
  "robots": [{"radius_m": 0.3, "start": [-3, 0], "goal": [3, 0]}, {"radius_m": 0.3, "start": [3, 0], "goal": [-3, 0]}],
  "parameters": {"disturbance": {"model": "none"}, "executive": {"timeout_s": 150}}
})";

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }
double number(const std::string& text) { return std::strtod(text.c_str(), nullptr); }

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

class ExportCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<test::TempDir>();
    const auto scene = dir_->write("head-on.json", kHeadOn);
    const auto run = run_certnav({"-q", "simulate", scene.string(), "--method", "hybrid", "--out", run_dir().string()});
    ASSERT_TRUE(run.exit_code == 0 || run.exit_code == 1) << run.output;  // (its status does not matter here)
    // The trace's cells as text: t, then x, y of robot i at columns 2 + 4i, 3 + 4i.
    const auto lines = test::text_lines(run_dir() / "trace.csv.gz");
    for (std::size_t k = 1; k < lines.size(); ++k) trace_.push_back(split(lines[k]));
  }
  static void TearDownTestSuite() { dir_.reset(); }
  static fs::path run_dir() { return *dir_ / "run"; }
  static double trace_x(std::size_t row, std::size_t robot, std::size_t axis) {
    return number(trace_[row][2 + 4 * robot + axis]);
  }

  static std::unique_ptr<test::TempDir> dir_;
  static std::vector<std::vector<std::string>> trace_;
};
std::unique_ptr<test::TempDir> ExportCommand::dir_;
std::vector<std::vector<std::string>> ExportCommand::trace_;

TEST_F(ExportCommand, JsonReReadsToTheTraceAndCarriesTheEscapesAsTheRunTimedThem) {
  test::TempDir out;
  const auto run = run_certnav({"-q", "export", run_dir().string(), "--out", (out / "run.json").string()});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json j = nlohmann::json::parse(test::read_text(out / "run.json"));
  ASSERT_EQ(j["robots"].size(), 2U);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& s = j["robots"][i]["samples"];
    ASSERT_EQ(s["x"].size(), trace_.size());
    for (std::size_t k = 0; k < trace_.size(); ++k) {
      ASSERT_EQ(bits(s["t"][k].get<double>()), bits(number(trace_[k][0])));
      ASSERT_EQ(bits(s["x"][k].get<double>()), bits(trace_x(k, i, 0)));
      ASSERT_EQ(bits(s["y"][k].get<double>()), bits(trace_x(k, i, 1)));
    }
  }
  ASSERT_GE(j["escapes"].size(), 1U) << "no escape: the test would show little";
  std::vector<double> ends;  // the escape_end events' times
  std::istringstream events(test::read_text(run_dir() / "events.jsonl"));
  for (std::string line; std::getline(events, line);) {
    const auto e = nlohmann::json::parse(line);
    if (e["type"] == "escape_end") ends.push_back(e["t"].get<double>());
  }
  ASSERT_EQ(ends.size(), j["escapes"].size());
  for (std::size_t n = 0; n < ends.size(); ++n) {
    const auto& e = j["escapes"][n];
    const auto call = e["first_row"].get<std::size_t>() - 1;
    EXPECT_EQ(e["t_start"].get<double>(), number(trace_[call][0]));
    EXPECT_NEAR(e["t_end"].get<double>(), ends[n], 1e-9 * (1.0 + ends[n]));
    EXPECT_NEAR(e["t_start"].get<double>() + e["duration_s"].get<double>() + 1.0, ends[n], 1e-9 * (1.0 + ends[n]));
    const nlohmann::json cert = nlohmann::json::parse(test::read_text(run_dir() / e["certificate"].get<std::string>()));
    for (std::size_t m = 0; m < e["robots"].size(); ++m) {
      const auto& r = e["robots"][m];
      const auto robot = r["id"].get<std::size_t>();
      EXPECT_EQ(r["vertices"]["x"][0], cert["path"][0][m][0]);  // the certificate's own decimal strings
      EXPECT_EQ(r["vertices"]["y"].back(), cert["path"].back()[m][1]);
      // The reference starts where the trace has the robot at the call and ends at the path's end.
      EXPECT_EQ(bits(r["reference"]["x"][0].get<double>()), bits(trace_x(call, robot, 0)));
      EXPECT_EQ(bits(r["reference"]["y"].back().get<double>()),
                bits(number(cert["path"].back()[m][1].get<std::string>())));
      EXPECT_EQ(r["reference"]["t"].back().get<double>(), e["t_start"].get<double>() + e["duration_s"].get<double>());
    }
  }
}

TEST_F(ExportCommand, YamlPathsAndTheCsvTableReReadToTheTraceBitForBit) {
  test::TempDir out;
  // (every 4th row: yaml-cpp reads and writes YAML slowly, and the suite also runs under the sanitizers)
  ASSERT_EQ(
      run_certnav({"-q", "export", run_dir().string(), "--every", "4", "--out", (out / "run.yaml").string()}).exit_code,
      0);  // format from .yaml
  ASSERT_EQ(run_certnav({"-q", "export", run_dir().string(), "--format", "csv", "--out", (out / "run.txt").string()})
                .exit_code,
            0);
  const YAML::Node y = YAML::LoadFile((out / "run.yaml").string());
  for (std::size_t i = 0; i < 2; ++i) {
    const YAML::Node poses = y["robots"][i]["path"]["poses"];
    ASSERT_EQ(poses.size(),
              (trace_.size() - 1) / 4 + 1 + ((trace_.size() - 1) % 4 == 0 ? 0 : 1));  // rows 0, 4, 8, ... and the last
    for (std::size_t k = 0; k < poses.size(); ++k) {
      const std::size_t row = std::min(4 * k, trace_.size() - 1);
      ASSERT_EQ(bits(poses[k]["pose"]["position"]["x"].as<double>()), bits(trace_x(row, i, 0)));
      ASSERT_EQ(bits(poses[k]["pose"]["position"]["y"].as<double>()), bits(trace_x(row, i, 1)));
    }
    EXPECT_EQ(poses[0]["header"]["frame_id"].as<std::string>(), "map");
  }
  EXPECT_GE(y["escapes"].size(), 1U);
  std::istringstream csv(test::read_text(out / "run.txt"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "kind,escape,robot,t,x,y,vx,vy,yaw");
  std::vector<std::size_t> row(2, 0);
  std::size_t escape_rows = 0;
  while (std::getline(csv, line)) {
    const auto cells = split(line);
    ASSERT_EQ(cells.size(), 9U) << line;
    if (cells[0] != "trace") continue;
    const auto i = static_cast<std::size_t>(std::stoul(cells[2]));
    const std::size_t k = row[i]++;
    ASSERT_EQ(bits(number(cells[4])), bits(trace_x(k, i, 0)));
    ASSERT_EQ(bits(number(cells[5])), bits(trace_x(k, i, 1)));
    EXPECT_EQ(cells[1].empty(), trace_[k][1] == "field") << line;  // escape rows name their escape
    escape_rows += cells[1].empty() ? 0U : 1U;
  }
  EXPECT_EQ(row[0], trace_.size());
  EXPECT_EQ(row[1], trace_.size());
  EXPECT_GT(escape_rows, 0U);
}

// The stamps of a YAML export's first robot path, in seconds (sec + nanosec).
std::vector<double> yaml_stamps(const std::string& text) {
  const YAML::Node poses = YAML::Load(text)["robots"][0]["path"]["poses"];
  std::vector<double> stamps;
  for (const YAML::Node& pose : poses) {
    const YAML::Node stamp = pose["header"]["stamp"];
    stamps.push_back(stamp["sec"].as<double>() + stamp["nanosec"].as<double>() * 1e-9);
  }
  return stamps;
}

TEST_F(ExportCommand, YamlIsResampledAtTenHzUnlessToldOtherwise) {
  const double end = number(trace_.back()[0]);
  const auto stamps = [&](const std::vector<std::string>& options) {
    std::vector<std::string> args{"-q", "export", run_dir().string(), "--format", "yaml", "--robots", "0"};
    args.insert(args.end(), options.begin(), options.end());
    const auto r = run_certnav(args);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return yaml_stamps(r.output);
  };
  for (const auto& [options, rate] :
       std::vector<std::pair<std::vector<std::string>, double>>{{{}, 10.0}, {{"--rate", "2"}, 2.0}}) {
    const std::vector<double> t = stamps(options);
    ASSERT_GE(t.size(), 3U);
    for (std::size_t k = 0; k + 1 < t.size(); ++k) ASSERT_NEAR(t[k], static_cast<double>(k) / rate, 1e-9) << k;
    EXPECT_NEAR(t.back(), end, 1e-9);  // and the last row
    EXPECT_LT(t[t.size() - 2], end);
    EXPECT_LE(end - t[t.size() - 2], 1.0 / rate + 1e-9);
  }
  // Every row on request: --full-resolution (or --every).
  EXPECT_EQ(stamps({"--full-resolution"}).size(), trace_.size());
  EXPECT_EQ(stamps({"--every", "1"}).size(), trace_.size());
  // CSV and JSON keep every row unless --rate says otherwise.
  const auto csv =
      run_certnav({"-q", "export", run_dir().string(), "--format", "csv", "--robots", "0", "--rate", "10"});
  ASSERT_EQ(csv.exit_code, 0) << csv.output;
  std::istringstream in(csv.output);
  std::size_t trace_lines = 0;
  for (std::string line; std::getline(in, line);) trace_lines += line.rfind("trace,", 0) == 0 ? 1U : 0U;
  EXPECT_EQ(trace_lines, stamps({}).size());
  // A rate that is none, or beside --every: refused.
  for (const std::vector<std::string>& bad : std::vector<std::vector<std::string>>{
           {"--rate", "0"}, {"--rate", "-3"}, {"--rate", "2", "--every", "3"}, {"--rate", "2", "--full-resolution"}}) {
    std::vector<std::string> args{"export", run_dir().string(), "--format", "yaml"};
    args.insert(args.end(), bad.begin(), bad.end());
    const auto r = run_certnav(args);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("--rate"), std::string::npos) << r.output;
  }
}

TEST_F(ExportCommand, TheSameRunGivesTheSameBytesOnStdoutAndInAFile) {
  test::TempDir out;
  for (const char* format : {"csv", "json", "yaml"}) {
    const auto file = out / (std::string("a.") + format);
    ASSERT_EQ(
        run_certnav({"-q", "export", run_dir().string(), "--format", format, "--every", "3", "--out", file.string()})
            .exit_code,
        0);
    const auto again = run_certnav({"-q", "export", run_dir().string(), "--format", format, "--every", "3"});
    ASSERT_EQ(again.exit_code, 0);
    EXPECT_EQ(again.output, test::read_text(file)) << format;
  }
  const auto thin =
      run_certnav({"-q", "export", run_dir().string(), "--format", "csv", "--robots", "1", "--every", "5"});
  ASSERT_EQ(thin.exit_code, 0) << thin.output;
  std::istringstream in(thin.output);
  std::size_t trace_lines = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("trace,", 0) == 0) {
      ++trace_lines;
      EXPECT_EQ(split(line)[2], "1");
    }
  }
  EXPECT_EQ(trace_lines, (trace_.size() - 1) / 5 + 1 + ((trace_.size() - 1) % 5 == 0 ? 0 : 1));
}

TEST_F(ExportCommand, RefusesBadInputWithExitCode2NamingTheFileAndWritesNothing) {
  test::TempDir out;
  const std::string file = (out / "x.json").string();
  const auto expect_refused = [&](const std::vector<std::string>& args, const std::string& named) {
    const auto r = run_certnav(args);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(named), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(file));
  };
  expect_refused({"export", (out / "no-run").string(), "--out", file}, "no-run");
  expect_refused({"export", run_dir().string(), "--format", "xml", "--out", file}, "xml");
  expect_refused({"export", run_dir().string(), "--out", (out / "x.txt").string()}, "--format");
  expect_refused({"export", run_dir().string(), "--robots", "7", "--out", file}, "scene.resolved.json");
  expect_refused({"export", run_dir().string(), "--every", "0", "--out", file}, "--every");
  const auto inside = run_certnav({"export", run_dir().string(), "--out", (run_dir() / "x.json").string()});
  EXPECT_EQ(inside.exit_code, 2) << inside.output;
  EXPECT_FALSE(fs::exists(run_dir() / "x.json"));
  // A damaged trace: a copy of the run with its trace cut in half.
  fs::copy(run_dir(), out / "damaged", fs::copy_options::recursive);
  fs::resize_file(out / "damaged" / "trace.csv.gz", fs::file_size(out / "damaged" / "trace.csv.gz") / 2);
  expect_refused({"export", (out / "damaged").string(), "--out", file}, "trace.csv.gz");
}

TEST_F(ExportCommand, WithNeitherFormatNorOutItWritesCsvToStdout) {
  const auto r = run_certnav({"-q", "export", run_dir().string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.rfind("kind,escape,robot,t,x,y,vx,vy,yaw\n", 0), 0U) << r.output.substr(0, 200);
}

TEST_F(ExportCommand, ARunWithoutItsTraceNamesKeepTraces) {
  test::TempDir out;
  fs::copy(run_dir(), out / "bare", fs::copy_options::recursive);
  fs::remove(out / "bare" / "trace.csv.gz");  // as a bench run keeps it without --keep-traces
  const auto r = run_certnav({"export", (out / "bare").string()});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--keep-traces"), std::string::npos) << r.output;
}

TEST(ExportHelp, ExplainsTheFormats) {
  const auto help = run_certnav({"export", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  for (const char* word : {"csv", "json", "yaml", "nav_msgs/Path", "--robots", "--every", "--reference-step", "--rate",
                           "--full-resolution", "resampled at 10 Hz"}) {
    EXPECT_NE(help.output.find(word), std::string::npos) << word;
  }
  // The list of commands gives export one line, not its formats.
  const auto top = run_certnav({"--help"});
  EXPECT_EQ(top.output.find("nav_msgs/Path"), std::string::npos) << top.output;
  EXPECT_NE(top.output.find("export"), std::string::npos) << top.output;
}

}  // namespace
}  // namespace certnav
