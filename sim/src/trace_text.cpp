#include "trace_text.hpp"

#include "certnav/analysis/run_record.hpp"
#include "certnav/lib/gzip_file.hpp"

#include <fmt/format.h>

#include <iterator>

namespace certnav {
namespace {

std::string format_rows(const std::vector<TraceRow>& rows, std::size_t values) {
  std::string text;
  text.reserve(rows.size() * (values + 2) * 24);  // formatted in place: ~24 characters a value
  auto out = std::back_inserter(text);
  for (const TraceRow& row : rows) {
    fmt::format_to(out, "{:.17g},{}", row.t, row.escape ? trace_columns::kEscape : trace_columns::kField);
    for (double v : row.state) fmt::format_to(out, ",{:.17g}", v);
    text += '\n';
  }
  return text;
}

// Level 1: a third of the CSV at ~100 MB/s (level 6 saves another 10% at a quarter of the speed).
constexpr int kGzipLevel = 1;

std::string header_line(std::size_t robots) { return trace_columns::header(robots) + "\n"; }

}  // namespace

TraceText::TraceText(std::size_t robots, bool compress) : values_(4 * robots), compress_(compress) {
  if (compress_) gzip_ = std::make_unique<GzipWriter>(kGzipLevel);
  add(header_line(robots));
  worker_ = std::thread([this] { work(); });
}

TraceText::~TraceText() {
  {
    const std::lock_guard lock(mutex_);
    closed_ = abandoned_ = true;  // (after finish: already joined)
    batches_.clear();
  }
  ready_.notify_one();
  if (worker_.joinable()) worker_.join();
}

void TraceText::add(std::string_view text) {
  if (compress_) {
    gzip_->append(text);
  } else {
    plain_ += text;
  }
}

void TraceText::take(const std::vector<TraceRow>& trace) {
  if (trace.size() <= taken_) return;
  std::vector<TraceRow> batch(trace.begin() + static_cast<std::ptrdiff_t>(taken_), trace.end());
  taken_ = trace.size();
  {
    const std::lock_guard lock(mutex_);
    batches_.push_back(std::move(batch));
  }
  ready_.notify_one();
}

void TraceText::work() {
  for (;;) {
    std::vector<TraceRow> batch;
    {
      std::unique_lock lock(mutex_);
      ready_.wait(lock, [this] { return closed_ || !batches_.empty(); });
      if (batches_.empty() || abandoned_) return;  // closed, and everything taken is written (or dropped)
      batch = std::move(batches_.front());
      batches_.pop_front();
    }
    if (failure_) continue;  // (drain: finish reports the first failure)
    try {
      add(format_rows(batch, values_));
    } catch (...) {
      failure_ = std::current_exception();
    }
  }
}

std::string TraceText::finish(const std::vector<TraceRow>& trace) {
  take(trace);
  {
    const std::lock_guard lock(mutex_);
    closed_ = true;
  }
  ready_.notify_one();
  worker_.join();
  if (failure_) std::rethrow_exception(failure_);
  return compress_ ? gzip_->finish() : std::move(plain_);
}

std::string trace_text(std::size_t robots, const std::vector<TraceRow>& trace, bool compress) {
  const std::string text = header_line(robots) + format_rows(trace, 4 * robots);  // (no worker: nothing to overlap)
  return compress ? gzip_compress(text, kGzipLevel) : text;
}

}  // namespace certnav
