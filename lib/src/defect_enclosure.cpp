#include "certnav/lib/defect_enclosure.hpp"

#include "closed_loop_series.hpp"
#include "interval_taylor.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>

namespace certnav {
namespace {

using detail::ComponentDefect;
using detail::Defects;
using detail::hull;
using detail::Inputs;
using detail::Interval;
using detail::IVec;
using detail::magnitude;
using detail::mignitude;
using detail::T3;

constexpr double kInf = std::numeric_limits<double>::infinity();
// Pieces at either end of the interval where the law switches branch are halved this much deeper: where the
// switch lies at a knot (the proof puts one at each sensing-range crossing), the first-order form's bound over
// the piece touching it is |e'|·r with |e'| as large as u''s jump there, and only r shrinks it; the quintic is
// the same however finely its time is cut, so this costs evaluations, never accuracy. (Inside the interval
// the pieces are not: a margin that stays near its sensing range would make every piece a switch.)
constexpr int kKinkExtraDepth = 20;

// The quintic Hermite interpolant of one knot interval in s = (t − t_a)/h ∈ [0, 1]:
//   X(s) = x_a + s·v_a h + s²·a_a h²/2 + s³ c₃ + s⁴ c₄ + s⁵ c₅,
//   c₃ = 10D − 4V + A/2,  c₄ = −15D + 7V − A,  c₅ = 6D − 3V + A/2,
// D = x_b − x_a − v_a h − a_a h²/2,  V = (v_b − v_a)h − a_a h²,  A = (a_b − a_a)h²,
// so that X, X', X'' meet the knots at s = 0 and 1. The coefficients are enclosed in interval arithmetic
// from the knots' doubles: X is the exact real polynomial of those data, and consecutive intervals
// meet exactly at their common knot.
class KnotInterval {
 public:
  KnotInterval(const Knot& a, const Knot& b) : ta_(a.t), h_(Interval(b.t) - Interval(a.t)) {
    const std::size_t n = a.x.size();
    derivatives_.resize(2 * n);
    const Interval h2 = h_ * h_;
    const auto low = [](const Knot& k, std::size_t i, int l) { return k.x_lo.empty() ? 0.0 : k.x_lo[i][l]; };
    for (std::size_t i = 0; i < n; ++i) {
      for (int l = 0; l < 2; ++l) {
        const Interval xa = Interval(a.x[i][l]) + low(a, i, l), va(a.v[i][l]), aa(a.a[i][l]);
        const Interval vb(b.v[i][l]), ab(b.a[i][l]);
        // x_b − x_a by parts (the high parts' difference is exact where they are close)
        const Interval dx = (Interval(b.x[i][l]) - a.x[i][l]) + (Interval(low(b, i, l)) - low(a, i, l));
        const Interval d = dx - va * h_ - aa * h2 / 2.0;
        const Interval v = (vb - va) * h_ - aa * h2;
        const Interval acc = (ab - aa) * h2;
        const std::array<Interval, 6> c{xa,
                                        va * h_,
                                        aa * h2 / 2.0,
                                        10.0 * d - 4.0 * v + acc / 2.0,
                                        -15.0 * d + 7.0 * v - acc,
                                        6.0 * d - 3.0 * v + acc / 2.0};
        auto& out = derivatives_[2 * i + static_cast<std::size_t>(l)];
        Interval scale(1.0);  // hᵐ
        for (std::size_t m = 0; m < 6; ++m) {
          for (std::size_t k = 0; k < 6; ++k) out[m][k] = Interval(0.0);
          for (std::size_t k = m; k < 6; ++k) {
            double falling = 1.0;  // k!/(k − m)!
            for (std::size_t j = 0; j < m; ++j) falling *= static_cast<double>(k - j);
            out[m][k - m] = falling * c[k] / scale;
          }
          scale *= h_;
        }
      }
    }
  }

  [[nodiscard]] std::size_t robots() const { return derivatives_.size() / 2; }
  [[nodiscard]] const Interval& h() const { return h_; }
  [[nodiscard]] Interval time(const Interval& s) const { return Interval(ta_) + s * h_; }

