// read_run_export: a run directory into per-robot trajectories and its executed escapes, from the same
// readers `certnav check` uses (the trace, summary.json's planner calls, the certificates), with every
// escape timed by lib's escape_motion, the function the run itself timed it with.
#include "certnav/analysis/trajectory_export.hpp"

#include "certnav/analysis/run_record.hpp"
#include "certnav/analysis/run_summary.hpp"
#include "certnav/analysis/run_trace.hpp"
#include "certnav/certificates/tube_certificate.hpp"
#include "certnav/lib/closed_loop.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace certnav {
namespace {

namespace fs = std::filesystem;

// The headings of a velocity series: atan2 while moving, else the last one (back-filled before the
// first motion), so a robot at rest keeps facing where it went or will go.
std::vector<double> headings(const std::vector<double>& vx, const std::vector<double>& vy) {
  std::vector<double> yaw(vx.size(), 0.0);
  std::optional<std::size_t> first_motion;
  for (std::size_t k = 0; k < vx.size(); ++k) {
    if (std::hypot(vx[k], vy[k]) > kHeadingAtRest_m_s) {
      yaw[k] = std::atan2(vy[k], vx[k]);
      if (!first_motion) first_motion = k;
    } else if (k > 0) {
      yaw[k] = yaw[k - 1];
    }
  }
  if (first_motion)
    std::fill(yaw.begin(), yaw.begin() + static_cast<std::ptrdiff_t>(*first_motion), yaw[*first_motion]);
  return yaw;
}

void push_sample(TrajectorySamples& s, double t, Vec2 x, Vec2 v) {
  s.t.push_back(t);
  s.x.push_back(x.x());
  s.y.push_back(x.y());
  s.vx.push_back(v.x());
  s.vy.push_back(v.y());
}

// One robot's position and velocity at time s in the step from row a to row b (t_a <= s <= t_b, t_a < t_b):
// the cubic Hermite polynomial matching x and v at both rows, and its derivative (Python's
// Trace.resample, the same basis in tau = (s - t_a) / h).
std::pair<Vec2, Vec2> hermite(const RunTrace& trace, std::size_t a, std::size_t b, std::size_t i, double s) {
  const double h = trace.t[b] - trace.t[a];
  const double tau = (s - trace.t[a]) / h;
  const Vec2 &xa = trace.x[a][i], &xb = trace.x[b][i], &va = trace.v[a][i], &vb = trace.v[b][i];
  const Vec2 x = ((2 * tau - 3) * tau * tau + 1) * xa + ((tau - 2) * tau + 1) * tau * h * va +
                 (3 - 2 * tau) * tau * tau * xb + (tau - 1) * tau * tau * h * vb;
  const Vec2 v = (6 * tau * (tau - 1) / h) * (xa - xb) + ((3 * tau - 4) * tau + 1) * va + (3 * tau - 2) * tau * vb;
  return {x, v};
}

RobotTrajectory trajectory_of(const RunTrace& trace, int robot, double radius_m, const ExportOptions& options) {
  const auto i = static_cast<std::size_t>(robot);
  TrajectorySamples all;
  for (std::size_t k = 0; k < trace.t.size(); ++k) push_sample(all, trace.t[k], trace.x[k][i], trace.v[k][i]);
  // (headings over every row, so decimation does not change the heading of a kept row)
  const std::vector<double> yaw = headings(all.vx, all.vy);
  RobotTrajectory out{robot, radius_m, {}, {}};
  const std::size_t last = trace.t.size() - 1;
  if (!options.rate_hz) {
    for (std::size_t k = 0; k < trace.t.size(); ++k) {
      if (k % options.every != 0 && k != last) continue;
      out.rows.push_back(k);
      push_sample(out.samples, trace.t[k], trace.x[k][i], trace.v[k][i]);
      out.samples.yaw.push_back(yaw[k]);
    }
    return out;
  }
  // Resampled: t = k / rate up to the last row, then the last row; a sample at a row's time is that row.
  std::size_t b = 0;  // the first row at or after the sample
  for (std::size_t k = 0;; ++k) {
    const double s = static_cast<double>(k) / *options.rate_hz;
    const bool past = !(s < trace.t[last]);
    const double at = past ? trace.t[last] : s;
    while (trace.t[b] < at) ++b;
    if (trace.t[b] == at) {
      out.rows.push_back(b);
      push_sample(out.samples, at, trace.x[b][i], trace.v[b][i]);
      out.samples.yaw.push_back(yaw[b]);
    } else {  // (t_{b-1} < at < t_b: row 0 is at t = 0, so b >= 1)
      const auto [x, v] = hermite(trace, b - 1, b, i, at);
      out.rows.push_back(b);
      push_sample(out.samples, at, x, v);
      // (at rest, the heading of the row before: the rule of headings())
      out.samples.yaw.push_back(std::hypot(v.x(), v.y()) > kHeadingAtRest_m_s ? std::atan2(v.y(), v.x()) : yaw[b - 1]);
    }
    if (past) break;
  }
  return out;
}

// An executed planner call: when, and the certificate whose path ran.
struct ExecutedCall {
  double t;
  std::string certificate;
};

std::vector<ExecutedCall> executed_calls(const RunSummary& summary, const std::string& file) {
  std::vector<ExecutedCall> calls;
  for (const PlannerCallRecord* call : summary.executed_calls()) {
    if (!call->certificate) {
      throw InputError(file, fmt::format("{} (executed call {})", summary_fields::kPlannerCalls, calls.size()),
                       "the certificate that ran");
    }
    calls.push_back({call->t, *call->certificate});
  }
  return calls;
}

// The certificate's path vertices as it writes them: path[k][m] = [x, y], decimal strings.
std::vector<std::vector<std::pair<std::string, std::string>>> vertex_text(const nlohmann::json& cert,
                                                                          const std::string& file) {
  std::vector<std::vector<std::pair<std::string, std::string>>> out;
  const nlohmann::json& path = cert.at("path");  // (certificate_from_json has checked its shape)
  for (std::size_t k = 0; k < path.size(); ++k) {
    out.emplace_back();
    for (std::size_t m = 0; m < path[k].size(); ++m) {
      const auto& p = path[k][m];
      if (!p.is_array() || p.size() != 2 || !p[0].is_string() || !p[1].is_string()) {
        throw InputError(file, fmt::format("path[{}][{}]", k, m), "[x, y] as decimal strings");
      }
      out.back().emplace_back(p[0].get<std::string>(), p[1].get<std::string>());
    }
  }
  return out;
}

// When the timed path reaches each vertex: TimedPath's segment times are cumulative sums in order, so
// the duration of the path cut after vertex k is exactly the time of vertex k.
std::vector<double> vertex_times(const std::vector<std::vector<Vec2>>& path, double speed_m_s) {
  std::vector<double> times;
  for (std::size_t k = 1; k <= path.size(); ++k) {
    times.push_back(TimedPath({path.begin(), path.begin() + static_cast<std::ptrdiff_t>(k)}, speed_m_s).duration_s());
  }
  return times;
}

// The heading robot `slot` reaches each vertex with: its arriving segment's direction (a segment that
// does not move it keeps the previous one; vertex 0 gets that of its first segment), the rule of headings().
std::vector<double> vertex_headings(const std::vector<std::vector<Vec2>>& path, std::size_t slot) {
  std::vector<double> dx(path.size(), 0.0), dy(path.size(), 0.0);
  for (std::size_t k = 1; k < path.size(); ++k) {
    dx[k] = path[k][slot].x() - path[k - 1][slot].x();
    dy[k] = path[k][slot].y() - path[k - 1][slot].y();
  }
  return headings(dx, dy);
}

// x_d, ẋ_d of path slot m at start + kΔ while kΔ < duration, evaluated at t − start as
// ClosedLoop::reference does, so each sample is what the run's controller was given at that t; and last
// the path's end itself, at rest ((start + duration) − start may fall an ulp short of the end).
TrajectorySamples reference_samples(const EscapeMotion& motion, std::size_t slot, double step_s) {
  TrajectorySamples s;
  const double duration = motion.path.duration_s();
  for (std::size_t k = 0;; ++k) {
    const double offset = static_cast<double>(k) * step_s;
    const bool last = !(offset < duration);
    const double t = last ? motion.start_s + duration : motion.start_s + offset;
    const PpcReference r = motion.path.at(slot, last ? duration : t - motion.start_s);
    push_sample(s, t, r.position, r.velocity);
    if (last) break;
  }
  s.yaw = headings(s.vx, s.vy);
  return s;
}

struct EscapeInputs {
  const fs::path& dir;
  const RunTrace& trace;
  const Scene& scene;
  const std::vector<bool>& selected;
  double reference_step_s;
};

ExecutedEscape read_escape(const EscapeInputs& in, std::size_t index, const EscapeRows& rows,
                           const ExecutedCall& call) {
  const std::string trace_file = run_files::trace_in(in.dir).string();
  if (rows.first == 0) throw InputError(trace_file, "row 0", "a field row before the first escape row");
  const std::size_t call_row = rows.first - 1;
  if (call.t != in.trace.t[call_row]) {
    throw InputError((in.dir / run_files::kSummary).string(),
                     fmt::format("{} (executed call {})", summary_fields::kPlannerCalls, index),
                     fmt::format("t = {}, the row before the escape rows", in.trace.t[call_row]),
                     fmt::format("{}", call.t));
  }
  const std::string file = (in.dir / call.certificate).string();
  const nlohmann::json document = parse_json_file(file);
  const TubeCertificate certificate = certificate_from_json(document, file);
  const EscapeRequest& request = certificate.request;
  if (request.path.size() < 2 || request.moving.empty())
    throw InputError(file, "path", "at least two waypoints of a moving robot");
  const auto text = vertex_text(document, file);
  const double speed = in.scene.parameters.ppc.path_speed_m_s;
  const EscapeMotion motion = escape_motion(request.path, request.moving, in.trace.x[call_row], call.t, speed);
  const std::vector<double> at = vertex_times(request.path, speed);
  ExecutedEscape e{index,
                   call.certificate,
                   request.moving,
                   motion.start_s,
                   motion.path.duration_s(),
                   motion.end_s,
                   speed,
                   rows.first,
                   rows.last,
                   {}};
  for (std::size_t m = 0; m < request.moving.size(); ++m) {
    const int robot = request.moving[m];
    if (robot < 0 || static_cast<std::size_t>(robot) >= in.selected.size()) {
      throw InputError(file, "robots_moved", fmt::format("robot indices below {}", in.selected.size()),
                       std::to_string(robot));
    }
    if (!in.selected[static_cast<std::size_t>(robot)]) continue;
    EscapeRobotPath p{robot, {}, reference_samples(motion, m, in.reference_step_s)};
    const std::vector<double> yaw = vertex_headings(request.path, m);
    for (std::size_t k = 0; k < text.size(); ++k) {
      p.vertices.push_back({motion.start_s + at[k], text[k][m].first, text[k][m].second, yaw[k]});
    }
    e.robots.push_back(std::move(p));
  }
  return e;
}

std::vector<bool> selection(const ExportOptions& options, std::size_t robots, const fs::path& dir) {
  std::vector<bool> selected(robots, options.robots.empty());
  for (const int r : options.robots) {
    if (r < 0 || static_cast<std::size_t>(r) >= robots) {
      throw InputError((dir / run_files::kResolvedScene).string(), "robots",
                       fmt::format("--robots to name robots of the run, 0 to {}", robots - 1), std::to_string(r));
    }
    selected[static_cast<std::size_t>(r)] = true;
  }
  return selected;
}

}  // namespace

