// The falsification's search space and its reading of a run (falsify.hpp).
#include "certnav/sim/falsify.hpp"

#include "certnav/analysis/run_record.hpp"
#include "certnav/analysis/run_summary.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace certnav {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A monitor figure as a margin: +inf where nothing was monitored (no robot pair, no escape row: the
// record's 1e300 "none", or NaN where the run wrote null), nothing to violate.
double margin_of(double value, double sign = 1.0) {
  if (std::isnan(value)) return kInf;
  const double margin = sign * value;
  return margin >= 1e299 ? kInf : margin;
}

}  // namespace

const char* objective_name(FalsifyObjective objective) {
  switch (objective) {
    case FalsifyObjective::kClearance:
      return "clearance";
    case FalsifyObjective::kFunnel:
      return "funnel";
    case FalsifyObjective::kLyapunov:
      return "lyapunov";
  }
  return "clearance";
}

std::optional<FalsifyObjective> objective_from_string(const std::string& name) {
  for (FalsifyObjective o : {FalsifyObjective::kClearance, FalsifyObjective::kFunnel, FalsifyObjective::kLyapunov}) {
    if (name == objective_name(o)) return o;
  }
  return std::nullopt;
}

const char* phase_name(SearchPhase phase) {
  switch (phase) {
    case SearchPhase::kExplore:
      return "explore";
    case SearchPhase::kRefine:
      return "refine";
    case SearchPhase::kGradient:
      return "gradient";
    case SearchPhase::kLocal:
      return "local";
  }
  return "explore";
}

MarginReading read_margin(const RunSummary& summary, FalsifyObjective objective) {
  const MonitorSummary& m = summary.monitors;
  MarginReading r;
  r.status = std::string(to_string(summary.status));
  r.admissible = m.disturbance_violations == 0;
  switch (objective) {
    case FalsifyObjective::kClearance:
      // the exact clearances at the trace rows, obstacles and robots. The between-steps lower bounds are
      // kept apart (between_steps_bound): they measure how loose the bound is along a step as much as how
      // close the robots came, so as the objective they drew the search to long steps (a 200-run search on
      // Scene 1 ended at a bound of 1.3e-7 m where the rows' clearance was 4.5 mm). A bound that cannot be
      // proven positive is still a violation: the safety monitor counts it.
      r.margin = std::min(margin_of(m.min_clearance_obstacle_m), margin_of(m.min_clearance_robot_m));
      r.between_steps_bound =
          std::min(margin_of(m.min_clearance_obstacle_between_m), margin_of(m.min_clearance_robot_between_m));
      r.violation = m.safety_violations > 0 || r.margin < 0.0;
      break;
    case FalsifyObjective::kFunnel:  // ρ − max_ℓ|e_ℓ| over the escape rows
      r.margin = margin_of(m.min_funnel_margin_m);
      r.violation = m.funnel_violations > 0 || r.margin < 0.0;
      break;
    case FalsifyObjective::kLyapunov:  // slack = −max over field steps of ΔV − ∫B − tol
      r.margin = margin_of(m.lyapunov_max_excess, -1.0);
      r.violation = m.lyapunov_violations > 0 || r.margin < 0.0;
      break;
  }
  return r;
}

MarginReading read_run_margin(const std::filesystem::path& run_dir, FalsifyObjective objective) {
  MarginReading r = read_margin(read_run_summary(run_dir), objective);
  if (objective == FalsifyObjective::kClearance) {
    const std::vector<MonitorEvent> events = read_events(run_dir / run_files::kEvents);
    r.workspace_exits = static_cast<std::size_t>(std::count_if(
        events.begin(), events.end(), [](const MonitorEvent& e) { return e.type == EventType::kLeftWorkspace; }));
    r.violation = r.violation || r.workspace_exits > 0;
  }
  return r;
}

std::size_t FalsifySpace::dimension() const {
  return robots * (disturbance_block() + (start_radius_m > 0.0 ? 2 : 0) + (gain_mismatch > 0.0 ? 1 : 0));
}

std::vector<CoordinateBlock> FalsifySpace::blocks() const {
  std::vector<CoordinateBlock> out(robots, {disturbance_block(), 0.5 * static_cast<double>(disturbance_block())});
  if (start_radius_m > 0.0) out.insert(out.end(), robots, {2, 1.0});
  if (gain_mismatch > 0.0) out.insert(out.end(), robots, {1, 1.0});
  return out;
}

