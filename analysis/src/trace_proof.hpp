#pragma once
// The closed-loop proof of one chunk of a phase's knots (DESIGN §4): X through the rows' knots where the
// quintic through two of them is proven, else along the reference flow (reference_flow.hpp) of the robots it is
// not proven for; what it found, segment by segment between the knots where X is on the rows, and where it
// left X. prove_faithful (trace_faithfulness.cpp) runs the chunks on every core and merges them in time order.

#include "trace_faithfulness.hpp"

#include "reference_flow.hpp"

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

namespace certnav {

/// A phase of the trace: rows [first, last], the field or one escape.
struct Phase {
  std::size_t first = 0, last = 0;
  const ReplayEscape* escape = nullptr;
};

/// \brief The trace's phases: the field's stretches and each escape, in time order.
std::vector<Phase> phases_of(const RunTrace& trace, const std::vector<ReplayEscape>& escapes);

/// \brief Knots among the rows of a phase, by their times alone: its first and last rows, and greedily the first
/// row at least kKnotSpacing_s after the previous knot that leaves as much before the phase's end (so no
/// interval but a phase's only one is shorter than the spacing).
std::vector<std::size_t> knots_of(const RunTrace& trace, const Phase& phase);

/// Where a chunk of a phase's knots begins: at its first knot's row (no state), or where X was at the end of the
/// chunk before, off the rows (with those robots).
struct ChunkStart {
  std::optional<FlowState> carried;
  std::vector<std::size_t> off_rows;
};

/// What the proof found from a knot where X is on the rows to the next such knot (or the chunk's end).
struct ProofSegment {
  std::size_t knot = 0;  // where it begins
  FaithfulnessFindings f;
  double admissible_robot_s[2] = {0.0, 0.0};  // field, escapes
};

/// What the proof of one chunk found, segment by segment, and where it left X; `resumed_at`: the knot where it
/// stopped, X on the rows there, to be followed by what a proof from that knot's row found.
struct ChunkProof {
  std::vector<ProofSegment> segments;
  bool refuted = false;
  ChunkStart end;
  std::optional<std::size_t> resumed_at;
};

/// \brief One thread's prover of chunks: its own copy of the law, the disturbance, the closed loop and the flow.
class ChunkProver {
 public:
  ChunkProver(const PreparedScene& prepared, const Funnel& funnel, ControlLaw law, std::uint64_t seed,
              const RunTrace& trace);
  ~ChunkProver();
  ChunkProver(const ChunkProver&) = delete;
  ChunkProver& operator=(const ChunkProver&) = delete;

  /// \brief Knots `first` to `last` of a phase, X starting at the row there or where `start` left it;
  /// `resume`: knots where the proof stops once X is on the rows there (a proof from that row is known).
  ChunkProof prove(const Phase& phase, const std::vector<std::size_t>& knots, std::size_t first, std::size_t last,
                   const ChunkStart& start, const std::function<bool(std::size_t)>& resume);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace certnav
