// Closed-loop attitude simulation (time history as arrays) and the attainable-set figure as PNG.

#include "alloc/sim/simulation.h"

#include "alloc/sim/scenario.h"
#include "geom/attainable_set.h"
#include "geom/input_error.h"
#include "python/src/bindings.h"
#include "render/figures.h"

namespace thrustspace::python {

namespace {

template <typename Vector>
Eigen::MatrixXd stacked(const std::vector<Vector>& rows, int cols) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()), cols);
  for (std::size_t k = 0; k < rows.size(); ++k)
    out.row(static_cast<Eigen::Index>(k)) = rows[k].transpose();
  return out;
}

Eigen::VectorXd column(const std::vector<double>& values) {
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

py::dict result_dict(const alloc::sim::SimulationResult& r, int thrusters) {
  py::dict out;
  out["layout"] = r.layout;
  out["scenario"] = r.scenario;
  out["allocator"] = r.allocator;
  out["modulator"] = r.modulator;
  out["failed"] = r.failed_ids;
  out["stuck_on"] = r.stuck_on_ids;
  out["degraded"] = r.degraded_ids;
  out["failure_time_s"] = r.failure_time_s;
  out["duration_s"] = r.duration_s;
  out["step_s"] = r.step_s;
  out["verdict"] = r.passed ? "pass" : "fail";
  out["passed"] = r.passed;
  out["reason"] = r.reason;
  out["band_deg"] = r.band_deg;
  out["settling_time_s"] = r.settling_time_s;
  out["final_error_deg"] = r.final_error_deg;
  out["max_error_deg"] = r.max_error_deg;
  out["max_error_after_settling_deg"] = r.max_error_after_settling_deg;
  out["late_window_start_s"] = r.late_window_start_s;
  out["late_error_mean_deg"] = r.late_error_mean_deg;
  out["late_error_max_deg"] = r.late_error_max_deg;
  out["max_rate_radps"] = r.max_rate_radps;
  out["propellant_kg"] = r.propellant_kg;
  out["total_impulse_Ns"] = r.total_impulse_Ns;
  py::dict allocations;
  allocations["exact"] = r.allocations_exact;
  allocations["saturated"] = r.allocations_saturated;
  allocations["infeasible"] = r.allocations_infeasible;
  out["allocations"] = allocations;
  py::list use;
  for (const auto& t : r.thrusters) {
    py::dict row;
    row["id"] = t.id;
    row["pulses"] = t.pulses;
    row["on_time_s"] = t.on_time_s;
    row["impulse_Ns"] = t.impulse_Ns;
    row["propellant_kg"] = t.propellant_kg;
    row["firings"] = t.firings;
    use.append(row);
  }
  out["thrusters"] = use;
  py::dict mass;
  mass["thrusters"] = r.mass.thrusters;
  mass["thruster_unit_mass_kg"] = r.mass.thruster_unit_mass_kg;
  mass["thrusters_kg"] = r.mass.thrusters_kg;
  mass["propellant_kg"] = r.mass.propellant_kg;
  mass["tank_kg"] = r.mass.tank_kg;
  mass["other_kg"] = r.mass.other_kg;
  mass["total_kg"] = r.mass.total_kg;
  out["propulsion_mass"] = mass;
  const alloc::sim::TimeHistory& h = r.history;
  py::dict history;
  history["time_s"] = column(h.time_s);
  history["q_NB"] = stacked(h.q_NB, 4);
  history["euler_deg"] = stacked(h.euler_deg, 3);
  history["omega_radps"] = stacked(h.omega_radps, 3);
  history["error_deg"] = column(h.error_deg);
  history["torque_command_Nm"] = stacked(h.torque_command_Nm, 3);
  history["torque_applied_Nm"] = stacked(h.torque_applied_Nm, 3);
  history["thrust_N"] = stacked(h.thrust_N, thrusters);
  history["propellant_kg"] = column(h.propellant_kg);
  out["history"] = history;
  return out;
}

alloc::sim::Scenario scenario_argument(const py::handle& value) {
  if (value.is_none()) return {};
  if (py::isinstance<py::str>(value)) {
    const std::string path = value.cast<std::string>();
    py::gil_scoped_release release;
    return alloc::sim::scenario_from_json_file(path);
  }
  if (py::isinstance<py::dict>(value)) {
    const std::string text = py::module_::import("json").attr("dumps")(value).cast<std::string>();
    return alloc::sim::scenario_from_json_text(text, "simulate(scenario)");
  }
  throw geom::InputError("simulate(scenario)", "",
                         "None, a scenario file path (str) or a scenario dict", describe(value));
}

}  // namespace

