#include "reference_flow.hpp"

#include <boost/numeric/odeint.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace certnav {
namespace {

using State = std::vector<double>;

// The law undefined on the flow's way: the integration stops and proposes nothing.
struct Undefined : std::runtime_error {
  Undefined() : std::runtime_error("the closed loop is undefined on the flow") {}
};

// Where the robots outside a FlowGroup are: on each knot interval the quintic through its knots, in positions
// relative to the left knot (lib's quintic_shift), added to it by two-sum.
class OthersOnQuintic {
 public:
  OthersOnQuintic(const std::optional<FlowGroup>& group, std::size_t n) {
    if (!group) return;
    std::vector<bool> integrated(n, false);
    for (std::size_t i : group->robots) integrated[i] = true;
    for (std::size_t j = 0; j < n; ++j) {
      if (!integrated[j]) others_.push_back(j);
    }
    for (std::size_t k = 1; k < group->knots.size(); ++k) {
      const Knot &a = group->knots[k - 1], &b = group->knots[k];
      Interval piece{a.t, b.t - a.t, {}};
      for (std::size_t j : others_) {
        piece.on.push_back({a.x[j], a.x_lo.empty() ? Vec2::Zero().eval() : a.x_lo[j], quintic_shift(a, b, j)});
      }
      intervals_.push_back(std::move(piece));
    }
  }

  // The others' positions (high and low parts) and velocities at time t into s (on the knot interval t lies in,
  // the first or the last beyond them).
  void place(double t, FlowState& s) const {
    if (others_.empty() || intervals_.empty()) return;
    if (s.x_lo.empty()) s.x_lo.assign(s.x.size(), Vec2::Zero());
    each(t, [&](std::size_t j, const Quintic& q, const Vec2& shift, const Vec2& v) {
      s.x[j] = q.x;
      s.x_lo[j] = q.x_lo;
      add_to_position(s, j, shift);
      s.v[j] = v;
    });
  }

  // The same as the closed loop's state y (x, y, vx, vy per robot) in plain doubles, for the law's evaluation.
  void place(double t, std::vector<double>& y) const {
    if (intervals_.empty()) return;
    each(t, [&](std::size_t j, const Quintic& q, const Vec2& shift, const Vec2& v) {
      const Vec2 x = q.x + (q.x_lo + shift);
      y[4 * j] = x.x();
      y[4 * j + 1] = x.y();
      y[4 * j + 2] = v.x();
      y[4 * j + 3] = v.y();
    });
  }

 private:
  struct Quintic {
    Vec2 x, x_lo;           // at the left knot
    std::array<Vec2, 5> c;  // c₁ … c₅
  };
  struct Interval {
    double t_a, h;
    std::vector<Quintic> on;  // per robot of others_
  };

  // f(robot, its quintic, X − x_a, Ẋ) for each of the others at t.
  template <typename F>
  void each(double t, const F& f) const {
    std::size_t k = 0;
    while (k + 1 < intervals_.size() && t >= intervals_[k + 1].t_a) ++k;
    const Interval& piece = intervals_[k];
    const double u = (t - piece.t_a) / piece.h;
    for (std::size_t m = 0; m < others_.size(); ++m) {
      const auto& c = piece.on[m].c;
      const Vec2 shift = u * (c[0] + u * (c[1] + u * (c[2] + u * (c[3] + u * c[4]))));
      f(others_[m], piece.on[m], shift,
        Vec2((c[0] + u * (2.0 * c[1] + u * (3.0 * c[2] + u * (4.0 * c[3] + u * 5.0 * c[4])))) / piece.h));
    }
  }

  std::vector<std::size_t> others_;
  std::vector<Interval> intervals_;
};

// The robots integrated: the group's, or every robot.
std::vector<std::size_t> integrated_robots(const std::optional<FlowGroup>& group, std::size_t n) {
  if (group) return group->robots;
  std::vector<std::size_t> all(n);
  std::iota(all.begin(), all.end(), std::size_t{0});
  return all;
}

// ż = (v, ẍ) with z = (x − x_origin, v) per integrated robot: the closed loop's state packing of
// ClosedLoop::derivative (x, y, vx, vy per robot), its positions offset by the interval's first knot; the
// other robots where OthersOnQuintic puts them.
class RelativeSystem {
 public:
  RelativeSystem(ClosedLoop& loop, const FlowState& origin, double t_origin, const RowPull& pull,
                 const std::vector<std::size_t>& robots, const OthersOnQuintic& others)
      : loop_(loop),
        origin_(origin.x),
        t_origin_(t_origin),
        pull_(pull),
        robots_(robots),
        others_(others),
        every_robot_(robots.size() == origin.x.size()),
        y_(4 * origin.x.size()),
        ydot_(4 * origin.x.size()) {}

