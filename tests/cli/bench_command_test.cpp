// `certnav bench` end to end: the table it writes, independence from --jobs, resumption after a kill
// (a real SIGKILL mid-sweep) with nothing lost or done twice, shards run with GNU parallel that merge to the full
// sweep, and bad input (exit 2, nothing written).
#include "test_utilities/run_certnav.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <map>
#include <set>
#include <thread>

extern char** environ;

namespace certnav {
namespace {

using test::run_certnav;
using test::TempDir;

// runs.jsonl as id → record, without the fields that are wall-clock measurements.
std::map<std::string, nlohmann::json> deterministic_records(const std::filesystem::path& file) {
  std::map<std::string, nlohmann::json> out;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    nlohmann::json j = nlohmann::json::parse(line);
    for (const char* timing : {"planning_time_s", "wall_time_s", "verification_time_s"}) j.erase(timing);
    const std::string id = j["id"];
    EXPECT_TRUE(out.emplace(id, j).second) << "run " << id << " recorded twice";
  }
  return out;
}

std::vector<std::string> sweep_args(const std::filesystem::path& out, const std::string& jobs, std::size_t seeds = 3) {
  return {"-q",       "bench",  "--scene",  "scene1",      "--robots", "4",
          "--method", "hybrid", "--method", "centralized", "--seeds",  std::to_string(seeds),
          "--jobs",   jobs,     "--out",    out.string()};
}

TEST(BenchCommand, WritesRecordsAndTablesAndJobsDoNotChangeResults) {
  TempDir dir;
  const auto one = run_certnav(sweep_args(dir.path() / "j1", "1"));
  ASSERT_EQ(one.exit_code, 0) << one.output;
  const auto two = run_certnav(sweep_args(dir.path() / "j2", "2"));
  ASSERT_EQ(two.exit_code, 0) << two.output;
  const auto a = deterministic_records(dir.path() / "j1" / "runs.jsonl");
  EXPECT_EQ(a.size(), 6U);
  EXPECT_EQ(a, deterministic_records(dir.path() / "j2" / "runs.jsonl"));
  for (const auto& [id, r] : a) {
    EXPECT_TRUE(r["solved"].get<bool>()) << id;
    EXPECT_TRUE(r["check_holds"].get<bool>()) << id;
    // Every solved run has its makespan bound (each robot's route over its top speed), below its makespan.
    ASSERT_TRUE(r.contains("makespan_bound_s")) << id;
    EXPECT_GT(r["makespan_bound_s"].get<double>(), 0.0) << id;
    EXPECT_LT(r["makespan_bound_s"].get<double>(), r["makespan_s"].get<double>()) << id;
  }
  EXPECT_NE(one.output.find("| scene1 | 4 | hybrid | 3/3 |"), std::string::npos) << one.output;
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "j1" / "tables.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "j1" / "runs" / "scene1-4-hybrid-s1" / "summary.json"));
  // OMPL's own ompl_benchmark_statistics (Debian's ompl-demos) loads the log into its database, with
  // certnav's extra fields as columns.
  const auto db = dir.path() / "bench.db";
  const std::string load = "cd " + test::shell_quote((dir.path() / "j1").string()) +
                           " && ompl_benchmark_statistics ompl/scene1-4.log -d " + test::shell_quote(db.string()) +
                           " > /dev/null";
  ASSERT_EQ(std::system(load.c_str()), 0) << load;
  const std::string query =
      "python3 -c \"import sqlite3,sys; c=sqlite3.connect(sys.argv[1]); "
      "print(c.execute('select count(*), sum(solved), min(certified_clearance_obstacle) > 0 from "
      "runs').fetchone())\" " +
      test::shell_quote(db.string()) + " > " + test::shell_quote((dir.path() / "q.txt").string());
  ASSERT_EQ(std::system(query.c_str()), 0);
  std::ifstream q(dir.path() / "q.txt");
  std::string answer;
  std::getline(q, answer);
  EXPECT_EQ(answer, "(6, 6, 1)");
}

TEST(BenchCommand, AKilledSweepResumesWithNothingLostOrRepeated) {
  TempDir dir;
  const auto out = dir.path() / "bench";
  std::vector<std::string> args{CERTNAV_BINARY};
  for (const std::string& a : sweep_args(out, "2", 6)) args.push_back(a);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, CERTNAV_BINARY, nullptr, nullptr, argv.data(), environ), 0);
  // Kill it once some runs are recorded (while others are in flight).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline && deterministic_records(out / "runs.jsonl").size() < 3) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  const std::size_t before = deterministic_records(out / "runs.jsonl").size();
  ASSERT_GE(before, 3U);
  const auto resumed = run_certnav({"bench", "--scene", "scene1", "--robots", "4", "--method", "hybrid", "--method",
                                    "centralized", "--seeds", "6", "--jobs", "2", "--out", out.string()});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find(std::to_string(before) + " already done"), std::string::npos) << resumed.output;
  const auto after = deterministic_records(out / "runs.jsonl");
  EXPECT_EQ(after.size(), 12U);
  // The same records as an uninterrupted sweep.
  ASSERT_EQ(run_certnav(sweep_args(dir.path() / "whole", "2", 6)).exit_code, 0);
  EXPECT_EQ(after, deterministic_records(dir.path() / "whole" / "runs.jsonl"));
}

