#include "cli/audit_pure.h"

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

int RunPureAudit(const geom::Layout& layout, const PureAuditCommand& o, bool& met) {
  geom::PureAuditOptions options;
  options.kind = geom::parse_pure_kind(o.pure, "--pure");
  options.max_failures = o.max_failures;
  options.tolerate = o.tolerate.value_or(layout.mission.redundancy_level.value_or(0));
  if (o.max_failures) options.tolerate = std::min(options.tolerate, *o.max_failures);
  const RequiredSphere sphere = ResolvePureSphere(o.sphere, layout, options.kind);
  options.sphere_radius = sphere.radius;
  std::unique_ptr<AtomicFile> jsonl, csv;
  if (!o.jsonl.empty()) jsonl = std::make_unique<AtomicFile>(o.jsonl);
  if (!o.csv.empty()) {
    csv = std::make_unique<AtomicFile>(o.csv);
    csv->stream() << "failed,failures,status,dimension,volume,measure,inscribed_radius,covered\n";
  }
  std::string mismatch;
  uint64_t verified = 0;
  options.on_subset = [&](uint64_t mask, const geom::PureSet& set) {
    if (jsonl) jsonl->stream() << PureSetJson(layout, set, sphere.source, false).dump() << "\n";
    if (csv) {
      const std::vector<std::string> ids = Ids(layout, set.failed);
      std::string failed;
      for (const std::string& id : ids) failed += (failed.empty() ? "" : " ") + id;
      char row[256];
      std::snprintf(row, sizeof row, ",%d,%s,%d,%.17g,%.17g,%.17g,%s\n",
                    static_cast<int>(ids.size()), geom::pure_status_name(set.status), set.dimension,
                    set.volume, set.measure, set.inscribed_radius,
                    set.sphere_covered ? (*set.sphere_covered ? "true" : "false") : "");
      csv->stream() << failed << row;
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
  if (jsonl) jsonl->Commit();
  if (csv) csv->Commit();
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
      {"verified_subsets", o.verify ? json(verified) : json(nullptr)}};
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
  if (o.verify) {
    uint64_t total = 0;
    for (const geom::PureFailureRow& r : a.rows) total += r.subsets;
    std::printf(
        "  verified: %llu of %llu subsets by both exact methods, identical (the others have a "
        "flat wrench set, where only the projection applies)\n",
        static_cast<unsigned long long>(verified), static_cast<unsigned long long>(total));
  }
  return 0;
}

}  // namespace thrustspace::cli
