// `certnav check` against a reviewer who edits a genuine run: every class of edit must fail with a
// verdict that names the claim it breaks — even when the editor also recomputes the manifest's digests
// (they only catch careless edits; the recomputation catches the rest) — and the untouched run passes.
#include "certnav/lib/file_digest.hpp"
#include "test_utilities/run_certnav.hpp"
#include "test_utilities/temp_dir.hpp"
#include "test_utilities/trace_text.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include <fstream>
#include <functional>
#include <sstream>

namespace certnav {
namespace {

namespace fs = std::filesystem;
using test::read_text;
using test::run_certnav;
using test::TempDir;

void write_text(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }
nlohmann::json read_json(const fs::path& path) { return nlohmann::json::parse(read_text(path)); }
void write_json(const fs::path& path, const nlohmann::json& j) { write_text(path, j.dump(2) + "\n"); }

// (trace.csv.gz decompressed and compressed again, as a forger would)
std::vector<std::string> lines_of(const fs::path& path) { return test::text_lines(path); }
void write_lines(const fs::path& path, const std::vector<std::string>& lines) { test::write_text_lines(path, lines); }
std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> cells;
  std::istringstream in(line);
  for (std::string c; std::getline(in, c, ',');) cells.push_back(c);
  return cells;
}
std::string join(const std::vector<std::string>& cells) {
  std::string s;
  for (std::size_t k = 0; k < cells.size(); ++k) s += (k ? "," : "") + cells[k];
  return s;
}

std::string fmt_shift(const std::string& cell, double by) {
  std::ostringstream out;
  out.precision(17);
  out << std::stod(cell) + by;
  return out.str();
}

// A forger's last step: the manifest's digests made to match the edited files.
void rehash(const fs::path& dir) {
  nlohmann::json m = read_json(dir / "manifest.json");
  nlohmann::json outputs = nlohmann::json::object();
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const std::string name = fs::relative(entry.path(), dir).generic_string();
    if (entry.is_regular_file() && name != "manifest.json") outputs[name] = *file_sha256(entry.path());
  }
  m["outputs"] = outputs;
  write_json(dir / "manifest.json", m);
}

void set_trace_rows(const fs::path& dir) {
  nlohmann::json s = read_json(dir / "summary.json");
  s["trace"]["rows"] = lines_of(dir / "trace.csv.gz").size() - 1;
  write_json(dir / "summary.json", s);
}

class CheckTamper : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    genuine_ = new TempDir;
    for (const auto& [seed, name] : {std::pair{"3", "run"}, std::pair{"4", "other"}}) {
      const auto r = run_certnav({"--quiet", "simulate", "--parameter-defaults", "2",
                                  std::string(CERTNAV_SCENES_DIR) + "/scene1.json", "--robots", "8", "--method",
                                  "hybrid", "--seed", seed, "--out", (genuine_->path() / name).string()});
      ASSERT_EQ(r.exit_code, 0) << r.output;
    }
  }
  static void TearDownTestSuite() { delete genuine_; }

  // A copy of the genuine run with `edit` applied and the manifest rehashed; check must exit 1 with
  // one of `claims` failing.
  void expect_caught(const std::function<void(const fs::path&)>& edit, const std::vector<std::string>& claims) {
    TempDir copy;
    const fs::path dir = copy.path() / "run";
    fs::copy(genuine_->path() / "run", dir, fs::copy_options::recursive);
    edit(dir);
    rehash(dir);
    // (the proof only where a claim of the trajectory is expected to fail: it costs ~100× the run, and the
    // other claims are what these edits are aimed at)
    const bool prove = std::find(claims.begin(), claims.end(), "closed_loop.solution") != claims.end();
    const auto r = prove ? run_certnav({"check", dir.string()}) : run_certnav({"check", "--skip-proof", dir.string()});
    EXPECT_EQ(r.exit_code, 1) << r.output;
    bool named = false;
    std::istringstream out(r.output);
    for (std::string line; std::getline(out, line);) {
      for (const auto& claim : claims)
        named = named || (line.rfind(claim + " ", 0) == 0 && line.find("FAILS") != std::string::npos);
    }
    EXPECT_TRUE(named) << "none of the expected claims failed:\n" << r.output;
  }
  static fs::path other() { return genuine_->path() / "other"; }

  static TempDir* genuine_;
};
TempDir* CheckTamper::genuine_ = nullptr;

TEST_F(CheckTamper, TheUntouchedRunPasses) {
  const auto r = run_certnav({"check", (genuine_->path() / "run").string()});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("every claim holds"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("FAILS"), std::string::npos) << r.output;
}

