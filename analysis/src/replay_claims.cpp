#include "replay_claims.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace certnav {

ClaimsAndMeasurements solution_claim(const FaithfulnessFindings& f, double lambda) {
  ClaimsAndMeasurements out;
  using B = FaithfulnessBounds;
  const auto line = [&](const char* name, const PhaseProof& p, double delta) {
    if (p.intervals == 0) return;
    out.measurements.push_back(fmt::format(
        "closed loop, {}: {:.3f}% of {:.6g} s proven within {:g} m/s^2 of the seed's disturbance at every instant "
        "({} of {} knot intervals, {} pieces); the {} others ({} with a switch of the law's branch) are windows of "
        "{:.3g} s in all, the largest defect in them proven between {:.3g} and {:.3g} m/s^2, and at most {:.3g} m/s of "
        "velocity carried by them in all; the disturbance that makes X exact is proven admissible, ||f*_i|| <= lambda "
        "||v_i||, on {:.3f}% of the robot-time; lambda* = {:.3g} where a robot moves (at least the deadlock speed), "
        "against lambda = {:g}",
        name, p.span_s > 0.0 ? 100.0 * p.proven_s / p.span_s : 100.0, p.span_s, delta, p.proven, p.intervals, p.pieces,
        p.intervals - p.proven, p.switching, p.span_s - p.proven_s, p.unproven_lower, p.window_bound, p.window_impulse,
        100.0 * p.admissible_share, p.lambda_star, lambda));
  };
  line("field phases", f.field, B::kDefectField_m_s2);
  line("escapes", f.escape, B::kDefectEscape_m_s2);
  const auto unproven = [](const PhaseProof& p) { return p.span_s - p.proven_s; };
  const bool whole = f.ran && f.field.proven == f.field.intervals && f.escape.proven == f.escape.intervals;
  const bool near = f.row_deviation_m <= B::kRowDeviation_m && f.row_deviation_m_s <= B::kRowDeviation_m_s;
  std::string detail;
  if (!f.ran) {
    detail = "nothing is proven of rows whose times do not increase";
  } else {
    detail = fmt::format(
        "X (piecewise quintic, C2 within each phase) {} a solution of the recorded closed loop with a disturbance "
        "within "
        "{:g} m/s^2 (field) and {:g} m/s^2 (escapes) of the seed's at every instant{}; every row within {:.3g} m and "
        "{:.3g} m/s of X (at most {:g} m and {:g} m/s)",
        whole && near ? "is proven" : "is not proven", B::kDefectField_m_s2, B::kDefectEscape_m_s2,
        whole ? fmt::format(" ({} pieces)", f.field.pieces + f.escape.pieces)
              : fmt::format(": {:.3g} s of the field and {:.3g} s of the escapes are not proven, the largest defect "
                            "there proven above {:.3g} m/s^2",
                            unproven(f.field), unproven(f.escape),
                            std::max(f.field.unproven_lower, f.escape.unproven_lower)),
        f.row_deviation_m, f.row_deviation_m_s, B::kRowDeviation_m, B::kRowDeviation_m_s);
  }
  if (std::isfinite(f.refuted_at_s))
    detail += fmt::format("; the proof stopped there, at t = {:.6g} s", f.refuted_at_s);
  out.add("closed_loop.solution", whole && near, detail);
  return out;
}

