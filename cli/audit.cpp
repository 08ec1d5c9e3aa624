#include "cli/audit.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "cli/atomic_file.h"
#include "cli/audit_events.h"
#include "cli/audit_pure.h"
#include "cli/failure_sweep_spread.h"
#include "cli/internal/mpi_runner.h"
#include "cli/json_util.h"
#include "cli/layout_options.h"
#include "cli/output_guard.h"
#include "cli/present/plots.h"
#include "cli/present/robust.h"
#include "cli/progress.h"
#include "cli/report.h"
#include "cli/robust.h"
#include "cli/shard_file.h"
#include "cli/shared_options.h"
#include "geom/audit.h"
#include "geom/input_error.h"
#include "geom/json_reader.h"
#include "geom/layout_json.h"
#include "geom/plugin.h"
#include "geom/redundancy.h"

namespace thrustspace::cli {
namespace {

using nlohmann::json;

struct AuditCommandOptions {
  std::vector<std::string> layouts;
  geom::SceneOptions scene;
  std::optional<int> max_failures;
  bool allow_long = false;
  std::string space = "torque";
  std::optional<double> sphere;
  std::optional<int> tolerate;
  double force_scale_m = 1.0;
  std::string jsonl;
  std::string csv;
  std::string plot;
  int threads = 0;
  bool verify = false;
  std::optional<uint64_t> verify_sample;
  unsigned seed = 1;
  bool json = false;
  bool strict = false;
  std::optional<std::string> pure;
  std::string mode;
  bool space_or_scale_given = false;
  bool uncertain = false;
  std::string shard;       // "I/N": only shard I (0-based) of N, into shard_out
  std::string shard_out;   // the shard file (thrustspace-shard/1)
  bool mpi = false;        // spread the subsets over the MPI ranks (mpirun -np P)
  std::string checkpoint;  // save completed pieces here; a rerun continues from them
};

json RecordJson(const geom::Layout& layout, const geom::SubsetRecord& r) {
  return {{"failed", Ids(layout, geom::mask_indices(r.failed))},
          {"active", r.active},
          {"redundancy_level", r.redundancy_level},
          {"ams_volume", r.ams_volume},
          {"inscribed_radius", r.inscribed_radius},
          {"covered", Optional(r.covered)}};
}

std::string RecordCsv(const geom::Layout& layout, const geom::SubsetRecord& r) {
  std::string ids;
  for (int i : geom::mask_indices(r.failed))
    ids += (ids.empty() ? "" : " ") + layout.thrusters[i].id;
  char numbers[96];
  std::snprintf(numbers, sizeof numbers, "%.17g,%.17g", r.ams_volume, r.inscribed_radius);
  return "\"" + ids + "\"," + std::to_string(r.failures) + "," + (r.active ? "true" : "false") +
         "," + std::to_string(r.redundancy_level) + "," + numbers + "," +
         (r.covered ? (*r.covered ? "true" : "false") : "") + "\n";
}

struct Verification {
  uint64_t checked = 0;
  uint64_t mismatches = 0;
  std::string first;
};

Verification Verify(const geom::Layout& layout, const geom::AuditOptions& options,
                    const std::vector<geom::SubsetRecord>& records, std::optional<uint64_t> sample,
                    unsigned seed) {
  Verification v;
  const geom::SubsetRecord nominal = geom::exact_subset_record(layout, options, 0);
  const std::vector<std::size_t> picks = VerifyPicks(records.size(), sample, seed);
  Progress progress("verify", "subsets");
  for (std::size_t k : picks) {
    const geom::SubsetRecord exact = geom::exact_subset_record(layout, options, records[k].failed);
    const std::string diff =
        geom::compare_records(records[k], exact, nominal.ams_volume, nominal.inscribed_radius);
    ++v.checked;
    if (!diff.empty()) {
      ++v.mismatches;
      if (v.first.empty()) {
        v.first = "subset " + IdList(layout, geom::mask_indices(records[k].failed)) + ": " + diff;
      }
    }
    progress.Update(v.checked, picks.size());
    if (CaughtSignal() != 0) break;
  }
  progress.Finish();
  return v;
}

// The fault-tolerance verdict of a subset audit (failures = thrusters off): the largest k such
// that every subset of at most k failures keeps the sphere (or, without one, stays active).
struct FaultToleranceVerdict {
  int level = -1;
  std::optional<uint64_t> counterexample;  // the worst subset of level + 1 failures
  int checked_up_to = 0;
};
FaultToleranceVerdict FaultToleranceOf(const geom::AuditSummary& s) {
  FaultToleranceVerdict v;
  const int sizes = static_cast<int>(s.subsets_by_failures.size());
  v.checked_up_to = sizes - 1;
  v.level = sizes - 1;
  for (int k = 0; k < sizes; ++k) {
    const uint64_t kept = s.covered_states_by_failures ? (*s.covered_states_by_failures)[k]
                                                       : s.active_states_by_failures[k];
    if (kept < s.subsets_by_failures[k]) {
      v.level = k - 1;
      for (const geom::WorstRadius& w : s.worst_inscribed_radius_by_failures) {
        if (w.failures == k) v.counterexample = w.failed;
      }
      break;
    }
  }
  return v;
}

json SummaryJson(const geom::Layout& layout, const AuditCommandOptions& o,
                 const geom::AuditOptions& options, const geom::AuditSummary& s,
                 const std::string& sphere_source, const Verification* verification) {
  json worst = json::array();
  for (const geom::WorstRadius& w : s.worst_inscribed_radius_by_failures) {
    worst.push_back({{"failures", w.failures},
                     {"inscribed_radius", w.inscribed_radius},
                     {"failed", Ids(layout, geom::mask_indices(w.failed))}});
  }
  json cuts = json::array();
  for (const auto& cut : s.minimal_cut_sets) cuts.push_back(Ids(layout, cut));
  json out = {{"name", layout.name},
              {"source", layout.source},
              {"space", geom::space_name(options.space)},
              {"thrusters", s.thrusters},
              {"max_failures", Optional(o.max_failures)},
              {"subsets_checked", s.subsets_checked},
              {"subsets_by_failures", s.subsets_by_failures},
              {"redundancy_level", s.redundancy_level},
              {"active_states_by_failures", s.active_states_by_failures},
              {"minimal_cut_sets", cuts},
              {"worst_inscribed_radius_by_failures", worst},
              {"smallest_volume_by_failures", s.smallest_volume_by_failures},
              {"sphere_radius", Optional(options.sphere_radius)},
              {"sphere_source", sphere_source},
              {"tolerate", s.tolerate},
              {"required_thrust_N", Optional(s.required_thrust_N)},
              {"exact_fallbacks", s.exact_fallbacks}};
  if (s.covered_states_by_failures)
    out["covered_states_by_failures"] = *s.covered_states_by_failures;
  const FaultToleranceVerdict ft = FaultToleranceOf(s);
  const std::optional<int> asked = layout.mission.fault_tolerance;
  out["fault_tolerance"] = {
      {"level", ft.level},
      {"counterexample", ft.counterexample
                             ? json(Ids(layout, geom::mask_indices(*ft.counterexample)))
                             : json(nullptr)},
      {"checked_up_to", ft.checked_up_to},
      {"criterion", s.covered_states_by_failures ? "sphere" : "active"},
      {"required", Optional(asked)},
      {"met", asked ? json(ft.level >= *asked) : json(nullptr)}};
  if (verification) {
    out["verified"] = {{"checked", verification->checked},
                       {"mismatches", verification->mismatches}};
  }
  return out;
}

void PrintSummary(const geom::Layout& layout, const geom::AuditOptions& options,
                  const geom::AuditSummary& s, const std::string& sphere_source, double seconds) {
  std::printf("audit of %s (%d thrusters, %s space): %llu failure subsets checked in %.3g s\n",
              layout.name.c_str(), s.thrusters, geom::space_name(options.space),
              static_cast<unsigned long long>(s.subsets_checked), seconds);
  std::printf("  redundancy level %d", s.redundancy_level);
  if (layout.mission.redundancy_level) {
    std::printf(" (mission asks %d: %s)", *layout.mission.redundancy_level,
                s.redundancy_level >= *layout.mission.redundancy_level ? "met" : "NOT met");
  }
  std::printf("\n");
  if (options.sphere_radius) {
    std::printf("  required sphere %g (%s)\n", *options.sphere_radius, sphere_source.c_str());
  }
  std::printf("  %8s %10s %10s %10s  %s\n", "failures", "subsets", "active",
              options.sphere_radius ? "covered" : "", "worst inscribed radius (subset)");
  for (std::size_t k = 0; k < s.subsets_by_failures.size(); ++k) {
    std::string worst;
    for (const geom::WorstRadius& w : s.worst_inscribed_radius_by_failures) {
      if (w.failures == static_cast<int>(k)) {
        char text[64];
        std::snprintf(text, sizeof text, "%.6g ", w.inscribed_radius);
        worst = text + IdList(layout, geom::mask_indices(w.failed));
      }
    }
    std::printf("  %8zu %10llu %10llu %10s  %s\n", k,
                static_cast<unsigned long long>(s.subsets_by_failures[k]),
                static_cast<unsigned long long>(s.active_states_by_failures[k]),
                s.covered_states_by_failures
                    ? std::to_string((*s.covered_states_by_failures)[k]).c_str()
                    : "",
                worst.c_str());
  }
  uint64_t active = 0;
  for (uint64_t a : s.active_states_by_failures) active += a;
  std::printf("  active states in all: %llu of %llu\n", static_cast<unsigned long long>(active),
              static_cast<unsigned long long>(s.subsets_checked));
  std::printf("  minimal cut sets (%zu):", s.minimal_cut_sets.size());
  const std::size_t shown = std::min<std::size_t>(s.minimal_cut_sets.size(), 24);
  for (std::size_t k = 0; k < shown; ++k)
    std::printf(" %s", IdList(layout, s.minimal_cut_sets[k]).c_str());
  if (shown < s.minimal_cut_sets.size()) std::printf(" ... (--json lists all)");
  std::printf("\n");
  if (options.sphere_radius) {
    if (s.required_thrust_N) {
      std::printf("  required common max thrust for the sphere after any %d failures: %.6g N\n",
                  s.tolerate, *s.required_thrust_N);
    } else {
      std::printf(
          "  required common max thrust after any %d failures: none suffices (a subset of "
          "that size leaves the layout inactive)\n",
          s.tolerate);
    }
  }
}

bool MissionMet(const geom::Layout& layout, const geom::AuditSummary& s) {
  if (layout.mission.redundancy_level && s.redundancy_level < *layout.mission.redundancy_level) {
    return false;
  }
  if (layout.mission.fault_tolerance &&
      FaultToleranceOf(s).level < *layout.mission.fault_tolerance) {
    return false;
  }
  if (s.covered_states_by_failures) {
    for (int k = 0; k <= s.tolerate && k < static_cast<int>(s.subsets_by_failures.size()); ++k) {
      if ((*s.covered_states_by_failures)[k] < s.subsets_by_failures[k]) return false;
    }
  }
  return true;
}

// audit --uncertain: each failure subset's certified bracket under the layout's uncertainty
// (geom/robust.h), one record per subset. The outputs: the per-subset files opened first, each
// subset's JSONL line and CSV row written in subset order, the summary from every subset's
// bracket last (shards, checkpoints and MPI runs write through it too).
class UncertainOutputs {
 public:
  UncertainOutputs(const geom::Layout& layout, const AuditCommandOptions& o, bool batch)
      : layout_(layout), o_(o), batch_(batch) {
    if (o.pure || o.force_scale_m != 1.0 || o.verify || !o.plot.empty() || o.tolerate) {
      throw geom::InputError("--uncertain", "",
                             "no --pure, --force-scale, --verify, --plot or --tolerate beside it",
                             "one of them");
    }
    if (layout.has_failure_events()) {
      throw geom::InputError("--uncertain", "",
                             "a layout whose failures are thrusters off (this one has failure "
                             "groups or stuck-on/degraded modes: audit them without --uncertain)",
                             "failure events");
    }
    options_.space = geom::parse_space(o.space, "--space");
    sphere_ = ResolveSphere(o.sphere, layout, options_.space);
    options_.sphere_radius = sphere_.radius;
    // The subsets: at most K failures (default the mission's redundancy level, else 2).
    max_failures_ = o.max_failures.value_or(layout.mission.redundancy_level.value_or(2));
  }
  void Open() {
    if (!o_.jsonl.empty()) jsonl_ = std::make_unique<AtomicFile>(o_.jsonl);
    if (!o_.csv.empty()) {
      csv_ = std::make_unique<AtomicFile>(o_.csv);
      csv_->stream() << "failed,failures,guaranteed_lower,witness_upper,relative_gap,verdict\n";
    }
  }
  const geom::RobustOptions& options() const { return options_; }
  int max_failures() const { return max_failures_; }
  std::string JsonlLine(const geom::RobustSubset& s) const {
    return o_.jsonl.empty() ? "" : RobustSubsetJson(layout_, s).dump() + "\n";
  }
  std::string CsvRow(const geom::RobustSubset& s) const {
    if (o_.csv.empty()) return {};
    std::vector<std::string> ids;
    for (int i : s.failed) ids.push_back(layout_.thrusters[i].id);
    char numbers[128];
    std::snprintf(numbers, sizeof numbers, "%.17g,%.17g,%.6g", s.bracket.guaranteed_lower,
                  s.bracket.witness_upper, s.bracket.relative_gap);
    return "\"" + JoinIds(ids) + "\"," + std::to_string(s.failed.size()) + "," + numbers + "," +
           (s.bracket.verdict ? geom::robust_verdict_name(*s.bracket.verdict) : "") + "\n";
  }
  // A subset: its lines written, its bracket kept for the summary (only failed, the bounds and
  // the verdict are read).
  void Add(const geom::RobustSubset& s, const std::string& jsonl_line, const std::string& csv_row) {
    if (jsonl_) jsonl_->stream() << jsonl_line;
    if (csv_) csv_->stream() << csv_row;
    subsets_.push_back(s);
  }
  int Finish(bool& met) {
    if (jsonl_) jsonl_->Commit();
    if (csv_) csv_->Commit();
    const geom::Layout& layout = layout_;
    const AuditCommandOptions& o = o_;
    const std::vector<geom::RobustSubset>& subsets = subsets_;
    const RequiredSphere& sphere = sphere_;
    const int k = max_failures_;
    const std::vector<RobustFailureRow> rows = RobustByFailures(subsets, 0);
    met = std::all_of(subsets.begin(), subsets.end(), [](const geom::RobustSubset& s) {
      return !s.bracket.verdict || *s.bracket.verdict == geom::RobustVerdict::kGuaranteed;
    });
    json worst_lower = json::array(), worst_upper = json::array();
    for (const RobustFailureRow& row : rows) {
      worst_lower.push_back(row.worst_lower);
      worst_upper.push_back(row.worst_upper);
    }
    const json out = {{"name", layout.name},
                      {"thrusters", layout.size()},
                      {"uncertain", true},
                      {"uncertainty", UncertaintySummary(layout)},
                      {"space", geom::space_name(options_.space)},
                      {"max_failures", k},
                      {"subsets_checked", subsets.size()},
                      {"sphere_radius", Optional(sphere.radius)},
                      {"sphere_source", sphere.source},
                      {"guaranteed_lower_by_failures", worst_lower},
                      {"witness_upper_by_failures", worst_upper},
                      {"by_failures", RobustFailureRowsJson(layout, rows)},
                      {"sphere_guaranteed", sphere.radius ? json(met) : json(nullptr)}};
    if (batch_) {
      std::cout << out.dump() << "\n";
    } else if (o.json) {
      std::cout << out.dump(2) << "\n";
    } else {
      std::cout << "audit under uncertainty of " << layout.name << " (" << layout.size()
                << " thrusters, every subset of at most " << k << " failed; "
                << UncertaintySummary(layout) << ")\n";
      std::cout << "  largest sphere inside every realisation, certified bracket [guaranteed "
                   "lower, witness upper] per number failed:\n";
      std::cout << RobustFailureRowsText(layout, rows, options_.space, sphere.radius.has_value());
      if (sphere.radius) {
        std::cout << "  required sphere " << *sphere.radius << " (" << sphere.source << "): "
                  << (met ? "guaranteed after every subset" : "NOT guaranteed after every subset")
                  << "\n";
      }
    }
    return 0;
  }