TEST_F(CheckTamper, AForgedCertificate) {
  expect_caught(
      [](const fs::path& dir) {
        nlohmann::json c = read_json(dir / "certificates/escape-000.json");
        c["tau_m"] = "0";  // (the certificate's numbers are decimal strings that round-trip exactly)
        c["rho_m"] = "0";
        write_json(dir / "certificates/escape-000.json", c);
      },
      {"escape 0", "certificate certificates/escape-000.json", "certificates.rechecked"});
}

// The certificate file of the first executed planner call of a run directory.
std::string executed_certificate(const fs::path& dir) {
  const nlohmann::json summary = read_json(dir / "summary.json");
  for (const auto& call : summary["planner_calls"]) {
    if (call["executed"].get<bool>()) return call["certificate"].get<std::string>();
  }
  return {};
}

TEST_F(CheckTamper, ACertificateFromAnotherRunOfTheSameScene) {
  // escape-000 is the first certified plan (executed, or a part of a concurrent escape): valid on its
  // own, but of the other run's positions.
  expect_caught(
      [](const fs::path& dir) {
        fs::copy_file(other() / "certificates/escape-000.json", dir / "certificates/escape-000.json",
                      fs::copy_options::overwrite_existing);
      },
      {"certificates.tied"});
}

TEST_F(CheckTamper, TheExecutedCertificateFromAnotherRunOfTheSameScene) {
  ASSERT_FALSE(executed_certificate(genuine_->path() / "run").empty());
  expect_caught(
      [](const fs::path& dir) {
        fs::copy_file(other() / executed_certificate(other()), dir / executed_certificate(dir),
                      fs::copy_options::overwrite_existing);
      },
      {"escape 0", "certificates.tied"});
}

TEST_F(CheckTamper, TwoPlannerCallsNamingOneCertificate) {
  // The second call made to name the first's certificate (same time and robots where both are parts of
  // one concurrent escape): the summary's second certificate is then named by no call.
  expect_caught(
      [](const fs::path& dir) {
        nlohmann::json s = read_json(dir / "summary.json");
        std::vector<nlohmann::json*> named;
        for (auto& call : s["planner_calls"]) {
          if (call["certificate"].is_string()) named.push_back(&call);
        }
        ASSERT_GE(named.size(), 2U);
        (*named[1])["certificate"] = (*named[0])["certificate"];
        (*named[1])["robots"] = (*named[0])["robots"];
        (*named[1])["t"] = (*named[0])["t"];
        write_json(dir / "summary.json", s);
      },
      {"certificates.tied"});
}

TEST_F(CheckTamper, ACertificateThatDidNotRunMovedToAnotherTime) {
  // A certificate that never ran (a part of a concurrent escape, or rejected) is still of the robots where
  // they stood at its call: its call moved to another row's time no longer matches (robots elsewhere).
  expect_caught(
      [](const fs::path& dir) {
        nlohmann::json s = read_json(dir / "summary.json");
        const auto lines = lines_of(dir / "trace.csv.gz");
        for (auto& call : s["planner_calls"]) {
          if (call["executed"].get<bool>() || !call["certificate"].is_string()) continue;
          call["t"] = std::stod(cells_of(lines[lines.size() / 3])[0]);
          break;
        }
        write_json(dir / "summary.json", s);
      },
      {"certificates.tied"});
}

TEST_F(CheckTamper, ARobotJumpsThroughAnObstacleAndBack) {
  expect_caught(
      [](const fs::path& dir) {
        auto lines = lines_of(dir / "trace.csv.gz");
        auto cells = cells_of(lines[200]);
        cells[2] = "0";  // robot 0 at the central obstacle's centre for one row
        cells[3] = "0";
        lines[200] = join(cells);
        write_lines(dir / "trace.csv.gz", lines);
      },
      {"closed_loop.solution", "safety.obstacles"});
}

TEST_F(CheckTamper, ATraceWithEvery200thRowKept) {
  expect_caught(
      [](const fs::path& dir) {
        const auto lines = lines_of(dir / "trace.csv.gz");
        std::vector<std::string> kept{lines[0]};
        for (std::size_t k = 1; k < lines.size(); ++k) {
          if ((k - 1) % 200 == 0 || k + 1 == lines.size()) kept.push_back(lines[k]);
        }
        write_lines(dir / "trace.csv.gz", kept);
        set_trace_rows(dir);
      },
      {"closed_loop.solution", "safety.steps", "escape 0"});
}

TEST_F(CheckTamper, AShiftedStart) {
  expect_caught(
      [](const fs::path& dir) {
        auto lines = lines_of(dir / "trace.csv.gz");
        for (std::size_t k = 1; k < lines.size(); ++k) {
          auto cells = cells_of(lines[k]);
          cells[2] = fmt_shift(cells[2], 0.01);
          lines[k] = join(cells);
        }
        write_lines(dir / "trace.csv.gz", lines);
      },
      {"trace.start"});
}

