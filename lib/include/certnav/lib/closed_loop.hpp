#pragma once
// The closed loop ẍ_i = u_i + f_i of paper eq. (1) as an OdeSystem over y = [x0, y0, vx0, vy0, x1, ...]:
// in field phases u is the field law (DESIGN §1.2) with the Lyapunov bound B as the quadrature and
// root functions for arrival, low speed and the barrier margins; in an escape every robot tracks a
// reference with PPC (DESIGN §1.3) — the moving robots their timed path, the others a constant x_d
// (holding station) — and the roots are the funnel boundary ρ − |e_ℓ|. The plant may scale u by a gain
// g_i the controllers do not know (plant.input_gain), and the law may track in a wider funnel than the
// certified ρ (ppc.stress_funnel_factor, a stress mode); the roots keep the certified ρ.

#include "certnav/lib/disturbance.hpp"
#include "certnav/lib/field_policy.hpp"
#include "certnav/lib/ode_system.hpp"
#include "certnav/lib/parameters.hpp"
#include "certnav/lib/ppc_law.hpp"
#include "certnav/lib/timed_path.hpp"
#include "certnav/lib/types.hpp"

#include <cstddef>
#include <optional>
#include <vector>

namespace certnav {

/// \brief An escape being executed: the certified path from its start time, who moves, who holds.
struct EscapeMotion {
  /// PPC keeps tracking the path's end this long before the field resumes.
  static constexpr double kSettle_s = 1.0;
  TimedPath path;
  std::vector<int> moving;  ///< robot of each path slot
  std::vector<Vec2> hold;   ///< every robot's position at the start (the stationary ones hold it)
  double start_s = 0.0;
  double end_s = 0.0;  ///< the path's end plus the settling time
};

/// \brief The escape of a certified path (path[k][m]: robot moving[m] at waypoint k), timed at
/// `path_speed_m_s` (DESIGN §1.3), starting at t with every robot at `positions`.
EscapeMotion escape_motion(std::vector<std::vector<Vec2>> path, std::vector<int> moving, std::vector<Vec2> positions,
                           double t, double path_speed_m_s);

/// \brief Which root function of a field phase is which, for n robots: the arrivals first (one per robot),
/// then the low-speed root, then the barrier margins (one per robot). ClosedLoop::roots lays them out so
/// and the executive reads CVODE's found roots so, both through this.
struct FieldRootLayout {
  std::size_t robots = 0;
  /// \brief ‖γ_i‖² − tol²: robot i reached its goal.
  [[nodiscard]] constexpr std::size_t arrival(std::size_t i) const { return i; }
  /// \brief max‖v_i‖² − δ²: every robot slower than the deadlock speed.
  [[nodiscard]] constexpr std::size_t low_speed() const { return robots; }
  /// \brief min d of robot i: one of its barrier margins reached zero.
  [[nodiscard]] constexpr std::size_t barrier(std::size_t i) const { return robots + 1 + i; }
  [[nodiscard]] constexpr std::size_t count() const { return 2 * robots + 1; }
};

/// \brief Which root function of an escape is which, for n robots: robot i's funnel boundary ρ − |e_ℓ|
/// for its x and then its y component (every root of an escape is a funnel boundary).
struct EscapeRootLayout {
  std::size_t robots = 0;
  [[nodiscard]] constexpr std::size_t funnel_x(std::size_t i) const { return 2 * i; }
  [[nodiscard]] constexpr std::size_t funnel_y(std::size_t i) const { return 2 * i + 1; }
  [[nodiscard]] constexpr std::size_t count() const { return 2 * robots; }
};

class ClosedLoop final : public OdeSystem {
 public:
  ClosedLoop(const FieldPolicy& policy, const Disturbance& disturbance, ControlLaw law, const Parameters& parameters,
             std::vector<Vec2> goals, double rho_m);

  bool derivative(double t, const double* y, double* ydot) override;
  /// \brief The same for the robots of `robots` alone (y holds every robot; the others' entries of ydot are
  /// left as they were): the closed loop of a few robots among many others whose motion is given.
  bool derivative_of(const std::vector<std::size_t>& robots, double t, const double* y, double* ydot);
  /// \brief B of DESIGN §1.2 (field phases; 0 in escapes, whose monitor is the funnel).
  double quadrature(double t, const double* y) override;
  [[nodiscard]] int root_count() const override;
  /// \brief Field: the roots of FieldRootLayout (arrivals, low speed, barrier margins). Escape: those of
  /// EscapeRootLayout (ρ − |e_ℓ| for every robot and component).
  void roots(double t, const double* y, double* g) override;

  void begin_escape(EscapeMotion motion);
  void end_escape() { escape_.reset(); }
  [[nodiscard]] const std::optional<EscapeMotion>& escape() const { return escape_; }
  /// \brief x_d, ẋ_d, ẍ_d of robot i at time t of the current escape.
  [[nodiscard]] PpcReference reference(std::size_t i, double t) const;

  /// \brief ẍ_i = g_i u_i + f_i of every robot at positions x and velocities v, under the current phase's law.
  [[nodiscard]] std::vector<Vec2> accelerations(double t, const std::vector<Vec2>& x, const std::vector<Vec2>& v);
  /// \brief Evaluates the law at (t, y), keeping x, v and v_r for what follows.
  void evaluate(double t, const double* y, std::vector<double>& ydot) { derivative(t, y, ydot.data()); }
  /// \brief V = Φ + ½Σ‖e_v‖² at the state of the last evaluation (field phases).
  [[nodiscard]] double lyapunov() const { return policy_.lyapunov(x_, v_, control_.v_ref); }
  [[nodiscard]] const std::vector<Vec2>& positions() const { return x_; }
  [[nodiscard]] const std::vector<Vec2>& velocities() const { return v_; }
  [[nodiscard]] const std::vector<Vec2>& reference_velocities() const { return control_.v_ref; }

 private:
  void unpack(const double* y);
  void write_acceleration(std::size_t i, double t, const Vec2& u, double* ydot) const;
  bool track(std::size_t i, double t, double* ydot) const;

  const FieldPolicy& policy_;
  const Disturbance& disturbance_;
  ControlLaw law_;
  std::vector<Vec2> goals_;
  double goal_tolerance_m_;
  double deadlock_speed_m_s_;
  double lambda_;
  double rho_m_;                    // the certified funnel: the roots (and the monitor) keep it
  double law_rho_m_;                // the law's funnel: ρ, or wider in the stress mode (ppc.stress_funnel_factor)
  std::vector<double> input_gain_;  // the plant's g_i (plant.input_gain); empty: 1
  double ppc_k_;
  double ppc_kv_;
  std::optional<EscapeMotion> escape_;
  std::vector<int> slot_;  // per robot: its slot in the escape path, or −1 when holding station
  // scratch of the last evaluation
  std::vector<Vec2> x_, v_;
  FieldPolicy::Control control_;
  std::vector<double> margins_;
};

}  // namespace certnav
