// What the report page (reports/include/certnav/reports/report.hpp, `write_report` in-process) says of a
// genuine hybrid run of Scene 1: one self-contained file that fetches nothing; the run's status and
// every one of its check's verdicts, in the page-level verdict and in the check table; every certificate
// file the run wrote, executed or not. A run whose claim fails the check (a clearance forged in the
// summary, the manifest rehashed) turns the page's verdict red naming that claim, and a run without its
// trace says it was not checked. Each robot's arrival time, the makespan and the flowtime are in the run's
// tables, and the timeline figure (the clearance over time) marks the makespan. (tests/cli/report_command_test.cpp
// covers the command: the figures in a browser, benches, falsifications, a deadlocked run's banner.)
#include "certnav/reports/report.hpp"

#include "certnav/analysis/run_check.hpp"
#include "certnav/analysis/run_record.hpp"
#include "certnav/analysis/run_summary.hpp"
#include "test_utilities/genuine_runs.hpp"
#include "test_utilities/temp_dir.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace certnav {
namespace {

namespace fs = std::filesystem;
using test::read_text;

class Report : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<test::TempDir>();
    // Seed 3: a run whose escapes include a concurrent one, whose parts are certified and not run (with
    // the portfolio's stall prediction, seed 1's escapes run one robot at a time).
    test::make_run(run_dir(), Method::kHybrid, std::nullopt, 3);
    write_report({run_dir()}, *dir_ / "report");
    page_ = std::make_unique<std::string>(read_text(*dir_ / "report/index.html"));
  }
  static void TearDownTestSuite() {
    page_.reset();
    dir_.reset();
  }
  static fs::path run_dir() { return *dir_ / "run"; }
  static const std::string& page() { return *page_; }
  // The page of a damaged copy of the run: `edit` applied to the copy, then the report written.
  static std::string page_of_copy(const std::function<void(const fs::path&)>& edit) {
    test::TempDir scratch;
    const fs::path copy = test::copy_run(run_dir(), scratch / "run");
    edit(copy);
    write_report({copy}, scratch / "report");
    return read_text(scratch / "report/index.html");
  }

  static std::unique_ptr<test::TempDir> dir_;
  static std::unique_ptr<std::string> page_;
};
std::unique_ptr<test::TempDir> Report::dir_;
std::unique_ptr<std::string> Report::page_;

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t count = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++count;
  return count;
}

// The values of every ` NAME="..."` attribute of a page (a scan: the figures' data URIs are megabytes long).
std::vector<std::string> attribute_values(const std::string& page, const std::string& name) {
  std::vector<std::string> values;
  const std::string opening = " " + name + "=\"";
  for (auto at = page.find(opening); at != std::string::npos; at = page.find(opening, at + 1)) {
    const auto begin = at + opening.size();
    values.push_back(page.substr(begin, page.find('"', begin) - begin));
  }
  return values;
}

TEST_F(Report, ThePageIsOneFileThatFetchesNothing) {
  ASSERT_FALSE(page().empty());
  // Nothing over the network, anywhere in the page (the figures are base64 inside it).
  EXPECT_EQ(page().find("http://"), std::string::npos);
  EXPECT_EQ(page().find("https://"), std::string::npos);
  EXPECT_EQ(page().find("<link"), std::string::npos);
  EXPECT_EQ(page().find("url("), std::string::npos);
  EXPECT_EQ(page().find("<script src"), std::string::npos);
  // Every src is a data URI; the only hrefs are links to the same figures as files beside the page.
  const std::vector<std::string> sources = attribute_values(page(), "src");
  EXPECT_GE(sources.size(), 3U);  // (the scene, V(t), the clearance, the funnel)
  for (const std::string& source : sources) {
    EXPECT_EQ(source.rfind("data:image/svg+xml;base64,", 0), 0U) << source.substr(0, 80);
  }
  for (const std::string& target : attribute_values(page(), "href")) {
    EXPECT_EQ(target.rfind("figures/", 0), 0U) << target;
    EXPECT_TRUE(fs::exists(*dir_ / "report" / target)) << target;
  }
}

TEST_F(Report, ThePageNamesTheRunsStatusAndEveryVerdictOfItsCheck) {
  const RunCheckReport check = check_run(run_dir());
  ASSERT_TRUE(check.passed());
  const std::string line = "run " + run_dir().lexically_normal().string() + ": status success; every one of " +
                           std::to_string(check.verdicts.size()) + " claims recomputed and holds";
  EXPECT_NE(page().find(line), std::string::npos) << line;
  EXPECT_NE(page().find(R"(<div class="verdict ok" id="verdict">)"), std::string::npos);
  EXPECT_NE(page().find(R"(<span class="badge ok">solved</span>)"), std::string::npos);
  for (const ClaimVerdict& v : check.verdicts) {
    EXPECT_NE(page().find("<tr><td>" + v.claim + R"(</td><td><span class="badge ok">holds</span></td>)"),
              std::string::npos)
        << v.claim;
  }
  EXPECT_EQ(page().find(R"(<span class="badge bad">FAILS</span>)"), std::string::npos);
}

