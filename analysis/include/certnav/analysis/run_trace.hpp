#pragma once
// The trace of a run directory (DESIGN §5), trace.csv.gz or trace.csv: header t,phase,x0,y0,vx0,vy0,...
// and one row per accepted integrator step and per root located within one; read by `certnav check` and
// by the reports (docs/run-format.md).

#include "certnav/lib/types.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace certnav {

struct RunTrace {
  std::vector<double> t;
  std::vector<std::string> phase;    ///< field or escape (trace_columns in run_record.hpp)
  std::vector<std::vector<Vec2>> x;  ///< x[row][robot]
  std::vector<std::vector<Vec2>> v;  ///< v[row][robot]
};

/// \throws InputError naming the file, the row and what was expected.
RunTrace read_trace(const std::filesystem::path& path, std::size_t robots);

/// \brief The rows [first, last] of one executed escape: a maximal run of escape rows.
struct EscapeRows {
  std::size_t first = 0;
  std::size_t last = 0;
};

/// \brief Every executed escape of the trace, in order (`certnav check` ties each to its certificate,
/// `certnav export` times each).
std::vector<EscapeRows> escape_rows(const RunTrace& trace);

/// \brief The row at exactly time t, if the trace has one (its times increase, so a binary search).
std::optional<std::size_t> row_at(const RunTrace& trace, double t);

}  // namespace certnav
