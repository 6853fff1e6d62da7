#pragma once
// The closed loop of paper eq. (1) evaluated along the quintic X of the defect proof
// (lib/src/defect_enclosure.cpp), in Taylor arithmetic with interval coefficients (interval_taylor.hpp):
// for each robot component the defect e = Ẍ − g u − f_seed and its first two time derivatives, enclosed over
// a piece of a knot interval, for the field law (DESIGN §1.2) or PPC on an escape's timed path (§1.3), with
// the disturbance drawn from the seed (sinusoidal, harmonic, none).

#include "certnav/lib/closed_loop.hpp"
#include "certnav/lib/disturbance.hpp"
#include "certnav/lib/field_policy.hpp"
#include "certnav/lib/parameters.hpp"
#include "interval_taylor.hpp"

#include <array>
#include <optional>
#include <vector>

namespace certnav::detail {

using T3 = Taylor<3>;
using V3 = TaylorVec<3>;

struct IVec {
  Interval x{0.0}, y{0.0};
};

// What the closed loop is evaluated on over a piece of s: the robots whose defects are wanted, X as a series
// of order 3 (X, Ẋ, Ẍ/2, X⃛/6) of every robot their laws read (`reads`: in a field phase they and every robot
// whose barrier may reach them; in an escape, whose robots are decoupled, they alone), its fourth derivative
// (of the wanted robots), and the time. x is indexed by robot; only the robots read are filled.
struct Inputs {
  std::vector<std::size_t> robots, reads;
  std::vector<V3> x;
  std::vector<IVec> snap;
  Interval t{0.0};
  /// For a piece: X and the time at its centre and the reach max |t − t_c| (centred forms of differences).
  std::vector<V3> centre;
  Interval centre_t{0.0};
  Interval reach{0.0};
};

/// e, e', e'' of one robot component over the piece; `smooth` false where e' is only Lipschitz there
/// (e'' then bounds nothing and only the first-order form is used).
struct ComponentDefect {
  std::array<Interval, 3> e{Interval(0.0), Interval(0.0), Interval(0.0)};
  bool smooth = true;
};
// Of the robots of Inputs::robots, the k-th of them at [k] (and its components at [2k + l]).
struct Defects {
  std::vector<ComponentDefect> c;  // [2k + l]
  bool kink = false;               ///< the law switched branch inside the piece (a sensing range, a waypoint)
  std::vector<double> force_hi;    ///< per robot: an upper bound of ‖f_seed‖ over the piece
  std::vector<double> speed_lo;    ///< per robot: a lower bound of ‖Ẋ‖ over the piece
};

/// \brief Whether robots i and j, with positions in the boxes (xi, yi) and (xj, yj), are proven beyond each
/// other's sensing range: neither's barrier reaches the other there.
bool beyond_sensing(const FieldPolicy& policy, std::size_t i, std::size_t j, const IVec& box_i, const IVec& box_j);

/// \brief The field law's defects over a piece into `out` (its vectors reused); false where a barrier margin may
/// reach the run's clamp.
bool field_defects(const FieldPolicy& policy, ControlLaw law, const Disturbance& disturbance, const Parameters& p,
                   const Inputs& in, Defects& out);

/// \brief PPC's on `motion` (`slot[i]`: robot i's place among the moving robots, −1 for one that holds); false
/// where a tracking error may leave the law's funnel of half-width `law_rho`.
bool escape_defects(const EscapeMotion& motion, const Disturbance& disturbance, const Parameters& p, double law_rho,
                    const std::vector<int>& slot, const Inputs& in, Defects& out);

}  // namespace certnav::detail
