#pragma once
// The defect proof of DESIGN §4: how far a trajectory is, at every instant, from a solution of the
// recorded closed loop, proven with interval arithmetic over whole time intervals.
//
// Between two knots a, b (times t_a < t_b; positions, velocities and accelerations of every robot) X is
// the quintic Hermite interpolant: X, Ẋ, Ẍ equal the knots' at both ends, so a chain of such pieces is C²
// where the knots' accelerations agree. Along X the closed loop of paper eq. (1) needs the disturbance
//   f*_i(t) = Ẍ_i(t) − g_i u_i(X(t), Ẋ(t), t)
// to be met exactly (u the field law, or PPC on an escape's timed path; g_i the plant's input gain, 1
// unless given). The defect e_i(t) = f*_i(t) − f_i(t, Ẋ_i(t)) compares it with the disturbance f drawn from
// the run's seed. `DefectProver` bounds max_i,ℓ |e_iℓ(t)| over [t_a, t_b], on pieces T ∋ t_c of half-length
// r, by the least of
//   |e(T)|,   |e(t_c)| + |e'(T)| r,   |e(t_c)| + |e'(t_c)| r + ½|e''(T)| r²,
// e, e', e'' enclosed at the point and over the piece in Taylor arithmetic of order 3 with interval
// coefficients (lib/src/interval_taylor.hpp, the law in lib/src/closed_loop_series.cpp), cutting [t_a, t_b]
// in halves until the bound meets the target. Where the law switches branch inside a piece (a neighbour or
// disc crossing the sensing range, an escape's waypoint, the disturbance's saturation) the piece's series
// is the hull of both branches' and only the forms the smoothness there allows are used (e is Lipschitz
// there). Nothing is sampled: the bound holds at every instant of the interval.

#include "certnav/lib/closed_loop.hpp"
#include "certnav/lib/disturbance.hpp"
#include "certnav/lib/field_policy.hpp"
#include "certnav/lib/parameters.hpp"
#include "certnav/lib/types.hpp"

#include <array>
#include <cstddef>
#include <vector>

