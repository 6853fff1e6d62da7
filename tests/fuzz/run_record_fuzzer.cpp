// Fuzz target: the readers of a run or bench directory that `certnav check`, `report` and
// `bench --merge` open — events.jsonl, trace.csv, runs.jsonl, manifest.json and summary.json. The input's
// first byte picks the reader; the rest is the file, written to a temporary path and read back.
#include "fuzz_target.hpp"

#include "certnav/analysis/bench_stats.hpp"
#include "certnav/analysis/run_record.hpp"
#include "certnav/analysis/run_summary.hpp"
#include "certnav/analysis/run_trace.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

std::size_t g_accepted_inputs = 0;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string body(reinterpret_cast<const char*>(data) + 1, size - 1);
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("certnav-fuzz-" + std::to_string(getpid()));
  {
    std::ofstream out(file, std::ios::binary);
    out << body;
  }
  try {
    switch (data[0] % 5) {
      case 0:
        (void)certnav::read_events(file);
        break;
      case 1:
        (void)certnav::read_trace(file, 2);
        break;
      case 2:
        (void)certnav::read_bench_records(file);
        break;
      case 3:
        (void)certnav::manifest_from_json(certnav::parse_json_text(body, "manifest.json"), "manifest.json");
        break;
      default:
        (void)certnav::run_summary_from_json(certnav::parse_json_text(body, "summary.json"), "summary.json");
        break;
    }
    ++g_accepted_inputs;
  } catch (const certnav::InputError&) {
  }
  std::error_code ec;
  std::filesystem::remove(file, ec);
  return 0;
}
