#include "certnav/analysis/run_record.hpp"

#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"

#include <fmt/format.h>

#include <regex>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <fstream>
#include <utility>

namespace certnav {
namespace {

constexpr Named<RunStatus> kStatusNames[] = {
    {RunStatus::kSuccess, "success"},
    {RunStatus::kDeadlock, "deadlock"},
    {RunStatus::kTimeout, "timeout"},
    {RunStatus::kUnsafe, "unsafe"},
    {RunStatus::kIntegratorFailure, "integrator_failure"},
};

constexpr Named<Method> kMethodNames[] = {
    {Method::kField, "field"},
    {Method::kHybrid, "hybrid"},
    {Method::kCentralized, "centralized"},
};

constexpr Named<PlannerChoice> kPlannerNames[] = {
    {PlannerChoice::kPortfolio, "portfolio"},
    {PlannerChoice::kEst, "est"},
    {PlannerChoice::kRrtConnect, "rrt-connect"},
};

constexpr Named<EventType> kEventNames[] = {
    {EventType::kArrival, "arrival"},
    {EventType::kDeadlock, "deadlock"},
    {EventType::kUnsafe, "unsafe"},
    {EventType::kUnsafeBetweenSteps, "unsafe_between_steps"},
    {EventType::kMarginZero, "margin_zero"},
    {EventType::kLyapunovViolation, "lyapunov_violation"},
    {EventType::kDisturbanceBound, "disturbance_bound"},
    {EventType::kFunnelViolation, "funnel_violation"},
    {EventType::kEscapeCertified, "escape_certified"},
    {EventType::kEscapeRejected, "escape_rejected"},
    {EventType::kEscapeEnd, "escape_end"},
    {EventType::kPlanningBudget, "planning_budget"},
    {EventType::kEscapeCap, "escape_cap"},
    {EventType::kIntegratorFailure, "integrator_failure"},
    {EventType::kLeftWorkspace, "left_workspace"},
};

}  // namespace

std::string_view to_string(RunStatus status) { return name_in<RunStatus>(kStatusNames, status); }
std::optional<RunStatus> run_status_from_string(std::string_view text) {
  return value_in<RunStatus>(kStatusNames, text);
}
std::span<const Named<Method>> method_names() { return kMethodNames; }
std::string_view to_string(Method method) { return name_in<Method>(kMethodNames, method); }
std::optional<Method> method_from_string(std::string_view text) { return value_in<Method>(kMethodNames, text); }
std::span<const Named<PlannerChoice>> planner_choice_names() { return kPlannerNames; }
std::string_view to_string(PlannerChoice planner) { return name_in<PlannerChoice>(kPlannerNames, planner); }
std::optional<PlannerChoice> planner_choice_from_string(std::string_view text) {
  return value_in<PlannerChoice>(kPlannerNames, text);
}
std::string_view to_string(EventType type) { return name_in<EventType>(kEventNames, type); }
std::optional<EventType> event_type_from_string(std::string_view text) {
  return value_in<EventType>(kEventNames, text);
}

std::optional<PlannerChoice> default_planner(Method method) {
  switch (method) {
    case Method::kField:
      return std::nullopt;
    case Method::kHybrid:
      return PlannerChoice::kPortfolio;
    case Method::kCentralized:
      return PlannerChoice::kEst;
  }
  return std::nullopt;
}

DeadlockRules deadlock_rules_of(Method method, std::optional<PlannerChoice> planner) {
  const bool portfolio = method == Method::kHybrid && planner == PlannerChoice::kPortfolio;
  return portfolio ? DeadlockRules::kWithStallPrediction : DeadlockRules::kSpeedAndProgress;
}

std::optional<PlannerChoice> Invocation::planner_that_ran() const {
  if (method == Method::kField) return std::nullopt;
  return planner.value_or(PlannerChoice::kEst);
}

bool is_safety_event(EventType type) {
  return type == EventType::kUnsafe || type == EventType::kUnsafeBetweenSteps || type == EventType::kMarginZero;
}

nlohmann::json event_to_json(const MonitorEvent& e) {
  return {{"t", e.t},
          {"type", std::string(to_string(e.type))},
          {"robots", e.robots},
          {"size", e.size},
          {"detail", e.detail}};
}

bool has_event(const std::vector<MonitorEvent>& events, EventType type, double t) {
  return std::any_of(events.begin(), events.end(), [&](const MonitorEvent& e) { return e.type == type && e.t == t; });
}

std::vector<MonitorEvent> read_events(const std::filesystem::path& file) {
  errno = 0;
  std::ifstream in(file);
  if (!in) {
    const int error = errno;
    throw InputError(file.string(), "(file)", "a readable events.jsonl", "it " + cannot_be_opened(error));
  }
  std::vector<MonitorEvent> events;
  std::string line;
  long line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string where = fmt::format("line {}", line_number);
    const nlohmann::json j =
        parse_json_text(line, fmt::format("{}:{}", file.string(), line_number), DocumentLimits::kMaxLineBytes);
    const auto type = j.is_object() && j.contains("type") && j["type"].is_string()
                          ? event_type_from_string(j["type"].get<std::string>())
                          : std::nullopt;
    if (!type)
      throw InputError(file.string(), where + ": type",
                       "one of the event types of DESIGN §5 (arrival, deadlock, unsafe, ...)");
    MonitorEvent e;
    e.type = *type;
    try {
      // (a non-finite size is written as null)
      const auto number = [&](const char* key) { return j.at(key).is_null() ? std::nan("") : j.at(key).get<double>(); };
      e.t = number("t");
      e.robots = j.at("robots").get<std::vector<int>>();
      e.size = number("size");
      e.detail = j.at("detail").get<std::string>();
    } catch (const nlohmann::json::exception&) {
      throw InputError(file.string(), where,
                       "an event with t (number), robots (integers), size (number) and detail (text)");
    }
    events.push_back(std::move(e));
  }
  return events;
}

