#include "alloc/sim/internal/failed_thrusters.h"

#include <algorithm>

#include "geom/input_error.h"

namespace thrustspace::alloc::sim::internal {

std::vector<int> failed_thruster_indices(const geom::Layout& layout,
                                         const std::vector<std::string>& ids) {
  std::vector<int> failed;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const int i = layout.index_of(ids[k]);
    if (i < 0) {
      std::string known;
      for (const std::string& id : layout.ids()) known += (known.empty() ? "" : ", ") + id;
      throw geom::InputError(layout.source, "failures.ids[" + std::to_string(k) + "]",
                             "a thruster id of the layout (" + known + ")", "\"" + ids[k] + "\"");
    }
    if (std::find(failed.begin(), failed.end(), i) == failed.end()) failed.push_back(i);
  }
  std::sort(failed.begin(), failed.end());
  return failed;
}

}  // namespace thrustspace::alloc::sim::internal
