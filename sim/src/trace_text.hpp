#pragma once
// trace.csv(.gz)'s bytes, built while the run goes: the loop hands its rows over in batches as it records
// them (TraceText::take), a worker thread formats them (every value with 17 significant digits, so it
// reads back exactly) and compresses them (lib's GzipWriter: the same bytes however the input is split),
// and the file is ready when the integration ends. A 100-robot trace is gigabytes of text: written after
// the run, its formatting and compression took 79 s on top of a 127 s integration.

#include "certnav/sim/simulation.hpp"

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace certnav {

class GzipWriter;

class TraceText {
 public:
  /// \param compress gzip (trace.csv.gz) or plain text (trace.csv).
  TraceText(std::size_t robots, bool compress);
  ~TraceText();
  TraceText(const TraceText&) = delete;
  TraceText& operator=(const TraceText&) = delete;

  /// \brief Copies the rows of the growing `trace` not taken yet for the worker (the vector may grow and
  /// move after the call).
  void take(const std::vector<TraceRow>& trace);
  /// \brief The file's bytes: the rest of `trace` (the whole run's rows, of which the taken ones are the
  /// first) taken, the worker done. \throws what the worker threw (zlib).
  std::string finish(const std::vector<TraceRow>& trace);

 private:
  void work();
  void add(std::string_view text);

  std::size_t values_;
  bool compress_;
  std::size_t taken_ = 0;
  std::unique_ptr<GzipWriter> gzip_;
  std::string plain_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::vector<TraceRow>> batches_;
  bool closed_ = false;
  bool abandoned_ = false;  // destroyed without finish (the run failed): queued rows are dropped
  std::exception_ptr failure_;
  std::thread worker_;
};

/// \brief trace.csv(.gz)'s bytes for a run's rows, all at once: TraceText's bytes, formatted here (no run
/// to overlap).
std::string trace_text(std::size_t robots, const std::vector<TraceRow>& trace, bool compress);

}  // namespace certnav
