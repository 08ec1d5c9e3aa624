#pragma once

#include <CLI/CLI.hpp>

namespace thrustspace::cli {

// `thrustspace convert IN OUT [--from FORMAT] [--to FORMAT] [--json]`: a layout between
// thrustspace-layout/1 and SDF, URDF, PX4 parameters, ArduPilot's factor table, Basilisk and NASA
// 42 (geom/formats.h), the format by extension unless named; the written file is read back and
// its effectiveness matrices compared with the input's.
void AddConvertCommand(CLI::App& app);

}  // namespace thrustspace::cli
