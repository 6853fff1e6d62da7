// `certnav report` end to end: a hybrid run and a bench directory become one self-contained page whose
// every figure a real browser (Debian's headless Chromium) decodes without a console error; a page
// with a damaged figure is caught by the same check; bad input is refused; a falsification directory
// gets its verdict in words, its convergence plot and its worst run's section.
#include "test_utilities/run_certnav.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>

namespace certnav {
namespace {

using test::run_certnav;
using test::shell_quote;
using test::TempDir;

using test::read_text;

// Loads the page in headless Chromium; returns the DOM after load and, separately, its stderr log.
std::pair<std::string, std::string> load_in_browser(const std::filesystem::path& page,
                                                    const std::filesystem::path& scratch) {
  const auto dom = scratch / "dom.html";
  const auto log = scratch / "chromium.log";
  const std::string command =
      "timeout 120 chromium --headless=new --no-sandbox --disable-gpu --enable-logging=stderr --v=0 "
      "--virtual-time-budget=5000 --dump-dom " +
      shell_quote("file://" + std::filesystem::absolute(page).string()) + " > " + shell_quote(dom.string()) + " 2> " +
      shell_quote(log.string());
  EXPECT_EQ(std::system(command.c_str()), 0) << command << "\n" << read_text(log);
  return {read_text(dom), read_text(log)};
}

TEST(ReportCommand, ARunAndABenchBecomeOnePageEveryFigureLoadsInChromium) {
  TempDir dir;
  const std::string scene = std::string(CERTNAV_SCENES_DIR) + "/scene1.json";
  ASSERT_EQ(run_certnav({"-q", "simulate", "--parameter-defaults", "2", scene, "--robots", "4", "--method", "hybrid",
                         "--out", (dir.path() / "run").string()})
                .exit_code,
            0);
  ASSERT_EQ(run_certnav({"-q", "bench", "--scene", "scene1", "--robots", "4", "--seeds", "2", "--jobs", "2", "--out",
                         (dir.path() / "bench").string()})
                .exit_code,
            0);
  const auto report = run_certnav({"-q", "report", (dir.path() / "run").string(), (dir.path() / "bench").string(),
                                   "--out", (dir.path() / "report").string()});
  ASSERT_EQ(report.exit_code, 0) << report.output;
  EXPECT_NE(report.output.find("6 figures"), std::string::npos) << report.output;
  for (const char* figure : {"run0-scene", "run0-lyapunov", "run0-clearance", "run0-funnel", "bench1-cactus-scene1-4",
                             "bench1-box-scene1-4"}) {
    const auto file = dir.path() / "report" / "figures" / (std::string(figure) + ".svg");
    ASSERT_TRUE(std::filesystem::exists(file)) << file;
    EXPECT_NE(read_text(file).find("<svg"), std::string::npos) << file;
  }
  const std::string page = read_text(dir.path() / "report" / "index.html");
  // Self-contained: nothing is fetched (no remote or local src/href but the figure files' links).
  EXPECT_EQ(std::regex_search(page, std::regex(R"(src="(https?:|/|\.))")), false);
  EXPECT_NE(page.find("certnav check: every claim recomputed and holds"), std::string::npos);
  EXPECT_NE(page.find("certificates/escape-000.json"), std::string::npos);
  // Every figure links to its vector file, which a browser zooms without end (a big map's labels).
  EXPECT_NE(page.find(R"(<a href="figures/run0-scene.svg"><img class="figure")"), std::string::npos);
  EXPECT_NE(page.find("run0-scene.svg</a>: open it to zoom"), std::string::npos);
  EXPECT_NE(page.find("<td>scene1</td><td>4</td><td>hybrid-est</td><td>2/2</td>"), std::string::npos);
  EXPECT_NE(page.find("<th>median makespan bound [s]</th>"), std::string::npos);  // (bench's, beside the makespan)
  // The scene figure: metre axes with a scale bar, each robot numbered at its start and its goal.
  const std::string scene_svg = read_text(dir.path() / "report" / "figures" / "run0-scene.svg");
  EXPECT_NE(scene_svg.find("x, y in metres"), std::string::npos);
  EXPECT_NE(scene_svg.find(" m; x, y in metres</text>"), std::string::npos);  // the scale bar's length
  for (const char* label : {">0</text>", ">3</text>", ">g0</text>", ">g3</text>"})
    EXPECT_NE(scene_svg.find(label), std::string::npos) << label;
  EXPECT_EQ(scene_svg.find(">g4</text>"), std::string::npos);  // only the run's 4 robots
  // The legend says what is drawn: goals are stars, drawn after (on top of) the discs where robots ended.
  EXPECT_NE(scene_svg.find("solid disc where it ended, goal star labelled gi (drawn on top)"), std::string::npos);
  EXPECT_LT(scene_svg.rfind("<circle", scene_svg.find("</g>")), scene_svg.find("Z\"/>"));
  EXPECT_NE(page.find("<h2>Glossary</h2>"), std::string::npos);
  // The funnel figure: one panel per executed escape, over the escape's own time (a 5 s escape of a
  // 470 s run is no spike on the run's axis).
  const nlohmann::json summary = nlohmann::json::parse(read_text(dir.path() / "run" / "summary.json"));
  const auto escapes = summary["escapes"].get<std::size_t>();
  ASSERT_GE(escapes, 2U);
  const std::string funnel_svg = read_text(dir.path() / "report" / "figures" / "run0-funnel.svg");
  for (std::size_t j = 0; j < escapes; ++j)
    EXPECT_NE(funnel_svg.find(">escape " + std::to_string(j) + ": t = "), std::string::npos) << j;
  EXPECT_EQ(funnel_svg.find(">escape " + std::to_string(escapes) + ": t = "), std::string::npos);
  EXPECT_NE(page.find("one panel per executed escape over its own time"), std::string::npos);
  // The bench: per configuration, a box plot per method of every run's planning and wall times, each
  // method's tick naming its runs.
  const std::string box_svg = read_text(dir.path() / "report" / "figures" / "bench1-box-scene1-4.svg");
  for (const char* text : {">total planning time per run<", ">wall time per run<", ">hybrid-est (2)<",
                           ">centralized (2)<", ">scene1, 4 robots: every run, per method<"})
    EXPECT_NE(box_svg.find(text), std::string::npos) << text;
  EXPECT_NE(page.find("Box plots per method, scene1 with 4 robots: every run of the sweep"), std::string::npos);
  // The Lyapunov figure plots the check's own numbers and says what it found.
  EXPECT_NE(page.find("with the actual disturbance, as certnav check recomputed them"), std::string::npos);
  EXPECT_NE(page.find("; it holds: 0 steps where"), std::string::npos);

  const auto [dom, log] = load_in_browser(dir.path() / "report" / "index.html", dir.path());
  EXPECT_NE(dom.find(R"(data-figures="6")"), std::string::npos) << dom.substr(0, 400);
  // The page's verdict comes first, before any section, and says what check recomputed.
  const auto verdict = dom.find(R"(id="verdict")");
  ASSERT_NE(verdict, std::string::npos) << dom.substr(0, 400);
  EXPECT_LT(verdict, dom.find("<section>"));
  EXPECT_NE(dom.find("Verdict: every claim holds, every run succeeded (runs recomputed by certnav check; experiments "
                     "from their sweeps' records)"),
            std::string::npos);
  EXPECT_NE(dom.find("claims recomputed and holds"), std::string::npos);
  // A screenshot of the page as a reader sees it (kept in the test's folder while it runs).
  const auto shot = dir.path() / "report.png";
  const std::string screenshot =
      "timeout 120 chromium --headless=new --no-sandbox --disable-gpu --hide-scrollbars --window-size=1200,1600 "
      "--screenshot=" +
      shell_quote(shot.string()) + " " + shell_quote("file://" + (dir.path() / "report" / "index.html").string()) +
      " > /dev/null 2>&1";
  EXPECT_EQ(std::system(screenshot.c_str()), 0);
  ASSERT_TRUE(std::filesystem::exists(shot));
  EXPECT_GT(std::filesystem::file_size(shot), 50000U);  // a rendered page, not a blank one
  EXPECT_NE(dom.find(R"(data-figures-broken="0")"), std::string::npos);
  EXPECT_EQ(log.find("CONSOLE"), std::string::npos) << log;
  EXPECT_EQ(log.find("Uncaught"), std::string::npos) << log;

  // The same check on a page whose first figure is damaged must fail.
  std::string damaged = page;
  const auto at = damaged.find("base64,");
  ASSERT_NE(at, std::string::npos);
  damaged.replace(at + 7, 40, std::string(40, '!'));
  std::ofstream(dir.path() / "report" / "damaged.html") << damaged;
  const auto [bad_dom, bad_log] = load_in_browser(dir.path() / "report" / "damaged.html", dir.path());
  EXPECT_NE(bad_dom.find(R"(data-figures-broken="1")"), std::string::npos);
  EXPECT_NE(bad_log.find("figure failed to load"), std::string::npos) << bad_log;
}

TEST(ReportCommand, RefusesADirectoryThatIsNeitherARunNorABench) {
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "empty");
  const auto report =
      run_certnav({"report", (dir.path() / "empty").string(), "--out", (dir.path() / "report").string()});
  EXPECT_EQ(report.exit_code, 2);
  EXPECT_NE(report.output.find("empty"), std::string::npos) << report.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "report" / "index.html"));
}

}  // namespace
}  // namespace certnav

