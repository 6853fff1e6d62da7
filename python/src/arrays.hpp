#pragma once
// NumPy arrays to and from certnav's values: (n, 2) arrays of points, (n,) arrays of numbers. A wrong
// shape is a ValueError naming the argument.

#include "certnav/certificates/tube_certificate.hpp"
#include "certnav/lib/scene.hpp"
#include "certnav/lib/types.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

namespace certnav::python {

/// \brief An (n,) float array filled element by element.
class Column {
 public:
  explicit Column(std::size_t n) : array_(static_cast<pybind11::ssize_t>(n)) {}
  void set(std::size_t k, double value) { array_.mutable_at(static_cast<pybind11::ssize_t>(k)) = value; }
  [[nodiscard]] pybind11::array_t<double> array() const { return array_; }
  static pybind11::array_t<double> of(const std::vector<double>& values);

 private:
  pybind11::array_t<double> array_;
};

/// \brief Points of an (n, 2) array (a single (2,) point counts as n = 1).
std::vector<Vec2> points_from(const pybind11::array_t<double>& array, const std::string& name);
/// \brief Numbers of an (n,) array; `expected` > 0 also fixes n.
std::vector<double> values_from(const pybind11::array_t<double>& array, const std::string& name,
                                std::size_t expected = 0);

pybind11::array_t<double> point_array(const std::vector<Vec2>& points);  ///< (n, 2)
pybind11::array_t<double> robot_points(const Scene& scene, Vec2 RobotSpec::*which);
pybind11::array_t<double> box_array(const Box& box);                            ///< [[min x, min y], [max x, max y]]
pybind11::array_t<double> segment_array(const std::vector<Segment>& segments);  ///< (m, 4)
pybind11::array_t<double> disc_centers(const std::vector<Disc>& discs);
pybind11::array_t<double> disc_radii(const std::vector<Disc>& discs);
pybind11::dict margin_dict(const MarginWitness& margin);

}  // namespace certnav::python
