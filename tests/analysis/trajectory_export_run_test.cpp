// read_run_export on a real run: a head-on pair that the hybrid executive frees with a certified escape,
// simulated once and written as a run directory. Its export is the trace to the last bit, its escapes'
// references are the run's timed paths (the trace stays inside the funnel around them), and a damaged
// or incomplete directory is refused naming the file.
#include "certnav/analysis/run_record.hpp"
#include "certnav/analysis/run_trace.hpp"
#include "certnav/analysis/trajectory_export.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"
#include "certnav/lib/prepared_scene.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/lib/timed_path.hpp"
#include "certnav/sim/run_outputs.hpp"
#include "certnav/sim/simulation.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <memory>

namespace certnav {
namespace {

namespace fs = std::filesystem;

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

double decimal(const std::string& text) { return std::strtod(text.c_str(), nullptr); }

class ExportOfARun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<test::TempDir>();
    // (through the scene reader, so every parameter has its default as in a scene file)
    const nlohmann::json scene = nlohmann::json::parse(R"({
      "name": "head-on", "workspace": {"min": [-10, -10], "max": [10, 10]},
      "robots": [{"radius_m": 0.3, "start": [-3, 0], "goal": [3, 0]}, {"radius_m": 0.3, "start": [3, 0], "goal": [-3, 0]}],
      "parameters": {"disturbance": {"model": "none"}, "executive": {"timeout_s": 150}}})");
    Scene s = scene_from_json(scene, "(test)");
    const PreparedScene prepared = prepare_scene(std::move(s));
    SimulationOptions options;
    options.method = Method::kHybrid;
    const SimulationResult result = simulate(prepared, options);
    RunDescription run;
    run.method = Method::kHybrid;
    run.planner = PlannerChoice::kEst;
    run.seed = options.seed;
    run.cover = &prepared.cover;
    run.cover_certificate = &prepared.cover_certificate;
    write_run_outputs(run_dir(), prepared.scene, prepared.world, result, run);
  }
  static void TearDownTestSuite() { dir_.reset(); }
  static fs::path run_dir() { return *dir_ / "run"; }
  static RunTrace trace() { return read_trace(run_files::trace_in(run_dir()), 2); }

  // A copy of the run to damage.
  static fs::path copy_of_run(const test::TempDir& into) {
    fs::copy(run_dir(), into / "copy", fs::copy_options::recursive);
    return into / "copy";
  }

  static std::unique_ptr<test::TempDir> dir_;
};
std::unique_ptr<test::TempDir> ExportOfARun::dir_;

TEST_F(ExportOfARun, EveryTraceRowIsExportedBitForBit) {
  const RunExport run = read_run_export(run_dir());
  const RunTrace t = trace();
  EXPECT_EQ(run.method, "hybrid");
  EXPECT_EQ(run.scene, "head-on");
  ASSERT_EQ(run.robots.size(), 2U);
  for (const RobotTrajectory& r : run.robots) {
    const auto i = static_cast<std::size_t>(r.robot);
    ASSERT_EQ(r.samples.t.size(), t.t.size());
    for (std::size_t k = 0; k < t.t.size(); ++k) {
      ASSERT_EQ(r.rows[k], k);
      ASSERT_EQ(bits(r.samples.t[k]), bits(t.t[k]));
      ASSERT_EQ(bits(r.samples.x[k]), bits(t.x[k][i].x()));
      ASSERT_EQ(bits(r.samples.y[k]), bits(t.x[k][i].y()));
      ASSERT_EQ(bits(r.samples.vx[k]), bits(t.v[k][i].x()));
      ASSERT_EQ(bits(r.samples.vy[k]), bits(t.v[k][i].y()));
      if (std::hypot(t.v[k][i].x(), t.v[k][i].y()) > kHeadingAtRest_m_s) {
        ASSERT_EQ(r.samples.yaw[k], std::atan2(t.v[k][i].y(), t.v[k][i].x()));
      }
    }
  }
}

