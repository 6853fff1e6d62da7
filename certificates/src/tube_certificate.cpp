// One of the few translation units that include CGAL: exact squared distances for the tube checks.
#include "certnav/certificates/tube_certificate.hpp"

#include "certnav/lib/input_error.hpp"
#include "certnav/lib/json_reader.hpp"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace certnav {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
K::Point_2 exact(const Vec2& p) { return {p.x(), p.y()}; }

double down(double x) { return std::nextafter(x, -std::numeric_limits<double>::infinity()); }

// distance − requirement, decided exactly (d² ≥ req², req ≥ 0) and bracketed from below.
MarginWitness margin(const K::FT& squared_distance, double requirement, std::string kind, int robot, int other) {
  MarginWitness w;
  w.kind = std::move(kind);
  w.robot = robot;
  w.other = other;
  const K::FT req(requirement);
  w.holds = requirement <= 0.0 || squared_distance >= req * req;
  const double lo = CGAL::to_interval(squared_distance).first;
  w.margin_m = down(down(std::sqrt(std::max(0.0, lo))) - requirement);
  if (w.holds) w.margin_m = std::max(w.margin_m, 0.0);
  return w;
}

void keep_worst(MarginWitness& worst, const MarginWitness& m) {
  if (worst.kind.empty() || (!m.holds && worst.holds) || (m.holds == worst.holds && m.margin_m < worst.margin_m))
    worst = m;
}

std::string exact_decimal(double v) { return fmt::format("{:.17g}", v); }

double parse_decimal(const nlohmann::json& value, const std::string& file, const std::string& field) {
  if (!value.is_string()) throw InputError(file, field, "a decimal string");
  const std::string text = value.get<std::string>();
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(v)) throw InputError(file, field, "a finite decimal", text);
  return v;
}

}  // namespace

TubeCertificate certify_tube(const ObstacleGeometry& geometry, const EscapeRequest& request) {
  TubeCertificate cert;
  cert.request = request;
  cert.certified = request.path.size() >= 2 && !request.moving.empty();
  const double tau = request.tau_m;
  for (std::size_t k = 0; k + 1 < request.path.size(); ++k) {
    SegmentCertificate seg;
    MarginWitness obstacle, stationary, moving, workspace;
    for (std::size_t m = 0; m < request.moving.size(); ++m) {
      const int i = request.moving[m];
      const double ri = request.radii[static_cast<std::size_t>(i)];
      const Vec2 a = request.path[k][m];
      const Vec2 b = request.path[k + 1][m];
      // Exact obstacles: dist(segment, O) − r_i ≥ τ. segment_distance encloses the exact distance.
      const DistanceBound d = geometry.segment_distance(a, b);
      MarginWitness w{down(d.lower_m - ri - tau), "obstacle", i, d.segment, d.lower_m - ri >= tau};
      keep_worst(obstacle, w);
      // Stationary robots.
      const K::Segment_2 path_i(exact(a), exact(b));
      for (std::size_t s = 0; s < request.stationary.size(); ++s) {
        const int j = request.stationary[s];
        keep_worst(stationary,
                   margin(CGAL::squared_distance(path_i, exact(request.stationary_positions[s])),
                          ri + request.radii[static_cast<std::size_t>(j)] + 2.0 * tau, "stationary_robot", i, j));
      }
      // Moving pairs on the shared parameter: distance from the origin to the segment [d0, d1].
      for (std::size_t n = m + 1; n < request.moving.size(); ++n) {
        const int j = request.moving[n];
        const K::Point_2 d0(K::FT(a.x()) - K::FT(request.path[k][n].x()), K::FT(a.y()) - K::FT(request.path[k][n].y()));
        const K::Point_2 d1(K::FT(b.x()) - K::FT(request.path[k + 1][n].x()),
                            K::FT(b.y()) - K::FT(request.path[k + 1][n].y()));
        const K::FT d2 = d0 == d1 ? CGAL::squared_distance(K::Point_2(0, 0), d0)
                                  : CGAL::squared_distance(K::Point_2(0, 0), K::Segment_2(d0, d1));
        keep_worst(moving,
                   margin(d2, ri + request.radii[static_cast<std::size_t>(j)] + 2.0 * tau, "moving_robot", i, j));
      }
      // Workspace: the disc grown by τ inside the box at both ends (then along the whole segment).
      for (const Vec2& p : {a, b}) {
        const double g = ri + tau;
        const double slack = std::min({p.x() - g - request.workspace.min.x(), request.workspace.max.x() - g - p.x(),
                                       p.y() - g - request.workspace.min.y(), request.workspace.max.y() - g - p.y()});
        const bool holds = K::FT(p.x()) - K::FT(g) >= K::FT(request.workspace.min.x()) &&
                           K::FT(p.x()) + K::FT(g) <= K::FT(request.workspace.max.x()) &&
                           K::FT(p.y()) - K::FT(g) >= K::FT(request.workspace.min.y()) &&
                           K::FT(p.y()) + K::FT(g) <= K::FT(request.workspace.max.y());
        keep_worst(workspace, {holds ? std::max(0.0, down(slack)) : down(slack), "workspace", i, -1, holds});
      }
    }
    for (MarginWitness* w : {&obstacle, &stationary, &moving, &workspace}) {
      if (w->kind.empty()) continue;
      seg.checks.push_back(*w);
      keep_worst(seg.worst, *w);
    }
    seg.holds = std::all_of(seg.checks.begin(), seg.checks.end(), [](const MarginWitness& w) { return w.holds; });
    cert.certified = cert.certified && seg.holds;
    keep_worst(cert.worst, seg.worst);
    cert.segments.push_back(std::move(seg));
  }
  cert.min_margin_m = cert.worst.margin_m;
  return cert;
}

