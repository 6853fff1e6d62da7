// `certnav bench` (DESIGN §5): experiment sweeps, scenes × robot counts × methods × seeds.
// Each run is a child `certnav simulate` process (isolation: a crash or a wall-cap kill costs that run
// only, and OMPL's process-wide seed stays per run, so results do not depend on the scheduling); the
// parent re-checks it with `check_run`, then appends its record to runs.jsonl by rewriting the file
// atomically, so a sweep killed at any moment resumes from the last finished run with nothing lost.
#include "child_process.hpp"
#include "commands.hpp"
#include "makespan_bound.hpp"
#include "warnings.hpp"

#include "certnav/analysis/bench_stats.hpp"
#include "certnav/analysis/run_check.hpp"
#include "certnav/analysis/run_record.hpp"
#include "certnav/analysis/run_summary.hpp"
#include "certnav/lib/atomic_file.hpp"
#include "certnav/lib/cores.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/version.hpp"

#include <fmt/format.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <set>

namespace certnav::cli {
namespace fs = std::filesystem;
namespace {

struct BenchOptions {
  std::vector<std::string> scenes;
  std::vector<std::size_t> robots;
  std::vector<std::string> methods{"hybrid-est", "centralized"};  // the paper's study
  std::size_t seeds = 20;
  std::uint64_t first_seed = 1;
  std::size_t jobs = 0;
  std::string shard;
  std::string out = "certnav-bench";
  double centralized_budget_s = 2.0;   // = 2e5 EST iterations at the default est_iterations_per_s
  double rrt_connect_budget_s = 60.0;  // the tuned centralized RRT-Connect's cap
  double wall_cap_s = 600.0;
  bool keep_traces = false;
  bool prove = false;                           ///< check every run with the closed-loop proof (closed_loop.solution)
  int parameter_defaults = kParameterDefaults;  ///< the runs' edition of the parameters' defaults
  std::vector<std::string> merge;
  std::map<std::string, fs::path> scene_files;      ///< each scene's file, by the name its records carry (check_scenes)
  std::map<std::string, std::size_t> scene_robots;  ///< each scene's robot count, by the same name
};

const std::vector<std::string> kPaperScenes{"scene1", "willow-garage", "mit-building31", "mit-stata-basement",
                                            "ut-gdc-3ne"};

std::pair<std::size_t, std::size_t> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  std::size_t k = 0, n = 0;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    k = std::stoul(text.substr(0, slash));
    n = std::stoul(text.substr(slash + 1));
  } catch (const std::exception&) {
    throw InputError("(command line)", "--shard", "K/N with 1 <= K <= N, e.g. 2/8", text);
  }
  if (n == 0 || k == 0 || k > n) throw InputError("(command line)", "--shard", "K/N with 1 <= K <= N, e.g. 2/8", text);
  return {k, n};
}

// The sweep in its fixed order; a shard K/N keeps the runs whose index is K−1 mod N.
std::vector<BenchRunSpec> sweep(const BenchOptions& o) {
  std::vector<BenchRunSpec> runs;
  const auto [k, n] = o.shard.empty() ? std::pair<std::size_t, std::size_t>{1, 1} : parse_shard(o.shard);
  std::size_t index = 0;
  for (const std::string& scene : o.scenes) {
    // The paper's counts on the paper's scenes, every robot of any other scene.
    const std::string name = fs::path(scene).stem().string();
    std::vector<std::size_t> counts = o.robots;
    if (counts.empty() && name == "scene1") counts = {4, 8, 12};
    if (counts.empty() && std::find(kPaperScenes.begin(), kPaperScenes.end(), name) != kPaperScenes.end())
      counts = {5, 10, 15};
    if (counts.empty()) counts = {o.scene_robots.at(name)};
    for (std::size_t robots : counts) {
      for (const std::string& method : o.methods) {
        for (std::uint64_t s = o.first_seed; s < o.first_seed + o.seeds; ++s, ++index) {
          if (index % n == k - 1) runs.push_back({fs::path(scene).stem().string(), robots, method, s});
        }
      }
    }
  }
  return runs;
}

