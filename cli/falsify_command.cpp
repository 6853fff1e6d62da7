// `certnav falsify SCENE`: searches the admissible disturbances (sim/falsify.hpp) for the smallest margin
// of a run. Each searched point is an ordinary scene file (OUT/scenes/run-NNNN.json: the scene with the
// point's harmonic disturbance in its parameters) run as a child `certnav simulate` process, so the worst
// case is an ordinary run directory (OUT/worst) that `certnav check` verifies from its recorded inputs
// alone, and every line of OUT/runs.jsonl can be run again with `certnav simulate`.
#include "child_process.hpp"
#include "commands.hpp"
#include "warnings.hpp"

#include "certnav/analysis/falsify_record.hpp"
#include "certnav/analysis/run_record.hpp"
#include "certnav/lib/atomic_file.hpp"
#include "certnav/lib/cores.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"
#include "certnav/lib/prepared_scene.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/sim/falsify.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>

namespace certnav::cli {
namespace fs = std::filesystem;
namespace {

struct FalsifyOptions {
  std::string scene;
  Method method = Method::kHybrid;
  ControlLaw law = ControlLaw::kCorrected;
  std::size_t robots = 0;
  std::string objective = "clearance";
  std::size_t budget = 30;
  std::uint64_t seed = 1;
  std::string search = "falsify";
  std::size_t harmonics = 1;
  double omega_rad_s = 1.0;
  std::optional<double> lambda;
  double stress = 1.0;
  double stress_funnel = 1.0;
  double start_radius_m = 0.0;
  double gain_mismatch = 0.0;
  std::optional<double> timeout_s;
  std::size_t jobs = 0;
  double wall_cap_s = 600.0;
  std::string out = "certnav-falsify";
};

// The scene every searched point starts from: cut to its first robots, its map named absolutely (the
// point's scene file lives elsewhere), λ from the command line.
Scene base_scene(const FalsifyOptions& o) {
  Scene scene = load_scene(scene_argument(o.scene).string());
  if (o.robots > 0) keep_first_robots(scene, o.robots);
  if (scene.robots.empty()) throw InputError(scene.file, "robots", "at least one robot");
  if (scene.map) scene.map->yaml = fs::absolute(scene.map->yaml_path).lexically_normal().string();
  if (o.lambda) scene.parameters.disturbance.lambda = *o.lambda;
  if (o.stress_funnel != 1.0) scene.parameters.ppc.stress_funnel_factor = o.stress_funnel;
  return scene;
}

// Refuses what would make the search meaningless, before any run (exit 2, the option named).
void check_options(const FalsifyOptions& o, const Scene& scene) {
  if (o.method == Method::kCentralized) {
    throw InputError("(command line)", "--method",
                     "field or hybrid (the centralized baseline has no field phases to disturb apart from its plan)",
                     "centralized");
  }
  if (o.objective == "funnel" && o.method != Method::kHybrid) {
    throw InputError("(command line)", "--objective",
                     "funnel only with --method hybrid (escapes are what run in funnels)", o.objective);
  }
  if (!(o.stress >= 1.0))
    throw InputError("(command line)", "--stress", "a factor >= 1 on lambda (1: admissible)",
                     fmt::format("{}", o.stress));
  if (!(o.stress_funnel >= 1.0 && o.stress_funnel <= 1e6)) {
    throw InputError("(command line)", "--stress-funnel",
                     "a factor in [1, 1e6] on the certified funnel (1: the certified law)",
                     fmt::format("{}", o.stress_funnel));
  }
  if (o.stress_funnel > 1.0 && o.method != Method::kHybrid) {
    throw InputError("(command line)", "--stress-funnel", "only with --method hybrid (escapes are what run in funnels)",
                     std::string(to_string(o.method)));
  }
  if (!(o.gain_mismatch >= 0.0 && o.gain_mismatch < 1.0)) {
    throw InputError("(command line)", "--gain-mismatch", "a bound gamma in [0, 1): input gains within 1 +- gamma",
                     fmt::format("{}", o.gain_mismatch));
  }
  if (!(o.start_radius_m >= 0.0) || !std::isfinite(o.start_radius_m)) {
    throw InputError("(command line)", "--start-perturbation", "a radius >= 0 m", fmt::format("{}", o.start_radius_m));
  }
  if (!(scene.parameters.disturbance.lambda > 0.0)) {
    throw InputError(scene.file, "parameters.disturbance.lambda",
                     "a bound > 0 (with 0 the only admissible disturbance is none)");
  }
  if (o.timeout_s && !(*o.timeout_s > 0.0)) throw InputError("(command line)", "--timeout", "a number > 0 seconds");
  const fs::path out(o.out);
  if (fs::exists(out) && (!fs::is_directory(out) || (!fs::is_empty(out) && !fs::exists(out / "falsify.json")))) {
    throw InputError(o.out, "--out", "a new or empty directory, or a previous falsify output (it holds falsify.json)");
  }
}

std::string run_name(std::size_t k) { return fmt::format("run-{:04}", k); }

// The searched points run as child `certnav simulate` processes, `jobs` at a time. Only the run directory of
// the worst margin so far is kept (OUT/work/run-NNNN); the others go once read (their scenes stay).
class ChildRuns {
 public:
  ChildRuns(const FalsifyOptions& o, Scene base, FalsifySpace space, FalsifyObjective objective, std::size_t jobs)
      : o_(o), base_(std::move(base)), space_(space), objective_(objective), jobs_(jobs), out_(o.out) {}