ClaimsAndMeasurements replay_claims(const ReplayFindings& f, std::size_t robots, const FaithfulnessFindings* proof,
                                    bool proof_diagnostic, const std::vector<MonitorEvent>& events) {
  ClaimsAndMeasurements out;
  const MonitorSummary& m = f.monitors;
  // The cubic replay's defects per step, in tolerances: what the integrator left between two rows. A
  // measurement: closed_loop.solution proves the trajectory, whatever the rows' layout.
  const auto defect = [&](const char* what, const StepDefect& d) {
    out.measurements.push_back(
        fmt::format("replay, {} defect per step in tolerances: median {:.3g}, 90% {:.3g}, largest {:.3g} at row {}",
                    what, d.quantile(0.5), d.quantile(0.9), d.max, d.row));
  };
  defect("position (x' = v)", f.position);
  defect("velocity, field steps,", f.velocity_field);
  defect("velocity, escape steps,", f.velocity_escape);
  out.add("replay.defined", f.undefined_steps == 0,
          fmt::format("{} steps where the law is undefined (outside a funnel)", f.undefined_steps));
  // On X, the trajectory closed_loop.solution is about: clearance is 1-Lipschitz in a robot's centre, so X's is
  // at least the cubic's less E = sup ‖X − H‖ (twice that for a pair), H's proven at and between the rows.
  const auto on_x = [&](double rows, double between, double share) {
    if (proof == nullptr) return std::pair{true, std::string("; on X not proven (check --skip-proof)")};
    const double lower = std::min(rows, between) - share * proof->cubic_distance_m;
    return std::pair{
        lower > 0.0,
        fmt::format("; {:.6g} m on X, the proven solution{} (the cubic within {:.3g} m of X)", lower,
                    std::isfinite(proof->refuted_at_s) ? ", as far as it is examined" : "", proof->cubic_distance_m)};
  };
  const auto obstacles_on_x = on_x(m.min_clearance_obstacle_m, m.min_clearance_obstacle_between_m, 1.0);
  out.add(
      "safety.obstacles",
      m.min_clearance_obstacle_m > 0.0 && m.min_clearance_obstacle_between_m > 0.0 && obstacles_on_x.first,
      fmt::format("min exact clearance {:.6g} m at the rows, {:.6g} m proven between them on the cubic (robot {}){}",
                  m.min_clearance_obstacle_m, m.min_clearance_obstacle_between_m, m.min_clearance_obstacle_robot,
                  obstacles_on_x.second));
  if (robots > 1) {
    const auto robots_on_x = on_x(m.min_clearance_robot_m, m.min_clearance_robot_between_m, 2.0);
    out.add("safety.robots",
            m.min_clearance_robot_m > 0.0 && m.min_clearance_robot_between_m > 0.0 && robots_on_x.first,
            fmt::format("min clearance {:.6g} m at the rows, {:.6g} m proven between them on the cubic{}",
                        m.min_clearance_robot_m, m.min_clearance_robot_between_m, robots_on_x.second));
  }
  out.add("safety.steps", m.safety_violations == 0,
          fmt::format("{} safety findings (clearance, steps longer than the integrator's cap)", m.safety_violations));
  const bool left_claimed = std::any_of(events.begin(), events.end(),
                                        [](const MonitorEvent& e) { return e.type == EventType::kLeftWorkspace; });
  // Between the rows too: the margin is 1-Lipschitz in a robot's centre, so X's is at least the cubic's less E.
  const auto inside_on_x = on_x(f.min_workspace_margin_m, f.min_workspace_margin_m, 1.0);
  out.add(
      "workspace", f.workspace_violations == 0 && !left_claimed && f.min_workspace_margin_m > 0.0 && inside_on_x.first,
      f.workspace_violations > 0 ? f.first_workspace_violation
      : left_claimed
          ? std::string("events.jsonl has a left_workspace event, but every disc is inside the workspace at every row")
          : fmt::format("every disc inside the workspace at every row; its margin proven at least {:.6g} m between "
                        "them on the cubic (the step ending at row {}){}",
                        f.min_workspace_margin_m, f.min_workspace_row, inside_on_x.second));
  // On X: the proof bounds a field piece only where every barrier margin in sensing range is proven at least
  // 1e-12 m² over it (lib's closed_loop_series forms a barrier's series nowhere else), so field phases proven
  // whole, from the first row to the last, keep every d_ij, d_ik of X positive at every instant.
  // (with --skip-proof or the diagnostic --proof-from the check cannot pass: the rows' margins alone decide)
  const bool diagnostic = proof == nullptr || proof_diagnostic;
  const bool field_on_x =
      !diagnostic && proof->ran && !std::isfinite(proof->refuted_at_s) && proof->field.proven == proof->field.intervals;
  out.add(
      "barrier_margins", f.min_barrier_margin > 0.0 && (diagnostic || field_on_x),
      fmt::format("min d_ij, d_ik {:.6g} over the field rows and phase switches (row {}){}", f.min_barrier_margin,
                  f.min_barrier_row,
                  proof == nullptr ? "; on X not proven (check --skip-proof)"
                  : diagnostic     ? "; on X not proven (check --proof-from, a diagnostic)"
                  : field_on_x     ? "; at least 1e-12 m^2 on X at every instant of the field phases (with "
                                     "closed_loop.solution)"
                               : "; on X not proven (closed_loop.solution does not hold over the whole field phases)"));
  out.add("lyapunov", m.lyapunov_violations == 0,
          fmt::format("{} steps where V(t_b) - V(t_a) exceeds the integral of its bound with the actual disturbance "
                      "(largest excess {:.3g})",
                      m.lyapunov_violations, m.lyapunov_max_excess));
  out.add("disturbance", m.disturbance_violations == 0,
          fmt::format("{} rows where ||f_i|| > lambda ||v_i||", m.disturbance_violations));
  out.add("funnel", m.funnel_violations == 0,
          m.min_funnel_margin_m < 1e299
              ? fmt::format("min margin rho - |e| {:.6g} m over the escape rows", m.min_funnel_margin_m)
              : "no escape rows");
  return out;
}