nlohmann::json sweep_description(const BenchOptions& o) {
  nlohmann::json scenes = nlohmann::json::array();
  for (const std::string& s : o.scenes) scenes.push_back(scene_argument(s).string());
  nlohmann::json d = {{"format", "certnav-bench/1"},
                      {"scenes", scenes},
                      {"robots", o.robots},
                      {"methods", o.methods},
                      {"seeds", o.seeds},
                      {"first_seed", o.first_seed},
                      {"shard", o.shard},
                      {"centralized_planning_budget_s", o.centralized_budget_s},
                      {"rrt_connect_planning_budget_s", o.rrt_connect_budget_s},
                      {"wall_cap_s", o.wall_cap_s}};
  // (sweeps pinned before editions were recorded ran edition 1 and name none)
  if (o.parameter_defaults != 1) d["parameter_defaults"] = o.parameter_defaults;
  return d;
}

// A bench method is a configuration of `certnav simulate`: the hybrid with its default planner (the
// portfolio) or the paper's EST, the centralized baseline as the paper ran it (EST, a 2 s MPTimeout) or
// tuned (RRT-Connect, 60 s), or the field alone.
const std::vector<std::string> kBenchMethods{"hybrid", "hybrid-est", "centralized", "centralized-rrt-connect", "field"};

std::vector<std::string> method_arguments(const std::string& method, const BenchOptions& o) {
  if (method == "hybrid-est") return {"--method", "hybrid", "--planner", "est"};
  if (method == "centralized")
    return {"--method", "centralized", "--planning-budget", fmt::format("{}", o.centralized_budget_s)};
  if (method == "centralized-rrt-connect") {
    return {"--method",    "centralized",       "--planner",
            "rrt-connect", "--planning-budget", fmt::format("{}", o.rrt_connect_budget_s)};
  }
  return {"--method", method};
}

BenchRecord execute(const BenchRunSpec& spec, const BenchOptions& o, const fs::path& runs_dir,
                    const ProgramSnapshot& program, MakespanBounds& bounds) {
  const fs::path dir = runs_dir / spec.id();
  fs::remove_all(dir);  // what a killed sweep left of this run
  fs::create_directories(dir);
  // The children execute a copy of this program and its libraries taken when the sweep began
  // (ProgramSnapshot): one sweep, one build, whatever is rebuilt or reinstalled meanwhile. The very
  // scene file the sweep was given (a record keeps only its name).
  std::vector<std::string> args{program.program(),
                                "-q",
                                "simulate",
                                o.scene_files.at(spec.scene).string(),
                                "--robots",
                                std::to_string(spec.robots),
                                "--seed",
                                std::to_string(spec.seed),
                                "--out",
                                dir.string(),
                                "--parameter-defaults",
                                std::to_string(o.parameter_defaults)};
  for (const std::string& arg : method_arguments(spec.method, o)) args.push_back(arg);
  const auto t0 = std::chrono::steady_clock::now();
  const int code = run_child(args, fs::path(dir.string() + ".log"), o.wall_cap_s, program.environment());
  BenchRecord r;
  r.spec = spec;
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.min_clearance_obstacle_m = r.min_clearance_robot_m = r.min_funnel_margin_m = std::nan("");
  if (code == -1 || !fs::exists(dir / run_files::kSummary)) {
    r.status = code == -1 ? "cap" : "crash";
    return r;
  }
  const RunSummary s = read_run_summary(dir);
  r.status = std::string(to_string(s.status));
  r.planning_time_s = s.planning_time_s;
  r.sim_time_s = s.sim_time_s;
  r.escapes = s.escapes;
  r.violations = s.monitors.violations();
  // (bench's records keep NaN where the summary has no such figure: no robot pair, no escape)
  const auto measured = [](double value) { return value < 1e299 ? value : std::nan(""); };
  r.min_clearance_obstacle_m = s.monitors.min_clearance_obstacle_m;
  r.min_clearance_robot_m = s.robots.size() > 1 ? measured(s.monitors.min_clearance_robot_m) : std::nan("");
  r.min_funnel_margin_m = measured(s.monitors.min_funnel_margin_m);
  r.makespan_s = s.makespan_s.value_or(std::nan(""));
  r.flowtime_s = s.flowtime_s.value_or(std::nan(""));
  if (s.makespan_s) {
    try {
      r.makespan_bound_s = bounds.of(o.scene_files.at(spec.scene), spec.robots, dir);
    } catch (const std::exception&) {  // (a trace check will refuse too: the record says so there)
    }
  }
  const auto c0 = std::chrono::steady_clock::now();
  try {
    CheckOptions options;
    options.prove_closed_loop = o.prove;
    const RunCheckReport report = check_run(dir, options);
    r.check_holds = report.all_hold_but("closed_loop.solution");
    if (o.prove) {
      const ClaimVerdict* proof = report.verdict("closed_loop.solution");
      r.proved = proof && proof->holds && proof->checked;
      r.check_holds = r.check_holds && *r.proved;
    }
  } catch (const std::exception&) {
    r.check_holds = false;
  }
  r.verification_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
  r.solved = r.status == "success" && r.violations == 0 && r.check_holds;
  if (!o.keep_traces) fs::remove(run_files::trace_in(dir));  // large; summaries and certificates stay
  return r;
}