Scene load_resolved_scene(const std::filesystem::path& run_dir) {
  const std::string file = (run_dir / run_files::kResolvedScene).string();
  nlohmann::json resolved = parse_json_file(file);
  if (resolved.is_object()) resolved.erase("resolved");  // import figures, written for readers, not read back
  return scene_from_json(resolved, file, kRecordDefaults);
}

nlohmann::json resolved_scene_json(const Scene& scene, NeutralValues neutral) {
  nlohmann::json j = scene_to_json(scene, neutral);
  if (scene.map) j["map"]["yaml"] = std::filesystem::absolute(scene.map->yaml_path).lexically_normal().string();
  return j;
}

nlohmann::json manifest_to_json(const RunManifest& m) {
  nlohmann::json inputs = nlohmann::json::array();
  for (const RunManifest::Input& in : m.inputs)
    inputs.push_back({{"role", in.role}, {"path", in.path}, {"sha256", in.sha256}});
  nlohmann::json outputs = nlohmann::json::object();
  for (const auto& [file, digest] : m.outputs) outputs[file] = digest;
  const auto optional = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  return {{"format", "certnav-manifest/1"},
          {"certnav", m.certnav_version},
          {"inputs", inputs},
          {"invocation",
           {{"method", std::string(to_string(m.invocation.method))},
            {"law", std::string(to_string(m.invocation.law))},
            {"planner", m.invocation.planner ? std::string(to_string(*m.invocation.planner)) : std::string()},
            {"seed", m.invocation.seed},
            {"robots", m.invocation.robots},
            {"timeout_s", optional(m.invocation.timeout_s)},
            {"planning_budget_s", optional(m.invocation.planning_budget_s)},
            {"parameter_defaults", m.invocation.parameter_defaults}}},
          {"outputs", outputs}};
}

