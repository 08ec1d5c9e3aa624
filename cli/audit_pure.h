#pragma once

#include <optional>
#include <string>

#include "geom/layout.h"

namespace thrustspace::cli {

// audit --pure torque|force: the pure set (geom/pure_set.h) under every failure subset.
struct PureAuditCommand {
  std::string pure;  // "torque" or "force"
  std::optional<int> max_failures;
  std::optional<int> tolerate;
  std::optional<double> sphere;
  std::string jsonl, csv;
  bool verify = false;  // each subset by both exact methods (facets of W and projection)
  bool json = false;
  bool batch = false;  // one summary line on stdout
};

// Runs it on one loaded layout; `met` is whether the sphere (if any) is covered after any
// tolerated failures. Returns the exit code.
int RunPureAudit(const geom::Layout& layout, const PureAuditCommand& o, bool& met);

}  // namespace thrustspace::cli
