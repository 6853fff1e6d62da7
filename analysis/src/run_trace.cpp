#include "certnav/analysis/run_trace.hpp"

#include "certnav/analysis/run_record.hpp"

#include "certnav/lib/gzip_file.hpp"
#include "certnav/lib/input_error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string_view>
#include <system_error>

namespace certnav {

RunTrace read_trace(const std::filesystem::path& path, std::size_t robots) {
  LineReader in(path);  // trace.csv.gz or trace.csv
  std::string line;
  const std::string expected = trace_columns::header(robots);
  if (in.next(line, expected.size()) != LineReader::Next::kLine || line != expected) {
    throw InputError(path.string(), "(header)",
                     "'" + expected.substr(0, 40) + "...' for " + std::to_string(robots) + " robots");
  }
  RunTrace trace;
  std::size_t row = 0;
  std::vector<std::string_view> cells;
  // A row holds 2 + 4N cells of at most a %.17g number each: anything far longer is not a trace row.
  const std::size_t max_line = 64 * (2 + 4 * robots);
  for (LineReader::Next next; (next = in.next(line, max_line)) != LineReader::Next::kEnd;) {
    ++row;
    if (next == LineReader::Next::kTooLong) {
      throw InputError(path.string(), fmt::format("row {}", row),
                       fmt::format("at most {} characters for {} robots", max_line, robots), "a longer row");
    }
    // (cells split in place: a trace has 10^5–10^6 rows)
    cells.clear();
    for (std::size_t from = 0;;) {
      const std::size_t comma = line.find(',', from);
      cells.emplace_back(std::string_view(line).substr(from, comma == std::string::npos ? comma : comma - from));
      if (comma == std::string::npos) break;
      from = comma + 1;
    }
    if (cells.size() != 2 + 4 * robots) {
      throw InputError(path.string(), fmt::format("row {}", row), fmt::format("{} columns", 2 + 4 * robots),
                       std::to_string(cells.size()));
    }
    const auto number = [&](std::string_view text) {
      double value = 0.0;
      const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
      if (error != std::errc() || end != text.data() + text.size() || text.empty() || !std::isfinite(value)) {
        throw InputError(path.string(), fmt::format("row {}", row), "finite numbers", std::string(text));
      }
      return value;
    };
    trace.t.push_back(number(cells[0]));
    trace.phase.emplace_back(cells[1]);
    std::vector<Vec2> x(robots), v(robots);
    for (std::size_t i = 0; i < robots; ++i) {
      x[i] = {number(cells[2 + 4 * i]), number(cells[3 + 4 * i])};
      v[i] = {number(cells[4 + 4 * i]), number(cells[5 + 4 * i])};
    }
    trace.x.push_back(std::move(x));
    trace.v.push_back(std::move(v));
  }
  return trace;
}

std::vector<EscapeRows> escape_rows(const RunTrace& trace) {
  std::vector<EscapeRows> runs;
  for (std::size_t k = 0; k < trace.phase.size(); ++k) {
    if (trace.phase[k] != trace_columns::kEscape) continue;
    if (runs.empty() || runs.back().last + 1 != k) {
      runs.push_back({k, k});
    } else {
      runs.back().last = k;
    }
  }
  return runs;
}

std::optional<std::size_t> row_at(const RunTrace& trace, double t) {
  const auto it = std::lower_bound(trace.t.begin(), trace.t.end(), t);
  if (it == trace.t.end() || *it != t) return std::nullopt;
  return static_cast<std::size_t>(it - trace.t.begin());
}

}  // namespace certnav
