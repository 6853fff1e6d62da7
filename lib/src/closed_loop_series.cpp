#include "closed_loop_series.hpp"

#include <algorithm>
#include <cmath>

namespace certnav::detail {
namespace {

using T2 = Taylor<2>;

/// A series of order 2 and whether its second coefficient encloses anything (false: only c_0, c_1 do).
struct Series2 {
  T2 value;
  bool smooth = true;
};

// ‖v‖ along Ẋ (v's series (Ẋ, Ẍ, X⃛/2)): √(v·v) where v is proven away from 0; nearer rest only its value
// and |d‖v‖/dt| ≤ ‖Ẍ‖ (‖v‖ is Lipschitz, not differentiable, at v = 0).
Series2 speed_series(const detail::TaylorVec<2>& v) {
  const T2 q = detail::squared_norm(v);
  if (q.c[0].inf() > 0.0) return {detail::sqrt(q), true};
  Series2 out;
  out.value.c[0] = CGAL::sqrt(Interval(0.0, q.c[0].sup()));
  const double a = CGAL::sqrt(CGAL::square(v.x.c[1]) + CGAL::square(v.y.c[1])).sup();
  out.value.c[1] = Interval(-a, a);
  out.smooth = false;
  return out;
}

// sin(ωt + φ) and cos as series of order 2 over the time box.
std::array<T2, 2> sin_cos_series(double omega, double phi, const Interval& t) {
  const Interval z = Interval(omega) * t + phi;
  const Interval sin = detail::sin_enclosure(z), cos = detail::cos_enclosure(z);
  const Interval w2 = Interval(omega) * omega / 2.0;
  T2 s, c;
  s.c = {sin, omega * cos, -w2 * sin};
  c.c = {cos, -omega * sin, -w2 * cos};
  return {s, c};
}

// f_i of paper eq. (1)'s disturbance (lib/src/disturbance.cpp) along Ẋ_i as a series of order 2 per
// component: sinusoidal A‖v‖ sin(ωt + φ)[q, p], harmonic ‖v‖ sat_A(h(t)). sat_A is h inside the disc of radius
// A and A h/‖h‖ outside; where the box's ‖h‖ straddles A only its value (h·[min(1, A/‖h‖)]) and the
// Lipschitz bound ‖(sat_A∘h)'‖ ≤ ‖h'‖ are used.
std::array<Series2, 2> disturbance_series(const Disturbance& disturbance, std::size_t i, const Interval& t, const T3& x,
                                          const T3& y) {
  std::array<Series2, 2> f{};
  if (!disturbance.active()) return f;
  detail::TaylorVec<2> vel;  // v = Ẋ: (Ẋ, Ẍ, X⃛/2)
  for (std::size_t k = 0; k <= 2; ++k) {
    vel.x.c[k] = static_cast<double>(k + 1) * x.c[k + 1];
    vel.y.c[k] = static_cast<double>(k + 1) * y.c[k + 1];
  }
  const Series2 speed = speed_series(vel);
  if (!disturbance.harmonic()) {
    const Disturbance::Constants& c = disturbance.constants()[i];
    const T2 value = c.amplitude * (speed.value * sin_cos_series(c.omega, c.phase, t)[0]);
    f[0] = {Interval(c.q) * value, speed.smooth};
    f[1] = {Interval(c.p) * value, speed.smooth};
    return f;
  }
  if (i >= disturbance.harmonics().size()) return f;
  detail::TaylorVec<2> h;
  for (const DisturbanceHarmonic& term : disturbance.harmonics()[i]) {
    const auto [s, c] = sin_cos_series(term.omega_rad_s, 0.0, t);
    h.x += term.a_x * c + term.b_x * s;
    h.y += term.a_y * c + term.b_y * s;
  }
  const double amplitude = disturbance.amplitude_max();
  const T2 hh = detail::squared_norm(h);
  const Interval a2 = Interval(amplitude) * amplitude;
  detail::TaylorVec<2> sat = h;
  bool smooth = speed.smooth;
  if (hh.c[0].sup() < a2.inf()) {
    // inside: sat_A(h) = h
  } else if (hh.c[0].inf() > a2.sup()) {
    const T2 scale = T2(Interval(amplitude)) / detail::sqrt(hh);
    sat = {scale * h.x, scale * h.y};
  } else {
    const Interval h_norm = CGAL::sqrt(hh.c[0]);
    const double m_lo = std::min(1.0, (Interval(amplitude) / h_norm.sup()).inf());
    const double m_hi = h_norm.inf() > 0.0 ? std::min(1.0, (Interval(amplitude) / h_norm.inf()).sup()) : 1.0;
    const Interval m(std::min(m_lo, m_hi), m_hi);
    const double turn = CGAL::sqrt(CGAL::square(h.x.c[1]) + CGAL::square(h.y.c[1])).sup();
    sat.x = T2(h.x.c[0] * m);
    sat.y = T2(h.y.c[0] * m);
    sat.x.c[1] = sat.y.c[1] = Interval(-turn, turn);
    smooth = false;
  }
  f[0] = {speed.value * sat.x, smooth};
  f[1] = {speed.value * sat.y, smooth};
  return f;
}

// The barrier slope db/dd = −β'/β² of DESIGN §1.1 as a series in t, for margin d and range y: zero
// beyond y; the hull of both branches where the piece's d straddles y (`kink`: the slope is C¹ in d there,
// its second derivative jumps, so the law's u is continuous and u' jumps by a bounded amount, which the hull
// covers); nothing where d may reach the run's clamp at 1e-12 (a collision).
std::optional<T3> barrier_slope(const T3& d, double y, double beta_bar, bool& kink) {
  if (d.c[0].inf() >= y) return T3(0.0);
  if (!(d.c[0].inf() >= 1e-12)) return std::nullopt;
  const T3 s = 1.0 - d * (Interval(1.0) / y);
  const T3 beta = beta_bar * (1.0 - s * s * s);
  T3 slope = (-(Interval(3.0) * beta_bar / y)) * (s * s / (beta * beta));
  if (d.c[0].sup() >= y) {
    slope = hull(slope, T3(0.0));
    kink = true;
  }
  return slope;
}

// Whether the margin d = ‖Δ‖² − offset is proven at least the sensing range y over the box of the offset Δ
// (dx, dy): the barrier is zero there, so its series need not be formed (most discs near a robot, and most
// pairs, are out of range).
bool beyond_range(const Interval& dx, const Interval& dy, const Interval& offset, double y) {
  return (CGAL::square(dx) + CGAL::square(dy) - offset).inf() >= y;
}

// v_ri = −∇_{x_i}Φ along X for each robot i of `robots`, as a series (DESIGN §1.2):
// −k(x_i − g_i) − Σ_k 2 b'(d_ik)(x_i − o_k) − Σ_j 2 b'(d_ij)(x_i − x_j), over every other robot j.
// (`reads`: every robot whose barrier may reach them, and they; false where a margin may reach the clamp)
bool reference_series(const FieldPolicy& policy, const std::vector<V3>& x, const std::vector<std::size_t>& robots,
                      const std::vector<std::size_t>& reads, bool& kink, std::vector<V3>& v_ref) {
  const FieldParameters& p = policy.parameters();
  const std::vector<double>& radii = policy.radii();
  const std::vector<Disc>& discs = policy.obstacle_discs();
  v_ref.resize(robots.size());
  thread_local std::vector<int> near;
  for (std::size_t k = 0; k < robots.size(); ++k) {
    const std::size_t i = robots[k];
    const Vec2& goal = policy.goals()[i];
    const T3 gx = x[i].x + (-goal.x()), gy = x[i].y + (-goal.y());
    if (p.goal_speed_m_s > 0.0) {  // −kγ/√(1 + q²‖γ‖²), q = k/c (FieldParameters::goal_speed_m_s)
      const double q = p.k_goal / p.goal_speed_m_s;
      const T3 root = sqrt(1.0 + (q * q) * (gx * gx + gy * gy));
      v_ref[k] = {(-p.k_goal * gx) / root, (-p.k_goal * gy) / root};
    } else {
      v_ref[k] = {-p.k_goal * gx, -p.k_goal * gy};
    }
    {
      const ToNearest nearest;  // (the grid's cells by floor, as the policy finds them in the run)
      policy.discs_near_box({x[i].x.c[0].inf(), x[i].y.c[0].inf()}, {x[i].x.c[0].sup(), x[i].y.c[0].sup()}, near);
    }
    for (int o : near) {
      const Disc& disc = discs[static_cast<std::size_t>(o)];
      const Interval s = Interval(radii[i]) + disc.radius_m;
      const Interval offset = s * s + p.sigma_o_m2;
      if (beyond_range(x[i].x.c[0] - disc.center.x(), x[i].y.c[0] - disc.center.y(), offset, p.sensing_obstacle_m2)) {
        continue;
      }
      const V3 diff{x[i].x + (-disc.center.x()), x[i].y + (-disc.center.y())};
      const T3 d = detail::squared_norm(diff) - T3(offset);
      if (d.c[0].inf() >= p.sensing_obstacle_m2) continue;
      const auto slope = barrier_slope(d, p.sensing_obstacle_m2, p.beta_bar, kink);
      if (!slope) return false;
      v_ref[k] -= (2.0 * *slope) * diff;
    }
    for (std::size_t j : reads) {
      if (j == i || beyond_sensing(policy, i, j, {x[i].x.c[0], x[i].y.c[0]}, {x[j].x.c[0], x[j].y.c[0]})) continue;
      const Interval s = Interval(radii[i]) + radii[j];
      const Interval offset = s * s + p.sigma_m2;
      const V3 diff = x[i] - x[j];
      const T3 d = detail::squared_norm(diff) - T3(offset);
      if (d.c[0].inf() >= p.sensing_m2) continue;
      const auto slope = barrier_slope(d, p.sensing_m2, p.beta_bar, kink);
      if (!slope) return false;
      v_ref[k] -= (2.0 * *slope) * diff;
    }
  }
  return true;
}

double input_gain(const Parameters& p, std::size_t i) {
  return i < p.plant.input_gain.size() ? p.plant.input_gain[i] : 1.0;
}

// e⁽ᵏ⁾ = X⁽ᵏ⁺²⁾ − g u⁽ᵏ⁾ − f⁽ᵏ⁾ for k = 0, 1, 2, from u's derivatives and f's series.
ComponentDefect defect_of(const T3& x, const Interval& snap, const std::array<Interval, 3>& u, double gain,
                          const Series2& f) {
  ComponentDefect out;
  out.e = {2.0 * x.c[2] - gain * u[0] - f.value.c[0], 6.0 * x.c[3] - gain * u[1] - f.value.c[1],
           snap - gain * u[2] - 2.0 * f.value.c[2]};
  out.smooth = f.smooth;
  return out;
}

// ‖f_seed‖ and ‖Ẋ‖ of robot i over the piece, for the admissibility ‖f*‖ ≤ λ‖Ẋ‖.
void add_admissibility(Defects& out, const std::array<Series2, 2>& f, const V3& x) {
  const Interval fx(magnitude(f[0].value.c[0])), fy(magnitude(f[1].value.c[0]));
  out.force_hi.push_back(CGAL::sqrt(CGAL::square(fx) + CGAL::square(fy)).sup());
  out.speed_lo.push_back(CGAL::sqrt(CGAL::square(x.x.c[1]) + CGAL::square(x.y.c[1])).inf());
}

// x_d of one robot on a timed path as a series of order 4 over the time box t (relative to the escape's
// start): the hull over every segment the box meets, each x_d = q_k + Δ_k s(τ), τ = (t − t_k)/L_k,
// s = 10τ³ − 15τ⁴ + 6τ⁵ (lib/src/timed_path.cpp), and the rests before and after the path. `smooth` is
// false where the box meets more than one of them (x_d's jerk jumps at a waypoint).
struct PathSeries {
  detail::Taylor<4> x;
  bool smooth = true;
};
PathSeries path_series(const TimedPath& path, std::size_t slot, int l, const Interval& t) {
  const std::vector<double>& times = path.segment_times();
  const auto& w = path.waypoints();
  std::optional<detail::Taylor<4>> out;
  int parts = 0;
  const auto add = [&](const detail::Taylor<4>& piece) {
    out = out ? hull(*out, piece) : piece;
    ++parts;
  };
  if (times.size() == 1 || t.inf() <= 0.0) add(detail::Taylor<4>(w.front()[slot][l]));
  if (times.size() > 1 && t.sup() >= times.back()) add(detail::Taylor<4>(w.back()[slot][l]));
  if (times.size() > 1) {
    auto k = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t.inf()) - times.begin());
    k = k == 0 ? 0 : k - 1;
    for (; k + 1 < times.size() && times[k] < t.sup(); ++k) {
      const double t0 = times[k], t1 = times[k + 1];
      if (!(t1 > t0) || t.sup() <= t0 || t.inf() >= t1) continue;
      const Interval length = Interval(t1) - t0;
      const Interval clipped(std::max(t.inf(), t0), std::min(t.sup(), t1));
      Interval tau = (clipped - t0) / length;
      tau = Interval(std::max(0.0, tau.inf()), std::min(1.0, tau.sup()));
      const Interval a(w[k][slot][l]), delta = Interval(w[k + 1][slot][l]) - a;
      const Interval one_minus = 1.0 - tau;
      const Interval s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
      const Interval ds = 30.0 * tau * tau * one_minus * one_minus;
      const Interval dds = 60.0 * tau * one_minus * (1.0 - 2.0 * tau);
      const Interval ddds = 60.0 * (1.0 - 6.0 * tau + 6.0 * tau * tau);
      const Interval dddds = 360.0 * (2.0 * tau - 1.0);
      detail::Taylor<4> piece;
      const Interval l2 = length * length;
      piece.c = {a + delta * s, delta * ds / length, delta * dds / (2.0 * l2), delta * ddds / (6.0 * l2 * length),
                 delta * dddds / (24.0 * l2 * l2)};
      add(piece);
    }
  }
  if (!out) return {detail::Taylor<4>(w.back()[slot][l]), true};
  return {*out, parts == 1};
}

