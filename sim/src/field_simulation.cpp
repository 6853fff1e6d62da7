// SUNDIALS is included only in sim/ (DESIGN §3).
#include "certnav/sim/field_simulation.hpp"

#include "certnav/lib/input_error.hpp"
#include "certnav/sim/disturbance.hpp"

#include "certnav/certificates/tube_certificate.hpp"
#include "certnav/lib/ppc_law.hpp"
#include "certnav/planner/escape_planner.hpp"
#include "certnav/planner/route_blockers.hpp"
#include "certnav/planner/subset_order.hpp"
#include "certnav/lib/timed_path.hpp"

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <type_traits>
#include <deque>
#include <functional>
#include <optional>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

namespace certnav {
namespace {

// Everything the CVODE callbacks need; they receive it as user data.
struct Model {
  const FieldPolicy* policy;
  double rhs_wall_s = 0.0;  // wall time inside the right-hand side (the scale table's RHS cost) ...
  long rhs_calls = 0;       // ... over this many calls (the integrator's and its linear solver's)
  const Disturbance* disturbance;
  ControlLaw law;
  std::vector<Vec2> goals;
  double goal_tolerance_m;
  double deadlock_speed_m_s;
  double lambda;
  double k_v;
  // Escape phase (PPC, DESIGN §1.3): when `escape` is set, every robot tracks a reference inside its
  // funnel — the robots of S their timed path, the others a constant x_d (holding station).
  const TimedPath* escape = nullptr;
  double escape_start = 0.0;
  std::vector<int> escape_slot;  // per robot: its index in the path, or −1 when holding station
  std::vector<Vec2> hold;
  double rho = 0.0;
  double ppc_k = 0.5;
  double ppc_kv = 0.5;
  // scratch
  std::vector<Vec2> x, v, vr, vr_dot, margins_x;
  std::vector<double> margins;
  std::string error;

  [[nodiscard]] PpcReference reference(std::size_t i, double t) const {
    if (escape_slot[i] < 0) return {hold[i], Vec2::Zero(), Vec2::Zero()};
    return escape->at(static_cast<std::size_t>(escape_slot[i]), t - escape_start);
  }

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
  // Returns false where the law is undefined (a tracking error outside its funnel): CVODE then retries
  // the step smaller (a recoverable RHS failure), so the numerical solution never jumps across.
  bool derivative(double t, const double* y, double* ydot) {
    unpack(y);
    if (escape != nullptr) {
      bool inside = true;
      for (std::size_t i = 0; i < x.size(); ++i) {
        const PpcOutput out = ppc_control(ppc_k, ppc_kv, rho, x[i], v[i], reference(i, t));
        inside = inside && out.funnel_margin_m > 0.0;
        const Vec2 a = out.u + disturbance->force(i, t, v[i]);
        ydot[4 * i] = v[i].x();
        ydot[4 * i + 1] = v[i].y();
        ydot[4 * i + 2] = a.x();
        ydot[4 * i + 3] = a.y();
      }
      return inside;
    }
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
    return true;
  }

