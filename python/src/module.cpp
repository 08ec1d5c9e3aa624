// The Python module `thrustspace._thrustspace` (python/README.md): the libraries, not the CLI.

#include <exception>

#include "geom/input_error.h"
#include "python/src/bindings.h"

namespace thrustspace::python {

geom::Space space_argument(const std::string& text, const std::string& where) {
  return geom::parse_space(text, where);
}

std::string describe(const py::handle& value) { return py::repr(value).cast<std::string>(); }

std::vector<std::string> ids_of(const geom::Layout& layout, const std::vector<int>& indices) {
  std::vector<std::string> out;
  out.reserve(indices.size());
  for (int i : indices) out.push_back(layout.thrusters.at(static_cast<std::size_t>(i)).id);
  return out;
}

std::vector<int> thruster_argument(const geom::Layout& layout, const py::handle& value,
                                   const std::string& where) {
  if (value.is_none()) return {};
  // "function(parameter)": the function is the source, the parameter and item the field.
  const std::size_t open = where.find('(');
  const std::string function = open == std::string::npos ? where : where.substr(0, open);
  const std::string parameter =
      open == std::string::npos ? std::string() : where.substr(open + 1, where.size() - open - 2);
  if (py::isinstance<py::str>(value)) {
    return geom::thruster_indices(layout, value.cast<std::string>(), where);
  }
  const char* expected =
      "None, an id list \"1,8\", a sequence of ids (str) or of 0-based indices (int)";
  if (!py::isinstance<py::sequence>(value) && !py::isinstance<py::array>(value)) {
    throw geom::InputError(function, parameter, expected, describe(value));
  }
  const auto index_in_range = [&](long long i, const std::string& field) {
    if (i < 0 || i >= layout.size()) {
      throw geom::InputError(function, field,
                             "a thruster index in [0, " + std::to_string(layout.size()) + ")",
                             std::to_string(i));
    }
    return static_cast<int>(i);
  };
  std::vector<int> out;
  std::vector<bool> seen(static_cast<std::size_t>(layout.size()), false);
  int k = 0;
  for (const py::handle item : value) {
    const std::string field = parameter + "[" + std::to_string(k++) + "]";
    int index = -1;
    if (py::isinstance<py::str>(item)) {
      const std::string id = item.cast<std::string>();
      index = layout.index_of(id);
      if (index < 0)
        throw geom::InputError(function, field, "a thruster id of the layout", "\"" + id + "\"");
    } else if (!py::isinstance<py::bool_>(item) &&
               py::hasattr(item, "__index__")) {  // int, numpy integers
      const py::object i = py::reinterpret_steal<py::object>(PyNumber_Index(item.ptr()));
      if (!i) throw py::error_already_set();
      index = index_in_range(i.cast<long long>(), field);
    } else {
      throw geom::InputError(function, field, "a thruster id (str) or index (int)", describe(item));
    }
    if (seen[static_cast<std::size_t>(index)]) {
      throw geom::InputError(
          function, field, "each thruster once",
          "thruster \"" + layout.thrusters[static_cast<std::size_t>(index)].id + "\" again");
    }
    seen[static_cast<std::size_t>(index)] = true;
    out.push_back(index);
  }
  return out;
}

namespace {

// Any array-like as a float64 array; InputError naming `where` when numpy cannot convert it.
py::array_t<double> float_array(const py::handle& value, const std::string& where) {
  if (value.is_none()) throw geom::InputError(where, "", "numbers", "None");
  try {
    py::array_t<double> array =
        py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
    if (!array) throw py::error_already_set();
    return array;
  } catch (const py::error_already_set&) {
    throw geom::InputError(where, "", "numbers (an array or a sequence)", describe(value));
  }
}

std::string shape_text(const py::array& array) {
  std::string out = "shape (";
  for (py::ssize_t d = 0; d < array.ndim(); ++d) {
    out += (d ? ", " : "") + std::to_string(array.shape(d));
  }
  return out + (array.ndim() == 1 ? ",)" : ")");
}

}  // namespace

Eigen::VectorXd vector_argument(const py::handle& value, int n, const std::string& where) {
  if (py::isinstance<py::float_>(value) ||
      (py::isinstance<py::int_>(value) && !py::isinstance<py::bool_>(value))) {
    return Eigen::VectorXd::Constant(n, value.cast<double>());
  }
  const py::array_t<double> array = float_array(value, where);
  if (array.ndim() != 1 || array.shape(0) != n) {
    throw geom::InputError(
        where, "",
        "a number or " + std::to_string(n) + " numbers (shape (" + std::to_string(n) + ",))",
        shape_text(array));
  }
  return Eigen::Map<const Eigen::VectorXd>(array.data(), n);
}

Eigen::MatrixXd matrix_argument(const py::handle& value, int rows, int cols,
                                const std::string& where) {
  const py::array_t<double> array = float_array(value, where);
  if (array.ndim() != 2 || array.shape(0) != rows || (cols >= 0 && array.shape(1) != cols)) {
    throw geom::InputError(where, "",
                           "an array of shape (" + std::to_string(rows) + ", " +
                               (cols >= 0 ? std::to_string(cols) : std::string("n")) + ")",
                           shape_text(array));
  }
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  return Eigen::Map<const RowMajor>(array.data(), array.shape(0), array.shape(1));
}

}  // namespace thrustspace::python

PYBIND11_MODULE(_thrustspace, m) {
  namespace py = pybind11;
  using namespace thrustspace;
  m.doc() =
      "Thrustspace: exact attainable sets, failure audits, reliability, control allocation and "
      "closed-loop simulation of spacecraft thruster layouts (the C++ libraries; see "
      "python/README.md).";
  m.attr("__version__") = THRUSTSPACE_VERSION;

  // Bad input: the C++ InputError as thrustspace.InputError (a ValueError) with the same message
  // and its parts as attributes.
  static py::exception<geom::InputError> input_error(m, "InputError", PyExc_ValueError);
  input_error.doc() =
      "Bad input: a file, field or value that does not meet its contract. str(e) reads "
      "'SOURCE: FIELD: expected EXPECTED, found FOUND'; the parts are e.source, e.field, "
      "e.expected and e.found.";
  py::register_exception_translator([](std::exception_ptr pointer) {
    try {
      if (pointer) std::rethrow_exception(pointer);
    } catch (const geom::InputError& error) {
      py::object instance = py::reinterpret_borrow<py::object>(input_error)(py::str(error.what()));
      instance.attr("source") = error.source();
      instance.attr("field") = error.field();
      instance.attr("expected") = error.expected();
      instance.attr("found") = error.found();
      PyErr_SetObject(input_error.ptr(), instance.ptr());
    }
  });

  python::bind_layout(m);
  python::bind_geometry(m);
  python::bind_allocation(m);
  python::bind_simulation(m);
}
