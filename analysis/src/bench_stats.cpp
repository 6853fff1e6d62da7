#include "certnav/analysis/bench_stats.hpp"

#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <tuple>

namespace certnav {

std::string BenchRunSpec::id() const { return fmt::format("{}-{}-{}-s{}", scene, robots, method, seed); }

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
}  // namespace

nlohmann::json record_to_json(const BenchRecord& r) {
  nlohmann::json out = {{"id", r.spec.id()},
                        {"scene", r.spec.scene},
                        {"robots", r.spec.robots},
                        {"method", r.spec.method},
                        {"seed", r.spec.seed},
                        {"status", r.status},
                        {"check_holds", r.check_holds},
                        {"solved", r.solved},
                        {"planning_time_s", r.planning_time_s},
                        {"wall_time_s", r.wall_time_s},
                        {"sim_time_s", r.sim_time_s},
                        {"verification_time_s", r.verification_time_s},
                        {"escapes", r.escapes},
                        {"violations", r.violations},
                        {"min_clearance_obstacle_m", number_or_null(r.min_clearance_obstacle_m)},
                        {"min_clearance_robot_m", number_or_null(r.min_clearance_robot_m)},
                        {"min_funnel_margin_m", number_or_null(r.min_funnel_margin_m)},
                        {"makespan_s", number_or_null(r.makespan_s)},
                        {"flowtime_s", number_or_null(r.flowtime_s)}};
  if (r.proved) out["proved"] = *r.proved;
  if (std::isfinite(r.makespan_bound_s)) out["makespan_bound_s"] = r.makespan_bound_s;
  return out;
}

BenchRecord record_from_json(const nlohmann::json& j, const std::string& source) {
  JsonObjectReader in(j, source, "");
  BenchRecord r;
  const std::string id = in.string("id");
  r.spec.scene = in.string("scene");
  r.spec.robots = static_cast<std::size_t>(in.integer_in("robots", 1, 1000000));
  r.spec.method = in.string("method");
  r.spec.seed = static_cast<std::uint64_t>(in.integer_in("seed", 0, std::numeric_limits<long>::max()));
  if (r.spec.id() != id) throw InputError(source, "id", "scene-robots-method-sSEED matching the other fields", id);
  r.status = in.string("status");
  r.check_holds = in.boolean("check_holds");
  r.solved = in.boolean("solved");
  r.planning_time_s = in.number("planning_time_s");
  r.wall_time_s = in.number("wall_time_s");
  r.sim_time_s = in.number("sim_time_s");
  r.verification_time_s = in.number("verification_time_s");
  r.escapes = in.integer_in("escapes", 0, std::numeric_limits<long>::max());
  r.violations = in.integer_in("violations", 0, std::numeric_limits<long>::max());
  const auto optional_number = [&](const std::string& key) { return in.null(key) ? kNaN : in.number(key); };
  r.min_clearance_obstacle_m = optional_number("min_clearance_obstacle_m");
  r.min_clearance_robot_m = optional_number("min_clearance_robot_m");
  r.min_funnel_margin_m = optional_number("min_funnel_margin_m");
  // (absent from the records written before bench kept them, results/'s among them: unknown, as null)
  r.makespan_s = in.has("makespan_s") ? optional_number("makespan_s") : kNaN;
  r.flowtime_s = in.has("flowtime_s") ? optional_number("flowtime_s") : kNaN;
  if (in.has("proved")) r.proved = in.boolean("proved");
  if (in.has("makespan_bound_s")) r.makespan_bound_s = in.number("makespan_bound_s");
  in.finish();
  return r;
}

std::vector<BenchRecord> read_bench_records(const std::filesystem::path& file) {
  std::vector<BenchRecord> records;
  std::ifstream in(file);
  if (!in) return records;
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const std::string where = fmt::format("{}:{}", file.string(), number);
    const nlohmann::json j = parse_json_text(line, where, DocumentLimits::kMaxLineBytes);
    if (!j.is_object()) throw InputError(where, "(line)", "one JSON object per line, as certnav bench writes them");
    records.push_back(record_from_json(j, where));
  }
  return records;
}

double median(std::vector<double> values) {
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const std::size_t k = values.size() / 2;
  return values.size() % 2 == 1 ? values[k] : 0.5 * (values[k - 1] + values[k]);
}

namespace {
// The median and the largest of `values`; both NaN when one is unknown (NaN) or there is none.
std::pair<double, double> median_and_max(const std::vector<double>& values) {
  if (values.empty() || std::any_of(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }))
    return {kNaN, kNaN};
  return {median(values), *std::max_element(values.begin(), values.end())};
}
}  // namespace

std::vector<BenchRow> summarize(const std::vector<BenchRecord>& records) {
  std::set<std::string> ids;
  std::map<std::tuple<std::string, std::size_t, std::string>, std::vector<const BenchRecord*>> groups;
  for (const BenchRecord& r : records) {
    if (!ids.insert(r.spec.id()).second) throw InputError(r.spec.id(), "id", "each run once (overlapping shards?)");
    groups[{r.spec.scene, r.spec.robots, r.spec.method}].push_back(&r);
  }
  std::vector<BenchRow> rows;
  for (const auto& [key, group] : groups) {
    BenchRow row;
    std::tie(row.scene, row.robots, row.method) = key;
    std::vector<double> walls, makespans, flowtimes, bounds;
    for (const BenchRecord* r : group) {
      ++row.runs;
      row.violations += r->violations;
      row.escapes += r->escapes;
      if (r->status == "cap") ++row.capped;
      if (!r->check_holds && r->status != "cap" && r->status != "crash") ++row.check_failures;
      if (r->solved) {
        ++row.solved;
        row.solved_planning_s.push_back(r->planning_time_s);
        walls.push_back(r->wall_time_s);
        makespans.push_back(r->makespan_s);
        flowtimes.push_back(r->flowtime_s);
        bounds.push_back(r->makespan_bound_s);
      }
    }
    std::sort(row.solved_planning_s.begin(), row.solved_planning_s.end());
    row.median_planning_s = median(row.solved_planning_s);
    row.median_wall_s = median(walls);
    std::tie(row.median_makespan_s, row.max_makespan_s) = median_and_max(makespans);
    std::tie(row.median_flowtime_s, row.max_flowtime_s) = median_and_max(flowtimes);
    row.median_makespan_bound_s = median_and_max(bounds).first;
    rows.push_back(std::move(row));
  }
  return rows;
}

