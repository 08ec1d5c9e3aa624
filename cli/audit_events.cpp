#include "cli/audit_events.h"

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <random>
#include <stdexcept>

#include "cli/atomic_file.h"
#include "cli/json_util.h"
#include "cli/output_guard.h"
#include "cli/present/plots.h"
#include "cli/progress.h"
#include "cli/shared_options.h"
#include "geom/event_audit.h"
#include "geom/input_error.h"

namespace thrustspace::cli {
namespace {

using nlohmann::json;

std::string Joined(const std::vector<std::string>& names, const char* separator = ",") {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : separator) + n;
  return out;
}

std::vector<std::string> GroupIds(const geom::Layout& layout, const std::vector<int>& groups) {
  std::vector<std::string> out;
  for (int g : groups) out.push_back(layout.failure_groups[g].id);
  return out;
}

json RecordJson(const geom::Layout& layout, const geom::EventAuditSummary& s,
                const geom::EventRecord& r) {
  json out = {{"failed", geom::combination_names(layout, s.events, r.events)},
              {"failures", r.events.size()},
              {"active", r.active},
              {"redundancy_level", r.redundancy_level},
              {"ams_volume", r.ams_volume},
              {"inscribed_radius", r.inscribed_radius},
              {"covered", Optional(r.covered)},
              {"isolated", GroupIds(layout, r.isolated)}};
  if (r.unisolated_radius) out["unisolated_radius"] = *r.unisolated_radius;
  return out;
}

std::string RecordCsv(const geom::Layout& layout, const geom::EventAuditSummary& s,
                      const geom::EventRecord& r) {
  char numbers[96];
  std::snprintf(numbers, sizeof numbers, "%.17g,%.17g", r.ams_volume, r.inscribed_radius);
  return "\"" + Joined(geom::combination_names(layout, s.events, r.events), " ") + "\"," +
         std::to_string(r.events.size()) + "," + (r.active ? "true" : "false") + "," +
         std::to_string(r.redundancy_level) + "," + numbers + "," +
         (r.covered ? (*r.covered ? "true" : "false") : "") + ",\"" +
         Joined(GroupIds(layout, r.isolated), " ") + "\"\n";
}

std::string Counts(const geom::Layout& layout, const std::vector<geom::FailureEvent>& events) {
  int off = 0, on = 0, degraded = 0;
  std::map<std::string, int> kinds;
  for (const geom::FailureEvent& e : events) {
    if (e.kind == geom::FailureEvent::Kind::kGroup) {
      ++kinds[layout.failure_groups[e.index].kind];
    } else {
      (e.mode == geom::FailureMode::kOff  ? off
       : e.mode == geom::FailureMode::kOn ? on
                                          : degraded)++;
    }
  }
  std::string out = std::to_string(off) + " off";
  if (on) out += ", " + std::to_string(on) + " stuck on";
  if (degraded) out += ", " + std::to_string(degraded) + " degraded";
  for (const auto& [kind, count] : kinds) out += ", " + std::to_string(count) + " " + kind;
  return out;
}

std::string Events(int k) { return std::to_string(k) + (k == 1 ? " event" : " events"); }

}  // namespace

std::vector<std::size_t> VerifyPicks(std::size_t count, std::optional<uint64_t> sample,
                                     unsigned seed) {
  std::vector<std::size_t> picks(count);
  for (std::size_t k = 0; k < count; ++k) picks[k] = k;
  if (sample && *sample < count) {
    std::mt19937_64 rng(seed);
    std::shuffle(picks.begin(), picks.end(), rng);
    picks.resize(*sample);
    std::sort(picks.begin(), picks.end());
  }
  return picks;
}

json EventRecordLine(const geom::EventRecord& r) {
  return {r.events,           r.active,
          r.redundancy_level, r.ams_volume,
          r.inscribed_radius, r.covered ? json(*r.covered ? 1 : 0) : json(-1),
          r.isolated,         Optional(r.unisolated_radius)};
}

geom::EventRecord EventRecordFromLine(const json& j) {
  geom::EventRecord r;
  r.events = j.at(0).get<std::vector<int>>();
  r.active = j.at(1).get<bool>();
  r.redundancy_level = j.at(2).get<int>();
  r.ams_volume = j.at(3).get<double>();
  r.inscribed_radius = j.at(4).get<double>();
  const int covered = j.at(5).get<int>();
  if (covered >= 0) r.covered = covered == 1;
  r.isolated = j.at(6).get<std::vector<int>>();
  if (!j.at(7).is_null()) r.unisolated_radius = j.at(7).get<double>();
  return r;
}