  // (τ: the time since t_origin)
  void operator()(const State& z, State& dz, double tau) {
    const double t = t_origin_ + tau;
    if (!every_robot_) others_.place(t, y_);
    for (std::size_t k = 0; k < robots_.size(); ++k) {
      const std::size_t i = robots_[k];
      y_[4 * i] = origin_[i].x() + z[4 * k];
      y_[4 * i + 1] = origin_[i].y() + z[4 * k + 1];
      y_[4 * i + 2] = z[4 * k + 2];
      y_[4 * i + 3] = z[4 * k + 3];
    }
    const bool defined = every_robot_ ? loop_.derivative(t, y_.data(), ydot_.data())
                                      : loop_.derivative_of(robots_, t, y_.data(), ydot_.data());
    if (!defined) throw Undefined();
    if (pull_.rows != nullptr && pull_.cap_m_s2 > 0.0) add_pull(t);
    dz.resize(4 * robots_.size());
    for (std::size_t k = 0; k < robots_.size(); ++k) {
      for (std::size_t l = 0; l < 4; ++l) {
        const double value = ydot_[4 * robots_[k] + l];
        if (!std::isfinite(value)) throw Undefined();
        dz[4 * k + l] = value;
      }
    }
  }

 private:
  // ẍ_i += sat(ω²(r_i − x_i) + 2ω(ṙ_i − v_i)) with r the cubic Hermite through the two rows round t.
  void add_pull(double t) {
    const RunTrace& rows = *pull_.rows;
    const auto after = std::upper_bound(rows.t.begin(), rows.t.end(), t);
    if (after == rows.t.begin() || after == rows.t.end()) return;
    const auto k = static_cast<std::size_t>(after - rows.t.begin()) - 1;
    const double h = rows.t[k + 1] - rows.t[k], s = (t - rows.t[k]) / h;
    const double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s), h01 = s * s * (3 - 2 * s),
                 h11 = s * s * (s - 1);
    const double d00 = 6 * s * (s - 1), d10 = (1 - s) * (1 - 3 * s), d01 = -d00, d11 = s * (3 * s - 2);
    const double w = pull_.omega_rad_s;
    for (std::size_t i : robots_) {
      const Vec2 &xa = rows.x[k][i], &xb = rows.x[k + 1][i], &va = rows.v[k][i], &vb = rows.v[k + 1][i];
      const Vec2 r = h00 * xa + h10 * h * va + h01 * xb + h11 * h * vb;
      const Vec2 r_dot = (d00 * xa + d01 * xb) / h + d10 * va + d11 * vb;
      Vec2 force =
          w * w * (r - Vec2(y_[4 * i], y_[4 * i + 1])) + 2.0 * w * (r_dot - Vec2(y_[4 * i + 2], y_[4 * i + 3]));
      const double norm = force.norm();
      if (norm > pull_.cap_m_s2) force *= pull_.cap_m_s2 / norm;
      ydot_[4 * i + 2] += force.x();
      ydot_[4 * i + 3] += force.y();
    }
  }

  ClosedLoop& loop_;
  const std::vector<Vec2>& origin_;
  double t_origin_;
  const RowPull& pull_;
  const std::vector<std::size_t>& robots_;
  const OthersOnQuintic& others_;
  bool every_robot_;
  State y_, ydot_;
};

// a + b = sum + error exactly, sum = fl(a + b) (Knuth's two-sum, in round-to-nearest).
double two_sum(double a, double b, double& error) {
  const double sum = a + b;
  const double b_virtual = sum - a;
  error = (a - (sum - b_virtual)) + (b - b_virtual);
  return sum;
}

}  // namespace

void add_to_position(FlowState& s, std::size_t i, const Vec2& d) {
  if (s.x_lo.empty()) s.x_lo.assign(s.x.size(), Vec2::Zero());
  for (int l = 0; l < 2; ++l) {
    // hi + e = x + d exactly; then the low parts, which are small, summed, and split again
    double e = 0.0, lo = 0.0;
    const double hi = two_sum(s.x[i][l], d[l], e);
    s.x[i][l] = two_sum(hi, e + s.x_lo[i][l], lo);
    s.x_lo[i][l] = lo;
  }
}

namespace {

// z of a state relative to its own high parts, for the integrated robots: the low parts of the positions,
// and the velocities.
State relative_state(const FlowState& from, const std::vector<std::size_t>& robots) {
  State z(4 * robots.size(), 0.0);
  for (std::size_t k = 0; k < robots.size(); ++k) {
    const std::size_t i = robots[k];
    if (!from.x_lo.empty()) {  // (the low parts of the positions start the offset from the high parts)
      z[4 * k] = from.x_lo[i].x();
      z[4 * k + 1] = from.x_lo[i].y();
    }
    z[4 * k + 2] = from.v[i].x();
    z[4 * k + 3] = from.v[i].y();
  }
  return z;
}

// The state at time t of the integrated robots at z relative to `origin`, the others where `others` puts them.
FlowState absolute_state(const std::vector<Vec2>& origin, const State& z, const std::vector<std::size_t>& robots,
                         const OthersOnQuintic& others, double t) {
  const std::size_t n = origin.size();
  FlowState out{origin, std::vector<Vec2>(n, Vec2::Zero()), std::vector<Vec2>(n, Vec2::Zero())};
  for (std::size_t k = 0; k < robots.size(); ++k) {
    const std::size_t i = robots[k];
    add_to_position(out, i, Vec2(z[4 * k], z[4 * k + 1]));
    out.v[i] = {z[4 * k + 2], z[4 * k + 3]};
  }
  others.place(t, out);
  return out;
}

}  // namespace