 private:
  const geom::Layout& layout_;
  const AuditCommandOptions& o_;
  bool batch_;
  geom::RobustOptions options_;
  RequiredSphere sphere_;
  int max_failures_ = 0;
  std::unique_ptr<AtomicFile> jsonl_, csv_;
  std::vector<geom::RobustSubset> subsets_;
};

int RunUncertainAudit(const geom::Layout& layout, const AuditCommandOptions& o, bool batch,
                      bool& met) {
  UncertainOutputs outputs(layout, o, batch);
  outputs.Open();
  Progress progress("audit --uncertain", "subsets");
  const std::vector<geom::RobustSubset> subsets = geom::certified_radius_by_subset(
      layout, outputs.options(), outputs.max_failures(), o.threads,
      [&](std::size_t done, std::size_t total) { progress.Update(done, total); });
  progress.Finish();
  if (CaughtSignal() != 0) {
    std::cerr << "interrupted: no output files written\n";
    return 128 + CaughtSignal();
  }
  for (const geom::RobustSubset& s : subsets)
    outputs.Add(s, outputs.JsonlLine(s), outputs.CsvRow(s));
  return outputs.Finish(met);
}

// The outputs of one layout's audit: per-subset files opened before the work (a bad path fails
// first; nothing half-written stays), records streamed in, the summary last. A merge of shards
// writes through the same object, so that its files are the unsharded run's byte for byte.
class AuditOutputs {
 public:
  explicit AuditOutputs(const AuditCommandOptions& o) {
    // Two outputs naming one file would interleave: refuse before any work.
    const std::vector<std::pair<std::string, std::string>> outputs = {
        {"--jsonl", o.jsonl}, {"--csv", o.csv}, {"--plot", o.plot}};
    for (std::size_t a = 0; a < outputs.size(); ++a) {
      for (std::size_t b = a + 1; b < outputs.size(); ++b) {
        if (outputs[a].second.empty() || outputs[b].second.empty()) continue;
        std::error_code ignored;
        if (std::filesystem::weakly_canonical(outputs[a].second, ignored) ==
            std::filesystem::weakly_canonical(outputs[b].second, ignored)) {
          throw geom::InputError(outputs[b].first, "",
                                 "a file other than " + outputs[a].first + "'s",
                                 "the same file " + outputs[b].second);
        }
      }
    }
    if (!o.jsonl.empty()) jsonl_ = std::make_unique<AtomicFile>(o.jsonl);
    if (!o.plot.empty()) plot_ = std::make_unique<AtomicFile>(o.plot);
    if (!o.csv.empty()) {
      csv_ = std::make_unique<AtomicFile>(o.csv);
      csv_->stream()
          << "failed,failures,active,redundancy_level,ams_volume,inscribed_radius,covered\n";
    }
  }
  bool WantsRecords() const { return jsonl_ || csv_; }
  void Record(const geom::Layout& layout, const geom::SubsetRecord& r) {
    if (jsonl_) jsonl_->stream() << RecordJson(layout, r).dump() << "\n";
    if (csv_) csv_->stream() << RecordCsv(layout, r);
  }
  void Finish(const AuditCommandOptions& o, const geom::Layout& layout,
              const geom::AuditOptions& options, const geom::AuditSummary& summary,
              const std::string& sphere_source, double seconds, const Verification* verification,
              bool batch, bool& met) {
    if (plot_) {
      const std::string png = ActiveStatesPng(layout.name, summary);
      plot_->stream().write(png.data(), static_cast<std::streamsize>(png.size()));
    }
    if (jsonl_) jsonl_->Commit();
    if (csv_) csv_->Commit();
    if (plot_) plot_->Commit();
    met = MissionMet(layout, summary);
    const json out = SummaryJson(layout, o, options, summary, sphere_source, verification);
    if (batch) {
      std::cout << out.dump() << "\n";
    } else if (o.json) {
      std::cout << out.dump(2) << "\n";
    } else {
      PrintSummary(layout, options, summary, sphere_source, seconds);
    }
  }

