#include "certnav/lib/field_policy.hpp"

#include "certnav/lib/sweep_order.hpp"

#include <ceres/jet.h>
#include <ceres/version.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace certnav {
namespace {

using Jet = ceres::Jet<double, 1>;
template <class T>
using P2 = Eigen::Matrix<T, 2, 1>;

// β(d, y) of DESIGN §1.1 for double or Jet d.
template <class T>
T beta(const T& d, double y, double beta_bar) {
  if (!(d < T(y))) return T(beta_bar);
  const T s = T(1.0) - d / y;
  return beta_bar * (T(1.0) - s * s * s);
}

// db/dd for b = 1/β: −β'/β², with β' = 3β̄/y·(1 − d/y)²; zero for d ≥ y. Margins ≤ 0 (a collision,
// which the integrator's root functions stop at) are clamped to keep the arithmetic finite.
template <class T>
T barrier_slope(T d, double y, double beta_bar) {
  if (!(d < T(y))) return T(0.0);
  if (d < T(1e-12)) d = T(1e-12);
  const T s = T(1.0) - d / y;
  const T b = beta(d, y, beta_bar);
  return -(3.0 * beta_bar / y) * s * s / (b * b);
}

}  // namespace

SwitchValue switch_beta(double d, double y, double beta_bar) {
  if (d >= y) return {beta_bar, 0.0, 0.0};
  const double s = 1.0 - d / y;
  return {beta_bar * (1.0 - s * s * s), 3.0 * beta_bar / y * s * s, -6.0 * beta_bar / (y * y) * s};
}

struct FieldPolicy::Impl {
  FieldParameters p;
  std::vector<double> radii;
  std::vector<Vec2> goals;
  std::vector<Disc> discs;
  double pair_reach = 0.0;  // largest centre distance at which two robots interact

  // Static grid of the obstacle discs: each disc is listed in every cell its influence can reach.
  Vec2 grid_origin{0.0, 0.0};
  double cell = 0.5;  // [m]: each cell lists the discs whose influence can reach it
  long nx = 0, ny = 0;
  std::vector<std::vector<int>> disc_cells;

  // Scratch, reused across evaluations (one policy per simulation thread).
  mutable std::vector<std::pair<int, int>> pairs;
  mutable std::vector<std::pair<int, int>> candidates;
  mutable SweepOrder sweep;
  mutable std::vector<P2<Jet>> x_jet, v_ref_jet;

  void build_disc_grid() {
    const double r_max = radii.empty() ? 0.0 : *std::max_element(radii.begin(), radii.end());
    if (discs.empty()) return;
    Vec2 lo = discs[0].center, hi = discs[0].center;
    std::vector<double> reach(discs.size());
    for (std::size_t k = 0; k < discs.size(); ++k) {
      const double s = r_max + discs[k].radius_m;
      reach[k] = std::sqrt(s * s + p.sigma_o_m2 + p.sensing_obstacle_m2);
      lo = lo.cwiseMin((discs[k].center.array() - reach[k]).matrix());
      hi = hi.cwiseMax((discs[k].center.array() + reach[k]).matrix());
    }
    grid_origin = lo;
    nx = static_cast<long>(std::ceil((hi.x() - lo.x()) / cell)) + 1;
    ny = static_cast<long>(std::ceil((hi.y() - lo.y()) / cell)) + 1;
    disc_cells.assign(static_cast<std::size_t>(nx * ny), {});
    for (std::size_t k = 0; k < discs.size(); ++k) {
      const long i0 = static_cast<long>((discs[k].center.x() - reach[k] - lo.x()) / cell);
      const long i1 = static_cast<long>((discs[k].center.x() + reach[k] - lo.x()) / cell);
      const long j0 = static_cast<long>((discs[k].center.y() - reach[k] - lo.y()) / cell);
      const long j1 = static_cast<long>((discs[k].center.y() + reach[k] - lo.y()) / cell);
      for (long j = std::max(0L, j0); j <= std::min(ny - 1, j1); ++j) {
        for (long i = std::max(0L, i0); i <= std::min(nx - 1, i1); ++i) {
          disc_cells[static_cast<std::size_t>(j * nx + i)].push_back(static_cast<int>(k));
        }
      }
    }
  }