namespace certnav {
namespace {

// A third colour: every claim holds, but a run did not reach its goals (amber, not red); and a cover beside
// it is said to be read from its approx.json, not recomputed.
TEST(ReportCommand, ThePageVerdictSaysWhenARunDidNotSucceed) {
  TempDir dir;
  const std::string scene = std::string(CERTNAV_SCENES_DIR) + "/scene1.json";
  // The field alone deadlocks on Scene 1: every claim holds, but the run did not succeed.
  ASSERT_EQ(run_certnav(
                {"-q", "simulate", scene, "--robots", "4", "--method", "field", "--out", (dir.path() / "run").string()})
                .exit_code,
            1);
  ASSERT_EQ(run_certnav({"-q", "approx", scene, "--out", (dir.path() / "cover").string()}).exit_code, 0);
  const auto report = run_certnav({"-q", "report", (dir.path() / "run").string(), (dir.path() / "cover").string(),
                                   "--out", (dir.path() / "report").string()});
  ASSERT_EQ(report.exit_code, 0) << report.output;
  const std::string page = read_text(dir.path() / "report" / "index.html");
  EXPECT_NE(page.find(R"(<div class="verdict partial" id="verdict">)"), std::string::npos) << page.substr(0, 3000);
  EXPECT_NE(page.find("Verdict: every claim holds (runs recomputed by certnav check; disc covers as approx.json "
                      "records them); 1 run(s) did not reach their goals"),
            std::string::npos)
      << page.substr(0, 3000);
  EXPECT_NE(page.find(R"(<span class="badge partial">holds; did not succeed</span>)"), std::string::npos);
  EXPECT_NE(page.find("status deadlock"), std::string::npos);
  // The Lyapunov axis follows the data (V about 1 here): no decade far below the smallest V.
  const std::string lyapunov = read_text(dir.path() / "report" / "figures" / "run0-lyapunov.svg");
  EXPECT_NE(lyapunov.find("<svg"), std::string::npos);
  EXPECT_EQ(lyapunov.find(">-12</tspan>"), std::string::npos);
  EXPECT_EQ(lyapunov.find(">-5</tspan>"), std::string::npos);
  EXPECT_EQ(page.find("NOT everything holds"), std::string::npos);
  EXPECT_EQ(page.find("every run succeeded"), std::string::npos);
}

// A bench none of whose runs was solved has no cactus plot to draw: the page says so, and gnuplot is not
// handed an empty range (it printed "x range is invalid").
TEST(ReportCommand, ABenchWithNoSolvedRunSaysSoInsteadOfACactusPlot) {
  TempDir dir;
  ASSERT_EQ(run_certnav({"-q", "bench", "--scene", "scene1", "--robots", "2", "--method", "field", "--seeds", "1",
                         "--out", (dir.path() / "bench").string()})
                .exit_code,
            0);
  const auto report =
      run_certnav({"report", (dir.path() / "bench").string(), "--out", (dir.path() / "report").string()});
  ASSERT_EQ(report.exit_code, 0) << report.output;
  EXPECT_EQ(report.output.find("range is invalid"), std::string::npos) << report.output;
  const std::string page = read_text(dir.path() / "report" / "index.html");
  EXPECT_NE(page.find("No run of scene1 with 2 robots was solved: no cactus plot."), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "report" / "figures" / "bench0-cactus-scene1-2.svg"));
}

}  // namespace
}  // namespace certnav