namespace certnav {

/// \brief X, Ẋ, Ẍ of every robot at one knot. X is x + x_lo exactly (x_lo empty: zero), so that a knot the
/// checker integrates to is not rounded to doubles: over a piece of length h a knot ε off the flow costs
/// ~6ε/h² of force, and a double's rounding, ~1e-15 m on a 10 m map, is δ over ten microseconds.
struct Knot {
  double t = 0.0;
  std::vector<Vec2> x, v, a;
  std::vector<Vec2> x_lo;
};

/// \brief What the proof found over one knot interval.
struct DefectEnclosure {
  /// A rigorous upper bound of max over t, robots and components of |e_iℓ(t)| [m/s²]; +inf where the law is
  /// not defined on X (a tracking error outside its funnel, a barrier margin at zero).
  double bound = 0.0;
  /// A proven lower bound of the same maximum (0 when nothing is proven): above a target, X is proven to
  /// need more than that much force beyond the seed's somewhere in the interval.
  double lower = 0.0;
  std::size_t pieces = 0;  ///< pieces proven, summed over the robots (each robot's defect is cut on its own)
  /// The largest bound above the target on pieces where the law switches branch (a neighbour or disc crossing
  /// the sensing range, an escape's waypoint, the disturbance's saturation; or the law undefined): 0 when
  /// there are none.
  double kink_bound = 0.0;
  /// Σ over robots of the time of the pieces on which ‖f_seed,i‖ + ‖e_i‖ ≤ λ‖Ẋ_i‖ is proven: there X_i moves
  /// with a disturbance f*_i admissible for paper eq. (1) (λ the scene's disturbance.lambda) [robot·s].
  double admissible_robot_s = 0.0;
  /// λ* while moving: an upper bound of ‖f*_i‖/‖Ẋ_i‖ over the pieces where ‖Ẋ_i‖ is at least the executive's
  /// deadlock speed (below it a robot counts as at rest, and the ratio is unbounded as ‖Ẋ_i‖ → 0).
  double lambda_star = 0.0;
  /// Per robot: the bound of its own defect's components (`bound` is their largest).
  std::vector<double> robot_bound;
};

/// \brief The quintic Hermite interpolant of two knots, evaluated in plain double arithmetic (for the
/// consistency of rows between knots and for tests): positions, velocities, accelerations at t ∈ [a.t, b.t].
struct QuinticState {
  std::vector<Vec2> x, v, a;
};
QuinticState quintic_hermite(const Knot& a, const Knot& b, double t);

/// \brief Robot i's quintic Hermite interpolant between knots a and b relative to a's position, in
/// s = (t − a.t)/(b.t − a.t): X(s) − x_a = c₁s + c₂s² + c₃s³ + c₄s⁴ + c₅s⁵ (c₁ … c₅ here), x_b − x_a taken by
/// parts, high and low, so that it is exact for knots close together on a large map.
std::array<Vec2, 5> quintic_shift(const Knot& a, const Knot& b, std::size_t i);

/// \brief Rigorous upper bounds of max_i ‖x_i − X_i(t)‖ and max_i ‖v_i − Ẋ_i(t)‖ at t ∈ [a.t, b.t], X the
/// quintic through knots a and b (in interval arithmetic, as the prover encloses it): how far a row is from X.
struct RowDeviation {
  double position_m = 0.0, velocity_m_s = 0.0;
};
RowDeviation deviation_from_quintic(const Knot& a, const Knot& b, double t, const std::vector<Vec2>& x,
                                    const std::vector<Vec2>& v);

/// \brief The cubic Hermite interpolant of one step's positions, in τ = t − t_b:
/// p_i(τ) = x_b + v_b τ + c₂τ² + c₃τ³, matching x and v at both rows. Its coefficients are doubles, and p is the
/// exact real polynomial of them: the one the check's replay proves clearance on between rows.
struct StepCubic {
  double tb = 0.0;
  std::vector<Vec2> x, v, c2, c3;
};
StepCubic step_cubic(double ta, const std::vector<Vec2>& xa, const std::vector<Vec2>& va, double tb,
                     const std::vector<Vec2>& xb, const std::vector<Vec2>& vb);

/// \brief A rigorous upper bound of max_i sup over t ∈ [t0, t1] of ‖X_i(t) − p_i(t)‖, X the quintic through
/// knots a and b and [t0, t1] ⊆ [a.t, b.t]: how far the trajectory the proof is about lies from the cubic the
/// clearances are proven on. Both are re-expanded about t0 in u = (t − t0)/(t1 − t0) ∈ [0, 1] in interval
/// arithmetic, and |Σ_m D_m u^m| ≤ Σ_m |D_m| on their difference's coefficients D_m.
double distance_to_cubic(const Knot& a, const Knot& b, double t0, double t1, const StepCubic& p);

/// \brief A rigorous lower bound of the least margin, over the step [ta, p.tb] and the robots, of robot i's
/// disc (radius radii[i]) to the sides of `box` along the cubic p: min(x − lo_x − r, hi_x − r − x, and in y);
/// negative where a disc may leave the box. Each coordinate's range over eighths of the step, in interval
/// arithmetic, by the tighter of Horner and the Taylor form about the eighth's centre.
double workspace_margin_on_cubic(const StepCubic& p, double ta, const Box& box, const std::vector<double>& radii);

class DefectProver {
 public:
  /// \param policy the field law of the scene; \param rho_m the funnel half-width ρ (the law's is
  /// ρ × stress_funnel_factor, as in ClosedLoop).
  DefectProver(const FieldPolicy& policy, ControlLaw law, const Disturbance& disturbance, const Parameters& parameters,
               double rho_m);

  /// \brief The defect of the field phase over [a.t, b.t], cut until the bound is at most `target`
  /// (or `max_depth` halvings, or proven above it; with `tighten`, cut on until the bound is within twice
  /// what is proven: the bound of a window the target cannot be met on).
  [[nodiscard]] DefectEnclosure field(const Knot& a, const Knot& b, double target, int max_depth = 10,
                                      bool tighten = false) const;

  /// \brief The same for an escape: PPC tracking `motion`'s timed path (the stationary robots hold).
  [[nodiscard]] DefectEnclosure escape(const Knot& a, const Knot& b, const EscapeMotion& motion, double target,
                                       int max_depth = 10, bool tighten = false) const;

 private:
  const FieldPolicy& policy_;
  ControlLaw law_;
  const Disturbance& disturbance_;
  const Parameters& parameters_;
  double law_rho_m_;
};

}  // namespace certnav