std::optional<FlowState> ReferenceFlow::advance(double t_a, const FlowState& from, double t_b) {
  namespace odeint = boost::numeric::odeint;
  const std::vector<std::size_t> robots = integrated_robots(group_, from.x.size());
  const OthersOnQuintic others(group_, from.x.size());
  State z = relative_state(from, robots);
  RelativeSystem system(loop_, from, t_a, pull_, robots, others);
  auto stepper =
      odeint::make_controlled(kAbsoluteTolerance, kRelativeTolerance, odeint::runge_kutta_fehlberg78<State>());
  // In time relative to t_a too, so that the last step lands on t_b within a rounding of the span, not of t:
  // a state ~1e-14 s late at t = 65 s is ~1e-15 m off for a robot at 0.1 m/s, ~6e-15/h² of force over a
  // piece of h.
  const double span = t_b - t_a;
  double tau = 0.0;
  double dt = span / 16.0;
  try {
    // (at most 1e6 tries: a span of 0.05 s in steps of 50 ns; more is a collapsing step size)
    for (long tries = 0; tau < span; ++tries) {
      if (tries > 1000000 || !(dt > 0.0)) return std::nullopt;
      dt = std::min(dt, span - tau);
      stepper.try_step(system, z, tau, dt);  // on success τ advances by the step, and dt is the next step's
    }
  } catch (const Undefined&) {
    return std::nullopt;
  }
  return absolute_state(from.x, z, robots, others, t_b);
}

std::optional<std::pair<double, FlowState>> ReferenceFlow::sign_change(double t_a, const FlowState& from, double t_b,
                                                                       const Margin& margin, int steps) {
  namespace odeint = boost::numeric::odeint;
  const std::vector<std::size_t> robots = integrated_robots(group_, from.x.size());
  const OthersOnQuintic others(group_, from.x.size());
  RelativeSystem system(loop_, from, t_a, pull_, robots, others);
  auto stepper = odeint::make_dense_output(kAbsoluteTolerance, kRelativeTolerance, odeint::runge_kutta_dopri5<State>());
  const double span = t_b - t_a;
  const bool below_first = margin(t_a, from) < 0.0;
  const State z0 = relative_state(from, robots);
  State z(z0.size());
  const auto margin_at = [&](double tau) {
    stepper.calc_state(tau, z);
    return margin(t_a + tau, absolute_state(from.x, z, robots, others, t_a + tau));
  };
  try {
    stepper.initialize(z0, 0.0, span / 16.0);
    for (long tries = 0; stepper.current_time() < span; ++tries) {
      if (tries > 1000000) return std::nullopt;
      if (stepper.current_time() + stepper.current_time_step() > span) {  // (never past t_b: the law may end there)
        stepper.initialize(stepper.current_state(), stepper.current_time(), span - stepper.current_time());
      }
      const auto [tau0, tau1] = stepper.do_step(system);
      double m_hi = margin_at(tau1);
      if ((m_hi < 0.0) == below_first) continue;
      // Regula falsi with the Illinois rule on the step's dense output (the end kept twice running has its
      // margin halved, so that both ends close in).
      double lo = tau0, hi = tau1, m_lo = margin_at(tau0);
      int kept = 0;  // > 0: lo kept that many steps running; < 0: hi
      for (int k = 0; k < steps && hi - lo > 1e-12; ++k) {
        double tau = hi - m_hi * (hi - lo) / (m_hi - m_lo);
        if (!(tau > lo && tau < hi)) tau = 0.5 * (lo + hi);
        const double m = margin_at(tau);
        if ((m < 0.0) == below_first) {
          lo = tau;
          m_lo = m;
          kept = kept < 0 ? kept - 1 : -1;
          if (kept <= -2) m_hi /= 2.0;
        } else {
          hi = tau;
          m_hi = m;
          kept = kept > 0 ? kept + 1 : 1;
          if (kept >= 2) m_lo /= 2.0;
        }
        if (m == 0.0) break;
      }
      stepper.calc_state(lo, z);
      return std::pair{t_a + lo, absolute_state(from.x, z, robots, others, t_a + lo)};
    }
  } catch (const Undefined&) {
    return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace certnav
