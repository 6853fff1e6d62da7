// gzip through zlib: what the run writes is what every reader gets back, the same bytes on every run,
// and a damaged or truncated file is refused by name rather than read short.
#include "certnav/lib/gzip_file.hpp"
#include "certnav/lib/input_error.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace certnav {
namespace {

std::string some_rows(int n) {
  std::string text = "t,phase,x0,y0,vx0,vy0\n";
  for (int k = 0; k < n; ++k) text += std::to_string(k * 0.001) + ",field,1.25,2.5," + std::to_string(k) + ",0\n";
  return text;
}

void write_bytes(const std::filesystem::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary) << bytes;
}

std::vector<std::string> read_lines(const std::filesystem::path& file, std::size_t max_chars = 1000) {
  LineReader in(file);
  std::vector<std::string> lines;
  std::string line;
  for (LineReader::Next next; (next = in.next(line, max_chars)) != LineReader::Next::kEnd;) {
    if (next == LineReader::Next::kTooLong) throw std::length_error("too long");
    lines.push_back(line);
  }
  return lines;
}

TEST(Gzip, RoundTripsEveryLineAndGivesTheSameBytesEveryTime) {
  test::TempDir dir;
  const std::string text = some_rows(20000);
  const std::string packed = gzip_compress(text, 1);
  EXPECT_EQ(packed, gzip_compress(text, 1));
  EXPECT_LT(packed.size(), text.size() / 3);
  ASSERT_GE(packed.size(), 10U);
  EXPECT_EQ(static_cast<unsigned char>(packed[0]), 0x1f);  // a gzip member, no time stamp (bytes 4..7)
  EXPECT_EQ(static_cast<unsigned char>(packed[1]), 0x8b);
  EXPECT_EQ(packed.substr(4, 4), std::string(4, '\0'));
  write_bytes(dir / "t.csv.gz", packed);
  write_bytes(dir / "t.csv", text);
  const auto from_gzip = read_lines(dir / "t.csv.gz");
  EXPECT_EQ(from_gzip, read_lines(dir / "t.csv"));  // a plain file reads the same
  ASSERT_EQ(from_gzip.size(), 20001U);
  EXPECT_EQ(from_gzip[0], "t,phase,x0,y0,vx0,vy0");
  std::string joined;
  for (const auto& line : from_gzip) joined += line + "\n";
  EXPECT_EQ(joined, text);
}

TEST(Gzip, AStreamWrittenInPiecesIsTheSameBytesAsOneCompressedWhole) {
  const std::string text = some_rows(200000);  // ~6 MB: many deflate blocks
  for (int level : {1, 6}) {
    const std::string whole = gzip_compress(text, level);
    for (std::size_t piece : {std::size_t{1} << 20, std::size_t{65537}, std::size_t{7}}) {
      GzipWriter writer(level, 16);  // (a small start: the output grows many times)
      for (std::size_t at = 0; at < text.size(); at += piece) writer.append(std::string_view(text).substr(at, piece));
      EXPECT_EQ(writer.finish(), whole) << "level " << level << ", pieces of " << piece;
    }
  }
  GzipWriter empty(1);
  EXPECT_EQ(empty.finish(), gzip_compress("", 1));
}

TEST(Gzip, ATruncatedOrDamagedStreamIsAnInputErrorNamingTheFile) {
  test::TempDir dir;
  const std::string packed = gzip_compress(some_rows(20000), 1);
  write_bytes(dir / "cut.gz", packed.substr(0, packed.size() / 2));
  try {
    read_lines(dir / "cut.gz");
    FAIL() << "a truncated gzip file was read without complaint";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cut.gz"), std::string::npos) << e.what();
  }
  std::string damaged = packed;
  for (std::size_t k = 100; k < 200; ++k) damaged[k] = static_cast<char>(damaged[k] ^ 0x5a);
  write_bytes(dir / "bad.gz", damaged);
  EXPECT_THROW(read_lines(dir / "bad.gz"), InputError);
  EXPECT_THROW(LineReader(dir / "missing.gz"), InputError);
}

TEST(Gzip, ALineLongerThanTheLimitIsReportedNotRead) {
  test::TempDir dir;
  write_bytes(dir / "long.gz", gzip_compress("short\n" + std::string(5000, 'x') + "\nafter\n"));
  LineReader in(dir / "long.gz");
  std::string line;
  ASSERT_EQ(in.next(line, 100), LineReader::Next::kLine);
  EXPECT_EQ(line, "short");
  EXPECT_EQ(in.next(line, 100), LineReader::Next::kTooLong);
}

}  // namespace
}  // namespace certnav
