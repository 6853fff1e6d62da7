#pragma once
// The hybrid executive (paper Alg. 1; DESIGN §2): integrate the closed loop one accepted step at a
// time, feed every monitor, switch between field and escape phases, detect deadlocks and hand them to
// the escape search. Each room it drives has its own file: cvode_stepper (SUNDIALS), closed_loop (the
// ODE), deadlock_detector (Alg. 1 line 3), escape_search (Alg. 2), analysis/ monitors.

#include "certnav/analysis/monitors.hpp"
#include "certnav/lib/closed_loop.hpp"
#include "certnav/lib/deadlock_detector.hpp"
#include "certnav/lib/disturbance.hpp"
#include "certnav/sim/simulation.hpp"
#include "cvode_stepper.hpp"
#include "escape_search.hpp"

#include <optional>
#include <string>
#include <vector>

namespace certnav {

class HybridExecutive {
 public:
  HybridExecutive(const PreparedScene& prepared, const SimulationOptions& options);
  SimulationResult run();

 private:
  void start();
  void begin_phase();
  [[nodiscard]] std::optional<std::string> integrator_failure(const StepOutcome& step, double t_before) const;
  void record_row();
  void monitor_step(double t_before, const StepOutcome& step);
  void announce_workspace_exits(std::size_t first_event);
  bool escape_step();
  bool field_step(const StepOutcome& step);
  bool escape_from(const Deadlock& deadlock);
  SimulationResult finish(double wall_s);
  void say(const std::string& line) const {
    if (options_.progress) options_.progress(line);
  }
  void note(MonitorEvent event) { result_.events.push_back(std::move(event)); }
  [[nodiscard]] std::vector<Vec2> positions() const;
  [[nodiscard]] std::vector<Vec2> velocities() const;
  [[nodiscard]] bool within_goal(std::size_t i, const Vec2& x) const;

  const Parameters& params_;
  SimulationOptions options_;
  std::size_t n_;
  std::vector<double> radii_;
  std::vector<Vec2> goals_;
  Funnel funnel_;
  FieldPolicy policy_;
  Disturbance disturbance_;
  SimulationResult result_;
  EscapeSearch search_;
  ClosedLoop loop_;
  CvodeStepper stepper_;
  RunMonitors monitors_;
  DeadlockDetector deadlock_;
  double t_ = 0.0;
  double next_report_s_ = 100.0;  // simulated seconds between progress lines
  std::vector<double> ydot_;      // scratch of evaluations outside the integrator
  std::vector<Vec2> x_now_;       // positions at the current step
  double max_speed_ = 0.0;        // max_i ‖v_i‖ at the current step
  // scratch of every step, kept so that a step allocates only its trace row
  std::vector<Vec2> v_now_;           // velocities
  std::vector<double> speed_;         // ‖v_i‖
  std::vector<Vec2> force_;           // f_i
  std::vector<Vec2> x_d_;             // the escape's references x_d(t) (escape phases)
  std::vector<double> dense_buffer_;  // the integrator's dense output
};

}  // namespace certnav
