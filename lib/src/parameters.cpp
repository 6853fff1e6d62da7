#include "certnav/lib/parameters.hpp"

#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace certnav {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTiny = std::numeric_limits<double>::min();  // "strictly positive"

// One numeric knob: its JSON name, the member it maps to and its valid closed range; a knob added after
// records were written may be left out of the resolved parameters at its neutral value (`omitted_at`), so
// those records keep their bytes (NaN: always written).
template <class Group>
struct NumberSpec {
  const char* name;
  double Group::*member;
  double lo;
  double hi;
  double omitted_at = std::numeric_limits<double>::quiet_NaN();
};

template <class Group>
void read_group(JsonObjectReader& parent, const char* key, Group& group, const std::vector<NumberSpec<Group>>& specs) {
  if (!parent.has(key)) return;
  JsonObjectReader reader = parent.object(key);
  for (const auto& spec : specs) {
    if (reader.has(spec.name)) group.*spec.member = reader.number_in(spec.name, spec.lo, spec.hi);
  }
  reader.finish();
}

template <class Group>
nlohmann::json write_group(const Group& group, const std::vector<NumberSpec<Group>>& specs, NeutralValues neutral) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& spec : specs) {
    if (neutral == NeutralValues::kWritten || group.*spec.member != spec.omitted_at)
      out[spec.name] = group.*spec.member;
  }
  return out;
}

const std::vector<NumberSpec<FieldParameters>>& field_specs() {
  static const std::vector<NumberSpec<FieldParameters>> specs{
      {"k_goal", &FieldParameters::k_goal, kTiny, kInf},
      {"goal_speed_m_s", &FieldParameters::goal_speed_m_s, 0.0, kInf, 0.0},
      {"k_velocity", &FieldParameters::k_velocity, kTiny, kInf},
      {"beta_bar", &FieldParameters::beta_bar, kTiny, kInf},
      {"sigma_m2", &FieldParameters::sigma_m2, kTiny, kInf},
      {"sigma_o_m2", &FieldParameters::sigma_o_m2, kTiny, kInf},
      {"sensing_m2", &FieldParameters::sensing_m2, kTiny, kInf},
      {"sensing_obstacle_m2", &FieldParameters::sensing_obstacle_m2, kTiny, kInf}};
  return specs;
}

const std::vector<NumberSpec<PpcParameters>>& ppc_specs() {
  static const std::vector<NumberSpec<PpcParameters>> specs{
      {"k", &PpcParameters::k, kTiny, kInf},
      {"k_v", &PpcParameters::k_v, kTiny, kInf},
      {"rho_m", &PpcParameters::rho_m, 0.0, kInf},
      {"rho_safety_factor", &PpcParameters::rho_safety_factor, kTiny, 1.0},
      {"path_speed_m_s", &PpcParameters::path_speed_m_s, kTiny, kInf},
      {"max_step_s", &PpcParameters::max_step_s, kTiny, kInf},
      {"stress_funnel_factor", &PpcParameters::stress_funnel_factor, 1.0, 1e6, 1.0}};
  return specs;
}

const std::vector<NumberSpec<DisturbanceParameters>>& disturbance_specs() {
  static const std::vector<NumberSpec<DisturbanceParameters>> specs{
      {"amplitude_max", &DisturbanceParameters::amplitude_max, 0.0, kInf},
      {"omega_min_rad_s", &DisturbanceParameters::omega_min_rad_s, 0.0, kInf},
      {"omega_max_rad_s", &DisturbanceParameters::omega_max_rad_s, 0.0, kInf},
      {"lambda", &DisturbanceParameters::lambda, 0.0, kInf}};
  return specs;
}

// The tolerances at most 1e-6: `certnav check` scales what it accepts of a trace — its replay's defects,
// the Lyapunov monitor's allowance — with the scene's tolerances, so a scene copy claiming looser ones
// would widen the check by as much (rtol = atol = 1e-4 let a forced detour of a robot pass). 1e-6 is the
// loosest the measurements of docs/benchmarks.md run at; the default is 1e-8.
const std::vector<NumberSpec<IntegratorParameters>>& integrator_specs() {
  static const std::vector<NumberSpec<IntegratorParameters>> specs{
      {"rtol", &IntegratorParameters::rtol, 1e-14, 1e-6},
      {"atol", &IntegratorParameters::atol, 1e-16, 1e-6},
      {"max_step_s", &IntegratorParameters::max_step_s, kTiny, kInf},
      {"max_steps", &IntegratorParameters::max_steps, 1.0, 1e12}};
  return specs;
}