RunManifest manifest_from_json(const nlohmann::json& j, const std::string& file) {
  RunManifest m;
  const auto field = [&](const nlohmann::json& parent, const char* key, const char* where) -> const nlohmann::json& {
    if (!parent.is_object() || !parent.contains(key))
      throw InputError(file, std::string(where) + key, "present (certnav-manifest/1)");
    return parent[key];
  };
  try {
    m.certnav_version = field(j, "certnav", "").get<std::string>();
    for (const auto& in : field(j, "inputs", "").get<std::vector<nlohmann::json>>()) {
      m.inputs.push_back({field(in, "role", "inputs[].").get<std::string>(),
                          field(in, "path", "inputs[].").get<std::string>(),
                          field(in, "sha256", "inputs[].").get<std::string>()});
    }
    const nlohmann::json& call = field(j, "invocation", "");
    Invocation& run = m.invocation;
    const auto method = method_from_string(field(call, "method", "invocation.").get<std::string>());
    if (!method) throw InputError(file, "invocation.method", alternatives_in(method_names()));
    run.method = *method;
    const auto law = control_law_from_string(field(call, "law", "invocation.").get<std::string>());
    if (!law) throw InputError(file, "invocation.law", alternatives_in<ControlLaw>(kControlLawNames));
    run.law = *law;
    if (const std::string planner = field(call, "planner", "invocation.").get<std::string>(); !planner.empty()) {
      run.planner = planner_choice_from_string(planner);
      if (!run.planner)
        throw InputError(file, "invocation.planner", alternatives_in(planner_choice_names()) + " (or \"\": none)",
                         planner);
    }
    run.seed = field(call, "seed", "invocation.").get<std::uint64_t>();
    run.robots = field(call, "robots", "invocation.").get<std::size_t>();
    const auto optional = [&](const char* key) -> std::optional<double> {
      const nlohmann::json& v = field(call, key, "invocation.");
      return v.is_null() ? std::nullopt : std::optional<double>(v.get<double>());
    };
    run.timeout_s = optional("timeout_s");
    run.planning_budget_s = optional("planning_budget_s");
    run.parameter_defaults =
        checked_parameter_defaults(call.contains("parameter_defaults") ? call["parameter_defaults"].get<int>() : 1,
                                   file, "invocation.parameter_defaults");
    for (const auto& [name, digest] : field(j, "outputs", "").items())
      m.outputs.emplace_back(name, digest.get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file, "(manifest)", "certnav-manifest/1 fields of the documented types", e.what());
  }
  return m;
}

namespace run_files {
std::string certificate(std::size_t index) { return fmt::format("certificates/escape-{:03d}.json", index); }

std::filesystem::path trace_in(const std::filesystem::path& dir) {
  return !std::filesystem::exists(dir / kTrace) && std::filesystem::exists(dir / kPlainTrace) ? dir / kPlainTrace
                                                                                              : dir / kTrace;
}

bool is_run_file(const std::string& name) {
  // (what a killed run leaves: a run file's temporary, lib/atomic_file.hpp)
  static const std::regex temporary(R"(((?:certificates/)?)\.(.+)\.tmp-[0-9]+)");
  std::smatch m;
  if (std::regex_match(name, m, temporary)) return is_run_file(m[1].str() + m[2].str());
  return is_output_name(name);
}

bool is_output_name(const std::string& name) {
  for (const char* file : {kManifest, kSummary, kTrace, kPlainTrace, kEvents, kResolvedScene}) {
    if (name == file) return true;
  }
  return is_certificate(name);
}

bool is_certificate(const std::string& name) {
  static const std::regex certificate_file(R"(certificates/escape-[0-9]{3,}\.json)");
  return std::regex_match(name, certificate_file);
}
}  // namespace run_files

namespace trace_columns {
std::string header(std::size_t robots) {
  std::string h = "t,phase";
  for (std::size_t i = 0; i < robots; ++i) h += fmt::format(",x{0},y{0},vx{0},vy{0}", i);
  return h;
}
}  // namespace trace_columns

}  // namespace certnav
