#pragma once

#include <CLI/CLI.hpp>

namespace thrustspace::cli {

// `thrustspace audit LAYOUT... [--max-failures K] [--space S] [--sphere R] [--tolerate K]
// [--jsonl FILE] [--csv FILE] [--threads N] [--verify [--verify-sample N]] [--json] [--strict]`.
// Sets `exit_code` (0, 1 with --strict and an unmet mission, 130 when interrupted).
// `--shard I/N --shard-out FILE` runs one of N consecutive parts of the subsets.
void AddAuditCommand(CLI::App& app, int& exit_code);

// `thrustspace merge SHARD...`: the shard files of one audit (all of them, once each, of the same
// options and input) combined into the unsharded command's output byte for byte; exit 3 naming a
// missing, duplicated, foreign or damaged shard.
void AddMergeCommand(CLI::App& app, int& exit_code);

}  // namespace thrustspace::cli