  [[nodiscard]] const std::vector<int>* discs_near(const Vec2& x) const {
    if (disc_cells.empty()) return nullptr;
    const auto i = static_cast<long>(std::floor((x.x() - grid_origin.x()) / cell));
    const auto j = static_cast<long>(std::floor((x.y() - grid_origin.y()) / cell));
    if (i < 0 || j < 0 || i >= nx || j >= ny) return nullptr;
    return &disc_cells[static_cast<std::size_t>(j * nx + i)];
  }

  [[nodiscard]] double pair_margin(const std::vector<Vec2>& x, int i, int j) const {
    const double s = radii[static_cast<std::size_t>(i)] + radii[static_cast<std::size_t>(j)];
    return (x[static_cast<std::size_t>(i)] - x[static_cast<std::size_t>(j)]).squaredNorm() - s * s - p.sigma_m2;
  }

  [[nodiscard]] double disc_margin(const Vec2& x, double r, const Disc& d) const {
    const double s = r + d.radius_m;
    return (x - d.center).squaredNorm() - s * s - p.sigma_o_m2;
  }

  // Robot pairs i < j with d_ij < s̲, sorted by (i, j): a fixed summation order, same inputs, same bits.
  // Candidates from the x-sweep: a pair in range has |x_i − x_j| < pair_reach (its margin's rounding is
  // far below the window's relative 1e-6), so the sweep misses none and the margin test decides as the
  // all-pairs loop does.
  void find_pairs(const std::vector<Vec2>& x) const {
    pairs.clear();
    if (!sweep.sort(x)) {
      all_pairs(x);  // (positions that are not finite: the plain loop, whose tests then fail alike)
      return;
    }
    sweep.pairs_within(x, pair_reach * (1.0 + 1e-6) + 1e-12, candidates);
    for (const auto& [i, j] : candidates) {
      if (pair_margin(x, i, j) < p.sensing_m2) pairs.emplace_back(i, j);
    }
  }

  void all_pairs(const std::vector<Vec2>& x) const {
    for (std::size_t i = 0; i < x.size(); ++i) {
      for (std::size_t j = i + 1; j < x.size(); ++j) {
        if (pair_margin(x, static_cast<int>(i), static_cast<int>(j)) < p.sensing_m2) {
          pairs.emplace_back(static_cast<int>(i), static_cast<int>(j));
        }
      }
    }
  }

  // The goal's pull −∇ of the goal term of Φ at γ = x − g: −kγ, or −kγ/√(1 + (k‖γ‖/c)²) with the speed bound
  // c = goal_speed_m_s (parameters.hpp).
  template <class T>
  P2<T> goal_pull(const P2<T>& gamma) const {
    if (!(p.goal_speed_m_s > 0.0)) return -p.k_goal * gamma;
    using std::sqrt;
    const double q = p.k_goal / p.goal_speed_m_s;
    const T scale = T(-p.k_goal) / sqrt(T(1.0) + q * q * gamma.squaredNorm());
    return scale * gamma;
  }

  // The goal term of Φ: (k/2)‖γ‖², or (c²/k)(√(1 + q²‖γ‖²) − 1) = k‖γ‖²/(1 + √(1 + q²‖γ‖²)), q = k/c (the second
  // form without the cancellation near the goal).
  double goal_potential(const Vec2& gamma) const {
    const double r2 = gamma.squaredNorm();
    if (!(p.goal_speed_m_s > 0.0)) return 0.5 * p.k_goal * r2;
    const double q = p.k_goal / p.goal_speed_m_s;
    return p.k_goal * r2 / (1.0 + std::sqrt(1.0 + q * q * r2));
  }

