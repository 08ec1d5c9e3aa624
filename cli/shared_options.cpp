#include "cli/shared_options.h"

#include <cmath>

#include "geom/failure_events.h"
#include "geom/input_error.h"

namespace thrustspace::cli {

void AddFailOption(CLI::App* command, std::string& fail, const std::string& effect) {
  command->add_option(
      "--fail", fail,
      "failure events, comma-separated: ID or ID:off, ID:on (stuck on), ID:degraded, "
      "group:GID (e.g. 1,8 or 3:on,group:M2)" +
          (effect.empty() ? std::string() : "; " + effect));
}

void AddFailOption(CLI::App* command, std::optional<std::string>& fail, const std::string& effect) {
  command->add_option(
      "--fail", fail,
      "failure events, comma-separated: ID or ID:off, ID:on (stuck on), ID:degraded, "
      "group:GID (e.g. 1,8 or 3:on,group:M2); " +
          effect);
}

SelectedFailures SelectFailures(const geom::Layout& layout, const std::string& text,
                                const std::string& flag) {
  const geom::FailureEffect effect =
      geom::failure_effect(layout, geom::parse_failure_events(layout, text, flag));
  return {geom::degraded_layout(layout, effect.degraded), effect.failed, effect.stuck_on,
          effect.degraded};
}

void AddSpaceOption(CLI::App* command, std::string& space, bool three_d) {
  if (three_d) {
    command->add_option("--space", space, "torque (default) or force")
        ->check(CLI::IsMember({"torque", "force"}));
  } else {
    command->add_option("--space", space, "torque (default), force or wrench")
        ->check(CLI::IsMember({"torque", "force", "wrench"}));
  }
}

void AddJsonFlag(CLI::App* command, bool& json, const std::string& what) {
  command->add_flag("--json", json, "print " + what + " on stdout (nothing else there)");
}

void AddThreadsOption(CLI::App* command, int& threads, const std::string& work) {
  command
      ->add_option("--threads", threads,
                   "worker threads for " + work + " (default 0: one per core)")
      ->check(CLI::Range(0, 1024));
}

void AddSamplesOption(CLI::App* command, int& samples) {
  command
      ->add_option("--samples", samples,
                   "demands drawn where an allocator's set is bracketed (rpi's saturation "
                   "patterns, the radius's upper bound; default " +
                       std::to_string(kDefaultSamples) + ", 8 to 100000)")
      ->check(CLI::Range(8, 100000));
}

void AddFigureSizeOption(CLI::App* command, std::string& size) {
  command->add_option(
      "--size", size,
      std::string("3-D figure size WIDTHxHEIGHT [px] (default ") + kDefaultFigureSize + ")");
}

void AddStrictFlag(CLI::App* command, bool& strict, const std::string& verdict) {
  command->add_flag("--strict", strict, "exit 1 when " + verdict);
}

void AddSphereOption(CLI::App* command, std::optional<double>& sphere) {
  command
      ->add_option("--sphere", sphere,
                   "required sphere radius [N·m, or N in force space]; 0: none (default: "
                   "mission.required_torque_Nm in torque space, mission.required_force_N in "
                   "force space)")
      ->check(CLI::Range(0.0, 1e12));
}

RequiredSphere ResolveSphere(const std::optional<double>& flag, const geom::Layout& layout,
                             geom::Space space) {
  if (flag) {
    if (*flag > 0.0) return {flag, "--sphere"};
    return {std::nullopt, "none"};
  }
  const std::optional<double>& torque = layout.mission.required_torque_Nm;
  if (space == geom::Space::kTorque && torque && *torque > 0.0) {
    return {torque, "mission.required_torque_Nm"};
  }
  const std::optional<double>& force = layout.mission.required_force_N;
  if (space == geom::Space::kForce && force && *force > 0.0) {
    return {force, "mission.required_force_N"};
  }
  return {std::nullopt, "none"};
}

void AddPureOption(CLI::App* command, std::optional<std::string>& pure) {
  command
      ->add_option("--pure", pure,
                   "pure capability: 'torque' (torques with zero net force) or 'force' (forces "
                   "with zero torque), exact slices of the 6-D wrench set (geometric layouts)")
      ->check(CLI::IsMember({"torque", "force"}));
}

RequiredSphere ResolvePureSphere(const std::optional<double>& flag, const geom::Layout& layout,
                                 geom::PureKind kind) {
  return ResolveSphere(
      flag, layout, kind == geom::PureKind::kTorque ? geom::Space::kTorque : geom::Space::kForce);
}

}  // namespace thrustspace::cli
