#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli/layout_options.h"
#include "cli/shared_options.h"

namespace thrustspace::cli {

struct ShardFile;

struct ReportOptions {
  std::vector<std::string> layouts;  // LAYOUT...: files or folders (a batch beyond one file)
  LayoutOptions layout;              // the one layout's path (set per layout) and scene flags
  std::string out;
  std::string fail;              // --fail: thrusters failed for the whole report
  std::optional<double> sphere;  // --sphere: the required sphere instead of the mission's
  std::string scenario;          // --scenario: the closed-loop run's (attitude or 6-DOF) file
  std::optional<std::string> policy_cache;  // --policy-cache: the 6-DOF run's DP policies
  int samples = kDefaultSamples;
  std::string size = kDefaultFigureSize;
  bool json = false;
  bool strict = false;
  std::string shard, shard_out;  // a batch's --shard I/N and its file
  bool mpi = false;              // a batch under mpirun
  std::string checkpoint;        // a batch's --checkpoint FILE
};

struct ReportResult {
  std::string name;                  // the layout's
  bool met = true;                   // every verdict of the report met
  std::vector<std::string> figures;  // the figures' file names
};

// One layout's report (options.layout.path) written into options.out; nothing on stdout.
ReportResult WriteReport(const ReportOptions& options);

// A batch (cli/report_batch.cpp): every layout's report in out/NAME, out/index.json and
// out/index.md; with --shard a part of it into a shard file, with --mpi over the ranks.
int RunReportBatch(const ReportOptions& options, const std::vector<std::string>& paths);
// `merge` of a batch report's shards (checked by ReadShardSet): the batch's folder.
int MergeReportShards(const std::vector<const ShardFile*>& by_index);

// `thrustspace report LAYOUT... --out DIR [--samples N] [--size WxH] [--json]`: the main job. Runs
// info, audit, reliability, compare and simulate and writes DIR/report.html, report.md,
// report.json and every figure as a PNG beside them.
void AddReportCommand(CLI::App& app, int& exit_code);

}  // namespace thrustspace::cli
