#include "arrays.hpp"

namespace py = pybind11;

namespace certnav::python {

py::array_t<double> Column::of(const std::vector<double>& values) {
  Column c(values.size());
  for (std::size_t k = 0; k < values.size(); ++k) c.set(k, values[k]);
  return c.array();
}

std::vector<Vec2> points_from(const py::array_t<double>& array, const std::string& name) {
  const auto a = array.unchecked();
  if (a.ndim() == 1 && a.shape(0) == 2) return {Vec2(a(0), a(1))};
  if (a.ndim() != 2 || a.shape(1) != 2) throw py::value_error(name + ": expected an array of shape (n, 2)");
  std::vector<Vec2> points;
  points.reserve(static_cast<std::size_t>(a.shape(0)));
  for (py::ssize_t k = 0; k < a.shape(0); ++k) points.emplace_back(a(k, 0), a(k, 1));
  return points;
}

std::vector<double> values_from(const py::array_t<double>& array, const std::string& name, std::size_t expected) {
  const auto a = array.unchecked();
  if (a.ndim() != 1 || (expected > 0 && static_cast<std::size_t>(a.shape(0)) != expected)) {
    throw py::value_error(name + ": expected an array of shape (" + (expected > 0 ? std::to_string(expected) : "n") +
                          ",)");
  }
  std::vector<double> values(static_cast<std::size_t>(a.shape(0)));
  for (py::ssize_t k = 0; k < a.shape(0); ++k) values[static_cast<std::size_t>(k)] = a(k);
  return values;
}

py::array_t<double> point_array(const std::vector<Vec2>& points) {
  py::array_t<double> out({static_cast<py::ssize_t>(points.size()), py::ssize_t{2}});
  auto o = out.mutable_unchecked<2>();
  for (std::size_t k = 0; k < points.size(); ++k) {
    o(static_cast<py::ssize_t>(k), 0) = points[k].x();
    o(static_cast<py::ssize_t>(k), 1) = points[k].y();
  }
  return out;
}

py::array_t<double> robot_points(const Scene& scene, Vec2 RobotSpec::*which) {
  std::vector<Vec2> points;
  for (const RobotSpec& r : scene.robots) points.push_back(r.*which);
  return point_array(points);
}

py::array_t<double> box_array(const Box& box) { return point_array({box.min, box.max}); }

py::array_t<double> segment_array(const std::vector<Segment>& segments) {
  py::array_t<double> out({static_cast<py::ssize_t>(segments.size()), py::ssize_t{4}});
  auto o = out.mutable_unchecked<2>();
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const auto row = static_cast<py::ssize_t>(k);
    o(row, 0) = segments[k].a.x();
    o(row, 1) = segments[k].a.y();
    o(row, 2) = segments[k].b.x();
    o(row, 3) = segments[k].b.y();
  }
  return out;
}

py::array_t<double> disc_centers(const std::vector<Disc>& discs) {
  std::vector<Vec2> centers;
  for (const Disc& d : discs) centers.push_back(d.center);
  return point_array(centers);
}

py::array_t<double> disc_radii(const std::vector<Disc>& discs) {
  Column r(discs.size());
  for (std::size_t k = 0; k < discs.size(); ++k) r.set(k, discs[k].radius_m);
  return r.array();
}

py::dict margin_dict(const MarginWitness& margin) {
  py::dict d;
  d["margin_m"] = margin.margin_m;
  d["kind"] = margin.kind;
  d["robot"] = margin.robot;
  d["other"] = margin.other;
  d["holds"] = margin.holds;
  return d;
}

}  // namespace certnav::python