TEST_F(CheckTamper, ForgedVelocities) {
  expect_caught(
      [](const fs::path& dir) {
        auto lines = lines_of(dir / "trace.csv.gz");
        for (std::size_t k = 100; k < 150; ++k) {
          auto cells = cells_of(lines[k]);
          cells[4] = fmt_shift(cells[4], 0.01);  // vx0 off by 1 cm/s (DESIGN §4: about 3 mm/s and more are caught)
          lines[k] = join(cells);
        }
        write_lines(dir / "trace.csv.gz", lines);
      },
      {"closed_loop.solution"});
}

TEST_F(CheckTamper, ATruncatedTrace) {
  expect_caught(
      [](const fs::path& dir) {
        auto lines = lines_of(dir / "trace.csv.gz");
        lines.resize(lines.size() * 2 / 3);
        write_lines(dir / "trace.csv.gz", lines);
        set_trace_rows(dir);
      },
      {"status", "escapes.executed"});
}

TEST_F(CheckTamper, DeletedCertificatesAndPlannerCalls) {
  expect_caught(
      [](const fs::path& dir) {
        fs::remove_all(dir / "certificates");
        nlohmann::json s = read_json(dir / "summary.json");
        s["certificates"] = nlohmann::json::array();
        s["planner_calls"] = nlohmann::json::array();
        s["escapes"] = 0;
        write_json(dir / "summary.json", s);
      },
      {"escapes.executed", "certificates.rechecked"});
}

TEST_F(CheckTamper, AGarbagePhase) {
  expect_caught(
      [](const fs::path& dir) {
        auto lines = lines_of(dir / "trace.csv.gz");
        auto cells = cells_of(lines[300]);
        cells[1] = "banana";
        lines[300] = join(cells);
        write_lines(dir / "trace.csv.gz", lines);
      },
      {"trace.phases"});
}

TEST_F(CheckTamper, AClaimedViolation) {
  expect_caught(
      [](const fs::path& dir) {
        nlohmann::json s = read_json(dir / "summary.json");
        s["disturbance_violations"] = 7;
        write_json(dir / "summary.json", s);
      },
      {"summary.disturbance_violations"});
  expect_caught(
      [](const fs::path& dir) {
        std::ofstream(dir / "events.jsonl", std::ios::app)
            << R"({"detail":"","robots":[],"size":0.1,"t":1.0,"type":"lyapunov_violation"})"
            << "\n";
      },
      {"summary.lyapunov_violations"});
  // a claimed departure from the workspace, which the trace does not bear out
  expect_caught(
      [](const fs::path& dir) {
        std::ofstream(dir / "events.jsonl", std::ios::app)
            << R"({"detail":"","robots":[0],"size":0.0,"t":1.0,"type":"left_workspace"})"
            << "\n";
      },
      {"workspace"});
}

// An escape's end is its event's: without it, an escape that ran its whole path (and not into the run's
// timeout) is not an executed escape.
TEST_F(CheckTamper, AnEscapeEndEventRemoved) {
  expect_caught(
      [](const fs::path& dir) {
        std::vector<std::string> kept;
        std::istringstream in(read_text(dir / "events.jsonl"));
        for (std::string line; std::getline(in, line);) {
          if (line.find(R"("type":"escape_end")") == std::string::npos) kept.push_back(line);
        }
        write_lines(dir / "events.jsonl", kept);
      },
      {"escape 0", "escape 1"});
}

TEST_F(CheckTamper, AClaimedUnsafeOrFailedStatus) {
  for (const char* status : {"unsafe", "integrator_failure", "deadlock"}) {
    expect_caught(
        [&](const fs::path& dir) {
          nlohmann::json s = read_json(dir / "summary.json");
          s["status"] = status;
          write_json(dir / "summary.json", s);
        },
        {"status"});
  }
}

TEST_F(CheckTamper, AnEditedObstacleInTheResolvedScene) {
  expect_caught(
      [](const fs::path& dir) {
        nlohmann::json scene = read_json(dir / "scene.resolved.json");
        scene["obstacles"]["circles"][0]["radius_m"] = 0.5;  // the central pillar shrinks
        write_json(dir / "scene.resolved.json", scene);
      },
      {"inputs.resolved_scene"});
}

TEST_F(CheckTamper, TheTraceOfAnotherSeed) {
  expect_caught(
      [](const fs::path& dir) {
        fs::copy_file(other() / "trace.csv.gz", dir / "trace.csv.gz", fs::copy_options::overwrite_existing);
        set_trace_rows(dir);
      },
      {"closed_loop.solution"});
}

