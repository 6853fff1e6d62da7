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

// The proof over one trace: the closed loop (for the knots' accelerations) and the prover, one phase at a time.
class TraceProof {
 public:
  TraceProof(const PreparedScene& prepared, const Funnel& funnel, ControlLaw law, std::uint64_t seed,
             const RunTrace& trace)
      : trace_(trace),
        n_(prepared.scene.robots.size()),
        policy_(prepared.scene.parameters.field, prepared.radii(), prepared.goals(), prepared.cover.discs),
        disturbance_(prepared.scene.parameters.disturbance, n_, seed),
        loop_(policy_, disturbance_, law, prepared.scene.parameters, prepared.goals(), funnel.rho_m),
        prover_(policy_, law, disturbance_, prepared.scene.parameters, funnel.rho_m) {}

  // Knot intervals by time, each proven whole or, failing that, cut at its middle row while it is long
  // enough: longer intervals carry less of the rows' rounding, shorter ones follow the law's fast
  // transients. Cutting cannot help a forgery: X still meets the law's acceleration at every knot, and a
  // trajectory off the closed loop needs the same force over however short an interval.
  void prove(const Phase& phase) {
    if (phase.escape) {
      loop_.begin_escape(phase.escape->motion);
    } else {
      loop_.end_escape();
    }
    const std::vector<std::size_t> coarse = knots_of(trace_, phase);
    std::vector<std::pair<std::size_t, std::size_t>> todo;
    for (std::size_t j = coarse.size() - 1; j > 0; --j) todo.emplace_back(coarse[j - 1], coarse[j]);
    while (!todo.empty()) {
      const auto [first, last] = todo.back();
      todo.pop_back();
      const Knot a = knot_at(first), b = knot_at(last);
      const DefectEnclosure e = enclose(phase, a, b, false);
      const double span = b.t - a.t;
      if (!(e.bound <= delta(phase)) && last > first + 1 && span >= 2.0 * FaithfulnessBounds::kShortestCut_s) {
        const std::size_t middle = first + (last - first) / 2;
        todo.emplace_back(middle, last);
        todo.emplace_back(first, middle);
        continue;
      }
      record(phase, a, b, e);
      rows_on_x(first, last, a, b);
    }
  }

  FaithfulnessFindings findings() {
    for (auto [proof, robot_s] : {std::pair{&f_.field, admissible_robot_s_[0]}, {&f_.escape, admissible_robot_s_[1]}}) {
      proof->admissible_share = proof->span_s > 0.0 ? robot_s / (static_cast<double>(n_) * proof->span_s) : 1.0;
    }
    return f_;
  }

 private:
  static double delta(const Phase& phase) {
    return phase.escape ? FaithfulnessBounds::kDefectEscape_m_s2 : FaithfulnessBounds::kDefectField_m_s2;
  }

  DefectEnclosure enclose(const Phase& phase, const Knot& a, const Knot& b, bool tighten) const {
    const int depth = tighten ? 14 : 10;
    return phase.escape ? prover_.escape(a, b, phase.escape->motion, delta(phase), depth, tighten)
                        : prover_.field(a, b, delta(phase), depth, tighten);
  }

  // The row's positions and velocities, its accelerations from the closed loop of the phase.
  Knot knot_at(std::size_t row) {
    return {trace_.t[row], trace_.x[row], trace_.v[row],
            loop_.accelerations(trace_.t[row], trace_.x[row], trace_.v[row])};
  }

  void record(const Phase& phase, const Knot& a, const Knot& b, const DefectEnclosure& e) {
    PhaseProof& proof = phase.escape ? f_.escape : f_.field;
    const double span = b.t - a.t;
    ++proof.intervals;
    proof.pieces += e.pieces;
    proof.span_s += span;
    admissible_robot_s_[phase.escape ? 1 : 0] += e.admissible_robot_s;
    if (e.bound <= delta(phase)) {
      ++proof.proven;
      proof.proven_s += span;
      proof.lambda_star = std::max(proof.lambda_star, e.lambda_star);
    } else {
      // A window δ cannot be proven on: its own bound, tightened to within twice what is proven there (for the
      // first kTightenedWindows of a phase kind: a forged trace has windows everywhere), and the most velocity
      // that much force carries over it.
      const bool tighten = proof.intervals - proof.proven <= FaithfulnessBounds::kTightenedWindows;
      const DefectEnclosure w = tighten ? enclose(phase, a, b, true) : e;
      proof.switching += w.kink_bound > 0.0 ? 1U : 0U;
      proof.unproven_lower = std::max(proof.unproven_lower, w.lower);
      proof.window_bound = std::max(proof.window_bound, w.bound);
      proof.window_impulse += w.bound * span;
    }
    if (span >= FaithfulnessBounds::kKnotSpacing_s && e.lower > proof.largest_lower) {
      proof.largest_lower = e.lower;
    }
  }

  // The rows between two knots, against X.
  void rows_on_x(std::size_t first, std::size_t last, const Knot& a, const Knot& b) {
    for (std::size_t row = first + 1; row < last; ++row) {
      const QuinticState on = quintic_hermite(a, b, trace_.t[row]);
      for (std::size_t i = 0; i < n_; ++i) {
        f_.row_deviation_m = std::max(f_.row_deviation_m, (trace_.x[row][i] - on.x[i]).norm());
        f_.row_deviation_m_s = std::max(f_.row_deviation_m_s, (trace_.v[row][i] - on.v[i]).norm());
      }
    }
  }

  const RunTrace& trace_;
  std::size_t n_;
  FieldPolicy policy_;
  Disturbance disturbance_;
  ClosedLoop loop_;
  DefectProver prover_;
  FaithfulnessFindings f_;
  double admissible_robot_s_[2] = {0.0, 0.0};  // field, escapes
};

}  // namespace

FaithfulnessFindings prove_faithful(const PreparedScene& prepared, const Funnel& funnel, ControlLaw law,
                                    std::uint64_t seed, const RunTrace& trace,
                                    const std::vector<ReplayEscape>& escapes) {
  for (std::size_t k = 1; k < trace.t.size(); ++k) {
    if (!(trace.t[k] > trace.t[k - 1])) return {};  // (a verdict of its own; nothing is proven of such a trace)
  }
  TraceProof proof(prepared, funnel, law, seed, trace);
  for (const Phase& phase : phases_of(trace, escapes)) proof.prove(phase);
  return proof.findings();
}

}  // namespace certnav