// PPC (DESIGN §1.3) of one component along X: e = x − x_d, ε = log((1 + e/ρ)/(1 − e/ρ)), r_ε = 2ρ²/(ρ² − e²),
// v_r = ẋ_d − k r_ε ε, u = v̇_r − r_ε ε/ρ − k_v(ẋ − v_r), and u', u''. Nothing where e may leave (−ρ, ρ).
std::optional<std::array<Interval, 3>> ppc_series(double k, double kv, double rho, const T3& x,
                                                  const detail::Taylor<4>& x_d,
                                                  const std::optional<Interval>& e_centred) {
  T3 e, x_d_rate;
  for (std::size_t j = 0; j <= 3; ++j) {
    e.c[j] = x.c[j] - x_d.c[j];
    x_d_rate.c[j] = static_cast<double>(j + 1) * x_d.c[j + 1];
  }
  if (e_centred) {  // x and x_d move together: their difference over the piece from its centre, e(t_c) + ė(T)(T − t_c)
    e.c[0] = Interval(std::max(e.c[0].inf(), e_centred->inf()), std::min(e.c[0].sup(), e_centred->sup()));
  }
  if (!(e.c[0].sup() < rho && e.c[0].inf() > -rho)) return std::nullopt;
  const T3 z = e * (Interval(1.0) / rho);
  const T3 eps = detail::log((1.0 + z) / (1.0 - z));
  const Interval rho2 = Interval(rho) * rho;
  const T3 r_eps = T3(2.0 * rho2) / (T3(rho2) - e * e);
  const T3 w = r_eps * eps;
  const T3 v_r = x_d_rate - k * w;
  return std::array<Interval, 3>{v_r.c[1] - w.c[0] / rho - kv * (x.c[1] - v_r.c[0]),
                                 2.0 * v_r.c[2] - w.c[1] / rho - kv * (2.0 * x.c[2] - v_r.c[1]),
                                 6.0 * v_r.c[3] - 2.0 * w.c[2] / rho - kv * (6.0 * x.c[3] - 2.0 * v_r.c[2])};
}

}  // namespace