nlohmann::json certificate_to_json(const TubeCertificate& c) {
  const EscapeRequest& r = c.request;
  const auto point = [](const Vec2& p) { return nlohmann::json::array({exact_decimal(p.x()), exact_decimal(p.y())}); };
  const auto witness = [](const MarginWitness& w) {
    return nlohmann::json{
        {"kind", w.kind}, {"robot", w.robot}, {"other", w.other}, {"margin_m", w.margin_m}, {"holds", w.holds}};
  };
  nlohmann::json path = nlohmann::json::array();
  for (const auto& q : r.path) {
    nlohmann::json row = nlohmann::json::array();
    for (const Vec2& p : q) row.push_back(point(p));
    path.push_back(row);
  }
  nlohmann::json stationary = nlohmann::json::array();
  for (std::size_t s = 0; s < r.stationary.size(); ++s) {
    stationary.push_back({{"robot", r.stationary[s]}, {"position", point(r.stationary_positions[s])}});
  }
  nlohmann::json radii = nlohmann::json::array();
  for (double v : r.radii) radii.push_back(exact_decimal(v));
  nlohmann::json segments = nlohmann::json::array();
  for (std::size_t k = 0; k < c.segments.size(); ++k) {
    nlohmann::json checks = nlohmann::json::array();
    for (const MarginWitness& w : c.segments[k].checks) checks.push_back(witness(w));
    segments.push_back({{"index", k},
                        {"holds", c.segments[k].holds},
                        {"minimal_margins", checks},
                        {"worst", witness(c.segments[k].worst)}});
  }
  return {{"format", "certnav-certificate/1"},
          {"robots_moved", r.moving},
          {"rho_m", exact_decimal(r.rho_m)},
          {"tau_m", exact_decimal(r.tau_m)},
          {"radii_m", radii},
          {"workspace", {{"min", point(r.workspace.min)}, {"max", point(r.workspace.max)}}},
          {"stationary", stationary},
          {"path", path},
          {"segments", segments},
          {"min_margin_m", c.min_margin_m},
          {"witness", witness(c.worst)},
          {"verdict", c.certified ? "certified" : "rejected"}};
}

