#include "certnav/lib/gzip_file.hpp"

#include "certnav/lib/input_error.hpp"

#include <zlib.h>

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <vector>

namespace certnav {

std::string gzip_compress(std::string_view bytes, int level) {
  z_stream z{};
  // windowBits 15 + 16: a gzip wrapper. deflate writes it with mtime 0, no name and the OS byte zlib
  // was built for (3, Unix, on Debian).
  if (deflateInit2(&z, level, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) throw std::runtime_error("zlib: deflateInit2 failed");
  // Room for a third of the input to start (what level 1 makes of a trace), grown by doubling: the
  // bound for incompressible input would zero a buffer as large as the input. (The stream deflate
  // writes does not depend on how its output room is handed out.)
  std::string out(std::max<std::size_t>(bytes.size() / 3, 1U << 16), '\0');
  std::size_t in_done = 0;
  int rc = Z_OK;
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(std::min<std::size_t>(out.size(), std::numeric_limits<uInt>::max()));
  while (rc != Z_STREAM_END) {
    // Feeds the input in pieces a uInt can count (a trace can exceed 4 GiB).
    if (z.avail_in == 0 && in_done < bytes.size()) {
      const std::size_t piece = std::min<std::size_t>(bytes.size() - in_done, 1U << 30);
      z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data() + in_done));
      z.avail_in = static_cast<uInt>(piece);
      in_done += piece;
    }
    if (z.avail_out == 0) {
      const std::size_t used = out.size();
      const std::size_t more = std::min<std::size_t>(used, std::numeric_limits<uInt>::max());
      out.resize(used + more);
      z.next_out = reinterpret_cast<Bytef*>(out.data() + used);
      z.avail_out = static_cast<uInt>(more);
    }
    rc = deflate(&z, in_done == bytes.size() && z.avail_in == 0 ? Z_FINISH : Z_NO_FLUSH);
    if (rc != Z_OK && rc != Z_STREAM_END && rc != Z_BUF_ERROR) {
      deflateEnd(&z);
      throw std::runtime_error("zlib: deflate failed");
    }
  }
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

struct LineReader::File {
  gzFile handle = nullptr;
  std::vector<char> buffer;
};

LineReader::LineReader(const std::filesystem::path& file) : file_(std::make_unique<File>()), path_(file.string()) {
  file_->handle = gzopen(path_.c_str(), "rb");
  if (file_->handle == nullptr) throw InputError(path_, "(file)", "a readable file");
  gzbuffer(file_->handle, 1U << 17);
}

LineReader::~LineReader() {
  if (file_->handle != nullptr) gzclose(file_->handle);
}

LineReader::Next LineReader::next(std::string& line, std::size_t max_chars) {
  line.clear();
  file_->buffer.resize(std::min<std::size_t>(max_chars + 2, 1U << 16));
  for (;;) {
    char* got = gzgets(file_->handle, file_->buffer.data(), static_cast<int>(file_->buffer.size()));
    int code = Z_OK;
    const char* message = gzerror(file_->handle, &code);
    if (code != Z_OK && code != Z_STREAM_END) {
      throw InputError(path_, "(gzip stream)", "an undamaged gzip file", message != nullptr ? message : "a zlib error");
    }
    if (got == nullptr) return line.empty() ? Next::kEnd : Next::kLine;  // (a last line without a newline)
    line += got;
    if (!line.empty() && line.back() == '\n') {
      line.pop_back();
      if (!line.empty() && line.back() == '\r') line.pop_back();
      return line.size() > max_chars ? Next::kTooLong : Next::kLine;
    }
    if (line.size() > max_chars) return Next::kTooLong;
  }
}

}  // namespace certnav
