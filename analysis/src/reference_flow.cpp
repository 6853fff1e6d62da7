#include "reference_flow.hpp"

#include <boost/numeric/odeint.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace certnav {
namespace {

using State = std::vector<double>;

// The law undefined on the flow's way: the integration stops and proposes nothing.
struct Undefined : std::runtime_error {
  Undefined() : std::runtime_error("the closed loop is undefined on the flow") {}
};

// ż = (v, ẍ) with z = (x − x_origin, v) per robot: the closed loop's state packing of ClosedLoop::derivative
// (x, y, vx, vy per robot), its positions offset by the interval's first knot.
class RelativeSystem {
 public:
  RelativeSystem(ClosedLoop& loop, const std::vector<Vec2>& origin)
      : loop_(loop), origin_(origin), y_(4 * origin.size()), ydot_(4 * origin.size()) {}

  void operator()(const State& z, State& dz, double t) {
    for (std::size_t i = 0; i < origin_.size(); ++i) {
      y_[4 * i] = origin_[i].x() + z[4 * i];
      y_[4 * i + 1] = origin_[i].y() + z[4 * i + 1];
      y_[4 * i + 2] = z[4 * i + 2];
      y_[4 * i + 3] = z[4 * i + 3];
    }
    if (!loop_.derivative(t, y_.data(), ydot_.data())) throw Undefined();
    for (std::size_t k = 0; k < ydot_.size(); ++k) {
      if (!std::isfinite(ydot_[k])) throw Undefined();
    }
    dz = ydot_;
  }

 private:
  ClosedLoop& loop_;
  const std::vector<Vec2>& origin_;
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
    double error = 0.0;
    s.x[i][l] = two_sum(s.x[i][l], d[l] + s.x_lo[i][l], error);
    s.x_lo[i][l] = error;
  }
}

std::optional<FlowState> ReferenceFlow::advance(double t_a, const FlowState& from, double t_b) {
  namespace odeint = boost::numeric::odeint;
  const std::size_t n = from.x.size();
  State z(4 * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!from.x_lo.empty()) {  // (the low parts of the positions start the offset from the high parts)
      z[4 * i] = from.x_lo[i].x();
      z[4 * i + 1] = from.x_lo[i].y();
    }
    z[4 * i + 2] = from.v[i].x();
    z[4 * i + 3] = from.v[i].y();
  }
  RelativeSystem system(loop_, from.x);
  auto stepper = odeint::make_controlled(kAbsoluteTolerance, kRelativeTolerance, odeint::runge_kutta_dopri5<State>());
  double t = t_a;
  double dt = (t_b - t_a) / 16.0;
  try {
    // (at most 1e6 tries: a span of 0.05 s in steps of 50 ns; more is a collapsing step size)
    for (long tries = 0; t < t_b; ++tries) {
      if (tries > 1000000 || !(dt > 0.0)) return std::nullopt;
      dt = std::min(dt, t_b - t);
      stepper.try_step(system, z, t, dt);  // on success t advances by the step, and dt is the next step's
    }
  } catch (const Undefined&) {
    return std::nullopt;
  }
  FlowState out{from.x, std::vector<Vec2>(n), std::vector<Vec2>(n, Vec2::Zero())};
  for (std::size_t i = 0; i < n; ++i) {
    add_to_position(out, i, Vec2(z[4 * i], z[4 * i + 1]));
    out.v[i] = {z[4 * i + 2], z[4 * i + 3]};
  }
  return out;
}

}  // namespace certnav
