// The three forms of `certnav export` (docs/export-format.md). Every double is printed as the shortest
// decimal that reads back as the same double (std::to_chars; nlohmann's serializer gives the same
// guarantee), so the positions re-read bit for bit; the YAML adds ".0" where that decimal has no point,
// because YAML 1.1 readers (PyYAML, hence ROS tools) read "4" as an integer and "1e-05" as a string.
#include "certnav/analysis/trajectory_export.hpp"

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include <array>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace certnav {
namespace {

inline constexpr const char* kFormat = "certnav-export/1";
inline constexpr const char* kFrame = "map";

std::string shortest(double v) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), v);
  return {buffer.data(), result.ptr};
}

// ---- CSV: one long table ------------------------------------------------------------------------

void csv_row(std::string& out, const char* kind, const std::string& escape, int robot,
             const std::array<std::string, 6>& cells) {
  out += kind;
  out += ',' + escape + ',' + std::to_string(robot);
  for (const std::string& c : cells) out += ',' + c;
  out += '\n';
}

void csv_samples(std::string& out, const char* kind, const std::string& escape, int robot, const TrajectorySamples& s,
                 const std::vector<std::string>& escape_of_sample) {
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    csv_row(out, kind, escape_of_sample.empty() ? escape : escape_of_sample[k], robot,
            {shortest(s.t[k]), shortest(s.x[k]), shortest(s.y[k]), shortest(s.vx[k]), shortest(s.vy[k]),
             shortest(s.yaw[k])});
  }
}

// ---- JSON ---------------------------------------------------------------------------------------

nlohmann::json samples_json(const TrajectorySamples& s) {
  return {{"t", s.t}, {"x", s.x}, {"y", s.y}, {"vx", s.vx}, {"vy", s.vy}, {"yaw", s.yaw}};
}

nlohmann::json escape_json(const ExecutedEscape& e) {
  nlohmann::json robots = nlohmann::json::array();
  for (const EscapeRobotPath& p : e.robots) {
    nlohmann::json t = nlohmann::json::array(), x = nlohmann::json::array(), y = nlohmann::json::array(),
                   yaw = nlohmann::json::array();
    for (const PathVertex& v : p.vertices) {
      t.push_back(v.t);
      x.push_back(v.x);  // the certificate's decimal strings, unchanged
      y.push_back(v.y);
      yaw.push_back(v.yaw);
    }
    robots.push_back({{"id", p.robot},
                      {"vertices", {{"t", t}, {"x", x}, {"y", y}, {"yaw", yaw}}},
                      {"reference", samples_json(p.reference)}});
  }
  return {{"index", e.index},
          {"certificate", e.certificate},
          {"robots_moved", e.moved},
          {"t_start", e.start_s},
          {"duration_s", e.duration_s},
          {"t_end", e.end_s},
          {"path_speed_m_s", e.path_speed_m_s},
          {"first_row", e.first_row},
          {"last_row", e.last_row},
          {"robots", robots}};
}

// ---- YAML: nav_msgs/Path messages ---------------------------------------------------------------

std::string yaml_float(double v) {
  std::string s = shortest(v);
  const std::size_t e = s.find('e');
  const std::string mantissa = s.substr(0, e);
  if (mantissa.find('.') == std::string::npos) s.insert(e == std::string::npos ? s.size() : e, ".0");
  return s;
}

// A ROS time stamp: whole seconds and nanoseconds (ROS's resolution: the exact t is in csv and json).
std::pair<long long, long long> stamp(double t) {
  long long sec = static_cast<long long>(std::floor(t));
  long long nanosec = std::llround((t - static_cast<double>(sec)) * 1e9);
  if (nanosec >= 1000000000LL) {
    ++sec;
    nanosec -= 1000000000LL;
  }
  return {sec, nanosec};
}

void yaml_header(YAML::Emitter& y, double t) {
  const auto [sec, nanosec] = stamp(t);
  y << YAML::Key << "header" << YAML::Value << YAML::Flow << YAML::BeginMap;
  y << YAML::Key << "stamp" << YAML::Value << YAML::BeginMap << YAML::Key << "sec" << YAML::Value << sec << YAML::Key
    << "nanosec" << YAML::Value << nanosec << YAML::EndMap;
  y << YAML::Key << "frame_id" << YAML::Value << kFrame << YAML::EndMap;
}