  // Robot i's terms of v_ri that no other robot enters: its goal's pull and its discs' barriers (in the order
  // both v_ref and v_ref_of sum them, so that they agree to the bit).
  template <class T>
  P2<T> own_terms(std::size_t i, const std::vector<P2<T>>& x, const std::vector<Vec2>& x_value) const {
    P2<T> out = goal_pull<T>(x[i] - goals[i].cast<T>());
    if (const auto* near = discs_near(x_value[i])) {
      for (int k : *near) {
        const Disc& disc = discs[static_cast<std::size_t>(k)];
        if (disc_margin(x_value[i], radii[i], disc) >= p.sensing_obstacle_m2) continue;
        const P2<T> diff = x[i] - disc.center.cast<T>();
        const double s = radii[i] + disc.radius_m;
        const T d = diff.squaredNorm() - T(s * s + p.sigma_o_m2);
        out -= T(2.0) * barrier_slope(d, p.sensing_obstacle_m2, p.beta_bar) * diff;
      }
    }
    return out;
  }

  // Positions as jets x_j + ẋ_j·δ (their derivative part the velocity), into x_jet.
  const std::vector<P2<Jet>>& jets_of(const std::vector<Vec2>& x, const std::vector<Vec2>& v) const {
    x_jet.resize(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      x_jet[i] = P2<Jet>(Jet(x[i].x(), 0), Jet(x[i].y(), 0));
      x_jet[i].x().v[0] = v[i].x();
      x_jet[i].y().v[0] = v[i].y();
    }
    return x_jet;
  }

  // v_r for all robots, with T = double or Jet (positions carry their velocity as derivative).
  template <class T>
  void v_ref(const std::vector<P2<T>>& x, const std::vector<Vec2>& x_value, std::vector<P2<T>>& out) const {
    const std::size_t n = x.size();
    out.resize(n);
    for (std::size_t i = 0; i < n; ++i) out[i] = own_terms(i, x, x_value);
    for (const auto& [i, j] : pairs) {
      const auto a = static_cast<std::size_t>(i);
      const auto b = static_cast<std::size_t>(j);
      const P2<T> diff = x[a] - x[b];
      const double s = radii[a] + radii[b];
      const T d = diff.squaredNorm() - T(s * s + p.sigma_m2);
      const P2<T> push = T(2.0) * barrier_slope(d, p.sensing_m2, p.beta_bar) * diff;
      out[a] -= push;  // −∂b_ij/∂x_i
      out[b] += push;  // −∂b_ij/∂x_j = +∂b_ij/∂x_i
    }
  }

  // v_r of robot i alone, with T = Jet (positions carry their velocity as derivative): its goal, its discs, and
  // every other robot in range, each pair's margin tested as find_pairs does.
  P2<Jet> v_ref_of(std::size_t i, const std::vector<P2<Jet>>& x, const std::vector<Vec2>& x_value) const {
    P2<Jet> out = own_terms(i, x, x_value);
    for (std::size_t j = 0; j < x.size(); ++j) {
      if (j == i || pair_margin(x_value, static_cast<int>(i), static_cast<int>(j)) >= p.sensing_m2) continue;
      const P2<Jet> diff = x[i] - x[j];
      const double s = radii[i] + radii[j];
      const Jet d = diff.squaredNorm() - Jet(s * s + p.sigma_m2);
      out -= Jet(2.0) * barrier_slope(d, p.sensing_m2, p.beta_bar) * diff;
    }
    return out;
  }
};

FieldPolicy::FieldPolicy(const FieldParameters& parameters, std::vector<double> radii, std::vector<Vec2> goals,
                         std::vector<Disc> obstacle_discs)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.p = parameters;
  m.radii = std::move(radii);
  m.goals = std::move(goals);
  m.discs = std::move(obstacle_discs);
  const double r_max = m.radii.empty() ? 0.0 : *std::max_element(m.radii.begin(), m.radii.end());
  m.pair_reach = std::sqrt(4.0 * r_max * r_max + m.p.sigma_m2 + m.p.sensing_m2);
  m.build_disc_grid();
}

