#include "alloc/sim/internal/failed_thrusters.h"

#include <algorithm>

#include "geom/input_error.h"

namespace thrustspace::alloc::sim::internal {

std::vector<int> failed_thruster_indices(const geom::Layout& layout,
                                         const std::vector<std::string>& ids,
                                         const std::string& field) {
  std::vector<int> failed;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const int i = layout.index_of(ids[k]);
    if (i < 0) {
      std::string known;
      for (const std::string& id : layout.ids()) known += (known.empty() ? "" : ", ") + id;
      throw geom::InputError(layout.source, field + "[" + std::to_string(k) + "]",
                             "a thruster id of the layout (" + known + ")", "\"" + ids[k] + "\"");
    }
    if (std::find(failed.begin(), failed.end(), i) == failed.end()) failed.push_back(i);
  }
  std::sort(failed.begin(), failed.end());
  return failed;
}

std::vector<int> ScenarioFailures::uncommanded() const {
  std::vector<int> out = off;
  out.insert(out.end(), stuck_on.begin(), stuck_on.end());
  std::sort(out.begin(), out.end());
  return out;
}

ScenarioFailures scenario_failures(const geom::Layout& layout,
                                   const std::vector<std::string>& off_ids,
                                   const std::vector<std::string>& stuck_on_ids,
                                   const std::vector<std::string>& degraded_ids) {
  ScenarioFailures f;
  f.off = failed_thruster_indices(layout, off_ids, "failures.ids");
  f.stuck_on = failed_thruster_indices(layout, stuck_on_ids, "failures.stuck_on_ids");
  f.degraded = failed_thruster_indices(layout, degraded_ids, "failures.degraded_ids");
  // Each thruster fails one way: a later list may not repeat an earlier one's thruster.
  const auto refuse_repeats = [&](const std::vector<int>& list, const std::vector<std::string>& ids,
                                  const std::string& field, const std::vector<int>& earlier,
                                  const std::string& earlier_field) {
    for (int i : list) {
      if (std::find(earlier.begin(), earlier.end(), i) == earlier.end()) continue;
      const auto k = std::find(ids.begin(), ids.end(), layout.thrusters[i].id) - ids.begin();
      throw geom::InputError(layout.source, field + "[" + std::to_string(k) + "]",
                             "a thruster not already in " + earlier_field + " (one failure each)",
                             "\"" + layout.thrusters[i].id + "\"");
    }
  };
  refuse_repeats(f.stuck_on, stuck_on_ids, "failures.stuck_on_ids", f.off, "failures.ids");
  refuse_repeats(f.degraded, degraded_ids, "failures.degraded_ids", f.off, "failures.ids");
  refuse_repeats(f.degraded, degraded_ids, "failures.degraded_ids", f.stuck_on,
                 "failures.stuck_on_ids");
  for (std::size_t k = 0; k < degraded_ids.size(); ++k) {
    const int i = layout.index_of(degraded_ids[k]);
    if (!layout.thrusters[i].degraded_fraction) {
      throw geom::InputError(layout.source,
                             "thrusters[" + std::to_string(i) + "].degraded_fraction",
                             "the degraded thrust fraction of thruster " + degraded_ids[k] +
                                 " (failures.degraded_ids[" + std::to_string(k) + "])",
                             "nothing");
    }
  }
  return f;
}

}  // namespace thrustspace::alloc::sim::internal