json EventPartialJson(const geom::EventAuditSummary& s) {
  json worst = json::array(), volumes = json::array(), candidates = json::array();
  for (const geom::EventRecord& r : s.worst_by_size) worst.push_back(EventRecordLine(r));
  for (double v : s.smallest_volume_by_size) volumes.push_back(Finite(v));
  for (const auto& [fast, exact] : s.sizing_candidates) candidates.push_back({fast, exact});
  return {{"thrusters", s.thrusters},
          {"events", s.events.size()},
          {"max_events", s.max_events},
          {"tolerate", s.tolerate},
          {"combinations_by_size", s.combinations_by_size},
          {"active_by_size", s.active_by_size},
          {"covered_by_size", Optional(s.covered_by_size)},
          {"smallest_volume_by_size", volumes},
          {"worst_by_size", worst},
          {"exact_fallbacks", s.exact_fallbacks},
          {"least_sizing_radius", Finite(s.least_sizing_radius)},
          {"sizing_candidates", candidates}};
}

geom::EventAuditSummary EventPartialFromJson(const json& j, const geom::Layout& layout,
                                             const geom::EventAuditOptions& options) {
  geom::EventAuditSummary s;
  s.events = geom::layout_failure_events(layout);
  s.thrusters = j.at("thrusters").get<int>();
  s.max_events = j.at("max_events").get<int>();
  if (s.thrusters != layout.size() || j.at("events").get<std::size_t>() != s.events.size() ||
      s.max_events != options.max_events) {
    throw geom::InputError("summary", "", "a part of this layout's event audit",
                           "a part of another audit");
  }
  s.tolerate = j.at("tolerate").get<int>();
  s.sphere_radius = options.sphere_radius;
  s.combinations_by_size = j.at("combinations_by_size").get<std::vector<uint64_t>>();
  s.active_by_size = j.at("active_by_size").get<std::vector<uint64_t>>();
  if (!j.at("covered_by_size").is_null()) {
    s.covered_by_size = j.at("covered_by_size").get<std::vector<uint64_t>>();
  }
  for (const json& v : j.at("smallest_volume_by_size")) {
    s.smallest_volume_by_size.push_back(OrInfinity(v));
  }
  for (const json& w : j.at("worst_by_size")) s.worst_by_size.push_back(EventRecordFromLine(w));
  s.exact_fallbacks = j.at("exact_fallbacks").get<uint64_t>();
  s.least_sizing_radius = OrInfinity(j.at("least_sizing_radius"));
  for (const json& c : j.at("sizing_candidates")) {
    s.sizing_candidates.emplace_back(c.at(0).get<double>(), c.at(1).get<double>());
  }
  s.part = true;
  return s;
}

geom::EventAuditOptions EventAuditOptionsFor(const geom::Layout& layout, const EventAuditCommand& o,
                                             RequiredSphere* sphere_out) {
  geom::EventAuditOptions options;
  options.space = geom::parse_space(o.space, "--space");
  const std::optional<int> asked = layout.mission.fault_tolerance;
  options.max_events = o.max_failures.value_or(asked ? *asked + 1 : 2);
  options.tolerate = o.tolerate;
  options.threads = o.threads;
  options.cancel = SignalCancelFlag();
  options.allow_long_runs = o.allow_long;
  const RequiredSphere sphere = ResolveSphere(o.sphere, layout, options.space);
  options.sphere_radius = sphere.radius;
  if (sphere_out) *sphere_out = sphere;
  return options;
}

EventAuditOutputs::EventAuditOutputs(const geom::Layout& layout, const EventAuditCommand& o)
    : layout_(layout), o_(o), options_(EventAuditOptionsFor(layout, o, &sphere_)) {
  if (!o.jsonl.empty()) jsonl_ = std::make_unique<AtomicFile>(o.jsonl);
  if (!o.plot.empty()) plot_ = std::make_unique<AtomicFile>(o.plot);
  if (!o.csv.empty()) {
    csv_ = std::make_unique<AtomicFile>(o.csv);
    csv_->stream() << "failed,failures,active,redundancy_level,ams_volume,inscribed_radius,covered,"
                      "isolated\n";
  }
  // The records name events through the layout's list, known before the first record.
  names_.events = geom::layout_failure_events(layout);
}

EventAuditOutputs::~EventAuditOutputs() = default;

void EventAuditOutputs::Record(const geom::EventRecord& r) {
  if (jsonl_) jsonl_->stream() << RecordJson(layout_, names_, r).dump() << "\n";
  if (csv_) csv_->stream() << RecordCsv(layout_, names_, r);
}

