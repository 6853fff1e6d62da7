#include "bindings.hpp"

#include "certnav/lib/input_error.hpp"
#include "certnav/lib/parameters.hpp"
#include "certnav/version.hpp"

namespace py = pybind11;

namespace certnav::python {

py::object to_python(const nlohmann::json& value) {
  // (never destroyed: a static py::object would be released after the interpreter has finalized)
  static const auto* loads = new py::object(py::module_::import("json").attr("loads"));
  return (*loads)(value.dump());
}

void bind_errors(py::module_& m) {
  // certnav.InputError(ValueError): the command line's exit-code-2 error, its message naming the file,
  // the field and what was expected; also as the attributes file, field and expected.
  // (never destroyed, like `loads` above)
  static const auto* input_error_type = new py::exception<InputError>(m, "InputError", PyExc_ValueError);
  input_error_type->attr("__doc__") =
      "Bad input (the command line's exit code 2), a ValueError: the message reads 'FILE: FIELD: expected "
      "EXPECTED[, got GOT]', and file, field and expected are also attributes. A bad argument of a call names "
      "the file '(request)' and the argument as the field.";
  py::register_exception_translator([](std::exception_ptr thrown) {
    const py::exception<InputError>& input_error = *input_error_type;
    try {
      if (thrown) std::rethrow_exception(thrown);
    } catch (const InputError& e) {
      py::object error = py::reinterpret_borrow<py::object>(input_error)(e.what());  // an instance, to carry the fields
      error.attr("file") = e.file();
      error.attr("field") = e.field();
      error.attr("expected") = e.expected();
      PyErr_SetObject(input_error.ptr(), error.ptr());
    }
  });
}

}  // namespace certnav::python

PYBIND11_MODULE(_certnav, m) {
  m.doc() = "certnav: certified multi-robot navigation (the C++ library's Python binding)";
  m.attr("__version__") = certnav::kVersion;
  m.attr("_parameter_defaults") = certnav::kParameterDefaults;  // (load_scene's editions: 1 to this)
  m.attr("_source_scenes_dir") = CERTNAV_DEFAULT_SCENES_DIR;  // (the package's scenes_dir() prefers an installed copy)
  certnav::python::bind_errors(m);
  certnav::python::bind_geometry(m);
  certnav::python::bind_runs(m);
}