void yaml_xyz(YAML::Emitter& y, const char* key, const std::string& x, const std::string& yv, const std::string& z) {
  y << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "x" << YAML::Value << x
    << YAML::Key << "y" << YAML::Value << yv << YAML::Key << "z" << YAML::Value << z << YAML::EndMap;
}

// One geometry_msgs/PoseStamped, on one line: the position exact, the orientation the yaw about z.
void yaml_pose(YAML::Emitter& y, double t, const std::string& px, const std::string& py, double yaw) {
  y << YAML::Flow << YAML::BeginMap;
  yaml_header(y, t);
  y << YAML::Key << "pose" << YAML::Value << YAML::BeginMap;
  yaml_xyz(y, "position", px, py, "0.0");
  y << YAML::Key << "orientation" << YAML::Value << YAML::BeginMap << YAML::Key << "x" << YAML::Value << "0.0"
    << YAML::Key << "y" << YAML::Value << "0.0" << YAML::Key << "z" << YAML::Value << yaml_float(std::sin(yaw / 2.0))
    << YAML::Key << "w" << YAML::Value << yaml_float(std::cos(yaw / 2.0)) << YAML::EndMap;
  y << YAML::EndMap << YAML::EndMap;
}

// A nav_msgs/Path of samples (stamped at their first), under `key`.
void yaml_path(YAML::Emitter& y, const char* key, const TrajectorySamples& s) {
  y << YAML::Key << key << YAML::Value << YAML::BeginMap;
  yaml_header(y, s.t.empty() ? 0.0 : s.t.front());
  y << YAML::Key << "poses" << YAML::Value << YAML::BeginSeq;
  for (std::size_t k = 0; k < s.t.size(); ++k) yaml_pose(y, s.t[k], yaml_float(s.x[k]), yaml_float(s.y[k]), s.yaw[k]);
  y << YAML::EndSeq << YAML::EndMap;
}

// The velocities as geometry_msgs/Vector3Stamped (m/s in the map frame), one per pose.
void yaml_velocities(YAML::Emitter& y, const char* key, const TrajectorySamples& s) {
  y << YAML::Key << key << YAML::Value << YAML::BeginSeq;
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    y << YAML::Flow << YAML::BeginMap;
    yaml_header(y, s.t[k]);
    yaml_xyz(y, "vector", yaml_float(s.vx[k]), yaml_float(s.vy[k]), "0.0");
    y << YAML::EndMap;
  }
  y << YAML::EndSeq;
}

// A vertex decimal as YAML reads it back: the same double, printed as yaml_float prints it.
std::string vertex_float(const std::string& text) { return yaml_float(std::strtod(text.c_str(), nullptr)); }

void yaml_escape(YAML::Emitter& y, const ExecutedEscape& e) {
  y << YAML::BeginMap;
  y << YAML::Key << "index" << YAML::Value << e.index;
  y << YAML::Key << "certificate" << YAML::Value << YAML::DoubleQuoted << e.certificate;
  y << YAML::Key << "robots_moved" << YAML::Value << YAML::Flow << e.moved;
  y << YAML::Key << "t_start" << YAML::Value << yaml_float(e.start_s) << YAML::Key << "duration_s" << YAML::Value
    << yaml_float(e.duration_s) << YAML::Key << "t_end" << YAML::Value << yaml_float(e.end_s);
  y << YAML::Key << "robots" << YAML::Value << YAML::BeginSeq;
  for (const EscapeRobotPath& p : e.robots) {
    y << YAML::BeginMap << YAML::Key << "id" << YAML::Value << p.robot;
    y << YAML::Key << "waypoints" << YAML::Value << YAML::BeginMap;
    yaml_header(y, p.vertices.front().t);
    y << YAML::Key << "poses" << YAML::Value << YAML::BeginSeq;
    for (const PathVertex& v : p.vertices) yaml_pose(y, v.t, vertex_float(v.x), vertex_float(v.y), v.yaw);
    y << YAML::EndSeq << YAML::EndMap;
    yaml_path(y, "reference", p.reference);
    yaml_velocities(y, "reference_velocities", p.reference);
    y << YAML::EndMap;
  }
  y << YAML::EndSeq << YAML::EndMap;
}

}  // namespace

