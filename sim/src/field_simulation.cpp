// SUNDIALS is included only in sim/ (DESIGN §3).
#include "certnav/sim/field_simulation.hpp"

#include "certnav/lib/input_error.hpp"
#include "certnav/sim/disturbance.hpp"

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <type_traits>
#include <deque>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace certnav {
namespace {

// Everything the CVODE callbacks need; they receive it as user data.
struct Model {
  const FieldPolicy* policy;
  const Disturbance* disturbance;
  ControlLaw law;
  std::vector<Vec2> goals;
  double goal_tolerance_m;
  double deadlock_speed_m_s;
  double lambda;
  double k_v;
  // scratch
  std::vector<Vec2> x, v, vr, vr_dot, margins_x;
  std::vector<double> margins;
  std::string error;

  void unpack(const double* y) {
    const std::size_t n = goals.size();
    x.resize(n);
    v.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = {y[4 * i], y[4 * i + 1]};
      v[i] = {y[4 * i + 2], y[4 * i + 3]};
    }
  }

  // ẏ = [v, u + f] with u the field law (DESIGN §1.2) and f the disturbance.
  void derivative(double t, const double* y, double* ydot) {
    unpack(y);
    policy->reference_velocity(x, v, vr, vr_dot);
    const double kv = policy->parameters().k_velocity;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const Vec2 ev = v[i] - vr[i];
      const Vec2 u = law == ControlLaw::kCorrected ? Vec2(vr_dot[i] + vr[i] - kv * ev) : Vec2(vr_dot[i] - vr[i] - kv * ev);
      const Vec2 a = u + disturbance->force(i, t, v[i]);
      ydot[4 * i] = v[i].x();
      ydot[4 * i + 1] = v[i].y();
      ydot[4 * i + 2] = a.x();
      ydot[4 * i + 3] = a.y();
    }
  }

  // B = −Σ[‖v_r‖² + (k_v/2)‖e_v‖² − λ²‖v‖²/(2k_v)] (DESIGN §1.2 with the assumed bound ‖f‖ ≤ λ‖v‖).
  double lyapunov_bound(const double* y) {
    unpack(y);
    policy->reference_velocity(x, v, vr, vr_dot);
    const double kv = policy->parameters().k_velocity;
    double b = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      b -= vr[i].squaredNorm() + 0.5 * kv * (v[i] - vr[i]).squaredNorm() - lambda * lambda * v[i].squaredNorm() / (2.0 * kv);
    }
    return b;
  }

  // V = Φ + ½Σ‖e_v‖², using v_r from the last derivative() at the same state.
  double lyapunov_after_derivative() {
    double value = policy->potential(x);
    for (std::size_t i = 0; i < x.size(); ++i) value += 0.5 * (v[i] - vr[i]).squaredNorm();
    return value;
  }

  // Roots: [0, n) arrival ‖γ_i‖² − tol²; n low speed max‖v_i‖² − δ²; [n+1, 2n+1) margins min d.
  void roots(const double* y, double* g) {
    unpack(y);
    const std::size_t n = x.size();
    double speed2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      g[i] = (x[i] - goals[i]).squaredNorm() - goal_tolerance_m * goal_tolerance_m;
      speed2 = std::max(speed2, v[i].squaredNorm());
    }
    g[n] = speed2 - deadlock_speed_m_s * deadlock_speed_m_s;
    policy->min_margins(x, margins);
    for (std::size_t i = 0; i < n; ++i) g[n + 1 + i] = margins[i];
  }
};

int rhs_callback(sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
  auto* model = static_cast<Model*>(data);
  model->derivative(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  const double* d = N_VGetArrayPointer(ydot);
  for (sunindextype k = 0; k < N_VGetLength(ydot); ++k) {
    if (!std::isfinite(d[k])) {
      model->error = "the right-hand side is not finite";
      return -1;  // unrecoverable: the run ends as integrator_failure, never silently
    }
  }
  return 0;
}

int quadrature_callback(sunrealtype, N_Vector y, N_Vector q, void* data) {
  N_VGetArrayPointer(q)[0] = static_cast<Model*>(data)->lyapunov_bound(N_VGetArrayPointer(y));
  return 0;
}

int root_callback(sunrealtype, N_Vector y, sunrealtype* g, void* data) {
  static_cast<Model*>(data)->roots(N_VGetArrayPointer(y), g);
  return 0;
}

void error_callback(int code, const char* module, const char* function, char* message, void* data) {
  auto* model = static_cast<Model*>(data);
  model->error = fmt::format("{} {} (code {}): {}", module, function, code, message);
}

// RAII ownership of the SUNDIALS objects.
struct Cvode {
  SUNContext ctx = nullptr;
  void* mem = nullptr;
  N_Vector y = nullptr;
  N_Vector q = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linear = nullptr;
  SUNNonlinearSolver nonlinear = nullptr;
  ~Cvode() {
    if (mem != nullptr) CVodeFree(&mem);
    if (linear != nullptr) SUNLinSolFree(linear);
    if (nonlinear != nullptr) SUNNonlinSolFree(nonlinear);
    if (matrix != nullptr) SUNMatDestroy(matrix);
    if (q != nullptr) N_VDestroy(q);
    if (y != nullptr) N_VDestroy(y);
    if (ctx != nullptr) SUNContext_Free(&ctx);
  }
};

void check(int flag, const char* call) {
  if (flag < 0) throw std::runtime_error(std::string("SUNDIALS set-up failed in ") + call + ": " + CVodeGetReturnFlagName(flag));
}

std::vector<Vec2> positions(const double* y, std::size_t n) {
  std::vector<Vec2> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = {y[4 * i], y[4 * i + 1]};
  return x;
}

}  // namespace