  /// dᵐX/dtᵐ of robot i, component l, enclosed over s (Horner on the m-th derivative's coefficients in s,
  /// divided by hᵐ once, when the interval is made).
  [[nodiscard]] Interval derivative(std::size_t i, int l, int m, const Interval& s) const {
    const auto& c = derivatives_[2 * i + static_cast<std::size_t>(l)][static_cast<std::size_t>(m)];
    Interval sum(0.0);
    for (std::size_t k = 6 - static_cast<std::size_t>(m); k-- > 0;) sum = sum * s + c[k];
    return sum;
  }

 private:
  double ta_;
  Interval h_;
  // [2i + l][m][power]: the coefficients of dᵐX/dtᵐ as a polynomial in s, c_k·k!/(k − m)!/hᵐ
  std::vector<std::array<std::array<Interval, 6>, 6>> derivatives_;
};

// The inputs over s for the defects of `in.robots`, with X's series of the robots their laws read (`in.reads`),
// into `in` (its vectors' storage kept).
void inputs_at(const KnotInterval& q, const Interval& s, Inputs& in) {
  const std::size_t n = q.robots();
  in.x.resize(n);
  in.snap.resize(n);
  in.t = q.time(s);
  const auto fill = [&](std::size_t i, bool snap) {
    for (int l = 0; l < 2; ++l) {
      T3& c = l == 0 ? in.x[i].x : in.x[i].y;
      c.c[0] = q.derivative(i, l, 0, s);
      c.c[1] = q.derivative(i, l, 1, s);
      c.c[2] = q.derivative(i, l, 2, s) / 2.0;
      c.c[3] = q.derivative(i, l, 3, s) / 6.0;
      if (snap) (l == 0 ? in.snap[i].x : in.snap[i].y) = q.derivative(i, l, 4, s);
    }
  };
  for (std::size_t i : in.reads) fill(i, std::find(in.robots.begin(), in.robots.end(), i) != in.robots.end());
}

// The proofs of each robot's defect over one knot interval (`prove_robot(i)`) as one enclosure of it.
template <typename ProveRobot>
DefectEnclosure each_robot(std::size_t robots, const ProveRobot& prove_robot) {
  DefectEnclosure out;
  out.robot_bound.assign(robots, 0.0);
  for (std::size_t i = 0; i < robots; ++i) {
    const DefectEnclosure e = prove_robot(i);
    out.robot_bound[i] = e.bound;
    out.bound = std::max(out.bound, e.bound);
    out.lower = std::max(out.lower, e.lower);
    out.pieces += e.pieces;
    out.kink_bound = std::max(out.kink_bound, e.kink_bound);
    out.admissible_robot_s += e.admissible_robot_s;
    out.lambda_star = std::max(out.lambda_star, e.lambda_star);
  }
  return out;
}

// Bounds on pieces of [0, 1] in s, halved until each meets the target (or is proven above it, or max_depth
// is reached). On a piece T with centre t_c and reach r = max |t − t_c| each component's bound is the least of
//   |e(T)|,   |e(t_c)| + |e'(T)| r,   |e(t_c)| + |e'(t_c)| r + ½|e''(T)| r²   (the last where e' is smooth on T):
// Taylor's theorem with the remainder's derivative enclosed over T. `cuts` start the pieces (0, 1 and any
// branch switch known in advance). The defects are those of `robots`, cut apart from the other robots': a
// robot's defect is a function of the fixed polynomials X of all, so each robot's pieces may be its own.
DefectEnclosure prove(const KnotInterval& q, const std::vector<std::size_t>& robots,
                      const std::vector<std::size_t>& reads, std::vector<double> cuts,
                      const std::function<bool(const Inputs&, Defects&)>& defects, double target, int max_depth,
                      bool tighten, double lambda, double moving_speed) {
  struct Piece {
    double s0, s1;
    int depth;
  };
  // (Interval is sound only while the FPU rounds upward: the entry points below hold UpwardRounding)
  if (CGAL::FPU_get_cw() != CGAL_FE_UPWARD) throw std::logic_error("the defect proof runs without upward rounding");
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  // (the pieces to prove, the evaluations' inputs and defects: their storage reused from piece to piece and
  // call to call, one set per thread)
  thread_local std::vector<Piece> stack;
  thread_local Inputs centre, box;
  thread_local Defects mid_defects, over_defects;
  thread_local std::vector<double> component_bound;
  stack.clear();
  for (std::size_t k = cuts.size() - 1; k > 0; --k) stack.push_back({cuts[k - 1], cuts[k], 0});
  DefectEnclosure result;
  centre.robots = box.robots = robots;
  centre.reads = box.reads = reads;
  while (!stack.empty()) {
    const Piece piece = stack.back();
    stack.pop_back();
    const double mid = 0.5 * (piece.s0 + piece.s1);
    inputs_at(q, Interval(mid), centre);
    const Defects* at_mid = defects(centre, mid_defects) ? &mid_defects : nullptr;
    inputs_at(q, Interval(piece.s0, piece.s1), box);
    const Interval r = q.h() * Interval(std::max((Interval(piece.s1) - mid).sup(), (Interval(mid) - piece.s0).sup()));
    box.centre = centre.x;
    box.centre_t = centre.t;
    box.reach = r;
    const Defects* over = defects(box, over_defects) ? &over_defects : nullptr;
    double bound = kInf, lower = 0.0;
    if (at_mid) {
      for (const ComponentDefect& c : at_mid->c) lower = std::max(lower, mignitude(c.e[0]));
    }
    component_bound.clear();
    if (at_mid && over) {
      bound = 0.0;
      for (std::size_t c = 0; c < at_mid->c.size(); ++c) {
        const ComponentDefect& m = at_mid->c[c];
        const ComponentDefect& o = over->c[c];
        double b = std::min(magnitude(o.e[0]), (Interval(magnitude(m.e[0])) + Interval(magnitude(o.e[1])) * r).sup());
        if (o.smooth) {
          b = std::min(b, (Interval(magnitude(m.e[0])) + Interval(magnitude(m.e[1])) * r +
                           Interval(magnitude(o.e[2])) * r * r / 2.0)
                              .sup());
        }
        if (std::isnan(b)) b = kInf;
        bound = std::max(bound, b);
        component_bound.push_back(b);
      }
    }
    result.lower = std::max(result.lower, lower);
    const bool kink = !over || over->kink;
    // (a piece proven above the target is cut no further unless the law switches branch in it: there the
    // excess is confined to ever shorter pieces round the switch)
    if (bound <= target || (lower > target && !kink && (!tighten || bound <= 2.0 * lower)) ||
        piece.depth >= (kink && (piece.s0 == 0.0 || piece.s1 == 1.0) ? max_depth + kKinkExtraDepth : max_depth) ||
        !(mid > piece.s0 && mid < piece.s1)) {
      result.bound = std::max(result.bound, bound);
      // ‖f*_i‖ ≤ ‖f_seed,i‖ + ‖e_i‖ ≤ λ‖Ẋ_i‖ over the whole piece: X_i moves as a robot of the paper's
      // uncertain system there
      if (over && !component_bound.empty()) {
        const double span = (q.h() * (Interval(piece.s1) - piece.s0)).inf();
        for (std::size_t i = 0; i < over->speed_lo.size(); ++i) {
          const Interval e_norm = CGAL::sqrt(CGAL::square(Interval(component_bound[2 * i])) +
                                             CGAL::square(Interval(component_bound[2 * i + 1])));
          const Interval force = Interval(over->force_hi[i]) + e_norm;
          if (force.sup() <= (Interval(lambda) * over->speed_lo[i]).inf()) result.admissible_robot_s += span;
          // λ* while moving: the least λ for which f*_i is admissible where ‖Ẋ_i‖ ≥ the moving speed
          if (over->speed_lo[i] >= moving_speed)
            result.lambda_star = std::max(result.lambda_star, (force / over->speed_lo[i]).sup());
        }
      }
      if (!(bound <= target) && kink) result.kink_bound = std::max(result.kink_bound, bound);
      ++result.pieces;
      continue;
    }
    stack.push_back({mid, piece.s1, piece.depth + 1});
    stack.push_back({piece.s0, mid, piece.depth + 1});
  }
  return result;
}

}  // namespace

std::array<Vec2, 5> quintic_shift(const Knot& a, const Knot& b, std::size_t i) {
  const double h = b.t - a.t, h2 = h * h;
  const auto low = [i](const Knot& k) { return k.x_lo.empty() ? Vec2::Zero().eval() : k.x_lo[i]; };
  const Vec2 dx = (b.x[i] - a.x[i]) + (low(b) - low(a));
  const Vec2 d = dx - a.v[i] * h - a.a[i] * h2 / 2.0;
  const Vec2 v = (b.v[i] - a.v[i]) * h - a.a[i] * h2;
  const Vec2 acc = (b.a[i] - a.a[i]) * h2;
  return {a.v[i] * h, a.a[i] * h2 / 2.0, 10.0 * d - 4.0 * v + acc / 2.0, -15.0 * d + 7.0 * v - acc,
          6.0 * d - 3.0 * v + acc / 2.0};
}

QuinticState quintic_hermite(const Knot& a, const Knot& b, double t) {
  const double h = b.t - a.t, s = (t - a.t) / h;
  QuinticState out;
  out.x.resize(a.x.size());
  out.v.resize(a.x.size());
  out.a.resize(a.x.size());
  for (std::size_t i = 0; i < a.x.size(); ++i) {
    const std::array<Vec2, 5> c = quintic_shift(a, b, i);
    out.x[i] = a.x[i] + s * (c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * c[4]))));
    out.v[i] = (c[0] + s * (2.0 * c[1] + s * (3.0 * c[2] + s * (4.0 * c[3] + s * 5.0 * c[4])))) / h;
    out.a[i] = (2.0 * c[1] + s * (6.0 * c[2] + s * (12.0 * c[3] + s * 20.0 * c[4]))) / (h * h);
  }
  return out;
}