TEST_F(ExportOfARun, EachEscapeIsThePathTimedAsTheRunTimedIt) {
  const RunExport run = read_run_export(run_dir(), {{}, 1, 0.01, {}});
  const RunTrace t = trace();
  const nlohmann::json summary = parse_json_file((run_dir() / run_files::kSummary).string());
  ASSERT_GE(run.escapes.size(), 1U) << "no escape: the test would show little";
  ASSERT_EQ(run.escapes.size(), summary["escapes"].get<std::size_t>());
  const std::vector<MonitorEvent> events = read_events(run_dir() / run_files::kEvents);
  const double rho = summary["rho_m"].get<double>();
  for (const ExecutedEscape& e : run.escapes) {
    ASSERT_GE(e.first_row, 1U);
    const std::size_t call = e.first_row - 1;
    EXPECT_EQ(e.start_s, t.t[call]);
    EXPECT_NEAR(e.end_s, e.start_s + e.duration_s + 1.0, 1e-12);
    EXPECT_NEAR(t.t[e.last_row], e.end_s, 1e-9 * (1.0 + e.end_s));  // the escape's rows end at t_end
    EXPECT_TRUE(has_event(events, EventType::kEscapeEnd, t.t[e.last_row]));
    // The timed path of the certificate's vertices, as the run builds it (escape_motion: TimedPath).
    std::vector<std::vector<Vec2>> path(e.robots.front().vertices.size());
    ASSERT_EQ(e.robots.size(), e.moved.size());
    for (const EscapeRobotPath& p : e.robots) {
      for (std::size_t k = 0; k < p.vertices.size(); ++k)
        path[k].emplace_back(decimal(p.vertices[k].x), decimal(p.vertices[k].y));
    }
    const TimedPath timed(path, e.path_speed_m_s);
    EXPECT_EQ(e.duration_s, timed.duration_s());
    for (std::size_t m = 0; m < e.robots.size(); ++m) {
      const EscapeRobotPath& p = e.robots[m];
      const auto i = static_cast<std::size_t>(p.robot);
      const TrajectorySamples& ref = p.reference;
      // It starts where the trace has the robot at the call, and ends at the path's last vertex.
      EXPECT_EQ(ref.t.front(), e.start_s);
      EXPECT_EQ(ref.x.front(), t.x[call][i].x());
      EXPECT_EQ(ref.y.front(), t.x[call][i].y());
      EXPECT_EQ(ref.t.back(), e.start_s + e.duration_s);
      EXPECT_EQ(ref.x.back(), decimal(p.vertices.back().x));
      EXPECT_EQ(ref.y.back(), decimal(p.vertices.back().y));
      EXPECT_EQ(ref.vx.back(), 0.0);
      EXPECT_EQ(p.vertices.back().t, e.start_s + e.duration_s);
      for (std::size_t k = 0; k + 1 < ref.t.size(); ++k) {
        const PpcReference r = timed.at(m, ref.t[k] - e.start_s);
        ASSERT_EQ(ref.x[k], r.position.x());
        ASSERT_EQ(ref.vy[k], r.velocity.y());
      }
      // The run tracked this reference: every escape row is inside the funnel around it.
      for (std::size_t row = e.first_row; row <= e.last_row; ++row) {
        const Vec2 error = t.x[row][i] - timed.at(m, t.t[row] - e.start_s).position;
        ASSERT_LT(std::max(std::fabs(error.x()), std::fabs(error.y())), rho) << "row " << row;
      }
    }
  }
}

