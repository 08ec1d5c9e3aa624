// Layouts: loading, building from arrays, and the effectiveness matrices as numpy arrays.

#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <vector>

#include "geom/formats.h"
#include "geom/input_error.h"
#include "geom/layout_json.h"
#include "python/src/bindings.h"

namespace thrustspace::python {

namespace {

using nlohmann::json;

void require_finite(const Eigen::MatrixXd& values, const std::string& where, bool row_index) {
  for (Eigen::Index r = 0; r < values.rows(); ++r) {
    for (Eigen::Index c = 0; c < values.cols(); ++c) {
      if (std::isfinite(values(r, c))) continue;
      const std::string at = values.cols() == 1 ? "[" + std::to_string(r) + "]"
                             : row_index ? "[" + std::to_string(r) + ", " + std::to_string(c) + "]"
                                         : "[" + std::to_string(r) + ", " + std::to_string(c) + "]";
      throw geom::InputError(where, where + at, "a finite number",
                             geom::format_number(values(r, c)));
    }
  }
}

json row_json(const Eigen::MatrixXd& m, Eigen::Index r) {
  json out = json::array();
  for (Eigen::Index c = 0; c < m.cols(); ++c) out.push_back(m(r, c));
  return out;
}

json column_json(const Eigen::MatrixXd& m, Eigen::Index c) {
  json out = json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) out.push_back(m(r, c));
  return out;
}

// A Python dict (or None) as JSON, through the json module (so that any JSON-able value works).
json dict_json(const py::handle& value, const std::string& where) {
  if (value.is_none()) return json();
  if (!py::isinstance<py::dict>(value))
    throw geom::InputError(where, "", "a dict (as in a layout file) or None", describe(value));
  const std::string text = py::module_::import("json").attr("dumps")(value).cast<std::string>();
  return json::parse(text);
}

// The loader's JSON paths renamed to the factory's parameters, e.g. thrusters[3].max_thrust_N ->
// max_thrust[3]; `columns` names the torque matrix (from_torque_columns).
std::string parameter_field(const std::string& field, bool columns) {
  static const std::regex thruster(R"(^thrusters\[(\d+)\]\.([a-z_A-Z]+)(.*)$)");
  std::smatch match;
  if (std::regex_match(field, match, thruster)) {
    const std::string i = match[1], key = match[2], rest = match[3];
    if (key == "position_m") return "positions[" + i + "]" + rest;
    if (key == "direction") return "directions[" + i + "]" + rest;
    if (key == "force_direction") return "force_directions[" + i + "]" + rest;
    if (key == "torque_arm_m") return columns ? "B[:, " + i + "]" + rest : field;
    if (key == "max_thrust_N") return (columns ? "umax[" : "max_thrust[") + i + "]";
    if (key == "min_thrust_N") return (columns ? "umin[" : "min_thrust[") + i + "]";
    if (key == "isp_s") return "isp[" + i + "]";
    if (key == "failure_rate_per_s") return "failure_rate[" + i + "]";
    if (key == "min_on_time_s") return "min_on_time[" + i + "]";
    if (key == "id") return "ids[" + i + "]";
    return field;
  }
  if (field == "center_of_mass_m") return "center_of_mass";
  if (field == "thrusters") return columns ? "B" : "positions";
  return field;
}

geom::Layout load_built(const json& document, const std::string& source, bool columns) {
  try {
    return geom::layout_from_json_text(document.dump(), source, ".");
  } catch (const geom::InputError& error) {
    if (error.source() != source) throw;
    throw geom::InputError(source, parameter_field(error.field(), columns), error.expected(),
                           error.found());
  }
}

// Per-thruster values shared by both factories.
void add_common(json& document, int n, const py::handle& ids, const py::handle& isp,
                const py::handle& failure_rate, const py::handle& min_on_time,
                const py::handle& mission, const py::handle& spacecraft,
                const std::string& source) {
  if (!ids.is_none()) {
    if (!py::isinstance<py::sequence>(ids) || py::isinstance<py::str>(ids) ||
        py::len(ids) != static_cast<std::size_t>(n)) {
      throw geom::InputError(source, "ids", std::to_string(n) + " ids (str)", describe(ids));
    }
    int k = 0;
    for (const py::handle id : ids) {
      if (!py::isinstance<py::str>(id))
        throw geom::InputError(source, "ids[" + std::to_string(k) + "]", "an id (str)",
                               describe(id));
      document["thrusters"][static_cast<std::size_t>(k++)]["id"] = id.cast<std::string>();
    }
  } else {
    for (int k = 0; k < n; ++k)
      document["thrusters"][static_cast<std::size_t>(k)]["id"] = std::to_string(k + 1);
  }
  const auto per_thruster = [&](const py::handle& value, const char* parameter, const char* key) {
    if (value.is_none()) return;
    const Eigen::VectorXd v = vector_argument(value, n, source + "(" + parameter + ")");
    require_finite(v, parameter, false);
    for (int k = 0; k < n; ++k) document["thrusters"][static_cast<std::size_t>(k)][key] = v(k);
  };
  per_thruster(isp, "isp", "isp_s");
  per_thruster(failure_rate, "failure_rate", "failure_rate_per_s");
  per_thruster(min_on_time, "min_on_time", "min_on_time_s");
  const json m = dict_json(mission, source + "(mission)");
  if (!m.is_null()) document["mission"] = m;
  const json s = dict_json(spacecraft, source + "(spacecraft)");
  if (!s.is_null()) document["spacecraft"] = s;
}

LayoutPtr from_arrays(const py::handle& positions, const py::handle& directions,
                      const py::handle& max_thrust, const py::handle& min_thrust,
                      const py::handle& ids, const py::handle& center_of_mass,
                      const py::handle& isp, const py::handle& failure_rate,
                      const std::string& name, const py::handle& mission,
                      const py::handle& spacecraft, const py::handle& min_on_time) {
  const std::string source = "Layout.from_arrays";
  const py::array_t<double> p = py::array_t<double, py::array::forcecast>::ensure(positions);
  if (!p || p.ndim() != 2) {
    throw geom::InputError(source, "positions", "an (n, 3) array of positions [m]",
                           describe(positions));
  }
  const int n = static_cast<int>(p.shape(0));
  const Eigen::MatrixXd r = matrix_argument(positions, n, 3, source + "(positions)");
  const Eigen::MatrixXd u = matrix_argument(directions, n, 3, source + "(directions)");
  const Eigen::VectorXd hi = vector_argument(max_thrust, n, source + "(max_thrust)");
  const Eigen::VectorXd lo = vector_argument(min_thrust, n, source + "(min_thrust)");
  require_finite(r, "positions", true);
  require_finite(u, "directions", true);
  require_finite(hi, "max_thrust", false);
  require_finite(lo, "min_thrust", false);
  json document = {{"format", geom::kLayoutFormat}, {"name", name}, {"thrusters", json::array()}};
  for (int k = 0; k < n; ++k) {
    document["thrusters"].push_back({{"position_m", row_json(r, k)},
                                     {"direction", row_json(u, k)},
                                     {"max_thrust_N", hi(k)},
                                     {"min_thrust_N", lo(k)}});
  }
  if (!center_of_mass.is_none()) {
    const Eigen::VectorXd c = vector_argument(center_of_mass, 3, source + "(center_of_mass)");
    require_finite(c, "center_of_mass", false);
    document["center_of_mass_m"] = {c(0), c(1), c(2)};
  }
  add_common(document, n, ids, isp, failure_rate, min_on_time, mission, spacecraft, source);
  return std::make_shared<geom::Layout>(load_built(document, source, false));
}

LayoutPtr from_torque_columns(const py::handle& columns, const py::handle& umin,
                              const py::handle& umax, const py::handle& ids,
                              const py::handle& force_directions, const py::handle& isp,
                              const py::handle& failure_rate, const std::string& name,
                              const py::handle& mission, const py::handle& spacecraft,
                              const py::handle& min_on_time) {
  const std::string source = "Layout.from_torque_columns";
  const Eigen::MatrixXd b = matrix_argument(columns, 3, -1, source + "(B)");
  const int n = static_cast<int>(b.cols());
  require_finite(b, "B", true);
  const Eigen::VectorXd hi = vector_argument(umax, n, source + "(umax)");
  const Eigen::VectorXd lo = vector_argument(umin, n, source + "(umin)");
  require_finite(hi, "umax", false);
  require_finite(lo, "umin", false);
  json document = {{"format", geom::kLayoutFormat}, {"name", name}, {"thrusters", json::array()}};
  for (int k = 0; k < n; ++k) {
    document["thrusters"].push_back(
        {{"torque_arm_m", column_json(b, k)}, {"max_thrust_N", hi(k)}, {"min_thrust_N", lo(k)}});
  }
  if (!force_directions.is_none()) {
    const Eigen::MatrixXd f =
        matrix_argument(force_directions, 3, n, source + "(force_directions)");
    require_finite(f, "force_directions", true);
    for (int k = 0; k < n; ++k)
      document["thrusters"][static_cast<std::size_t>(k)]["force_direction"] = column_json(f, k);
  }
  add_common(document, n, ids, isp, failure_rate, min_on_time, mission, spacecraft, source);
  return std::make_shared<geom::Layout>(load_built(document, source, true));
}

LayoutPtr from_json(const py::handle& value, const std::string& source,
                    const std::string& base_dir) {
  std::string text;
  if (py::isinstance<py::str>(value)) {
    text = value.cast<std::string>();
  } else if (py::isinstance<py::dict>(value)) {
    text = py::module_::import("json").attr("dumps")(value).cast<std::string>();
  } else {
    throw geom::InputError("Layout.from_json", "document", "a layout as JSON text (str) or a dict",
                           describe(value));
  }
  py::gil_scoped_release release;
  return std::make_shared<geom::Layout>(geom::layout_from_json_text(text, source, base_dir));
}

py::object optional_matrix(const geom::Layout& layout, bool positions) {
  if (positions ? !layout.is_geometric() : !layout.has_force_directions()) return py::none();
  Eigen::MatrixXd out(layout.size(), 3);
  for (int k = 0; k < layout.size(); ++k) {
    const geom::Thruster& t = layout.thrusters[static_cast<std::size_t>(k)];
    out.row(k) = (positions ? *t.r_TB_B_m : *t.u_T_B).transpose();
  }
  return py::cast(out);
}

py::dict mission_dict(const geom::Mission& m) {
  py::dict out;
  if (m.duration_s) out["duration_s"] = *m.duration_s;
  if (m.required_torque_Nm) out["required_torque_Nm"] = *m.required_torque_Nm;
  if (m.required_force_N) out["required_force_N"] = *m.required_force_N;
  if (m.target_reliability) out["target_reliability"] = *m.target_reliability;
  if (m.redundancy_level) out["redundancy_level"] = *m.redundancy_level;
  if (m.fault_tolerance) out["fault_tolerance"] = *m.fault_tolerance;
  return out;
}

}  // namespace

