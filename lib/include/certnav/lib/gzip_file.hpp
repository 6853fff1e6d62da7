#pragma once
// gzip (RFC 1952) through zlib, included only in lib/src/gzip_file.cpp: a run writes its trace
// compressed, and every reader opens a trace plain or compressed alike (zlib reads a file without a gzip
// header as it is).

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

namespace certnav {

/// \brief `bytes` as one gzip member; the header has no time stamp or name, so the same bytes give the
/// same file on every machine (a run's outputs are compared byte for byte).
std::string gzip_compress(std::string_view bytes, int level = 6);

/// \brief One gzip member written piece by piece: the bytes of gzip_compress of all pieces together, however
/// the input is split (deflate without flushes decides nothing until it has its look-ahead), so a large
/// input can be produced while the pieces before it are compressed.
class GzipWriter {
 public:
  /// \param room the output buffer to start with (it grows by doubling).
  explicit GzipWriter(int level = 6, std::size_t room = 1U << 16);
  ~GzipWriter();
  GzipWriter(const GzipWriter&) = delete;
  GzipWriter& operator=(const GzipWriter&) = delete;

  void append(std::string_view bytes);
  /// \brief The compressed member; the writer takes no more input after it.
  std::string finish();

 private:
  struct Stream;
  std::unique_ptr<Stream> stream_;
};

/// \brief Reads a text file line by line, decompressing it when it is gzip.
class LineReader {
 public:
  enum class Next { kLine, kEnd, kTooLong };

  /// \throws InputError naming the file when it cannot be opened.
  explicit LineReader(const std::filesystem::path& file);
  ~LineReader();
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  /// \brief The next line without its newline into `line`; kTooLong when it has more than `max_chars`
  /// characters (nothing more is read). \throws InputError for a damaged or truncated gzip stream.
  Next next(std::string& line, std::size_t max_chars);

 private:
  struct File;
  std::unique_ptr<File> file_;
  std::string path_;
};

}  // namespace certnav