int EventAuditOutputs::Finish(const geom::EventAuditSummary& summary, double seconds,
                              const EventCheck* check, bool& met) {
  const geom::Layout& layout = layout_;
  const EventAuditCommand& o = o_;
  const geom::EventAuditOptions& options = options_;
  const RequiredSphere& sphere = sphere_;
  const std::optional<int> asked = layout.mission.fault_tolerance;
  if (plot_) {
    const std::string png =
        ActiveStatesPng(layout.name, summary.combinations_by_size, summary.active_by_size, true);
    plot_->stream().write(png.data(), static_cast<std::streamsize>(png.size()));
    plot_->Commit();
  }
  if (jsonl_) jsonl_->Commit();
  if (csv_) csv_->Commit();
  const geom::FaultTolerance& ft = summary.fault_tolerance;
  const int nominal_level =
      summary.worst_by_size.empty() ? -1 : summary.worst_by_size[0].redundancy_level;
  met = true;
  if (asked && (ft.level < *asked)) met = false;
  if (layout.mission.redundancy_level && nominal_level < *layout.mission.redundancy_level) {
    met = false;
  }
  const int sizes = static_cast<int>(summary.combinations_by_size.size());
  if (o.json || o.batch) {
    json worst = json::array();
    for (int k = 0; k < sizes; ++k) {
      if (summary.combinations_by_size[k] == 0) continue;
      const geom::EventRecord& w = summary.worst_by_size[k];
      worst.push_back({{"failures", k},
                       {"inscribed_radius", w.inscribed_radius},
                       {"failed", geom::combination_names(layout, summary.events, w.events)},
                       {"isolated", GroupIds(layout, w.isolated)}});
    }
    json out = {
        {"name", layout.name},
        {"source", layout.source},
        {"space", geom::space_name(options.space)},
        {"thrusters", summary.thrusters},
        {"counting", "events"},
        {"events", geom::event_names(layout, summary.events)},
        {"max_failures", options.max_events},
        {"subsets_checked", summary.combinations_checked},
        {"subsets_by_failures", summary.combinations_by_size},
        {"redundancy_level", nominal_level},
        {"active_states_by_failures", summary.active_by_size},
        {"worst_inscribed_radius_by_failures", worst},
        {"smallest_volume_by_failures", summary.smallest_volume_by_size},
        {"sphere_radius", Optional(options.sphere_radius)},
        {"sphere_source", sphere.source},
        {"tolerate", summary.tolerate},
        {"required_thrust_N", Optional(summary.required_thrust_N)},
        {"exact_fallbacks", summary.exact_fallbacks},
        {"fault_tolerance",
         {{"level", ft.level},
          {"counterexample", ft.counterexample ? json(geom::combination_names(
                                                     layout, summary.events, *ft.counterexample))
                                               : json(nullptr)},
          {"checked_up_to", ft.checked_up_to},
          {"criterion", ft.by_sphere ? "sphere" : "active"},
          {"required", Optional(asked)},
          {"met", asked ? json(ft.level >= *asked) : json(nullptr)}}}};
    if (summary.covered_by_size) out["covered_states_by_failures"] = *summary.covered_by_size;
    if (check) out["verified"] = {{"checked", check->checked}, {"mismatches", check->mismatches}};
    std::cout << (o.batch ? out.dump() : out.dump(2)) << "\n";
    return 0;
  }
  std::printf(
      "event audit of %s (%d thrusters; %zu events: %s; %s space): %llu combinations of at most "
      "%s in %.3g s\n",
      layout.name.c_str(), summary.thrusters, summary.events.size(),
      Counts(layout, summary.events).c_str(), geom::space_name(options.space),
      static_cast<unsigned long long>(summary.combinations_checked),
      Events(options.max_events).c_str(), seconds);
  std::printf("  redundancy level %d (the event-free layout)", nominal_level);
  if (layout.mission.redundancy_level) {
    std::printf("; mission asks %d: %s", *layout.mission.redundancy_level,
                nominal_level >= *layout.mission.redundancy_level ? "met" : "NOT met");
  }
  std::printf("\n");
  if (options.sphere_radius) {
    std::printf("  required sphere %g (%s)\n", *options.sphere_radius, sphere.source.c_str());
  }
  std::printf("  %6s %12s %12s %12s  %s\n", "events", "combinations", "active",
              options.sphere_radius ? "covered" : "", "worst inscribed radius (events)");
  for (int k = 0; k < sizes; ++k) {
    const geom::EventRecord& w = summary.worst_by_size[k];
    char radius[64];
    std::snprintf(radius, sizeof radius, "%.6g", w.inscribed_radius);
    std::string worst =
        std::string(radius) + " " +
        (w.events.empty() ? "(none)"
                          : Joined(geom::combination_names(layout, summary.events, w.events)));
    if (!w.isolated.empty()) worst += " (isolating " + Joined(GroupIds(layout, w.isolated)) + ")";
    std::printf(
        "  %6d %12llu %12llu %12s  %s\n", k,
        static_cast<unsigned long long>(summary.combinations_by_size[k]),
        static_cast<unsigned long long>(summary.active_by_size[k]),
        summary.covered_by_size ? std::to_string((*summary.covered_by_size)[k]).c_str() : "",
        worst.c_str());
  }
  const char* criterion = ft.by_sphere ? "keeps the sphere" : "keeps zero torque inside";
  if (ft.counterexample) {
    if (ft.level < 0) {
      std::printf("  fault tolerance none: the layout without failures does not keep the %s\n",
                  ft.by_sphere ? "sphere" : "origin inside");
    } else {
      std::printf(
          "  fault tolerance %d: every combination of at most %s %s; %s breaks it\n", ft.level,
          Events(ft.level).c_str(), criterion,
          Joined(geom::combination_names(layout, summary.events, *ft.counterexample)).c_str());
    }
  } else {
    std::printf("  fault tolerance at least %d: every combination checked (up to %s) %s\n",
                ft.level, Events(ft.checked_up_to).c_str(), criterion);
  }
  if (asked) {
    std::printf("  mission asks fault tolerance %d: %s\n", *asked,
                ft.level >= *asked ? "met" : "NOT met");
  }
  if (options.sphere_radius) {
    if (summary.required_thrust_N) {
      std::printf("  required common max thrust for the sphere after any %s: %.6g N\n",
                  Events(summary.tolerate).c_str(), *summary.required_thrust_N);
    } else {
      std::printf("  required common max thrust after any %s: none suffices\n",
                  Events(summary.tolerate).c_str());
    }
  }
  if (summary.exact_fallbacks > 0) {
    std::printf("  %llu combinations on a threshold decided by the exact path\n",
                static_cast<unsigned long long>(summary.exact_fallbacks));
  }
  return 0;
}

