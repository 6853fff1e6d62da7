// X along the reference flow where the quintic through two rows is not proven (DESIGN §4): re-anchored to the
// next row or to a far one, or on its own, cut in halves at the flow's states, at sensing-range crossings and
// at an escape's waypoints.
#include "trace_proof_impl.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

namespace certnav::detail {

Chain TraceProof::on_flow_of(const Phase& phase, const std::vector<std::size_t>& knots, std::size_t j, const Knot& at,
                             const Knot& row, std::vector<std::size_t>& group, bool& anchored, std::size_t& to) {
  for (;;) {
    flow_.group(group.size() < n_ ? std::optional<FlowGroup>(FlowGroup{group, {at, row}}) : std::nullopt);
    Chain chain = on_flow(phase, knots, j, at, row, anchored, to);
    flow_.group(std::nullopt);
    if (chain.unproven_s == 0.0 || group.size() == n_) return chain;
    const std::size_t before = group.size();
    add_unproven(phase, chain, group);
    if (group.size() == before) {
      group.resize(n_);
      std::iota(group.begin(), group.end(), std::size_t{0});
    }
  }
}

Chain TraceProof::on_flow(const Phase& phase, const std::vector<std::size_t>& knots, std::size_t j, const Knot& at,
                          const Knot& row, bool& anchored, std::size_t& to) {
  anchored = true;
  const std::optional<FlowState> end = flow_.advance(at.t, {at.x, at.v, at.x_lo}, row.t);
  if (!end) {
    const DefectEnclosure e = enclose(phase, at, row, false);
    return {{{at, row, e}}, proven(phase, e) ? 0.0 : row.t - at.t};
  }
  Chain to_row = anchored_on_flow(phase, at, row, *end);
  if (to_row.unproven_s == 0.0) return to_row;
  if (!off_rows_.empty() && far_wait_-- == 0) {
    std::size_t far = j;
    while (far + 1 <= last_knot_ && trace_.t[knots[far + 1]] - at.t <= FaithfulnessBounds::kAnchorSpan_s) ++far;
    if (far != j) {
      const Knot far_row = knot_at(knots[far]);
      // (the others on the rows' quintics up to the far row)
      const std::optional<FlowGroup> near_group = flow_.grouped();
      if (near_group) {
        FlowGroup far_group{near_group->robots, {at, row}};
        for (std::size_t k = j + 1; k < far; ++k) far_group.knots.push_back(knot_at(knots[k]));
        far_group.knots.push_back(far_row);
        flow_.group(std::move(far_group));
      }
      std::optional<Chain> back;
      if (const std::optional<FlowState> far_end = flow_.advance(at.t, {at.x, at.v, at.x_lo}, far_row.t)) {
        back = anchored_on_flow(phase, at, far_row, *far_end);
      }
      flow_.group(near_group);
      if (back && back->unproven_s == 0.0) {
        to = far;
        return *back;
      }
    }
    far_backoff_ = std::max<std::size_t>(1, 2 * far_backoff_);
    far_wait_ = far_backoff_;
  }
  Chain alone = cut_on_flow(
      phase, at, knot_of(row.t, *end), *end, [&](double t, const FlowState& y, bool a) { return knot_of(t, y, a); },
      false);
  if (alone.unproven_s >= to_row.unproven_s) return to_row;
  anchored = false;
  return alone;
}

Chain TraceProof::anchored_on_flow(const Phase& phase, const Knot& at, const Knot& row, const FlowState& end) {
  Knot gap_at{at.t,
              std::vector<Vec2>(n_, Vec2::Zero()),
              std::vector<Vec2>(n_, Vec2::Zero()),
              std::vector<Vec2>(n_, Vec2::Zero()),
              {}};
  Knot gap_row{row.t, {}, {}, loop_.accelerations(row.t, end.x, end.v), {}};
  for (std::size_t i = 0; i < n_; ++i) {
    gap_row.x.push_back(row.x[i] - end.x[i] - (end.x_lo.empty() ? Vec2::Zero() : end.x_lo[i]));
    gap_row.v.push_back(row.v[i] - end.v[i]);
    gap_row.a[i] = row.a[i] - gap_row.a[i];
  }
  return cut_on_flow(
      phase, at, row, end,
      [&](double t, const FlowState& y, bool accelerations) {
        const QuinticState c = quintic_hermite(gap_at, gap_row, t);
        FlowState s = y;
        for (std::size_t i = 0; i < n_; ++i) {
          add_to_position(s, i, c.x[i]);
          s.v[i] += c.v[i];
        }
        return knot_of(t, s, accelerations);
      },
      true);
}

Chain TraceProof::cut_on_flow(const Phase& phase, const Knot& left, const Knot& right, const FlowState& y_right,
                              const KnotOfFlow& knot, bool stop_when_proven_above) {
  struct Piece {
    Knot left, right;
    FlowState y_left, y_right;
    int depth;
    bool integrated;  // y_right was integrated from y_left
  };
  Chain chain;
  std::vector<Piece> todo{{left, right, {left.x, left.v, left.x_lo}, y_right, 1, true}};
  FlowState y_last;  // the flow's state where the last piece taken ends
  while (!todo.empty()) {
    Piece p = std::move(todo.back());
    todo.pop_back();
    if (!chain.pieces.empty()) {  // (the same time: the pieces tile [left, right] in order)
      p.left = chain.pieces.back().right;
      p.y_left = y_last;
    }
    if (!p.integrated) {
      if (std::optional<FlowState> y = flow_.advance(p.left.t, p.y_left, p.right.t)) {
        p.right = knot(p.right.t, *y, true);
        p.y_right = std::move(*y);
      }
    }
    const DefectEnclosure e = enclose(phase, p.left, p.right, false);
    std::optional<FlowState> y_middle;
    bool crossed = false;
    double middle = 0.5 * (p.left.t + p.right.t);
    // (a re-anchored piece proven to need more than δ without a switch of the law's branch is a real force:
    // the correction's, spread smoothly over the interval, which no cut removes)
    if (stop_when_proven_above && e.lower > delta(phase) && e.kink_bound == 0.0) {
      chain.unproven_s = std::numeric_limits<double>::infinity();  // (the chain is not finished: never taken)
      return chain;
    }
    if (!proven(phase, e) && p.depth < FaithfulnessBounds::kFlowDepth) {
      if (e.kink_bound > 0.0) {
        if (const auto at = waypoint_in(phase, p.left.t, p.right.t)) {
          middle = *at;  // (an escape's waypoint: x_d's jerk jumps there)
        } else if (const auto cross = crossing(p.left, p.right, p.y_left, knot)) {
          middle = cross->first;
          y_middle = cross->second;
          crossed = true;  // (integrated from the bisection's bracket, not from the piece's start)
        }
      }
      if (!y_middle) y_middle = flow_.advance(p.left.t, p.y_left, middle);
    }
    if (!y_middle) {
      chain.unproven_s += proven(phase, e) ? 0.0 : p.right.t - p.left.t;
      chain.pieces.push_back({std::move(p.left), std::move(p.right), e});
      y_last = std::move(p.y_right);
      continue;
    }
    Knot k = knot(middle, *y_middle, true);
    todo.push_back({k, std::move(p.right), *y_middle, std::move(p.y_right), p.depth + 1, false});
    todo.push_back({std::move(p.left), std::move(k), std::move(p.y_left), std::move(*y_middle), p.depth + 1, !crossed});
  }
  return chain;
}

std::optional<double> TraceProof::waypoint_in(const Phase& phase, double t_a, double t_b) {
  if (!phase.escape) return std::nullopt;
  const EscapeMotion& motion = phase.escape->motion;
  const double room = FaithfulnessBounds::kShortestFlowPiece_s;
  for (double boundary : motion.path.segment_times()) {
    const double t = motion.start_s + boundary;
    if (t - t_a > room && t_b - t > room) return t;
  }
  return std::nullopt;
}

std::optional<std::pair<double, FlowState>> TraceProof::crossing(const Knot& left, const Knot& right,
                                                                 const FlowState& y_left, const KnotOfFlow& knot) {
  const std::vector<SensingPair> pairs = sensing_.pairs(left.x, right.x);
  const auto switching = std::find_if(pairs.begin(), pairs.end(), [&](const SensingPair& pair) {
    return (sensing_.margin(pair, left.x) < 0.0) != (sensing_.margin(pair, right.x) < 0.0);
  });
  if (switching == pairs.end()) return std::nullopt;
  // (only the time is kept: the pieces on either side are integrated again from their own starts)
  const auto found = flow_.sign_change(
      left.t, y_left, right.t,
      [&](double t, const FlowState& y) { return sensing_.margin(*switching, knot(t, y, false).x); },
      FaithfulnessBounds::kCrossingSteps);
  if (!found) return std::nullopt;
  const double lo = found->first;
  const double room = FaithfulnessBounds::kShortestFlowPiece_s;
  if (!(lo - left.t > room && right.t - lo > room)) return std::nullopt;
  return found;
}

}  // namespace certnav::detail
