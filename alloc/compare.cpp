#include "alloc/compare.h"

#include "alloc/allocator.h"
#include "geom/input_error.h"

namespace thrustspace::alloc {

AllocatorComparison compare_allocators(const geom::Layout& layout, geom::Space space,
                                       const std::vector<int>& failed, int samples) {
  geom::AttainableSetOptions options;
  options.space = space;
  options.failed = failed;
  options.vertices = false;
  AllocatorComparison out;
  out.ams = geom::attainable_set(layout, options);
  const AllocationProblem problem = allocation_problem(layout, space, failed);
  AllocatorOptions allocator_options;
  allocator_options.enum_max_combinations = 5000;
  for (const std::string& name : allocator_names()) {
    AllocatorComparisonRow row{name, std::nullopt, ""};
    try {
      row.reach = allocator_reach(name, problem, out.ams, samples, allocator_options);
    } catch (const geom::InputError& error) {
      // Without the source: it names this library's own option, which no caller of a
      // comparison chose.
      row.skipped = "expected " + error.expected() + ", found " + error.found();
    }
    out.rows.push_back(std::move(row));
  }
  return out;
}

}  // namespace thrustspace::alloc