void bind_layout(py::module_& m) {
  py::class_<geom::Layout, std::shared_ptr<geom::Layout>> layout(m, "Layout", R"doc(
An immutable thruster layout (a `thrustspace-layout/1` file, a scene, or built from arrays).
Thrusters are in layout order; ids are strings. Matrices are numpy arrays, one column per thruster.)doc");
  layout
      .def_static("from_arrays", &from_arrays, py::arg("positions"), py::arg("directions"),
                  py::arg("max_thrust"), py::arg("min_thrust") = 0.0, py::arg("ids") = py::none(),
                  py::arg("center_of_mass") = py::none(), py::arg("isp") = py::none(),
                  py::arg("failure_rate") = py::none(), py::arg("name") = "layout",
                  py::arg("mission") = py::none(), py::arg("spacecraft") = py::none(),
                  py::arg("min_on_time") = py::none(), R"doc(
A geometric layout: positions (n, 3) [m] and force directions (n, 3) (normalised here) in the body
frame, max_thrust and min_thrust [N] (numbers or n values; min < 0 is a two-sided actuator), ids
(default "1".."n"), center_of_mass (3,) [m], isp [s], failure_rate [1/s] and min_on_time [s] (the
shortest pulse the valve gives; numbers or n values),
mission and spacecraft as dicts with the layout file's keys (e.g. {"duration_s": 400},
{"mass_kg": 150, "inertia_kgm2": [[9,0,0],[0,13,0],[0,0,13]]}). Validated as a layout file is;
InputError names the parameter (e.g. max_thrust[3]).)doc")
      .def_static("from_torque_columns", &from_torque_columns, py::arg("B"), py::arg("umin"),
                  py::arg("umax"), py::arg("ids") = py::none(),
                  py::arg("force_directions") = py::none(), py::arg("isp") = py::none(),
                  py::arg("failure_rate") = py::none(), py::arg("name") = "layout",
                  py::arg("mission") = py::none(), py::arg("spacecraft") = py::none(),
                  py::arg("min_on_time") = py::none(), R"doc(
A matrix-form layout from its torque matrix B (3, n) [N·m per N] and thrust bounds umin, umax [N]
(numbers or n values); force_directions (3, n) adds the force space; isp, failure_rate and
min_on_time as in from_arrays.)doc")
      .def_static(
          "from_json", &from_json, py::arg("document"), py::arg("source") = "<text>",
          py::arg("base_dir") = ".",
          "A layout from `thrustspace-layout/1` JSON text or a dict; `source` names it in errors.")
      .def_property_readonly("name", [](const geom::Layout& l) { return l.name; })
      .def_property_readonly("description", [](const geom::Layout& l) { return l.description; })
      .def_property_readonly(
          "source", [](const geom::Layout& l) { return l.source; }, "The file it was read from.")
      .def_property_readonly("ids", &geom::Layout::ids, "Thruster ids in layout order.")
      .def_property_readonly("size", &geom::Layout::size, "Number of thrusters.")
      .def("__len__", &geom::Layout::size)
      .def("index_of", &geom::Layout::index_of, py::arg("id"),
           "Index of the thruster with this id, or -1.")
      .def_property_readonly(
          "center_of_mass",
          [](const geom::Layout& l) { return Eigen::Vector3d(l.center_of_mass_m); }, "[m] (3,)")
      .def_property_readonly(
          "max_thrust",
          [](const geom::Layout& l) {
            Eigen::VectorXd v(l.size());
            for (int k = 0; k < l.size(); ++k)
              v(k) = l.thrusters[static_cast<std::size_t>(k)].max_thrust_N;
            return v;
          },
          "[N] (n,)")
      .def_property_readonly(
          "min_thrust",
          [](const geom::Layout& l) {
            Eigen::VectorXd v(l.size());
            for (int k = 0; k < l.size(); ++k)
              v(k) = l.thrusters[static_cast<std::size_t>(k)].min_thrust_N;
            return v;
          },
          "[N] (n,)")
      .def_property_readonly(
          "min_on_time",
          [](const geom::Layout& l) {
            std::vector<std::optional<double>> v;
            for (const geom::Thruster& t : l.thrusters) v.push_back(t.min_on_time_s);
            return v;
          },
          "[s] per thruster, None where the layout gives no minimum on-time.")
      .def_property_readonly(
          "positions", [](const geom::Layout& l) { return optional_matrix(l, true); },
          "[m] (n, 3), or None unless every thruster is geometric.")
      .def_property_readonly(
          "directions", [](const geom::Layout& l) { return optional_matrix(l, false); },
          "Unit force directions (n, 3), or None unless every thruster has one.")
      .def_property_readonly("is_geometric", &geom::Layout::is_geometric)
      .def_property_readonly("is_matrix_form", &geom::Layout::is_matrix_form)
      .def_property_readonly("has_force_directions", &geom::Layout::has_force_directions)
      .def_property_readonly("has_uncertainty", &geom::Layout::has_uncertainty)
      .def_property_readonly("has_failure_events", &geom::Layout::has_failure_events)
      .def_property_readonly(
          "mission", [](const geom::Layout& l) { return mission_dict(l.mission); },
          "The mission's values that are set (layout file keys).")
      .def_property_readonly(
          "mass", [](const geom::Layout& l) { return l.spacecraft.mass_kg; }, "[kg] or None")
      .def_property_readonly(
          "inertia", [](const geom::Layout& l) { return l.spacecraft.inertia_kgm2; },
          "[kg·m²] (3, 3) or None")
      .def_property_readonly("warnings", [](const geom::Layout& l) { return l.warnings; })
      .def(
          "effectiveness_matrix",
          [](const geom::Layout& l, const std::string& space) {
            return geom::effectiveness_matrix(
                l, space_argument(space, "Layout.effectiveness_matrix(space)"));
          },
          py::arg("space") = "torque", R"doc(
The effectiveness matrix (3 or 6, n): torque b_i = (r_i - c) x u_i [N·m/N], force u_i, or wrench
[u_i; b_i] (force rows first).)doc")
      .def(
          "torque_matrix",
          [](const geom::Layout& l) { return geom::effectiveness_matrix(l, geom::Space::kTorque); },
          "(3, n) [N·m/N]")
      .def(
          "force_matrix",
          [](const geom::Layout& l) { return geom::effectiveness_matrix(l, geom::Space::kForce); },
          "(3, n) [N/N]; InputError without force directions.")
      .def(
          "wrench_matrix",
          [](const geom::Layout& l) { return geom::effectiveness_matrix(l, geom::Space::kWrench); },
          "(6, n): force rows, then torque rows.")
      .def("__repr__", [](const geom::Layout& l) {
        return "<thrustspace.Layout '" + l.name + "': " + std::to_string(l.size()) + " thrusters>";
      });

  m.attr("LAYOUT_FORMATS") = [] {
    std::vector<std::string> names;
    for (const geom::LayoutFormatInfo& f : geom::layout_formats()) names.push_back(f.name);
    return names;
  }();
  m.def(
      "import_layout",
      [](const std::string& path, const std::string& format) {
        const geom::LayoutFormat f =
            format.empty() ? geom::format_of_path(path, false)
                           : geom::parse_layout_format(format, "import_layout(format)");
        py::gil_scoped_release release;
        return std::make_shared<geom::Layout>(geom::import_layout(path, f));
      },
      py::arg("path"), py::arg("format") = "", R"doc(
Reads a layout in another tool's format (LAYOUT_FORMATS: thrustspace, sdf, urdf, px4, ardupilot,
basilisk-json, basilisk, 42), by extension unless `format` names it (e.g. a PX4 airframe script
without one). layouts/README.md has each format's mapping and units.)doc");
  m.def(
      "export_layout",
      [](const LayoutPtr& layout, const std::string& format) {
        const geom::LayoutFormat f = geom::parse_layout_format(format, "export_layout(format)");
        std::vector<std::string> dropped;
        std::string text = geom::export_layout(*layout, f, &dropped);
        return py::make_tuple(text, dropped);
      },
      py::arg("layout"), py::arg("format"), R"doc(
The layout as text in `format` (LAYOUT_FORMATS) and the list of what that format cannot carry
(e.g. failure modes); InputError when the layout cannot be expressed in it at all.)doc");

  m.def(
      "load_layout",
      [](const std::string& path) {
        py::gil_scoped_release release;
        return std::make_shared<geom::Layout>(geom::load_layout(path));
      },
      py::arg("path"), R"doc(
Reads a layout: a `thrustspace-layout/1` JSON file (by its .json extension), another tool's file by
its extension (.sdf, .urdf, .params, .lua, .py, .42; a Basilisk dump .json by its keys) or a scene (glTF, OBJ,
... through assimp). InputError names the file and the field.)doc");
}

}  // namespace thrustspace::python