void bind_simulation(py::module_& m) {
  m.def(
      "simulate",
      [](const LayoutPtr& layout, const py::object& scenario, const py::object& allocator,
         const py::object& failed, const py::object& stuck_on, std::optional<double> failure_time,
         std::optional<double> duration) {
        alloc::sim::Scenario s = scenario_argument(scenario);
        if (!allocator.is_none()) s.allocator = allocator.cast<std::string>();
        if (!failed.is_none())
          s.failed_ids = ids_of(*layout, thruster_argument(*layout, failed, "simulate(failed)"));
        if (!stuck_on.is_none()) {
          s.stuck_on_ids =
              ids_of(*layout, thruster_argument(*layout, stuck_on, "simulate(stuck_on)"));
        }
        if (failure_time) s.failure_time_s = *failure_time;
        if (duration) s.duration_s = *duration;
        alloc::sim::check_scenario(s, "simulate");
        alloc::sim::SimulationResult r;
        {
          py::gil_scoped_release release;
          r = alloc::sim::simulate(*layout, s);
        }
        return result_dict(r, layout->size());
      },
      py::arg("layout"), py::arg("scenario") = py::none(), py::arg("allocator") = py::none(),
      py::arg("failed") = py::none(), py::arg("stuck_on") = py::none(),
      py::arg("failure_time") = py::none(), py::arg("duration") = py::none(), R"doc(
Flies the closed-loop attitude manoeuvre (paper 1's by default, or a `thrustspace-scenario/1` file
path or dict) with the overrides given; returns the summary (keys as `thrustspace simulate --json`)
and "history", a dict of arrays sampled every output interval: time_s (N,), q_NB (N, 4),
euler_deg (N, 3), omega_radps (N, 3), error_deg (N,), torque_command_Nm (N, 3),
torque_applied_Nm (N, 3), thrust_N (N, n), propellant_kg (N,).)doc");

  m.def(
      "render_ams",
      [](const LayoutPtr& layout, const std::string& space, const py::object& failed,
         std::optional<double> sphere, std::pair<int, int> size, const std::string& view,
         std::optional<std::string> title) {
        const geom::Space s = space_argument(space, "render_ams(space)");
        if (s == geom::Space::kWrench)
          throw geom::InputError("render_ams(space)", "", "torque or force (a figure is 3-D)",
                                 "wrench");
        const std::vector<int> f = thruster_argument(*layout, failed, "render_ams(failed)");
        if (size.first < 16 || size.second < 16 || size.first > 8192 || size.second > 8192) {
          throw geom::InputError(
              "render_ams(size)", "", "(width, height) in pixels, each 16..8192",
              "(" + std::to_string(size.first) + ", " + std::to_string(size.second) + ")");
        }
        render::View3d v;
        try {
          v = render::view_named(view);
        } catch (const std::invalid_argument& error) {
          throw geom::InputError("render_ams(view)", "", error.what(), "\"" + view + "\"");
        }
        if (sphere && !(*sphere > 0.0))
          throw geom::InputError("render_ams(sphere)", "", "a radius > 0",
                                 geom::format_number(*sphere));
        std::string png;
        {
          py::gil_scoped_release release;
          const std::unique_ptr<render::Renderer3d> renderer = render::make_renderer3d();
          if (!renderer)
            throw std::runtime_error("render_ams: " + render::renderer3d_unavailable_reason());
          geom::AttainableSetOptions o;
          o.space = s;
          o.failed = f;
          o.sphere_radius = sphere;
          const geom::AttainableSet set = geom::attainable_set(*layout, o);
          std::optional<geom::AttainableSet> nominal;
          // The figure of `thrustspace render` (cli/present/figures.cpp) for thrusters off: the
          // same title and labels, so that the two give the same PNG
          // (python/tests/test_simulation.py).
          const bool torque = s == geom::Space::kTorque;
          std::string names;
          for (const std::string& id : ids_of(*layout, f)) names += (names.empty() ? "" : ",") + id;
          names = "{" + names + "}";
          render::AmsFigure figure;
          figure.ams = &set;
          if (!f.empty()) {
            o.failed.clear();
            nominal = geom::attainable_set(*layout, o);
            figure.nominal = &*nominal;
          }
          figure.sphere_radius = sphere;
          figure.unit = torque ? "N·m" : "N";
          figure.axis_names = torque ? std::array<std::string, 3>{"Mx", "My", "Mz"}
                                     : std::array<std::string, 3>{"Fx", "Fy", "Fz"};
          figure.ams_label =
              std::string(torque ? "attainable torque set" : "attainable force set") +
              (f.empty() ? "" : " after failing " + names);
          figure.title =
              title ? *title
                    : std::string(torque ? "Attainable torque set" : "Attainable force set") +
                          " - " + layout->name + (f.empty() ? "" : ", failed " + names) +
                          ": volume " + geom::format_number(set.volume, 4) + ", inscribed radius " +
                          geom::format_number(set.inscribed_radius, 4) + " " + figure.unit;
          png = renderer->png(render::ams_scene(figure), v, size.first, size.second);
        }
        return py::bytes(png);
      },
      py::arg("layout"), py::arg("space") = "torque", py::arg("failed") = py::none(),
      py::arg("sphere") = py::none(), py::arg("size") = std::pair<int, int>(1024, 1024),
      py::arg("view") = "iso", py::arg("title") = py::none(), R"doc(
The attainable set drawn off-screen (OSMesa) as PNG bytes: shaded, the nominal set as a wireframe when
thrusters failed, the sphere coloured by coverage. RuntimeError when built without OSMesa.)doc");
}

}  // namespace thrustspace::python