RunExport read_run_export(const fs::path& dir, const ExportOptions& options) {
  if (!fs::is_directory(dir))
    throw InputError(dir.string(), "(directory)", "a run directory written by certnav simulate");
  if (!fs::exists(dir / run_files::kManifest)) {
    throw InputError((dir / run_files::kManifest).string(), "(file)",
                     "a complete run (certnav simulate writes manifest.json last)", "no such file");
  }
  if (options.every < 1) throw InputError("--every", "(option)", "a whole number >= 1", "0");
  if (options.rate_hz && (!(*options.rate_hz > 0.0) || !std::isfinite(*options.rate_hz))) {
    throw InputError("--rate", "(option)", "a finite number of samples per second > 0",
                     fmt::format("{}", *options.rate_hz));
  }
  if (!(options.reference_step_s > 0.0) || !std::isfinite(options.reference_step_s)) {
    throw InputError("--reference-step", "(option)", "a finite number > 0",
                     fmt::format("{}", options.reference_step_s));
  }
  RunExport out;
  const fs::path summary_file = dir / run_files::kSummary;
  const RunSummary summary = read_run_summary(dir);
  out.scene = summary.scene;
  out.method = std::string(to_string(summary.method));
  out.status = std::string(to_string(summary.status));
  out.seed = summary.seed;
  const Scene scene = load_resolved_scene(dir);
  out.robot_count = scene.robots.size();
  const std::vector<bool> selected = selection(options, out.robot_count, dir);
  if (!fs::exists(run_files::trace_in(dir))) {
    throw InputError(run_files::trace_in(dir).string(), "(file)",
                     "the run's trace (certnav bench keeps its runs' traces only with --keep-traces; certnav check "
                     "--rerun regenerates a missing one)",
                     "no such file");
  }
  const RunTrace trace = read_trace(run_files::trace_in(dir), out.robot_count);
  if (trace.t.empty()) throw InputError(run_files::trace_in(dir).string(), "row 1", "row 0 at t = 0", "no rows");
  for (std::size_t i = 0; i < out.robot_count; ++i) {
    if (selected[i]) out.robots.push_back(trajectory_of(trace, static_cast<int>(i), scene.robots[i].radius_m, options));
  }
  const std::vector<EscapeRows> runs = escape_rows(trace);
  const std::vector<ExecutedCall> calls = executed_calls(summary, summary_file.string());
  if (runs.size() != calls.size()) {
    throw InputError(summary_file.string(), summary_fields::kPlannerCalls,
                     fmt::format("one executed call per run of escape rows in the trace ({})", runs.size()),
                     std::to_string(calls.size()));
  }
  const EscapeInputs in{dir, trace, scene, selected, options.reference_step_s};
  for (std::size_t j = 0; j < runs.size(); ++j) {
    out.escapes.push_back(read_escape(in, j, runs[j], calls[j]));
  }
  return out;
}

std::string_view to_string(ExportFormat format) {
  switch (format) {
    case ExportFormat::kCsv:
      return "csv";
    case ExportFormat::kJson:
      return "json";
    case ExportFormat::kYaml:
      return "yaml";
  }
  return "csv";
}

std::optional<double> default_rate_hz(ExportFormat format) {
  if (format == ExportFormat::kYaml) return kYamlRate_Hz;
  return std::nullopt;
}

std::optional<double> export_rate_hz(ExportFormat format, std::optional<double> rate_hz, bool rows_asked) {
  if (rate_hz) return rate_hz;
  if (rows_asked) return std::nullopt;
  return default_rate_hz(format);
}

std::optional<ExportFormat> export_format_from_string(std::string_view text) {
  if (text == "csv") return ExportFormat::kCsv;
  if (text == "json") return ExportFormat::kJson;
  if (text == "yaml" || text == "yml") return ExportFormat::kYaml;
  return std::nullopt;
}

}  // namespace certnav
