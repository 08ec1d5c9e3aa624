#include "cli/audit_pure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "cli/atomic_file.h"
#include "cli/json_util.h"
#include "cli/present/pure.h"
#include "cli/progress.h"
#include "cli/shared_options.h"
#include "geom/audit.h"
#include "geom/pure_set.h"

namespace thrustspace::cli {

using nlohmann::json;

geom::PureAuditOptions PureAuditOptionsFor(const geom::Layout& layout, const PureAuditCommand& o,
                                           RequiredSphere* sphere_out) {
  geom::PureAuditOptions options;
  options.kind = geom::parse_pure_kind(o.pure, "--pure");
  options.max_failures = o.max_failures;
  options.tolerate = o.tolerate.value_or(layout.mission.redundancy_level.value_or(0));
  if (o.max_failures) options.tolerate = std::min(options.tolerate, *o.max_failures);
  const RequiredSphere sphere = ResolvePureSphere(o.sphere, layout, options.kind);
  options.sphere_radius = sphere.radius;
  if (sphere_out) *sphere_out = sphere;
  return options;
}

PureAuditOutputs::PureAuditOutputs(const geom::Layout& layout, const PureAuditCommand& o)
    : layout_(layout), o_(o), options_(PureAuditOptionsFor(layout, o, &sphere_)) {
  if (!o.jsonl.empty()) jsonl_ = std::make_unique<AtomicFile>(o.jsonl);
  if (!o.csv.empty()) {
    csv_ = std::make_unique<AtomicFile>(o.csv);
    csv_->stream() << "failed,failures,status,dimension,volume,measure,inscribed_radius,covered\n";
  }
}

PureAuditOutputs::~PureAuditOutputs() = default;

std::string PureJsonlLine(const geom::Layout& layout, const geom::PureSet& set,
                          const std::string& sphere_source) {
  return PureSetJson(layout, set, sphere_source, false).dump() + "\n";
}

std::string PureCsvRow(const geom::Layout& layout, const geom::PureSet& set) {
  const std::vector<std::string> ids = Ids(layout, set.failed);
  std::string failed;
  for (const std::string& id : ids) failed += (failed.empty() ? "" : " ") + id;
  char row[256];
  std::snprintf(row, sizeof row, ",%d,%s,%d,%.17g,%.17g,%.17g,%s\n", static_cast<int>(ids.size()),
                geom::pure_status_name(set.status), set.dimension, set.volume, set.measure,
                set.inscribed_radius,
                set.sphere_covered ? (*set.sphere_covered ? "true" : "false") : "");
  return failed + row;
}

void PureAuditOutputs::Write(const std::string& jsonl_line, const std::string& csv_row) {
  if (jsonl_) jsonl_->stream() << jsonl_line;
  if (csv_) csv_->stream() << csv_row;
}

int PureAuditOutputs::Finish(const geom::PureAudit& a, const uint64_t* verified_count, bool& met) {
  const geom::Layout& layout = layout_;
  const PureAuditCommand& o = o_;
  const RequiredSphere& sphere = sphere_;
  const uint64_t verified = verified_count ? *verified_count : 0;
  if (jsonl_) jsonl_->Commit();
  if (csv_) csv_->Commit();
  met = !a.sphere_covered || *a.sphere_covered;

  json rows = json::array();
  for (const geom::PureFailureRow& r : a.rows) {
    rows.push_back({{"failures", r.failures},
                    {"subsets", r.subsets},
                    {"full", r.full},
                    {"flat", r.flat},
                    {"empty", r.empty},
                    {"covered", a.sphere_radius ? json(r.covered) : json(nullptr)},
                    {"worst_inscribed_radius", r.worst_radius},
                    {"worst_inscribed_radius_failed",
                     Ids(layout, geom::mask_indices(r.worst_radius_mask, layout.size()))},
                    {"worst_volume", r.worst_volume},
                    {"worst_volume_failed",
                     Ids(layout, geom::mask_indices(r.worst_volume_mask, layout.size()))}});
  }
  const json out = {
      {"name", layout.name},
      {"pure", geom::pure_kind_name(a.kind)},
      {"thrusters", layout.size()},
      {"by_failures", rows},
      {"tolerate", a.tolerate},
      {"worst_inscribed_radius", Finite(a.worst_radius)},
      {"worst_failed", Ids(layout, geom::mask_indices(a.worst_mask, layout.size()))},
      {"sphere_radius", Optional(a.sphere_radius)},
      {"sphere_source", sphere.source},
      {"sphere_covered", Optional(a.sphere_covered)},
      {"required_thrust_N", a.required_thrust_N ? Finite(*a.required_thrust_N) : json(nullptr)},
      {"verified_subsets", verified_count ? json(verified) : json(nullptr)}};
  if (o.batch) {
    std::cout << out.dump() << "\n";
    return 0;
  }
  if (o.json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  const char* unit = PureUnit(a.kind);
  std::printf("audit of %s, %s (%d thrusters): the exact slice after each failure subset\n",
              layout.name.c_str(), PureTitle(a.kind).c_str(), layout.size());
  std::printf("  %8s %8s %6s %6s %6s %18s  %s\n", "failures", "subsets", "full", "flat", "empty",
              "worst radius", "worst subset");
  for (const geom::PureFailureRow& r : a.rows) {
    std::printf("  %8d %8llu %6llu %6llu %6llu %14.6g %s  %s\n", r.failures,
                static_cast<unsigned long long>(r.subsets), static_cast<unsigned long long>(r.full),
                static_cast<unsigned long long>(r.flat), static_cast<unsigned long long>(r.empty),
                r.worst_radius, unit,
                IdList(layout, geom::mask_indices(r.worst_radius_mask, layout.size())).c_str());
  }
  if (a.sphere_radius) {
    std::printf("  required sphere %.10g %s (%s) after any %d failures: %s", *a.sphere_radius, unit,
                sphere.source.c_str(), a.tolerate, *a.sphere_covered ? "covered" : "NOT covered");
    if (std::isfinite(*a.required_thrust_N)) {
      std::printf("; a common max thrust of %.6g N covers it\n", *a.required_thrust_N);
    } else {
      std::printf("; no thrust covers it (a slice without a ball about 0)\n");
    }
  }
  if (verified_count) {
    uint64_t total = 0;
    for (const geom::PureFailureRow& r : a.rows) total += r.subsets;
    std::printf(
        "  verified: %llu of %llu subsets by both exact methods, identical (the others have a "
        "flat wrench set, where only the projection applies)\n",
        static_cast<unsigned long long>(verified), static_cast<unsigned long long>(total));
  }
  return 0;
}

int RunPureAudit(const geom::Layout& layout, const PureAuditCommand& o, bool& met) {
  PureAuditOutputs outputs(layout, o);
  geom::PureAuditOptions options = outputs.options();
  std::string mismatch;
  uint64_t verified = 0;
  options.on_subset = [&](uint64_t mask, const geom::PureSet& set) {
    if (outputs.WantsRecords()) {
      outputs.Write(PureJsonlLine(layout, set, outputs.sphere_source()), PureCsvRow(layout, set));
    }
    if (o.verify && set.wrench_rank == 6) {
      geom::PureSetOptions other;
      other.kind = set.kind;
      other.failed = set.failed;
      other.sphere_radius = set.sphere_radius;
      other.method = set.method == geom::PureMethod::kFacets ? geom::PureMethod::kProjection
                                                             : geom::PureMethod::kFacets;
      const geom::PureSet again = geom::pure_set(layout, other);
      ++verified;
      if (mismatch.empty() &&
          (again.status != set.status || again.volume != set.volume ||
           again.inscribed_radius != set.inscribed_radius || again.measure != set.measure)) {
        mismatch = "failed {" + IdList(layout, geom::mask_indices(mask, layout.size())) + "}";
      }
    }
  };
  Progress progress("audit --pure", "subsets");
  options.on_progress = [&](uint64_t done, uint64_t total) { progress.Update(done, total); };
  const geom::PureAudit a = geom::pure_audit(layout, options);
  progress.Finish();
  if (!mismatch.empty()) {
    throw std::logic_error("audit --pure --verify: facets of W and projection differ on " +
                           mismatch);
  }
  return outputs.Finish(a, o.verify ? &verified : nullptr, met);
}

json PurePartialJson(const geom::PureAudit& a) {
  json rows = json::array();
  for (const geom::PureFailureRow& r : a.rows) {
    rows.push_back({r.subsets, r.full, r.flat, r.empty, r.covered, Finite(r.worst_radius),
                    r.worst_radius_mask, Finite(r.worst_volume), r.worst_volume_mask});
  }
  return {{"kind", geom::pure_kind_name(a.kind)},
          {"rows", rows},
          {"tolerate", a.tolerate},
          {"sphere_radius", Optional(a.sphere_radius)},
          {"worst_radius", Finite(a.worst_radius)},
          {"worst_mask", a.worst_mask},
          {"sphere_covered", Optional(a.sphere_covered)},
          {"worst_unit_radius", Finite(a.worst_unit_radius)}};
}

geom::PureAudit PurePartialFromJson(const json& j) {
  geom::PureAudit a;
  a.kind = geom::parse_pure_kind(j.at("kind").get<std::string>(), "kind");
  for (const json& r : j.at("rows")) {
    geom::PureFailureRow row;
    row.failures = static_cast<int>(a.rows.size());
    row.subsets = r.at(0).get<uint64_t>();
    row.full = r.at(1).get<uint64_t>();
    row.flat = r.at(2).get<uint64_t>();
    row.empty = r.at(3).get<uint64_t>();
    row.covered = r.at(4).get<uint64_t>();
    row.worst_radius = OrInfinity(r.at(5));
    row.worst_radius_mask = r.at(6).get<uint64_t>();
    row.worst_volume = OrInfinity(r.at(7));
    row.worst_volume_mask = r.at(8).get<uint64_t>();
    a.rows.push_back(row);
  }
  a.tolerate = j.at("tolerate").get<int>();
  a.sphere_radius = OptionalField<double>(j, "sphere_radius");
  a.worst_radius = OrInfinity(j.at("worst_radius"));
  a.worst_mask = j.at("worst_mask").get<uint64_t>();
  a.sphere_covered = OptionalField<bool>(j, "sphere_covered");
  a.worst_unit_radius = OrInfinity(j.at("worst_unit_radius"));
  return a;
}

}  // namespace thrustspace::cli