namespace certnav {
namespace {

TEST(ReportCommand, ShowsTheImportsWarnings) {
  TempDir dir;
  // A real Stata basement run: its map's origin yaw (3.14 rad) is ignored, and the report says so.
  const std::string scene = std::string(CERTNAV_SCENES_DIR) + "/mit-stata-basement.json";
  const auto run = run_certnav({"-q", "simulate", scene, "--robots", "2", "--method", "field", "--timeout", "5",
                                "--out", (dir.path() / "run").string()});
  EXPECT_NE(run.output.find("warning: origin yaw 3.14 rad ignored"), std::string::npos) << run.output;  // even with -q
  ASSERT_EQ(
      run_certnav({"-q", "report", (dir.path() / "run").string(), "--out", (dir.path() / "report").string()}).exit_code,
      0);
  const std::string page = read_text(dir.path() / "report" / "index.html");
  EXPECT_NE(page.find(R"(<p class="warning">warning: origin yaw 3.14 rad ignored)"), std::string::npos);
}

}  // namespace
}  // namespace certnav

namespace certnav {
namespace {

// Rewrites line `number` (from 1) of a text file.
void replace_line(const std::filesystem::path& file, std::size_t number, const std::string& text) {
  std::istringstream in(read_text(file));
  std::string line, out;
  for (std::size_t k = 1; std::getline(in, line); ++k) out += (k == number ? text : line) + "\n";
  std::ofstream(file) << out;
}

TEST(ReportCommand, AFalsificationShowsItsVerdictConvergenceAndWorstRun) {
  TempDir dir;
  const std::string scene = std::string(CERTNAV_SCENES_DIR) + "/scene1.json";
  const auto f = dir.path() / "f";
  // falsify_command_test's small certified case: no violation, the worst margin reported
  ASSERT_EQ(run_certnav({"-q", "falsify", scene, "--robots", "2", "--method", "field", "--budget-runs", "4",
                         "--timeout", "20", "--jobs", "2", "--out", f.string()})
                .exit_code,
            0);
  const auto report = run_certnav({"-q", "report", f.string(), "--out", (dir.path() / "report").string()});
  ASSERT_EQ(report.exit_code, 0) << report.output;
  EXPECT_NE(report.output.find("1 falsification(s)"), std::string::npos) << report.output;
  const std::string page = read_text(dir.path() / "report" / "index.html");
  EXPECT_NE(page.find("<h2>Falsification "), std::string::npos);
  EXPECT_NE(page.find("No violation in 4 runs, worst clearance margin"), std::string::npos);
  EXPECT_NE(page.find("Mode ADMISSIBLE"), std::string::npos);
  // the page verdict follows the search's: its line holds, and its worst run's line (the field alone
  // deadlocks on Scene 1) is information, every claim of it recomputed and holding
  EXPECT_NE(page.find(R"(<div class="verdict ok" id="verdict">)"), std::string::npos);
  EXPECT_NE(page.find(R"(<span class="badge ok">holds</span> falsification )"), std::string::npos);
  EXPECT_NE(page.find("no violation in 4 runs, worst clearance margin"), std::string::npos);
  EXPECT_NE(page.find(R"(<span class="badge">for information</span> the search's worst run: run )"), std::string::npos);
  const std::string plot = read_text(dir.path() / "report" / "figures" / "falsify0-convergence.svg");
  EXPECT_NE(plot.find("<svg"), std::string::npos);
  EXPECT_NE(plot.find("clearance margin [m]"), std::string::npos);  // the margin axis with its unit
  EXPECT_NE(plot.find("smallest so far"), std::string::npos);
  EXPECT_NE(page.find(R"(alt="Convergence: the clearance margin)"), std::string::npos);
  // the worst run's own section, after the search's, with its figures and check verdicts
  const auto worst = page.find("<h2>Run " + (f / "worst").lexically_normal().string());
  ASSERT_NE(worst, std::string::npos);
  EXPECT_LT(page.find("<h2>Falsification "), worst);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "report" / "figures" / "run0-scene.svg"));
  EXPECT_NE(page.find("certnav check: every claim recomputed and holds"), std::string::npos);
  // (the figures are embedded by the path the first test loads in Chromium; a browser here would cost
  // more than the rest of this test)