std::vector<ClaimVerdict> claimed_monitor_claims(const MonitorSummary& c, const ReplayFindings& f, std::size_t robots,
                                                 const std::vector<MonitorEvent>& events) {
  ClaimsAndMeasurements out;
  const MonitorSummary& m = f.monitors;
  const auto same = [](double a, double b) { return a == b || std::fabs(a - b) <= 1e-12 * (1.0 + std::fabs(b)); };
  out.add("summary.min_clearance_obstacle_m",
          same(c.min_clearance_obstacle_m, m.min_clearance_obstacle_m) &&
              c.min_clearance_obstacle_robot == m.min_clearance_obstacle_robot,
          fmt::format("claimed {:.17g} (robot {}), recomputed {:.17g} (robot {})", c.min_clearance_obstacle_m,
                      c.min_clearance_obstacle_robot, m.min_clearance_obstacle_m, m.min_clearance_obstacle_robot));
  if (robots > 1) {
    out.add("summary.min_clearance_robot_m",
            same(c.min_clearance_robot_m, m.min_clearance_robot_m) &&
                c.min_clearance_robot_pair == m.min_clearance_robot_pair,
            fmt::format("claimed {:.17g} (robots {}, {}), recomputed {:.17g} (robots {}, {})", c.min_clearance_robot_m,
                        c.min_clearance_robot_pair[0], c.min_clearance_robot_pair[1], m.min_clearance_robot_m,
                        m.min_clearance_robot_pair[0], m.min_clearance_robot_pair[1]));
  }
  const bool escapes = m.min_funnel_margin_m < 1e299;
  const bool claimed_escapes = c.min_funnel_margin_m < 1e299;
  out.add(
      "summary.min_funnel_margin",
      escapes == claimed_escapes && (!escapes || same(c.min_funnel_margin_m, m.min_funnel_margin_m)),
      fmt::format("claimed {}, recomputed {}", claimed_escapes ? fmt::format("{:.17g}", c.min_funnel_margin_m) : "none",
                  escapes ? fmt::format("{:.17g}", m.min_funnel_margin_m) : "none"));
  // Claimed violations: the summary's counts, the events, and the replay must all say zero.
  const auto count_events = [&](auto predicate) { return std::count_if(events.begin(), events.end(), predicate); };
  struct Count {
    const char* key;
    long claim;
    long found;
    long events;
  };
  const Count counts[] = {
      {summary_fields::kSafetyViolations, c.safety_violations, m.safety_violations,
       count_events([](const MonitorEvent& e) { return is_safety_event(e.type); })},
      {summary_fields::kLyapunovViolations, c.lyapunov_violations, m.lyapunov_violations,
       count_events([](const MonitorEvent& e) { return e.type == EventType::kLyapunovViolation; })},
      {summary_fields::kDisturbanceViolations, c.disturbance_violations, m.disturbance_violations,
       count_events([](const MonitorEvent& e) { return e.type == EventType::kDisturbanceBound; })},
      {summary_fields::kFunnelViolations, c.funnel_violations, m.funnel_violations,
       count_events([](const MonitorEvent& e) { return e.type == EventType::kFunnelViolation; })},
  };
  for (const Count& k : counts) {
    out.add(std::string("summary.") + k.key, k.claim == 0 && k.events == 0 && k.found == 0,
            fmt::format("claimed {}, {} in events.jsonl, {} recomputed", k.claim, k.events, k.found));
  }
  return out.verdicts;
}

}  // namespace certnav
