#include "trace_faithfulness.hpp"

#include "certnav/lib/defect_enclosure.hpp"
#include "certnav/lib/disturbance.hpp"

#include <algorithm>
#include <cmath>

namespace certnav {
namespace {

// A phase of the trace: rows [first, last], the field or one escape.
struct Phase {
  std::size_t first = 0, last = 0;
  const ReplayEscape* escape = nullptr;
};

std::vector<Phase> phases_of(const RunTrace& trace, const std::vector<ReplayEscape>& escapes) {
  std::vector<Phase> out;
  std::size_t start = 0;
  for (const ReplayEscape& e : escapes) {
    if (e.call_row > start) out.push_back({start, e.call_row, nullptr});
    out.push_back({e.call_row, e.last_row, &e});
    start = e.last_row;
  }
  if (trace.t.size() > start + 1) out.push_back({start, trace.t.size() - 1, nullptr});
  return out;
}

// Knots among the rows of a phase, by their times alone: its first and last rows, and greedily the first
// row at least kKnotSpacing_s after the previous knot that leaves as much before the phase's end (so no
// interval but a phase's only one is shorter than the spacing).
std::vector<std::size_t> knots_of(const RunTrace& trace, const Phase& phase) {
  constexpr double spacing = FaithfulnessBounds::kKnotSpacing_s;
  std::vector<std::size_t> knots{phase.first};
  const double end = trace.t[phase.last];
  for (std::size_t k = phase.first + 1; k < phase.last; ++k) {
    if (trace.t[k] - trace.t[knots.back()] >= spacing && end - trace.t[k] >= spacing) knots.push_back(k);
  }
  knots.push_back(phase.last);
  return knots;
}

}  // namespace

FaithfulnessFindings prove_faithful(const PreparedScene& prepared, const Funnel& funnel, ControlLaw law,
                                    std::uint64_t seed, const RunTrace& trace,
                                    const std::vector<ReplayEscape>& escapes) {
  FaithfulnessFindings f;
  for (std::size_t k = 1; k < trace.t.size(); ++k) {
    if (!(trace.t[k] > trace.t[k - 1])) return f;  // (a verdict of its own; nothing is proven of such a trace)
  }
  const Parameters& p = prepared.scene.parameters;
  const std::size_t n = prepared.scene.robots.size();
  const FieldPolicy policy(p.field, prepared.radii(), prepared.goals(), prepared.cover.discs);
  const Disturbance disturbance(p.disturbance, n, seed);
  ClosedLoop loop(policy, disturbance, law, p, prepared.goals(), funnel.rho_m);
  const DefectProver prover(policy, law, disturbance, p, funnel.rho_m);
  std::vector<double> y(4 * n), ydot(4 * n);
  const auto knot_at = [&](std::size_t row) {
    Knot knot{trace.t[row], trace.x[row], trace.v[row], std::vector<Vec2>(n)};
    for (std::size_t i = 0; i < n; ++i) {
      y[4 * i] = knot.x[i].x();
      y[4 * i + 1] = knot.x[i].y();
      y[4 * i + 2] = knot.v[i].x();
      y[4 * i + 3] = knot.v[i].y();
    }
    loop.derivative(knot.t, y.data(), ydot.data());
    for (std::size_t i = 0; i < n; ++i) knot.a[i] = {ydot[4 * i + 2], ydot[4 * i + 3]};
    return knot;
  };
  double admissible_robot_s[2] = {0.0, 0.0};  // field, escapes
  for (const Phase& phase : phases_of(trace, escapes)) {
    if (phase.escape) {
      loop.begin_escape(phase.escape->motion);
    } else {
      loop.end_escape();
    }
    PhaseProof& proof = phase.escape ? f.escape : f.field;
    // Knot intervals by time, each proven whole or, failing that, cut at its middle row while it is long
    // enough: longer intervals carry less of the rows' rounding, shorter ones follow the law's fast
    // transients. Cutting cannot help a forgery: X still meets the law's acceleration at every knot, and a
    // trajectory off the closed loop needs the same force over however short an interval.
    const std::vector<std::size_t> coarse = knots_of(trace, phase);
    std::vector<std::pair<std::size_t, std::size_t>> todo;
    for (std::size_t j = coarse.size() - 1; j > 0; --j) todo.emplace_back(coarse[j - 1], coarse[j]);
    while (!todo.empty()) {
      const auto [first, last] = todo.back();
      todo.pop_back();
      const Knot a = knot_at(first), b = knot_at(last);
      const double delta =
          phase.escape ? FaithfulnessBounds::kDefectEscape_m_s2 : FaithfulnessBounds::kDefectField_m_s2;
      const DefectEnclosure e =
          phase.escape ? prover.escape(a, b, phase.escape->motion, delta) : prover.field(a, b, delta);
      const double span = b.t - a.t;
      const bool proven = e.bound <= delta;
      if (!proven && last > first + 1 && span >= 2.0 * FaithfulnessBounds::kShortestCut_s) {
        const std::size_t middle = first + (last - first) / 2;
        todo.emplace_back(middle, last);
        todo.emplace_back(first, middle);
        continue;
      }
      ++proof.intervals;
      proof.pieces += e.pieces;
      proof.span_s += span;
      admissible_robot_s[phase.escape ? 1 : 0] += e.admissible_robot_s;
      if (proven) {
        ++proof.proven;
        proof.proven_s += span;
      } else {
        // A window δ cannot be proven on: its own bound, tightened to within twice what is proven there (for the
        // first kTightenedWindows of a phase kind: a forged trace has windows everywhere), and the most velocity
        // that much force carries over it.
        const bool tighten = proof.intervals - proof.proven <= FaithfulnessBounds::kTightenedWindows;
        const DefectEnclosure w = !tighten       ? e
                                  : phase.escape ? prover.escape(a, b, phase.escape->motion, delta, 14, true)
                                                 : prover.field(a, b, delta, 14, true);
        proof.switching += w.kink_bound > 0.0 ? 1U : 0U;
        proof.unproven_lower = std::max(proof.unproven_lower, w.lower);
        proof.window_bound = std::max(proof.window_bound, w.bound);
        proof.window_impulse += w.bound * span;
      }
      if (span >= FaithfulnessBounds::kKnotSpacing_s && e.lower > proof.largest_lower) {
        proof.largest_lower = e.lower;
        proof.largest_lower_t = a.t;
      }
      for (std::size_t row = first + 1; row < last; ++row) {
        const QuinticState on = quintic_hermite(a, b, trace.t[row]);
        for (std::size_t i = 0; i < n; ++i) {
          f.row_deviation_m = std::max(f.row_deviation_m, (trace.x[row][i] - on.x[i]).norm());
          f.row_deviation_m_s = std::max(f.row_deviation_m_s, (trace.v[row][i] - on.v[i]).norm());
        }
      }
    }
  }
  for (auto [proof, robot_s] : {std::pair{&f.field, admissible_robot_s[0]}, {&f.escape, admissible_robot_s[1]}}) {
    proof->admissible_share = proof->span_s > 0.0 ? robot_s / (static_cast<double>(n) * proof->span_s) : 1.0;
  }
  return f;
}

}  // namespace certnav