RowDeviation deviation_from_quintic(const Knot& a, const Knot& b, double t, const std::vector<Vec2>& x,
                                    const std::vector<Vec2>& v) {
  const detail::UpwardRounding upward;
  const KnotInterval q(a, b);
  const Interval s = (Interval(t) - Interval(a.t)) / q.h();
  RowDeviation out;
  for (std::size_t i = 0; i < q.robots(); ++i) {
    Interval dx2(0.0), dv2(0.0);
    for (int l = 0; l < 2; ++l) {
      dx2 += CGAL::square(Interval(x[i][l]) - q.derivative(i, l, 0, s));
      dv2 += CGAL::square(Interval(v[i][l]) - q.derivative(i, l, 1, s));
    }
    out.position_m = std::max(out.position_m, CGAL::sqrt(dx2).sup());
    out.velocity_m_s = std::max(out.velocity_m_s, CGAL::sqrt(dv2).sup());
  }
  return out;
}

StepCubic step_cubic(double ta, const std::vector<Vec2>& xa, const std::vector<Vec2>& va, double tb,
                     const std::vector<Vec2>& xb, const std::vector<Vec2>& vb) {
  StepCubic p{tb, xb, vb, std::vector<Vec2>(xa.size()), std::vector<Vec2>(xa.size())};
  const double h = tb - ta;
  for (std::size_t i = 0; i < xa.size(); ++i) {
    const Vec2 d = xa[i] - xb[i] + vb[i] * h;  // c₂h² − c₃h³
    const Vec2 e = va[i] - vb[i];              // −2c₂h + 3c₃h²
    p.c3[i] = (e + 2.0 * d / h) / (h * h);
    p.c2[i] = d / (h * h) + p.c3[i] * h;
  }
  return p;
}