TEST_F(ExportOfARun, KeepsEveryKthRowAndTheLastAndOnlyTheChosenRobots) {
  const RunTrace t = trace();
  const RunExport run = read_run_export(run_dir(), {{1}, 7, 0.05, {}});
  ASSERT_EQ(run.robots.size(), 1U);
  EXPECT_EQ(run.robots[0].robot, 1);
  EXPECT_EQ(run.robot_count, 2U);
  const std::vector<std::size_t>& rows = run.robots[0].rows;
  for (std::size_t k = 0; k + 1 < rows.size(); ++k) EXPECT_EQ(rows[k], 7 * k);
  EXPECT_EQ(rows.back(), t.t.size() - 1);
  EXPECT_EQ(rows.size(), (t.t.size() - 1) / 7 + 1 + ((t.t.size() - 1) % 7 == 0 ? 0 : 1));
  const RunExport all = read_run_export(run_dir());
  ASSERT_EQ(run.escapes.size(), all.escapes.size());  // every escape listed, with robot 1's paths only
  for (const ExecutedEscape& e : run.escapes) {
    for (const EscapeRobotPath& p : e.robots) EXPECT_EQ(p.robot, 1);
  }
}

TEST_F(ExportOfARun, ResampledItHasASampleAtEveryKOverTheRateAndTheLastRow) {
  const RunTrace t = trace();
  const double rate = 10.0;
  const RunExport run = read_run_export(run_dir(), {{}, 1, 0.05, rate});
  const std::size_t last = t.t.size() - 1;
  const double end = t.t[last];
  ASSERT_GT(end, 1.0);
  const auto grid = static_cast<std::size_t>(std::floor(end * rate)) + 1;  // k / rate <= end
  const bool end_on_grid = static_cast<double>(grid - 1) / rate == end;
  for (const RobotTrajectory& r : run.robots) {
    const auto i = static_cast<std::size_t>(r.robot);
    const TrajectorySamples& s = r.samples;
    ASSERT_EQ(s.t.size(), end_on_grid ? grid : grid + 1);
    for (std::size_t k = 0; k + 1 < s.t.size(); ++k) ASSERT_EQ(s.t[k], static_cast<double>(k) / rate);
    EXPECT_EQ(s.t.back(), end);
    EXPECT_EQ(r.rows.back(), last);
    // At a row's time, the row itself (row 0, and the last row), bit for bit.
    EXPECT_EQ(bits(s.x.front()), bits(t.x[0][i].x()));
    EXPECT_EQ(bits(s.x.back()), bits(t.x[last][i].x()));
    EXPECT_EQ(bits(s.vy.back()), bits(t.v[last][i].y()));
    for (std::size_t k = 1; k + 1 < s.t.size(); ++k) {
      // Between the rows a = b - 1 and b (rows[k] = b), the cubic matching x and v at both, written about
      // the chord: x = chord + h tau (1 - tau) ((1 - tau) (v_a - m) - tau (v_b - m)), m the secant.
      const std::size_t b = r.rows[k];
      ASSERT_GE(b, 1U);
      if (s.t[k] == t.t[b]) {  // (a sample at a row's time is the row)
        ASSERT_EQ(bits(s.x[k]), bits(t.x[b][i].x()));
        continue;
      }
      ASSERT_LT(t.t[b - 1], s.t[k]);
      ASSERT_LT(s.t[k], t.t[b]);
      const double h = t.t[b] - t.t[b - 1];
      const double tau = (s.t[k] - t.t[b - 1]) / h;
      const Vec2 m = (t.x[b][i] - t.x[b - 1][i]) / h;
      const Vec2 da = t.v[b - 1][i] - m, db = t.v[b][i] - m;
      const Vec2 x = (1 - tau) * t.x[b - 1][i] + tau * t.x[b][i] + h * tau * (1 - tau) * ((1 - tau) * da - tau * db);
      const Vec2 v = m + (1 - tau) * (1 - 3 * tau) * da - tau * (2 - 3 * tau) * db;
      ASSERT_NEAR(s.x[k], x.x(), 1e-9) << k;
      ASSERT_NEAR(s.y[k], x.y(), 1e-9) << k;
      ASSERT_NEAR(s.vx[k], v.x(), 1e-6) << k;
      ASSERT_NEAR(s.vy[k], v.y(), 1e-6) << k;
    }
  }
  // A sample inside an escape step belongs to that escape's rows; the escapes are the same.
  const RunExport rows = read_run_export(run_dir());
  ASSERT_EQ(run.escapes.size(), rows.escapes.size());
  EXPECT_EQ(run.escapes.at(0).first_row, rows.escapes.at(0).first_row);
}

