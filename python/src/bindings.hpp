#pragma once
// The Python module `certnav` (pybind11): the pieces of certnav a notebook or a test harness wants,
// each a thin wrapper of the C++ API it names, so Python and the command line compute the same numbers.
// Bound in three rooms: geometry (scenes, maps, exact clearance, disc covers, tube certificates),
// runs (simulate, check, traces). JSON values cross as Python dicts (through json.loads).

#include <pybind11/pybind11.h>
#include <nlohmann/json.hpp>

namespace certnav::python {

/// \brief A JSON value as the equal Python value (dict, list, str, float, int, bool, None).
pybind11::object to_python(const nlohmann::json& value);

void bind_errors(pybind11::module_& m);
void bind_geometry(pybind11::module_& m);
void bind_runs(pybind11::module_& m);

}  // namespace certnav::python
