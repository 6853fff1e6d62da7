#include "trace_faithfulness.hpp"

#include "trace_proof.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <optional>
#include <thread>

namespace certnav {
namespace {

// A segment's findings added to the trace's: counts and times summed, bounds the largest, the first refutation.
void add_segment(FaithfulnessFindings& into, double admissible[2], const ProofSegment& segment) {
  const FaithfulnessFindings& f = segment.f;
  for (auto [to, from] : {std::pair{&into.field, &f.field}, {&into.escape, &f.escape}}) {
    to->intervals += from->intervals;
    to->proven += from->proven;
    to->span_s += from->span_s;
    to->proven_s += from->proven_s;
    to->switching += from->switching;
    to->largest_lower = std::max(to->largest_lower, from->largest_lower);
    to->lambda_star = std::max(to->lambda_star, from->lambda_star);
    to->unproven_lower = std::max(to->unproven_lower, from->unproven_lower);
    to->window_bound = std::max(to->window_bound, from->window_bound);
    to->window_impulse += from->window_impulse;
    to->pieces += from->pieces;
  }
  admissible[0] += segment.admissible_robot_s[0];
  admissible[1] += segment.admissible_robot_s[1];
  into.refuted_at_s = std::min(into.refuted_at_s, f.refuted_at_s);
  into.row_deviation_m = std::max(into.row_deviation_m, f.row_deviation_m);
  into.row_deviation_m_s = std::max(into.row_deviation_m_s, f.row_deviation_m_s);
  into.cubic_distance_m = std::max(into.cubic_distance_m, f.cubic_distance_m);
}

}  // namespace

// The knots are proven in chunks of kChunkKnots intervals, each from its first knot's row, on `threads`
// threads at once; then, in time order, a chunk whose predecessor left X off the rows is proven again from
// where it left X, up to the first knot where X is on the rows in both proofs, and the rest taken from the
// proof from the rows. The chunks, and the order their segments' findings are added in, are the same however
// many threads there are: so are the findings.
FaithfulnessFindings prove_faithful(const PreparedScene& prepared, const Funnel& funnel, ControlLaw law,
                                    std::uint64_t seed, const RunTrace& trace, const std::vector<ReplayEscape>& escapes,
                                    double from_s, unsigned threads, std::size_t chunk_knots) {
  threads = std::max(1U, threads);
  chunk_knots = std::max<std::size_t>(1, chunk_knots);
  for (std::size_t k = 1; k < trace.t.size(); ++k) {
    if (!(trace.t[k] > trace.t[k - 1])) return {};  // (a verdict of its own; nothing is proven of such a trace)
  }
  struct Chunk {
    std::size_t phase, first, last;
    bool fresh;  // the proof starts here, at the row: the phase's knots before from_s are left out
  };
  std::vector<Phase> phases;
  std::vector<std::vector<std::size_t>> knots;
  std::vector<Chunk> chunks;
  for (const Phase& phase : phases_of(trace, escapes)) {
    if (trace.t[phase.last] < from_s) continue;
    std::vector<std::size_t> k = knots_of(trace, phase);
    // (the knots before the last one at or before from_s are left out, the proof starting at that knot's row)
    const auto first = std::find_if(k.begin(), k.end() - 1, [&](std::size_t row) { return trace.t[row] >= from_s; });
    const bool fresh = first != k.begin();
    k.erase(k.begin(), first);
    for (std::size_t c = 0; c + 1 < k.size(); c += chunk_knots) {
      chunks.push_back({phases.size(), c, std::min(c + chunk_knots, k.size() - 1), fresh && c == 0});
    }
    phases.push_back(phase);
    knots.push_back(std::move(k));
  }
  const auto never = [](std::size_t) { return false; };
  // Each chunk from its row, taken in order by the helper threads and, when it needs one no helper has
  // begun, by this thread, which meanwhile goes through them in time order (below).
  std::vector<std::optional<ChunkProof>> from_rows(chunks.size());
  std::vector<std::atomic<int>> state(chunks.size());  // 0: not begun, 1: being proven, 2: proven
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::vector<std::exception_ptr> failures(threads);
  const auto prove_from_rows = [&](ChunkProver& proof, std::size_t c) {
    const Chunk& chunk = chunks[c];
    try {
      from_rows[c] = proof.prove(phases[chunk.phase], knots[chunk.phase], chunk.first, chunk.last, {}, never);
    } catch (...) {
      stop = true;
      state[c] = 2;
      state[c].notify_all();
      throw;
    }
    state[c] = 2;
    state[c].notify_all();
  };
  const auto claim = [&](std::size_t c) {
    int free = 0;
    return state[c].compare_exchange_strong(free, 1);
  };
  const auto help = [&](std::size_t worker) {
    try {
      ChunkProver proof(prepared, funnel, law, seed, trace);
      for (std::size_t c; !stop && (c = next++) < chunks.size();) {
        if (claim(c)) prove_from_rows(proof, c);
      }
    } catch (...) {
      failures[worker] = std::current_exception();
    }
  };
  FaithfulnessFindings out;
  double admissible[2] = {0.0, 0.0};
  {
    std::vector<std::jthread> helpers;
    for (unsigned w = 1; w < threads; ++w) helpers.emplace_back(help, w);
    // (the helpers stop at their next chunk however this thread leaves, a failure's exception too)
    struct StopOnExit {
      std::atomic<bool>& stop;
      ~StopOnExit() { stop = true; }
    } stop_on_exit{stop};
    // In time order: a chunk whose predecessor left X off the rows again from there.
    ChunkProver proof(prepared, funnel, law, seed, trace);
    ChunkStart at;
    for (std::size_t c = 0; c < chunks.size() && !stop; ++c) {
      if (claim(c)) prove_from_rows(proof, c);
      // (while a helper proves it, a later chunk)
      for (std::size_t d; state[c].load() != 2 && (d = next++) < chunks.size();) {
        if (claim(d)) prove_from_rows(proof, d);
      }
      while (state[c].load() != 2) state[c].wait(1);
      if (!from_rows[c]) break;  // (a helper failed: its exception is thrown below)
      const Chunk& chunk = chunks[c];
      const Phase& phase = phases[chunk.phase];
      if (chunk.fresh) at = {};
      const ChunkProof& rows = *from_rows[c];
      ChunkProof again;  // (the chunk from where the one before left X off the rows)
      if (at.carried) {
        again = proof.prove(phase, knots[chunk.phase], chunk.first, chunk.last, at, [&](std::size_t knot) {
          return std::any_of(rows.segments.begin(), rows.segments.end(),
                             [&](const ProofSegment& segment) { return segment.knot == knot; });
        });
        if (again.resumed_at) {
          for (const ProofSegment& segment : rows.segments) {
            if (segment.knot >= *again.resumed_at) again.segments.push_back(segment);
          }
          again.refuted = rows.refuted;
          again.end = rows.end;
        }
      }
      const ChunkProof& result = at.carried ? again : rows;
      for (const ProofSegment& segment : result.segments) add_segment(out, admissible, segment);
      if (result.refuted) break;
      at = result.end;
    }
  }
  for (const std::exception_ptr& failure : failures) {
    if (failure) std::rethrow_exception(failure);
  }
  for (auto [phase, robot_s] : {std::pair{&out.field, admissible[0]}, {&out.escape, admissible[1]}}) {
    phase->admissible_share =
        phase->span_s > 0.0 ? robot_s / (static_cast<double>(prepared.scene.robots.size()) * phase->span_s) : 1.0;
  }
  out.ran = true;
  return out;
}

}  // namespace certnav