  // B = −Σ[‖v_r‖² + (k_v/2)‖e_v‖² − λ²‖v‖²/(2k_v)] (DESIGN §1.2 with the assumed bound ‖f‖ ≤ λ‖v‖).
  double lyapunov_bound(const double* y) {
    if (escape != nullptr) return 0.0;  // the field's Lyapunov monitor covers field phases only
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
  // Escape roots: ρ − |e_ℓ| for every robot and component (the funnel boundary).
  void funnel_roots(double t, const double* y, double* g) {
    unpack(y);
    for (std::size_t i = 0; i < x.size(); ++i) {
      const Vec2 e = x[i] - reference(i, t).position;
      g[2 * i] = rho - std::fabs(e.x());
      g[2 * i + 1] = rho - std::fabs(e.y());
    }
  }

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
  const auto start = std::chrono::steady_clock::now();
  const bool ok = model->derivative(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  model->rhs_wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ++model->rhs_calls;
  if (!ok) return 1;  // recoverable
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

int root_callback(sunrealtype t, N_Vector y, sunrealtype* g, void* data) {
  auto* model = static_cast<Model*>(data);
  if (model->escape != nullptr) {
    model->funnel_roots(t, N_VGetArrayPointer(y), g);
  } else {
    model->roots(N_VGetArrayPointer(y), g);
  }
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
  SUNLinearSolver escape_linear = nullptr;  // dense, for escape phases when `linear` is SPGMR
  SUNNonlinearSolver nonlinear = nullptr;
  ~Cvode() {
    if (mem != nullptr) CVodeFree(&mem);
    if (linear != nullptr) SUNLinSolFree(linear);
    if (escape_linear != nullptr) SUNLinSolFree(escape_linear);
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

std::pair<double, double> choose_funnel(const Scene& scene, const DiscCover& cover) {
  const FieldParameters& f = scene.parameters.field;
  double sigma_tilde = std::numeric_limits<double>::infinity();    // σ̃ over robot pairs
  double sigma_tilde_o_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < scene.robots.size(); ++i) {
    const double ri = scene.robots[i].radius_m;
    sigma_tilde_o_min = std::min(sigma_tilde_o_min, sigma_tilde_o(cover, ri, f.sigma_o_m2));
    for (std::size_t j = 0; j < i; ++j) {
      const double s = ri + scene.robots[j].radius_m;
      sigma_tilde = std::min(sigma_tilde, f.sigma_m2 / (std::sqrt(s * s + f.sigma_m2) + s));
    }
  }
  const double limit = std::min(sigma_tilde_o_min, 0.5 * sigma_tilde);  // τ < σ̃_o and 2τ < σ̃
  const PpcParameters& p = scene.parameters.ppc;
  if (p.rho_m > 0.0) {
    const double tau = std::sqrt(2.0) * p.rho_m;
    if (!(tau < limit)) {
      throw InputError(scene.file, "parameters.ppc.rho_m",
                       fmt::format("a funnel with tau = sqrt(2) rho < min(sigma~_o, sigma~/2) = {:.6g} m (DESIGN 1.4)", limit),
                       fmt::format("rho = {} m, tau = {:.6g} m", p.rho_m, tau));
    }
    return {tau, p.rho_m};
  }
  const double tau = p.rho_safety_factor * limit;
  return {tau, tau / std::sqrt(2.0)};
}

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
  Model model{};
  model.policy = &policy;
  model.disturbance = &disturbance;
  model.law = options.law;
  model.goals = goals;
  model.goal_tolerance_m = params.executive.goal_tolerance_m;
  model.deadlock_speed_m_s = params.executive.deadlock_speed_m_s;
  model.lambda = params.disturbance.lambda;
  model.k_v = params.field.k_velocity;
  model.ppc_k = params.ppc.k;
  model.ppc_kv = params.ppc.k_v;
  const bool hybrid = options.method == "hybrid";
  const bool centralized = options.method == "centralized";
  const auto [tau, rho] = hybrid || centralized ? choose_funnel(scene, cover) : std::pair<double, double>{0.0, 0.0};
  model.rho = rho;
  if (hybrid && params.executive.route_cell_m > 0.0) {
    // The route grid (route_blockers.hpp) holds a cell per route_cell_m² of the workspace, and each
    // route search a cost and a parent per cell: a cell size that would need more memory than a
    // workstation has is bad input, not a crash.
    constexpr double kMaxRouteCells = 2e7;
    const Vec2 size = world.workspace.size();
    const double c = params.executive.route_cell_m;
    if (RouteGrid::cell_count(world.workspace, c) > kMaxRouteCells) {
      throw InputError(scene.file, "parameters.executive.route_cell_m",
                       fmt::format("0 (no routes) or a cell of at least {:.3g} m for this {:.4g} m x {:.4g} m workspace "
                                   "(at most {:g} grid cells)",
                                   std::sqrt(size.x() * size.y() / kMaxRouteCells), size.x(), size.y(), kMaxRouteCells),
                       fmt::format("{} m", c));
    }
  }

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
    // Escapes switch to a dense direct solver: PPC is stiff near the funnel boundary, where
    // unpreconditioned Krylov iterations stall (measured: 20× more steps).
    cv.matrix = SUNDenseMatrix(dim, dim, cv.ctx);
    cv.escape_linear = SUNLinSol_Dense(cv.y, cv.matrix, cv.ctx);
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
  // Field phases: 2n + 1 roots (arrival, low speed, margins); escapes: 2n funnel roots. All downward.
  const auto root_count = [&] { return static_cast<int>(model.escape != nullptr ? 2 * n : 2 * n + 1); };
  std::vector<int> directions(2 * n + 1, -1);
  const auto init_roots = [&] {
    check(CVodeRootInit(cv.mem, root_count(), root_callback), "CVodeRootInit");
    check(CVodeSetRootDirection(cv.mem, directions.data()), "CVodeSetRootDirection");
  };
  init_roots();

  // --- integrate, one accepted step at a time, monitoring each -----------------------------------
  const auto wall_start = std::chrono::steady_clock::now();
  SimulationResult result;
  result.arrived.assign(n, false);
  LyapunovMonitor lyapunov(100.0 * params.integrator.rtol, 100.0 * params.integrator.atol);
  std::vector<double> ydot(static_cast<std::size_t>(dim));
  N_Vector dky = N_VNew_Serial(dim, cv.ctx);
  const std::unique_ptr<std::remove_pointer_t<N_Vector>, void (*)(N_Vector)> dky_owner(dky, N_VDestroy);
  const auto state_row = [&](double time) { return TraceRow{time, std::vector<double>(y, y + dim), model.escape != nullptr}; };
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
  // Clearance lower bounds over [ta, tb] (one integrator step): from the ends and the polynomial's
  // reach; where that is inconclusive, bisect on the same polynomial (positions at the midpoint by
  // CVodeGetDky, exact clearances there) up to `depth` times.
  std::vector<double> reach_scratch(n);
  N_Vector mid_state = N_VNew_Serial(dim, cv.ctx);
  const std::unique_ptr<std::remove_pointer_t<N_Vector>, void (*)(N_Vector)> mid_owner(mid_state, N_VDestroy);
  const std::function<BetweenSteps(double, double, const ClearanceSnapshot&, const ClearanceSnapshot&, const std::vector<Vec2>&,
                                   const std::vector<Vec2>&, int)>
      prove_between = [&](double ta, double tb, const ClearanceSnapshot& ca, const ClearanceSnapshot& cb,
                          const std::vector<Vec2>& xa, const std::vector<Vec2>& xb, int depth) -> BetweenSteps {
    reach_over(tb, tb - ta, reach_scratch);
    const BetweenSteps whole = clearance_between(ca, cb, reach_scratch, xa, xb, radii);
    if ((whole.obstacle_m > 0.0 && (n < 2 || whole.robot_m > 0.0)) || depth == 0) return whole;
    const double tm = 0.5 * (ta + tb);
    check(CVodeGetDky(cv.mem, tm, 0, mid_state), "CVodeGetDky");
    const std::vector<Vec2> xm = positions(N_VGetArrayPointer(mid_state), n);
    const ClearanceSnapshot cm = measure_clearances(world.geometry, xm, radii);
    const BetweenSteps left = prove_between(ta, tm, ca, cm, xa, xm, depth - 1);
    const BetweenSteps right = prove_between(tm, tb, cm, cb, xm, xb, depth - 1);
    BetweenSteps out = left.obstacle_m < right.obstacle_m ? left : right;
    const BetweenSteps& pairs = left.robot_m < right.robot_m ? left : right;
    out.robot_m = pairs.robot_m;
    out.robot_a = pairs.robot_a;
    out.robot_b = pairs.robot_b;
    return out;
  };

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
  std::vector<int> found(2 * n + 1);

  // Progress record for the second deadlock rule (DESIGN §2.1): goal distances every half second.
  std::deque<std::pair<double, std::vector<double>>> progress;
  const auto goal_distances = [&](const std::vector<Vec2>& x) {
    std::vector<double> d(n);
    for (std::size_t i = 0; i < n; ++i) d[i] = (x[i] - goals[i]).norm();
    return d;
  };
  progress.emplace_back(0.0, goal_distances(x_prev));

  const auto say = [&](const std::string& line) {
    if (options.progress) options.progress(line);
  };
  double next_report = 100.0;  // simulated seconds between progress lines

  // --- the hybrid executive (paper Alg. 1–2) ------------------------------------------------------
  result.rho_m = rho;
  result.tau_m = tau;
  if (hybrid || centralized) {
    say(fmt::format("funnel: MinClearance tau = {:.6g} m, rho = tau/sqrt(2) = {:.6g} m (DESIGN 1.4: tau < sigma~_o, 2 tau < sigma~)", tau, rho));
  }
  std::optional<TimedPath> escape_path;
  double escape_end = 0.0;
  constexpr double kSettle_s = 1.0;  // PPC keeps tracking the path's end this long before the field resumes
  // Switch the integrator to the current phase at time t: state and time continue; the quadrature
  // (field phases only), the root functions and the stop time restart.
  long steps_before = 0, rhs_before = 0, roots_before = 0;  // counters of earlier phases (CVodeReInit resets them)
  const auto add_counters = [&] {
    long steps = 0, rhs = 0, groot = 0;
    CVodeGetNumSteps(cv.mem, &steps);
    CVodeGetNumRhsEvals(cv.mem, &rhs);
    CVodeGetNumGEvals(cv.mem, &groot);
    steps_before += steps;
    rhs_before += rhs;
    roots_before += groot;
  };
  const auto begin_phase = [&] {
    add_counters();
    check(CVodeReInit(cv.mem, t, cv.y), "CVodeReInit");
    if (cv.escape_linear != nullptr) {
      check(model.escape != nullptr ? CVodeSetLinearSolver(cv.mem, cv.escape_linear, cv.matrix)
                                    : CVodeSetLinearSolver(cv.mem, cv.linear, nullptr),
            "CVodeSetLinearSolver");
    }
    check(CVodeSetMaxStep(cv.mem, model.escape != nullptr ? std::min(params.ppc.max_step_s, params.integrator.max_step_s)
                                                          : params.integrator.max_step_s),
          "CVodeSetMaxStep");
    N_VGetArrayPointer(cv.q)[0] = 0.0;
    check(CVodeQuadReInit(cv.mem, cv.q), "CVodeQuadReInit");
    init_roots();
    check(CVodeSetStopTime(cv.mem, model.escape != nullptr ? std::min(escape_end, params.executive.timeout_s)
                                                           : params.executive.timeout_s),
          "CVodeSetStopTime");
    evaluate_field(t);
    v_prev = model.lyapunov_after_derivative();
    q_prev = 0.0;
    slow_since = std::numeric_limits<double>::quiet_NaN();
    progress.clear();
    progress.emplace_back(t, goal_distances(positions(y, n)));
  };
  // Alg. 2: subsets in heuristic order, NRobMP and MPTimeout growing, EST, exact certificate; the first
  // certified path is executed. Returns false when no subset yields one.
  bool planning_exhausted = false;  // the run's planning budget (executive.planning_budget_s) is spent
  bool escapes_exhausted = false;   // the run executed executive.max_escapes escapes
  // The arrived robots in the unarrived robots' way (route_blockers.hpp), for the subset order once single
  // robots have failed: the routes of the kRouted unarrived robots nearest their goals (the ones the
  // order's first subsets hold), blockers of the nearest first. Its time counts as planning time.
  constexpr std::size_t kRouted = 3;
  std::map<double, RouteGrid> route_grids;  // by the robots' reach r + τ
  const auto route_grid = [&](std::size_t robot) -> const RouteGrid& {
    const double reach = radii[robot] + tau;
    auto grid = route_grids.find(reach);
    if (grid == route_grids.end()) {
      grid = route_grids.try_emplace(reach, world.geometry, world.workspace, reach, params.executive.route_cell_m).first;
    }
    return grid->second;
  };
  // The robots that a route of `robot` must not pass: every robot outside `moving` (which holds `robot`),
  // with the clearance the planner requires; `robot_of` maps their indices back to robots.
  const auto route_obstacles = [&](const std::vector<Vec2>& x_now, std::size_t robot, const std::vector<int>& moving,
                                   std::vector<int>* robot_of = nullptr) {
    RouteObstacles others;
    for (std::size_t j = 0; j < n; ++j) {
      if (std::find(moving.begin(), moving.end(), static_cast<int>(j)) != moving.end()) continue;
      others.centres.push_back(x_now[j]);
      others.reach_m.push_back(radii[robot] + radii[j] + 2.0 * tau);
      if (robot_of != nullptr) robot_of->push_back(static_cast<int>(j));
    }
    return others;
  };
  const auto route_blockers = [&](const std::vector<Vec2>& x_now, const std::vector<bool>& arrived) {
    std::vector<int> blockers;
    if (!(params.executive.route_cell_m > 0.0)) return blockers;
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<int> unarrived;
    for (std::size_t i = 0; i < n; ++i) {
      if (!arrived[i]) unarrived.push_back(static_cast<int>(i));
    }
    const auto goal_distance = [&](int i) { return (x_now[static_cast<std::size_t>(i)] - goals[static_cast<std::size_t>(i)]).norm(); };
    std::stable_sort(unarrived.begin(), unarrived.end(), [&](int a, int b) { return goal_distance(a) < goal_distance(b); });
    if (unarrived.size() > kRouted) unarrived.resize(kRouted);
    for (int u : unarrived) {
      const auto ui = static_cast<std::size_t>(u);
      std::vector<int> robot_of;
      const RouteObstacles others = route_obstacles(x_now, ui, {u}, &robot_of);
      for (int k : route_grid(ui).blockers(x_now[ui], goals[ui], others)) {
        const int j = robot_of[static_cast<std::size_t>(k)];
        if (arrived[static_cast<std::size_t>(j)] && std::find(blockers.begin(), blockers.end(), j) == blockers.end()) blockers.push_back(j);
      }
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    result.planning_time_s += elapsed;
    say(fmt::format("  arrived robots in the way of robots {}: {} ({:.2f} s)", fmt::join(unarrived, ","),
                    blockers.empty() ? std::string("none") : fmt::format("{}", fmt::join(blockers, ",")), elapsed));
    return blockers;
  };
  // The route distances of the current deadlock, by subset (one per moving robot, built when the planner
  // first asks): the schedule offers a subset again with a doubled time, around the same stationary robots.
  using RouteFields = std::vector<std::optional<RouteDistance>>;
  std::map<std::vector<int>, std::shared_ptr<RouteFields>> deadlock_route_fields;
  // One planner call for the robots `subset` from x_now (Alg. 2 line 8), its certificate and, when it is
  // certified, the start of its execution. Returns true when the escape runs.
  const auto attempt = [&](const std::vector<Vec2>& x_now, const std::vector<int>& subset, double time_limit,
                           PlannerAlgorithm algorithm, double range_m, double min_step_fraction) {
    EscapeProblem problem;
    problem.geometry = &world.geometry;
    problem.field_discs = &cover.discs;
    problem.field = params.field;
    problem.positions = x_now;
    problem.goals = goals;
    problem.radii = radii;
    problem.tau_m = tau;
    problem.workspace = world.workspace;
    problem.min_progress_m = params.executive.progress_min_m;
    problem.moving = subset;
    if (hybrid && params.executive.route_cell_m > 0.0) {
      // "Closer to the goals" for approximate escapes: the route distance around the stationary robots,
      // one field per moving robot, built when the planner first asks (exact plans never do). The
      // centralized baseline keeps the Euclidean judgement (it plans once, from the starts).
      auto& fields = deadlock_route_fields[subset];
      if (!fields) fields = std::make_shared<RouteFields>(subset.size());
      problem.route_distance = [&, fields, subset](std::size_t m, const Vec2& p) {
        auto& field = (*fields)[m];
        if (!field) {
          const auto i = static_cast<std::size_t>(subset[m]);
          field = route_grid(i).distance_field(goals[i], route_obstacles(x_now, i, subset));
        }
        return field->at(p);
      };
    }
    const EscapePlan plan =
        plan_escape(problem, {algorithm, time_limit, params.executive.est_iterations_per_s, range_m, min_step_fraction});
    result.planning_time_s += plan.planning_time_s;
    PlannerCall call{t, subset, time_limit, plan.planning_time_s, plan.status, -1, false};
    if (!plan.found) {
      say(fmt::format("  {} on robots {} ({:g} s budget): {} after {:.2f} s", planner_name(algorithm), fmt::join(subset, ","),
                      time_limit, plan.status, plan.planning_time_s));
      result.planner_calls.push_back(call);
      return false;
    }
    // Certify before execution (DESIGN §2 step 3); an uncertified path is never run.
    EscapeRequest request;
    request.moving = subset;
    request.path = plan.path;
    for (std::size_t j = 0; j < n; ++j) {
      if (std::find(subset.begin(), subset.end(), static_cast<int>(j)) == subset.end()) {
        request.stationary.push_back(static_cast<int>(j));
        request.stationary_positions.push_back(x_now[j]);
      }
    }
    request.radii = radii;
    request.rho_m = rho;
    request.tau_m = tau;
    request.workspace = world.workspace;
    const TubeCertificate certificate = certify_tube(world.geometry, request);
    call.certificate = static_cast<int>(result.certificates.size());
    result.certificates.push_back(certificate_to_json(certificate));
    note({t, certificate.certified ? "escape_certified" : "escape_rejected", subset, certificate.min_margin_m,
          fmt::format("{} waypoints, witness {} robot {} other {}", plan.path.size(), certificate.worst.kind,
                      certificate.worst.robot, certificate.worst.other)});
    if (!certificate.certified) {
      result.planner_calls.push_back(call);
      return false;
    }
    call.executed = true;
    result.planner_calls.push_back(call);
    escape_path.emplace(plan.path, params.ppc.path_speed_m_s);
    model.escape = &*escape_path;
    model.escape_start = t;
    model.hold = x_now;
    model.escape_slot.assign(n, -1);
    for (std::size_t m = 0; m < subset.size(); ++m) model.escape_slot[static_cast<std::size_t>(subset[m])] = static_cast<int>(m);
    escape_end = t + escape_path->duration_s() + kSettle_s;
    ++result.escapes;
    say(fmt::format("t = {:.1f} s: escape {} certified for robots {} ({} waypoints, {:.1f} s of path, planning {:.2f} s so far)",
                    t, result.escapes, fmt::join(subset, ","), plan.path.size(), escape_path->duration_s(),
                    result.planning_time_s));
    return true;
  };
  // Alg. 2: subsets in heuristic order, NRobMP and MPTimeout growing, EST, exact certificate; the first
  // certified path is executed. Returns false when no subset yields one.
  const auto try_escape = [&](const std::vector<Vec2>& x_now) {
    if (static_cast<double>(result.escapes) >= params.executive.max_escapes) {
      escapes_exhausted = true;
      return false;
    }
    seed_planner(options.seed);
    deadlock_route_fields.clear();  // the robots stand elsewhere now
    std::vector<bool> arrived(n);
    for (std::size_t i = 0; i < n; ++i) arrived[i] = (x_now[i] - goals[i]).norm() <= params.executive.goal_tolerance_m;
    EscapeSchedule schedule(x_now, goals, arrived, static_cast<std::size_t>(params.executive.planner_initial_robots),
                            params.executive.planner_initial_timeout_s, std::max<std::size_t>(8, 2 * n),
                            [&] { return route_blockers(x_now, arrived); });
    while (const auto next = schedule.next()) {
      const double remaining = params.executive.planning_budget_s - result.planning_time_s;
      if (remaining <= 0.0) {
        planning_exhausted = true;
        return false;
      }
      if (attempt(x_now, next->robots, std::min(next->time_limit_s, remaining), PlannerAlgorithm::kEst, params.executive.est_range_m,
                  params.executive.est_min_step_fraction)) {
        return true;
      }
    }
    return false;
  };

  // The centralized baseline (DESIGN §2): one planner call for all robots in R^{2N} from the starts,
  // with the run's planning budget as its time limit; the field finishes what the path leaves.
  if (centralized) {
    seed_planner(options.seed);
    std::vector<int> everyone(n);
    for (std::size_t i = 0; i < n; ++i) everyone[i] = static_cast<int>(i);
    say(fmt::format("planning one {} path for all {} robots ({:g} s budget)", planner_name(options.planner), n,
                    params.executive.planning_budget_s));
    // The baseline keeps OMPL's own sampler, tuned as DESIGN §2 measured (range only).
    if (attempt(x_prev, everyone, params.executive.planning_budget_s, options.planner, params.executive.centralized_range_m, 1.0)) {
      begin_phase();
    } else {
      // No certified path within the cap: the baseline failed (the field alone is another method).
      note({t, "planning_budget", everyone, result.planning_time_s,
            fmt::format("no certified {} path for all robots within {} s", planner_name(options.planner),
                        params.executive.planning_budget_s)});
      planning_exhausted = true;
    }
  }

  result.status = "timeout";
  while (!(centralized && planning_exhausted) && t < params.executive.timeout_s) {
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
    if (t >= next_report) {
      std::size_t within = 0;
      for (std::size_t i = 0; i < n; ++i) within += (Vec2(y[4 * i], y[4 * i + 1]) - goals[i]).norm() <= params.executive.goal_tolerance_m ? 1U : 0U;
      say(fmt::format("t = {:.0f} s simulated, {} steps, {}/{} arrived, {} escapes", t, result.trace.size(), within, n, result.escapes));
      while (next_report <= t) next_report += 100.0;
    }
    double q = 0.0;
    {
      double tq = t;
      CVodeGetQuad(cv.mem, &tq, cv.q);
      q = N_VGetArrayPointer(cv.q)[0];
    }
    evaluate_field(t);
    if (model.escape == nullptr) {
      const double v_now = model.lyapunov_after_derivative();
      // The integrator's local error δ (per component about atol + rtol|y_k|, CVODE's error test) moves V
      // by ∇V·δ. ∇_v V = e_v and ∇_x V = −v_r − (∂v_r/∂x)ᵀ e_v. First the cheap bound without the Hessian
      // term; where it would flag a step, the full one: ∂v_r/∂x = −∇²Φ is symmetric, so (∂v_r/∂x)ᵀ e_v =
      // Dv_r[e_v], one more forward-mode AD evaluation. Beside a steep barrier that term dominates (Stata,
      // 15 robots: excesses of 1e-5 against a cheap tolerance of 1e-7). 100 covers the WRMS norm of the
      // error test (components up to √(4N) times their weight) and CVODE's error being an estimate.
      const double atol = params.integrator.atol, rtol = params.integrator.rtol;
      double propagated = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        propagated += (model.vr[i].norm() + (model.v[i] - model.vr[i]).norm()) * (atol + rtol * model.x[i].norm());
      }
      lyapunov.set_extra_tolerance(100.0 * propagated);
      if (lyapunov.excess(v_prev, q_prev, v_now, q) > 0.0) {
        std::vector<Vec2> ev(n), unused, hessian_ev;
        for (std::size_t i = 0; i < n; ++i) ev[i] = model.v[i] - model.vr[i];
        policy.reference_velocity(model.x, ev, unused, hessian_ev);
        double full = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
          full += std::sqrt(2.0) * ((model.vr[i] + hessian_ev[i]).norm() * (atol + rtol * model.x[i].norm()) +
                                    ev[i].norm() * (atol + rtol * model.v[i].norm()));
        }
        lyapunov.set_extra_tolerance(100.0 * std::max(propagated, full));
      }
      if (const auto excess = lyapunov.step(v_prev, q_prev, v_now, q)) {
        ++result.lyapunov_violations;
        note({t, "lyapunov_violation", {}, *excess, "V(t_b) - V(t_a) exceeds the integral of its bound"});
      }
      v_prev = v_now;
      q_prev = q;
    }

    // Safety at the step and, soundly, between the steps.
    const std::vector<Vec2> x_now = positions(y, n);
    const ClearanceSnapshot clear_now = clearances.measure(x_now, radii);
    record_clearance(clear_now, t);
    const double h = t - t_before;
    double last_step = 0.0;
    CVodeGetLastStep(cv.mem, &last_step);
    if (h > last_step * (1.0 + 1e-9) + 1e-12 * (1.0 + std::fabs(t))) {
      // [t_before, t] should lie within one step (one polynomial); if not, nothing is proven.
      ++result.safety_violations;
      note({t, "unsafe_between_steps", {}, h - last_step, "interval spans more than one integrator step"});
    }
    double max_speed = 0.0;
    std::vector<double> speed_now(n);
    for (std::size_t i = 0; i < n; ++i) {
      speed_now[i] = std::hypot(y[4 * i + 2], y[4 * i + 3]);
      max_speed = std::max(max_speed, speed_now[i]);
      // Disturbance assumption ‖f_i‖ ≤ λ‖v_i‖.
      const Vec2 f = disturbance.force(i, t, {y[4 * i + 2], y[4 * i + 3]});
      // (a relative 1e-9 and 1e-12 m/s² absolute: below that the comparison is rounding, not physics)
      if (f.norm() > params.disturbance.lambda * speed_now[i] * (1.0 + 1e-9) + 1e-12) {
        ++result.disturbance_violations;
        note({t, "disturbance_bound", {static_cast<int>(i)}, f.norm() - params.disturbance.lambda * speed_now[i],
              "||f_i|| exceeds lambda ||v_i||"});
      }
    }
    const BetweenSteps between = prove_between(t_before, t, clear_prev, clear_now, x_prev, x_now, 10);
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

    // An escape: the funnel (its margin at the step, and its boundary as root functions), then its end.
    if (model.escape != nullptr) {
      double margin = 1e300;
      for (std::size_t i = 0; i < n; ++i) {
        margin = std::min(margin, rho - (x_now[i] - model.reference(i, t).position).cwiseAbs().maxCoeff());
      }
      result.min_funnel_margin_m = std::min(result.min_funnel_margin_m, margin);
      bool exited = !(margin > 0.0);
      if (flag == CV_ROOT_RETURN) {
        CVodeGetRootInfo(cv.mem, found.data());
        exited = exited || std::any_of(found.begin(), found.begin() + static_cast<long>(2 * n), [](int f) { return f != 0; });
      }
      if (exited) {
        ++result.funnel_violations;
        note({t, "funnel_violation", {}, margin, "a tracking error reached the funnel boundary rho"});
        result.status = "unsafe";
        break;
      }
      if (result.safety_violations > 0) {
        result.status = "unsafe";
        break;
      }
      if (t >= escape_end - 1e-12) {
        note({t, "escape_end", {}, margin, ""});
        model.escape = nullptr;
        begin_phase();
      }
      continue;
    }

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
      std::vector<int> stuck;
      for (std::size_t i = 0; i < n; ++i) {
        if ((x_now[i] - goals[i]).norm() > params.executive.goal_tolerance_m) stuck.push_back(static_cast<int>(i));
      }
      note({t, "deadlock", stuck, max_speed,
            slow ? fmt::format("every speed below {} m/s since t = {}", params.executive.deadlock_speed_m_s, slow_since)
                 : fmt::format("no unarrived robot got {} m closer to its goal in {} s", params.executive.progress_min_m,
                               params.executive.progress_window_s)});
      say(fmt::format("t = {:.1f} s: deadlock, {}/{} arrived{}", t, n - stuck.size(), n, hybrid ? "; planning an escape" : ""));
      // Alg. 1 line 8: escape through the planner (hybrid), else the run ends here.
      if (hybrid && try_escape(x_now)) {
        begin_phase();
        continue;
      }
      result.status = planning_exhausted || escapes_exhausted ? "timeout" : "deadlock";
      if (escapes_exhausted) {
        note({t, "escape_cap", stuck, static_cast<double>(result.escapes),
              fmt::format("the run's {} escapes (executive.max_escapes) are spent", params.executive.max_escapes)});
      }
      if (planning_exhausted) {
        note({t, "planning_budget", stuck, result.planning_time_s,
              fmt::format("the run's planning budget of {} s is spent", params.executive.planning_budget_s)});
      }
      break;
    }
  }
  result.sim_time_s = t;
  result.integration_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  for (std::size_t i = 0; i < n; ++i) {
    result.arrived[i] = (Vec2(y[4 * i], y[4 * i + 1]) - goals[i]).norm() <= params.executive.goal_tolerance_m;
  }
  add_counters();
  result.steps = steps_before;
  result.rhs_evaluations = rhs_before;
  result.rhs_wall_s = model.rhs_wall_s;
  result.rhs_calls = model.rhs_calls;
  result.root_evaluations = roots_before;
  result.lyapunov_max_excess = lyapunov.max_excess();
  return result;
}

}  // namespace certnav