std::string export_csv(const RunExport& run) {
  std::string out = "kind,escape,robot,t,x,y,vx,vy,yaw\n";
  for (const RobotTrajectory& r : run.robots) {
    // (a trace row names the escape it belongs to, empty in field phases)
    std::vector<std::string> escape_of(r.rows.size());
    for (std::size_t k = 0; k < r.rows.size(); ++k) {
      for (const ExecutedEscape& e : run.escapes) {
        if (r.rows[k] >= e.first_row && r.rows[k] <= e.last_row) escape_of[k] = std::to_string(e.index);
      }
    }
    csv_samples(out, "trace", "", r.robot, r.samples, escape_of);
  }
  for (const ExecutedEscape& e : run.escapes) {
    const std::string index = std::to_string(e.index);
    for (const EscapeRobotPath& p : e.robots) csv_samples(out, "reference", index, p.robot, p.reference, {});
    for (const EscapeRobotPath& p : e.robots) {
      for (const PathVertex& v : p.vertices)
        csv_row(out, "vertex", index, p.robot, {shortest(v.t), v.x, v.y, "0", "0", shortest(v.yaw)});
    }
  }
  return out;
}

std::string export_json(const RunExport& run) {
  nlohmann::json robots = nlohmann::json::array();
  for (const RobotTrajectory& r : run.robots) {
    nlohmann::json samples = samples_json(r.samples);
    samples["row"] = r.rows;
    robots.push_back({{"id", r.robot}, {"radius_m", r.radius_m}, {"samples", samples}});
  }
  nlohmann::json escapes = nlohmann::json::array();
  for (const ExecutedEscape& e : run.escapes) escapes.push_back(escape_json(e));
  const nlohmann::json document = {{"format", kFormat},
                                   {"frame_id", kFrame},
                                   {"scene", run.scene},
                                   {"method", run.method},
                                   {"status", run.status},
                                   {"seed", run.seed},
                                   {"robot_count", run.robot_count},
                                   {"robots", robots},
                                   {"escapes", escapes}};
  return document.dump() + "\n";
}

std::string export_yaml(const RunExport& run) {
  YAML::Emitter y;
  y << YAML::BeginMap;
  y << YAML::Key << "format" << YAML::Value << kFormat;
  y << YAML::Key << "scene" << YAML::Value << YAML::DoubleQuoted << run.scene;
  y << YAML::Key << "method" << YAML::Value << run.method << YAML::Key << "status" << YAML::Value << run.status;
  y << YAML::Key << "seed" << YAML::Value << run.seed << YAML::Key << "robot_count" << YAML::Value << run.robot_count;
  y << YAML::Key << "robots" << YAML::Value << YAML::BeginSeq;
  for (const RobotTrajectory& r : run.robots) {
    y << YAML::BeginMap << YAML::Key << "id" << YAML::Value << r.robot << YAML::Key << "radius_m" << YAML::Value
      << yaml_float(r.radius_m);
    yaml_path(y, "path", r.samples);
    yaml_velocities(y, "velocities", r.samples);
    y << YAML::EndMap;
  }
  y << YAML::EndSeq;
  y << YAML::Key << "escapes" << YAML::Value << YAML::BeginSeq;
  for (const ExecutedEscape& e : run.escapes) yaml_escape(y, e);
  y << YAML::EndSeq << YAML::EndMap;
  if (!y.good()) throw std::logic_error("export_yaml: " + y.GetLastError());
  return std::string(y.c_str()) + "\n";
}

std::string export_text(const RunExport& run, ExportFormat format) {
  switch (format) {
    case ExportFormat::kCsv:
      return export_csv(run);
    case ExportFormat::kJson:
      return export_json(run);
    case ExportFormat::kYaml:
      return export_yaml(run);
  }
  return export_csv(run);
}

}  // namespace certnav
