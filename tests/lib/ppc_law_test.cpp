// PPC tracking (paper eqs. 7–8): the funnel |e_ℓ| < ρ holds under the paper's disturbance, V_ppc
// decreases without disturbance, and an error outside the funnel is reported, not silently tracked.
#include "certnav/lib/ppc_law.hpp"
#include "certnav/lib/timed_path.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace certnav {
namespace {

struct Track {
  double min_margin = 1e300;
  double max_v_increase = -1e300;
  Vec2 final_error;
};

// Fixed-step RK4 of ẍ = u + f along the timed path (a test-local integrator: the law is what is tested).
Track track(double rho, const Vec2& initial_error, double amplitude) {
  const TimedPath path({{{0, 0}}, {{2, 1}}, {{2, 3}}}, 0.5);
  const double k = 0.5, kv = 0.5, dt = 1e-3;
  Vec2 x = initial_error, v = Vec2::Zero();
  Track out;
  double v_prev = ppc_control(k, kv, rho, x, v, path.at(0, 0.0)).lyapunov;
  const auto accel = [&](double t, const Vec2& xx, const Vec2& vv) {
    const Vec2 f = amplitude * vv.norm() * std::sin(2.0 * t) * Vec2(0.6, 0.8);
    return Vec2(ppc_control(k, kv, rho, xx, vv, path.at(0, t)).u + f);
  };
  for (double t = 0.0; t < path.duration_s() + 5.0; t += dt) {
    const Vec2 a1 = accel(t, x, v);
    const Vec2 a2 = accel(t + dt / 2, x + dt / 2 * v, v + dt / 2 * a1);
    const Vec2 a3 = accel(t + dt / 2, x + dt / 2 * (v + dt / 2 * a1), v + dt / 2 * a2);
    const Vec2 a4 = accel(t + dt, x + dt * (v + dt / 2 * a2), v + dt * a3);
    x += dt * v + dt * dt / 6.0 * (a1 + a2 + a3);
    v += dt / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4);
    const PpcOutput o = ppc_control(k, kv, rho, x, v, path.at(0, t + dt));
    out.min_margin = std::min(out.min_margin, o.funnel_margin_m);
    out.max_v_increase = std::max(out.max_v_increase, o.lyapunov - v_prev);
    v_prev = o.lyapunov;
    out.final_error = o.error;
  }
  return out;
}

TEST(PpcLaw, KeepsTheTrackingErrorInsideTheFunnelUnderThePapersDisturbance) {
  const Track t = track(0.05, {0.03, -0.02}, 0.5);
  EXPECT_GT(t.min_margin, 0.0);
  EXPECT_LT(t.final_error.norm(), 0.01);
}

TEST(PpcLaw, LyapunovFunctionDecreasesWithoutDisturbance) {
  const Track t = track(0.05, {0.03, -0.02}, 0.0);
  EXPECT_LE(t.max_v_increase, 1e-9);
}

TEST(PpcLaw, AnErrorOutsideTheFunnelIsReported) {
  const PpcOutput o = ppc_control(0.5, 0.5, 0.05, {0.06, 0.0}, {0.0, 0.0}, {});
  EXPECT_LE(o.funnel_margin_m, 0.0);
  EXPECT_TRUE(std::isinf(o.lyapunov));
  EXPECT_EQ(o.u, Vec2::Zero());
}

}  // namespace
}  // namespace certnav