const std::vector<NumberSpec<ExecutiveParameters>>& executive_specs() {
  static const std::vector<NumberSpec<ExecutiveParameters>> specs{
      {"goal_tolerance_m", &ExecutiveParameters::goal_tolerance_m, kTiny, kInf},
      {"deadlock_speed_m_s", &ExecutiveParameters::deadlock_speed_m_s, kTiny, kInf},
      {"deadlock_dwell_s", &ExecutiveParameters::deadlock_dwell_s, kTiny, kInf},
      {"progress_window_s", &ExecutiveParameters::progress_window_s, kTiny, kInf},
      {"progress_min_m", &ExecutiveParameters::progress_min_m, 0.0, kInf},
      // (omitted at its default, so that the records written before it, the paper's configuration's
      // among them, keep their bytes)
      {"stall_window_s", &ExecutiveParameters::stall_window_s, 0.0, kInf, 4.0},
      {"timeout_s", &ExecutiveParameters::timeout_s, kTiny, kInf},
      {"planner_initial_robots", &ExecutiveParameters::planner_initial_robots, 1.0, 1e6},
      {"planner_initial_timeout_s", &ExecutiveParameters::planner_initial_timeout_s, kTiny, kInf},
      {"planning_budget_s", &ExecutiveParameters::planning_budget_s, kTiny, kInf},
      {"est_iterations_per_s", &ExecutiveParameters::est_iterations_per_s, 1.0, 1e9},
      {"est_range_m", &ExecutiveParameters::est_range_m, 0.0, kInf},
      {"est_min_step_fraction", &ExecutiveParameters::est_min_step_fraction, kTiny, 1.0},
      {"centralized_range_m", &ExecutiveParameters::centralized_range_m, 0.0, kInf},
      {"route_cell_m", &ExecutiveParameters::route_cell_m, 0.0, kInf},
      {"max_escapes", &ExecutiveParameters::max_escapes, 1.0, 1e6},
      {"concurrent_escapes", &ExecutiveParameters::concurrent_escapes, 1.0, 1e6, 32.0}};
  return specs;
}

const std::vector<NumberSpec<ApproxParameters>>& approx_specs() {
  static const std::vector<NumberSpec<ApproxParameters>> specs{
      {"epsilon_m", &ApproxParameters::epsilon_m, ApproxParameters::kMinEpsilon_m, ApproxParameters::kMaxEpsilon_m},
      {"max_disc_depth_m", &ApproxParameters::max_disc_depth_m, kTiny, kInf}};
  return specs;
}

const std::vector<NumberSpec<AssumptionParameters>>& assumption_specs() {
  static const std::vector<NumberSpec<AssumptionParameters>> specs{
      {"nu_m", &AssumptionParameters::nu_m, 0.0, kInf}, {"nu_o_m", &AssumptionParameters::nu_o_m, 0.0, kInf}};
  return specs;
}

// "harmonics": one array per robot of terms {"omega_rad_s", "a": [x, y], "b": [x, y]} (docs/scene-format.md).
std::vector<std::vector<DisturbanceHarmonic>> read_harmonics(JsonObjectReader& d) {
  std::vector<std::vector<DisturbanceHarmonic>> out;
  const nlohmann::json& robots = d.array("harmonics");
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const std::string robot_field = d.element_path("harmonics", i);
    if (!robots[i].is_array()) throw InputError(d.file(), robot_field, "an array of harmonic terms");
    std::vector<DisturbanceHarmonic> terms;
    for (std::size_t k = 0; k < robots[i].size(); ++k) {
      JsonObjectReader t(robots[i][k], d.file(), robot_field + "[" + std::to_string(k) + "]");
      DisturbanceHarmonic h;
      h.omega_rad_s = t.number_in("omega_rad_s", 0.0, kInf);
      const Vec2 a = t.point("a");
      const Vec2 b = t.point("b");
      h.a_x = a.x(), h.a_y = a.y(), h.b_x = b.x(), h.b_y = b.y();
      t.finish();
      terms.push_back(h);
    }
    out.push_back(std::move(terms));
  }
  return out;
}

nlohmann::json harmonics_to_json(const std::vector<std::vector<DisturbanceHarmonic>>& harmonics) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& terms : harmonics) {
    nlohmann::json robot = nlohmann::json::array();
    for (const DisturbanceHarmonic& h : terms) {
      robot.push_back({{"omega_rad_s", h.omega_rad_s}, {"a", {h.a_x, h.a_y}}, {"b", {h.b_x, h.b_y}}});
    }
    out.push_back(std::move(robot));
  }
  return out;
}

void read_disturbance(JsonObjectReader& reader, DisturbanceParameters& disturbance) {
  JsonObjectReader d = reader.object("disturbance");
  if (d.has("model")) {
    disturbance.model = d.string("model");
    if (disturbance.model != "none" && disturbance.model != "sinusoidal" && disturbance.model != "harmonic") {
      throw InputError(d.file(), d.field("model"), "\"none\", \"sinusoidal\" or \"harmonic\"",
                       "\"" + disturbance.model + "\"");
    }
  }
  for (const auto& spec : disturbance_specs()) {
    if (d.has(spec.name)) disturbance.*spec.member = d.number_in(spec.name, spec.lo, spec.hi);
  }
  if (d.has("harmonics")) {
    if (disturbance.model != "harmonic")
      throw InputError(d.file(), d.field("harmonics"), "only with \"model\": \"harmonic\"");
    disturbance.harmonics = read_harmonics(d);
  }
  d.finish();
  if (disturbance.omega_min_rad_s > disturbance.omega_max_rad_s) {
    throw InputError(d.file(), d.field("omega_min_rad_s"), "omega_min_rad_s <= omega_max_rad_s");
  }
}

