// SUNDIALS is included only here (DESIGN §3).
#include "cvode_stepper.hpp"

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace certnav {
namespace {

// The half-width of the escape phases' band Jacobian: a robot's four states are consecutive.
constexpr sunindextype kEscapeBandwidth = 3;

void check(int flag, const char* call) {
  if (flag < 0)
    throw std::runtime_error(std::string("SUNDIALS set-up failed in ") + call + ": " + CVodeGetReturnFlagName(flag));
}

}  // namespace

struct CvodeStepper::Impl {
  OdeSystem& system;
  std::string error;        // the last message of CVODE's error handler or of the right-hand side
  StepperCounters earlier;  // counters of the phases before the current one
  long rhs_calls = 0;
  double rhs_wall_s = 0.0;
  std::vector<int> found;
  SUNContext ctx = nullptr;
  void* mem = nullptr;
  N_Vector y = nullptr;
  N_Vector q = nullptr;
  N_Vector scratch = nullptr;  // dense output
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linear = nullptr;
  SUNLinearSolver escape_linear = nullptr;  // band, for escape phases when `linear` is SPGMR
  SUNNonlinearSolver nonlinear = nullptr;

  explicit Impl(OdeSystem& s) : system(s) {}
  ~Impl() {
    if (mem != nullptr) CVodeFree(&mem);
    if (linear != nullptr) SUNLinSolFree(linear);
    if (escape_linear != nullptr) SUNLinSolFree(escape_linear);
    if (nonlinear != nullptr) SUNNonlinSolFree(nonlinear);
    if (matrix != nullptr) SUNMatDestroy(matrix);
    if (scratch != nullptr) N_VDestroy(scratch);
    if (q != nullptr) N_VDestroy(q);
    if (y != nullptr) N_VDestroy(y);
    if (ctx != nullptr) SUNContext_Free(&ctx);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
    auto* self = static_cast<Impl*>(data);
    const auto start = std::chrono::steady_clock::now();
    const bool ok = self->system.derivative(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    self->rhs_wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ++self->rhs_calls;
    if (!ok) return 1;  // recoverable
    const double* d = N_VGetArrayPointer(ydot);
    for (sunindextype k = 0; k < N_VGetLength(ydot); ++k) {
      if (!std::isfinite(d[k])) {
        self->error = "the right-hand side is not finite";
        return -1;  // unrecoverable: the run ends as integrator_failure, never silently
      }
    }
    return 0;
  }
  static int quadrature(sunrealtype t, N_Vector y, N_Vector q, void* data) {
    N_VGetArrayPointer(q)[0] = static_cast<Impl*>(data)->system.quadrature(t, N_VGetArrayPointer(y));
    return 0;
  }
  static int roots(sunrealtype t, N_Vector y, sunrealtype* g, void* data) {
    static_cast<Impl*>(data)->system.roots(t, N_VGetArrayPointer(y), g);
    return 0;
  }
  static void errors(int code, const char* module, const char* function, char* message, void* data) {
    static_cast<Impl*>(data)->error = fmt::format("{} {} (code {}): {}", module, function, code, message);
  }

  void init_roots() {
    const int count = system.root_count();
    std::vector<int> directions(static_cast<std::size_t>(count), -1);  // downward crossings only
    found.assign(static_cast<std::size_t>(count), 0);
    check(CVodeRootInit(mem, count, roots), "CVodeRootInit");
    if (count > 0) check(CVodeSetRootDirection(mem, directions.data()), "CVodeSetRootDirection");
  }
  void add_counters() {
    long steps = 0, evaluations = 0, groot = 0;
    CVodeGetNumSteps(mem, &steps);
    CVodeGetNumRhsEvals(mem, &evaluations);
    CVodeGetNumGEvals(mem, &groot);
    earlier.steps += steps;
    earlier.rhs_evaluations += evaluations;
    earlier.root_evaluations += groot;
  }
};

CvodeStepper::CvodeStepper(OdeSystem& system, const std::vector<double>& y0, const IntegratorParameters& integrator,
                           const PhaseSettings& first_phase)
    : impl_(std::make_unique<Impl>(system)) {
  Impl& cv = *impl_;
  check(SUNContext_Create(nullptr, &cv.ctx), "SUNContext_Create");
  const auto dim = static_cast<sunindextype>(y0.size());
  cv.y = N_VNew_Serial(dim, cv.ctx);
  cv.scratch = N_VNew_Serial(dim, cv.ctx);
  std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(cv.y));
  const std::string& solver = integrator.solver;
  cv.mem = CVodeCreate(solver == "adams" ? CV_ADAMS : CV_BDF, cv.ctx);
  check(CVodeInit(cv.mem, Impl::rhs, 0.0, cv.y), "CVodeInit");
  check(CVodeSetUserData(cv.mem, &cv), "CVodeSetUserData");
  check(CVodeSetErrHandlerFn(cv.mem, Impl::errors, &cv), "CVodeSetErrHandlerFn");
  check(CVodeSStolerances(cv.mem, integrator.rtol, integrator.atol), "CVodeSStolerances");
  check(CVodeSetMaxStep(cv.mem, first_phase.max_step_s), "CVodeSetMaxStep");
  check(CVodeSetMaxNumSteps(cv.mem, 1'000'000), "CVodeSetMaxNumSteps");
  check(CVodeSetStopTime(cv.mem, first_phase.stop_time_s), "CVodeSetStopTime");
  if (solver == "adams") {
    cv.nonlinear = SUNNonlinSol_FixedPoint(cv.y, 0, cv.ctx);
    check(CVodeSetNonlinearSolver(cv.mem, cv.nonlinear), "CVodeSetNonlinearSolver");
  } else if (solver == "bdf-spgmr") {
    cv.linear = SUNLinSol_SPGMR(cv.y, SUN_PREC_NONE, 0, cv.ctx);
    check(CVodeSetLinearSolver(cv.mem, cv.linear, nullptr), "CVodeSetLinearSolver");
    // Escapes switch to a direct solver: PPC is stiff near the funnel boundary, where unpreconditioned
    // Krylov iterations stall (measured: 20× more steps). In an escape every robot's acceleration depends
    // on its own state alone (PPC on its reference, its disturbance), so the Jacobian is block diagonal
    // with a 4×4 block per robot [x, y, vx, vy]: a band of half-width 3 holds every non-zero. The band
    // solver's difference quotients and elimination do the dense solver's arithmetic on those entries
    // (the same trace, byte for byte), with 7 right-hand sides per Jacobian instead of 4N and O(N) work
    // per factorization instead of O(N³) (25 robots on the Stata loop: the loop 1.85× faster).
    cv.matrix = SUNBandMatrix(dim, kEscapeBandwidth, kEscapeBandwidth, cv.ctx);
    cv.escape_linear = SUNLinSol_Band(cv.y, cv.matrix, cv.ctx);
  } else {
    cv.matrix = SUNDenseMatrix(dim, dim, cv.ctx);
    cv.linear = SUNLinSol_Dense(cv.y, cv.matrix, cv.ctx);
    check(CVodeSetLinearSolver(cv.mem, cv.linear, cv.matrix), "CVodeSetLinearSolver");
  }
  cv.q = N_VNew_Serial(1, cv.ctx);
  N_VGetArrayPointer(cv.q)[0] = 0.0;
  check(CVodeQuadInit(cv.mem, Impl::quadrature, cv.q), "CVodeQuadInit");
  check(CVodeQuadSStolerances(cv.mem, integrator.rtol, integrator.atol), "CVodeQuadSStolerances");
  check(CVodeSetQuadErrCon(cv.mem, SUNTRUE), "CVodeSetQuadErrCon");
  cv.init_roots();
}

CvodeStepper::~CvodeStepper() = default;

StepOutcome CvodeStepper::step(double t_out, double t_now) {
  Impl& cv = *impl_;
  StepOutcome out;
  out.t = t_now;
  const int flag = CVode(cv.mem, t_out, cv.y, &out.t, CV_ONE_STEP);
  out.ok = flag >= 0;
  out.root = flag == CV_ROOT_RETURN;
  if (!out.ok) out.failure = cv.error.empty() ? CVodeGetReturnFlagName(flag) : cv.error;
  return out;
}

void CvodeStepper::restart(double t, const PhaseSettings& phase) {
  Impl& cv = *impl_;
  cv.add_counters();
  check(CVodeReInit(cv.mem, t, cv.y), "CVodeReInit");
  if (cv.escape_linear != nullptr) {
    check(phase.escape ? CVodeSetLinearSolver(cv.mem, cv.escape_linear, cv.matrix)
                       : CVodeSetLinearSolver(cv.mem, cv.linear, nullptr),
          "CVodeSetLinearSolver");
  }
  check(CVodeSetMaxStep(cv.mem, phase.max_step_s), "CVodeSetMaxStep");
  N_VGetArrayPointer(cv.q)[0] = 0.0;
  check(CVodeQuadReInit(cv.mem, cv.q), "CVodeQuadReInit");
  cv.init_roots();
  check(CVodeSetStopTime(cv.mem, phase.stop_time_s), "CVodeSetStopTime");
}

const double* CvodeStepper::state() const { return N_VGetArrayPointer(impl_->y); }

std::size_t CvodeStepper::size() const { return static_cast<std::size_t>(N_VGetLength(impl_->y)); }

double CvodeStepper::quadrature() const {
  double t = 0.0;
  CVodeGetQuad(impl_->mem, &t, impl_->q);
  return N_VGetArrayPointer(impl_->q)[0];
}

const std::vector<int>& CvodeStepper::roots_found() {
  CVodeGetRootInfo(impl_->mem, impl_->found.data());
  return impl_->found;
}

double CvodeStepper::last_step() const {
  double h = 0.0;
  CVodeGetLastStep(impl_->mem, &h);
  return h;
}

int CvodeStepper::last_order() const {
  int order = 0;
  CVodeGetLastOrder(impl_->mem, &order);
  return order;
}

void CvodeStepper::dense_output(double t, int k, std::vector<double>& out) const {
  check(CVodeGetDky(impl_->mem, t, k, impl_->scratch), "CVodeGetDky");
  const double* d = N_VGetArrayPointer(impl_->scratch);
  out.assign(d, d + size());
}

StepperCounters CvodeStepper::counters() const {
  StepperCounters c = impl_->earlier;
  long steps = 0, evaluations = 0, groot = 0;
  CVodeGetNumSteps(impl_->mem, &steps);
  CVodeGetNumRhsEvals(impl_->mem, &evaluations);
  CVodeGetNumGEvals(impl_->mem, &groot);
  c.steps += steps;
  c.rhs_evaluations += evaluations;
  c.root_evaluations += groot;
  c.rhs_calls = impl_->rhs_calls;
  c.rhs_wall_s = impl_->rhs_wall_s;
  return c;
}

}  // namespace certnav
