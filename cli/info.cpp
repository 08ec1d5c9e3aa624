#include "cli/info.h"

#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli/json_util.h"
#include "cli/layout_options.h"
#include "cli/present/robust.h"
#include "cli/shared_options.h"
#include "geom/algebraic_feasibility.h"
#include "geom/effectiveness.h"
#include "geom/failure_events.h"

namespace thrustspace::cli {
namespace {

using nlohmann::json;

struct InfoOptions {
  LayoutOptions layout;
  bool json = false;
};

struct SpaceSummary {
  geom::Space space;
  Eigen::MatrixXd matrix;
  geom::AlgebraicFeasibility feasibility;
};

const char* Form(const geom::Layout& layout) {
  if (layout.is_geometric()) return "geometric";
  if (layout.is_matrix_form()) return "matrix";
  return "mixed";
}

json SpaceJson(const SpaceSummary& s) {
  const geom::AlgebraicFeasibility& f = s.feasibility;
  return {{"dimension", f.dimension},
          {"matrix", Rows(s.matrix)},
          {"rank", f.rank},
          {"full_rank", f.full_rank},
          {"positive_null_vector",
           f.positive_null_vector ? Vector(*f.positive_null_vector) : json(nullptr)},
          {"positively_spanning", f.is_positively_spanning},
          {"positive_null_vector_skipped", f.null_vector_skipped}};
}

// A thruster's failure modes as written in a layout file ({"mode", "failure_rate_per_s"}).
json FailureModesJson(const geom::Thruster& t) {
  json out = json::array();
  const std::vector<geom::ThrusterFailureMode> modes =
      t.failure_modes.empty()
          ? std::vector<geom::ThrusterFailureMode>{{geom::FailureMode::kOff, t.failure_rate_per_s}}
          : t.failure_modes;
  for (const geom::ThrusterFailureMode& m : modes) {
    out.push_back({{"mode", geom::failure_mode_name(m.mode)},
                   {"failure_rate_per_s", Optional(m.failure_rate_per_s)}});
  }
  return out;
}

json InfoJson(const geom::Layout& layout, const std::vector<SpaceSummary>& spaces) {
  json out;
  out["name"] = layout.name;
  out["source"] = layout.source;
  out["description"] = layout.description;
  out["form"] = Form(layout);
  out["thrusters"] = layout.size();
  out["ids"] = layout.ids();
  json bounds = json::array();
  for (const geom::Thruster& t : layout.thrusters) {
    bounds.push_back({{"id", t.id},
                      {"min_thrust_N", t.min_thrust_N},
                      {"max_thrust_N", t.max_thrust_N},
                      {"isp_s", Optional(t.isp_s)},
                      {"failure_rate_per_s", Optional(t.failure_rate_per_s)},
                      {"min_on_time_s", Optional(t.min_on_time_s)},
                      {"failure_modes", FailureModesJson(t)},
                      {"degraded_fraction", Optional(t.degraded_fraction)},
                      {"direction_error_deg", t.errors.direction_error_deg},
                      {"thrust_error_fraction", t.errors.thrust_error_fraction},
                      {"position_error_m", t.errors.position_error_m}});
  }
  out["thruster_values"] = bounds;
  json groups = json::array();
  for (const geom::FailureGroup& g : layout.failure_groups) {
    groups.push_back({{"id", g.id},
                      {"kind", g.kind},
                      {"thrusters", Ids(layout, g.thrusters)},
                      {"failure_rate_per_s", Optional(g.failure_rate_per_s)},
                      {"isolates", g.isolates}});
  }
  out["failure_groups"] = groups;
  json modes = json::array();
  for (const geom::InhibitMode& m : layout.modes) {
    modes.push_back({{"id", m.id},
                     {"inhibited", Ids(layout, m.inhibited)},
                     {"required_torque_Nm", Optional(m.required_torque_Nm)}});
  }
  out["modes"] = modes;
  out["center_of_mass_m"] = Vector(layout.center_of_mass_m);
  json path = json::array();
  for (const geom::CenterOfMassPoint& p : layout.uncertainty.center_of_mass_path_m) {
    path.push_back({{"t_s", p.t_s}, {"position_m", Vector(p.position_m)}});
  }
  out["uncertainty"] = {{"summary", UncertaintySummary(layout)},
                        {"any", layout.has_uncertainty()},
                        {"center_of_mass_box_m", Vector(layout.uncertainty.center_of_mass_box_m)},
                        {"center_of_mass_path_m", path}};
  const SpaceSummary& torque = spaces.front();
  out["torque_matrix"] = Rows(torque.matrix);
  out["rank"] = torque.feasibility.rank;
  out["positive_null_vector"] = torque.feasibility.positive_null_vector
                                    ? Vector(*torque.feasibility.positive_null_vector)
                                    : json(nullptr);
  out["positively_spanning"] = torque.feasibility.is_positively_spanning;
  json by_space = {{"torque", nullptr}, {"force", nullptr}, {"wrench", nullptr}};
  for (const SpaceSummary& s : spaces) by_space[geom::space_name(s.space)] = SpaceJson(s);
  out["spaces"] = by_space;
  out["mission"] = {{"duration_s", Optional(layout.mission.duration_s)},
                    {"required_torque_Nm", Optional(layout.mission.required_torque_Nm)},
                    {"required_force_N", Optional(layout.mission.required_force_N)},
                    {"target_reliability", Optional(layout.mission.target_reliability)},
                    {"redundancy_level", Optional(layout.mission.redundancy_level)},
                    {"fault_tolerance", Optional(layout.mission.fault_tolerance)}};
  json inertia = nullptr;
  if (layout.spacecraft.inertia_kgm2) inertia = Rows(*layout.spacecraft.inertia_kgm2);
  out["spacecraft"] = {{"mass_kg", Optional(layout.spacecraft.mass_kg)},
                       {"inertia_kgm2", inertia},
                       {"mesh", Optional(layout.spacecraft.mesh)},
                       {"body_triangles", layout.body.triangles.rows()}};
  out["warnings"] = layout.warnings;
  return out;
}

std::string Number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%9.4f", value);
  return buffer;
}

void PrintMatrix(const geom::Layout& layout, const SpaceSummary& s) {
  static const char* kTorqueRows[] = {"Mx", "My", "Mz"};
  static const char* kWrenchRows[] = {"Fx", "Fy", "Fz", "Mx", "My", "Mz"};
  const char** labels = s.space == geom::Space::kTorque ? kTorqueRows : kWrenchRows;
  const char* unit = s.space == geom::Space::kTorque  ? "N·m/N"
                     : s.space == geom::Space::kForce ? "N/N"
                                                      : "force rows N/N, torque rows N·m/N";
  std::cout << "\n"
            << geom::space_name(s.space) << " matrix [" << unit << "], " << s.matrix.rows() << " x "
            << s.matrix.cols() << ":\n    id";
  for (const geom::Thruster& t : layout.thrusters) std::printf("%10s", t.id.c_str());
  std::cout << "\n";
  for (int r = 0; r < s.matrix.rows(); ++r) {
    std::printf("  %4s", labels[r]);
    for (int c = 0; c < s.matrix.cols(); ++c) std::cout << " " << Number(s.matrix(r, c));
    std::cout << "\n";
  }
  const geom::AlgebraicFeasibility& f = s.feasibility;
  std::cout << "  rank " << f.rank << " of " << f.dimension << (f.full_rank ? " (full)" : "")
            << "; positive null vector: ";
  if (f.positive_null_vector) {
    std::cout << "[";
    for (int i = 0; i < f.positive_null_vector->size(); ++i) {
      std::printf("%s%.4g", i ? " " : "", (*f.positive_null_vector)[i]);
    }
    std::cout << "]";
  } else if (f.null_vector_skipped) {
    std::cout << "not computed (more than " << geom::kMaxExactLpThrusters
              << " thrusters for the exact LP; decided by the exact hyperplane test)";
  } else {
    std::cout << "none";
  }
  std::cout << "\n  algebraic test (paper 1, Eqs. 8-9): "
            << (f.is_positively_spanning ? "positively spanning - every direction reachable"
                                         : "NOT positively spanning")
            << "\n";
}

void PrintInfo(const geom::Layout& layout, const std::vector<SpaceSummary>& spaces) {
  std::cout << "layout " << layout.name << " (" << layout.source << ")\n";
  if (!layout.description.empty()) std::cout << "  " << layout.description << "\n";
  std::cout << "  " << layout.size() << " thrusters, " << Form(layout) << " form; ids";
  for (const std::string& id : layout.ids()) std::cout << " " << id;
  std::cout << "\n  thrust bounds [N]:";
  for (const geom::Thruster& t : layout.thrusters) {
    std::printf(" %s:[%g,%g]", t.id.c_str(), t.min_thrust_N, t.max_thrust_N);
  }
  std::cout << "\n";
  // Per-thruster values beside the bounds, when the layout gives them: one value when all share
  // it, else id:value (a thruster without it: "-").
  const auto per_thruster =
      [&](const char* label,
          const std::function<std::optional<double>(const geom::Thruster&)>& value) {
        bool any = false, same = true;
        for (const geom::Thruster& t : layout.thrusters) {
          any = any || value(t).has_value();
          same = same && value(t) == value(layout.thrusters.front());
        }
        if (!any) return;
        std::cout << "  " << label << ":";
        if (same) {
          std::printf(" %g (every thruster)", *value(layout.thrusters.front()));
        } else {
          for (const geom::Thruster& t : layout.thrusters) {
            const std::optional<double> v = value(t);
            if (v) {
              std::printf(" %s:%g", t.id.c_str(), *v);
            } else {
              std::printf(" %s:-", t.id.c_str());
            }
          }
        }
        std::cout << "\n";
      };
  per_thruster("specific impulse [s]", [](const geom::Thruster& t) { return t.isp_s; });
  per_thruster("minimum on-time [s]", [](const geom::Thruster& t) { return t.min_on_time_s; });
  const geom::Mission& m = layout.mission;
  if (m.duration_s || m.required_torque_Nm || m.required_force_N || m.target_reliability ||
      m.redundancy_level || m.fault_tolerance) {
    std::cout << "  mission:";
    if (m.duration_s) std::cout << " duration " << *m.duration_s << " s;";
    if (m.required_torque_Nm) std::cout << " required torque " << *m.required_torque_Nm << " N·m;";
    if (m.required_force_N) std::cout << " required force " << *m.required_force_N << " N;";
    if (m.target_reliability) std::cout << " target reliability " << *m.target_reliability << ";";
    if (m.redundancy_level) std::cout << " redundancy level " << *m.redundancy_level << ";";
    if (m.fault_tolerance) std::cout << " fault tolerance " << *m.fault_tolerance << " events;";
    std::cout << "\n";
  }
  const geom::Spacecraft& sc = layout.spacecraft;
  if (sc.mass_kg) std::cout << "  spacecraft: " << *sc.mass_kg << " kg";
  if (sc.inertia_kgm2) {
    const Eigen::Matrix3d& i = *sc.inertia_kgm2;
    std::cout << ", inertia diag(" << i(0, 0) << ", " << i(1, 1) << ", " << i(2, 2) << ") kg·m²";
    if (!i.isDiagonal(0.0)) {
      std::cout << " with products of inertia (" << i(0, 1) << ", " << i(0, 2) << ", " << i(1, 2)
                << ")";
    }
  }
  if (sc.mass_kg || sc.inertia_kgm2) std::cout << "\n";
  if (!layout.body.empty()) {
    std::cout << "  body mesh: " << layout.body.triangles.rows() << " triangles\n";
  }
  if (layout.has_uncertainty()) {
    std::cout << "  uncertainty: " << UncertaintySummary(layout) << " (thrustspace robust)\n";
  }
  if (layout.has_failure_events() || !layout.modes.empty()) {
    const std::vector<geom::FailureEvent> events = geom::layout_failure_events(layout);
    int on = 0, degraded = 0;
    for (const geom::FailureEvent& e : events) {
      on += e.kind == geom::FailureEvent::Kind::kThruster && e.mode == geom::FailureMode::kOn;
      degraded +=
          e.kind == geom::FailureEvent::Kind::kThruster && e.mode == geom::FailureMode::kDegraded;
    }
    std::cout << "  failure events: " << events.size() << " (" << on << " stuck on, " << degraded
              << " degraded, " << layout.failure_groups.size() << " groups)\n";
    for (const geom::FailureGroup& g : layout.failure_groups) {
      std::cout << "    group " << g.id << " (" << g.kind << (g.isolates ? ", isolates" : "")
                << "): " << IdList(layout, g.thrusters) << "\n";
    }
    for (const geom::InhibitMode& m : layout.modes) {
      std::cout << "    mode " << m.id << ": inhibits "
                << (m.inhibited.empty() ? "none" : IdList(layout, m.inhibited)) << "\n";
    }
  }
  for (const SpaceSummary& s : spaces) PrintMatrix(layout, s);
  if (!layout.has_force_directions()) {
    std::cout << "\nforce and wrench spaces: not available (thrusters given by torque_arm_m "
                 "alone; add force_direction or use the geometric form)\n";
  }
}

void RunInfo(const InfoOptions& options) {
  const geom::Layout layout = options.layout.Load();
  std::vector<SpaceSummary> spaces;
  for (geom::Space space : {geom::Space::kTorque, geom::Space::kForce, geom::Space::kWrench}) {
    if (!geom::has_space(layout, space)) continue;
    spaces.push_back({space, geom::effectiveness_matrix(layout, space),
                      geom::algebraic_feasibility(layout, space)});
  }
  if (options.json) {
    std::cout << InfoJson(layout, spaces).dump(2) << "\n";
  } else {
    PrintInfo(layout, spaces);
  }
}

}  // namespace

void AddInfoCommand(CLI::App& app) {
  auto options = std::make_shared<InfoOptions>();
  CLI::App* command = app.add_subcommand(
      "info",
      "layout summary: ids, bounds, effectiveness matrices, exact ranks, algebraic "
      "feasibility (positive null vector)");
  options->layout.AddTo(*command);
  AddJsonFlag(command, options->json);
  command->callback([options] { RunInfo(*options); });
}

}  // namespace thrustspace::cli
