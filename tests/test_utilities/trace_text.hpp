#pragma once
// A run's trace as text, read from and written back to trace.csv.gz (gzip) or trace.csv alike, for the
// tests that edit traces as a forger would.

#include "certnav/lib/atomic_file.hpp"
#include "certnav/lib/gzip_file.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace certnav::test {

inline std::vector<std::string> text_lines(const std::filesystem::path& file) {
  std::vector<std::string> lines;
  LineReader in(file);
  for (std::string line; in.next(line, std::string::npos - 2) != LineReader::Next::kEnd;) lines.push_back(line);
  return lines;
}

inline void write_text_lines(const std::filesystem::path& file, const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  write_file_atomically(file, file.extension() == ".gz" ? gzip_compress(text) : text);
}

}  // namespace certnav::test