void write_tables(const fs::path& out, std::vector<BenchRecord> records, double limit_s) {
  std::sort(records.begin(), records.end(), [](const BenchRecord& a, const BenchRecord& b) {
    return std::tie(a.spec.scene, a.spec.robots, a.spec.method, a.spec.seed) <
           std::tie(b.spec.scene, b.spec.robots, b.spec.method, b.spec.seed);
  });
  const std::vector<BenchRow> rows = summarize(records);
  write_file_atomically(out / "tables.md", rows_to_markdown(rows));
  write_file_atomically(out / "tables.csv", rows_to_csv(rows));
  // One OMPL benchmark log per scene × robot count (ompl_benchmark_statistics, Planner Arena).
  std::map<std::pair<std::string, std::size_t>, std::vector<BenchRecord>> experiments;
  for (const BenchRecord& r : records) experiments[{r.spec.scene, r.spec.robots}].push_back(r);
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  const std::time_t now = std::time(nullptr);
  char date[32] = {};
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%S", std::gmtime(&now));
  fs::create_directories(out / "ompl");
  for (const auto& [key, group] : experiments) {
    OmplLogHeader header;
    header.experiment = fmt::format("{}-{}", key.first, key.second);
    header.host = host;
    header.date = date;
    header.versions = fmt::format("certnav {} (bench of certnav simulate runs)", kVersion);
    double total = 0.0;
    for (const BenchRecord& r : group) total += r.wall_time_s;
    header.total_time_s = total;
    header.time_limit_s = limit_s;
    write_file_atomically(out / "ompl" / (header.experiment + ".log"), ompl_benchmark_log(header, group));
  }
}

std::string records_text(const std::vector<BenchRecord>& records) {
  std::string text;
  for (const BenchRecord& r : records) text += record_to_json(r).dump() + "\n";
  return text;
}

// Progress: a bar with counts and ETA on a terminal, plain lines otherwise.
class Progress {
 public:
  Progress(std::size_t total, std::size_t done) : total_(total), done_(done), tty_(isatty(STDERR_FILENO) != 0) {}
  void finished(const BenchRecord& r) {
    ++done_;
    ++this_session_;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    const double eta = elapsed / static_cast<double>(this_session_) * static_cast<double>(total_ - done_);
    if (tty_) {
      const std::size_t width = 30, filled = total_ > 0 ? width * done_ / total_ : width;
      std::cerr << fmt::format("\r[{}{}] {}/{} runs, ETA {:.0f} s, last {} {}   ", std::string(filled, '#'),
                               std::string(width - filled, '.'), done_, total_, eta, r.spec.id(), r.status)
                << std::flush;
      if (done_ == total_) std::cerr << '\n';
    } else {
      progress(fmt::format("{}/{} {} {} ({:.1f} s, planning {:.2f} s){} ETA {:.0f} s", done_, total_, r.spec.id(),
                           r.status, r.wall_time_s, r.planning_time_s, r.solved ? "" : " NOT SOLVED", eta));
    }
  }

