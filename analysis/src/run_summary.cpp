#include "certnav/analysis/run_summary.hpp"

#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"

#include <cmath>
#include <limits>

namespace certnav {
namespace {

constexpr double kNone = 1e300;  // MonitorSummary's "nothing measured yet"

// A number the run may have written as null: NaN (nlohmann writes a non-finite double as null), or
// "none" where null means that nothing was measured (no robot pair, no escape).
double number_or_null(JsonObjectReader& r, const std::string& key, double if_null = std::nan("")) {
  if (r.null(key)) return if_null;
  const nlohmann::json& v = r.value(key);
  if (!v.is_number()) throw InputError(r.file(), r.field(key), "a number or null", v.dump());
  return v.get<double>();
}

nlohmann::json optional_number(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

// A number or null, never absent (a summary written before the key existed is refused: no claim unread).
std::optional<double> number_if_not_null(JsonObjectReader& r, const std::string& key) {
  if (r.null(key)) return std::nullopt;
  return r.number(key);
}

nlohmann::json none_as_null(double value) { return value < 1e299 ? nlohmann::json(value) : nlohmann::json(nullptr); }

long count(JsonObjectReader& r, const std::string& key) {
  return r.integer_in(key, 0, std::numeric_limits<long>::max());
}

std::vector<std::string> strings(JsonObjectReader& r, const std::string& key) {
  const nlohmann::json& a = r.array(key);
  std::vector<std::string> out;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (!a[k].is_string()) throw InputError(r.file(), r.element_path(key, k), "a string", a[k].dump());
    out.push_back(a[k].get<std::string>());
  }
  return out;
}

std::vector<int> robot_indices(JsonObjectReader& r, const std::string& key) {
  const nlohmann::json& a = r.array(key);
  std::vector<int> out;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (!a[k].is_number_integer() || a[k].get<long long>() < -1 ||
        a[k].get<long long>() > std::numeric_limits<int>::max()) {
      throw InputError(r.file(), r.element_path(key, k), "a robot index", a[k].dump());
    }
    out.push_back(a[k].get<int>());
  }
  return out;
}

// A certificate's name: a file of the run's certificates/ folder, never a path that leaves the directory.
std::string certificate_name(JsonObjectReader& r, const std::string& key) {
  const std::string name = r.string(key);
  if (!run_files::is_certificate(name))
    throw InputError(r.file(), r.field(key), "a certificate of the run, certificates/escape-NNN.json", name);
  return name;
}

nlohmann::json robot_to_json(const RobotOutcome& r) {
  return {{"radius_m", r.radius_m},
          {"start", {r.start.x(), r.start.y()}},
          {"goal", {r.goal.x(), r.goal.y()}},
          {"arrived", r.arrived},
          {"arrival_t_s", optional_number(r.arrival_t_s)}};
}

RobotOutcome robot_from(JsonObjectReader r) {
  RobotOutcome o;
  o.radius_m = r.number("radius_m");
  o.start = r.point("start");
  o.goal = r.point("goal");
  o.arrived = r.boolean("arrived");
  o.arrival_t_s = number_if_not_null(r, "arrival_t_s");
  r.finish();
  return o;
}

nlohmann::json call_to_json(const PlannerCallRecord& c) {
  nlohmann::json j{{"t", c.t},
                   {"robots", c.robots},
                   {"time_limit_s", c.time_limit_s},
                   {"planning_time_s", c.planning_time_s},
                   {"status", c.status},
                   {"certificate", c.certificate ? nlohmann::json(*c.certificate) : nlohmann::json(nullptr)},
                   {"executed", c.executed}};
  if (!c.planner.empty()) j["planner"] = c.planner;
  return j;
}

PlannerCallRecord call_from(JsonObjectReader r) {
  PlannerCallRecord c;
  c.t = r.number("t");
  c.robots = robot_indices(r, "robots");
  c.time_limit_s = r.number("time_limit_s");
  c.planning_time_s = r.number("planning_time_s");
  c.status = r.string("status");
  if (!r.null("certificate")) c.certificate = certificate_name(r, "certificate");
  c.executed = r.boolean("executed");
  if (r.has("planner")) c.planner = r.string("planner");
  r.finish();
  return c;
}

nlohmann::json integrator_to_json(const IntegratorRecord& i) {
  return {{"steps", i.steps},
          {"rhs_evaluations", i.rhs_evaluations},
          {"rhs_per_step", i.rhs_per_step},
          {"root_evaluations", i.root_evaluations},
          {"rhs_calls", i.rhs_calls},
          {"rhs_wall_time_s", i.rhs_wall_time_s},
          {"rhs_cost_us", i.rhs_cost_us},
          {"failure", i.failure}};
}

IntegratorRecord integrator_from(JsonObjectReader r) {
  IntegratorRecord i;
  i.steps = count(r, "steps");
  i.rhs_evaluations = count(r, "rhs_evaluations");
  i.rhs_per_step = r.number("rhs_per_step");
  i.root_evaluations = count(r, "root_evaluations");
  i.rhs_calls = count(r, "rhs_calls");
  i.rhs_wall_time_s = r.number("rhs_wall_time_s");
  i.rhs_cost_us = r.number("rhs_cost_us");
  i.failure = r.string("failure");
  r.finish();
  return i;
}

DiscCoverRecord cover_from(JsonObjectReader r) {
  DiscCoverRecord c;
  c.disc_count = static_cast<std::size_t>(count(r, "disc_count"));
  c.epsilon_m = r.number("epsilon_m");
  if (r.has("coverage")) {
    const std::string coverage = r.string("coverage");
    if (coverage != "certified" && coverage != "failed")
      throw InputError(r.file(), r.field("coverage"), "\"certified\" or \"failed\"", coverage);
    c.coverage_certified = coverage == "certified";
    c.hausdorff_bound_m = r.number("hausdorff_bound_m");
  }
  r.finish();
  return c;
}

void monitors_to_json(nlohmann::json& s, const MonitorSummary& m, bool pairs) {
  namespace f = summary_fields;
  s[f::kMinClearanceObstacle] = m.min_clearance_obstacle_m;
  s[f::kMinClearanceObstacleRobot] = m.min_clearance_obstacle_robot;
  s[f::kMinClearanceRobot] = pairs ? nlohmann::json(m.min_clearance_robot_m) : nlohmann::json(nullptr);
  s[f::kMinClearanceRobotPair] = {m.min_clearance_robot_pair[0], m.min_clearance_robot_pair[1]};
  s[f::kMinClearanceObstacleBetween] = m.min_clearance_obstacle_between_m;
  s[f::kMinClearanceRobotBetween] = pairs ? nlohmann::json(m.min_clearance_robot_between_m) : nlohmann::json(nullptr);
  s[f::kLyapunovViolations] = m.lyapunov_violations;
  s[f::kLyapunovMaxExcess] = m.lyapunov_max_excess;
  s[f::kSafetyViolations] = m.safety_violations;
  s[f::kDisturbanceViolations] = m.disturbance_violations;
  s[f::kFunnelViolations] = m.funnel_violations;
  s[f::kMinFunnelMargin] = none_as_null(m.min_funnel_margin_m);
}

MonitorSummary monitors_from(JsonObjectReader& r) {
  namespace f = summary_fields;
  MonitorSummary m;
  m.min_clearance_obstacle_m = number_or_null(r, f::kMinClearanceObstacle);
  m.min_clearance_obstacle_robot =
      static_cast<int>(r.integer_in(f::kMinClearanceObstacleRobot, -1, std::numeric_limits<int>::max()));
  m.min_clearance_robot_m = number_or_null(r, f::kMinClearanceRobot, kNone);
  const std::vector<int> pair = robot_indices(r, f::kMinClearanceRobotPair);
  if (pair.size() != 2) throw InputError(r.file(), r.field(f::kMinClearanceRobotPair), "two robot indices [i, j]");
  m.min_clearance_robot_pair = {pair[0], pair[1]};
  m.min_clearance_obstacle_between_m = number_or_null(r, f::kMinClearanceObstacleBetween);
  m.min_clearance_robot_between_m = number_or_null(r, f::kMinClearanceRobotBetween, kNone);
  m.lyapunov_violations = count(r, f::kLyapunovViolations);
  m.lyapunov_max_excess = number_or_null(r, f::kLyapunovMaxExcess);
  m.safety_violations = count(r, f::kSafetyViolations);
  m.disturbance_violations = count(r, f::kDisturbanceViolations);
  m.funnel_violations = count(r, f::kFunnelViolations);
  m.min_funnel_margin_m = number_or_null(r, f::kMinFunnelMargin, kNone);
  return m;
}

}  // namespace

