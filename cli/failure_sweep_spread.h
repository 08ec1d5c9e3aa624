#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "alloc/sim/failure_sweep.h"
#include "cli/layout_options.h"
#include "cli/shard_file.h"
#include "cli/simulation_outputs.h"
#include "geom/layout.h"
#include "geom/scene.h"

namespace thrustspace::cli {

// `simulate --fail-all K` and `simulate-6dof --fail-all K` past one process: `--shard I/N
// --shard-out FILE` flies the I-th of N consecutive parts of the runs into a shard file, which
// `merge` joins into the unsharded command's output folder byte for byte; `--mpi` (under mpirun)
// spreads parts over the ranks, rank 0 writing the folder.
// `--checkpoint FILE` saves each completed part of the runs; a rerun of the same command
// continues from them and writes the uninterrupted run's folder byte for byte.
struct SweepSpread {
  std::string shard;      // "I/N"
  std::string shard_out;  // the shard file
  bool mpi = false;
  std::string checkpoint;  // the checkpoint file
};
void AddSweepSpreadOptions(CLI::App& command, SweepSpread& spread);
// Without --fail-all there is nothing to spread: InputError when `spread` asks for it.
void RequireFailAllForSpread(const SweepSpread& spread);

// What decides a sweep's output (recorded in its shards, so that `merge` can write it).
struct SweepJob {
  std::string command;  // "simulate", "simulate-6dof"
  std::string layout_path;
  geom::SceneOptions scene;
  std::string mode;
  nlohmann::json scenario;  // as run (scenario.json)
  FailureSweepText text;
  std::string out;
  bool json = false;
  bool strict = false;
};

// A job from the command's layout options and output flags (scenario and text to fill in).
SweepJob MakeSweepJob(const std::string& command, const LayoutOptions& layout,
                      const std::string& out, bool json, bool strict);

// Flies the sweep as `spread` says; `fly` flies the part its options name. The output folder
// (or the shard file) is checked before any run. Returns the exit code.
int RunFailureSweep(
    const SweepJob& job, const geom::Layout& layout, const SweepSpread& spread,
    alloc::sim::FailureSweepOptions options,
    const std::function<alloc::sim::FailureSweep(const alloc::sim::FailureSweepOptions&)>& fly);

// `merge` of --fail-all shards (checked by ReadShardSet), in shard order.
int MergeFailureSweepShards(const std::vector<const ShardFile*>& shards);

}  // namespace thrustspace::cli