 private:
  std::unique_ptr<AtomicFile> jsonl_, csv_, plot_;
};

// ---- shards (--shard I/N, merge) ---------------------------------------------------------------

// The options that decide an audit's output, as recorded in a shard (not --shard, --threads).
json OptionsJson(const AuditCommandOptions& o) {
  json options = {{"layout", o.layouts.front()},
                  {"max_failures", Optional(o.max_failures)},
                  {"allow_long", o.allow_long},
                  {"space", o.space},
                  {"sphere", Optional(o.sphere)},
                  {"tolerate", Optional(o.tolerate)},
                  {"force_scale_m", o.force_scale_m},
                  {"jsonl", o.jsonl},
                  {"csv", o.csv},
                  {"plot", o.plot},
                  {"json", o.json},
                  {"strict", o.strict},
                  {"mode", o.mode},
                  {"pure", Optional(o.pure)},
                  {"uncertain", o.uncertain}};
  AddSceneOptionsJson(options, o.scene);
  return options;
}

AuditCommandOptions OptionsFromJson(const json& j) {
  AuditCommandOptions o;
  o.layouts = {j.at("layout").get<std::string>()};
  o.max_failures = OptionalField<int>(j, "max_failures");
  o.allow_long = j.at("allow_long").get<bool>();
  o.space = j.at("space").get<std::string>();
  o.sphere = OptionalField<double>(j, "sphere");
  o.tolerate = OptionalField<int>(j, "tolerate");
  o.force_scale_m = j.at("force_scale_m").get<double>();
  o.jsonl = j.at("jsonl").get<std::string>();
  o.csv = j.at("csv").get<std::string>();
  o.plot = j.at("plot").get<std::string>();
  o.json = j.at("json").get<bool>();
  o.strict = j.at("strict").get<bool>();
  o.mode = j.at("mode").get<std::string>();
  o.pure = OptionalField<std::string>(j, "pure");
  o.uncertain = j.at("uncertain").get<bool>();
  o.scene = SceneOptionsFromJson(j);
  return o;
}

// A partial summary with every digit (doubles as JSON numbers read back exactly).
json PartialJson(const geom::AuditSummary& s) {
  json worst = json::array();
  for (const geom::WorstRadius& w : s.worst_inscribed_radius_by_failures) {
    worst.push_back({w.failures, w.inscribed_radius, w.failed});
  }
  return {{"thrusters", s.thrusters},
          {"subsets_checked", s.subsets_checked},
          {"redundancy_level", s.redundancy_level},
          {"active_states_by_failures", s.active_states_by_failures},
          {"subsets_by_failures", s.subsets_by_failures},
          {"minimal_cut_sets", s.minimal_cut_sets},
          {"worst", worst},
          {"smallest_volume_by_failures", s.smallest_volume_by_failures},
          {"covered_states_by_failures",
           s.covered_states_by_failures ? json(*s.covered_states_by_failures) : json(nullptr)},
          {"required_thrust_N", Optional(s.required_thrust_N)},
          {"tolerate", s.tolerate},
          {"exact_fallbacks", s.exact_fallbacks}};
}

geom::AuditSummary PartialFromJson(const json& j) {
  geom::AuditSummary s;
  s.thrusters = j.at("thrusters").get<int>();
  s.subsets_checked = j.at("subsets_checked").get<uint64_t>();
  s.redundancy_level = j.at("redundancy_level").get<int>();
  s.active_states_by_failures = j.at("active_states_by_failures").get<std::vector<uint64_t>>();
  s.subsets_by_failures = j.at("subsets_by_failures").get<std::vector<uint64_t>>();
  s.minimal_cut_sets = j.at("minimal_cut_sets").get<std::vector<std::vector<int>>>();
  for (const json& w : j.at("worst")) {
    s.worst_inscribed_radius_by_failures.push_back(
        {w.at(0).get<int>(), w.at(1).get<double>(), w.at(2).get<uint64_t>()});
  }
  // Empty sizes keep their +inf (written as null by JSON).
  for (const json& v : j.at("smallest_volume_by_failures")) {
    s.smallest_volume_by_failures.push_back(v.is_null() ? HUGE_VAL : v.get<double>());
  }
  if (!j.at("covered_states_by_failures").is_null()) {
    s.covered_states_by_failures = j.at("covered_states_by_failures").get<std::vector<uint64_t>>();
  }
  s.required_thrust_N = OptionalField<double>(j, "required_thrust_N");
  s.tolerate = j.at("tolerate").get<int>();
  s.exact_fallbacks = j.at("exact_fallbacks").get<uint64_t>();
  return s;
}

json RecordLine(const geom::SubsetRecord& r) {
  return {r.failed,
          r.failures,
          r.active,
          r.redundancy_level,
          r.ams_volume,
          r.inscribed_radius,
          r.covered ? json(*r.covered ? 1 : 0) : json(-1)};
}

geom::SubsetRecord RecordFromLine(const json& j) {
  geom::SubsetRecord r;
  r.failed = j.at(0).get<uint64_t>();
  r.failures = j.at(1).get<int>();
  r.active = j.at(2).get<bool>();
  r.redundancy_level = j.at(3).get<int>();
  r.ams_volume = j.at(4).get<double>();
  r.inscribed_radius = j.at(5).get<double>();
  const int covered = j.at(6).get<int>();
  if (covered >= 0) r.covered = covered == 1;
  return r;
}

// ---- one layout's audit past one process: shards, MPI pieces, checkpoints ----------------------

// Units [from total, to total) of `total` (1 is the end).
std::pair<uint64_t, uint64_t> FractionOf(uint64_t total, double from, double to) {
  const auto edge = [&](double f) {
    return f >= 1.0 ? total
                    : std::min(total, static_cast<uint64_t>(f * static_cast<double>(total)));
  };
  return {edge(from), edge(to)};
}

// What spreading one layout's audit needs, for the thruster-subset audit (units: subsets) and the
// failure-event audit (units: its tasks, runs of consecutive combinations): parts of the record
// order computed alone, with their record lines and partial summaries, and the outputs from every
// part in order, through the objects one process writes with: its output byte for byte.
class SpreadAudit {
 public:
  virtual ~SpreadAudit() = default;
  virtual const char* Units() const = 0;
  virtual uint64_t Total() const = 0;
  // Part `part` (0-based) of `parts`: consecutive ranges of about equal cost (by default, of
  // equal numbers of units).
  virtual std::pair<uint64_t, uint64_t> Part(uint64_t part, uint64_t parts) const {
    return geom::audit_shard_range(Total(), static_cast<int>(part), static_cast<int>(parts));
  }
  // The units from fraction `from` to `to` of the estimated cost (0 <= from <= to <= 1).
  virtual std::pair<uint64_t, uint64_t> Between(double from, double to) const {
    return FractionOf(Total(), from, to);
  }
  virtual uint64_t FirstCheckpointPiece() const = 0;  // doubled while pieces take < 0.5 s
  // MPI pieces: enough for balancing (16 per rank); with per-record files, small enough that a
  // piece's records stay far below MPI's 2 GiB message. Never empty.
  virtual uint64_t MpiPieces(int ranks) const { return PiecesFor(ranks, 0); }
  bool Records() const { return records_; }
  // Units [range): each record line (with its newline) to `line` in order when Records(); the
  // part's summary; nothing when interrupted. `progress` gets the units done within the part.
  virtual std::optional<json> Run(std::pair<uint64_t, uint64_t> range,
                                  const std::function<void(const std::string&)>& line,
                                  const std::function<void(uint64_t)>& progress) const = 0;
  // What an MPI message leaves out of a part's summary (the same in every part), and back.
  virtual void Compact(json&) const {}
  virtual void Restore(json&) const {}
  // The outputs (per-record files opened first: a bad path fails before any work).
  virtual void Open() = 0;
  virtual void Record(const std::string& line) = 0;
  // The outputs from every part's summary in order; the exit code.
  virtual int Finish(const std::vector<json>& parts, double seconds) = 0;