std::vector<const PlannerCallRecord*> RunSummary::executed_calls() const {
  std::vector<const PlannerCallRecord*> out;
  if (planner_calls) {
    for (const PlannerCallRecord& c : *planner_calls) {
      if (c.executed) out.push_back(&c);
    }
  }
  return out;
}

nlohmann::json to_json(const RunSummary& r) {
  namespace f = summary_fields;
  nlohmann::json s;
  s[f::kFormat] = RunSummary::kFormat;
  s[f::kScene] = r.scene;
  s[f::kStatus] = std::string(to_string(r.status));
  s[f::kMethod] = std::string(to_string(r.method));
  s[f::kPlanner] = r.planner ? nlohmann::json(std::string(to_string(*r.planner))) : nlohmann::json(nullptr);
  s[f::kSeed] = r.seed;
  nlohmann::json robots = nlohmann::json::array();
  for (const RobotOutcome& robot : r.robots) robots.push_back(robot_to_json(robot));
  s[f::kRobots] = robots;
  s[f::kSimTime] = r.sim_time_s;
  s[f::kMakespan] = optional_number(r.makespan_s);
  s[f::kFlowtime] = optional_number(r.flowtime_s);
  s[f::kWallTime] = r.wall_time_s;
  s[f::kIntegrationWallTime] = r.integration_wall_time_s;
  s[f::kRealTimeFactor] = r.real_time_factor;
  s[f::kPlanningTime] = r.planning_time_s;
  s[f::kEscapes] = r.escapes;
  monitors_to_json(s, r.monitors, r.robots.size() > 1);
  s[f::kCertificates] = r.certificates;
  if (r.funnel) {
    s[f::kRho] = r.funnel->rho_m;
    s[f::kTau] = r.funnel->tau_m;
  }
  if (r.planner_calls) {
    nlohmann::json calls = nlohmann::json::array();
    for (const PlannerCallRecord& c : *r.planner_calls) calls.push_back(call_to_json(c));
    s[f::kPlannerCalls] = calls;
  }
  s[f::kIntegrator] = integrator_to_json(r.integrator);
  s[f::kTrace] = {{"file", r.trace.file}, {"rows", r.trace.rows}, {"sampling", r.trace.sampling}};
  if (r.disc_cover) {
    nlohmann::json cover{{"disc_count", r.disc_cover->disc_count}, {"epsilon_m", r.disc_cover->epsilon_m}};
    if (r.disc_cover->coverage_certified) {
      cover["coverage"] = *r.disc_cover->coverage_certified ? "certified" : "failed";
      cover["hausdorff_bound_m"] = r.disc_cover->hausdorff_bound_m.value_or(std::nan(""));
    }
    s[f::kDiscCover] = cover;
  }
  s[f::kVersions] = r.versions;
  s[f::kParameters] = parameters_to_json(r.parameters);
  // Only when there are any: a run without warnings keeps the summary it always had, byte for byte.
  if (!r.warnings.empty()) s[f::kWarnings] = r.warnings;
  return s;
}

