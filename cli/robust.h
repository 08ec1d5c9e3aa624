#pragma once

#include <CLI/CLI.hpp>
#include <vector>

#include "cli/shard_file.h"

namespace thrustspace::cli {

// `thrustspace robust LAYOUT [--fail IDS] [--max-failures K] [--samples N] [--seed S] [--space S]
// [--sphere R] [--gap G] [--no-margins] [--jsonl F] [--json] [--strict]`: what the layout
// guarantees under its `uncertainty` (geom/robust.h).
// With --shard I/N --shard-out F it computes only part I of N of the Monte Carlo samples, and
// `merge` writes the whole command's output; with --mpi the samples go over the ranks.
void AddRobustCommand(CLI::App& app, int& exit_code);

// `merge` of robust shards (cli/shard_file.h ReadShardSet, in shard order).
int MergeRobustShards(const std::vector<const ShardFile*>& shards);

}  // namespace thrustspace::cli