  std::vector<MarginReading> operator()(const std::vector<std::vector<double>>& points) {
    std::vector<MarginReading> readings(points.size());
    std::vector<std::size_t> index(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) index[k] = next_++;
    for (std::size_t k = 0; k < points.size(); ++k) write_scene(index[k], points[k]);
    tbb::task_arena arena(static_cast<int>(jobs_));
    arena.execute([&] {
      tbb::task_group group;
      for (std::size_t k = 0; k < points.size(); ++k) group.run([&, k] { readings[k] = run(index[k]); });
      group.wait();
    });
    for (std::size_t k = 0; k < points.size(); ++k) keep_if_worst(index[k], readings[k]);  // in order: jobs-independent
    return readings;
  }

  [[nodiscard]] std::optional<std::size_t> kept() const { return kept_; }

 private:
  void write_scene(std::size_t k, const std::vector<double>& z) {
    const Scene scene = space_.apply(z, base_);
    write_file_atomically(out_ / "scenes" / (run_name(k) + ".json"),
                          scene_to_json(scene, NeutralValues::kWritten).dump(2) + "\n");
  }

  MarginReading run(std::size_t k) const {
    const fs::path dir = out_ / "work" / run_name(k);
    std::vector<std::string> args{program_.program(),
                                  "-q",
                                  "simulate",
                                  fs::absolute(out_ / "scenes" / (run_name(k) + ".json")).string(),
                                  "--method",
                                  std::string(to_string(o_.method)),
                                  "--law",
                                  std::string(to_string(o_.law)),
                                  "--seed",
                                  std::to_string(o_.seed),
                                  "--out",
                                  dir.string()};
    if (o_.timeout_s) {
      args.push_back("--timeout");
      args.push_back(fmt::format("{}", *o_.timeout_s));
    }
    const int code = run_child(args, fs::path(dir.string() + ".log"), o_.wall_cap_s, program_.environment());
    // 0, 1 and 3 (an integrator failure) are results with a summary; anything else is not a run
    if ((code != 0 && code != 1 && code != 3) || !fs::exists(dir / run_files::kManifest)) {
      throw std::runtime_error(
          fmt::format("falsify: {} did not complete (exit {}); see {}.log", run_name(k), code, dir.string()));
    }
    MarginReading r = read_run_margin(dir, objective_);
    if (!r.admissible &&
        !(o_.stress > 1.0)) {  // by construction impossible: a violation must never come from such an input
      throw std::logic_error(fmt::format("falsify: {} broke the disturbance bound although A <= lambda", run_name(k)));
    }
    return r;
  }