namespace {
std::string seconds(double v) { return std::isfinite(v) ? fmt::format("{:.2f}", v) : std::string("–"); }
}  // namespace

std::string rows_to_markdown(const std::vector<BenchRow>& rows) {
  std::string out =
      "| scene | robots | method | solved | capped | median planning [s] | median wall [s] | median makespan [s] | "
      "max makespan [s] | median flowtime [s] | max flowtime [s] | median makespan bound [s] | escapes | violations | "
      "check failures |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const BenchRow& r : rows) {
    out += fmt::format("| {} | {} | {} | {}/{} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", r.scene,
                       r.robots, r.method, r.solved, r.runs, r.capped, seconds(r.median_planning_s),
                       seconds(r.median_wall_s), seconds(r.median_makespan_s), seconds(r.max_makespan_s),
                       seconds(r.median_flowtime_s), seconds(r.max_flowtime_s), seconds(r.median_makespan_bound_s),
                       r.escapes, r.violations, r.check_failures);
  }
  return out;
}

std::string rows_to_csv(const std::vector<BenchRow>& rows) {
  const auto real = [](double v) { return std::isfinite(v) ? fmt::format("{:.17g}", v) : std::string(); };
  std::string out =
      "scene,robots,method,runs,solved,capped,median_planning_s,median_wall_s,median_makespan_s,max_makespan_s,"
      "median_flowtime_s,max_flowtime_s,median_makespan_bound_s,escapes,violations,check_failures\n";
  for (const BenchRow& r : rows) {
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.scene, r.robots, r.method, r.runs,
                       r.solved, r.capped, real(r.median_planning_s), real(r.median_wall_s), real(r.median_makespan_s),
                       real(r.max_makespan_s), real(r.median_flowtime_s), real(r.max_flowtime_s),
                       real(r.median_makespan_bound_s), r.escapes, r.violations, r.check_failures);
  }
  return out;
}

std::string ompl_benchmark_log(const OmplLogHeader& h, const std::vector<BenchRecord>& records) {
  static const std::vector<std::string> statuses{"success", "deadlock", "timeout", "unsafe", "integrator_failure",
                                                 "cap",     "crash"};
  std::map<std::string, std::vector<const BenchRecord*>> by_method;
  for (const BenchRecord& r : records) by_method["certnav_" + r.spec.method].push_back(&r);
  std::string out = fmt::format(
      "OMPL version 1.5.2\nExperiment {}\n0 experiment properties\nRunning on {}\nStarting at "
      "{}\n<<<|\n{}\n|>>>\n<<<|\n|>>>\n",
      h.experiment, h.host.empty() ? "UNKNOWN" : h.host, h.date, h.versions);
  out += fmt::format("0 is the random seed\n{} seconds per run\n0 MB per run\n", h.time_limit_s);
  std::size_t runs = 0;
  for (const auto& [method, group] : by_method) runs = std::max(runs, group.size());
  out += fmt::format("{} runs per planner\n{} seconds spent to collect the data\n1 enum type\nstatus", runs,
                     h.total_time_s);
  for (const std::string& s : statuses) out += "|" + s;
  out += fmt::format("\n{} planners\n", by_method.size());
  const auto real = [](double v) { return std::isfinite(v) ? fmt::format("{:.17g}", v) : std::string(); };
  for (const auto& [method, group] : by_method) {
    out += method + "\n0 common properties\n";
    out +=
        "14 properties for each run\ntime REAL\nsolved BOOLEAN\nstatus ENUM\nseed INTEGER\nwall_time REAL\nsim_time "
        "REAL\n"
        "escapes INTEGER\nviolations INTEGER\ncertified_clearance_obstacle REAL\ncertified_clearance_robot REAL\n"
        "funnel_margin REAL\nverification_time REAL\nmakespan REAL\nflowtime REAL\n";
    std::vector<const BenchRecord*> sorted = group;
    std::sort(sorted.begin(), sorted.end(),
              [](const BenchRecord* a, const BenchRecord* b) { return a->spec.seed < b->spec.seed; });
    out += fmt::format("{} runs\n", sorted.size());
    for (const BenchRecord* r : sorted) {
      const auto status = std::find(statuses.begin(), statuses.end(), r->status);
      out += fmt::format(
          "{}; {}; {}; {}; {}; {}; {}; {}; {}; {}; {}; {}; {}; {}; \n", real(r->planning_time_s), r->solved ? 1 : 0,
          status == statuses.end() ? std::string() : std::to_string(status - statuses.begin()), r->spec.seed,
          real(r->wall_time_s), real(r->sim_time_s), r->escapes, r->violations, real(r->min_clearance_obstacle_m),
          real(r->min_clearance_robot_m), real(r->min_funnel_margin_m), real(r->verification_time_s),
          real(r->makespan_s), real(r->flowtime_s));
    }
    out += ".\n";
  }
  return out;
}

}  // namespace certnav