 protected:
  // 16 per rank; with records (`records` in all), at least one per 2^20 of them; at most Total().
  uint64_t PiecesFor(int ranks, uint64_t records) const {
    const uint64_t wanted =
        std::max<uint64_t>(16 * static_cast<uint64_t>(ranks), records_ ? (records >> 20) + 1 : 1);
    return std::max<uint64_t>(1, std::min(Total(), wanted));
  }
  bool records_ = false;
};

class SubsetSpread : public SpreadAudit {
 public:
  SubsetSpread(const AuditCommandOptions& o, const geom::Layout& layout,
               const geom::AuditOptions& options, const std::string& sphere_source)
      : o_(o), layout_(layout), options_(options), sphere_source_(sphere_source) {
    records_ = !o.jsonl.empty() || !o.csv.empty();
  }
  const char* Units() const override { return "subsets"; }
  uint64_t Total() const override {
    return geom::audit_subset_count(layout_.size(), o_.max_failures);
  }
  uint64_t FirstCheckpointPiece() const override { return 4096; }
  uint64_t MpiPieces(int ranks) const override { return PiecesFor(ranks, Total()); }
  std::optional<json> Run(std::pair<uint64_t, uint64_t> range,
                          const std::function<void(const std::string&)>& line,
                          const std::function<void(uint64_t)>& progress) const override {
    geom::AuditOptions part = options_;
    part.record_range = range;
    if (records_) {
      part.on_records = [&](const std::vector<geom::SubsetRecord>& batch) {
        for (const geom::SubsetRecord& r : batch) line(RecordLine(r).dump() + "\n");
      };
    }
    part.on_progress = [&](uint64_t done, uint64_t) { progress(done); };
    const geom::AuditSummary summary = geom::audit(layout_, part);
    if (summary.cancelled) return std::nullopt;
    return PartialJson(summary);
  }
  // The minimal cut sets are the whole layout's, the same in every part: rank 0 has them; leaving
  // them out keeps a piece's message small (eager, unblocking).
  void Compact(json& partial) const override { partial["minimal_cut_sets"] = json::array(); }
  void Restore(json& partial) const override {
    if (!cut_sets_) cut_sets_ = geom::redundancy(layout_, options_.space).minimal_cut_sets;
    partial["minimal_cut_sets"] = *cut_sets_;
  }
  void Open() override { outputs_ = std::make_unique<AuditOutputs>(o_); }
  void Record(const std::string& line) override {
    outputs_->Record(layout_, RecordFromLine(json::parse(line)));
  }
  int Finish(const std::vector<json>& parts, double seconds) override {
    std::vector<geom::AuditSummary> summaries;
    for (const json& p : parts) summaries.push_back(PartialFromJson(p));
    const geom::AuditSummary summary = geom::merge_audit_summaries(summaries);
    bool met = true;
    outputs_->Finish(o_, layout_, options_, summary, sphere_source_, seconds, nullptr, false, met);
    return o_.strict && !met ? 1 : 0;
  }

 private:
  const AuditCommandOptions& o_;
  const geom::Layout& layout_;
  geom::AuditOptions options_;
  std::string sphere_source_;
  std::unique_ptr<AuditOutputs> outputs_;
  mutable std::optional<std::vector<std::vector<int>>> cut_sets_;
};

class EventSpread : public SpreadAudit {
 public:
  EventSpread(const AuditCommandOptions& o, const EventAuditCommand& command,
              const geom::Layout& layout)
      : o_(o), command_(command), layout_(layout), options_(EventAuditOptionsFor(layout, command)) {
    records_ = !o.jsonl.empty() || !o.csv.empty();
    for (uint64_t c :
         geom::event_combination_counts(geom::layout_failure_events(layout), options_.max_events)) {
      combinations_ += c;
    }
  }
  const char* Units() const override { return "event tasks"; }
  uint64_t Total() const override { return geom::event_audit_task_count(layout_, options_); }
  std::pair<uint64_t, uint64_t> Part(uint64_t part, uint64_t parts) const override {
    return geom::event_audit_part_range(layout_, options_, static_cast<int>(part),
                                        static_cast<int>(parts));
  }
  std::pair<uint64_t, uint64_t> Between(double from, double to) const override {
    return geom::event_audit_fraction_range(layout_, options_, from, to);
  }
  uint64_t FirstCheckpointPiece() const override { return 1; }
  uint64_t MpiPieces(int ranks) const override { return PiecesFor(ranks, combinations_); }
  std::optional<json> Run(std::pair<uint64_t, uint64_t> range,
                          const std::function<void(const std::string&)>& line,
                          const std::function<void(uint64_t)>& progress) const override {
    geom::EventAuditOptions part = options_;
    part.task_range = range;
    if (records_) {
      part.on_records = [&](const std::vector<geom::EventRecord>& batch) {
        for (const geom::EventRecord& r : batch) line(EventRecordLine(r).dump() + "\n");
      };
    }
    // Progress in tasks, from the combinations done of the part's estimate.
    part.on_progress = [&](uint64_t done, uint64_t all) {
      progress(all > 0 ? (range.second - range.first) * done / all : 0);
    };
    const geom::EventAuditSummary summary = geom::event_audit(layout_, part);
    if (summary.cancelled) return std::nullopt;
    return EventPartialJson(summary);
  }
  void Open() override { outputs_ = std::make_unique<EventAuditOutputs>(layout_, command_); }
  void Record(const std::string& line) override {
    outputs_->Record(EventRecordFromLine(json::parse(line)));
  }
  int Finish(const std::vector<json>& parts, double seconds) override {
    std::vector<geom::EventAuditSummary> summaries;
    for (const json& p : parts) summaries.push_back(EventPartialFromJson(p, layout_, options_));
    const geom::EventAuditSummary summary = geom::merge_event_audit_summaries(summaries);
    bool met = true;
    outputs_->Finish(summary, seconds, nullptr, met);
    return o_.strict && !met ? 1 : 0;
  }

 private:
  const AuditCommandOptions& o_;
  EventAuditCommand command_;
  const geom::Layout& layout_;
  geom::EventAuditOptions options_;
  uint64_t combinations_ = 0;
  std::unique_ptr<EventAuditOutputs> outputs_;
};

class PureSpread : public SpreadAudit {
 public:
  PureSpread(const AuditCommandOptions& o, const PureAuditCommand& command,
             const geom::Layout& layout)
      : o_(o),
        command_(command),
        layout_(layout),
        options_(PureAuditOptionsFor(layout, command, &sphere_)) {
    records_ = !o.jsonl.empty() || !o.csv.empty();
  }
  const char* Units() const override { return "subsets"; }
  uint64_t Total() const override {
    return geom::audit_subset_count(layout_.size(), o_.max_failures);
  }
  // A pure slice costs milliseconds: pieces start small.
  uint64_t FirstCheckpointPiece() const override { return 16; }
  std::optional<json> Run(std::pair<uint64_t, uint64_t> range,
                          const std::function<void(const std::string&)>& line,
                          const std::function<void(uint64_t)>& progress) const override {
    geom::PureAuditOptions part = options_;
    part.subset_range = range;
    // A subset's record: its JSONL line and CSV row as the outputs write them.
    if (records_) {
      part.on_subset = [&](uint64_t, const geom::PureSet& set) {
        const std::string jsonl =
            command_.jsonl.empty() ? "" : PureJsonlLine(layout_, set, sphere_.source);
        const std::string csv = command_.csv.empty() ? "" : PureCsvRow(layout_, set);
        line(json::array({jsonl, csv}).dump() + "\n");
      };
    }
    bool interrupted = false;
    part.on_progress = [&](uint64_t done, uint64_t) {
      progress(done);
      interrupted = interrupted || CaughtSignal() != 0;
    };
    const geom::PureAudit audit = geom::pure_audit(layout_, part);
    if (interrupted) return std::nullopt;
    return PurePartialJson(audit);
  }
  void Open() override { outputs_ = std::make_unique<PureAuditOutputs>(layout_, command_); }
  void Record(const std::string& line) override {
    const json j = json::parse(line);
    outputs_->Write(j.at(0).get<std::string>(), j.at(1).get<std::string>());
  }
  int Finish(const std::vector<json>& parts, double) override {
    std::vector<geom::PureAudit> audits;
    for (const json& p : parts) audits.push_back(PurePartialFromJson(p));
    bool met = true;
    outputs_->Finish(geom::merge_pure_audits(audits), nullptr, met);
    return o_.strict && !met ? 1 : 0;
  }