void check_field_start(const Scene& scene, const DiscCover& cover) {
  const FieldParameters& p = scene.parameters.field;
  for (std::size_t i = 0; i < scene.robots.size(); ++i) {
    const RobotSpec& r = scene.robots[i];
    for (std::size_t k = 0; k < cover.discs.size(); ++k) {
      const Disc& d = cover.discs[k];
      const double s = r.radius_m + d.radius_m;
      const double margin = (r.start - d.center).squaredNorm() - s * s - p.sigma_o_m2;
      if (!(margin > 0.0)) {
        throw InputError(scene.file, fmt::format("robots[{}].start", i),
                         fmt::format("d_ik > 0 for every obstacle disc (paper §II-A1, sigma_o = {} m2)", p.sigma_o_m2),
                         fmt::format("d = {:.4g} m2 for disc {} at [{:.4g}, {:.4g}] r {:.4g}", margin, k, d.center.x(),
                                     d.center.y(), d.radius_m));
      }
    }
    for (std::size_t j = 0; j < i; ++j) {
      const double s = r.radius_m + scene.robots[j].radius_m;
      const double margin = (r.start - scene.robots[j].start).squaredNorm() - s * s - p.sigma_m2;
      if (!(margin > 0.0)) {
        throw InputError(scene.file, fmt::format("robots[{}].start", i),
                         fmt::format("d_ij > 0 with robot {} (sigma = {} m2)", j, p.sigma_m2), fmt::format("{:.4g} m2", margin));
      }
    }
  }
}