TEST(BenchCommand, ShardsMergeToTheWholeSweepAndOverlapsAreRefused) {
  TempDir dir;
  // The README's cluster recipe, on this host: GNU parallel (-S : is the local machine through
  // parallel's remote-execution path) runs the two shards at once, each into its own directory.
  std::string shard_command = "parallel --will-cite --halt now,fail=1 -S : -j2 " + test::shell_quote(CERTNAV_BINARY);
  for (const std::string& arg : sweep_args(dir.path() / "shard{}", "1")) shard_command += " " + test::shell_quote(arg);
  shard_command += " --shard {}/2 ::: 1 2 > " + test::shell_quote((dir.path() / "parallel.log").string()) + " 2>&1";
  ASSERT_EQ(std::system(shard_command.c_str()), 0) << shard_command << "\n"
                                                   << test::read_text(dir.path() / "parallel.log");
  const auto s1 = deterministic_records(dir.path() / "shard1" / "runs.jsonl");
  const auto s2 = deterministic_records(dir.path() / "shard2" / "runs.jsonl");
  EXPECT_EQ(s1.size(), 3U);
  EXPECT_EQ(s2.size(), 3U);
  const auto merged = run_certnav({"bench", "--merge", (dir.path() / "shard1").string(), "--merge",
                                   (dir.path() / "shard2").string(), "--out", (dir.path() / "merged").string()});
  ASSERT_EQ(merged.exit_code, 0) << merged.output;
  ASSERT_EQ(run_certnav(sweep_args(dir.path() / "whole", "2")).exit_code, 0);
  EXPECT_EQ(deterministic_records(dir.path() / "merged" / "runs.jsonl"),
            deterministic_records(dir.path() / "whole" / "runs.jsonl"));
  // The solved counts of the merged table are those of the whole sweep.
  const auto counts = [](const std::filesystem::path& csv) {  // scene,robots,method,runs,solved,capped
    std::ifstream in(csv);
    std::string line, out;
    while (std::getline(in, line)) {
      std::size_t cut = 0;
      for (int field = 0; field < 6 && cut != std::string::npos; ++field)
        cut = line.find(',', cut + (field > 0 ? 1 : 0));
      out += line.substr(0, cut) + "\n";
    }
    return out;
  };
  EXPECT_EQ(counts(dir.path() / "merged" / "tables.csv"), counts(dir.path() / "whole" / "tables.csv"));
  const auto overlap = run_certnav({"bench", "--merge", (dir.path() / "shard1").string(), "--merge",
                                    (dir.path() / "merged").string(), "--out", (dir.path() / "bad").string()});
  EXPECT_EQ(overlap.exit_code, 2) << overlap.output;
  EXPECT_NE(overlap.output.find("each run once"), std::string::npos) << overlap.output;
}