 private:
  const AuditCommandOptions& o_;
  PureAuditCommand command_;
  const geom::Layout& layout_;
  RequiredSphere sphere_;
  geom::PureAuditOptions options_;
  std::unique_ptr<PureAuditOutputs> outputs_;
};

// audit --uncertain: every subset's record carries what the summary needs (its subset, bounds
// and verdict) beside its --jsonl line and --csv row; a part's summary is empty.
class UncertainSpread : public SpreadAudit {
 public:
  UncertainSpread(const AuditCommandOptions& o, const geom::Layout& layout)
      : o_(o), layout_(layout), outputs_(layout, o, false) {
    records_ = true;
  }
  const char* Units() const override { return "subsets"; }
  uint64_t Total() const override {
    return geom::certified_subset_count(layout_, outputs_.options(), outputs_.max_failures());
  }
  uint64_t FirstCheckpointPiece() const override { return 1; }  // a bracket costs up to seconds
  std::optional<json> Run(std::pair<uint64_t, uint64_t> range,
                          const std::function<void(const std::string&)>& line,
                          const std::function<void(uint64_t)>& progress) const override {
    const std::vector<geom::RobustSubset> subsets = geom::certified_radius_by_subset(
        layout_, outputs_.options(), outputs_.max_failures(), o_.threads, {},
        std::pair<std::size_t, std::size_t>(range.first, range.second));
    if (CaughtSignal() != 0) return std::nullopt;
    for (const geom::RobustSubset& s : subsets) {
      const int verdict = s.bracket.verdict ? static_cast<int>(*s.bracket.verdict) : -1;
      line(json::array({s.failed, s.bracket.guaranteed_lower, s.bracket.witness_upper, verdict,
                        outputs_.JsonlLine(s), outputs_.CsvRow(s)})
               .dump() +
           "\n");
    }
    progress(range.second - range.first);
    return json::object();
  }
  void Open() override { outputs_.Open(); }
  void Record(const std::string& line) override {
    const json j = json::parse(line);
    geom::RobustSubset s;
    s.failed = j.at(0).get<std::vector<int>>();
    s.bracket.guaranteed_lower = j.at(1).get<double>();
    s.bracket.witness_upper = j.at(2).get<double>();
    if (const int verdict = j.at(3).get<int>(); verdict >= 0) {
      s.bracket.verdict = static_cast<geom::RobustVerdict>(verdict);
    }
    outputs_.Add(s, j.at(4).get<std::string>(), j.at(5).get<std::string>());
  }
  int Finish(const std::vector<json>&, double) override {
    bool met = true;
    outputs_.Finish(met);
    return o_.strict && !met ? 1 : 0;
  }