FieldPolicy::~FieldPolicy() = default;
FieldPolicy::FieldPolicy(FieldPolicy&&) noexcept = default;
FieldPolicy& FieldPolicy::operator=(FieldPolicy&&) noexcept = default;

std::size_t FieldPolicy::size() const { return impl_->radii.size(); }
const FieldParameters& FieldPolicy::parameters() const { return impl_->p; }
const std::vector<double>& FieldPolicy::radii() const { return impl_->radii; }
const std::vector<Vec2>& FieldPolicy::goals() const { return impl_->goals; }
const std::vector<Disc>& FieldPolicy::obstacle_discs() const { return impl_->discs; }

void FieldPolicy::discs_near_box(const Vec2& lo, const Vec2& hi, std::vector<int>& out) const {
  const Impl& m = *impl_;
  out.clear();
  if (m.disc_cells.empty()) return;
  // (a box reaching past the grid: its cells outside list nothing, as discs_near finds nothing there)
  const auto cell_of = [&](double value, double origin, long count) {
    return std::clamp(static_cast<long>(std::floor((value - origin) / m.cell)), -1L, count);
  };
  const long i0 = std::max(0L, cell_of(lo.x(), m.grid_origin.x(), m.nx));
  const long i1 = std::min(m.nx - 1, cell_of(hi.x(), m.grid_origin.x(), m.nx));
  const long j0 = std::max(0L, cell_of(lo.y(), m.grid_origin.y(), m.ny));
  const long j1 = std::min(m.ny - 1, cell_of(hi.y(), m.grid_origin.y(), m.ny));
  for (long j = j0; j <= j1; ++j) {
    for (long i = i0; i <= i1; ++i) {
      const auto& listed = m.disc_cells[static_cast<std::size_t>(j * m.nx + i)];
      out.insert(out.end(), listed.begin(), listed.end());
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

void FieldPolicy::reference_velocity(const std::vector<Vec2>& x, const std::vector<Vec2>& v, std::vector<Vec2>& v_ref,
                                     std::vector<Vec2>& v_ref_dot) const {
  const Impl& m = *impl_;
  m.find_pairs(x);
  std::vector<P2<Jet>>& out = m.v_ref_jet;
  m.v_ref(m.jets_of(x, v), x, out);
  v_ref.resize(x.size());
  v_ref_dot.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    v_ref[i] = {out[i].x().a, out[i].y().a};
    v_ref_dot[i] = {out[i].x().v[0], out[i].y().v[0]};
  }
}

namespace {
// u_i = v̇_ri + v_ri − k_v e_vi, or the printed law's v̇_ri − v_ri − k_v e_vi.
Vec2 law_input(ControlLaw law, double kv, const Vec2& v, const Vec2& v_ref, const Vec2& v_ref_dot) {
  const Vec2 ev = v - v_ref;
  return law == ControlLaw::kCorrected ? Vec2(v_ref_dot + v_ref - kv * ev) : Vec2(v_ref_dot - v_ref - kv * ev);
}
}  // namespace

void FieldPolicy::control(ControlLaw law, const std::vector<Vec2>& x, const std::vector<Vec2>& v, Control& out) const {
  reference_velocity(x, v, out.v_ref, out.v_ref_dot);
  out.u.resize(x.size());
  const double kv = impl_->p.k_velocity;
  for (std::size_t i = 0; i < x.size(); ++i) out.u[i] = law_input(law, kv, v[i], out.v_ref[i], out.v_ref_dot[i]);
}

void FieldPolicy::control_of(ControlLaw law, const std::vector<std::size_t>& robots, const std::vector<Vec2>& x,
                             const std::vector<Vec2>& v, Control& out) const {
  const Impl& m = *impl_;
  const std::vector<P2<Jet>>& xj = m.jets_of(x, v);
  out.u.resize(x.size());
  out.v_ref.resize(x.size());
  out.v_ref_dot.resize(x.size());
  for (std::size_t i : robots) {
    const P2<Jet> r = m.v_ref_of(i, xj, x);
    out.v_ref[i] = {r.x().a, r.y().a};
    out.v_ref_dot[i] = {r.x().v[0], r.y().v[0]};
    out.u[i] = law_input(law, m.p.k_velocity, v[i], out.v_ref[i], out.v_ref_dot[i]);
  }
}

double FieldPolicy::lyapunov(const std::vector<Vec2>& x, const std::vector<Vec2>& v,
                             const std::vector<Vec2>& v_ref) const {
  double value = potential(x);
  for (std::size_t i = 0; i < x.size(); ++i) value += 0.5 * (v[i] - v_ref[i]).squaredNorm();
  return value;
}

double FieldPolicy::lyapunov_rate_bound(const std::vector<Vec2>& v, const std::vector<Vec2>& v_ref,
                                        double lambda) const {
  const double kv = impl_->p.k_velocity;
  double b = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    b -= v_ref[i].squaredNorm() + 0.5 * kv * (v[i] - v_ref[i]).squaredNorm() -
         lambda * lambda * v[i].squaredNorm() / (2.0 * kv);
  }
  return b;
}

double FieldPolicy::lyapunov_rate_bound(const std::vector<Vec2>& v, const std::vector<Vec2>& v_ref,
                                        const std::vector<Vec2>& force) const {
  const double kv = impl_->p.k_velocity;
  double b = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    b -= v_ref[i].squaredNorm() + 0.5 * kv * (v[i] - v_ref[i]).squaredNorm() - force[i].squaredNorm() / (2.0 * kv);
  }
  return b;
}

