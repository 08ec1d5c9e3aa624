#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "cli/atomic_file.h"
#include "cli/shared_options.h"
#include "geom/layout.h"
#include "geom/pure_set.h"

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

// The pure audit's options for the command (the sphere resolved into *sphere when given).
geom::PureAuditOptions PureAuditOptionsFor(const geom::Layout& layout, const PureAuditCommand& o,
                                           RequiredSphere* sphere = nullptr);

// The outputs of one layout's pure audit: the per-subset files opened first, each subset's JSONL
// line and CSV row written in subset order (Write ignores a line whose file is not asked), the
// summary (text or JSON) last. Shards, checkpoints and MPI runs carry the lines and write through
// it, so that their outputs are one process's byte for byte.
class PureAuditOutputs {
 public:
  PureAuditOutputs(const geom::Layout& layout, const PureAuditCommand& o);
  ~PureAuditOutputs();
  const geom::PureAuditOptions& options() const { return options_; }
  bool WantsRecords() const { return jsonl_ || csv_; }
  const std::string& sphere_source() const { return sphere_.source; }
  void Write(const std::string& jsonl_line, const std::string& csv_row);
  // Commits the files and prints the summary (`verified`: --verify's count); `met` as
  // RunPureAudit's. Returns the exit code.
  int Finish(const geom::PureAudit& audit, const uint64_t* verified, bool& met);

 private:
  const geom::Layout& layout_;
  PureAuditCommand o_;
  RequiredSphere sphere_;
  geom::PureAuditOptions options_;
  std::unique_ptr<AtomicFile> jsonl_, csv_;
};

// A subset's --jsonl line and --csv row (with their newlines).
std::string PureJsonlLine(const geom::Layout& layout, const geom::PureSet& set,
                          const std::string& sphere_source);
std::string PureCsvRow(const geom::Layout& layout, const geom::PureSet& set);

// A part's result with every digit (doubles read back exactly), as shards carry it.
nlohmann::json PurePartialJson(const geom::PureAudit& audit);
geom::PureAudit PurePartialFromJson(const nlohmann::json& j);

// Runs it on one loaded layout; `met` is whether the sphere (if any) is covered after any
// tolerated failures. Returns the exit code.
int RunPureAudit(const geom::Layout& layout, const PureAuditCommand& o, bool& met);

}  // namespace thrustspace::cli
