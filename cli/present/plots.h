#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "alloc/compare.h"
#include "alloc/sim/failure_sweep.h"
#include "alloc/sim/scenario.h"
#include "alloc/sim/simulation.h"
#include "geom/audit.h"
#include "reliability/layout_reliability.h"

namespace thrustspace::cli {

// The commands' 2-D figures as PNG bytes (render/plot.h).

// Subsets and active states by number of failures (paper 1 Table 9 as bars).
std::string ActiveStatesPng(const std::string& layout, const geom::AuditSummary& summary);
// The same from counts by number of failures (`events`: of an event audit, labelled so).
std::string ActiveStatesPng(const std::string& layout, const std::vector<uint64_t>& subsets,
                            const std::vector<uint64_t>& active_states, bool events);
// R(t) over the mission.
std::string ReliabilityCurvePng(const std::string& layout, const reliability::LayoutReliability& r);
// Attainable-volume ratio of every applicable allocator.
std::string AllocatorRatiosPng(const std::string& layout,
                               const std::vector<alloc::AllocatorComparisonRow>& rows);
// The closed-loop failure sweep: settling time (failed runs at the time flown) and propellant per
// run, failed runs and static/closed-loop disagreements marked.
std::string FailureSweepPng(const std::string& layout, const alloc::sim::FailureSweep& sweep);
// The simulation's plots: (file name, bytes) for euler, rates, error, propellant and firings.
std::vector<std::pair<std::string, std::string>> SimulationPngs(
    const alloc::sim::SimulationResult& r, const alloc::sim::Scenario& scenario);

}  // namespace thrustspace::cli