// "plant": {"input_gain": [g_0, g_1, ...]}, each g_i > 0.
void read_plant(JsonObjectReader& reader, PlantParameters& plant) {
  JsonObjectReader p = reader.object("plant");
  if (p.has("input_gain")) {
    const nlohmann::json& gains = p.array("input_gain");
    for (std::size_t i = 0; i < gains.size(); ++i) {
      if (!gains[i].is_number() || !(gains[i].get<double>() > 0.0) || !std::isfinite(gains[i].get<double>())) {
        throw InputError(p.file(), p.element_path("input_gain", i), "a finite gain > 0 (1: the model's plant)",
                         gains[i].dump());
      }
      plant.input_gain.push_back(gains[i].get<double>());
    }
  }
  p.finish();
}

}  // namespace

Parameters default_parameters(int edition) {
  if (!is_parameter_defaults(edition)) throw std::invalid_argument("no such edition of the parameters' defaults");
  Parameters p;
  if (edition <= 2) {  // the paper's gains
    p.field.k_goal = 0.01;
    p.field.goal_speed_m_s = 0.0;
  }
  if (edition == 1) p.integrator.rtol = 1e-8;
  return p;
}

int checked_parameter_defaults(int edition, const std::string& file, const std::string& field) {
  if (!is_parameter_defaults(edition)) {
    throw InputError(file, field, "an edition of the parameters' defaults, 1 to " + std::to_string(kParameterDefaults),
                     std::to_string(edition));
  }
  return edition;
}

Parameters parameters_from_json(JsonObjectReader& reader, const Parameters& defaults) {
  Parameters p = defaults;
  read_group(reader, "field", p.field, field_specs());
  read_group(reader, "ppc", p.ppc, ppc_specs());
  if (!(p.ppc.rho_safety_factor < 1.0)) {  // at 1 the funnel would reach MinClearance (DESIGN 1.4 needs τ < σ̃_o)
    throw InputError(reader.file(), reader.field("ppc") + ".rho_safety_factor", "a number in (0, 1), strictly below 1",
                     "1");
  }
  if (reader.has("disturbance")) read_disturbance(reader, p.disturbance);
  if (reader.has("plant")) read_plant(reader, p.plant);
  if (reader.has("integrator")) {
    JsonObjectReader g = reader.object("integrator");
    if (g.has("solver")) {
      p.integrator.solver = g.string("solver");
      if (p.integrator.solver != "bdf-dense" && p.integrator.solver != "bdf-spgmr" && p.integrator.solver != "adams") {
        throw InputError(g.file(), g.field("solver"), "\"bdf-dense\", \"bdf-spgmr\" or \"adams\"",
                         "\"" + p.integrator.solver + "\"");
      }
    }
    for (const auto& spec : integrator_specs()) {
      if (g.has(spec.name)) p.integrator.*spec.member = g.number_in(spec.name, spec.lo, spec.hi);
    }
    g.finish();
  }
  read_group(reader, "executive", p.executive, executive_specs());
  read_group(reader, "approx", p.approx, approx_specs());
  read_group(reader, "assumptions", p.assumptions, assumption_specs());
  reader.finish();
  return p;
}

nlohmann::json parameters_to_json(const Parameters& p, NeutralValues neutral) {
  nlohmann::json out;
  out["field"] = write_group(p.field, field_specs(), neutral);
  out["ppc"] = write_group(p.ppc, ppc_specs(), neutral);
  out["disturbance"] = write_group(p.disturbance, disturbance_specs(), neutral);
  out["disturbance"]["model"] = p.disturbance.model;
  // (only for the model that reads them: every other scene's resolved parameters keep their bytes)
  if (p.disturbance.model == "harmonic") out["disturbance"]["harmonics"] = harmonics_to_json(p.disturbance.harmonics);
  if (!p.plant.input_gain.empty()) out["plant"] = {{"input_gain", p.plant.input_gain}};  // (only when given, as above)
  out["integrator"] = write_group(p.integrator, integrator_specs(), neutral);
  out["integrator"]["solver"] = p.integrator.solver;
  out["executive"] = write_group(p.executive, executive_specs(), neutral);
  out["approx"] = write_group(p.approx, approx_specs(), neutral);
  out["assumptions"] = write_group(p.assumptions, assumption_specs(), neutral);
  return out;
}

}  // namespace certnav
