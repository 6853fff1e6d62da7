// The trace file built while the run goes (sim/src/trace_text.hpp): whatever rows were handed over when,
// the bytes are those of the rows formatted and compressed at once.
#include "trace_text.hpp"

#include "certnav/lib/gzip_file.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace certnav {
namespace {

std::vector<TraceRow> rows(std::size_t n, std::size_t robots) {
  std::vector<TraceRow> trace;
  for (std::size_t k = 0; k < n; ++k) {
    TraceRow row{0.01 * static_cast<double>(k), std::vector<double>(4 * robots), k % 7 == 3};
    for (std::size_t v = 0; v < row.state.size(); ++v)
      row.state[v] = std::sin(static_cast<double>(k * 31 + v)) * 1e3 / 3.0;
    trace.push_back(std::move(row));
  }
  return trace;
}

TEST(TraceText, RowsHandedOverInBatchesGiveTheBytesOfTheWholeTraceAtOnce) {
  const std::vector<TraceRow> trace = rows(5000, 3);
  const std::string plain = trace_text(3, trace, false);
  // the header, then one line a row: t, phase, 12 values with 17 significant digits
  EXPECT_EQ(plain.rfind("t,phase,x0,y0,vx0,vy0,x1,", 0), 0U);
  std::size_t line4 = 0;  // row 3 (k % 7 == 3) is an escape row
  for (int k = 0; k < 4; ++k) line4 = plain.find('\n', line4) + 1;
  EXPECT_EQ(plain.substr(plain.find(',', line4), 8), ",escape,");
  EXPECT_EQ(static_cast<std::size_t>(std::count(plain.begin(), plain.end(), '\n')), trace.size() + 1);
  EXPECT_EQ(trace_text(3, trace, true), gzip_compress(plain, 1));
  for (bool compress : {false, true}) {
    TraceText text(3, compress);
    std::vector<TraceRow> growing;
    for (const TraceRow& row : trace) {
      growing.push_back(row);
      if (growing.size() % 777 == 0 || growing.size() == 10) text.take(growing);
      if (growing.size() == 1554) text.take(growing);  // (twice at the same size, 2 × 777: nothing more taken)
    }
    EXPECT_EQ(text.finish(growing), compress ? gzip_compress(plain, 1) : plain);
  }
}

TEST(TraceText, ARunWithoutRowsIsTheHeaderAlone) {
  EXPECT_EQ(trace_text(1, {}, false), "t,phase,x0,y0,vx0,vy0\n");
  TraceText unfinished(2, true);  // destroyed without finish: its worker is stopped, nothing hangs
  unfinished.take(rows(10, 2));
}

}  // namespace
}  // namespace certnav
