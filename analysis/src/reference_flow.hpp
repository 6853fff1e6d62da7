#pragma once
// The checker's own solution of the closed loop over a short interval, from a knot's state: where the
// quintic through two rows is not proven (a neighbour crossing the sensing range inside the interval, a
// stiff approach of a disc), the proof cuts the interval at times of its own and needs X, Ẋ there. Rows
// cannot give them: the integrator's error per step (rtol × the map's coordinates, ~1e-7 m) is, over a
// millisecond, metres per second squared of acceleration. This flow proposes them instead, integrated with
// Runge–Kutta–Fehlberg 7(8) (Boost.Odeint: at tolerances this tight it evaluates the law less often than
// Dormand–Prince 5(4), whose dense output finds the crossings) at an absolute tolerance far below the rows', in
// coordinates relative to the interval's first knot so that the tolerance does not scale with the map's.
//
// A proposal only: nothing here is trusted. Whatever knots the flow gives, DefectProver bounds the defect of
// the quintic through them at every instant, so an inaccurate flow can only leave an interval unproven.

#include "certnav/analysis/run_trace.hpp"
#include "certnav/lib/closed_loop.hpp"
#include "certnav/lib/defect_enclosure.hpp"
#include "certnav/lib/types.hpp"

#include <functional>
#include <optional>
#include <utility>
#include <vector>

namespace certnav {

/// \brief Positions and velocities of every robot at one instant; the positions are x + x_lo exactly (x_lo
/// empty: zero), as in Knot.
struct FlowState {
  std::vector<Vec2> x, v;
  std::vector<Vec2> x_lo;
};

/// \brief s.x_i + s.x_lo_i + d, split again into a double and its low part (Knuth's two-sum): exact but for
/// the rounding of the two low parts' sum, ~1e-30 m.
void add_to_position(FlowState& s, std::size_t i, const Vec2& d);

/// \brief A pull of the flow towards the rows, so that it shadows them: ẍ_i += sat(ω²(r_i − x_i) + 2ω(ṙ_i − v_i)),
/// r the cubic Hermite through the rows' positions and velocities, the force saturated at `cap` [m/s²]. Where
/// the law is stiff or unstable along the way (a robot pressed against a barrier), the unpulled flow from one
/// row parts from the next by more than the rows' own error, and a correction back costs ~L·c of force; pulled
/// by a force well below δ, the flow is a solution of the law up to that force and stays on the rows.
struct RowPull {
  const RunTrace* rows = nullptr;
  double omega_rad_s = 0.0;
  double cap_m_s2 = 0.0;
};

/// \brief The robots the flow integrates, while the others keep to X's quintics through a chain of knots (the
/// rows', where theirs are proven): the flow of a few robots among many costs their share of the law, at the
/// step they need. The others' positions are each quintic's relative to its left knot, added to it by
/// two-sum, so that their state at an instant is the same however the flow is cut.
struct FlowGroup {
  std::vector<std::size_t> robots;  ///< integrated, ascending
  std::vector<Knot> knots;          ///< the others follow the quintics through these, in time order
};

class ReferenceFlow {
 public:
  /// \param loop the closed loop of the phase being proven (its escape begun or ended by the caller).
  explicit ReferenceFlow(ClosedLoop& loop) : loop_(loop) {}

  /// \brief Pull the flow towards the rows from now on (a cap of 0: no pull).
  void pull(const RowPull& pull) { pull_ = pull; }
  /// \brief Integrate the group's robots alone from now on (none: every robot).
  void group(std::optional<FlowGroup> group) { group_ = std::move(group); }
  [[nodiscard]] const std::optional<FlowGroup>& grouped() const { return group_; }

  /// \brief The state at t_b of the closed loop's solution through `from` at t_a; none where the law is
  /// undefined on the way (a tracking error outside its funnel, a barrier margin at zero) or the step size
  /// collapses.
  [[nodiscard]] std::optional<FlowState> advance(double t_a, const FlowState& from, double t_b);

  /// A margin along the flow: its value at time t in state y.
  using Margin = std::function<double(double t, const FlowState& y)>;

  /// \brief Where `margin` first changes sign along the flow from `from` at t_a, before t_b: the last time
  /// found on the side of its sign at t_a (by regula falsi on the step's dense output, at most `steps` times or
  /// to a bracket of 1e-12 s) and the flow's interpolated state there. None where it keeps its sign, or the
  /// law is undefined on the way. One integration of [t_a, t_b], however many evaluations.
  [[nodiscard]] std::optional<std::pair<double, FlowState>> sign_change(double t_a, const FlowState& from, double t_b,
                                                                        const Margin& margin, int steps);

  /// Absolute tolerance of a step [m, m/s]: rows are ~1e-7 m off; knots 1e-12 m off cost 6ε/h² ≈ 6e-6 m/s²
  /// of defect over a 1 ms piece.
  static constexpr double kAbsoluteTolerance = 1e-13;
  static constexpr double kRelativeTolerance = 1e-12;

 private:
  ClosedLoop& loop_;
  RowPull pull_;
  std::optional<FlowGroup> group_;
};

}  // namespace certnav