double FieldPolicy::potential(const std::vector<Vec2>& x) const {
  const Impl& m = *impl_;
  m.find_pairs(x);
  const double far = 1.0 / m.p.beta_bar;
  double phi = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    phi += m.goal_potential(x[i] - m.goals[i]);
    if (const auto* near = m.discs_near(x[i])) {
      for (int k : *near) {
        const double d = m.disc_margin(x[i], m.radii[i], m.discs[static_cast<std::size_t>(k)]);
        if (d < m.p.sensing_obstacle_m2)
          phi += 1.0 / beta(std::max(d, 1e-12), m.p.sensing_obstacle_m2, m.p.beta_bar) - far;
      }
    }
  }
  for (const auto& [i, j] : m.pairs) {
    phi += 1.0 / beta(std::max(m.pair_margin(x, i, j), 1e-12), m.p.sensing_m2, m.p.beta_bar) - far;
  }
  return phi;
}

void FieldPolicy::min_margins(const std::vector<Vec2>& x, std::vector<double>& margin) const {
  const Impl& m = *impl_;
  m.find_pairs(x);
  const double cap = std::min(m.p.sensing_m2, m.p.sensing_obstacle_m2);
  margin.assign(x.size(), cap);
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (const auto* near = m.discs_near(x[i])) {
      for (int k : *near)
        margin[i] = std::min(margin[i], m.disc_margin(x[i], m.radii[i], m.discs[static_cast<std::size_t>(k)]));
    }
  }
  for (const auto& [i, j] : m.pairs) {
    const double d = m.pair_margin(x, i, j);
    margin[static_cast<std::size_t>(i)] = std::min(margin[static_cast<std::size_t>(i)], d);
    margin[static_cast<std::size_t>(j)] = std::min(margin[static_cast<std::size_t>(j)], d);
  }
}

}  // namespace certnav

namespace certnav {
const char* ceres_version() { return CERES_VERSION_STRING; }
}  // namespace certnav