bool beyond_sensing(const FieldPolicy& policy, std::size_t i, std::size_t j, const IVec& box_i, const IVec& box_j) {
  const FieldParameters& p = policy.parameters();
  const Interval s = Interval(policy.radii()[i]) + policy.radii()[j];
  return beyond_range(box_i.x - box_j.x, box_i.y - box_j.y, s * s + p.sigma_m2, p.sensing_m2);
}

namespace {
// (a Defects made empty for the robots of `in`, its vectors' storage kept)
void reset(Defects& out, const Inputs& in) {
  out.c.assign(2 * in.robots.size(), ComponentDefect{});
  out.kink = false;
  out.force_hi.clear();
  out.speed_lo.clear();
}
}  // namespace

bool field_defects(const FieldPolicy& policy, ControlLaw law, const Disturbance& disturbance, const Parameters& p,
                   const Inputs& in, Defects& out) {
  reset(out, in);
  thread_local std::vector<V3> v_ref;
  if (!reference_series(policy, in.x, in.robots, in.reads, out.kink, v_ref)) return false;
  const double kv = policy.parameters().k_velocity;
  const double sign = law == ControlLaw::kCorrected ? 1.0 : -1.0;
  for (std::size_t k = 0; k < in.robots.size(); ++k) {
    const std::size_t i = in.robots[k];
    const auto f = disturbance_series(disturbance, i, in.t, in.x[i].x, in.x[i].y);
    add_admissibility(out, f, in.x[i]);
    for (int l = 0; l < 2; ++l) {
      const T3& x = l == 0 ? in.x[i].x : in.x[i].y;
      const T3& r = l == 0 ? v_ref[k].x : v_ref[k].y;
      // u = v̇_r ± v_r − k_v(ẋ − v_r) and its first two derivatives, from v_r's series (v_r⁽ᵏ⁾ = k! r_k)
      const std::array<Interval, 3> u{r.c[1] + sign * r.c[0] - kv * (x.c[1] - r.c[0]),
                                      2.0 * r.c[2] + sign * r.c[1] - kv * (2.0 * x.c[2] - r.c[1]),
                                      6.0 * r.c[3] + sign * 2.0 * r.c[2] - kv * (6.0 * x.c[3] - 2.0 * r.c[2])};
      ComponentDefect& d = out.c[2 * k + static_cast<std::size_t>(l)];
      d = defect_of(x, l == 0 ? in.snap[i].x : in.snap[i].y, u, input_gain(p, i), f[static_cast<std::size_t>(l)]);
      // Across a sensing range the barrier slope is C¹ in d only: u is continuous there but u' jumps, so e' is
      // no longer continuous and the second-order form does not hold (the first-order one does: e is Lipschitz).
      d.smooth = d.smooth && !out.kink;
    }
  }
  return true;
}