 private:
  const AuditCommandOptions& o_;
  const geom::Layout& layout_;
  UncertainOutputs outputs_;
};

// audit --shard I/N --shard-out FILE: the I-th of N consecutive ranges of the record order, its
// records and partial summary in one file, written atomically; `merge` combines the N files.
int RunShard(const AuditCommandOptions& o, const geom::Layout& layout, const SpreadAudit& spread) {
  if (o.shard_out.empty())
    throw geom::InputError("--shard-out", "", "the shard file to write beside --shard", "nothing");
  if (o.verify)
    throw geom::InputError("--verify", "", "no --verify beside --shard (verify the merged run)",
                           "--verify");
  const auto [shard, shards] = ParseShard(o.shard);
  const uint64_t total = spread.Total();
  const std::pair<uint64_t, uint64_t> range = spread.Part(shard, shards);
  AtomicFile file(o.shard_out);
  file.stream() << json{{"format", kShardFormat},
                        {"command", "audit"},
                        {"options", OptionsJson(o)},
                        {"input_fnv1a64", FileFingerprint(o.layouts.front())},
                        {"shard", shard},
                        {"shards", shards},
                        {"range", {range.first, range.second}},
                        {"total", total},
                        {"records", spread.Records()}}
                       .dump()
                << "\n";
  Fnv1a checksum;
  uint64_t written = 0;
  // The records travel in the shard only when the command writes per-record files.
  const auto line = [&](const std::string& l) {
    checksum.Add(l);
    file.stream() << l;
    ++written;
  };
  Progress progress("audit shard", spread.Units());
  const auto progressed = [&](uint64_t done) { progress.Update(done, range.second - range.first); };
  const std::optional<json> summary = spread.Run(range, line, progressed);
  progress.Finish();
  if (!summary || CaughtSignal() != 0) {
    std::cerr << "interrupted: no output files written\n";
    return 128 + (CaughtSignal() != 0 ? CaughtSignal() : SIGINT);
  }
  file.stream() << json{{"summary", *summary},
                        {"records", written},
                        {"records_fnv1a64", checksum.Hex()},
                        {"seconds", progress.Seconds()}}
                       .dump()
                << "\n";
  file.Commit();
  const json out = {{"shard", shard},
                    {"shards", shards},
                    {"range", {range.first, range.second}},
                    {"records", written},
                    {"file", o.shard_out}};
  if (o.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    std::printf("audit shard %d/%d of %s: %s [%llu, %llu) of %llu -> %s\n", shard, shards,
                layout.name.c_str(), spread.Units(), static_cast<unsigned long long>(range.first),
                static_cast<unsigned long long>(range.second),
                static_cast<unsigned long long>(total), o.shard_out.c_str());
  }
  return 0;
}

// `merge` of audit shards (cli/shard_file.h has checked them: one run, every shard once).
// Files `merge` writes instead of (or beside) those the shards' command named.
struct MergeOverrides {
  std::string jsonl, csv, plot;
  bool any() const { return !jsonl.empty() || !csv.empty() || !plot.empty(); }
};

std::unique_ptr<SpreadAudit> MakeSpread(const AuditCommandOptions& o, const geom::Layout& layout);

int MergeAuditShards(const std::vector<const ShardFile*>& by_index,
                     const MergeOverrides& overrides) {
  const ShardFile& first = *by_index.front();
  AuditCommandOptions o = OptionsFromJson(first.header.at("options"));
  const bool has_records = first.header.value("records", false);
  for (const auto& [flag, path, slot] : {std::tuple{"--jsonl", overrides.jsonl, &o.jsonl},
                                         {"--csv", overrides.csv, &o.csv},
                                         {"--plot", overrides.plot, &o.plot}}) {
    if (path.empty()) continue;
    if (std::string(flag) != "--plot" && !has_records) {
      throw geom::InputError(flag, "",
                             "shards that hold their records (run them with --jsonl or --csv)",
                             "shards of an audit without per-subset files");
    }
    *slot = path;
  }
  if (FileFingerprint(o.layouts.front()) != first.header.at("input_fnv1a64").get<std::string>()) {
    throw geom::InputError(o.layouts.front(), "",
                           "the layout the shards were computed from (fingerprint " +
                               first.header.at("input_fnv1a64").get<std::string>() + ")",
                           "a file that has changed since");
  }
  const geom::Layout layout = LoadLayout(o.layouts.front(), o.scene, o.mode);
  const std::unique_ptr<SpreadAudit> spread = MakeSpread(o, layout);
  std::vector<json> parts;
  double seconds = 0.0;
  for (const ShardFile* f : by_index) {
    parts.push_back(f->footer.at("summary"));
    seconds += f->footer.value("seconds", 0.0);
  }
  spread->Open();
  if (spread->Records()) {
    for (const ShardFile* f : by_index) {
      ForEachRecordLine(*f, [&](const std::string& line) { spread->Record(line); });
    }
  }
  return spread->Finish(parts, seconds);
}

// The share of the work before MPI piece k of n: pieces shrink linearly from about 1.8 to 0.25
// of the mean (sizes proportional to n - k + n / 8), so that the last pieces, which a rank may
// still hold when the others are done, are short.
double GuidedFraction(uint64_t k, uint64_t n) {
  if (k >= n) return 1.0;
  const auto before = [&](double j) { return j * (n + n / 8.0) - j * (j - 1.0) / 2.0; };
  return before(static_cast<double>(k)) / before(static_cast<double>(n));
}

// audit --mpi under mpirun: the record order in consecutive pieces handed out by rank 0 as ranks
// finish (dynamic balancing), each piece's partial summary and records travelling to rank 0,
// which writes them in order through the same outputs as one process: the result is the
// single-process run's byte for byte. Only rank 0 writes files or stdout.
int RunMpi(const AuditCommandOptions& o, SpreadAudit& spread) {
  if (o.verify || !o.shard.empty()) {
    throw geom::InputError("--mpi", "", "no --verify or --shard beside --mpi",
                           o.verify ? "--verify" : "--shard");
  }
  internal::MpiRunner& mpi = LoadMpiRunner("audit --mpi");
  const bool lead = mpi.Rank() == 0;
  const uint64_t pieces = spread.MpiPieces(mpi.Size());
  if (lead) spread.Open();
  std::vector<json> parts;
  const auto start = std::chrono::steady_clock::now();
  const auto compute = [&](uint64_t piece) -> std::string {
    try {
      std::string lines;
      const std::optional<json> summary = spread.Run(
          spread.Between(GuidedFraction(piece, pieces), GuidedFraction(piece + 1, pieces)),
          [&](const std::string& line) { lines += line; }, [&](uint64_t) { mpi.Poll(); });
      if (!summary) mpi.Abort(130);
      json compact = *summary;
      spread.Compact(compact);
      return compact.dump() + "\n" + lines;
    } catch (const std::exception& error) {
      std::cerr << "error: audit --mpi, rank " << mpi.Rank() << ": " << error.what() << "\n";
      mpi.Abort(4);
    }
    return {};  // not reached: Abort ends every rank
  };
  uint64_t received = 0;
  const auto consume = [&](uint64_t, std::string&& bytes) {
    received += bytes.size();
    std::istringstream in(bytes);
    std::string line;
    std::getline(in, line);
    parts.push_back(json::parse(line));
    spread.Restore(parts.back());
    while (std::getline(in, line)) spread.Record(line);
  };
  mpi.Run(pieces, compute, consume);
  if (!lead) return 0;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const int code = spread.Finish(parts, seconds);
  if (std::getenv("THRUSTSPACE_MPI_STATS")) {
    std::cerr << "audit --mpi: " << mpi.Size() << " ranks, " << pieces << " pieces, " << received
              << " bytes of results at rank 0, " << seconds << " s\n";
  }
  return code;
}

// ---- checkpoints (--checkpoint FILE) ------------------------------------------------------------

constexpr const char* kCheckpointFormat = "thrustspace-checkpoint/1";

// audit --checkpoint FILE: the record order in consecutive pieces, computed in order; after each
// piece its range, records and partial summary are appended to FILE and flushed. Pieces start at
// the spread's first size (4,096 subsets, one event task) and double while one takes under half a
// second, so that the per-piece cost stays small and a kill loses about a second of work. A rerun
// of the same command reads the complete pieces (a piece cut short by a kill is dropped),
// computes the rest, and writes the outputs from the file, the uninterrupted run's byte for byte;
// the checkpoint is removed once they are written. Interrupted, it leaves no output file.
// THRUSTSPACE_STOP_AFTER_PIECES=K (a test aid) stops as if interrupted once K pieces are saved.
int RunCheckpointed(const AuditCommandOptions& o, SpreadAudit& spread) {
  if (o.verify) {
    throw geom::InputError("--checkpoint", "", "no --verify beside --checkpoint", "--verify");
  }
  const uint64_t total = spread.Total();
  const bool records = spread.Records();
  const json header = {{"format", kCheckpointFormat},
                       {"command", "audit"},
                       {"options", OptionsJson(o)},
                       {"input_fnv1a64", FileFingerprint(o.layouts.front())},
                       {"total", total},
                       {"records", records}};
  spread.Open();  // a bad output path fails before any work
  std::vector<json> parts;
  double seconds = 0.0;
  uint64_t done = 0;  // units [0, done) are in the checkpoint
  // Resume: the complete pieces of an existing checkpoint of this command.
  const std::string& path = o.checkpoint;
  if (std::filesystem::exists(path)) {
    std::ifstream in(path, std::ios::binary);
    std::string line;
    if (!std::getline(in, line) || json::parse(line, nullptr, false) != header) {
      throw geom::InputError(path, "line 1",
                             "a checkpoint of this audit (the same command, options and layout)",
                             "a checkpoint of another run, or another file (remove it, or name "
                             "another --checkpoint)");
    }
    uint64_t good_bytes = static_cast<uint64_t>(in.tellg());
    Fnv1a checksum;
    uint64_t count = 0;
    while (std::getline(in, line) && !in.eof()) {  // at eof: a last line without its newline
      const json j = json::parse(line, nullptr, false);
      if (j.is_array()) {
        checksum.Add(line + "\n");
        ++count;
        continue;
      }
      if (!j.is_object() || !j.contains("range") || !j["range"].is_array() ||
          j["range"].size() != 2 || !j.contains("records"))
        break;
      const uint64_t first = j["range"][0].get<uint64_t>(), last = j["range"][1].get<uint64_t>();
      if (first != done || last <= first || last > total || count != j["records"].get<uint64_t>() ||
          (!records && count != 0) || j.value("records_fnv1a64", "") != checksum.Hex()) {
        break;  // damaged from here on: recomputed
      }
      parts.push_back(j.at("summary"));
      seconds += j.value("seconds", 0.0);
      done = last;
      good_bytes = static_cast<uint64_t>(in.tellg());
      checksum = Fnv1a();
      count = 0;
    }
    in.close();
    std::filesystem::resize_file(path, good_bytes);
    if (!parts.empty()) {
      std::cerr << "audit: resuming from " << path << ": " << done << " of " << total << " "
                << spread.Units() << " done in " << parts.size() << " pieces\n";
    }
  } else {
    std::ofstream create(path, std::ios::binary);
    if (!(create << header.dump() << "\n")) {
      throw geom::InputError(path, "", "a writable checkpoint file", "cannot write it");
    }
  }
  std::ofstream file(path, std::ios::binary | std::ios::app);
  if (!file) throw geom::InputError(path, "", "a writable checkpoint file", "cannot write it");
  const char* stop_env = std::getenv("THRUSTSPACE_STOP_AFTER_PIECES");
  const uint64_t stop_after =
      stop_env ? std::strtoull(stop_env, nullptr, 10) : std::numeric_limits<uint64_t>::max();
  Progress progress("audit", spread.Units());
  uint64_t size = spread.FirstCheckpointPiece();
  while (done < total) {
    const std::pair<uint64_t, uint64_t> range{done, done + std::min(size, total - done)};
    Fnv1a checksum;
    uint64_t written = 0;
    const auto line = [&](const std::string& l) {
      checksum.Add(l);
      file << l;
      ++written;
    };
    const auto progressed = [&](uint64_t piece_done) { progress.Update(done + piece_done, total); };
    const auto start = std::chrono::steady_clock::now();
    const std::optional<json> summary = spread.Run(range, line, progressed);
    if (!summary || CaughtSignal() != 0 || parts.size() >= stop_after) {
      progress.Finish();
      file.close();
      std::cerr << "interrupted: no output files written; " << done << " of " << total << " "
                << spread.Units() << " saved in " << path << " (" << parts.size()
                << " pieces; rerun the same command to continue)\n";
      return 128 + (CaughtSignal() != 0 ? CaughtSignal() : SIGINT);
    }
    const double piece_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    file << json{{"range", {range.first, range.second}},
                 {"summary", *summary},
                 {"records", written},
                 {"records_fnv1a64", checksum.Hex()},
                 {"seconds", piece_seconds}}
                .dump()
         << "\n";
    file.flush();
    if (!file) throw std::runtime_error(path + ": writing the checkpoint failed");
    parts.push_back(*summary);
    seconds += piece_seconds;
    done = range.second;
    if (piece_seconds < 0.5) size *= 2;
  }
  progress.Finish();
  file.close();
  if (records) {
    std::ifstream in(path, std::ios::binary);
    std::string line;
    std::getline(in, line);  // the header
    while (std::getline(in, line)) {
      if (!line.empty() && line.front() == '[') spread.Record(line);
    }
  }
  const int code = spread.Finish(parts, seconds);
  std::filesystem::remove(path);
  return code;
}

// The event audit's command from the audit's options.
EventAuditCommand EventCommand(const AuditCommandOptions& o, bool batch) {
  if (o.pure || o.force_scale_m != 1.0) {
    throw geom::InputError(o.pure ? "--pure" : "--force-scale", "",
                           "no --pure or --force-scale in an audit over failure events (the "
                           "layout has failure groups or stuck-on/degraded modes)",
                           "one of them");
  }
  EventAuditCommand events;
  events.max_failures = o.max_failures;
  events.space = o.space;
  events.sphere = o.sphere;
  events.tolerate = o.tolerate;
  events.jsonl = o.jsonl;
  events.csv = o.csv;
  events.plot = o.plot;
  events.threads = o.threads;
  events.verify = o.verify;
  events.verify_sample = o.verify_sample;
  events.seed = o.seed;
  events.allow_long = o.allow_long;
  events.json = o.json;
  events.batch = batch;
  return events;
}

// The thruster-subset audit's options from the audit's (the sphere resolved into `sphere`).
geom::AuditOptions SubsetOptions(const AuditCommandOptions& o, const geom::Layout& layout,
                                 RequiredSphere& sphere) {
  geom::AuditOptions options;
  options.space = geom::parse_space(o.space, "--space");
  options.max_failures = o.max_failures;
  options.tolerate = o.tolerate;
  options.force_scale_m = o.force_scale_m;
  options.threads = o.threads;
  options.cancel = SignalCancelFlag();
  options.allow_long_runs = o.allow_long;
  sphere = ResolveSphere(o.sphere, layout, options.space);
  options.sphere_radius = sphere.radius;
  return options;
}

// The pure audit's command from the audit's options.
PureAuditCommand PureCommand(const AuditCommandOptions& o, bool batch) {
  if (o.space_or_scale_given || !o.plot.empty()) {
    throw geom::InputError("--pure", "", "no --space, --force-scale or --plot beside it",
                           "one of them");
  }
  return PureAuditCommand{*o.pure, o.max_failures, o.tolerate, o.sphere, o.jsonl,
                          o.csv,   o.verify,       o.json,     batch};
}

std::unique_ptr<SpreadAudit> MakeSpread(const AuditCommandOptions& o, const geom::Layout& layout) {
  if (o.uncertain) return std::make_unique<UncertainSpread>(o, layout);
  if (o.pure) return std::make_unique<PureSpread>(o, PureCommand(o, false), layout);
  if (layout.has_failure_events()) {
    return std::make_unique<EventSpread>(o, EventCommand(o, false), layout);
  }
  RequiredSphere sphere;
  const geom::AuditOptions options = SubsetOptions(o, layout, sphere);
  return std::make_unique<SubsetSpread>(o, layout, options, sphere.source);
}

// One layout's audit as --shard, --mpi or --checkpoint asks.
int RunSpread(const AuditCommandOptions& o, const geom::Layout& layout) {
  if (!o.checkpoint.empty() && (!o.shard.empty() || o.mpi)) {
    throw geom::InputError("--checkpoint", "",
                           "no --shard or --mpi beside it (rerun a shard alone instead)",
                           o.mpi ? "--mpi" : "--shard");
  }
  const std::unique_ptr<SpreadAudit> spread = MakeSpread(o, layout);
  if (!o.shard.empty()) return RunShard(o, layout, *spread);
  if (o.mpi) return RunMpi(o, *spread);
  return RunCheckpointed(o, *spread);
}

int RunOne(const AuditCommandOptions& o, const std::string& path, bool batch, bool& met) {
  const geom::Layout layout = LoadLayout(path, o.scene, o.mode);
  // A batch is sharded by layouts (RunBatchShard); one layout's own audit by its record order.
  const bool spread_here = !batch && (!o.shard.empty() || o.mpi);
  if (spread_here || !o.checkpoint.empty()) {
    if (batch) {
      throw geom::InputError(!o.shard.empty() ? "--shard"
                             : o.mpi          ? "--mpi"
                                              : "--checkpoint",
                             "", "one layout (a batch is spread by layouts)", "several layouts");
    }
    return RunSpread(o, layout);
  }
  if (o.uncertain) return RunUncertainAudit(layout, o, batch, met);
  if (layout.has_failure_events()) return RunEventAudit(layout, EventCommand(o, batch), met);
  if (o.pure) return RunPureAudit(layout, PureCommand(o, batch), met);
  RequiredSphere sphere;
  geom::AuditOptions options = SubsetOptions(o, layout, sphere);
  const std::string& sphere_source = sphere.source;
  AuditOutputs outputs(o);
  std::vector<geom::SubsetRecord> kept;
  if (outputs.WantsRecords() || o.verify) {
    options.on_records = [&](const std::vector<geom::SubsetRecord>& records) {
      for (const geom::SubsetRecord& r : records) {
        outputs.Record(layout, r);
        if (o.verify) kept.push_back(r);
      }
    };
  }
  Progress progress("audit", "subsets");
  options.on_progress = [&](uint64_t done, uint64_t total) { progress.Update(done, total); };
  const geom::AuditSummary summary = geom::audit(layout, options);
  progress.Finish();
  const double seconds = progress.Seconds();
  if (summary.cancelled || CaughtSignal() != 0) {
    std::cerr << "interrupted: no output files written\n";
    return 128 + (CaughtSignal() != 0 ? CaughtSignal() : SIGINT);
  }
  std::optional<Verification> verification;
  if (o.verify) {
    verification = Verify(layout, options, kept, o.verify_sample, o.seed);
    if (CaughtSignal() != 0) {
      std::cerr << "interrupted: no output files written\n";
      return 128 + CaughtSignal();
    }
    std::cerr << "verify: " << verification->checked << " subsets checked against the exact path, "
              << verification->mismatches << " mismatches\n";
    if (verification->mismatches > 0) {
      throw std::logic_error("audit --verify: fast and exact paths differ on " +
                             std::to_string(verification->mismatches) +
                             " subsets; first: " + verification->first);
    }
  }
  outputs.Finish(o, layout, options, summary, sphere_source, seconds,
                 verification ? &*verification : nullptr, batch, met);
  return 0;
}

// ---- batches past one process (audit FOLDER --shard I/N, --mpi) -----------------------------

// Every layout's summary line (what a batch prints) and whether its mission was met.
struct BatchLine {
  std::string line;  // with its newline
  bool met = true;
  int code = 0;  // RunOne's: non-zero when interrupted
};

// One layout of a batch audited with its stdout captured (a batch prints one JSON line per
// layout on std::cout, nothing else).
BatchLine AuditCaptured(const AuditCommandOptions& o, const std::string& path) {
  std::ostringstream captured;
  std::streambuf* const saved = std::cout.rdbuf(captured.rdbuf());
  AuditCommandOptions one = o;  // the layout's own audit, in this process
  one.shard.clear();
  one.shard_out.clear();
  one.mpi = false;
  one.checkpoint.clear();  // a batch's checkpoint is of its layouts
  BatchLine out;
  try {
    out.code = RunOne(one, path, true, out.met);
  } catch (...) {
    std::cout.rdbuf(saved);
    throw;
  }
  std::cout.rdbuf(saved);
  out.line = captured.str();
  return out;
}

// The batch's layouts in consecutive parts of about equal work (by each layout's subset count).
std::vector<std::size_t> BatchBoundaries(const AuditCommandOptions& o,
                                         const std::vector<std::string>& paths, int parts) {
  std::vector<double> prefix{0.0};
  for (const std::string& path : paths) {
    const geom::Layout layout = LoadLayout(path, o.scene, o.mode);
    prefix.push_back(prefix.back() +
                     geom::audit_work_estimate(layout.size(), o.max_failures).subsets);
  }
  std::vector<std::size_t> bounds{0};
  for (int k = 1; k < parts; ++k) {
    const double target = prefix.back() * k / parts;
    std::size_t i = bounds.back();
    while (i < paths.size() && prefix[i + 1] <= target) ++i;
    bounds.push_back(i);
  }
  bounds.push_back(paths.size());
  return bounds;
}

json BatchOptionsJson(const AuditCommandOptions& o, const std::vector<std::string>& paths) {
  json options = OptionsJson(o);
  options["layout"] = paths;
  return options;
}

int RunBatchShard(const AuditCommandOptions& o, const std::vector<std::string>& paths) {
  if (o.shard_out.empty())
    throw geom::InputError("--shard-out", "", "the shard file to write beside --shard", "nothing");
  const auto [shard, shards] = ParseShard(o.shard);
  const std::vector<std::size_t> bounds = BatchBoundaries(o, paths, shards);
  const std::size_t first = bounds[static_cast<std::size_t>(shard)],
                    last = bounds[static_cast<std::size_t>(shard) + 1];
  AtomicFile file(o.shard_out);
  file.stream() << json{{"format", kShardFormat},
                        {"command", "audit-batch"},
                        {"options", BatchOptionsJson(o, paths)},
                        {"input_fnv1a64", FilesFingerprint(paths)},
                        {"shard", shard},
                        {"shards", shards},
                        {"range", {first, last}},
                        {"total", paths.size()},
                        {"records", true}}
                       .dump()
                << "\n";
  Fnv1a checksum;
  bool all_met = true;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t k = first; k < last; ++k) {
    const BatchLine line = AuditCaptured(o, paths[k]);
    if (line.code != 0) return line.code;  // interrupted: the shard file is not written
    checksum.Add(line.line);
    file.stream() << line.line;
    all_met = all_met && line.met;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  file.stream() << json{{"summary", {{"met", all_met}}},
                        {"records", last - first},
                        {"records_fnv1a64", checksum.Hex()},
                        {"seconds", seconds}}
                       .dump()
                << "\n";
  file.Commit();
  std::fprintf(stderr, "audit shard %d/%d of the batch: layouts [%zu, %zu) of %zu -> %s\n", shard,
               shards, first, last, paths.size(), o.shard_out.c_str());
  return 0;
}

int MergeBatchShards(const std::vector<const ShardFile*>& shards) {
  const ShardFile& first = *shards.front();
  std::vector<std::string> paths = first.header.at("options").at("layout");
  if (FilesFingerprint(paths) != first.header.at("input_fnv1a64").get<std::string>()) {
    throw geom::InputError("merge", "",
                           "the layouts the shards were computed from (fingerprint " +
                               first.header.at("input_fnv1a64").get<std::string>() + ")",
                           "layout files that have changed since");
  }
  const bool strict = first.header.at("options").at("strict").get<bool>();
  bool all_met = true;
  for (const ShardFile* f : shards) {
    all_met = all_met && f->footer.at("summary").at("met").get<bool>();
    ForEachRecordLine(*f, [&](const std::string& line) { std::cout << line << "\n"; });
  }
  return strict && !all_met ? 1 : 0;
}

int RunBatchMpi(const AuditCommandOptions& o, const std::vector<std::string>& paths) {
  internal::MpiRunner& mpi = LoadMpiRunner("audit --mpi");
  bool all_met = true;
  const auto compute = [&](uint64_t k) -> std::string {
    try {
      const BatchLine line = AuditCaptured(o, paths[k]);
      if (line.code != 0) mpi.Abort(line.code);
      return std::string(line.met ? "1" : "0") + line.line;
    } catch (const std::exception& error) {
      std::cerr << "error: audit --mpi, rank " << mpi.Rank() << ": " << paths[k] << ": "
                << error.what() << "\n";
      mpi.Abort(3);
    }
    return {};  // not reached
  };
  const auto consume = [&](uint64_t, std::string&& bytes) {
    all_met = all_met && bytes.front() == '1';
    std::cout << bytes.substr(1);
  };
  mpi.Run(paths.size(), compute, consume);
  if (mpi.Rank() != 0) return 0;
  return o.strict && !all_met ? 1 : 0;
}

// audit LAYOUT... --checkpoint FILE: the batch's layouts audited in order, each one's summary
// line saved to FILE (PartCheckpoint) as it is done; a rerun of the same command continues after
// the last saved layout and prints every line, the uninterrupted batch's stdout byte for byte.
int RunBatchCheckpointed(const AuditCommandOptions& o, const std::vector<std::string>& paths) {
  const json header = {{"format", "thrustspace-checkpoint/1"},
                       {"command", "audit-batch"},
                       {"options", BatchOptionsJson(o, paths)},
                       {"input_fnv1a64", FilesFingerprint(paths)}};
  std::vector<BatchLine> done;
  PartCheckpoint checkpoint(o.checkpoint, header, "this batch", [&](const json& part) {
    if (!part.is_object() || part.value("part", -1) != static_cast<int>(done.size()) ||
        done.size() >= paths.size()) {
      return false;
    }
    done.push_back({part.at("line").get<std::string>(), part.at("met").get<bool>(), 0});
    return true;
  });
  if (!done.empty()) {
    std::cerr << "audit: resuming from " << o.checkpoint << ": " << done.size() << " of "
              << paths.size() << " layouts done\n";
  }
  const auto interrupted = [&](int code) {
    std::cerr << "interrupted: nothing printed; " << done.size() << " of " << paths.size()
              << " layouts saved in " << o.checkpoint << " (rerun the same command to continue)\n";
    return code;
  };
  for (std::size_t k = done.size(); k < paths.size(); ++k) {
    if (checkpoint.StopRequested(done.size())) return interrupted(128 + SIGINT);
    BatchLine line = AuditCaptured(o, paths[k]);
    if (line.code != 0) return interrupted(line.code);  // the layouts before are saved
    checkpoint.Append({{"part", k}, {"line", line.line}, {"met", line.met}});
    done.push_back(std::move(line));
  }
  bool all_met = true;
  for (const BatchLine& line : done) {
    std::cout << line.line;
    all_met = all_met && line.met;
  }
  std::cout.flush();
  checkpoint.Remove();
  return o.strict && !all_met ? 1 : 0;
}

int RunAudit(const AuditCommandOptions& o) {
  const std::vector<std::string> paths = ExpandLayoutPaths(o.layouts);
  const bool batch = paths.size() > 1;
  if (!o.shard_out.empty() && o.shard.empty()) {
    throw geom::InputError("--shard-out", "", "--shard I/N beside it", "no --shard");
  }
  if (batch && (!o.shard.empty() || o.mpi)) {
    if (!o.checkpoint.empty() || o.verify) {
      throw geom::InputError(o.mpi ? "--mpi" : "--shard", "",
                             "no --checkpoint or --verify beside it in a batch",
                             o.verify ? "--verify" : "--checkpoint");
    }
    if (!o.jsonl.empty() || !o.csv.empty() || !o.plot.empty()) {
      throw CLI::ValidationError("--jsonl/--csv/--plot",
                                 "per-subset files take one layout; a batch writes one summary "
                                 "line per layout on stdout");
    }
    const SignalWatch watch;
    return o.mpi ? RunBatchMpi(o, paths) : RunBatchShard(o, paths);
  }
  if (batch && (!o.jsonl.empty() || !o.csv.empty() || !o.plot.empty())) {
    throw CLI::ValidationError("--jsonl/--csv/--plot",
                               "per-subset files take one layout; a batch writes one summary line "
                               "per layout on stdout");
  }
  // SIGINT, SIGTERM and SIGHUP stop the workers; the outputs' temporaries are removed as the
  // command unwinds (cli/output_guard.h).
  const SignalWatch watch;
  if (batch && !o.checkpoint.empty()) {
    if (o.verify) {
      throw geom::InputError("--checkpoint", "", "no --verify beside it in a batch", "--verify");
    }
    return RunBatchCheckpointed(o, paths);
  }
  bool all_met = true;
  for (const std::string& path : paths) {
    bool met = true;
    const int code = RunOne(o, path, batch, met);
    if (code != 0) return code;
    all_met = all_met && met;
  }
  return o.strict && !all_met ? 1 : 0;
}

}  // namespace

void AddAuditCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<AuditCommandOptions>();
  CLI::App* command = app.add_subcommand(
      "audit",
      "every failure subset: active, redundancy level, volume and inscribed radius of "
      "the remainder, sphere coverage; cut sets and required thrust");
  command
      ->add_option("LAYOUT", o->layouts,
                   "one or more layouts (JSON or scene files) or folders of them; several "
                   "write one JSON summary line each")
      ->required();
  AddSceneOptions(*command, o->scene);
  AddModeOption(*command, o->mode);
  command->add_option("--max-failures", o->max_failures,
                      "only subsets of at most K failed thrusters (default: all 2^n); with "
                      "failure events in the layout, combinations of at most K events (default: "
                      "mission.fault_tolerance + 1, else 2)");
  AddSpaceOption(command, o->space);
  AddSphereOption(command, o->sphere);
  AddPureOption(command, o->pure);
  command->add_option("--tolerate", o->tolerate,
                      "failures the required-thrust sizing must survive (default: the mission's "
                      "redundancy level)");
  command->add_option("--force-scale", o->force_scale_m, "wrench space: force row scale [m]");
  command->add_option("--jsonl", o->jsonl, "write one JSON object per subset to this file");
  command->add_option("--csv", o->csv, "write one CSV row per subset to this file");
  command->add_option("--plot", o->plot,
                      "write the active states by number of failures as a PNG bar chart");
  AddThreadsOption(command, o->threads, "the failure subsets");
  command->add_flag("--allow-long", o->allow_long,
                    "run an audit estimated at more than an hour (refused by default)");
  command->add_flag("--verify", o->verify,
                    "run the exact per-subset path too and fail (exit 4) on any difference");
  command->add_option("--verify-sample", o->verify_sample,
                      "with --verify: check N seeded random subsets instead of all");
  command->add_option("--seed", o->seed, "seed of --verify-sample (default 1)");
  command->add_flag("--uncertain", o->uncertain,
                    "each subset's certified bracket [guaranteed_lower, witness_upper] on the "
                    "largest sphere inside every realisation of the layout's `uncertainty` "
                    "(default --max-failures: the mission's redundancy level, else 2)");
  command->add_option(
      "--shard", o->shard,
      "I/N: only the I-th (0-based) of N consecutive parts of about equal cost of the record "
      "order (subsets, or a failure-event audit's tasks), into "
      "--shard-out; `thrustspace merge` combines the N shard files into this command's "
      "output, byte for byte");
  command->add_option("--shard-out", o->shard_out, "the shard file --shard writes (atomically)");
  command->add_option("--checkpoint", o->checkpoint,
                      "save completed pieces of the audit in FILE as it goes; the same command "
                      "run again continues from them (FILE is removed when the outputs are "
                      "written)");
  command->add_flag("--mpi", o->mpi,
                    "under mpirun: spread the subsets (or event tasks) over the ranks (rank 0 "
                    "hands out pieces as ranks "
                    "finish and writes the single-process output, byte for byte)");
  AddJsonFlag(command, o->json, "the summary as one JSON object");
  AddStrictFlag(command, o->strict,
                "the mission's redundancy level, sphere or fault tolerance is not met");
  command->callback([o, command, &exit_code] {
    o->space_or_scale_given = command->get_option("--space")->count() > 0 ||
                              command->get_option("--force-scale")->count() > 0;
    exit_code = RunAudit(*o);
  });
}