RunSummary run_summary_from_json(const nlohmann::json& document, const std::string& file) {
  namespace f = summary_fields;
  JsonObjectReader s(document, file, "");
  RunSummary r;
  if (const std::string format = s.string(f::kFormat); format != RunSummary::kFormat) {
    throw InputError(file, f::kFormat, std::string("\"") + RunSummary::kFormat + "\"", format);
  }
  r.scene = s.string(f::kScene);
  const std::string status = s.string(f::kStatus);
  const auto parsed_status = run_status_from_string(status);
  if (!parsed_status)
    throw InputError(file, f::kStatus, "success, deadlock, timeout, unsafe or integrator_failure", status);
  r.status = *parsed_status;
  const std::string method = s.string(f::kMethod);
  const auto parsed_method = method_from_string(method);
  if (!parsed_method) throw InputError(file, f::kMethod, alternatives_in(method_names()), method);
  r.method = *parsed_method;
  if (!s.null(f::kPlanner)) {
    const std::string planner = s.string(f::kPlanner);
    r.planner = planner_choice_from_string(planner);
    if (!r.planner) throw InputError(file, f::kPlanner, alternatives_in(planner_choice_names()) + " or null", planner);
  }
  r.seed = s.unsigned_integer(f::kSeed);
  const nlohmann::json& robots = s.array(f::kRobots);
  for (std::size_t k = 0; k < robots.size(); ++k)
    r.robots.push_back(robot_from(JsonObjectReader(robots[k], file, s.element_path(f::kRobots, k))));
  r.sim_time_s = number_or_null(s, f::kSimTime);
  r.makespan_s = number_if_not_null(s, f::kMakespan);
  r.flowtime_s = number_if_not_null(s, f::kFlowtime);
  r.wall_time_s = s.number(f::kWallTime);
  r.integration_wall_time_s = s.number(f::kIntegrationWallTime);
  r.real_time_factor = number_or_null(s, f::kRealTimeFactor);
  r.planning_time_s = s.number(f::kPlanningTime);
  r.escapes = count(s, f::kEscapes);
  r.monitors = monitors_from(s);
  r.certificates = strings(s, f::kCertificates);
  for (std::size_t k = 0; k < r.certificates.size(); ++k) {
    if (!run_files::is_certificate(r.certificates[k])) {
      throw InputError(file, s.element_path(f::kCertificates, k),
                       "a certificate of the run, certificates/escape-NNN.json", r.certificates[k]);
    }
  }
  if (s.has(f::kRho) || s.has(f::kTau)) r.funnel = FunnelRecord{s.number(f::kRho), s.number(f::kTau)};
  if (s.has(f::kPlannerCalls)) {
    const nlohmann::json& calls = s.array(f::kPlannerCalls);
    r.planner_calls.emplace();
    for (std::size_t k = 0; k < calls.size(); ++k) {
      r.planner_calls->push_back(call_from(JsonObjectReader(calls[k], file, s.element_path(f::kPlannerCalls, k))));
    }
  }
  r.integrator = integrator_from(s.object(f::kIntegrator));
  {
    JsonObjectReader t = s.object(f::kTrace);
    r.trace.file = t.string("file");
    r.trace.rows = static_cast<std::size_t>(count(t, "rows"));
    r.trace.sampling = t.string("sampling");
    t.finish();
  }
  if (s.has(f::kDiscCover)) r.disc_cover = cover_from(s.object(f::kDiscCover));
  {
    const nlohmann::json& versions = s.value(f::kVersions);
    if (!versions.is_object()) throw InputError(file, f::kVersions, "an object of library versions", versions.dump());
    for (const auto& [name, version] : versions.items()) {
      if (!version.is_string())
        throw InputError(file, std::string(f::kVersions) + "." + name, "a version string", version.dump());
    }
    r.versions = versions;
  }
  {
    JsonObjectReader p = s.object(f::kParameters);
    r.parameters = parameters_from_json(p, record_defaults());
  }
  if (s.has(f::kWarnings)) r.warnings = strings(s, f::kWarnings);
  s.finish();
  return r;
}

RunSummary read_run_summary(const std::filesystem::path& run_dir) {
  const std::string file = (run_dir / run_files::kSummary).string();
  return run_summary_from_json(parse_json_file(file), file);
}

std::vector<std::optional<double>> arrival_times(const std::vector<MonitorEvent>& events, std::size_t robots) {
  std::vector<std::optional<double>> out(robots);
  for (const MonitorEvent& e : events) {
    if (e.type != EventType::kArrival || e.robots.size() != 1 || e.robots[0] < 0) continue;
    const auto i = static_cast<std::size_t>(e.robots[0]);
    if (i < robots && !out[i]) out[i] = e.t;
  }
  return out;
}

MakespanFlowtime makespan_and_flowtime(RunStatus status, double end_t_s,
                                       const std::vector<std::optional<double>>& arrivals) {
  if (status != RunStatus::kSuccess) return {};
  MakespanFlowtime out{end_t_s, 0.0};
  for (const std::optional<double>& t : arrivals) {
    if (!t) {
      out.flowtime_s.reset();
      break;
    }
    *out.flowtime_s += *t;
  }
  return out;
}

}  // namespace certnav
