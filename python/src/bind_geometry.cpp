// Scenes, ROS maps, worlds with their exact obstacle geometry, certified disc covers and exact tube
// certificates (lib/ and certificates/), with points, discs and bounds as NumPy arrays.
#include "arrays.hpp"
#include "bindings.hpp"

#include "certnav/certificates/tube_certificate.hpp"
#include "certnav/lib/disc_cover.hpp"
#include "certnav/lib/input_error.hpp"
#include "certnav/lib/prepared_scene.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/lib/world.hpp"

#include <pybind11/stl.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

namespace py = pybind11;

namespace certnav::python {

namespace {

// "str 'scenes/scene1.json'": what a wrong argument was, for its TypeError.
std::string described(const py::handle& value) {
  return py::str(value.get_type().attr("__name__")).cast<std::string>() + " " + py::repr(value).cast<std::string>();
}

// A Scene argument: anything else (a path too, the common slip) is a TypeError naming the argument, not
// pybind11's "incompatible constructor arguments".
Scene scene_argument(const py::handle& value, const char* name) {
  if (!py::isinstance<Scene>(value)) {
    throw py::type_error(std::string(name) + ": expected a certnav.Scene (certnav.load_scene(path) reads one), got " +
                         described(value));
  }
  return value.cast<Scene>();
}

// Scene.keep_first_robots(n): n a whole number (numpy's too), the count's range as keep_first_robots checks
// it, named as the Python argument rather than the command line's --robots.
void keep_first_robots_from_python(Scene& scene, const py::object& n) {
  if (py::isinstance<py::bool_>(n) || PyIndex_Check(n.ptr()) == 0) {
    throw py::type_error("n: expected a whole number of robots, got " + described(n));
  }
  const auto count = py::reinterpret_steal<py::int_>(PyNumber_Index(n.ptr())).cast<long long>();
  try {
    keep_first_robots(scene, count < 0 ? 0 : static_cast<std::size_t>(count));
  } catch (const InputError& e) {
    throw InputError(e.file(), "n", e.expected(), std::to_string(count));
  }
}

// The __repr__ of each bound class: what a person checks first (name, robots, workspace, counts, verdict), in
// Python's <...> form for what the repr cannot rebuild; numbers to 6 significant digits.
std::string number(double value) {
  std::array<char, 32> text{};
  std::snprintf(text.data(), text.size(), "%.6g", value);
  return text.data();
}

std::string box_text(const Box& box) {
  return "[" + number(box.min.x()) + ", " + number(box.min.y()) + "] to [" + number(box.max.x()) + ", " +
         number(box.max.y()) + "] m";
}

std::string quoted(const std::string& text) { return py::repr(py::str(text)).cast<std::string>(); }

std::string counted(std::size_t n, const std::string& one, const std::string& many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

std::string scene_repr(const Scene& s) {
  std::string out = "<certnav.Scene " + quoted(s.name) + ": " + counted(s.robots.size(), "robot", "robots");
  if (s.workspace) out += ", workspace " + box_text(*s.workspace);
  if (s.map)
    out += ", ROS map " + quoted(s.map->yaml_path) + (s.map->crop ? " cropped to " + box_text(*s.map->crop) : "");
  if (!s.polygons.empty()) out += ", " + counted(s.polygons.size(), "polygon", "polygons");
  if (!s.circles.empty()) out += ", " + counted(s.circles.size(), "circle", "circles");
  if (!s.file.empty()) out += ", from " + quoted(s.file);
  return out + ">";
}

std::string world_repr(const World& w) {
  std::string out = "<certnav.World: workspace " + box_text(w.workspace) + ", " +
                    counted(w.geometry.segments().size(), "boundary segment", "boundary segments");
  if (w.map_header) {
    out += ", ROS map " + quoted(w.map_header->yaml_file) + " at " + number(w.map_header->resolution_m) + " m/cell";
  }
  if (!w.warnings.empty()) out += ", " + counted(w.warnings.size(), "warning", "warnings");
  return out + ">";
}

std::string cover_repr(const DiscCover& c) {
  return "<certnav.DiscCover: " + counted(c.discs.size(), "disc", "discs") + " (" +
         counted(c.exact_circle_count, "exact circle", "exact circles") + "), epsilon " + number(c.epsilon_m) + " m>";
}

std::string cover_certificate_repr(const CoverCertificate& c) {
  if (!c.coverage_certified) {
    std::string out = "<certnav.CoverCertificate: NOT certified";
    if (c.failure) {
      out += " (segment " + std::to_string(c.failure->segment) + ", piece " + std::to_string(c.failure->piece) +
             ", disc " + std::to_string(c.failure->disc) + ": " + c.failure->reason + ")";
    }
    return out + ">";
  }
  return "<certnav.CoverCertificate: certified, Hausdorff error <= " + number(c.hausdorff_bound_m) + " m (disc " +
         std::to_string(c.worst_disc) + "), " + std::to_string(c.pieces_checked) + " pieces checked>";
}

std::string tube_repr(const TubeCertificate& c) {
  std::string out = std::string("<certnav.TubeCertificate: ") + (c.certified ? "certified" : "REJECTED") + ", " +
                    counted(c.segments.size(), "segment", "segments") + ", " +
                    counted(c.request.moving.size(), "robot", "robots") + " moving, min margin " +
                    number(c.min_margin_m) + " m";
  if (!c.worst.kind.empty()) {
    out +=
        " (" + c.worst.kind + ", robot " + std::to_string(c.worst.robot) +
        (c.worst.other >= 0 ? (c.worst.kind == "obstacle" ? ", segment " : ", other ") + std::to_string(c.worst.other)
                            : "") +
        ")";
  }
  return out + ">";
}

// dist(p, O) of each point as rigorous enclosures: (lower, upper), each of shape (n,).
py::tuple point_distances(const World& world, const py::array_t<double>& points) {
  const std::vector<Vec2> p = points_from(points, "points");
  Column lower(p.size()), upper(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    const DistanceBound d = world.geometry.distance(p[k]);
    lower.set(k, d.lower_m);
    upper.set(k, d.upper_m);
  }
  return py::make_tuple(lower.array(), upper.array());
}

// dist(c_k, O) − r_k of each disc (negative: it overlaps O), as (lower, upper).
py::tuple disc_clearances(const World& world, const py::array_t<double>& centers, const py::array_t<double>& radii) {
  const std::vector<Vec2> c = points_from(centers, "centers");
  const std::vector<double> r = values_from(radii, "radii", c.size());
  Column lower(c.size()), upper(c.size());
  for (std::size_t k = 0; k < c.size(); ++k) {
    const DistanceBound d = world.geometry.disc_clearance({c[k], r[k]});
    lower.set(k, d.lower_m);
    upper.set(k, d.upper_m);
  }
  return py::make_tuple(lower.array(), upper.array());
}

// certify_tube with the path as a (waypoints, |S|, 2) array and the defaults of the command line's escapes.
TubeCertificate certify_tube_from_python(const World& world, const std::vector<int>& moving,
                                         const py::array_t<double>& path, const py::array_t<double>& radii,
                                         double rho_m, std::optional<double> tau_m, const std::vector<int>& stationary,
                                         std::optional<py::array_t<double>> stationary_positions,
                                         std::optional<py::array_t<double>> workspace) {
  EscapeRequest request;
  request.radii = values_from(radii, "radii");
  // (certify_tube indexes the radii by robot: an index outside them is refused here, not read)
  for (const auto& [robots, name] : {std::pair{&moving, "moving"}, std::pair{&stationary, "stationary"}}) {
    for (const int i : *robots) {
      if (i < 0 || static_cast<std::size_t>(i) >= request.radii.size()) {
        throw py::value_error(std::string(name) + ": expected indices into radii (0 <= i < " +
                              std::to_string(request.radii.size()) + "), got " + std::to_string(i));
      }
    }
  }
  request.moving = moving;
  const auto p = path.unchecked();
  if (p.ndim() != 3 || p.shape(1) != static_cast<py::ssize_t>(moving.size()) || p.shape(2) != 2) {
    throw py::value_error("path: expected an array of shape (waypoints, len(moving), 2)");
  }
  for (py::ssize_t k = 0; k < p.shape(0); ++k) {
    std::vector<Vec2> waypoint;
    for (py::ssize_t i = 0; i < p.shape(1); ++i) waypoint.emplace_back(p(k, i, 0), p(k, i, 1));
    request.path.push_back(std::move(waypoint));
  }
  request.stationary = stationary;
  if (stationary_positions) request.stationary_positions = points_from(*stationary_positions, "stationary_positions");
  if (request.stationary_positions.size() != stationary.size()) {
    throw py::value_error("stationary_positions: expected one (x, y) per stationary robot");
  }
  request.rho_m = rho_m;
  request.tau_m = tau_m.value_or(std::sqrt(2.0) * rho_m);
  request.workspace = world.workspace;
  if (workspace) {
    const std::vector<Vec2> corners = points_from(*workspace, "workspace");
    if (corners.size() != 2) throw py::value_error("workspace: expected [[min x, min y], [max x, max y]]");
    request.workspace = {corners[0], corners[1]};
  }
  return certify_tube(world.geometry, request);
}

void bind_scene(py::module_& m) {
  py::class_<Scene>(m, "Scene", "A scene (docs/scene-format.md): workspace, obstacles or a ROS map, robots, parameters")
      .def_readonly("name", &Scene::name, "The scene's name (summary.json's scene)")
      .def_readonly("file", &Scene::file, "The file it was read from (for a map: its .yaml)")
      .def_property_readonly(
          "robot_count", [](const Scene& s) { return s.robots.size(); }, "How many robots it has")
      .def_property_readonly(
          "radii",
          [](const Scene& s) {
            Column r(s.robots.size());
            for (std::size_t i = 0; i < s.robots.size(); ++i) r.set(i, s.robots[i].radius_m);
            return r.array();
          },
          "(robots,): each robot's radius [m]")
      .def_property_readonly(
          "starts", [](const Scene& s) { return robot_points(s, &RobotSpec::start); },
          "(robots, 2): each robot's start [m]")
      .def_property_readonly(
          "goals", [](const Scene& s) { return robot_points(s, &RobotSpec::goal); },
          "(robots, 2): each robot's goal [m]")
      .def("keep_first_robots", &keep_first_robots_from_python, py::arg("n"),
           "Keeps the first n robots (the command line's --robots N)")
      .def(
          "to_json", [](const Scene& s) { return to_python(scene_to_json(s, NeutralValues::kWritten)); },
          "Every value explicit, also those at their neutral value (a scene file to read again as input)")
      .def("__repr__", &scene_repr);
  m.def(
      "load_scene", &load_scene, py::arg("path"), py::arg("parameter_defaults") = kParameterDefaults,
      "Reads and checks a scene file (InputError naming the field); absent parameters take the defaults of that "
      "edition (3: integrator.rtol 1e-9, k_goal 0.3, goal pull bounded at 0.5 m/s; 2: the paper's gains; 1: also rtol "
      "1e-8, as runs before editions were made)");
  m.def("scene_from_map", &scene_from_ros_map, py::arg("yaml"),
        "A scene that is just a ROS map_server map: no robots, no crop");
}

void bind_world(py::module_& m) {
  py::class_<World, std::shared_ptr<World>>(m, "World",
                                            "A scene made concrete: its map imported, exact obstacles, robots checked")
      .def(py::init([](const py::object& scene) {
             return std::make_shared<World>(build_world(scene_argument(scene, "scene")));
           }),
           py::arg("scene"))
      .def_property_readonly(
          "workspace", [](const World& w) { return box_array(w.workspace); },
          "[[min x, min y], [max x, max y]] [m]: the scene's workspace, or a map's crop window")
      .def_property_readonly(
          "warnings", [](const World& w) { return w.warnings; },
          "What the map import read but did not apply, one line each (also Python warnings in simulate)")
      .def_property_readonly(
          "segments", [](const World& w) { return segment_array(w.geometry.segments()); },
          "(m, 4): every exact boundary segment a→b as ax, ay, bx, by, the obstacle on its left")
      .def(
          "contains",
          [](const World& w, double x, double y) {
            return w.geometry.contains({x, y});
          },
          py::arg("x"), py::arg("y"), "Exact: is (x, y) in the closed obstacle set?")
      .def("distance", &point_distances, py::arg("points"),
           "dist(p, O) of (n, 2) points: (lower, upper) enclosures, exact arithmetic")
      .def("disc_clearance", &disc_clearances, py::arg("centers"), py::arg("radii"),
           "dist(c, O) - r of (n, 2) centres and (n,) radii: (lower, upper) enclosures")
      .def("__repr__", &world_repr);
}

void bind_cover(py::module_& m) {
  py::class_<DiscCover>(m, "DiscCover", "Discs covering the obstacle boundary (DESIGN 1.5): the scene's circles first")
      .def_readonly("epsilon_m", &DiscCover::epsilon_m, "The error the discs were placed for [m]")
      .def_readonly("exact_circle_count", &DiscCover::exact_circle_count,
                    "How many leading discs are the scene's circular obstacles themselves")
      .def_property_readonly(
          "centers", [](const DiscCover& c) { return disc_centers(c.discs); }, "(discs, 2): the centres [m]")
      .def_property_readonly(
          "radii", [](const DiscCover& c) { return disc_radii(c.discs); }, "(discs,): the radii [m]")
      .def(
          "__len__", [](const DiscCover& c) { return c.discs.size(); }, "The number of discs")
      .def("__repr__", &cover_repr);
  py::class_<CoverCertificate>(m, "CoverCertificate",
                               "Exact proof of coverage and a rigorous bound of the Hausdorff error")
      .def_readonly("certified", &CoverCertificate::coverage_certified,
                    "Whether every piece of every boundary segment is proven inside its disc")
      .def_readonly("hausdorff_bound_m", &CoverCertificate::hausdorff_bound_m,
                    "Rigorous upper bound of the one-sided Hausdorff error sup dist(p, O) over the discs [m]")
      .def_readonly("worst_disc", &CoverCertificate::worst_disc, "The disc attaining that bound")
      .def_readonly("pieces_checked", &CoverCertificate::pieces_checked, "Boundary pieces proven covered")
      .def_readonly("subdivided_discs", &CoverCertificate::subdivided_discs,
                    "Discs whose bound needed the subdivision proof")
      .def_property_readonly(
          "disc_bounds", [](const CoverCertificate& c) { return Column::of(c.disc_bound_m); },
          "(discs,): each disc's rigorous bound of sup dist(p, O) [m]")
      .def_property_readonly(
          "failure",
          [](const CoverCertificate& c) -> py::object {
            if (!c.failure) return py::none();
            py::dict f;
            f["segment"] = c.failure->segment;
            f["piece"] = c.failure->piece;
            f["disc"] = c.failure->disc;
            f["reason"] = c.failure->reason;
            return f;
          },
          "None when certified, else the first failed claim: {segment, piece, disc, reason}")
      .def("__repr__", &cover_certificate_repr);
  m.def(
      "build_cover",
      [](const World& world, double epsilon_m, double max_depth_m, bool wide_discs) {
        return build_disc_cover(world.geometry, {epsilon_m, max_depth_m, wide_discs});
      },
      py::arg("world"), py::arg("epsilon_m") = 0.05, py::arg("max_depth_m") = 1.0, py::arg("wide_discs") = true,
      "Places discs covering every boundary segment with error <= epsilon (certify with certify_cover)");
  m.def(
      "certify_cover",
      [](const World& world, const DiscCover& cover) { return certify_disc_cover(world.geometry, cover); },
      py::arg("world"), py::arg("cover"),
      "Proves coverage and bounds the error with exact arithmetic, independently of the placement");
}

void bind_prepared(py::module_& m) {
  py::class_<PreparedScene, std::shared_ptr<PreparedScene>>(
      m, "PreparedScene", "A scene ready to run: world, certified cover (the scene's approx parameters)")
      .def(py::init([](const py::object& scene) {
             return std::make_shared<PreparedScene>(prepare_scene(scene_argument(scene, "scene")));
           }),
           py::arg("scene"))
      .def_readonly("scene", &PreparedScene::scene, "The scene")
      .def_property_readonly(
          "world", [](const std::shared_ptr<PreparedScene>& p) { return std::shared_ptr<World>(p, &p->world); },
          "Its World (exact obstacles)")
      .def_readonly("cover", &PreparedScene::cover, "Its disc cover, built with the scene's approx parameters")
      .def_readonly("cover_certificate", &PreparedScene::cover_certificate, "The cover's certificate")
      .def(
          "funnel",
          [](const PreparedScene& p) {
            const Funnel f = choose_funnel(p.scene, p.cover);
            py::dict d;
            d["tau_m"] = f.tau_m;
            d["rho_m"] = f.rho_m;
            return d;
          },
          "MinClearance tau and the funnel half-width rho = tau/sqrt(2) (DESIGN 1.4)")
      .def("__repr__", [](const PreparedScene& p) {
        return "<certnav.PreparedScene " + quoted(p.scene.name) + ": " +
               counted(p.scene.robots.size(), "robot", "robots") + ", cover of " +
               counted(p.cover.discs.size(), "disc", "discs") +
               (p.cover_certificate.coverage_certified
                    ? ", certified, Hausdorff error <= " + number(p.cover_certificate.hausdorff_bound_m) + " m>"
                    : ", NOT certified>");
      });
}

void bind_tube(py::module_& m) {
  py::class_<TubeCertificate>(m, "TubeCertificate", "Exact tube certificate of an escape path (DESIGN 1.4)")
      .def_readonly("certified", &TubeCertificate::certified,
                    "Whether every segment's every margin is positive, exactly")
      .def_readonly("min_margin_m", &TubeCertificate::min_margin_m,
                    "Rigorous lower bound of the smallest margin (distance - requirement) over the path [m]")
      .def_property_readonly(
          "worst", [](const TubeCertificate& c) { return margin_dict(c.worst); },
          "The margin attaining it: {margin_m, kind (obstacle, stationary_robot, moving_robot, workspace), robot, "
          "other (the other robot or the obstacle segment), holds}")
      .def_property_readonly(
          "segment_count", [](const TubeCertificate& c) { return c.segments.size(); }, "The path's segments")
      .def(
          "to_json", [](const TubeCertificate& c) { return to_python(certificate_to_json(c)); },
          "The certificate file's content")
      .def("__repr__", &tube_repr);
  m.def("certify_tube", &certify_tube_from_python, py::arg("world"), py::arg("moving"), py::arg("path"),
        py::arg("radii"), py::arg("rho_m"), py::arg("tau_m") = py::none(), py::arg("stationary") = std::vector<int>{},
        py::arg("stationary_positions") = py::none(), py::arg("workspace") = py::none(),
        "Certifies a joint polygonal path: path has shape (waypoints, len(moving), 2); radii is every robot's, by "
        "robot index; "
        "tau_m defaults to sqrt(2) rho_m, workspace to the world's");
}

}  // namespace

void bind_geometry(py::module_& m) {
  bind_scene(m);
  bind_world(m);
  bind_cover(m);
  bind_prepared(m);
  bind_tube(m);
}

}  // namespace certnav::python