 private:
  std::size_t total_, done_, this_session_ = 0;
  bool tty_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

// The sweep's options on the command line (into `o`, which the runner reads when the command runs).
void add_bench_options(CLI::App* cmd, BenchOptions& o) {
  cmd->add_option("--scene", o.scenes, "Bundled scene name or a scene .json (repeatable; default: the paper's five)");
  cmd->add_option("--robots", o.robots,
                  "Robot counts for every scene (default: 4 8 12 on scene1, 5 10 15 on the paper's floor plans, all of "
                  "any other "
                  "scene's robots)")
      ->check(at_least_one());
  cmd->add_option(
         "--method", o.methods,
         "Methods (repeatable): hybrid (its default planner, the portfolio), hybrid-est (the paper's Alg. 2 with EST), "
         "centralized (the paper's baseline: EST, --centralized-budget), centralized-rrt-connect (RRT-Connect, "
         "--rrt-connect-budget), field")
      ->check(CLI::IsMember(kBenchMethods))
      ->capture_default_str();
  cmd->add_option("--seeds", o.seeds, "Seeds per configuration")->check(at_least_one())->capture_default_str();
  cmd->add_option("--first-seed", o.first_seed, "First seed")->capture_default_str();
  cmd->add_option("--jobs", o.jobs, "Runs in parallel (default: the machine's cores)")->check(at_least_one());
  cmd->add_option("--shard", o.shard, "K/N: run only the K-th of N interleaved parts (cluster arrays)");
  cmd->add_option(
         "--centralized-budget", o.centralized_budget_s,
         "Planning cap of the centralized baseline [s of MPTimeout: x executive.est_iterations_per_s EST iterations]")
      ->check(positive_number())
      ->capture_default_str();
  cmd->add_option("--rrt-connect-budget", o.rrt_connect_budget_s,
                  "Planning cap of centralized-rrt-connect [s of MPTimeout]")
      ->check(positive_number())
      ->capture_default_str();
  cmd->add_option("--wall-cap", o.wall_cap_s, "Wall-clock cap per run [s]; a run that hits it counts as failed")
      ->check(positive_number())
      ->capture_default_str();
  cmd->add_flag("--keep-traces", o.keep_traces, "Keep every run's trace (trace.csv.gz, large) after its check");
  cmd->add_flag("--prove", o.prove,
                "Check every run with the closed-loop proof too (claim closed_loop.solution, one thread per run: 1-6x "
                "a run's wall time on the floor plans; "
                "records get \"proved\"); without it a run's check_holds is every other claim of certnav check");
  cmd->add_option("--parameter-defaults", o.parameter_defaults,
                  "Edition of the parameters' defaults the runs take (simulate --parameter-defaults): 1 reproduces "
                  "the committed study's records")
      ->capture_default_str();
  cmd->add_option("--merge", o.merge, "Merge these bench directories (e.g. shards) into --out instead of running");
  cmd->add_option("--out", o.out, "Bench directory (created if missing; an existing sweep resumes)")
      ->capture_default_str();
}

// --merge: the records of several bench directories (e.g. the shards of one sweep) in one, with its tables.
int merge_benches(const BenchOptions& o) {
  const fs::path out(o.out);
  std::vector<BenchRecord> all;
  for (const std::string& dir : o.merge) {
    if (!fs::exists(fs::path(dir) / "runs.jsonl"))
      throw InputError(dir, "runs.jsonl", "a bench directory (runs.jsonl missing)");
    for (BenchRecord& r : read_bench_records(fs::path(dir) / "runs.jsonl")) all.push_back(std::move(r));
  }
  fs::create_directories(out);
  write_tables(out, all, 0.0);  // throws on a run present in two inputs
  std::sort(all.begin(), all.end(),
            [](const BenchRecord& a, const BenchRecord& b) { return a.spec.id() < b.spec.id(); });
  write_file_atomically(out / "runs.jsonl", records_text(all));
  progress(fmt::format("merged {} runs from {} directories into {}", all.size(), o.merge.size(), out.string()));
  std::cout << read_text_file((out / "tables.md").string());
  return 0;
}

// Every scene must exist and read before a sweep of hours starts, not fail run by run; two files of one
// name would share their records.
void check_scenes(BenchOptions& o) {
  checked_parameter_defaults(o.parameter_defaults, "(command line)", "--parameter-defaults");
  for (const std::string& s : o.scenes) {
    const fs::path file = scene_argument(s);  // (an existing file, or an InputError naming the bundled scenes)
    const Scene scene = load_scene(file.string(), o.parameter_defaults);  // InputError naming the file and the field
    const std::string name = file.stem().string();
    if (o.scene_files.count(name) == 0) print_scene_warnings(scene);  // (the runs' own are not shown)
    o.scene_robots[name] = scene.robots.size();
    const auto [known, added] = o.scene_files.emplace(name, file);
    if (!added && known->second != file) {
      throw InputError("(command line)", "--scene",
                       "scenes with different file names (records are named after the file)",
                       known->second.string() + " and " + file.string());
    }
  }
}

// sweep.json pins the options of the sweep in --out: the first run writes it, and a resumed sweep must
// match it, or runs.jsonl would mix the records of two different sweeps.
void pin_sweep(const fs::path& out, const BenchOptions& o) {
  const nlohmann::json description = sweep_description(o);
  if (fs::exists(out / "sweep.json")) {
    const nlohmann::json pinned = parse_json_file((out / "sweep.json").string());
    if (pinned != description) {
      // Name each option that differs, as pinned and as asked now (the keys are the options' names).
      std::string differs;
      for (const auto& [key, value] : description.items()) {
        const nlohmann::json before = pinned.contains(key) ? pinned.at(key) : nlohmann::json();
        if (before != value) {
          differs +=
              fmt::format("{}{}: {} there, {} now", differs.empty() ? "" : "; ", key, before.dump(), value.dump());
        }
      }
      throw InputError((out / "sweep.json").string(), "(sweep)",
                       "the same sweep options as the run that wrote it (or a new --out)", differs);
    }
  } else {
    write_file_atomically(out / "sweep.json", description.dump(2) + "\n");
  }
}

// The runs of the sweep that runs.jsonl does not hold yet, in sweep order (what a resumed sweep does).
std::vector<BenchRunSpec> pending_runs(const std::vector<BenchRunSpec>& runs, const std::vector<BenchRecord>& records) {
  std::set<std::string> finished;
  for (const BenchRecord& r : records) finished.insert(r.spec.id());
  std::vector<BenchRunSpec> todo;
  for (const BenchRunSpec& r : runs) {
    if (finished.count(r.id()) == 0) todo.push_back(r);
  }
  return todo;
}

// Runs `todo` with `jobs` in parallel; each finished run's record joins `records` and runs.jsonl at once,
// under one lock, so that a sweep killed at any moment loses no finished run.
void run_all(const std::vector<BenchRunSpec>& todo, const BenchOptions& o, const fs::path& out, std::size_t jobs,
             Progress& bar, std::vector<BenchRecord>& records) {
  std::mutex mutex;
  const ProgramSnapshot program;
  MakespanBounds bounds(o.parameter_defaults);
  tbb::task_arena arena(static_cast<int>(jobs));
  arena.execute([&] {
    tbb::task_group group;
    for (const BenchRunSpec& spec : todo) {
      group.run([&, spec] {
        const BenchRecord r = execute(spec, o, out / "runs", program, bounds);
        const std::lock_guard<std::mutex> lock(mutex);
        records.push_back(r);
        write_file_atomically(out / "runs.jsonl", records_text(records));
        bar.finished(r);
      });
    }
    group.wait();
  });
}

// The sweep (default: the paper's study), resumed from runs.jsonl; exit code 1 when a run broke a
// monitor or failed its check (runs that hit the wall cap or crashed are failures, not violations).
int run_sweep(BenchOptions& o) {
  const fs::path out(o.out);
  if (o.scenes.empty()) o.scenes = kPaperScenes;
  check_scenes(o);
  const std::size_t jobs = o.jobs > 0 ? o.jobs : available_cores();
  const std::vector<BenchRunSpec> runs = sweep(o);
  fs::create_directories(out / "runs");
  const DirectoryLock lock(out, "--out");  // one sweep at a time per directory
  pin_sweep(out, o);
  std::vector<BenchRecord> records = read_bench_records(out / "runs.jsonl");
  const std::vector<BenchRunSpec> todo = pending_runs(runs, records);
  progress(fmt::format("{} runs in the sweep, {} already done, {} to run with {} jobs; writing {}", runs.size(),
                       runs.size() - todo.size(), todo.size(), jobs, (out / "runs.jsonl").string()));
  Progress bar(runs.size(), runs.size() - todo.size());
  run_all(todo, o, out, jobs, bar, records);
  write_tables(out, records, o.wall_cap_s);
  std::cout << read_text_file((out / "tables.md").string());
  for (const BenchRecord& r : records) {
    if (r.violations > 0 || r.status == "crash" || (!r.check_holds && r.status != "cap")) return 1;
  }
  return 0;
}

}  // namespace

Runner add_bench_command(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("bench",
                         "Experiment sweep (scenes x robot counts x methods x seeds; default: the paper's study), "
                         "parallel, resumable, shardable; or --merge shard directories");
  auto o = std::make_shared<BenchOptions>();
  add_bench_options(cmd, *o);
  return [o]() -> int { return o->merge.empty() ? run_sweep(*o) : merge_benches(*o); };
}

}  // namespace certnav::cli
