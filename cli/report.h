#pragma once

#include <CLI/CLI.hpp>

namespace thrustspace::cli {

// `thrustspace report LAYOUT --out DIR [--samples N] [--size WxH] [--json]`: the main job. Runs
// info, audit, reliability, compare and simulate and writes DIR/report.html, report.md,
// report.json and every figure as a PNG beside them.
void AddReportCommand(CLI::App& app, int& exit_code);

}  // namespace thrustspace::cli
