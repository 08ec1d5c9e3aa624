#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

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

// Runs it on one loaded layout; `met` is whether the mission's fault tolerance (and redundancy
// level) holds. Returns the exit code.
int RunEventAudit(const geom::Layout& layout, const EventAuditCommand& o, bool& met);

}  // namespace thrustspace::cli
