#pragma once

// Shared by the translation units of the Python module (python/README.md). Not installed.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geom/effectiveness.h"
#include "geom/layout.h"

namespace thrustspace::python {

namespace py = pybind11;

// Layouts are immutable (no binding changes one) and shared between the Python objects that came
// from them.
using LayoutPtr = std::shared_ptr<geom::Layout>;

void bind_layout(py::module_& m);
void bind_geometry(py::module_& m);
void bind_allocation(py::module_& m);
void bind_simulation(py::module_& m);

// "torque", "force" or "wrench"; InputError naming `where` (e.g. "attainable_set(space)").
geom::Space space_argument(const std::string& text, const std::string& where);

// Thruster indices from a Python value: None (none), a comma-separated id list ("1,8"), a sequence
// of ids (str) or of 0-based indices (int). InputError naming `where` for an unknown id, an index
// out of range, a repeated thruster or another type.
std::vector<int> thruster_argument(const geom::Layout& layout, const py::handle& value,
                                   const std::string& where);

// A 1-D float64 array of length n from a scalar (repeated) or a sequence / array; InputError naming
// `where` otherwise.
Eigen::VectorXd vector_argument(const py::handle& value, int n, const std::string& where);

// An (rows, cols) float64 matrix from a nested sequence or array of exactly that shape (cols < 0:
// any); InputError naming `where` otherwise.
Eigen::MatrixXd matrix_argument(const py::handle& value, int rows, int cols,
                                const std::string& where);

// The ids of the thrusters at these indices.
std::vector<std::string> ids_of(const geom::Layout& layout, const std::vector<int>& indices);

// A Python object's repr, for messages.
std::string describe(const py::handle& value);

}  // namespace thrustspace::python