TubeCertificate certificate_from_json(const nlohmann::json& document, const std::string& file) {
  JsonObjectReader root(document, file, "");
  EscapeRequest r;
  const auto read_point = [&](const nlohmann::json& v, const std::string& field) {
    if (!v.is_array() || v.size() != 2) throw InputError(file, field, "a point [\"x\", \"y\"] of decimal strings");
    return Vec2(parse_decimal(v[0], file, field + "[0]"), parse_decimal(v[1], file, field + "[1]"));
  };
  if (root.string("format") != "certnav-certificate/1") throw InputError(file, "format", "\"certnav-certificate/1\"");
  for (const auto& m : root.array("robots_moved")) {
    if (!m.is_number_integer()) throw InputError(file, "robots_moved", "robot indices");
    r.moving.push_back(m.get<int>());
  }
  // Every member is checked for presence and type by the reader before it is parsed (a fuzzed
  // certificate without "tau_m" once escaped as nlohmann's out_of_range instead of an InputError).
  root.string("rho_m");
  root.string("tau_m");
  r.rho_m = parse_decimal(document.at("rho_m"), file, "rho_m");
  r.tau_m = parse_decimal(document.at("tau_m"), file, "tau_m");
  const auto& radii = root.array("radii_m");
  for (std::size_t k = 0; k < radii.size(); ++k)
    r.radii.push_back(parse_decimal(radii[k], file, fmt::format("radii_m[{}]", k)));
  JsonObjectReader ws = root.object("workspace");
  r.workspace = {read_point(ws.array("min"), "workspace.min"), read_point(ws.array("max"), "workspace.max")};
  const auto& stationary = root.array("stationary");
  for (std::size_t s = 0; s < stationary.size(); ++s) {
    JsonObjectReader e(stationary[s], file, fmt::format("stationary[{}]", s));
    r.stationary.push_back(static_cast<int>(e.integer_in("robot", 0, 1'000'000)));
    r.stationary_positions.push_back(read_point(e.array("position"), e.field("position")));
  }
  const auto& path = root.array("path");
  for (std::size_t k = 0; k < path.size(); ++k) {
    if (!path[k].is_array() || path[k].size() != r.moving.size()) {
      throw InputError(file, fmt::format("path[{}]", k),
                       fmt::format("{} points, one per moving robot", r.moving.size()));
    }
    std::vector<Vec2> q;
    for (std::size_t m = 0; m < path[k].size(); ++m)
      q.push_back(read_point(path[k][m], fmt::format("path[{}][{}]", k, m)));
    r.path.push_back(std::move(q));
  }
  for (int i : r.moving) {
    if (i < 0 || static_cast<std::size_t>(i) >= r.radii.size())
      throw InputError(file, "robots_moved", "indices into radii_m");
  }
  for (int j : r.stationary) {
    if (static_cast<std::size_t>(j) >= r.radii.size()) throw InputError(file, "stationary", "indices into radii_m");
  }
  TubeCertificate c;
  c.request = std::move(r);
  c.certified = root.string("verdict") == "certified";
  // A certificate without checks has an infinite minimum, which JSON writes as null.
  c.min_margin_m = root.null("min_margin_m") ? std::numeric_limits<double>::infinity() : root.number("min_margin_m");
  return c;
}

std::string recheck_certificate(const ObstacleGeometry& geometry, const std::filesystem::path& file) {
  const TubeCertificate claimed = certificate_from_json(parse_json_file(file.string()), file.string());
  const TubeCertificate recomputed = certify_tube(geometry, claimed.request);
  if (claimed.certified != recomputed.certified) {
    return fmt::format("verdict: claimed {}, recomputed {} (worst: {} robot {} other {} margin {:.6g} m)",
                       claimed.certified ? "certified" : "rejected", recomputed.certified ? "certified" : "rejected",
                       recomputed.worst.kind, recomputed.worst.robot, recomputed.worst.other,
                       recomputed.worst.margin_m);
  }
  if (std::fabs(claimed.min_margin_m - recomputed.min_margin_m) > 1e-9 * (1.0 + std::fabs(recomputed.min_margin_m))) {
    return fmt::format("min_margin_m: claimed {:.17g}, recomputed {:.17g}", claimed.min_margin_m,
                       recomputed.min_margin_m);
  }
  return {};
}

}  // namespace certnav
