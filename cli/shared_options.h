#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "geom/effectiveness.h"
#include "geom/layout.h"
#include "geom/pure_set.h"

namespace thrustspace::cli {

// Option groups that several commands share, each with one help text, one range and one default
// (issue 17): a command adds the group instead of declaring the flag itself.

// --fail IDS: failed thrusters by id, comma-separated. `effect` says what the command does with
// them, when more than "fail them" ("their set shaded", "overrides the scenario").
void AddFailOption(CLI::App* command, std::string& fail, const std::string& effect = "");
// The same, for a command where no --fail differs from --fail "" (it overrides a scenario's list).
void AddFailOption(CLI::App* command, std::optional<std::string>& fail, const std::string& effect);

// Every failure event --fail names (geom::failure_effect): the layout with the degraded
// thrusters' bounds scaled (geom::degraded_layout), the thrusters off and those stuck on.
struct SelectedFailures {
  geom::Layout layout;
  std::vector<int> failed;
  std::vector<int> stuck_on;
  std::vector<int> degraded;  // already scaled in `layout`
};
SelectedFailures SelectFailures(const geom::Layout& layout, const std::string& text,
                                const std::string& flag = "--fail");

// --space: torque (default), force or wrench; `three_d` limits it to torque and force (figures).
void AddSpaceOption(CLI::App* command, std::string& space, bool three_d = false);

// --json: `what` (default "one JSON object") on stdout, nothing else on stdout.
void AddJsonFlag(CLI::App* command, bool& json, const std::string& what = "one JSON object");

// --threads N: worker threads for `work`, 0 (the default) for one per core, at most 1024.
void AddThreadsOption(CLI::App* command, int& threads, const std::string& work);

// --samples N: demands drawn to bracket an allocator's set (rpi's saturation patterns, the
// radius's upper bound), one default and range for compare and report.
inline constexpr int kDefaultSamples = 2000;
void AddSamplesOption(CLI::App* command, int& samples);

// --size WIDTHxHEIGHT: 3-D figure size [px], one default for render and report.
inline constexpr const char* kDefaultFigureSize = "1024x1024";
void AddFigureSizeOption(CLI::App* command, std::string& size);

// --strict: exit 1 when `verdict` (the command still writes everything it writes without it).
void AddStrictFlag(CLI::App* command, bool& strict, const std::string& verdict);

// The required sphere, one rule for every command (issue 17):
//   --sphere R   the radius [N·m in torque space, N in force space], R >= 0; 0 means no sphere;
//   no flag      mission.required_torque_Nm in torque space and for pure torque,
//                mission.required_force_N in force space and for pure force (0 or absent: no
//                sphere), no sphere in wrench space.
struct RequiredSphere {
  std::optional<double> radius;  // empty: no sphere
  std::string
      source;  // "--sphere", "mission.required_torque_Nm", "mission.required_force_N", "none"
};

// Adds --sphere with its one help text and range to `command`.
void AddSphereOption(CLI::App* command, std::optional<double>& sphere);

RequiredSphere ResolveSphere(const std::optional<double>& flag, const geom::Layout& layout,
                             geom::Space space);

// --pure torque|force (geom/pure_set.h), with its one help text; and the sphere rule for it.
void AddPureOption(CLI::App* command, std::optional<std::string>& pure);
RequiredSphere ResolvePureSphere(const std::optional<double>& flag, const geom::Layout& layout,
                                 geom::PureKind kind);

}  // namespace thrustspace::cli
