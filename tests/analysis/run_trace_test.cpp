// The trace reader (analysis/include/certnav/analysis/run_trace.hpp): the numbers as certnav writes them read
// back exactly; anything else in a cell (a sign, hexadecimal, text after the number, an overflow, a NaN, an
// empty cell) or a row with another number of cells is an InputError naming the file and the row.
#include "certnav/analysis/run_trace.hpp"
#include "certnav/analysis/run_record.hpp"
#include "certnav/lib/input_error.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

namespace certnav {
namespace {

// A plain trace.csv of one robot: the header, row 0 at the start, and `second` as row 1.
std::filesystem::path trace_with(const test::TempDir& dir, const std::string& second) {
  const std::filesystem::path path = dir.path() / "trace.csv";
  std::ofstream(path) << trace_columns::header(1) << "\n0,field,1,2,0,0\n" << second << "\n";
  return path;
}

TEST(ReadTrace, ReadsTheWrittenNumbersExactly) {
  const test::TempDir dir;
  const RunTrace trace = read_trace(trace_with(dir, "0.10000000000000001,escape,-3.5e-7,12.25,1e-300,-0"), 1);
  ASSERT_EQ(trace.t.size(), 2U);
  EXPECT_EQ(trace.t[1], 0.1);
  EXPECT_EQ(trace.phase[1], "escape");
  EXPECT_EQ(trace.x[1][0].x(), -3.5e-7);
  EXPECT_EQ(trace.x[1][0].y(), 12.25);
  EXPECT_EQ(trace.v[1][0].x(), 1e-300);
  EXPECT_EQ(trace.x[0][0].y(), 2.0);
}

TEST(ReadTrace, AnythingButANumberInACellIsAnErrorNamingTheRow) {
  const test::TempDir dir;
  for (const std::string cell : {"+1", "0x1p3", "1.5abc", "1e999", "nan", "inf", "", " 1"}) {
    const auto path = trace_with(dir, "0.1,field," + cell + ",2,0,0");
    try {
      (void)read_trace(path, 1);
      ADD_FAILURE() << "'" << cell << "' was read";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path.string());
      EXPECT_EQ(e.field(), "row 2") << "'" << cell << "'";
      EXPECT_EQ(e.expected(), "finite numbers") << "'" << cell << "'";
    }
  }
  const auto short_row = trace_with(dir, "0.1,field,1,2,0");
  try {
    (void)read_trace(short_row, 1);
    ADD_FAILURE() << "a row of 5 cells was read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "row 2");
    EXPECT_EQ(e.expected(), "6 columns");
  }
}

}  // namespace
}  // namespace certnav
