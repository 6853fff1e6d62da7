#include "certnav/lib/gzip_file.hpp"

#include "certnav/lib/input_error.hpp"

#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <limits>
#include <stdexcept>
#include <vector>

namespace certnav {

struct GzipWriter::Stream {
  z_stream z{};
  std::string out;
  bool finished = false;

  // Runs deflate over next_in with `flush`, growing the output by doubling: the bound for incompressible
  // input would zero a buffer as large as the input. (The stream deflate writes does not depend on how its
  // output room is handed out.)
  void deflate_all(int flush) {
    for (;;) {
      if (z.avail_out == 0) {
        const std::size_t used = z.total_out;
        const std::size_t more = std::min<std::size_t>(out.size(), std::numeric_limits<uInt>::max());
        out.resize(used + more);
        z.next_out = reinterpret_cast<Bytef*>(out.data() + used);
        z.avail_out = static_cast<uInt>(more);
      }
      const int rc = deflate(&z, flush);
      if (rc == Z_STREAM_END) return;
      if (rc != Z_OK && rc != Z_BUF_ERROR) throw std::runtime_error("zlib: deflate failed");
      if (flush == Z_NO_FLUSH && z.avail_in == 0) return;  // everything taken in; the rest waits for more
    }
  }
};

GzipWriter::GzipWriter(int level, std::size_t room) : stream_(std::make_unique<Stream>()) {
  stream_->out.resize(std::max<std::size_t>(room, 1U << 16));
  stream_->z.next_out = reinterpret_cast<Bytef*>(stream_->out.data());
  stream_->z.avail_out =
      static_cast<uInt>(std::min<std::size_t>(stream_->out.size(), std::numeric_limits<uInt>::max()));
  // windowBits 15 + 16: a gzip wrapper. deflate writes it with mtime 0, no name and the OS byte zlib
  // was built for (3, Unix, on Debian).
  if (deflateInit2(&stream_->z, level, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
    throw std::runtime_error("zlib: deflateInit2 failed");
  }
}

GzipWriter::~GzipWriter() { deflateEnd(&stream_->z); }

void GzipWriter::append(std::string_view bytes) {
  if (stream_->finished) throw std::logic_error("GzipWriter: append after finish");
  // Fed in pieces a uInt can count (a trace can exceed 4 GiB).
  while (!bytes.empty()) {
    const std::size_t piece = std::min<std::size_t>(bytes.size(), 1U << 30);
    stream_->z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
    stream_->z.avail_in = static_cast<uInt>(piece);
    stream_->deflate_all(Z_NO_FLUSH);
    bytes.remove_prefix(piece);
  }
}

std::string GzipWriter::finish() {
  if (stream_->finished) throw std::logic_error("GzipWriter: finished twice");
  stream_->z.next_in = nullptr;
  stream_->z.avail_in = 0;
  stream_->deflate_all(Z_FINISH);
  stream_->finished = true;
  stream_->out.resize(stream_->z.total_out);
  return std::move(stream_->out);
}

std::string gzip_compress(std::string_view bytes, int level) {
  GzipWriter writer(level, bytes.size() / 3);  // (room for what level 1 makes of a trace)
  writer.append(bytes);
  return writer.finish();
}

struct LineReader::File {
  gzFile handle = nullptr;
  std::vector<char> buffer;
};

LineReader::LineReader(const std::filesystem::path& file) : file_(std::make_unique<File>()), path_(file.string()) {
  errno = 0;
  file_->handle = gzopen(path_.c_str(), "rb");
  if (file_->handle == nullptr) {
    const int error = errno;  // (gzopen fails with open's errno, or 0 when it ran out of memory)
    throw InputError(path_, "(file)", "a readable file", "it " + cannot_be_opened(error));
  }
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