SimulationResult simulate_field(const Scene& scene, const World& world, const DiscCover& cover,
                                const SimulationOptions& options) {
  const Parameters& params = scene.parameters;
  const std::size_t n = scene.robots.size();
  std::vector<double> radii;
  std::vector<Vec2> goals;
  for (const RobotSpec& r : scene.robots) {
    radii.push_back(r.radius_m);
    goals.push_back(r.goal);
  }
  const FieldPolicy policy(params.field, radii, goals, cover.discs);
  const Disturbance disturbance(params.disturbance, n, options.seed);
  Model model{&policy, &disturbance, options.law, goals, params.executive.goal_tolerance_m,
              params.executive.deadlock_speed_m_s, params.disturbance.lambda, params.field.k_velocity,
              {}, {}, {}, {}, {}, {}, {}};

  // --- set up CVODES ---------------------------------------------------------------------------
  Cvode cv;
  check(SUNContext_Create(nullptr, &cv.ctx), "SUNContext_Create");
  const auto dim = static_cast<sunindextype>(4 * n);
  cv.y = N_VNew_Serial(dim, cv.ctx);
  double* y = N_VGetArrayPointer(cv.y);
  for (std::size_t i = 0; i < n; ++i) {
    y[4 * i] = scene.robots[i].start.x();
    y[4 * i + 1] = scene.robots[i].start.y();
    y[4 * i + 2] = 0.0;  // the robots start at rest
    y[4 * i + 3] = 0.0;
  }
  const std::string& solver = params.integrator.solver;
  cv.mem = CVodeCreate(solver == "adams" ? CV_ADAMS : CV_BDF, cv.ctx);
  check(CVodeInit(cv.mem, rhs_callback, 0.0, cv.y), "CVodeInit");
  check(CVodeSetUserData(cv.mem, &model), "CVodeSetUserData");
  check(CVodeSetErrHandlerFn(cv.mem, error_callback, &model), "CVodeSetErrHandlerFn");
  check(CVodeSStolerances(cv.mem, params.integrator.rtol, params.integrator.atol), "CVodeSStolerances");
  check(CVodeSetMaxStep(cv.mem, params.integrator.max_step_s), "CVodeSetMaxStep");
  check(CVodeSetMaxNumSteps(cv.mem, 1'000'000), "CVodeSetMaxNumSteps");
  check(CVodeSetStopTime(cv.mem, params.executive.timeout_s), "CVodeSetStopTime");
  if (solver == "adams") {
    cv.nonlinear = SUNNonlinSol_FixedPoint(cv.y, 0, cv.ctx);
    check(CVodeSetNonlinearSolver(cv.mem, cv.nonlinear), "CVodeSetNonlinearSolver");
  } else if (solver == "bdf-spgmr") {
    cv.linear = SUNLinSol_SPGMR(cv.y, SUN_PREC_NONE, 0, cv.ctx);
    check(CVodeSetLinearSolver(cv.mem, cv.linear, nullptr), "CVodeSetLinearSolver");
  } else {
    cv.matrix = SUNDenseMatrix(dim, dim, cv.ctx);
    cv.linear = SUNLinSol_Dense(cv.y, cv.matrix, cv.ctx);
    check(CVodeSetLinearSolver(cv.mem, cv.linear, cv.matrix), "CVodeSetLinearSolver");
  }
  cv.q = N_VNew_Serial(1, cv.ctx);
  N_VGetArrayPointer(cv.q)[0] = 0.0;
  check(CVodeQuadInit(cv.mem, quadrature_callback, cv.q), "CVodeQuadInit");
  check(CVodeQuadSStolerances(cv.mem, params.integrator.rtol, params.integrator.atol), "CVodeQuadSStolerances");
  check(CVodeSetQuadErrCon(cv.mem, SUNTRUE), "CVodeSetQuadErrCon");
  const int root_count = static_cast<int>(2 * n + 1);
  check(CVodeRootInit(cv.mem, root_count, root_callback), "CVodeRootInit");
  std::vector<int> directions(static_cast<std::size_t>(root_count), -1);  // all: crossing downward
  check(CVodeSetRootDirection(cv.mem, directions.data()), "CVodeSetRootDirection");

  // --- integrate, one accepted step at a time, monitoring each -----------------------------------
  const auto wall_start = std::chrono::steady_clock::now();
  SimulationResult result;
  result.arrived.assign(n, false);
  LyapunovMonitor lyapunov(100.0 * params.integrator.rtol, 100.0 * params.integrator.atol);
  std::vector<double> ydot(static_cast<std::size_t>(dim));
  N_Vector dky = N_VNew_Serial(dim, cv.ctx);
  const std::unique_ptr<std::remove_pointer_t<N_Vector>, void (*)(N_Vector)> dky_owner(dky, N_VDestroy);
  const auto state_row = [&](double t) { return TraceRow{t, std::vector<double>(y, y + dim)}; };
  // The field at the current state (v_r, kept in the model for V).
  const auto evaluate_field = [&](double time) { model.derivative(time, y, ydot.data()); };
  // Proven reach of each robot over [t − h, t] along the integrator's interpolating polynomial, from its
  // derivatives at t (CVodeGetDky, orders 1..q of the last step).
  std::vector<std::vector<Vec2>> derivatives(n);
  const auto reach_over = [&](double time, double h, std::vector<double>& reach) {
    int order = 0;
    CVodeGetLastOrder(cv.mem, &order);
    for (auto& d : derivatives) d.assign(static_cast<std::size_t>(order), Vec2::Zero());
    for (int k = 1; k <= order; ++k) {
      check(CVodeGetDky(cv.mem, time, k, dky), "CVodeGetDky");
      const double* dk = N_VGetArrayPointer(dky);
      for (std::size_t i = 0; i < n; ++i) derivatives[i][static_cast<std::size_t>(k - 1)] = {dk[4 * i], dk[4 * i + 1]};
    }
    for (std::size_t i = 0; i < n; ++i) reach[i] = polynomial_reach(derivatives[i], h);
  };
  ClearanceCache clearances(world.geometry, n);
  const auto note = [&](MonitorEvent e) { result.events.push_back(std::move(e)); };

  double t = 0.0;
  evaluate_field(0.0);
  double v_prev = model.lyapunov_after_derivative();
  double q_prev = 0.0;
  std::vector<Vec2> x_prev = positions(y, n);
  ClearanceSnapshot clear_prev = clearances.measure(x_prev, radii);
  result.trace.push_back(state_row(0.0));
  const auto record_clearance = [&](const ClearanceSnapshot& c, double time) {
    const double obstacle = c.min_obstacle();
    if (obstacle < result.min_clearance_obstacle_m) {
      result.min_clearance_obstacle_m = obstacle;
      result.min_clearance_obstacle_robot = c.min_obstacle_robot();
    }
    if (c.robot_m < result.min_clearance_robot_m) {
      result.min_clearance_robot_m = c.robot_m;
      result.min_clearance_robot_pair[0] = c.robot_a;
      result.min_clearance_robot_pair[1] = c.robot_b;
    }
    if (!(obstacle > 0.0)) {
      ++result.safety_violations;
      note({time, "unsafe", {c.min_obstacle_robot()}, obstacle, "robot disc meets the exact obstacles"});
    }
    if (n > 1 && !(c.robot_m > 0.0)) {
      ++result.safety_violations;
      note({time, "unsafe", {c.robot_a, c.robot_b}, c.robot_m, "robot discs overlap"});
    }
  };
  record_clearance(clear_prev, 0.0);
  // Start of the current low-speed spell, when one is running (NaN otherwise).
  double slow_since = std::numeric_limits<double>::quiet_NaN();
  std::vector<int> found(static_cast<std::size_t>(root_count));

  // Progress record for the second deadlock rule (DESIGN §2.1): goal distances every half second.
  std::deque<std::pair<double, std::vector<double>>> progress;
  const auto goal_distances = [&](const std::vector<Vec2>& x) {
    std::vector<double> d(n);
    for (std::size_t i = 0; i < n; ++i) d[i] = (x[i] - goals[i]).norm();
    return d;
  };
  progress.emplace_back(0.0, goal_distances(x_prev));

  result.status = "timeout";
  while (t < params.executive.timeout_s) {
    const double t_before = t;
    const int flag = CVode(cv.mem, params.executive.timeout_s, cv.y, &t, CV_ONE_STEP);
    const bool stalled_time = flag >= 0 && !(t > t_before);
    if (stalled_time || static_cast<double>(result.trace.size()) > params.integrator.max_steps) {
      result.status = "integrator_failure";
      result.failure = stalled_time ? fmt::format("time does not advance past t = {} (step size underflow)", t)
                                    : fmt::format("more than {} steps (CV_TOO_MUCH_WORK) at t = {}", params.integrator.max_steps, t);
      note({t, "integrator_failure", {}, 0.0, result.failure});
      break;
    }
    if (flag < 0) {
      result.status = "integrator_failure";
      result.failure = model.error.empty() ? CVodeGetReturnFlagName(flag) : model.error;
      note({t, "integrator_failure", {}, 0.0, result.failure});
      break;
    }
    result.trace.push_back(state_row(t));
    double q = 0.0;
    {
      double tq = t;
      CVodeGetQuad(cv.mem, &tq, cv.q);
      q = N_VGetArrayPointer(cv.q)[0];
    }
    evaluate_field(t);
    const double v_now = model.lyapunov_after_derivative();
    if (const auto excess = lyapunov.step(v_prev, q_prev, v_now, q)) {
      ++result.lyapunov_violations;
      note({t, "lyapunov_violation", {}, *excess, "V(t_b) - V(t_a) exceeds the integral of its bound"});
    }
    v_prev = v_now;
    q_prev = q;

    // Safety at the step and, soundly, between the steps.
    const std::vector<Vec2> x_now = positions(y, n);
    const ClearanceSnapshot clear_now = clearances.measure(x_now, radii);
    record_clearance(clear_now, t);
    const double h = t - t_before;
    double last_step = 0.0;
    CVodeGetLastStep(cv.mem, &last_step);
    if (h > last_step * (1.0 + 1e-9)) {
      // [t_before, t] should lie within one step (one polynomial); if not, nothing is proven.
      ++result.safety_violations;
      note({t, "unsafe_between_steps", {}, h - last_step, "interval spans more than one integrator step"});
    }
    std::vector<double> travel(n);
    reach_over(t, h, travel);
    double max_speed = 0.0;
    std::vector<double> speed_now(n);
    for (std::size_t i = 0; i < n; ++i) {
      speed_now[i] = std::hypot(y[4 * i + 2], y[4 * i + 3]);
      max_speed = std::max(max_speed, speed_now[i]);
      // Disturbance assumption ‖f_i‖ ≤ λ‖v_i‖.
      const Vec2 f = disturbance.force(i, t, {y[4 * i + 2], y[4 * i + 3]});
      if (f.norm() > params.disturbance.lambda * speed_now[i] * (1.0 + 1e-12) + 1e-300) {
        ++result.disturbance_violations;
        note({t, "disturbance_bound", {static_cast<int>(i)}, f.norm() - params.disturbance.lambda * speed_now[i],
              "||f_i|| exceeds lambda ||v_i||"});
      }
    }
    const BetweenSteps between = clearance_between(clear_prev, clear_now, travel, x_prev, x_now, radii);
    result.min_clearance_obstacle_between_m = std::min(result.min_clearance_obstacle_between_m, between.obstacle_m);
    result.min_clearance_robot_between_m = std::min(result.min_clearance_robot_between_m, between.robot_m);
    if (!(between.obstacle_m > 0.0)) {
      ++result.safety_violations;
      note({t, "unsafe_between_steps", {between.obstacle_robot}, between.obstacle_m, "obstacle clearance not proven between steps"});
    }
    if (n > 1 && !(between.robot_m > 0.0)) {
      ++result.safety_violations;
      note({t, "unsafe_between_steps", {between.robot_a, between.robot_b}, between.robot_m, "robot clearance not proven between steps"});
    }
    clear_prev = clear_now;
    x_prev = x_now;

    // Events located by the root functions.
    if (flag == CV_ROOT_RETURN) {
      CVodeGetRootInfo(cv.mem, found.data());
      for (std::size_t i = 0; i < n; ++i) {
        if (found[i] != 0 && !result.arrived[i]) {
          result.arrived[i] = true;
          note({t, "arrival", {static_cast<int>(i)}, 0.0, ""});
        }
        if (found[n + 1 + i] != 0) {
          ++result.safety_violations;
          note({t, "margin_zero", {static_cast<int>(i)}, 0.0, "a barrier margin d_ij or d_ik reached zero"});
          result.status = "unsafe";
        }
      }
      if (found[n] != 0) slow_since = t;
    }
    if (result.status == "unsafe" || result.safety_violations > 0) {
      result.status = "unsafe";
      break;
    }
    bool all_arrived = true;
    for (std::size_t i = 0; i < n; ++i) {
      const bool within = (x_now[i] - goals[i]).norm() <= params.executive.goal_tolerance_m;
      if (within && !result.arrived[i]) {
        result.arrived[i] = true;
        note({t, "arrival", {static_cast<int>(i)}, 0.0, ""});
      }
      all_arrived = all_arrived && within;
    }
    if (all_arrived) {
      result.status = "success";
      break;
    }
    // Alg. 1 line 3, "detect deadlock": not all arrived and every speed below δ for the dwell time.
    if (max_speed >= params.executive.deadlock_speed_m_s) slow_since = std::numeric_limits<double>::quiet_NaN();
    if (t - progress.back().first >= 0.5) progress.emplace_back(t, goal_distances(x_now));
    while (progress.size() > 1 && t - progress[1].first >= params.executive.progress_window_s) progress.pop_front();
    bool stalled = false;
    if (t - progress.front().first >= params.executive.progress_window_s) {
      stalled = true;
      const std::vector<double> now = goal_distances(x_now);
      for (std::size_t i = 0; i < n && stalled; ++i) {
        const bool unarrived = now[i] > params.executive.goal_tolerance_m;
        stalled = !unarrived || progress.front().second[i] - now[i] < params.executive.progress_min_m;
      }
    }
    const bool slow = !std::isnan(slow_since) && t - slow_since >= params.executive.deadlock_dwell_s;
    if (slow || stalled) {
      result.status = "deadlock";
      std::vector<int> stuck;
      for (std::size_t i = 0; i < n; ++i) {
        if ((x_now[i] - goals[i]).norm() > params.executive.goal_tolerance_m) stuck.push_back(static_cast<int>(i));
      }
      note({t, "deadlock", stuck, max_speed,
            slow ? fmt::format("every speed below {} m/s since t = {}", params.executive.deadlock_speed_m_s, slow_since)
                 : fmt::format("no unarrived robot got {} m closer to its goal in {} s", params.executive.progress_min_m,
                               params.executive.progress_window_s)});
      break;
    }
  }
  result.sim_time_s = t;
  result.integration_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  for (std::size_t i = 0; i < n; ++i) {
    result.arrived[i] = (Vec2(y[4 * i], y[4 * i + 1]) - goals[i]).norm() <= params.executive.goal_tolerance_m;
  }
  long steps = 0, rhs = 0, groot = 0;
  CVodeGetNumSteps(cv.mem, &steps);
  CVodeGetNumRhsEvals(cv.mem, &rhs);
  CVodeGetNumGEvals(cv.mem, &groot);
  result.steps = steps;
  result.rhs_evaluations = rhs;
  result.root_evaluations = groot;
  result.lyapunov_max_excess = lyapunov.max_excess();
  return result;
}

}  // namespace certnav