int RunEventAudit(const geom::Layout& layout, const EventAuditCommand& o, bool& met) {
  EventAuditOutputs outputs(layout, o);
  geom::EventAuditOptions options = outputs.options();
  std::vector<geom::EventRecord> kept;
  if (outputs.WantsRecords() || o.verify) {
    options.on_records = [&](const std::vector<geom::EventRecord>& records) {
      for (const geom::EventRecord& r : records) {
        outputs.Record(r);
        if (o.verify) kept.push_back(r);
      }
    };
  }
  Progress progress("audit", "event combinations");
  options.on_progress = [&](uint64_t done, uint64_t total) { progress.Update(done, total); };
  const geom::EventAuditSummary summary = geom::event_audit(layout, options);
  progress.Finish();
  const double seconds = progress.Seconds();
  if (summary.cancelled || CaughtSignal() != 0) {
    std::cerr << "interrupted: no output files written\n";
    return 128 + (CaughtSignal() != 0 ? CaughtSignal() : SIGINT);
  }
  std::optional<EventCheck> check;
  if (o.verify) {
    check.emplace();
    const geom::EventRecord nominal = geom::exact_event_record(layout, options, summary.events, {});
    const std::vector<std::size_t> picks = VerifyPicks(kept.size(), o.verify_sample, o.seed);
    Progress verify("verify", "event combinations");
    for (std::size_t k : picks) {
      const geom::EventRecord exact =
          geom::exact_event_record(layout, options, summary.events, kept[k].events);
      const std::string diff =
          geom::compare_event_records(kept[k], exact, nominal.ams_volume, nominal.inscribed_radius);
      ++check->checked;
      if (!diff.empty() && check->mismatches++ == 0) {
        check->first =
            Joined(geom::combination_names(layout, summary.events, kept[k].events)) + ": " + diff;
      }
      verify.Update(check->checked, picks.size());
      if (CaughtSignal() != 0) {
        std::cerr << "interrupted: no output files written\n";
        return 128 + CaughtSignal();
      }
    }
    verify.Finish();
    std::cerr << "verify: " << check->checked
              << " event combinations checked against the exact path, " << check->mismatches
              << " mismatches\n";
    if (check->mismatches > 0) {
      throw std::logic_error("audit --verify: fast and exact paths differ on " +
                             std::to_string(check->mismatches) +
                             " event combinations; first: " + check->first);
    }
  }
  return outputs.Finish(summary, seconds, check ? &*check : nullptr, met);
}

}  // namespace thrustspace::cli