double distance_to_cubic(const Knot& a, const Knot& b, double t0, double t1, const StepCubic& p) {
  const detail::UpwardRounding upward;
  const KnotInterval q(a, b);
  const Interval w = Interval(t1) - Interval(t0);
  const Interval s0 = (Interval(t0) - Interval(a.t)) / q.h();
  const Interval tau = Interval(t0) - Interval(p.tb);  // p's variable at t0
  double out = 0.0;
  for (std::size_t i = 0; i < q.robots(); ++i) {
    Interval d2(0.0);
    for (int l = 0; l < 2; ++l) {
      const Interval x(p.x[i][l]), v(p.v[i][l]), c2(p.c2[i][l]), c3(p.c3[i][l]);
      // p(t0 + u·w) = Σ P_m u^m, P_m = p⁽ᵐ⁾(t0)·w^m/m!; X the same with its quintic; D_m = X_m − P_m
      const std::array<Interval, 4> cubic{x + tau * (v + tau * (c2 + tau * c3)),
                                          (v + tau * (2.0 * c2 + 3.0 * tau * c3)), c2 + 3.0 * tau * c3, c3};
      std::array<Interval, 6> d;
      Interval wm(1.0), factorial(1.0);
      for (std::size_t m = 0; m < 6; ++m) {
        d[m] = (q.derivative(i, l, static_cast<int>(m), s0) / factorial - (m < 4 ? cubic[m] : Interval(0.0))) * wm;
        wm *= w;
        factorial *= static_cast<double>(m + 1);
      }
      // |D| over eighths U of [0, 1] by the lesser of Horner over U and the mean-value form about U's centre
      // (the ends' D is ~0 where the rows lie on X, and Horner alone over [0, 1] would not see it cancel)
      const auto value = [&](const Interval& u) {
        Interval sum(0.0);
        for (std::size_t m = 6; m-- > 0;) sum = sum * u + d[m];
        return sum;
      };
      const auto slope = [&](const Interval& u) {
        Interval sum(0.0);
        for (std::size_t m = 6; m-- > 1;) sum = sum * u + static_cast<double>(m) * d[m];
        return sum;
      };
      double largest = 0.0;
      constexpr double kPieces = 8.0;
      for (double k = 0.0; k < kPieces; k += 1.0) {
        const Interval u = Interval(k, k + 1.0) / kPieces;
        const double centre = (k + 0.5) / kPieces, r = 0.5 / kPieces;
        const double horner = CGAL::abs(value(u)).sup();
        const double mean_value = (CGAL::abs(value(Interval(centre))) + CGAL::abs(slope(u)) * r).sup();
        largest = std::max(largest, std::min(horner, mean_value));
      }
      d2 += CGAL::square(Interval(largest));
    }
    out = std::max(out, CGAL::sqrt(d2).sup());
  }
  return out;
}

