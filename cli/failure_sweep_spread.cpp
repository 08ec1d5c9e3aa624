#include "cli/failure_sweep_spread.h"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "cli/atomic_file.h"
#include "cli/internal/mpi_runner.h"
#include "cli/json_util.h"
#include "cli/layout_options.h"
#include "cli/output_folder.h"
#include "cli/output_guard.h"
#include "geom/input_error.h"

namespace thrustspace::cli {
namespace {

using nlohmann::json;
namespace sim = alloc::sim;

// The options that decide the sweep's output (not --threads, --shard, --policy-cache).
json JobJson(const SweepJob& job, int max_failures, const std::optional<double>& sphere) {
  json options = {{"layout", job.layout_path},
                  {"mode", job.mode},
                  {"scenario", job.scenario},
                  {"max_failures", max_failures},
                  {"sphere_radius", Optional(sphere)},
                  {"controller", job.text.controller},
                  {"criterion", job.text.criterion},
                  {"sphere_source", job.text.sphere_source},
                  {"out", job.out},
                  {"json", job.json},
                  {"strict", job.strict}};
  AddSceneOptionsJson(options, job.scene);
  return options;
}

SweepJob JobFromJson(const std::string& command, const json& j) {
  SweepJob job;
  job.command = command;
  job.layout_path = j.at("layout").get<std::string>();
  job.scene = SceneOptionsFromJson(j);
  job.mode = j.at("mode").get<std::string>();
  job.scenario = j.at("scenario");
  job.text = {command, j.at("controller").get<std::string>(), j.at("criterion").get<std::string>(),
              j.at("sphere_source").get<std::string>()};
  job.out = j.at("out").get<std::string>();
  job.json = j.at("json").get<bool>();
  job.strict = j.at("strict").get<bool>();
  return job;
}

// A run with every digit (doubles as JSON numbers read back exactly).
json RunLine(const sim::FailureRun& r) {
  return {{"failed", r.failed},
          {"passed", r.passed},
          {"reason", r.reason},
          {"settling_time_s", Optional(r.settling_time_s)},
          {"duration_s", r.duration_s},
          {"final_error_deg", r.final_error_deg},
          {"max_error_deg", r.max_error_deg},
          {"propellant_kg", r.propellant_kg},
          {"impulse_Ns", r.impulse_Ns},
          {"final_position_error_m", Optional(r.final_position_error_m)},
          {"saturation_fraction", r.saturation_fraction},
          {"max_rate_radps", r.max_rate_radps},
          {"w_mf_failure", Optional(r.w_mf_failure)},
          {"diagnosis", r.diagnosis},
          {"static_active", r.static_active},
          {"static_radius_Nm", r.static_radius_Nm},
          {"static_covered", Optional(r.static_covered)}};
}

sim::FailureRun RunFromLine(const json& j) {
  sim::FailureRun r;
  r.failed = j.at("failed").get<std::vector<int>>();
  r.passed = j.at("passed").get<bool>();
  r.reason = j.at("reason").get<std::string>();
  r.settling_time_s = OptionalField<double>(j, "settling_time_s");
  r.duration_s = j.at("duration_s").get<double>();
  r.final_error_deg = j.at("final_error_deg").get<double>();
  r.max_error_deg = j.at("max_error_deg").get<double>();
  r.propellant_kg = j.at("propellant_kg").get<double>();
  r.impulse_Ns = j.at("impulse_Ns").get<double>();
  r.final_position_error_m = OptionalField<double>(j, "final_position_error_m");
  r.saturation_fraction = j.at("saturation_fraction").get<double>();
  r.max_rate_radps = j.at("max_rate_radps").get<double>();
  if (!j.at("w_mf_failure").is_null()) r.w_mf_failure = j.at("w_mf_failure").get<double>();
  r.diagnosis = j.at("diagnosis").get<std::string>();
  r.static_active = j.at("static_active").get<bool>();
  r.static_radius_Nm = j.at("static_radius_Nm").get<double>();
  r.static_covered = OptionalField<bool>(j, "static_covered");
  return r;
}

// A part's header facts: where it starts among how many runs, in which space.
json PartJson(const sim::FailureSweep& part) {
  return {{"first_run", part.first_run},       {"runs", part.runs.size()},
          {"total_runs", part.total_runs},     {"space", part.space},
          {"max_failures", part.max_failures}, {"sphere_radius", Optional(part.sphere_radius)}};
}

sim::FailureSweep PartFromJson(const json& j) {
  sim::FailureSweep part;
  part.first_run = j.at("first_run").get<std::size_t>();
  part.total_runs = j.at("total_runs").get<std::size_t>();
  part.space = j.at("space").get<std::string>();
  part.max_failures = j.at("max_failures").get<int>();
  part.sphere_radius = OptionalField<double>(j, "sphere_radius");
  return part;
}

int WriteShard(const SweepJob& job, const SweepSpread& spread, sim::FailureSweepOptions options,
               const std::function<sim::FailureSweep(const sim::FailureSweepOptions&)>& fly) {
  if (spread.shard_out.empty())
    throw geom::InputError("--shard-out", "", "the shard file to write beside --shard", "nothing");
  const auto [shard, shards] = ParseShard(spread.shard);
  options.part = shard;
  options.parts = shards;
  AtomicFile file(spread.shard_out);  // a bad path fails before any run
  const auto start = std::chrono::steady_clock::now();
  const sim::FailureSweep part = fly(options);
  if (CaughtSignal() != 0) {
    std::cerr << "interrupted: no output files written\n";
    return 128 + CaughtSignal();
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  file.stream() << json{{"format", kShardFormat},
                        {"command", job.command},
                        {"options", JobJson(job, options.max_failures, options.sphere_radius)},
                        {"input_fnv1a64", FileFingerprint(job.layout_path)},
                        {"shard", shard},
                        {"shards", shards},
                        {"range", {part.first_run, part.first_run + part.runs.size()}},
                        {"total", part.total_runs},
                        {"records", true}}
                       .dump()
                << "\n";
  Fnv1a checksum;
  for (const sim::FailureRun& run : part.runs) {
    const std::string line = RunLine(run).dump() + "\n";
    checksum.Add(line);
    file.stream() << line;
  }
  file.stream() << json{{"summary", PartJson(part)},
                        {"records", part.runs.size()},
                        {"records_fnv1a64", checksum.Hex()},
                        {"seconds", seconds}}
                       .dump()
                << "\n";
  file.Commit();
  const json out = {{"shard", shard},
                    {"shards", shards},
                    {"range", {part.first_run, part.first_run + part.runs.size()}},
                    {"runs", part.runs.size()},
                    {"file", spread.shard_out}};
  if (job.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    std::printf("%s --fail-all shard %d/%d: runs [%zu, %zu) of %zu -> %s\n", job.command.c_str(),
                shard, shards, part.first_run, part.first_run + part.runs.size(), part.total_runs,
                spread.shard_out.c_str());
  }
  return 0;
}

int RunOverMpi(const SweepJob& job, const geom::Layout& layout, sim::FailureSweepOptions options,
               const std::function<sim::FailureSweep(const sim::FailureSweepOptions&)>& fly) {
  internal::MpiRunner& mpi = LoadMpiRunner(job.command + " --fail-all --mpi");
  const bool lead = mpi.Rank() == 0;
  std::unique_ptr<OutputFolder> folder;
  if (lead) folder = std::make_unique<OutputFolder>(job.out, "--out");
  // Parts: 8 per rank (runs differ in cost: a diverging run ends early); parts past the number
  // of runs are empty.
  const int parts = 8 * mpi.Size();
  options.progress = nullptr;
  const auto compute = [&](uint64_t piece) -> std::string {
    try {
      sim::FailureSweepOptions part = options;
      part.part = static_cast<int>(piece);
      part.parts = parts;
      const sim::FailureSweep swept = fly(part);
      std::string bytes = PartJson(swept).dump() + "\n";
      for (const sim::FailureRun& run : swept.runs) bytes += RunLine(run).dump() + "\n";
      return bytes;
    } catch (const std::exception& error) {
      std::cerr << "error: " << job.command << " --fail-all --mpi, rank " << mpi.Rank() << ": "
                << error.what() << "\n";
      mpi.Abort(4);
    }
    return {};  // not reached
  };
  std::vector<sim::FailureSweep> swept;
  const auto consume = [&](uint64_t, std::string&& bytes) {
    std::istringstream in(bytes);
    std::string line;
    std::getline(in, line);
    swept.push_back(PartFromJson(json::parse(line)));
    while (std::getline(in, line)) swept.back().runs.push_back(RunFromLine(json::parse(line)));
  };
  mpi.Run(static_cast<uint64_t>(parts), compute, consume);
  if (!lead) return 0;
  const sim::FailureSweep sweep = sim::merge_failure_sweeps(swept);
  return WriteFailureSweep(*folder, layout, sweep, job.out, job.scenario, job.text, job.json,
                           job.strict);
}

// --checkpoint FILE: the runs in kCheckpointParts consecutive parts (the shards' partition),
// flown in order; after each part its summary and runs are appended to FILE as one line and
// flushed. A rerun of the same command (line 1: the same command, options and layout) reads the
// complete parts (a line cut short by a kill is dropped), flies the rest and writes the folder
// from all of them as `merge` does, the uninterrupted run's byte for byte; the checkpoint is
// removed once the folder is written. Interrupted, it leaves no output.
// THRUSTSPACE_STOP_AFTER_PIECES=K (a test aid) stops as if interrupted once K parts are saved.
constexpr int kCheckpointParts = 16;

int RunCheckpointed(const SweepJob& job, const geom::Layout& layout, const std::string& path,
                    sim::FailureSweepOptions options,
                    const std::function<sim::FailureSweep(const sim::FailureSweepOptions&)>& fly) {
  const json header = {{"format", "thrustspace-checkpoint/1"},
                       {"command", job.command + " --fail-all"},
                       {"options", JobJson(job, options.max_failures, options.sphere_radius)},
                       {"input_fnv1a64", FileFingerprint(job.layout_path)},
                       {"parts", kCheckpointParts}};
  OutputFolder folder(job.out, "--out");  // a bad --out fails before any run
  std::vector<sim::FailureSweep> parts;
  std::size_t runs_done = 0;
  PartCheckpoint checkpoint(path, header, "this sweep", [&](const json& j) {
    if (!j.is_object() || !j.contains("part") || !j["part"].is_number_integer() ||
        j["part"].get<int>() != static_cast<int>(parts.size()) || !j.contains("summary") ||
        !j.contains("runs") || !j["runs"].is_array()) {
      return false;
    }
    try {
      sim::FailureSweep part = PartFromJson(j["summary"]);
      for (const json& run : j["runs"]) part.runs.push_back(RunFromLine(run));
      runs_done += part.runs.size();
      parts.push_back(std::move(part));
    } catch (const json::exception&) {
      return false;
    }
    return true;
  });
  if (!parts.empty()) {
    std::cerr << job.command << " --fail-all: resuming from " << path << ": " << parts.size()
              << " of " << kCheckpointParts << " parts done (" << runs_done << " runs)\n";
  }
  options.progress = nullptr;  // a part's progress is not the run's
  for (int i = static_cast<int>(parts.size()); i < kCheckpointParts; ++i) {
    sim::FailureSweep swept;
    if (!checkpoint.StopRequested(parts.size())) {
      sim::FailureSweepOptions part = options;
      part.part = i;
      part.parts = kCheckpointParts;
      swept = fly(part);
    }
    if (checkpoint.StopRequested(parts.size()) || CaughtSignal() != 0) {
      std::cerr << "interrupted: no output files written; " << parts.size() << " of "
                << kCheckpointParts << " parts (" << runs_done << " runs) saved in " << path
                << " (rerun the same command to continue)\n";
      return 128 + (CaughtSignal() != 0 ? CaughtSignal() : SIGINT);
    }
    json runs = json::array();
    for (const sim::FailureRun& run : swept.runs) runs.push_back(RunLine(run));
    checkpoint.Append({{"part", i}, {"summary", PartJson(swept)}, {"runs", runs}});
    runs_done += swept.runs.size();
    parts.push_back(std::move(swept));
  }
  const sim::FailureSweep sweep = sim::merge_failure_sweeps(parts);
  const int code = WriteFailureSweep(folder, layout, sweep, job.out, job.scenario, job.text,
                                     job.json, job.strict);
  checkpoint.Remove();
  return code;
}

}  // namespace

void AddSweepSpreadOptions(CLI::App& command, SweepSpread& spread) {
  command.add_option("--shard", spread.shard,
                     "with --fail-all: fly only part I (0-based) of N of the runs, into "
                     "--shard-out; `thrustspace merge` joins the parts");
  command.add_option("--shard-out", spread.shard_out, "the shard file --shard writes (atomically)");
  command.add_flag("--mpi", spread.mpi,
                   "with --fail-all, under mpirun: spread the runs over the ranks (rank 0 "
                   "writes --out)");
  command.add_option("--checkpoint", spread.checkpoint,
                     "with --fail-all: save each completed part of the runs in this file; the "
                     "same command rerun continues from it");
}

SweepJob MakeSweepJob(const std::string& command, const LayoutOptions& layout,
                      const std::string& out, bool json, bool strict) {
  SweepJob job;
  job.command = command;
  job.layout_path = layout.path;
  job.scene = layout.scene;
  job.mode = layout.mode;
  job.out = out;
  job.json = json;
  job.strict = strict;
  return job;
}

void RequireFailAllForSpread(const SweepSpread& spread) {
  if (!spread.shard.empty() || !spread.shard_out.empty() || spread.mpi ||
      !spread.checkpoint.empty()) {
    throw geom::InputError(spread.mpi                   ? "--mpi"
                           : !spread.checkpoint.empty() ? "--checkpoint"
                                                        : "--shard",
                           "", "--fail-all K beside it (one run has nothing to spread)",
                           "no --fail-all");
  }
}

int RunFailureSweep(const SweepJob& job, const geom::Layout& layout, const SweepSpread& spread,
                    sim::FailureSweepOptions options,
                    const std::function<sim::FailureSweep(const sim::FailureSweepOptions&)>& fly) {
  if (!spread.shard_out.empty() && spread.shard.empty())
    throw geom::InputError("--shard-out", "", "--shard I/N beside it", "no --shard");
  if (!spread.shard.empty() && spread.mpi)
    throw geom::InputError("--mpi", "", "no --shard beside --mpi", "--shard");
  if (!spread.checkpoint.empty()) {
    if (!spread.shard.empty() || spread.mpi) {
      throw geom::InputError("--checkpoint", "", "no --shard or --mpi beside it",
                             spread.mpi ? "--mpi" : "--shard");
    }
    return RunCheckpointed(job, layout, spread.checkpoint, options, fly);
  }
  if (!spread.shard.empty()) return WriteShard(job, spread, options, fly);
  if (spread.mpi) return RunOverMpi(job, layout, options, fly);
  OutputFolder folder(job.out, "--out");
  const sim::FailureSweep sweep = fly(options);
  return WriteFailureSweep(folder, layout, sweep, job.out, job.scenario, job.text, job.json,
                           job.strict);
}

int MergeFailureSweepShards(const std::vector<const ShardFile*>& shards) {
  const ShardFile& first = *shards.front();
  const std::string command = first.header.at("command").get<std::string>();
  if (command != "simulate" && command != "simulate-6dof") {
    throw geom::InputError(first.path, "command", "audit, simulate or simulate-6dof",
                           "\"" + command + "\"");
  }
  const SweepJob job = JobFromJson(command, first.header.at("options"));
  if (FileFingerprint(job.layout_path) != first.header.at("input_fnv1a64").get<std::string>()) {
    throw geom::InputError(job.layout_path, "",
                           "the layout the shards were computed from (fingerprint " +
                               first.header.at("input_fnv1a64").get<std::string>() + ")",
                           "a file that has changed since");
  }
  const geom::Layout layout = LoadLayout(job.layout_path, job.scene, job.mode);
  OutputFolder folder(job.out, "--out");
  std::vector<sim::FailureSweep> parts;
  for (const ShardFile* f : shards) {
    parts.push_back(PartFromJson(f->footer.at("summary")));
    ForEachRecordLine(*f, [&](const std::string& line) {
      parts.back().runs.push_back(RunFromLine(json::parse(line)));
    });
  }
  const sim::FailureSweep sweep = sim::merge_failure_sweeps(parts);
  return WriteFailureSweep(folder, layout, sweep, job.out, job.scenario, job.text, job.json,
                           job.strict);
}

}  // namespace thrustspace::cli
