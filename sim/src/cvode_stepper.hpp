#pragma once
// The only door to SUNDIALS (DESIGN §3): CVODES integrating an OdeSystem one accepted step at a time,
// with error control, one quadrature state, root functions located by CVODE's root finder (all on
// downward crossings) and dense output (the step's interpolating polynomial and its derivatives).
// The SUNDIALS objects are owned here (RAII); nothing of SUNDIALS appears in this header.

#include "certnav/lib/ode_system.hpp"
#include "certnav/lib/parameters.hpp"

#include <memory>
#include <string>
#include <vector>

namespace certnav {

/// \brief What changes between phases: the linear solver (an escape's PPC is stiff near the funnel
/// boundary, where unpreconditioned Krylov iterations stall), the step cap and the stop time.
/// `escape` (with bdf-spgmr) solves with a band matrix of half-width 3: the system's state must be four
/// values per robot and, in that phase, each robot's derivative a function of its own four alone
/// (ClosedLoop's escapes: PPC on the robot's reference and its disturbance). A coupled system would get a
/// wrong Jacobian there (a slower Newton iteration, still a correct step).
struct PhaseSettings {
  bool escape = false;
  double max_step_s = 0.0;
  double stop_time_s = 0.0;
};

/// \brief One call of CV_ONE_STEP: the time reached, whether a root fired, or the failure.
struct StepOutcome {
  bool ok = true;
  bool root = false;
  double t = 0.0;
  std::string failure;  ///< CVODE's message (or the right-hand side's) when !ok
};

/// \brief Counters over every phase of the run (CVodeReInit resets CVODE's own).
struct StepperCounters {
  long steps = 0;
  long rhs_evaluations = 0;
  long root_evaluations = 0;
  long rhs_calls = 0;       ///< every call of F, the linear solver's included
  double rhs_wall_s = 0.0;  ///< wall time inside F (varies run to run)
};

class CvodeStepper {
 public:
  /// \param solver "bdf" (dense), "bdf-spgmr" (Krylov; dense in escapes) or "adams" (fixed point).
  CvodeStepper(OdeSystem& system, const std::vector<double>& y0, const IntegratorParameters& integrator,
               const PhaseSettings& first_phase);
  ~CvodeStepper();
  CvodeStepper(const CvodeStepper&) = delete;
  CvodeStepper& operator=(const CvodeStepper&) = delete;

  /// \brief One accepted step towards t_out (CV_ONE_STEP) from the current time t_now.
  StepOutcome step(double t_out, double t_now);
  /// \brief Restarts at time t from the current state with the system's current root functions:
  /// state and time continue; the quadrature (to 0), the roots, the step cap and the stop time restart.
  void restart(double t, const PhaseSettings& phase);

  /// \brief The current state (CVODE writes each accepted step into it).
  [[nodiscard]] const double* state() const;
  [[nodiscard]] std::size_t size() const;
  /// \brief The quadrature at the current time.
  [[nodiscard]] double quadrature() const;
  /// \brief Which roots fired in the last step (per root function: nonzero when it crossed).
  [[nodiscard]] const std::vector<int>& roots_found();
  [[nodiscard]] double last_step() const;
  [[nodiscard]] int last_order() const;
  /// \brief The k-th derivative at t of the last step's interpolating polynomial (k = 0: the state).
  void dense_output(double t, int k, std::vector<double>& out) const;
  [[nodiscard]] StepperCounters counters() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace certnav