  // A worst run certnav check cannot vouch for (its manifest's digest of events.jsonl no longer matches the
  // file) is a finding of its own again: the page turns red though the search found nothing.
  std::filesystem::copy(f, dir.path() / "t", std::filesystem::copy_options::recursive);
  std::string manifest = read_text(dir.path() / "t" / "worst" / "manifest.json");
  const auto events = manifest.find("\"events.jsonl\": \"");
  ASSERT_NE(events, std::string::npos) << manifest;
  manifest.replace(events + 17, 64, std::string(64, '0'));
  std::ofstream(dir.path() / "t" / "worst" / "manifest.json") << manifest;
  ASSERT_EQ(run_certnav({"-q", "report", (dir.path() / "t").string(), "--out", (dir.path() / "tr").string()}).exit_code,
            0);
  const std::string tampered = read_text(dir.path() / "tr" / "index.html");
  EXPECT_NE(tampered.find(R"(<div class="verdict bad" id="verdict">)"), std::string::npos);
  EXPECT_EQ(tampered.find(R"(<span class="badge">for information</span> the search's worst run)"), std::string::npos);

  // A violation recorded (here written in by hand: the reading of the files is what is tested) turns the
  // page red and says which run, under which mode.
  std::filesystem::copy(f, dir.path() / "v", std::filesystem::copy_options::recursive);
  std::string summary = read_text(dir.path() / "v" / "falsify.json");
  summary.replace(summary.find("\"violation\": false"), 18, "\"violation\": true");
  summary.replace(summary.find("\"first_violation_run\": null"), 27, "\"first_violation_run\": 1");
  summary.replace(summary.find("\"mode\": \"admissible\""), 20, "\"mode\": \"stress\"");
  summary.replace(summary.find("\"funnel_factor\": 1.0"), 20, "\"funnel_factor\": 50.0");
  summary.replace(summary.find("\"verdict\": \"no violation\""), 25, "\"verdict\": \"violation found\"");
  std::ofstream(dir.path() / "v" / "falsify.json") << summary;
  replace_line(
      dir.path() / "v" / "runs.jsonl", 2,
      R"({"run":1,"phase":"explore","z":[],"margin":-0.01,"between_steps_bound":null,"violation":true,"admissible":false,"status":"unsafe","scene":"scenes/run-0001.json"})");
  ASSERT_EQ(run_certnav({"-q", "report", (dir.path() / "v").string(), "--out", (dir.path() / "vr").string()}).exit_code,
            0);
  const std::string red = read_text(dir.path() / "vr" / "index.html");
  EXPECT_NE(red.find("Violation found at run 1: clearance margin -0.01 &lt; 0"), std::string::npos);
  EXPECT_NE(red.find("Mode STRESS"), std::string::npos);
  EXPECT_NE(red.find("STRESS, outside the certified setting (the law's funnel 50 × the certified one)"),
            std::string::npos);
  EXPECT_NE(red.find("a law tracking in a funnel 50 &times; wider than the certified one"), std::string::npos);
  EXPECT_NE(red.find(R"(<div class="verdict bad" id="verdict">)"), std::string::npos);
  // a flagged run at a positive margin whose robot was pushed out of the workspace box says so
  replace_line(
      dir.path() / "v" / "runs.jsonl", 2,
      R"({"run":1,"phase":"explore","z":[],"margin":0.01,"violation":true,"admissible":true,"status":"timeout","left_workspace":1,"scene":"scenes/run-0001.json"})");
  ASSERT_EQ(run_certnav({"-q", "report", (dir.path() / "v").string(), "--out", (dir.path() / "xr").string()}).exit_code,
            0);
  const std::string pushed_out = read_text(dir.path() / "xr" / "index.html");
  EXPECT_NE(pushed_out.find(
                "Violation found at run 1: 1 robot was pushed out of the workspace box (its clearance margin 0.01)"),
            std::string::npos);
  EXPECT_NE(pushed_out.find("timeout, 1 left the workspace"), std::string::npos);

  // A malformed line of runs.jsonl: exit 2 naming the file and line, and no report left behind.
  replace_line(f / "runs.jsonl", 3, R"({"run": 2, "phase": "explore", "margin": )");
  const auto bad = run_certnav({"report", f.string(), "--out", (dir.path() / "bad").string()});
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("runs.jsonl:3"), std::string::npos) << bad.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "bad"));
  // and a falsify.json that is not what certnav falsify writes
  std::ofstream(dir.path() / "v" / "falsify.json") << R"({"format": "certnav-falsify-1"})";
  const auto broken = run_certnav({"report", (dir.path() / "v").string(), "--out", (dir.path() / "bad").string()});
  EXPECT_EQ(broken.exit_code, 2) << broken.output;
  EXPECT_NE(broken.output.find("falsify.json"), std::string::npos) << broken.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "bad"));
}

}  // namespace
}  // namespace certnav
