#pragma once
// A run directory's trajectories in standard forms (`certnav export`, docs/export-format.md): per robot
// the trace's time-stamped positions, velocities and headings, and every executed escape with the
// certificate's path vertices (the decimal strings the certificate holds) and its reference x_d(t), the
// path timed exactly as the run timed it (escape_motion, DESIGN §1.3). The writers print every number
// as the shortest decimal that reads back as the same double, so an export re-reads to the trace's
// positions bit for bit.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace certnav {

/// \brief Time-stamped states, one entry per sample in every column.
struct TrajectorySamples {
  std::vector<double> t;       ///< simulated time, s
  std::vector<double> x, y;    ///< position, m
  std::vector<double> vx, vy;  ///< velocity, m/s
  std::vector<double> yaw;     ///< heading of the velocity, rad (held while at rest: kHeadingAtRest_m_s)
};

/// \brief Below this speed the heading of the velocity is noise: the previous sample's heading is kept
/// (before the first motion, the heading of the first motion; 0 for a robot that never moves).
inline constexpr double kHeadingAtRest_m_s = 1e-6;

/// \brief One robot's trace: the kept rows (their index in trace.csv) and its states at them, or the
/// trace resampled (ExportOptions::rate_hz).
struct RobotTrajectory {
  int robot = 0;
  double radius_m = 0.0;
  /// trace row of each sample (row 0 is t = 0); resampled, the row a sample is at, else the row ending
  /// the step it lies in (whose phase it has)
  std::vector<std::size_t> rows;
  TrajectorySamples samples;
};

/// \brief A vertex of a certified path: when the timed path reaches it (at rest) and where, as written
/// in the certificate (`%.17g`; strtod gives exactly the double the certifier used).
struct PathVertex {
  double t = 0.0;
  std::string x, y;
  double yaw = 0.0;  ///< the heading it is reached with (vertex 0: that of the first motion), rad
};

/// \brief One moving robot of an escape: its path vertices and its reference x_d, ẋ_d sampled in time.
struct EscapeRobotPath {
  int robot = 0;
  std::vector<PathVertex> vertices;
  TrajectorySamples reference;
};

/// \brief An executed escape: the certified path as the run tracked it.
struct ExecutedEscape {
  std::size_t index = 0;                    ///< among the run's executed escapes, from 0
  std::string certificate;                  ///< its file, relative to the run (certificates/escape-NNN.json)
  std::vector<int> moved;                   ///< every robot the path moves (robots_moved), selected or not
  double start_s = 0.0;                     ///< the planner call's t: the timed path starts here
  double duration_s = 0.0;                  ///< the timed path's duration (rest to rest per segment)
  double end_s = 0.0;                       ///< start + duration + the settling time: the escape_end event's t
  double path_speed_m_s = 0.0;              ///< ppc.path_speed_m_s of the run
  std::size_t first_row = 0, last_row = 0;  ///< its escape rows in the trace
  std::vector<EscapeRobotPath> robots;      ///< the selected robots among `moved` (possibly none)
};

struct RunExport {
  std::string scene, method, status;
  std::uint64_t seed = 0;
  std::size_t robot_count = 0;          ///< robots of the run (selected or not)
  std::vector<RobotTrajectory> robots;  ///< the selected robots, in index order
  std::vector<ExecutedEscape> escapes;  ///< every executed escape, in the run's order
};

struct ExportOptions {
  std::vector<int> robots;         ///< robot indices to export; empty: all
  std::size_t every = 1;           ///< keep trace rows 0, K, 2K, ... and the last row (K >= 1)
  double reference_step_s = 0.05;  ///< a reference sample every this many s from the start, and at the end
  /// Resample the trace instead of keeping rows: samples at t = k / rate_hz (k = 0, 1, ...) up to the last
  /// row, and the last row, each by the cubic Hermite interpolant of the two rows around it (positions
  /// and velocities matched at both rows: the interpolant `certnav check` replays), a sample at a row's
  /// time that row exactly. Unset: the rows of `every`.
  std::optional<double> rate_hz;
};

/// \brief Reads a complete run directory (manifest.json, summary.json, scene.resolved.json, the trace,
/// the executed escapes' certificates). \throws InputError naming the file and field that is missing or
/// malformed, or the option that names no robot of the run.
RunExport read_run_export(const std::filesystem::path& run_dir, const ExportOptions& options = {});

enum class ExportFormat { kCsv, kJson, kYaml };
std::string_view to_string(ExportFormat format);
/// \brief "csv", "json" or "yaml" (also "yml").
std::optional<ExportFormat> export_format_from_string(std::string_view text);

/// \brief The rate a format is resampled at unless told otherwise (`certnav export` and the Python
/// module's export): nav_msgs YAML at kYamlRate_Hz (a trace has a row per integrator step, some a few ns
/// apart: megabytes of poses no player needs); CSV and JSON keep every row (none).
inline constexpr double kYamlRate_Hz = 10.0;
std::optional<double> default_rate_hz(ExportFormat format);
/// \brief The rate of an export (ExportOptions::rate_hz): `rate_hz` when given; none when rows were asked
/// for (`--every`, `--full-resolution`; Python's `every`); else the format's default_rate_hz.
std::optional<double> export_rate_hz(ExportFormat format, std::optional<double> rate_hz, bool rows_asked);

/// \brief One long table: kind,escape,robot,t,x,y,vx,vy,yaw (kind trace, reference or vertex).
std::string export_csv(const RunExport& run);
/// \brief One JSON document, columns as arrays; vertices as the certificate's decimal strings.
std::string export_json(const RunExport& run);
/// \brief One YAML document whose `path` members are nav_msgs/Path messages (frame map, stamps to the ns).
std::string export_yaml(const RunExport& run);
std::string export_text(const RunExport& run, ExportFormat format);

}  // namespace certnav
