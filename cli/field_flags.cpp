#include "cli/field_flags.h"

#include <string>
#include <string_view>

namespace thrustspace::cli {
namespace {

struct FieldFlag {
  std::string_view field;  // as the library names it
  std::string_view flag;   // as the command line sets it
};

// Longer names first where one is a prefix of another.
constexpr FieldFlag kFieldFlags[] = {
    {"AttainableSetOptions::force_scale_m", "--force-scale"},
    {"AttainableSetOptions::sphere_radius", "--sphere"},
    {"AuditOptions::max_failures", "--max-failures"},
    {"EventAuditOptions::max_events", "--max-failures"},
    {"EventAuditOptions::allow_long_runs", "--allow-long"},
    {"EventAuditOptions::tolerate", "--tolerate"},
    {"EventAuditOptions::sphere_radius", "--sphere"},
    {"EventAuditOptions::space", "--space"},
    {"EventAuditOptions::mode", "--mode"},
    {"AuditOptions::allow_long_runs", "--allow-long"},
    {"AuditOptions::tolerate", "--tolerate"},
    {"reliability::layout_reliability", "`thrustspace reliability`"},
    {"make_allocator(\"enum\")", "--allocator enum"},
    {"make_allocator(name)", "--allocator"},
    {"ReliabilityOptions::duration_s", "--duration"},
    {"ReliabilityOptions::method", "--method"},
    {"OptimizerOptions::thrusters", "--thrusters"},
    {"OptimizerOptions::redundancy", "--redundancy"},
    {"OptimizerOptions::sphere_radius_Nm", "--sphere"},
    {"OptimizerOptions::radius_m", "--radius"},
    {"OptimizerOptions::z_arm_m", "--z-arm"},
    {"OptimizerOptions::population", "--population"},
    {"OptimizerOptions::generations", "--generations"},
    {"OptimizerOptions::threads", "--threads"},
    {"OptimizerOptions::polish_evaluations", "--polish"},
    {"OptimizerOptions::failure_rate_per_s", "--failure-rate"},
    {"OptimizerOptions::duration_s", "--duration"},
    {"mission_sizing(dimensions)", "--dimensions"},
    {"mission_sizing(duration_s)", "--duration"},
    {"mission_sizing(failure_rate_per_s)", "--failure-rate"},
    {"mission_sizing(target_reliability)", "--target"},
    {"SceneOptions::thruster_prefix", "--thruster-prefix"},
    {"RobustOptions::space", "--space"},
    {"MonteCarloOptions::space", "--space"},
    {"MonteCarloOptions::samples", "--samples"},
    {"MarginOptions::sphere_radius", "--sphere"},
    {"certified_radius_by_subset(max_failures)", "--max-failures"},
    {"SceneOptions::snap_grid_m", "--snap-grid"},
    {"SceneOptions::mesh_scale", "--mesh-scale"},
};

}  // namespace

std::string AsCommandLineText(std::string text) {
  for (const FieldFlag& entry : kFieldFlags) {
    for (std::size_t at = text.find(entry.field); at != std::string::npos;
         at = text.find(entry.field, at + entry.flag.size())) {
      text.replace(at, entry.field.size(), entry.flag);
    }
  }
  return text;
}

geom::InputError AsCommandLineError(const geom::InputError& error) {
  return geom::InputError(AsCommandLineText(error.source()), AsCommandLineText(error.field()),
                          AsCommandLineText(error.expected()), AsCommandLineText(error.found()));
}

}  // namespace thrustspace::cli