double workspace_margin_on_cubic(const StepCubic& p, double ta, const Box& box, const std::vector<double>& radii) {
  const detail::UpwardRounding upward;
  const Interval h = Interval(ta) - Interval(p.tb);  // p's variable runs over [h, 0]
  constexpr double kPieces = 8.0;
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    for (int l = 0; l < 2; ++l) {
      const Interval x(p.x[i][l]), v(p.v[i][l]), c2(p.c2[i][l]), c3(p.c3[i][l]);
      const auto value = [&](const Interval& s) { return x + s * (v + s * (c2 + s * c3)); };
      const Interval r(radii[i]), lo(box.min[l]), hi(box.max[l]);
      for (double k = 0.0; k < kPieces; k += 1.0) {
        // s over the piece [h (1 − k/8), h (1 − (k+1)/8)] (h < 0); the cubic there by Horner, and by its
        // Taylor expansion about the piece's centre c in δ ∈ [−w, w] (tight where the step is smooth):
        // p(c) + δ (p'(c) + δ (p''(c)/2 + δ c₃))
        const Interval a = h * Interval(1.0 - k / kPieces), b = h * Interval(1.0 - (k + 1.0) / kPieces);
        const Interval s(a.inf(), b.sup());
        const Interval c = (a + b) / 2.0, w = (b - a) / 2.0, delta(-w.sup(), w.sup());
        const Interval centred =
            value(c) + delta * ((v + c * (2.0 * c2 + 3.0 * c * c3)) + delta * ((c2 + 3.0 * c * c3) + delta * c3));
        const Interval horner = value(s);
        const double x_lo = std::max(horner.inf(), centred.inf()), x_hi = std::min(horner.sup(), centred.sup());
        const double margin = std::min((Interval(x_lo) - lo - r).inf(), (hi - r - Interval(x_hi)).inf());
        // (a coefficient that overflowed, a NaN: nothing is proven of the step)
        if (!std::isfinite(margin)) return -std::numeric_limits<double>::infinity();
        least = std::min(least, margin);
      }
    }
  }
  return least;
}