  void keep_if_worst(std::size_t k, const MarginReading& r) {
    const fs::path dir = out_ / "work" / run_name(k);
    fs::remove(fs::path(dir.string() + ".log"));
    if (!kept_ || worse(r, kept_reading_)) {  // the search's own order of the worst case
      if (kept_) fs::remove_all(out_ / "work" / run_name(*kept_));
      kept_ = k;
      kept_reading_ = r;
    } else {
      fs::remove_all(dir);
    }
  }

  const FalsifyOptions& o_;
  Scene base_;
  FalsifySpace space_;
  FalsifyObjective objective_;
  std::size_t jobs_;
  fs::path out_;
  std::size_t next_ = 0;
  std::optional<std::size_t> kept_;
  MarginReading kept_reading_;
  ProgramSnapshot program_;  // the children run this copy: a rebuild during the search cannot reach them
};

FalsifyRunRecord run_record(std::size_t k, const SearchPoint& p) {
  FalsifyRunRecord r;
  r.run = k;
  r.phase = phase_name(p.phase);
  r.z = p.z;
  r.margin = p.reading.margin;
  r.between_steps_bound = p.reading.between_steps_bound;
  r.violation = p.reading.violation;
  r.admissible = p.reading.admissible;
  r.status = p.reading.status;
  r.left_workspace = p.reading.workspace_exits;
  r.scene = "scenes/" + run_name(k) + ".json";
  return r;
}

std::string history_text(const std::vector<SearchPoint>& history) {
  std::string text;
  for (std::size_t k = 0; k < history.size(); ++k) text += to_json(run_record(k, history[k])).dump() + "\n";
  return text;
}

// The two stress modes (falsify.hpp) and the option outside the paper's model, as the verdict names them.
bool stress_mode(const FalsifyOptions& o, const Scene& base) {
  return o.stress > 1.0 || base.parameters.ppc.stress_funnel_factor > 1.0;
}

std::string search_label(const FalsifyOptions& o, const Scene& base) {
  std::vector<std::string> stress;
  if (o.stress > 1.0) stress.push_back(fmt::format("inadmissible inputs, A = {} lambda", o.stress));
  if (const double k = base.parameters.ppc.stress_funnel_factor; k > 1.0) {
    stress.push_back(fmt::format("the law's funnel {} x the certified one", k));
  }
  std::string label = stress.empty() ? "" : fmt::format("STRESS ({}): ", fmt::join(stress, "; "));
  if (o.gain_mismatch > 0.0)
    label += fmt::format("with plant gains within 1 +- {} (outside the paper's model): ", o.gain_mismatch);
  return label;
}

// ", N robot(s) left the workspace" for a run some of whose robots were found outside the box, else nothing.
std::string exits_text(const MarginReading& reading) {
  if (reading.workspace_exits == 0) return {};
  return fmt::format(", {} robot{} left the workspace", reading.workspace_exits,
                     reading.workspace_exits == 1 ? "" : "s");
}

std::string verdict_line(const FalsifySearchResult& r, const FalsifyOptions& o, const Scene& base) {
  const SearchPoint& w = r.history[r.worst];
  const std::string label = search_label(o, base);
  const std::string worst = (fs::path(o.out) / "worst").string();
  if (r.first_violation) {
    return fmt::format(
        "{}violation found after {} of {} runs: the monitors flagged run {} ({}, {} margin {:.6g}{}); worst case in {}",
        label, *r.first_violation + 1, o.budget, r.worst, w.reading.status, o.objective, w.reading.margin,
        exits_text(w.reading), worst);
  }
  const std::string bound =
      std::isfinite(w.reading.between_steps_bound)
          ? fmt::format(", its clearance bound between steps {:.6g}", w.reading.between_steps_bound)
          : std::string();
  return fmt::format("{}no violation in {} runs, worst {} margin {:.6g} (run {}, {}{}); worst case in {}", label,
                     r.history.size(), o.objective, w.reading.margin, r.worst, w.reading.status, bound, worst);
}

FalsifyRecord falsify_summary(const FalsifySearchResult& r, const FalsifyOptions& o, const Scene& base,
                              const FalsifySpace& space, double wall_s) {
  const SearchPoint& w = r.history[r.worst];
  FalsifyRecord f;
  f.scene = scene_argument(o.scene).string();
  f.method = o.method;
  f.law = o.law;
  f.robots = base.robots.size();
  f.seed = o.seed;
  f.objective = o.objective;
  f.search = o.search;
  f.budget_runs = o.budget;
  f.runs = r.history.size();
  f.stress = stress_mode(o, base);
  f.stress_lambda_factor = o.stress;
  f.stress_funnel_factor = base.parameters.ppc.stress_funnel_factor;
  f.space = {space.harmonics,   space.omega_rad_s,    space.amplitude,    base.parameters.disturbance.lambda,
             space.dimension(), space.start_radius_m, space.gain_mismatch};
  f.timeout_s = o.timeout_s;
  f.first_violation_run = r.first_violation;
  f.worst = {r.worst, w.reading.margin, w.reading.between_steps_bound, w.reading.status, w.reading.workspace_exits};
  f.wall_time_s = wall_s;
  return f;
}

// A previous output is replaced whole (falsify.json first, so a half-replaced directory is never taken
// for a finished search).
void prepare_output(const fs::path& out) {
  if (fs::exists(out / "falsify.json")) fs::remove(out / "falsify.json");
  for (const char* sub : {"worst", "work", "scenes"}) fs::remove_all(out / sub);
  fs::remove(out / "runs.jsonl");
  fs::create_directories(out / "scenes");
  fs::create_directories(out / "work");
}

int run_falsify(const FalsifyOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const Scene base = base_scene(o);
  check_options(o, base);
  print_scene_warnings(base);  // (once: the points' runs are children, their warnings not shown)
  const FalsifyObjective objective = *objective_from_string(o.objective);  // CLI11 admits only the three names
  FalsifySpace space;
  space.robots = base.robots.size();
  space.harmonics = o.harmonics;
  space.omega_rad_s = o.omega_rad_s;
  space.amplitude = o.stress * base.parameters.disturbance.lambda;
  space.start_radius_m = o.start_radius_m;
  space.gain_mismatch = o.gain_mismatch;
  if (o.start_radius_m > 0.0) {  // every start of the discs must be one the run accepts (else a child's exit 2)
    check_start_radius(prepare_scene(base, {}), o.start_radius_m, "--start-perturbation");
  }
  const fs::path out(o.out);
  prepare_output(out);
  const std::size_t jobs = o.jobs > 0 ? o.jobs : available_cores();
  progress(fmt::format(
      "falsify {} ({} robots, {}, {} law): minimise the {} margin over {} disturbance coefficients, {} runs, {} jobs",
      base.name, base.robots.size(), to_string(o.method), to_string(o.law), o.objective, space.dimension(), o.budget,
      jobs));
  ChildRuns runs(o, base, space, objective, jobs);
  FalsifySearchOptions search;
  search.budget = o.budget;
  search.seed = o.seed;
  search.random_only = o.search == "random";
  search.blocks = space.blocks();
  const auto listen = [&](const std::vector<SearchPoint>& history, std::size_t first_new) {
    write_file_atomically(out / "runs.jsonl", history_text(history));
    for (std::size_t k = first_new; k < history.size(); ++k) {
      // (runs numbered from 0, as runs.jsonl and the result line number them; then how far the search is)
      progress(fmt::format("run {} ({} of {}, {}): {} margin {:.6g}{}{}", k, k + 1, o.budget,
                           phase_name(history[k].phase), o.objective, history[k].reading.margin,
                           exits_text(history[k].reading), history[k].reading.violation ? " VIOLATION" : ""));
    }
  };
  const FalsifySearchResult result = falsify_search(
      space.dimension(), search, [&](const auto& points) { return runs(points); }, listen);
  fs::rename(out / "work" / run_name(*runs.kept()), out / "worst");
  fs::remove_all(out / "work");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_file_atomically(out / "falsify.json", to_json(falsify_summary(result, o, base, space, wall)).dump(2) + "\n");
  std::cout << verdict_line(result, o, base) << "\n";
  return result.first_violation ? 1 : 0;
}

}  // namespace

Runner add_falsify_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "falsify",
      "Search admissible disturbances (||f_i|| <= lambda ||v_i||) for the smallest clearance, funnel or "
      "Lyapunov margin; the worst case is a run directory certnav check verifies");
  auto o = std::make_shared<FalsifyOptions>();
  cmd->add_option("SCENE", o->scene, "Scene .json or a bundled scene's name")->required();
  add_named_option(cmd, "--method", o->method, method_names(), "field or hybrid")
      ->default_str(std::string(to_string(o->method)));
  add_named_option<ControlLaw>(cmd, "--law", o->law, kControlLawNames, "corrected or printed (the paper's eq. 3)")
      ->default_str(std::string(to_string(o->law)));
  cmd->add_option("--robots", o->robots, "Use the scene's first N robots (default: all)")->check(at_least_one());
  cmd->add_option("--objective", o->objective,
                  "clearance (min exact clearance; a robot leaving the workspace is a violation), funnel (min rho - "
                  "|e|) or lyapunov (the slack)")
      ->capture_default_str()
      ->check(CLI::IsMember({"clearance", "funnel", "lyapunov"}));
  cmd->add_option("--budget-runs", o->budget, "Simulations in all, numeric differentiation included")
      ->capture_default_str()
      ->check(at_least_one());
  cmd->add_option("--seed", o->seed, "Seed of the search and of every run")->capture_default_str();
  cmd->add_option("--search", o->search, "falsify (Latin hypercube, then Ceres) or random (uniform, the baseline)")
      ->capture_default_str()
      ->check(CLI::IsMember({"falsify", "random"}));
  cmd->add_option("--harmonics", o->harmonics, "Harmonics per robot above the constant term")
      ->capture_default_str()
      ->check(CLI::Range(0, 8));
  cmd->add_option("--omega", o->omega_rad_s, "Fundamental frequency of the harmonics [rad/s]")
      ->capture_default_str()
      ->check(positive_number());
  cmd->add_option("--lambda", o->lambda, "The assumed bound lambda [1/s] (default: the scene's disturbance.lambda)")
      ->check(non_negative_number());
  cmd->add_option("--stress", o->stress,
                  "STRESS mode: disturbances up to this factor times lambda (> 1: inadmissible, labelled so)")
      ->capture_default_str();
  cmd->add_option("--stress-funnel", o->stress_funnel,
                  "STRESS mode (hybrid): the law tracks in a funnel this many times the certified width, the "
                  "certificate and the "
                  "funnel monitor keep the certified one (> 1: a deliberately unsound controller, labelled so)")
      ->capture_default_str();
  cmd->add_option(
         "--start-perturbation", o->start_radius_m,
         "Also search each robot's start within a disc of this radius [m] (refused unless every such start is valid)")
      ->capture_default_str();
  cmd->add_option("--gain-mismatch", o->gain_mismatch,
                  "Also search each robot's plant input gain within 1 +- this bound (a model error outside the paper's "
                  "assumption)")
      ->capture_default_str();
  cmd->add_option("--timeout", o->timeout_s, "Simulated-time budget of each run [s] (default: the scene's)");
  cmd->add_option("--jobs", o->jobs, "Runs at a time (default: the cores); the results do not depend on it");
  cmd->add_option("--wall-cap", o->wall_cap_s, "Wall seconds after which a run is killed (then the search fails)")
      ->capture_default_str()
      ->check(positive_number());
  cmd->add_option("--out", o->out, "Output directory: runs.jsonl, falsify.json, scenes/, worst/")
      ->capture_default_str();
  return [o]() -> int { return run_falsify(*o); };
}

}  // namespace certnav::cli