TEST_F(Report, ThePageNamesEveryCertificateFileExecutedOrNot) {
  const RunSummary summary = read_run_summary(run_dir());
  // The portfolio certifies paths it does not run (the parts of a concurrent escape), and they are listed.
  ASSERT_GT(summary.certificates.size(), summary.executed_calls().size());
  for (const std::string& file : summary.certificates) {
    EXPECT_EQ(occurrences(page(), "<tr><td>" + file + "</td>"), 1U) << file;
  }
  EXPECT_EQ(page().find("No escape was planned."), std::string::npos);
  // An "executed" column says which of them ran: as many "yes" as the run has executed calls with a
  // certificate; and a witness names what its margin is to, never "other -1".
  EXPECT_NE(page().find("<th>executed</th>"), std::string::npos);
  std::size_t ran = 0;
  for (const PlannerCallRecord* call : summary.executed_calls()) ran += call->certificate ? 1U : 0U;
  EXPECT_EQ(occurrences(page(), "</td><td>yes</td><td>"), ran);
  const std::size_t table = page().find("<h3>Certificates</h3>");
  ASSERT_NE(table, std::string::npos);
  const std::string certificates = page().substr(table, page().find("</table>", table) - table);
  EXPECT_EQ(certificates.find("other"), std::string::npos) << certificates;
  EXPECT_NE(certificates.find(" (robot "), std::string::npos) << certificates;
}

TEST_F(Report, ARunWhoseCheckFailsTurnsThePageVerdictRedNamingTheClaim) {
  const std::string page = page_of_copy([](const fs::path& copy) {
    nlohmann::json summary = test::read_json(copy / run_files::kSummary);
    summary["min_clearance_obstacle_m"] = 0.05;  // more clearance than the run had
    test::write_json(copy / run_files::kSummary, summary);
    test::rehash_outputs(copy);  // (so that the digests hold: the recomputation catches it)
  });
  EXPECT_NE(page.find(R"(<div class="verdict bad" id="verdict">)"), std::string::npos);
  EXPECT_NE(page.find("NOT everything holds or was checked"), std::string::npos);
  EXPECT_NE(page.find("status success; claims that FAIL: summary.min_clearance_obstacle_m"), std::string::npos);
  EXPECT_NE(page.find(R"(<tr><td>summary.min_clearance_obstacle_m</td><td><span class="badge bad">FAILS</span></td>)"),
            std::string::npos);
  EXPECT_NE(page.find(R"(<tr><td>manifest.outputs</td><td><span class="badge ok">holds</span></td>)"),
            std::string::npos);
  EXPECT_NE(page.find(R"(<span class="badge bad">certnav check: a claim FAILS or is not checked</span>)"),
            std::string::npos);
  EXPECT_EQ(page.find("every run succeeded"), std::string::npos);
}

TEST_F(Report, ARunWithoutItsTraceSaysItWasNotChecked) {
  const std::string page = page_of_copy([](const fs::path& copy) { fs::remove(copy / run_files::kTrace); });
  EXPECT_NE(page.find(R"(<div class="verdict bad" id="verdict">)"), std::string::npos);
  EXPECT_NE(page.find("its trace is not in the directory, so it was not checked"), std::string::npos);
  EXPECT_NE(page.find("trace not kept: offline check not re-run"), std::string::npos);
  EXPECT_EQ(page.find("Offline check (certnav check)"), std::string::npos);  // no verdict table without a check
}

TEST_F(Report, TheTablesHaveEachRobotsArrivalTheMakespanAndTheFlowtime) {
  const RunSummary summary = read_run_summary(run_dir());
  ASSERT_TRUE(summary.makespan_s && summary.flowtime_s);
  EXPECT_NE(page().find(fmt::format("<th>makespan</th><td>{:.3f} s</td><th>flowtime</th><td>{:.3f} s</td>",
                                    *summary.makespan_s, *summary.flowtime_s)),
            std::string::npos);
  EXPECT_NE(page().find("<th>robot</th><th>arrival [s]</th>"), std::string::npos);
  for (std::size_t i = 0; i < summary.robots.size(); ++i) {
    ASSERT_TRUE(summary.robots[i].arrival_t_s);
    EXPECT_NE(page().find(fmt::format("<tr><td>{}</td><td>{:.3f} s</td><td>{:.4g} m</td><td>yes</td></tr>", i,
                                      *summary.robots[i].arrival_t_s, summary.robots[i].radius_m)),
              std::string::npos)
        << "robot " << i;
  }
}

// The figure of the clearance over time: its file, in the report written at `report`.
std::string timeline_figure(const fs::path& report) {
  for (const auto& entry : fs::directory_iterator(report / "figures")) {
    if (entry.path().filename().string().ends_with("-clearance.svg")) return read_text(entry.path());
  }
  return {};
}

TEST_F(Report, TheTimelineMarksTheMakespanOnlyWhenTheRunHasOne) {
  const std::string figure = timeline_figure(*dir_ / "report");
  ASSERT_FALSE(figure.empty());
  EXPECT_NE(figure.find("makespan"), std::string::npos);
  EXPECT_NE(page().find("dashed, in each robot's colour and numbered: its arrival"), std::string::npos);
  // The same run claiming no makespan (check refuses it, but the figure draws what the summary says).
  test::TempDir scratch;
  const fs::path copy = test::copy_run(run_dir(), scratch / "run");
  nlohmann::json summary = test::read_json(copy / run_files::kSummary);
  summary["makespan_s"] = nullptr;
  test::write_json(copy / run_files::kSummary, summary);
  write_report({copy}, scratch / "report");
  const std::string without = timeline_figure(scratch / "report");
  ASSERT_FALSE(without.empty());
  EXPECT_EQ(without.find("makespan"), std::string::npos);
}

}  // namespace
}  // namespace certnav