DefectProver::DefectProver(const FieldPolicy& policy, ControlLaw law, const Disturbance& disturbance,
                           const Parameters& parameters, double rho_m)
    : policy_(policy),
      law_(law),
      disturbance_(disturbance),
      parameters_(parameters),
      law_rho_m_(rho_m * parameters.ppc.stress_funnel_factor) {}

// Each robot's defect is proven on pieces of its own (DefectEnclosure::pieces counts them all): where one
// robot needs fine pieces (a barrier's sensing range crossed, a tracking error moving fast), the others are
// not cut with it.
DefectEnclosure DefectProver::field(const Knot& a, const Knot& b, double target, int max_depth, bool tighten) const {
  const detail::UpwardRounding upward;
  const KnotInterval q(a, b);
  // Which robots' barriers may reach robot i over the whole interval: the others are beyond its sensing range
  // on every piece, whose positions lie in the interval's boxes.
  std::vector<detail::IVec> boxes(q.robots());
  for (std::size_t i = 0; i < q.robots(); ++i) {
    boxes[i] = {q.derivative(i, 0, 0, Interval(0.0, 1.0)), q.derivative(i, 1, 0, Interval(0.0, 1.0))};
  }
  std::vector<std::size_t> reads;
  return each_robot(q.robots(), [&](std::size_t i) {
    reads.clear();
    for (std::size_t j = 0; j < q.robots(); ++j) {
      if (j == i || !detail::beyond_sensing(policy_, i, j, boxes[i], boxes[j])) reads.push_back(j);
    }
    return prove(
        q, {i}, reads, {0.0, 1.0},
        [&](const Inputs& in, Defects& d) { return field_defects(policy_, law_, disturbance_, parameters_, in, d); },
        target, max_depth, tighten, parameters_.disturbance.lambda, parameters_.executive.deadlock_speed_m_s);
  });
}

DefectEnclosure DefectProver::escape(const Knot& a, const Knot& b, const EscapeMotion& motion, double target,
                                     int max_depth, bool tighten) const {
  const detail::UpwardRounding upward;
  const KnotInterval q(a, b);
  std::vector<int> slot(a.x.size(), -1);
  for (std::size_t m = 0; m < motion.moving.size(); ++m) slot[static_cast<std::size_t>(motion.moving[m])] = int(m);
  // Start the pieces at the path's waypoint times inside the interval (where x_d's jerk jumps).
  std::vector<double> cuts{0.0, 1.0};
  const double h = b.t - a.t;
  for (double boundary : motion.path.segment_times()) {
    const double s = (motion.start_s + boundary - a.t) / h;
    if (s > 0.0 && s < 1.0) cuts.push_back(s);
  }
  return each_robot(q.robots(), [&](std::size_t i) {
    return prove(
        q, {i}, {i}, slot[i] < 0 ? std::vector<double>{0.0, 1.0} : cuts,  // (one that holds: x_d constant)
        [&](const Inputs& in, Defects& d) {
          return escape_defects(motion, disturbance_, parameters_, law_rho_m_, slot, in, d);
        },
        target, max_depth, tighten, parameters_.disturbance.lambda, parameters_.executive.deadlock_speed_m_s);
  });
}

}  // namespace certnav
