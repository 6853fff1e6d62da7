#pragma once
// Truncated Taylor series in time with interval coefficients, the arithmetic of the defect proof
// (DESIGN §4, lib/src/defect_enclosure.cpp). A series T = (c_0, …, c_K) stands for a function f of t over
// a time box: c_k ⊇ f⁽ᵏ⁾(t)/k! for every t in the box. The rules below (Leibniz for products, its
// recurrence for quotients and logarithms) are polynomial or rational in the coefficients, so evaluating
// them in interval arithmetic encloses the series of the result at every t of the box (inclusion
// isotonicity). The intervals are CGAL's Interval_nt<false>: they round outward only with the FPU rounding
// upward, so every entry point of the proof (DefectProver, deviation_from_quintic) holds an UpwardRounding
// for its whole extent (one mode switch per call instead of two per operation: the proof ran ~2× slower with
// Interval_nt<true>); the libm calls (sin, log) and the disc grid's floor switch back to nearest around
// themselves (ToNearest), where their documented accuracy holds.

#include <CGAL/Interval_nt.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

namespace certnav::detail {

using Interval = CGAL::Interval_nt<false>;
/// \brief Rounding upward for the extent of a proof's entry point (what Interval needs).
using UpwardRounding = CGAL::Protect_FPU_rounding<true>;
/// \brief Rounding to nearest for the extent of a libm call or a double computation inside one.
struct ToNearest {
  CGAL::Protect_FPU_rounding<true> scope{CGAL_FE_TONEAREST};
};

inline Interval hull(const Interval& a, const Interval& b) {
  return {std::min(a.inf(), b.inf()), std::max(a.sup(), b.sup())};
}
/// \brief max |x| over the interval (an upper bound: its endpoints are exact doubles).
inline double magnitude(const Interval& a) { return std::max(-a.inf(), a.sup()); }
/// \brief min |x| over the interval (0 when it holds 0).
inline double mignitude(const Interval& a) {
  if (a.inf() > 0.0) return a.inf();
  if (a.sup() < 0.0) return -a.sup();
  return 0.0;
}
/// \brief The interval widened by `slack` on both sides (rounded outward).
inline Interval widened(const Interval& a, double slack) { return a + Interval(-slack, slack); }

/// \brief sin over an interval: sin(m) ± r around its midpoint m (sin is 1-Lipschitz), in [−1, 1]. glibc's
/// sin is accurate to within 1 ulp on x86-64; 1e-15 more than covers that for a value in [−1, 1].
inline Interval sin_enclosure(const Interval& z) {
  if (!(z.sup() - z.inf() < 6.0)) return {-1.0, 1.0};
  const double m = 0.5 * (z.inf() + z.sup());
  const double r = std::max((Interval(z.sup()) - m).sup(), (Interval(m) - z.inf()).sup());
  const double sin_m = [m] {
    const ToNearest nearest;
    return std::sin(m);
  }();
  const Interval s = widened(Interval(sin_m), 1e-15 + r);
  return {std::max(-1.0, s.inf()), std::min(1.0, s.sup())};
}
inline Interval cos_enclosure(const Interval& z) {
  return sin_enclosure(z + Interval(M_PI_2) + Interval(-2e-16, 2e-16));
}

/// \brief log of a positive interval (log is increasing; glibc's log is accurate to within 1 ulp, widened
/// here by 4).
inline Interval log_enclosure(const Interval& g) {
  const auto down = [](double x, int n) {
    for (int i = 0; i < n; ++i) x = std::nextafter(x, -std::numeric_limits<double>::infinity());
    return x;
  };
  const auto up = [](double x, int n) {
    for (int i = 0; i < n; ++i) x = std::nextafter(x, std::numeric_limits<double>::infinity());
    return x;
  };
  const ToNearest nearest;
  return {down(std::log(g.inf()), 4), up(std::log(g.sup()), 4)};
}

template <std::size_t K>
struct Taylor {
  std::array<Interval, K + 1> c;

  Taylor() { c.fill(Interval(0.0)); }
  explicit Taylor(const Interval& value) : Taylor() { c[0] = value; }
  explicit Taylor(double value) : Taylor(Interval(value)) {}

