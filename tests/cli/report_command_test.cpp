// `certnav report` end to end: a hybrid run and a bench directory become one self-contained page whose
// every figure a real browser (Debian's headless Chromium) decodes without a console error; a page
// with a damaged figure is caught by the same check; bad input is refused.
#include "test_utilities/run_certnav.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <regex>

namespace certnav {
namespace {

using test::run_certnav;
using test::shell_quote;
using test::TempDir;

using test::read_text;

// Loads the page in headless Chromium; returns the DOM after load and, separately, its stderr log.
std::pair<std::string, std::string> load_in_browser(const std::filesystem::path& page, const std::filesystem::path& scratch) {
  const auto dom = scratch / "dom.html";
  const auto log = scratch / "chromium.log";
  const std::string command = "timeout 120 chromium --headless=new --no-sandbox --disable-gpu --enable-logging=stderr --v=0 "
                              "--virtual-time-budget=5000 --dump-dom " +
                              shell_quote("file://" + std::filesystem::absolute(page).string()) + " > " + shell_quote(dom.string()) +
                              " 2> " + shell_quote(log.string());
  EXPECT_EQ(std::system(command.c_str()), 0) << command << "\n" << read_text(log);
  return {read_text(dom), read_text(log)};
}

TEST(ReportCommand, ARunAndABenchBecomeOnePageEveryFigureLoadsInChromium) {
  TempDir dir;
  const std::string scene = std::string(CERTNAV_SCENES_DIR) + "/scene1.json";
  ASSERT_EQ(run_certnav({"-q", "simulate", scene, "--robots", "4", "--method", "hybrid", "--out", (dir.path() / "run").string()}).exit_code, 0);
  ASSERT_EQ(run_certnav({"-q", "bench", "--scene", "scene1", "--robots", "4", "--seeds", "2", "--jobs", "2", "--out",
                         (dir.path() / "bench").string()}).exit_code, 0);
  const auto report = run_certnav({"-q", "report", (dir.path() / "run").string(), (dir.path() / "bench").string(), "--out",
                                   (dir.path() / "report").string()});
  ASSERT_EQ(report.exit_code, 0) << report.output;
  EXPECT_NE(report.output.find("5 figures"), std::string::npos) << report.output;
  for (const char* figure : {"run0-scene", "run0-lyapunov", "run0-clearance", "run0-funnel", "bench1-cactus-scene1-4"}) {
    const auto file = dir.path() / "report" / "figures" / (std::string(figure) + ".svg");
    ASSERT_TRUE(std::filesystem::exists(file)) << file;
    EXPECT_NE(read_text(file).find("<svg"), std::string::npos) << file;
  }
  const std::string page = read_text(dir.path() / "report" / "index.html");
  // Self-contained: nothing is fetched (no remote or local src/href but the figure files' links).
  EXPECT_EQ(std::regex_search(page, std::regex(R"(src="(https?:|/|\.))")), false);
  EXPECT_NE(page.find("certnav check: every claim recomputed and holds"), std::string::npos);
  EXPECT_NE(page.find("certificates/escape-000.json"), std::string::npos);
  EXPECT_NE(page.find("<td>scene1</td><td>4</td><td>hybrid</td><td>2/2</td>"), std::string::npos);

  const auto [dom, log] = load_in_browser(dir.path() / "report" / "index.html", dir.path());
  EXPECT_NE(dom.find(R"(data-figures="5")"), std::string::npos) << dom.substr(0, 400);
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
  const auto report = run_certnav({"report", (dir.path() / "empty").string(), "--out", (dir.path() / "report").string()});
  EXPECT_EQ(report.exit_code, 2);
  EXPECT_NE(report.output.find("empty"), std::string::npos) << report.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "report" / "index.html"));
}

}  // namespace
}  // namespace certnav
