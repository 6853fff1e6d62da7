// Faults end with a clear status and no corrupt file: the disk filling up while a run writes
// its outputs, the planner's budget running out, the integrator failing, and a run killed at arbitrary
// moments while it writes.
#include "test_utilities/run_certnav.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <fstream>
#include <thread>

extern char** environ;

namespace certnav {
namespace {

using test::run_certnav;
using test::shell_quote;
using test::TempDir;

using test::read_text;

std::string scene1() { return std::string(CERTNAV_SCENES_DIR) + "/scene1.json"; }

bool has_temporary_files(const std::filesystem::path& dir) {
  if (!std::filesystem::exists(dir)) return false;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (entry.path().filename().string().find(".tmp-") != std::string::npos) return true;
  }
  return false;
}

TEST(Faults, ADiskThatFillsUpGivesAClearErrorAndNoHalfFile) {
  // RLIMIT_FSIZE of 64 KiB with SIGXFSZ ignored: every write past it fails with EFBIG, as on a full disk.
  TempDir dir;
  const auto out = dir.path() / "run";
  const std::string command =
      "sh -c " +
      shell_quote("trap '' XFSZ; ulimit -f 128; exec " + shell_quote(CERTNAV_BINARY) + " -q simulate " +
                  shell_quote(scene1()) + " --robots 4 --method hybrid --out " + shell_quote(out.string())) +
      " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buffer[4096];
  for (std::size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) output.append(buffer, n);
  const int status = pclose(pipe);
  ASSERT_TRUE(WIFEXITED(status)) << output;
  EXPECT_EQ(WEXITSTATUS(status), 3) << output;
  EXPECT_NE(output.find("trace.csv"), std::string::npos) << output;
  EXPECT_NE(output.find("write failed"), std::string::npos) << output;
  EXPECT_FALSE(std::filesystem::exists(out / "summary.json"));  // written last, never without the rest
  EXPECT_FALSE(std::filesystem::exists(out / "trace.csv.gz"));
  EXPECT_FALSE(has_temporary_files(out));
}

TEST(Faults, ThePlannerRunningOutOfBudgetEndsTheRunAsATimeoutThatCheckAccepts) {
  TempDir dir;
  const auto out = dir.path() / "run";
  const auto run = run_certnav({"-q", "simulate", "--parameter-defaults", "2", scene1(), "--robots", "8", "--method",
                                "hybrid", "--planning-budget", "1e-7", "--out", out.string()});
  EXPECT_EQ(run.exit_code, 1) << run.output;
  const nlohmann::json s = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(s["status"], "timeout");
  EXPECT_EQ(s["escapes"], 0);
  EXPECT_NE(read_text(out / "events.jsonl").find("\"planning_budget\""), std::string::npos);
  // Consistent, proven, and not a success. (The proof once refused this run at t = 153.43 s, where two sensing
  // crossings lie 40 µs apart and its pieces met states of two integrations of the flow.)
  const auto check = test::expect_check_sound(out.string(), false);
  EXPECT_EQ(check.exit_code, 1) << check.output;
}

// The simulated-time budget running out while an escape runs: the escape ends with the run, without an
// escape_end event (its path is not done), and the check accepts that (the last row is the timeout's).
TEST(Faults, ATimeoutInsideAnEscapeEndsTheEscapeWithTheRunThatCheckAccepts) {
  TempDir dir;
  const auto out = dir.path() / "run";
  const auto run = run_certnav(
      {"-q", "simulate", scene1(), "--robots", "4", "--method", "hybrid", "--timeout", "6", "--out", out.string()});
  EXPECT_EQ(run.exit_code, 1) << run.output;
  const nlohmann::json s = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(s["status"], "timeout");
  ASSERT_EQ(s["escapes"], 1) << "the timeout should fall inside the first escape; pick another";
  EXPECT_EQ(read_text(out / "events.jsonl").find("escape_end"), std::string::npos);
  const auto check = test::expect_check_sound(out.string(), false);
  EXPECT_EQ(check.exit_code, 1) << check.output;
}

TEST(Faults, TheEscapeCapEndsTheRunAsATimeoutWithItsEventNotAsADeadlock) {
  // Scene 1 with 8 robots needs several escapes; with executive.max_escapes = 2 the run must stop after
  // two, say why, and not call it a deadlock of the method (a 100-robot run once ended so, silently).
  TempDir dir;
  nlohmann::json scene = nlohmann::json::parse(read_text(scene1()));
  scene["parameters"]["executive"]["max_escapes"] = 2;
  scene["parameters"]["executive"]["concurrent_escapes"] = 1;  // one at a time (joined, one escape would do)
  const auto file = dir.write("scene1-capped.json", scene.dump());
  const auto out = dir.path() / "run";
  const auto run = run_certnav({"-q", "simulate", "--parameter-defaults", "2", file.string(), "--robots", "8",
                                "--method", "hybrid", "--out", out.string()});
  EXPECT_EQ(run.exit_code, 1) << run.output;
  const nlohmann::json s = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(s["status"], "timeout");
  EXPECT_EQ(s["escapes"], 2);
  EXPECT_NE(read_text(out / "events.jsonl").find("\"escape_cap\""), std::string::npos);
  const auto check = test::expect_check_sound(out.string(), false);
  EXPECT_EQ(check.exit_code, 1) << check.output;
}

TEST(Faults, AnIntegratorFailureIsReportedWithExitCode3AndAReadableRun) {
  TempDir dir;
  nlohmann::json scene = nlohmann::json::parse(read_text(scene1()));
  scene["map"] = nullptr;
  scene.erase("map");
  scene["parameters"] = {{"integrator", {{"max_steps", 50}}}};
  const auto file = dir.write("tiny-budget.json", scene.dump());
  const auto out = dir.path() / "run";
  const auto run = run_certnav({"-q", "simulate", file.string(), "--robots", "4", "--out", out.string()});
  EXPECT_EQ(run.exit_code, 3) << run.output;
  const nlohmann::json s = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(s["status"], "integrator_failure");
  EXPECT_NE(read_text(out / "events.jsonl").find("integrator_failure"), std::string::npos);
  const auto check = test::expect_check_sound(out.string(), false);  // what was written is consistent
  EXPECT_NE(check.exit_code, -100) << check.output;
}

TEST(Faults, ARunKilledWhileItWritesLeavesNoCorruptFile) {
  // Kill `certnav simulate` at several moments; whatever files exist afterwards are complete.
  const std::string binary = CERTNAV_BINARY;
  for (int delay_ms : {50, 150, 300, 450, 600, 900}) {
    TempDir dir;
    const auto out = dir.path() / "run";
    std::vector<std::string> args{binary, "-q",       "simulate", scene1(), "--robots",
                                  "12",   "--method", "hybrid",   "--out",  out.string()};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    ASSERT_EQ(posix_spawn(&pid, binary.c_str(), nullptr, nullptr, argv.data(), environ), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    if (std::filesystem::exists(out / "summary.json")) {
      const nlohmann::json s = nlohmann::json::parse(read_text(out / "summary.json"));  // complete JSON
      (void)s;
    }
    if (std::filesystem::exists(out / "manifest.json")) {  // written last: the run is complete
      const auto check = test::expect_check_sound(out.string(), true);
      EXPECT_NE(check.exit_code, -100) << "killed after " << delay_ms << " ms\n" << check.output;
    }
    for (const char* name : {"scene.resolved.json", "events.jsonl"}) {
      if (!std::filesystem::exists(out / name)) continue;
      const std::string text = read_text(out / name);
      EXPECT_TRUE(!text.empty() && text.back() == '\n') << name << " cut short after " << delay_ms << " ms";
    }
  }
}

}  // namespace
}  // namespace certnav
