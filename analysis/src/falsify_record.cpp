#include "certnav/analysis/falsify_record.hpp"

#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <fstream>

namespace certnav {
namespace {

constexpr long kMaxCount = std::numeric_limits<long>::max();

// A margin as written: a finite number, or null for one that nothing monitored (or that is not finite).
nlohmann::json margin_json(double m) { return std::isfinite(m) ? nlohmann::json(m) : nlohmann::json(nullptr); }
double margin_from(JsonObjectReader& r, const std::string& key) { return r.null(key) ? kNoMargin : r.number(key); }
std::size_t count(JsonObjectReader& r, const std::string& key) {
  return static_cast<std::size_t>(r.integer_in(key, 0, kMaxCount));
}

}  // namespace

nlohmann::json to_json(const FalsifyRunRecord& r) {
  return {{"run", r.run},
          {"phase", r.phase},
          {"z", r.z},
          {"margin", margin_json(r.margin)},
          {"between_steps_bound", margin_json(r.between_steps_bound)},
          {"violation", r.violation},
          {"admissible", r.admissible},
          {"status", r.status},
          {"left_workspace", r.left_workspace},
          {"scene", r.scene}};
}

FalsifyRunRecord falsify_run_from_json(const nlohmann::json& line, const std::string& where) {
  JsonObjectReader r(line, where, "");
  FalsifyRunRecord run;
  run.run = count(r, "run");
  run.phase = r.string("phase");
  const nlohmann::json& z = r.array("z");
  for (std::size_t k = 0; k < z.size(); ++k) {
    if (!z[k].is_number()) throw InputError(where, r.element_path("z", k), "a number", z[k].dump());
    run.z.push_back(z[k].get<double>());
  }
  run.margin = margin_from(r, "margin");
  if (r.has("between_steps_bound"))
    run.between_steps_bound = margin_from(r, "between_steps_bound");  // (absent in older outputs)
  run.violation = r.boolean("violation");
  run.admissible = r.boolean("admissible");
  run.status = r.string("status");
  if (r.has("left_workspace")) run.left_workspace = count(r, "left_workspace");  // (absent before exits were counted)
  run.scene = r.string("scene");
  r.finish();
  return run;
}

std::vector<FalsifyRunRecord> read_falsify_runs(const std::filesystem::path& file) {
  errno = 0;
  std::ifstream in(file);
  if (!in) {
    const int error = errno;
    throw InputError(file.string(), "(file)",
                     "the search's runs, one JSON object per line, as certnav falsify writes them",
                     "it " + cannot_be_opened(error));
  }
  std::vector<FalsifyRunRecord> runs;
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const std::string where = fmt::format("{}:{}", file.string(), number);
    FalsifyRunRecord run = falsify_run_from_json(parse_json_text(line, where, DocumentLimits::kMaxLineBytes), where);
    if (run.run != runs.size()) {
      throw InputError(where, "run", fmt::format("{} (runs numbered in order from 0)", runs.size()),
                       std::to_string(run.run));
    }
    runs.push_back(std::move(run));
  }
  return runs;
}

nlohmann::json to_json(const FalsifyRecord& f) {
  const FalsifyRecord::Space& s = f.space;
  const FalsifyRecord::Worst& w = f.worst;
  return {
      {"format", FalsifyRecord::kFormat},
      {"scene", f.scene},
      {"method", std::string(to_string(f.method))},
      {"law", std::string(to_string(f.law))},
      {"robots", f.robots},
      {"seed", f.seed},
      {"objective", f.objective},
      {"search", f.search},
      {"budget_runs", f.budget_runs},
      {"runs", f.runs},
      {"mode", f.stress ? "stress" : "admissible"},
      {"stress", {{"lambda_factor", f.stress_lambda_factor}, {"funnel_factor", f.stress_funnel_factor}}},
      {"space",
       {{"model", "harmonic"},
        {"harmonics", s.harmonics},
        {"omega_rad_s", s.omega_rad_s},
        {"amplitude", s.amplitude},
        {"lambda", s.lambda},
        {"dimension", s.dimension},
        {"start_radius_m", s.start_radius_m},
        {"gain_mismatch", s.gain_mismatch}}},
      {"timeout_s", f.timeout_s ? nlohmann::json(*f.timeout_s) : nlohmann::json(nullptr)},
      {"violation", f.violation()},
      {"first_violation_run", f.first_violation_run ? nlohmann::json(*f.first_violation_run) : nlohmann::json(nullptr)},
      {"worst",
       {{"run", w.run},
        {"margin", margin_json(w.margin)},
        {"between_steps_bound", margin_json(w.between_steps_bound)},
        {"status", w.status},
        {"left_workspace", w.left_workspace},
        {"dir", "worst"}}},
      {"verdict", f.violation() ? "violation found" : "no violation"},
      {"wall_time_s", f.wall_time_s}};
}

