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