bool escape_defects(const EscapeMotion& motion, const Disturbance& disturbance, const Parameters& p, double law_rho,
                    const std::vector<int>& slot, const Inputs& in, Defects& out) {
  reset(out, in);
  const Interval t_rel = in.t - motion.start_s;
  const Interval centre_rel = in.centre_t - motion.start_s;
  for (std::size_t k = 0; k < in.robots.size(); ++k) {
    const std::size_t i = in.robots[k];
    const auto f = disturbance_series(disturbance, i, in.t, in.x[i].x, in.x[i].y);
    add_admissibility(out, f, in.x[i]);
    for (int l = 0; l < 2; ++l) {
      const T3& x = l == 0 ? in.x[i].x : in.x[i].y;
      const PathSeries x_d = slot[i] < 0 ? PathSeries{detail::Taylor<4>(motion.hold[i][l]), true}
                                         : path_series(motion.path, static_cast<std::size_t>(slot[i]), l, t_rel);
      std::optional<Interval> e_centred;
      if (!in.centre.empty()) {
        const T3& xc = l == 0 ? in.centre[i].x : in.centre[i].y;
        const Interval xd_c = slot[i] < 0
                                  ? Interval(motion.hold[i][l])
                                  : path_series(motion.path, static_cast<std::size_t>(slot[i]), l, centre_rel).x.c[0];
        e_centred = xc.c[0] - xd_c + (x.c[1] - x_d.x.c[1]) * Interval(-in.reach.sup(), in.reach.sup());
      }
      const auto u = ppc_series(p.ppc.k, p.ppc.k_v, law_rho, x, x_d.x, e_centred);
      if (!u) return false;
      ComponentDefect& d = out.c[2 * k + static_cast<std::size_t>(l)];
      d = defect_of(x, l == 0 ? in.snap[i].x : in.snap[i].y, *u, input_gain(p, i), f[static_cast<std::size_t>(l)]);
      d.smooth = d.smooth && x_d.smooth;
      out.kink = out.kink || !x_d.smooth;
    }
  }
  return true;
}

}  // namespace certnav::detail