TEST(BenchCommand, BadInputIsRefusedWithNothingWritten) {
  TempDir dir;
  auto args = sweep_args(dir.path() / "b", "1");
  args.push_back("--shard");
  args.push_back("3/2");
  const auto shard = run_certnav(args);
  EXPECT_EQ(shard.exit_code, 2);
  EXPECT_NE(shard.output.find("--shard"), std::string::npos) << shard.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "b" / "runs.jsonl"));
  const auto scene = run_certnav({"bench", "--scene", "no-such-scene", "--out", (dir.path() / "c").string()});
  EXPECT_EQ(scene.exit_code, 2);
  EXPECT_NE(scene.output.find("no-such-scene"), std::string::npos) << scene.output;
  // A different sweep in the same directory is refused (it would mix two studies).
  ASSERT_EQ(run_certnav(sweep_args(dir.path() / "d", "1", 1)).exit_code, 0);
  const auto other = run_certnav(sweep_args(dir.path() / "d", "1", 2));
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.output.find("sweep.json"), std::string::npos) << other.output;
  EXPECT_NE(other.output.find("seeds: 1 there, 2 now"), std::string::npos) << other.output;  // the option named
  // A damaged runs.jsonl line is named by file and line.
  { std::ofstream(dir.path() / "d" / "runs.jsonl", std::ios::app) << "{\"id\": 3\n"; }
  const auto damaged = run_certnav(sweep_args(dir.path() / "d", "1", 1));
  EXPECT_EQ(damaged.exit_code, 2);
  EXPECT_NE(damaged.output.find("runs.jsonl:3"), std::string::npos) << damaged.output;
}

TEST(BenchCommand, AKilledSweepsCopyOfTheProgramIsRemovedByTheNext) {
  // A sweep's children run a copy of the program in the temporary directory, removed when the sweep ends;
  // a killed sweep leaves its copy behind, naming its owner, and the next sweep removes it.
  const pid_t child = fork();
  if (child == 0) _exit(0);
  ASSERT_GT(child, 0);
  ASSERT_EQ(waitpid(child, nullptr, 0), child);  // now a process that no longer exists
  const auto orphan = std::filesystem::temp_directory_path() / ("certnav-program-orphan-" + std::to_string(child));
  std::filesystem::create_directories(orphan);
  std::ofstream(orphan / "owner") << child << "\n";
  std::ofstream(orphan / "certnav") << "left by a killed sweep";
  TempDir dir;
  ASSERT_EQ(run_certnav(sweep_args(dir.path() / "s", "1", 1)).exit_code, 0);
  EXPECT_FALSE(std::filesystem::exists(orphan));
  // (whether this sweep removed its own copy is not asserted: a test running beside it may just have
  // killed a sweep, whose copy waits for the next one)
}

TEST(BenchCommand, ASecondSweepIntoADirectoryAnotherIsWritingIsRefused) {
  // Two sweeps in one directory removed each other's runs between a run and its check: the directory's
  // lock is held here, as a running sweep holds it, and the sweep must refuse to start.
  TempDir dir;
  const auto out = dir.path() / "s";
  std::filesystem::create_directories(out);
  const int fd = open((out / ".lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(flock(fd, LOCK_EX | LOCK_NB), 0);
  const auto refused = run_certnav(sweep_args(out, "1", 1));
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find(".lock"), std::string::npos) << refused.output;
  EXPECT_FALSE(std::filesystem::exists(out / "runs.jsonl"));
  close(fd);  // the other sweep ended: this one may run
  EXPECT_EQ(run_certnav(sweep_args(out, "1", 1)).exit_code, 0);
}

}  // namespace
}  // namespace certnav

namespace certnav {
namespace {

// A scene outside scenes/ — here a modified copy of a bundled one — is the file every run simulates,
// not the bundled scene of the same name.
TEST(BenchCommand, RunsExactlyTheSceneFileItWasGiven) {
  TempDir dir;
  nlohmann::json scene = nlohmann::json::parse(test::read_text(std::string(CERTNAV_SCENES_DIR) + "/scene1.json"));
  for (auto& robot : scene["robots"]) robot["radius_m"] = 0.25;
  const auto file = dir.write("elsewhere/scene1.json", scene.dump());
  const auto r = run_certnav({"-q", "bench", "--scene", file.string(), "--robots", "4", "--method", "hybrid", "--seeds",
                              "1", "--keep-traces", "--out", (dir.path() / "b").string()});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json resolved =
      nlohmann::json::parse(test::read_text(dir.path() / "b/runs/scene1-4-hybrid-s1/scene.resolved.json"));
  EXPECT_EQ(resolved["robots"][0]["radius_m"], 0.25);
  // The same name from two folders would share its records: refused.
  const auto both =
      run_certnav({"-q", "bench", "--scene", file.string(), "--scene", "scene1", "--out", (dir.path() / "c").string()});
  EXPECT_EQ(both.exit_code, 2) << both.output;
}

}  // namespace
}  // namespace certnav
