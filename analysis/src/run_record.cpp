#include "certnav/analysis/run_record.hpp"

#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <fstream>
#include <utility>

namespace certnav {
namespace {

template <typename Enum, std::size_t N>
std::string_view name_of(const std::array<std::pair<Enum, std::string_view>, N>& names, Enum value) {
  for (const auto& [e, name] : names) {
    if (e == value) return name;
  }
  return "?";
}

template <typename Enum, std::size_t N>
std::optional<Enum> value_of(const std::array<std::pair<Enum, std::string_view>, N>& names, std::string_view text) {
  for (const auto& [e, name] : names) {
    if (name == text) return e;
  }
  return std::nullopt;
}

constexpr std::array<std::pair<RunStatus, std::string_view>, 5> kStatusNames{{
    {RunStatus::kSuccess, "success"},
    {RunStatus::kDeadlock, "deadlock"},
    {RunStatus::kTimeout, "timeout"},
    {RunStatus::kUnsafe, "unsafe"},
    {RunStatus::kIntegratorFailure, "integrator_failure"},
}};

constexpr std::array<std::pair<Method, std::string_view>, 3> kMethodNames{{
    {Method::kField, "field"},
    {Method::kHybrid, "hybrid"},
    {Method::kCentralized, "centralized"},
}};

constexpr std::array<std::pair<EventType, std::string_view>, 14> kEventNames{{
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
}};

}  // namespace

std::string_view to_string(RunStatus status) { return name_of(kStatusNames, status); }
std::optional<RunStatus> run_status_from_string(std::string_view text) { return value_of(kStatusNames, text); }
std::string_view to_string(Method method) { return name_of(kMethodNames, method); }
std::optional<Method> method_from_string(std::string_view text) { return value_of(kMethodNames, text); }
std::string_view to_string(EventType type) { return name_of(kEventNames, type); }
std::optional<EventType> event_type_from_string(std::string_view text) { return value_of(kEventNames, text); }

bool is_safety_event(EventType type) {
  return type == EventType::kUnsafe || type == EventType::kUnsafeBetweenSteps || type == EventType::kMarginZero;
}

nlohmann::json event_to_json(const MonitorEvent& e) {
  return {{"t", e.t}, {"type", std::string(to_string(e.type))}, {"robots", e.robots}, {"size", e.size}, {"detail", e.detail}};
}

std::vector<MonitorEvent> read_events(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "(file)", "a readable events.jsonl");
  std::vector<MonitorEvent> events;
  std::string line;
  long line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string where = fmt::format("line {}", line_number);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception&) {
      throw InputError(file.string(), where, "one JSON object per line");
    }
    const auto type = j.is_object() && j.contains("type") && j["type"].is_string()
                          ? event_type_from_string(j["type"].get<std::string>())
                          : std::nullopt;
    if (!type) throw InputError(file.string(), where + ": type", "one of the event types of DESIGN §5 (arrival, deadlock, unsafe, ...)");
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
      throw InputError(file.string(), where, "an event with t (number), robots (integers), size (number) and detail (text)");
    }
    events.push_back(std::move(e));
  }
  return events;
}

Scene load_resolved_scene(const std::filesystem::path& run_dir) {
  const std::string file = (run_dir / run_files::kResolvedScene).string();
  nlohmann::json resolved = parse_json_file(file);
  if (resolved.is_object()) resolved.erase("resolved");  // import figures, written for readers, not read back
  return scene_from_json(resolved, file);
}

namespace run_files {
std::string certificate(std::size_t index) { return fmt::format("certificates/escape-{:03d}.json", index); }
}  // namespace run_files

namespace trace_columns {
std::string header(std::size_t robots) {
  std::string h = "t,phase";
  for (std::size_t i = 0; i < robots; ++i) h += fmt::format(",x{0},y{0},vx{0},vy{0}", i);
  return h;
}
}  // namespace trace_columns

}  // namespace certnav