  Taylor& operator+=(const Taylor& o) {
    for (std::size_t k = 0; k <= K; ++k) c[k] += o.c[k];
    return *this;
  }
  Taylor& operator-=(const Taylor& o) {
    for (std::size_t k = 0; k <= K; ++k) c[k] -= o.c[k];
    return *this;
  }
  Taylor& operator*=(const Interval& s) {
    for (std::size_t k = 0; k <= K; ++k) c[k] *= s;
    return *this;
  }
};

template <std::size_t K>
Taylor<K> operator+(Taylor<K> a, const Taylor<K>& b) {
  return a += b;
}
template <std::size_t K>
Taylor<K> operator-(Taylor<K> a, const Taylor<K>& b) {
  return a -= b;
}
template <std::size_t K>
Taylor<K> operator-(const Taylor<K>& a) {
  Taylor<K> r;
  for (std::size_t k = 0; k <= K; ++k) r.c[k] = -a.c[k];
  return r;
}
template <std::size_t K>
Taylor<K> operator*(Taylor<K> a, const Interval& s) {
  return a *= s;
}
template <std::size_t K>
Taylor<K> operator*(const Interval& s, Taylor<K> a) {
  return a *= s;
}
template <std::size_t K>
Taylor<K> operator*(double s, Taylor<K> a) {
  return a *= Interval(s);
}
template <std::size_t K>
Taylor<K> operator+(Taylor<K> a, double s) {
  a.c[0] += Interval(s);
  return a;
}
template <std::size_t K>
Taylor<K> operator+(double s, Taylor<K> a) {
  return a + s;
}
template <std::size_t K>
Taylor<K> operator-(double s, const Taylor<K>& a) {
  return -a + s;
}

/// (fg)_k = Σ_j f_j g_(k−j)
template <std::size_t K>
Taylor<K> operator*(const Taylor<K>& a, const Taylor<K>& b) {
  Taylor<K> r;
  for (std::size_t k = 0; k <= K; ++k) {
    Interval s(0.0);
    for (std::size_t j = 0; j <= k; ++j) s += a.c[j] * b.c[k - j];
    r.c[k] = s;
  }
  return r;
}

/// q = a/b: q_k = (a_k − Σ_(j≥1) b_j q_(k−j)) / b_0. The caller proves b_0 away from zero.
template <std::size_t K>
Taylor<K> operator/(const Taylor<K>& a, const Taylor<K>& b) {
  Taylor<K> q;
  for (std::size_t k = 0; k <= K; ++k) {
    Interval s = a.c[k];
    for (std::size_t j = 1; j <= k; ++j) s -= b.c[j] * q.c[k - j];
    q.c[k] = s / b.c[0];
  }
  return q;
}

/// l = log g (g_0 > 0, proven by the caller): l' = g'/g, i.e. k l_k g_0 = k g_k − Σ_(j=1)^(k−1) j l_j g_(k−j).
template <std::size_t K>
Taylor<K> log(const Taylor<K>& g) {
  Taylor<K> l;
  l.c[0] = log_enclosure(g.c[0]);
  for (std::size_t k = 1; k <= K; ++k) {
    Interval s = Interval(static_cast<double>(k)) * g.c[k];
    for (std::size_t j = 1; j < k; ++j) s -= Interval(static_cast<double>(j)) * l.c[j] * g.c[k - j];
    l.c[k] = s / (Interval(static_cast<double>(k)) * g.c[0]);
  }
  return l;
}

/// r = √q (q_0 > 0, proven by the caller): 2 r_0 r_k = q_k − Σ_(j=1)^(k−1) r_j r_(k−j).
template <std::size_t K>
Taylor<K> sqrt(const Taylor<K>& q) {
  Taylor<K> r;
  r.c[0] = CGAL::sqrt(q.c[0]);
  for (std::size_t k = 1; k <= K; ++k) {
    Interval s = q.c[k];
    for (std::size_t j = 1; j < k; ++j) s -= r.c[j] * r.c[k - j];
    r.c[k] = s / (2.0 * r.c[0]);
  }
  return r;
}

/// The coefficientwise hull of two series (each enclosing f on part of the box: the hull encloses f on all of it).
template <std::size_t K>
Taylor<K> hull(const Taylor<K>& a, const Taylor<K>& b) {
  Taylor<K> r;
  for (std::size_t k = 0; k <= K; ++k) r.c[k] = hull(a.c[k], b.c[k]);
  return r;
}

/// A point of the plane whose coordinates are series.
template <std::size_t K>
struct TaylorVec {
  Taylor<K> x, y;
  TaylorVec& operator+=(const TaylorVec& o) {
    x += o.x;
    y += o.y;
    return *this;
  }
  TaylorVec& operator-=(const TaylorVec& o) {
    x -= o.x;
    y -= o.y;
    return *this;
  }
};
template <std::size_t K>
TaylorVec<K> operator-(TaylorVec<K> a, const TaylorVec<K>& b) {
  return a -= b;
}
template <std::size_t K>
TaylorVec<K> operator*(const Taylor<K>& s, const TaylorVec<K>& v) {
  return {s * v.x, s * v.y};
}
template <std::size_t K>
Taylor<K> squared_norm(const TaylorVec<K>& v) {
  return v.x * v.x + v.y * v.y;
}

}  // namespace certnav::detail
