#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli/atomic_file.h"
#include "cli/shared_options.h"
#include "geom/event_audit.h"
#include "geom/layout.h"

namespace thrustspace::cli {

// audit on a layout with failure events (thruster modes other than off, failure groups): every
// combination of at most K events (geom/event_audit.h), the fault-tolerance verdict.
struct EventAuditCommand {
  std::optional<int>
      max_failures;  // K, counting events; default mission.fault_tolerance + 1, else 2
  std::string space = "torque";
  std::optional<double> sphere;
  std::optional<int> tolerate;
  std::string jsonl, csv, plot;
  int threads = 0;
  bool verify = false;
  std::optional<uint64_t> verify_sample;
  unsigned seed = 1;
  bool allow_long = false;
  bool json = false;
  bool batch = false;
};

// The records --verify checks: all `count`, or `sample` of them drawn with `seed`, increasing
// (the subset audit's and the event audit's --verify-sample).
std::vector<std::size_t> VerifyPicks(std::size_t count, std::optional<uint64_t> sample,
                                     unsigned seed);

// The event audit's options for the command (the sphere resolved into *sphere when given).
geom::EventAuditOptions EventAuditOptionsFor(const geom::Layout& layout, const EventAuditCommand& o,
                                             RequiredSphere* sphere = nullptr);

// --verify's count.
struct EventCheck {
  uint64_t checked = 0, mismatches = 0;
  std::string first;
};

// The outputs of one layout's event audit: the per-combination files opened first (a bad path
// fails before any work; nothing half-written stays), records streamed in record order, the
// summary (text, or JSON) last. Shards, checkpoints and MPI runs write through it too, so that
// their outputs are one process's byte for byte.
class EventAuditOutputs {
 public:
  EventAuditOutputs(const geom::Layout& layout, const EventAuditCommand& o);
  ~EventAuditOutputs();
  const geom::EventAuditOptions& options() const { return options_; }
  bool WantsRecords() const { return jsonl_ || csv_; }
  void Record(const geom::EventRecord& r);
  // Commits the files and prints the summary; `met` as RunEventAudit's. Returns the exit code.
  int Finish(const geom::EventAuditSummary& summary, double seconds, const EventCheck* check,
             bool& met);

 private:
  const geom::Layout& layout_;
  EventAuditCommand o_;
  RequiredSphere sphere_;
  geom::EventAuditOptions options_;
  geom::EventAuditSummary names_;  // the events records are named by
  std::unique_ptr<AtomicFile> jsonl_, csv_, plot_;
};

// A record and a part's summary with every digit (doubles read back exactly), as shards,
// checkpoints and MPI pieces carry them; the summary's events come back from the layout.
nlohmann::json EventRecordLine(const geom::EventRecord& r);
geom::EventRecord EventRecordFromLine(const nlohmann::json& j);
nlohmann::json EventPartialJson(const geom::EventAuditSummary& s);
geom::EventAuditSummary EventPartialFromJson(const nlohmann::json& j, const geom::Layout& layout,
                                             const geom::EventAuditOptions& options);

// Runs it on one loaded layout; `met` is whether the mission's fault tolerance (and redundancy
// level) holds. Returns the exit code.
int RunEventAudit(const geom::Layout& layout, const EventAuditCommand& o, bool& met);

}  // namespace thrustspace::cli