TEST_F(CheckTamper, ARerunReproducesEveryByteAndAnEditedTraceDoesNot) {
  // (without the proof, which TheUntouchedRunPasses runs on the same run)
  const auto r = run_certnav({"check", "--skip-proof", "--rerun", (genuine_->path() / "run").string()});
  EXPECT_TRUE(test::holds_but_the_proof(r)) << r.output;
  EXPECT_NE(r.output.find("re-run: every one of"), std::string::npos) << r.output;
  TempDir copy;
  const fs::path dir = copy.path() / "run";
  fs::copy(genuine_->path() / "run", dir, fs::copy_options::recursive);
  fs::copy_file(other() / "trace.csv.gz", dir / "trace.csv.gz", fs::copy_options::overwrite_existing);
  const auto edited = run_certnav({"check", "--skip-proof", "--rerun", dir.string()});
  EXPECT_EQ(edited.exit_code, 1);
  EXPECT_NE(edited.output.find("re-run differs: trace.csv"), std::string::npos) << edited.output;
}

// A run written from Python reports no versions.tbb (only the command line links TBB): the re-run, from the
// command line, holds and names the versions that differ instead of failing on summary.json.
TEST_F(CheckTamper, ARerunSetsTheLibraryVersionsApart) {
  TempDir copy;
  const fs::path dir = copy.path() / "run";
  fs::copy(genuine_->path() / "run", dir, fs::copy_options::recursive);
  nlohmann::json summary = nlohmann::json::parse(read_text(dir / "summary.json"));
  ASSERT_TRUE(summary.at("versions").contains("tbb"));
  summary["versions"].erase("tbb");
  std::ofstream(dir / "summary.json") << summary.dump(2) << "\n";
  rehash(dir);
  const auto r = run_certnav({"check", "--skip-proof", "--rerun", dir.string()});
  EXPECT_TRUE(test::holds_but_the_proof(r)) << r.output;
  EXPECT_NE(r.output.find("re-run: every one of"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("library versions differ"), std::string::npos) << r.output;
}

TEST_F(CheckTamper, AnEditedByteIsCaughtByTheManifestToo) {
  TempDir copy;
  const fs::path dir = copy.path() / "run";
  fs::copy(genuine_->path() / "run", dir, fs::copy_options::recursive);
  auto lines = lines_of(dir / "events.jsonl");
  nlohmann::json first = nlohmann::json::parse(lines[0]);
  first["detail"] = "edited";  // a field nothing else recomputes
  lines[0] = first.dump();
  write_lines(dir / "events.jsonl", lines);
  const auto r = run_certnav({"check", "--skip-proof", dir.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("manifest.outputs"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace certnav

namespace certnav {
namespace {

// The summary's remaining facts, each edited alone (the manifest rehashed): each is recomputed.
TEST_F(CheckTamper, SummaryFactsEditedOneByOne) {
  const auto edit_summary = [](std::function<void(nlohmann::json&)> change) {
    return [change](const fs::path& dir) {
      nlohmann::json s = read_json(dir / "summary.json");
      change(s);
      write_json(dir / "summary.json", s);
    };
  };
  expect_caught(edit_summary([](nlohmann::json& s) { s["sim_time_s"] = s["sim_time_s"].get<double>() - 10.0; }),
                {"summary.sim_time_s"});
  expect_caught(edit_summary([](nlohmann::json& s) { s["robots"][0]["arrived"] = false; }), {"summary.robots"});
  expect_caught(edit_summary([](nlohmann::json& s) { s["robots"][1]["radius_m"] = 0.1; }), {"summary.robots"});
  expect_caught(edit_summary([](nlohmann::json& s) {
                  s["robots"][1]["arrival_t_s"] = s["robots"][1]["arrival_t_s"].get<double>() + 0.25;
                }),
                {"summary.arrival_t_s"});
  expect_caught(edit_summary([](nlohmann::json& s) { s["makespan_s"] = s["makespan_s"].get<double>() - 1.0; }),
                {"summary.makespan_s"});
  expect_caught(edit_summary([](nlohmann::json& s) { s["flowtime_s"] = s["flowtime_s"].get<double>() * 0.9; }),
                {"summary.flowtime_s"});
  expect_caught(edit_summary([](nlohmann::json& s) { s["disc_cover"]["hausdorff_bound_m"] = 1e-6; }),
                {"summary.disc_cover"});
  expect_caught(edit_summary([](nlohmann::json& s) { s["parameters"]["field"]["k_goal"] = 99.0; }),
                {"summary.parameters"});
  expect_caught(edit_summary([](nlohmann::json& s) { s["lyapunov_max_excess"] = 0.5; }),
                {"summary.lyapunov_max_excess"});
  expect_caught(edit_summary([](nlohmann::json& s) { s["min_clearance_obstacle_between_steps_m"] = 0.0; }),
                {"summary.between_steps"});
}

}  // namespace
}  // namespace certnav