FalsifyRecord falsify_record_from_json(const nlohmann::json& document, const std::string& file) {
  JsonObjectReader in(document, file, "");
  FalsifyRecord f;
  if (const std::string format = in.string("format"); format != FalsifyRecord::kFormat) {
    throw InputError(file, "format", std::string("\"") + FalsifyRecord::kFormat + "\"", format);
  }
  f.scene = in.string("scene");
  const std::string method = in.string("method");
  const auto parsed_method = method_from_string(method);
  if (!parsed_method) throw InputError(file, "method", alternatives_in(method_names()), method);
  f.method = *parsed_method;
  const std::string law = in.string("law");
  const auto parsed_law = control_law_from_string(law);
  if (!parsed_law) throw InputError(file, "law", alternatives_in<ControlLaw>(kControlLawNames), law);
  f.law = *parsed_law;
  f.robots = count(in, "robots");
  f.seed = in.unsigned_integer("seed");
  f.objective = in.string("objective");
  f.search = in.string("search");
  f.budget_runs = count(in, "budget_runs");
  f.runs = count(in, "runs");
  const std::string mode = in.string("mode");
  if (mode != "admissible" && mode != "stress") throw InputError(file, "mode", "\"admissible\" or \"stress\"", mode);
  f.stress = mode == "stress";
  if (in.has("stress")) {  // (searches written before the stress modes name none)
    JsonObjectReader stress = in.object("stress");
    f.stress_lambda_factor = stress.number("lambda_factor");
    f.stress_funnel_factor = stress.number("funnel_factor");
    stress.finish();
  }
  {
    JsonObjectReader space = in.object("space");
    if (const std::string model = space.string("model"); model != "harmonic")
      throw InputError(file, "space.model", "\"harmonic\"", model);
    f.space.harmonics = count(space, "harmonics");
    f.space.omega_rad_s = space.number("omega_rad_s");
    f.space.amplitude = space.number("amplitude");
    f.space.lambda = space.number("lambda");
    f.space.dimension = count(space, "dimension");
    // (searches written before these options name none of them)
    if (space.has("start_radius_m")) f.space.start_radius_m = space.number("start_radius_m");
    if (space.has("gain_mismatch")) f.space.gain_mismatch = space.number("gain_mismatch");
    space.finish();
  }
  if (!in.null("timeout_s")) f.timeout_s = in.positive("timeout_s");
  const bool violation = in.boolean("violation");
  if (!in.null("first_violation_run")) f.first_violation_run = count(in, "first_violation_run");
  if (violation != f.violation()) throw InputError(file, "violation", "true exactly when first_violation_run is set");
  {
    JsonObjectReader worst = in.object("worst");
    f.worst.run = count(worst, "run");
    f.worst.margin = margin_from(worst, "margin");
    f.worst.between_steps_bound = margin_from(worst, "between_steps_bound");
    f.worst.status = worst.string("status");
    if (worst.has("left_workspace")) f.worst.left_workspace = count(worst, "left_workspace");
    if (const std::string dir = worst.string("dir"); dir != "worst")
      throw InputError(file, "worst.dir", "\"worst\"", dir);
    worst.finish();
  }
  if (const std::string verdict = in.string("verdict"); verdict != (violation ? "violation found" : "no violation")) {
    throw InputError(file, "verdict", violation ? "\"violation found\"" : "\"no violation\"", verdict);
  }
  f.wall_time_s = in.number("wall_time_s");
  in.finish();
  if (f.worst.run >= f.runs)
    throw InputError(file, "worst.run", fmt::format("a run below {}", f.runs), std::to_string(f.worst.run));
  if (f.first_violation_run && *f.first_violation_run >= f.runs) {
    throw InputError(file, "first_violation_run", fmt::format("a run below {}", f.runs),
                     std::to_string(*f.first_violation_run));
  }
  return f;
}

}  // namespace certnav