TEST_F(ExportOfARun, ResampledTwiceTheRateGivesEveryOtherSampleTheSame) {
  // (the interpolant depends on the two rows around a sample only, not on the rate)
  const RunExport slow = read_run_export(run_dir(), {{0}, 1, 0.05, 5.0});
  const RunExport fast = read_run_export(run_dir(), {{0}, 1, 0.05, 10.0});
  const TrajectorySamples &a = slow.robots[0].samples, &b = fast.robots[0].samples;
  for (std::size_t k = 0; k + 1 < a.t.size(); ++k) {
    ASSERT_EQ(a.t[k], b.t[2 * k]);
    ASSERT_EQ(bits(a.x[k]), bits(b.x[2 * k]));
    ASSERT_EQ(bits(a.vy[k]), bits(b.vy[2 * k]));
    ASSERT_EQ(bits(a.yaw[k]), bits(b.yaw[2 * k]));
  }
}

TEST(ExportRate, NavMsgsYamlIsResampledAtTenHzByDefaultCsvAndJsonKeepEveryRow) {
  EXPECT_EQ(default_rate_hz(ExportFormat::kYaml), 10.0);
  EXPECT_EQ(default_rate_hz(ExportFormat::kCsv), std::nullopt);
  EXPECT_EQ(default_rate_hz(ExportFormat::kJson), std::nullopt);
  // A rate given is the rate; rows asked for (--every, --full-resolution) are rows.
  EXPECT_EQ(export_rate_hz(ExportFormat::kYaml, std::nullopt, false), 10.0);
  EXPECT_EQ(export_rate_hz(ExportFormat::kYaml, std::nullopt, true), std::nullopt);
  EXPECT_EQ(export_rate_hz(ExportFormat::kCsv, 2.0, false), 2.0);
  EXPECT_EQ(export_rate_hz(ExportFormat::kJson, std::nullopt, false), std::nullopt);
}

// The InputError's message, or "" when none was thrown.
std::string refusal(const fs::path& dir, const ExportOptions& options = {}) {
  try {
    (void)read_run_export(dir, options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST_F(ExportOfARun, RefusesWhatIsNotAWholeRunNamingTheFile) {
  test::TempDir scratch;
  EXPECT_NE(refusal(scratch / "nothing").find("nothing"), std::string::npos);
  EXPECT_NE(refusal(run_dir(), {{2}, 1, 0.05, {}}).find("scene.resolved.json"), std::string::npos);
  for (const double rate : {0.0, -1.0, std::nan("")})
    EXPECT_NE(refusal(run_dir(), {{}, 1, 0.05, rate}).find("--rate"), std::string::npos) << rate;
  {
    const fs::path copy = copy_of_run(scratch);
    fs::remove(copy / run_files::kManifest);
    EXPECT_NE(refusal(copy).find("manifest.json"), std::string::npos);
    fs::remove_all(copy);
  }
  {
    const fs::path copy = copy_of_run(scratch);
    const fs::path file = copy / run_files::kTrace;
    const auto size = fs::file_size(file);
    fs::resize_file(file, size / 2);  // a truncated gzip stream
    EXPECT_NE(refusal(copy).find("trace.csv.gz"), std::string::npos);
    fs::remove_all(copy);
  }
  {
    const fs::path copy = copy_of_run(scratch);
    const std::string executed = read_run_export(run_dir()).escapes.at(0).certificate;
    fs::remove(copy / executed);
    EXPECT_NE(refusal(copy).find(executed), std::string::npos);
    fs::remove_all(copy);
  }
  {
    const fs::path copy = copy_of_run(scratch);
    std::ofstream(copy / run_files::kSummary) << "{\"scene\": 1}";
    EXPECT_NE(refusal(copy).find("summary.json"), std::string::npos);
  }
}

}  // namespace
}  // namespace certnav
