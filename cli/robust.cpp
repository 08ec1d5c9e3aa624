#include "cli/robust.h"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/atomic_file.h"
#include "cli/internal/mpi_runner.h"
#include "cli/json_util.h"
#include "cli/layout_options.h"
#include "cli/output_guard.h"
#include "cli/present/robust.h"
#include "cli/shard_file.h"
#include "cli/shared_options.h"
#include "geom/audit.h"
#include "geom/input_error.h"

namespace thrustspace::cli {
namespace {

using nlohmann::json;

struct RobustOptions {
  LayoutOptions layout;
  std::string fail;
  std::string space = "torque";
  std::optional<double> sphere;
  int max_failures = 0;
  long long samples = 1000;
  uint64_t seed = 1;
  std::string distribution = "uniform";
  double gap = 0.01;
  bool no_margins = false;
  std::string jsonl;
  int threads = 0;
  bool json = false;
  bool strict = false;
  std::string shard;       // "I/N": only part I of N of the Monte Carlo samples, into shard_out
  std::string shard_out;   // the shard file
  bool mpi = false;        // the Monte Carlo samples over the MPI ranks
  std::string checkpoint;  // save the Monte Carlo's completed parts here; a rerun continues
};

// The options that decide the command's output (not --threads, --shard, --mpi).
json OptionsJson(const RobustOptions& o) {
  json options = {{"layout", o.layout.path},
                  {"mode", o.layout.mode},
                  {"fail", o.fail},
                  {"space", o.space},
                  {"sphere", Optional(o.sphere)},
                  {"max_failures", o.max_failures},
                  {"samples", o.samples},
                  {"seed", o.seed},
                  {"distribution", o.distribution},
                  {"gap", o.gap},
                  {"no_margins", o.no_margins},
                  {"jsonl", o.jsonl},
                  {"json", o.json},
                  {"strict", o.strict}};
  AddSceneOptionsJson(options, o.layout.scene);
  return options;
}

RobustOptions OptionsFromJson(const json& j) {
  RobustOptions o;
  o.layout.path = j.at("layout").get<std::string>();
  o.layout.scene = SceneOptionsFromJson(j);
  o.layout.mode = j.at("mode").get<std::string>();
  o.fail = j.at("fail").get<std::string>();
  o.space = j.at("space").get<std::string>();
  o.sphere = OptionalField<double>(j, "sphere");
  o.max_failures = j.at("max_failures").get<int>();
  o.samples = j.at("samples").get<long long>();
  o.seed = j.at("seed").get<uint64_t>();
  o.distribution = j.at("distribution").get<std::string>();
  o.gap = j.at("gap").get<double>();
  o.no_margins = j.at("no_margins").get<bool>();
  o.jsonl = j.at("jsonl").get<std::string>();
  o.json = j.at("json").get<bool>();
  o.strict = j.at("strict").get<bool>();
  return o;
}

// The layout (failures applied) and the request the options make.
struct Prepared {
  geom::Layout layout;
  RobustRequest request;
};

Prepared Prepare(const RobustOptions& o) {
  const geom::Layout loaded = o.layout.Load();
  const SelectedFailures selected = SelectFailures(loaded, o.fail);
  if (!selected.stuck_on.empty()) {
    throw geom::InputError("--fail", "",
                           "thrusters off or degraded (the guarantee is over the realisations of "
                           "the jets still commanded; ams --fail gives a stuck jet's shifted set)",
                           "a thruster stuck on");
  }
  Prepared p{selected.layout, {}};
  RobustRequest& request = p.request;
  request.space = geom::parse_space(o.space, "--space");
  request.failed = selected.failed;
  request.sphere = ResolveSphere(o.sphere, selected.layout, request.space);
  request.max_failures = o.max_failures;
  request.samples = o.samples;
  request.seed = o.seed;
  request.distribution =
      geom::parse_thrust_error_distribution(o.distribution, "--thrust-distribution");
  request.relative_gap = o.gap;
  request.margins = !o.no_margins;
  request.threads = o.threads;
  if (!o.jsonl.empty() && o.max_failures == 0) {
    throw geom::InputError("--jsonl", "", "--max-failures K >= 1 beside it (one record per subset)",
                           "no --max-failures");
  }
  return p;
}

// Samples [first, first + count) of the run's Monte Carlo.
geom::MonteCarloResult MonteCarloPart(const Prepared& p, uint64_t first, uint64_t count) {
  geom::MonteCarloOptions mc;
  mc.space = p.request.space;
  mc.failed = p.request.failed;
  mc.samples = static_cast<long long>(count);
  mc.first_sample = first;
  mc.seed = p.request.seed;
  mc.distribution = p.request.distribution;
  mc.sphere_radius = p.request.sphere.radius;
  mc.threads = p.request.threads;
  return geom::monte_carlo(p.layout, mc);
}

std::string SampleLine(const geom::MonteCarloResult& mc, std::size_t k) {
  return json::array({mc.inscribed_radius[k], mc.volume[k], mc.sample_covered[k] ? 1 : 0}).dump() +
         "\n";
}

void AddSampleLine(geom::MonteCarloResult& mc, const std::string& line) {
  const json j = json::parse(line);
  mc.inscribed_radius.push_back(j.at(0).get<double>());
  mc.volume.push_back(j.at(1).get<double>());
  mc.sample_covered.push_back(j.at(2).get<int>() == 1 ? 1 : 0);
}

// The outputs as the command writes them (--jsonl, then --json or the text); its exit code.
int WriteRobust(const RobustOptions& o, const RobustRun& run, std::unique_ptr<AtomicFile> jsonl) {
  if (jsonl) {
    for (const geom::RobustSubset& s : run.subsets) {
      jsonl->stream() << RobustSubsetJson(run.layout, s).dump() << "\n";
    }
    jsonl->Commit();
  }
  if (o.json) {
    std::cout << RobustJson(run).dump(2) << "\n";
  } else {
    std::cout << RobustText(run);
  }
  const bool guaranteed =
      run.bracket.verdict && *run.bracket.verdict == geom::RobustVerdict::kGuaranteed;
  return o.strict && run.bracket.verdict && !guaranteed ? 1 : 0;
}

// The run without its Monte Carlo (computed here), then the given one applied: what a merge of
// shards and rank 0 of --mpi write.
int FinishWithMonteCarlo(const RobustOptions& o, const Prepared& p,
                         std::vector<geom::MonteCarloResult> parts,
                         std::unique_ptr<AtomicFile> jsonl) {
  RobustRequest without = p.request;
  without.samples = 0;
  RobustRun run = RunRobust(p.layout, without);
  run.request.samples = p.request.samples;
  std::vector<geom::MonteCarloResult> filled;
  for (geom::MonteCarloResult& part : parts) {
    if (!part.inscribed_radius.empty()) filled.push_back(std::move(part));
  }
  if (!filled.empty()) {
    ApplyMonteCarlo(
        run, geom::merge_monte_carlo(p.layout, filled, p.request.seed, p.request.distribution));
  }
  return WriteRobust(o, run, std::move(jsonl));
}

int RunShard(const RobustOptions& o, const Prepared& p) {
  if (o.shard_out.empty())
    throw geom::InputError("--shard-out", "", "the shard file to write beside --shard", "nothing");
  const auto [shard, shards] = ParseShard(o.shard);
  const uint64_t total = static_cast<uint64_t>(o.samples);
  const auto range = geom::audit_shard_range(total, shard, shards);
  AtomicFile file(o.shard_out);
  const auto start = std::chrono::steady_clock::now();
  geom::MonteCarloResult part;
  part.first_sample = range.first;
  if (range.second > range.first) part = MonteCarloPart(p, range.first, range.second - range.first);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  file.stream() << json{{"format", kShardFormat},
                        {"command", "robust"},
                        {"options", OptionsJson(o)},
                        {"input_fnv1a64", FileFingerprint(o.layout.path)},
                        {"shard", shard},
                        {"shards", shards},
                        {"range", {range.first, range.second}},
                        {"total", total},
                        {"records", true}}
                       .dump()
                << "\n";
  Fnv1a checksum;
  for (std::size_t k = 0; k < part.inscribed_radius.size(); ++k) {
    const std::string line = SampleLine(part, k);
    checksum.Add(line);
    file.stream() << line;
  }
  file.stream() << json{{"summary", {{"first_sample", range.first}}},
                        {"records", part.inscribed_radius.size()},
                        {"records_fnv1a64", checksum.Hex()},
                        {"seconds", seconds}}
                       .dump()
                << "\n";
  file.Commit();
  const json out = {{"shard", shard},
                    {"shards", shards},
                    {"range", {range.first, range.second}},
                    {"file", o.shard_out}};
  if (o.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    std::printf("robust shard %d/%d: Monte Carlo samples [%llu, %llu) of %llu -> %s\n", shard,
                shards, static_cast<unsigned long long>(range.first),
                static_cast<unsigned long long>(range.second),
                static_cast<unsigned long long>(total), o.shard_out.c_str());
  }
  return 0;
}

int RunMpi(const RobustOptions& o, const Prepared& p) {
  internal::MpiRunner& mpi = LoadMpiRunner("robust --mpi");
  const bool lead = mpi.Rank() == 0;
  std::unique_ptr<AtomicFile> jsonl;
  if (lead && !o.jsonl.empty()) jsonl = std::make_unique<AtomicFile>(o.jsonl);
  const uint64_t total = static_cast<uint64_t>(o.samples);
  const int pieces = 8 * mpi.Size();
  const auto compute = [&](uint64_t piece) -> std::string {
    try {
      const auto range = geom::audit_shard_range(total, static_cast<int>(piece), pieces);
      std::string bytes;
      if (range.second > range.first) {
        const geom::MonteCarloResult part =
            MonteCarloPart(p, range.first, range.second - range.first);
        for (std::size_t k = 0; k < part.inscribed_radius.size(); ++k) bytes += SampleLine(part, k);
      }
      return bytes;
    } catch (const std::exception& error) {
      std::cerr << "error: robust --mpi, rank " << mpi.Rank() << ": " << error.what() << "\n";
      mpi.Abort(4);
    }
    return {};  // not reached
  };
  std::vector<geom::MonteCarloResult> parts;
  const auto consume = [&](uint64_t piece, std::string&& bytes) {
    geom::MonteCarloResult part;
    part.first_sample = geom::audit_shard_range(total, static_cast<int>(piece), pieces).first;
    std::istringstream in(bytes);
    for (std::string line; std::getline(in, line);) AddSampleLine(part, line);
    parts.push_back(std::move(part));
  };
  mpi.Run(static_cast<uint64_t>(pieces), compute, consume);
  if (!lead) return 0;
  return FinishWithMonteCarlo(o, p, std::move(parts), std::move(jsonl));
}

// --checkpoint FILE: the Monte Carlo samples in kCheckpointParts consecutive parts (the shards'
// partition), each saved as one flushed line of its samples (every digit) once computed; a rerun
// of the same command takes the complete parts, computes the rest and writes the outputs as
// `merge` does, the uninterrupted run's byte for byte; FILE is removed once they are written.
// Interrupted, it writes no output (PartCheckpoint: the test aid THRUSTSPACE_STOP_AFTER_PIECES).
constexpr int kCheckpointParts = 16;

int RunCheckpointed(const RobustOptions& o, const Prepared& p) {
  std::unique_ptr<AtomicFile> jsonl;
  if (!o.jsonl.empty()) jsonl = std::make_unique<AtomicFile>(o.jsonl);  // a bad path fails first
  const uint64_t total = static_cast<uint64_t>(o.samples);
  const json header = {{"format", "thrustspace-checkpoint/1"},
                       {"command", "robust"},
                       {"options", OptionsJson(o)},
                       {"input_fnv1a64", FileFingerprint(o.layout.path)},
                       {"parts", kCheckpointParts}};
  std::vector<geom::MonteCarloResult> parts;
  const auto range_of = [&](std::size_t part) {
    return geom::audit_shard_range(total, static_cast<int>(part), kCheckpointParts);
  };
  PartCheckpoint checkpoint(o.checkpoint, header, "this robust run", [&](const json& j) {
    if (!j.is_object() || !j.contains("part") || !j["part"].is_number_integer() ||
        j["part"].get<int>() != static_cast<int>(parts.size()) || !j.contains("samples") ||
        !j["samples"].is_array()) {
      return false;
    }
    const auto range = range_of(parts.size());
    if (j["samples"].size() != range.second - range.first) return false;
    geom::MonteCarloResult part;
    part.first_sample = range.first;
    try {
      for (const json& sample : j["samples"]) AddSampleLine(part, sample.dump());
    } catch (const json::exception&) {
      return false;
    }
    parts.push_back(std::move(part));
    return true;
  });
  if (!parts.empty()) {
    std::cerr << "robust: resuming from " << o.checkpoint << ": " << parts.size() << " of "
              << kCheckpointParts << " parts done (" << range_of(parts.size() - 1).second << " of "
              << total << " samples)\n";
  }
  for (std::size_t i = parts.size(); i < static_cast<std::size_t>(kCheckpointParts); ++i) {
    const auto range = range_of(i);
    geom::MonteCarloResult part;
    part.first_sample = range.first;
    if (!checkpoint.StopRequested(parts.size()) && range.second > range.first) {
      part = MonteCarloPart(p, range.first, range.second - range.first);
    }
    if (checkpoint.StopRequested(parts.size()) || CaughtSignal() != 0) {
      std::cerr << "interrupted: no output files written; " << parts.size() << " of "
                << kCheckpointParts << " parts (" << range.first << " of " << total
                << " samples) saved in " << o.checkpoint
                << " (rerun the same command to continue)\n";
      return 128 + (CaughtSignal() != 0 ? CaughtSignal() : SIGINT);
    }
    json samples = json::array();
    for (std::size_t k = 0; k < part.inscribed_radius.size(); ++k) {
      samples.push_back(json::parse(SampleLine(part, k)));
    }
    checkpoint.Append({{"part", i}, {"samples", samples}});
    parts.push_back(std::move(part));
  }
  const int code = FinishWithMonteCarlo(o, p, std::move(parts), std::move(jsonl));
  checkpoint.Remove();
  return code;
}

int Run(const RobustOptions& o) {
  if (!o.shard_out.empty() && o.shard.empty())
    throw geom::InputError("--shard-out", "", "--shard I/N beside it", "no --shard");
  if ((!o.shard.empty() || o.mpi) && o.samples == 0) {
    throw geom::InputError(o.mpi ? "--mpi" : "--shard", "",
                           "Monte Carlo samples to spread (--samples N >= 1)", "--samples 0");
  }
  if (!o.shard.empty() && o.mpi)
    throw geom::InputError("--mpi", "", "no --shard beside --mpi", "--shard");
  if (!o.checkpoint.empty() && (!o.shard.empty() || o.mpi || o.samples == 0)) {
    throw geom::InputError("--checkpoint", "",
                           "Monte Carlo samples (--samples N >= 1), and no --shard or --mpi "
                           "beside it",
                           o.samples == 0 ? "--samples 0" : (o.mpi ? "--mpi" : "--shard"));
  }
  const Prepared p = Prepare(o);
  if (!o.checkpoint.empty()) return RunCheckpointed(o, p);
  if (!o.shard.empty()) return RunShard(o, p);
  if (o.mpi) return RunMpi(o, p);
  // Output files are opened before the work so that a bad path fails fast; committed at the end.
  std::unique_ptr<AtomicFile> jsonl;
  if (!o.jsonl.empty()) jsonl = std::make_unique<AtomicFile>(o.jsonl);
  return WriteRobust(o, RunRobust(p.layout, p.request), std::move(jsonl));
}

}  // namespace

// `merge` of robust Monte Carlo shards (checked by ReadShardSet), in shard order.
int MergeRobustShards(const std::vector<const ShardFile*>& shards) {
  const ShardFile& first = *shards.front();
  const RobustOptions o = OptionsFromJson(first.header.at("options"));
  if (FileFingerprint(o.layout.path) != first.header.at("input_fnv1a64").get<std::string>()) {
    throw geom::InputError(o.layout.path, "",
                           "the layout the shards were computed from (fingerprint " +
                               first.header.at("input_fnv1a64").get<std::string>() + ")",
                           "a file that has changed since");
  }
  const Prepared p = Prepare(o);
  std::unique_ptr<AtomicFile> jsonl;
  if (!o.jsonl.empty()) jsonl = std::make_unique<AtomicFile>(o.jsonl);
  std::vector<geom::MonteCarloResult> parts;
  for (const ShardFile* f : shards) {
    geom::MonteCarloResult part;
    part.first_sample = f->footer.at("summary").at("first_sample").get<uint64_t>();
    ForEachRecordLine(*f, [&](const std::string& line) { AddSampleLine(part, line); });
    parts.push_back(std::move(part));
  }
  return FinishWithMonteCarlo(o, p, std::move(parts), std::move(jsonl));
}

void AddRobustCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<RobustOptions>();
  CLI::App* command = app.add_subcommand(
      "robust",
      "what the layout guarantees under its uncertainty (layout key `uncertainty`): a certified "
      "bracket on the largest sphere inside every realisation's attainable set, tolerance margins, "
      "Monte Carlo dispersions");
  o->layout.AddTo(*command);
  AddFailOption(command, o->fail);
  AddSpaceOption(command, o->space, true);
  AddSphereOption(command, o->sphere);
  command
      ->add_option("--max-failures", o->max_failures,
                   "also bracket every failure subset of at most K thrusters, and give the "
                   "margins after any K (default 0)")
      ->check(CLI::Range(0, 8));
  command
      ->add_option("--samples", o->samples,
                   "Monte Carlo realisations, each's exact attainable set (default 1000; 0: none)")
      ->check(CLI::Range(0LL, 100000000LL));
  command->add_option("--seed", o->seed, "Monte Carlo seed (default 1)");
  command
      ->add_option("--thrust-distribution", o->distribution,
                   "Monte Carlo thrust error: uniform (default) or gaussian (sigma a third of the "
                   "bound, cut at the bound)")
      ->check(CLI::IsMember({"uniform", "gaussian"}));
  command
      ->add_option("--gap", o->gap,
                   "refine the bracket until its gap is at most this share of the radius "
                   "(default 0.01)")
      ->check(CLI::Range(1e-6, 1.0));
  command->add_flag("--no-margins", o->no_margins, "skip the tolerance margins");
  command->add_option("--jsonl", o->jsonl,
                      "write one JSON object per failure subset (with --max-failures)");
  AddThreadsOption(command, o->threads, "the subsets, margins and Monte Carlo");
  AddJsonFlag(command, o->json);
  AddStrictFlag(command, o->strict, "the required sphere is not guaranteed");
  command->add_option("--shard", o->shard,
                      "only part I (0-based) of N of the Monte Carlo samples, into --shard-out; "
                      "`thrustspace merge` writes the whole command's output");
  command->add_option("--shard-out", o->shard_out, "the shard file --shard writes (atomically)");
  command->add_flag("--mpi", o->mpi,
                    "under mpirun: the Monte Carlo samples over the ranks (rank 0 writes)");
  command->add_option("--checkpoint", o->checkpoint,
                      "save the Monte Carlo's completed parts in this file; the same command "
                      "rerun continues from it");
  command->callback([o, &exit_code] { exit_code = Run(*o); });
}

}  // namespace thrustspace::cli