DisturbanceParameters FalsifySpace::disturbance(const std::vector<double>& z, DisturbanceParameters base) const {
  base.model = "harmonic";
  base.amplitude_max = amplitude;
  base.harmonics.assign(robots, {});
  std::size_t j = 0;
  for (std::size_t i = 0; i < robots; ++i) {
    // c_i: the constant term (ω = 0, b unused), then a_ik, b_ik at kω
    DisturbanceHarmonic constant;
    constant.a_x = amplitude * z.at(j++);
    constant.a_y = amplitude * z.at(j++);
    base.harmonics[i].push_back(constant);
    for (std::size_t k = 1; k <= harmonics; ++k) {
      DisturbanceHarmonic h;
      h.omega_rad_s = static_cast<double>(k) * omega_rad_s;
      h.a_x = amplitude * z.at(j++);
      h.a_y = amplitude * z.at(j++);
      h.b_x = amplitude * z.at(j++);
      h.b_y = amplitude * z.at(j++);
      base.harmonics[i].push_back(h);
    }
  }
  return base;
}

Scene FalsifySpace::apply(const std::vector<double>& z, Scene base) const {
  if (z.size() != dimension()) throw std::invalid_argument("FalsifySpace::apply: z has the wrong dimension");
  base.parameters.disturbance = disturbance(z, base.parameters.disturbance);
  std::size_t j = robots * disturbance_block();
  if (start_radius_m > 0.0) {
    for (std::size_t i = 0; i < robots; ++i, j += 2) {
      const Vec2 w(z[j], z[j + 1]);  // the square onto the disc: radially clamped, the box's surface on its rim
      base.robots[i].start += start_radius_m * w / std::max(1.0, w.norm());
    }
  }
  if (gain_mismatch > 0.0) {
    base.parameters.plant.input_gain.assign(robots, 1.0);
    for (std::size_t i = 0; i < robots; ++i, ++j)
      base.parameters.plant.input_gain[i] = 1.0 + gain_mismatch * std::clamp(z[j], -1.0, 1.0);
  }
  return base;
}

void check_start_radius(const PreparedScene& prepared, double start_radius_m, const std::string& field) {
  const Scene& scene = prepared.scene;
  // a little beyond R: start + offset rounds, and an offset of R may land a few ulps of the map's coordinates
  // further out
  const double R = start_radius_m * (1.0 + 1e-9);
  const double sigma = scene.parameters.field.sigma_m2, sigma_o = scene.parameters.field.sigma_o_m2;
  const auto refuse = [&](std::size_t i, const std::string& why) {
    throw InputError(
        "(command line)", field,
        fmt::format("a radius within which every start stays a valid start (robot {}'s, moved by up to {} m, {})", i,
                    start_radius_m, why),
        fmt::format("{}", start_radius_m));
  };
  const Box& box = prepared.world.workspace;
  for (std::size_t i = 0; i < scene.robots.size(); ++i) {
    const RobotSpec& r = scene.robots[i];
    const double reach = r.radius_m + R;
    if (!box.contains(r.start, reach)) refuse(i, "would leave the workspace");
    if (!(prepared.world.geometry.disc_clearance({r.start, reach}).lower_m > 0.0)) refuse(i, "may touch an obstacle");
    for (std::size_t k = 0; k < prepared.cover.discs.size(); ++k) {  // d_ik at the disc's nearest point
      const Disc& d = prepared.cover.discs[k];
      const double gap = (r.start - d.center).norm() - R, s = r.radius_m + d.radius_m;
      if (!(gap > s && gap * gap - s * s - sigma_o > 0.0))
        refuse(i, fmt::format("would break d_ik > 0 for obstacle disc {}", k));
    }
    for (std::size_t j = 0; j < i; ++j) {  // d_ij with both moved towards each other
      const RobotSpec& o = scene.robots[j];
      const double gap = (r.start - o.start).norm() - 2.0 * R, s = r.radius_m + o.radius_m;
      if (!(gap > s && gap * gap - s * s - sigma > 0.0))
        refuse(i, fmt::format("would break d_ij > 0 with robot {}", j));
    }
  }
}

}  // namespace certnav
