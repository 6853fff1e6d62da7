// `certnav export RUN --format csv|json|yaml [--out FILE]`: a run's trajectories and executed escapes
// in standard forms (analysis/trajectory_export.hpp, docs/export-format.md), to stdout or a file.
#include "commands.hpp"

#include "certnav/analysis/trajectory_export.hpp"
#include "certnav/lib/atomic_file.hpp"
#include "certnav/lib/input_error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>

namespace certnav::cli {
namespace {

namespace fs = std::filesystem;

struct ExportRequest {
  std::string run;
  std::string format;
  std::string out;  // empty or "-": stdout
  std::vector<int> robots;
  std::size_t every = 1;
  double reference_step_s = 0.05;
  std::optional<double> rate_hz;
  bool full_resolution = false;
};

ExportFormat format_of(const ExportRequest& r) {
  std::string name = r.format;
  if (name.empty() && !r.out.empty() && r.out != "-") {
    const std::string extension = fs::path(r.out).extension().string();  // ".json"
    if (!extension.empty()) name = extension.substr(1);
  }
  if (name.empty()) return ExportFormat::kCsv;  // (stdout, or an --out without an extension: CSV)
  const auto format = export_format_from_string(name);
  if (!format && r.format.empty())
    throw InputError(r.out, "--format", "csv, json or yaml, from --out's extension when --format is not given", name);
  if (!format) throw InputError("--format", "(option)", "csv, json or yaml", name);
  return *format;
}

// A file inside the run directory would be a file the run did not write, which `certnav check` refuses.
void check_destination(const fs::path& run, const fs::path& out) {
  if (fs::is_directory(out)) throw InputError(out.string(), "--out", "a file to write, not a directory");
  const fs::path dir = fs::weakly_canonical(run);
  const fs::path file = fs::weakly_canonical(out);
  const auto [d, f] = std::mismatch(dir.begin(), dir.end(), file.begin(), file.end());
  if (d == dir.end()) {
    throw InputError(out.string(), "--out",
                     "a file outside the run directory (certnav check refuses files a run did not write)");
  }
}

}  // namespace

Runner add_export_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "export",
      "Write a run's trajectories and executed escapes as CSV, JSON or nav_msgs YAML (docs/export-format.md)");
  // (the formats in the command's own help, not in the list of commands)
  cmd->footer(
      "Per robot the trace's time-stamped positions, velocities and headings, and each escape's certified path (its "
      "vertices as the certificate writes them) with its reference x_d(t), timed exactly as the run timed it. Every "
      "number is the shortest decimal that reads back as the same double, so the rows' positions re-read bit for bit.\n"
      "  csv:  one table kind,escape,robot,t,x,y,vx,vy,yaw; kind 'trace' (escape: the escape a row belongs to, empty "
      "in field phases), 'reference' (the timed path's samples) or 'vertex' (the path's vertices, reached at rest).\n"
      "  json: {scene, method, status, seed, robots: [{id, radius_m, samples: {row, t, x, y, vx, vy, yaw}}], escapes: "
      "[{index, certificate, robots_moved, t_start, duration_s, t_end, robots: [{id, vertices (decimal strings), "
      "reference}]}]}.\n"
      "  yaml: the same, each trajectory a nav_msgs/Path (frame map, stamps sec/nanosec, orientation the heading about "
      "z) with its velocities as geometry_msgs/Vector3Stamped, ready to replay in ROS; resampled at 10 Hz unless "
      "--rate, --every or --full-resolution says otherwise.\n"
      "The heading is that of the velocity; at rest (below 1e-6 m/s) the last one is held, before the first motion "
      "that of the first motion.");
  auto r = std::make_shared<ExportRequest>();
  cmd->add_option("RUN", r->run, "A run directory written by certnav simulate")->required();
  cmd->add_option("--format", r->format, "csv, json or yaml; by default from --out's extension, else csv");
  cmd->add_option("--out", r->out,
                  "The file to write (atomically; replaced when it exists); stdout when omitted or '-'");
  cmd->add_option("--robots", r->robots,
                  "Only these robots, by index (e.g. 0,2); escapes are all listed, with the paths of these robots")
      ->delimiter(',');
  auto* every =
      cmd->add_option("--every", r->every, "Keep trace rows 0, K, 2K, ... and always the last row (1: every row)")
          ->check(at_least_one())
          ->capture_default_str();
  auto* rate = cmd->add_option("--rate", r->rate_hz,
                               "Resample the trace at HZ samples per second of simulated time (t = k/HZ, and the "
                               "last row), by the cubic Hermite interpolant of the rows around each sample; default "
                               "10 for yaml, every row for csv and json")
                   ->check(positive_number())
                   ->excludes(every);
  cmd->add_flag("--full-resolution", r->full_resolution,
                "Every trace row, one per integrator step (the default of csv and json; for yaml instead of 10 Hz)")
      ->excludes(every)
      ->excludes(rate);
  cmd->add_option("--reference-step", r->reference_step_s,
                  "Sample each escape's reference every S seconds from its start, and at its end (s)")
      ->check(positive_number())
      ->capture_default_str();
  return [r, every]() -> int {
    const ExportFormat format = format_of(*r);
    const bool to_stdout = r->out.empty() || r->out == "-";
    if (!to_stdout) check_destination(r->run, r->out);
    // (--rate excludes --every and --full-resolution)
    const std::optional<double> rate_hz = export_rate_hz(format, r->rate_hz, every->count() > 0 || r->full_resolution);
    const RunExport run = read_run_export(r->run, {r->robots, r->every, r->reference_step_s, rate_hz});
    const std::string text = export_text(run, format);
    if (to_stdout) {
      std::cout << text << std::flush;
    } else {
      write_file_atomically(r->out, text);
    }
    progress(fmt::format("export: {} robot(s), {} escape(s) of {} as {} ({}) to {}", run.robots.size(),
                         run.escapes.size(), r->run, to_string(format),
                         rate_hz         ? fmt::format("resampled at {} Hz", *rate_hz)
                         : r->every == 1 ? std::string("every trace row")
                                         : fmt::format("one trace row in {}", r->every),
                         to_stdout ? std::string("stdout") : r->out));
    return 0;
  };
}

}  // namespace certnav::cli
