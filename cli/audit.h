#pragma once

#include <CLI/CLI.hpp>

namespace thrustspace::cli {

// `thrustspace audit LAYOUT... [--max-failures K] [--space S] [--sphere R] [--tolerate K]
// [--jsonl FILE] [--csv FILE] [--threads N] [--verify [--verify-sample N]] [--json] [--strict]`.
// Sets `exit_code` (0, 1 with --strict and an unmet mission, 130 when interrupted).
void AddAuditCommand(CLI::App& app, int& exit_code);

}  // namespace thrustspace::cli
