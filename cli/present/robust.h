#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli/shared_options.h"
#include "geom/layout.h"
#include "geom/robust.h"

namespace thrustspace::cli {

// What `robust` (and the report's section) asks of geom/robust.h.
struct RobustRequest {
  geom::Space space = geom::Space::kTorque;
  std::vector<int> failed;
  RequiredSphere sphere;
  int max_failures = 0;
  long long samples = 1000;  // Monte Carlo realisations; 0: none
  uint64_t seed = 1;
  geom::ThrustErrorDistribution distribution = geom::ThrustErrorDistribution::kUniform;
  double relative_gap = 0.01;
  bool margins = true;  // needs a sphere
  int threads = 0;
  bool progress = true;  // bars on stderr (under the progress rule)
};

struct RobustFailureRow {
  int failures = 0;
  long long subsets = 0;
  double worst_lower = 0.0;  // least guaranteed_lower over the subsets
  double worst_upper = 0.0;  // least witness_upper
  std::vector<int> worst_failed;
  long long guaranteed = 0, violated = 0, undecided = 0;
};

struct RobustRun {
  geom::Layout layout;  // as loaded (degraded thrusters' bounds scaled)
  RobustRequest request;
  geom::RobustBracket bracket;                // with request.failed
  std::vector<geom::RobustSubset> subsets;    // every subset up to max_failures (> 0)
  std::vector<RobustFailureRow> by_failures;  // from `subsets`
  std::vector<geom::Margin> margins;          // with a sphere and request.margins
  std::optional<geom::MonteCarloResult> monte_carlo;
  // Where the witness comes from: "branch and bound" or "Monte Carlo sample #k" (a sample below
  // the bound's witness is an admissible realisation too, so it lowers the upper bound).
  std::string witness_source = "branch and bound";
};

RobustRun RunRobust(const geom::Layout& layout, const RobustRequest& request);
// The Monte Carlo result into the run: its worst sample lowers the witness when below it (and
// decides an undecided verdict when it misses the sphere). RunRobust calls it; a merge of
// Monte Carlo shards too, on a run made with request.samples = 0 (then restored).
void ApplyMonteCarlo(RobustRun& run, geom::MonteCarloResult result);

// The per-size summary of per-subset brackets (`base` thrusters off in every subset).
std::vector<RobustFailureRow> RobustByFailures(const std::vector<geom::RobustSubset>& subsets,
                                               std::size_t base);
nlohmann::json RobustFailureRowsJson(const geom::Layout& layout,
                                     const std::vector<RobustFailureRow>& rows);
// The rows as text lines, indented.
std::string RobustFailureRowsText(const geom::Layout& layout,
                                  const std::vector<RobustFailureRow>& rows, geom::Space space,
                                  bool with_sphere);

// The command's --json object (stable keys: guaranteed_lower, witness_upper, verdict, margins,
// monte_carlo).
nlohmann::json RobustJson(const RobustRun& run);
// One JSONL record per subset.
nlohmann::json RobustSubsetJson(const geom::Layout& layout, const geom::RobustSubset& subset);
// A realisation, per thruster (direction, position, thrust scale, the deviation from the drawing).
nlohmann::json RealisationJson(const geom::Layout& layout, const geom::Realisation& realisation);
// The text report on stdout.
std::string RobustText(const RobustRun& run);
// A one-line summary of the layout's uncertainty ("direction error <= 1 deg, ...").
std::string UncertaintySummary(const geom::Layout& layout);
// "2.31 deg", "3.2 %", "4.0 mm": a margin value in its unit.
std::string MarginValue(geom::MarginParameter parameter, double value);

// The Monte Carlo radius histogram with the certified bound and the witness drawn on it.
std::string RobustHistogramPng(const RobustRun& run);

}  // namespace thrustspace::cli