void AddMergeCommand(CLI::App& app, int& exit_code) {
  auto paths = std::make_shared<std::vector<std::string>>();
  CLI::App* command =
      app.add_subcommand("merge",
                         "combine the shard files of `audit`, `simulate --fail-all`, "
                         "`simulate-6dof --fail-all` or `robust` with --shard I/N into the output "
                         "of the unsharded command, byte for byte");
  command->add_option("SHARD", *paths, "every shard file of one run, in any order")->required();
  auto overrides = std::make_shared<MergeOverrides>();
  command->add_option("--jsonl", overrides->jsonl,
                      "audit shards: write the per-subset JSONL here (instead of the shards' "
                      "--jsonl)");
  command->add_option("--csv", overrides->csv, "audit shards: write the per-subset CSV here");
  command->add_option("--plot", overrides->plot, "audit shards: write the active-states plot here");
  command->callback([paths, overrides, &exit_code] {
    const SignalWatch watch;
    const std::vector<ShardFile> files = ReadShardSet(*paths);
    std::vector<const ShardFile*> by_index;
    for (const ShardFile& f : files) by_index.push_back(&f);
    const std::string command = files.front().header.at("command").get<std::string>();
    if (command != "audit" && overrides->any()) {
      throw geom::InputError(!overrides->jsonl.empty() ? "--jsonl"
                             : !overrides->csv.empty() ? "--csv"
                                                       : "--plot",
                             "", "audit shards (other commands' shards write what they named)",
                             "shards of " + command);
    }
    exit_code = command == "audit"          ? MergeAuditShards(by_index, *overrides)
                : command == "audit-batch"  ? MergeBatchShards(by_index)
                : command == "report-batch" ? MergeReportShards(by_index)
                : command == "robust"       ? MergeRobustShards(by_index)
                                            : MergeFailureSweepShards(by_index);
  });
}

}  // namespace thrustspace::cli
