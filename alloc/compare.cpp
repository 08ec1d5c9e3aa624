#include "alloc/compare.h"

#include "alloc/allocator.h"
#include "geom/input_error.h"

namespace thrustspace::alloc {

AllocatorComparison compare_allocators(const geom::Layout& layout, geom::Space space,
                                       const std::vector<int>& failed, int samples,
                                       std::optional<double> sphere_radius) {
  geom::AttainableSetOptions options;
  options.space = space;
  options.failed = failed;
  options.vertices = false;
  AllocatorComparison out;
  out.ams = geom::attainable_set(layout, options);
  const AllocationProblem problem = allocation_problem(layout, space, failed);
  AllocatorOptions allocator_options;
  // enum's covering radius allocates at every net point (10,242): searches of more commands
  // per call than this are not run (the row says why).
  allocator_options.enum_max_combinations = kCoveringMaxCombinations;
  // Without the source in the reasons: they name this library's own options, which no caller of
  // a comparison chose.
  const auto reason = [](const geom::InputError& error) {
    return "expected " + error.expected() + ", found " + error.found();
  };
  for (const std::string& name : allocator_names()) {
    AllocatorComparisonRow row{name, std::nullopt, ""};
    try {
      row.reach = allocator_reach(name, problem, out.ams, samples, allocator_options);
    } catch (const geom::InputError& error) {
      row.skipped = reason(error);
    }
    if (row.reach && name == "enum" && sphere_radius && !problem.live().empty()) {
      try {
        enum_covering_radius(problem, *sphere_radius, allocator_options, *row.reach);
      } catch (const geom::InputError& error) {
        row.skipped = "covering radius not computed: " + reason(error);
      }
    }
    out.rows.push_back(std::move(row));
  }
  return out;
}

}  // namespace thrustspace::alloc
