// Runs: simulate (sim's simulate_run, what `certnav simulate` calls, so the same request writes the
// same run directory), check (analysis' check_run, the body of `certnav check`) and the trace of a run
// directory as NumPy arrays.
#include "bindings.hpp"

#include "certnav/analysis/run_check.hpp"
#include "certnav/analysis/run_record.hpp"
#include "certnav/analysis/run_summary.hpp"
#include "certnav/analysis/run_trace.hpp"
#include "certnav/analysis/trajectory_export.hpp"
#include "certnav/lib/cores.hpp"
#include "certnav/lib/gzip_file.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"
#include "certnav/sim/simulate_run.hpp"

#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <memory>
#include <optional>
#include <tuple>

namespace py = pybind11;

namespace certnav::python {

namespace {

// A Python callable as a C++ line sink, safe to call, copy and drop while the GIL is released: the
// sink's copies share one reference to the callable, released with the GIL held.
LineSink sink_of(const std::optional<py::function>& callable) {
  if (!callable) return {};
  std::shared_ptr<py::function> shared(new py::function(*callable), [](py::function* f) {
    py::gil_scoped_acquire gil;
    delete f;
  });
  return [shared](const std::string& line) {
    py::gil_scoped_acquire gil;
    (*shared)(line);
  };
}

// A Python argument that names a value of an enumeration (its name table); InputError naming the argument.
template <typename Enum>
Enum named(std::span<const Named<Enum>> table, const std::string& text, const char* argument) {
  const auto value = value_in(table, text);
  if (!value) throw InputError("(request)", argument, alternatives_in(table) + ", got \"" + text + "\"");
  return *value;
}

// `scene_value`: a Scene object, run as it is and recorded as its copy at `scene` (RunRequest::scene_value).
py::dict simulate_from_python(const std::string& scene, const std::optional<Scene>& scene_value, const std::string& out,
                              const std::string& method, std::size_t robots, std::uint64_t seed,
                              std::optional<double> timeout_s, std::optional<double> planning_budget_s,
                              const std::string& law, const std::string& planner, bool plain_trace,
                              const std::optional<py::function>& progress, const std::optional<py::function>& warn) {
  RunRequest request;
  request.scene = scene;
  request.scene_value = scene_value;
  request.out = out;
  request.method = named<Method>(method_names(), method, "method");
  request.robots = robots;
  request.seed = seed;
  request.timeout_s = timeout_s;
  request.planning_budget_s = planning_budget_s;
  request.law = named<ControlLaw>(kControlLawNames, law, "law");
  if (!planner.empty()) request.planner = named<PlannerChoice>(planner_choice_names(), planner, "planner");
  request.plain_trace = plain_trace;
  const LineSink progress_sink = sink_of(progress), warn_sink = sink_of(warn);
  int exit_code = 0;
  std::string status;
  {
    py::gil_scoped_release unlocked;  // a run takes seconds to minutes: other Python threads may go on
    const CompletedRun run = simulate_run(request, progress_sink, warn_sink);
    exit_code = run.exit_code();
    status = to_string(run.result.status);
  }
  py::dict result;
  result["exit_code"] = exit_code;
  result["status"] = status;
  return result;
}

// The robots of a trace, from its header t,phase,x0,y0,vx0,vy0,...
std::size_t trace_robots(const std::filesystem::path& file) {
  LineReader reader(file);
  std::string header;
  if (reader.next(header, 1 << 20) != LineReader::Next::kLine)
    throw InputError(file.string(), "header", "a CSV header line");
  const auto columns = static_cast<std::size_t>(std::count(header.begin(), header.end(), ',')) + 1;
  if (columns < 6 || (columns - 2) % 4 != 0)
    throw InputError(file.string(), "header", "t,phase and four columns per robot");
  return (columns - 2) / 4;
}

py::dict trace_from_python(const std::filesystem::path& dir) {
  const std::filesystem::path file = run_files::trace_in(dir);
  const std::size_t n = trace_robots(file);
  RunTrace trace;
  {
    py::gil_scoped_release unlocked;
    trace = read_trace(file, n);
  }
  const auto rows = static_cast<py::ssize_t>(trace.t.size());
  const auto robots = static_cast<py::ssize_t>(n);
  py::array_t<double> t(rows), x({rows, robots, py::ssize_t{2}}), v({rows, robots, py::ssize_t{2}});
  auto tt = t.mutable_unchecked<1>();
  auto xx = x.mutable_unchecked<3>();
  auto vv = v.mutable_unchecked<3>();
  for (py::ssize_t k = 0; k < rows; ++k) {
    const auto row = static_cast<std::size_t>(k);
    tt(k) = trace.t[row];
    for (py::ssize_t i = 0; i < robots; ++i) {
      const auto robot = static_cast<std::size_t>(i);
      for (py::ssize_t c = 0; c < 2; ++c) {
        xx(k, i, c) = trace.x[row][robot][c];
        vv(k, i, c) = trace.v[row][robot][c];
      }
    }
  }
  py::dict out;
  out["t"] = t;
  out["phase"] = py::array(py::cast(trace.phase));
  out["x"] = x;
  out["v"] = v;
  return out;
}

py::dict check_from_python(const std::filesystem::path& dir, const std::optional<std::filesystem::path>& scenes) {
  CheckOptions options;
  options.inputs_root = scenes;
  // (as `certnav check` by default: the proof on every core, its verdict the same for any number)
  options.proof_threads = available_cores();
  RunCheckReport report;
  {
    py::gil_scoped_release unlocked;
    report = check_run(dir, options);
  }
  py::list verdicts;
  for (const ClaimVerdict& v : report.verdicts) {
    py::dict d;
    d["claim"] = v.claim;
    d["holds"] = v.holds;
    d["checked"] = v.checked;
    d["detail"] = v.detail;
    verdicts.append(d);
  }
  py::dict out;
  out["passed"] = report.passed();
  out["all_hold"] = report.all_hold();
  out["status"] = report.status ? py::object(py::str(std::string(to_string(*report.status)))) : py::object(py::none());
  out["verdicts"] = verdicts;
  return out;
}

// `certnav export RUN --format F [--robots ...] [--every K | --rate HZ]`'s text (every and rate as the
// command line's: a rate given, else rows when `every` is, else the format's rate).
std::string export_from_python(const std::filesystem::path& dir, const std::string& format,
                               const std::vector<int>& robots, std::optional<std::size_t> every,
                               std::optional<double> rate_hz) {
  const auto chosen = export_format_from_string(format);
  if (!chosen) throw InputError("(request)", "format", "csv, json or yaml, got \"" + format + "\"");
  if (every && *every < 1) throw InputError("(request)", "every", "a whole number >= 1");
  if (every && rate_hz) throw InputError("(request)", "rate", "either every or rate, not both");
  ExportOptions options;
  options.robots = robots;
  options.every = every.value_or(1);
  options.rate_hz = export_rate_hz(*chosen, rate_hz, every.has_value());
  py::gil_scoped_release unlocked;
  return export_text(read_run_export(dir, options), *chosen);
}

// summary.json read through the typed run record (strict: an InputError names the field), as JSON text.
std::string summary_from_python(const std::filesystem::path& dir) { return to_json(read_run_summary(dir)).dump(); }

// summary.json's text without its costs (summary_keys()), as JSON text.
std::string summary_without_costs_from_python(const std::string& summary_text) {
  return summary_without_costs(parse_json_text(summary_text, "(summary)")).dump();
}

// Every summary key with its role: (path, "schema" | "claim" | "measurement" | "cost", the check's verdict).
std::vector<std::tuple<std::string, std::string, std::string>> summary_keys_from_python() {
  std::vector<std::tuple<std::string, std::string, std::string>> out;
  for (const SummaryKey& key : summary_keys()) {
    const char* role = key.role == SummaryKeyRole::kSchema  ? "schema"
                       : key.role == SummaryKeyRole::kClaim ? "claim"
                       : key.role == SummaryKeyRole::kCost  ? "cost"
                                                            : "measurement";
    out.emplace_back(key.path, role, key.checked_by);
  }
  return out;
}

}  // namespace

void bind_runs(py::module_& m) {
  m.def("_read_summary", &summary_from_python, py::arg("run_dir"));
  m.def("_summary_without_costs", &summary_without_costs_from_python, py::arg("summary"));
  m.def("_summary_keys", &summary_keys_from_python);
  m.def("_export", &export_from_python, py::arg("run_dir"), py::arg("format"), py::arg("robots"), py::arg("every"),
        py::arg("rate"));
  m.def("_simulate", &simulate_from_python, py::arg("scene"), py::arg("scene_value"), py::arg("out"), py::arg("method"),
        py::arg("robots"), py::arg("seed"), py::arg("timeout_s"), py::arg("planning_budget_s"), py::arg("law"),
        py::arg("planner"), py::arg("plain_trace"), py::arg("progress"), py::arg("warn"));
  m.def("_read_trace", &trace_from_python, py::arg("run_dir"));
  m.def("_check", &check_from_python, py::arg("run_dir"), py::arg("scenes"));
}

}  // namespace certnav::python
