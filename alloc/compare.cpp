#include "alloc/compare.h"

#include "alloc/allocator.h"
#include "geom/audit.h"
#include "geom/effectiveness.h"
#include "geom/input_error.h"
#include "geom/parallel.h"

namespace thrustspace::alloc {

AllocatorComparison compare_allocators(const geom::Layout& layout, geom::Space space,
                                       const std::vector<int>& failed, int samples,
                                       std::optional<double> sphere_radius,
                                       const std::vector<int>& stuck_on) {
  geom::AttainableSetOptions options;
  options.space = space;
  options.failed = failed;
  options.stuck_on = stuck_on;
  options.vertices = false;
  AllocatorComparison out;
  out.ams = geom::attainable_set(layout, options);
  // The allocators command the thrusters neither off nor stuck.
  std::vector<int> uncommanded = failed;
  uncommanded.insert(uncommanded.end(), stuck_on.begin(), stuck_on.end());
  const AllocationProblem problem = allocation_problem(layout, space, uncommanded);
  std::optional<geom::AttainableSet> controlled;
  Eigen::VectorXd shift = Eigen::VectorXd::Zero(problem.dimension());
  if (!stuck_on.empty()) {
    options.failed = uncommanded;
    options.stuck_on.clear();
    controlled = geom::attainable_set(layout, options);
    const Eigen::MatrixXd columns = geom::effectiveness_matrix(layout, space);
    for (int i : stuck_on) shift += columns.col(i) * layout.thrusters[i].max_thrust_N;
  }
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
      row.reach = controlled ? shifted_allocator_reach(name, problem, *controlled, out.ams, shift,
                                                       samples, allocator_options)
                             : allocator_reach(name, problem, out.ams, samples, allocator_options);
    } catch (const geom::InputError& error) {
      row.skipped = reason(error);
    }
    if (row.reach && controlled && row.reach->method == "bracket") {
      row.skipped = "with jets stuck on: the radius from its own reach moved by the stuck " +
                    std::string(space == geom::Space::kTorque ? "torque" : "wrench") +
                    " (|s| = " + geom::format_number(shift.norm(), 4) + ")";
    }
    if (row.reach && name == "enum" && sphere_radius && !problem.live().empty()) {
      if (controlled) {
        row.skipped =
            "covering radius not computed with jets stuck on (the sphere would be about minus "
            "their torque)";
      } else {
        try {
          enum_covering_radius(problem, *sphere_radius, allocator_options, *row.reach);
        } catch (const geom::InputError& error) {
          row.skipped = "covering radius not computed: " + reason(error);
        }
      }
    }
    out.rows.push_back(std::move(row));
  }
  return out;
}

FailureSweep compare_under_failures(const geom::Layout& layout, geom::Space space,
                                    const std::vector<int>& failed, int max_failures, int tolerate,
                                    int samples,
                                    const std::function<void(std::size_t, std::size_t)>& progress,
                                    const std::vector<int>& stuck_on) {
  const int n = layout.size();
  geom::require(n <= geom::kMaxAuditThrusters, layout.source, "thrusters",
                "at most " + std::to_string(geom::kMaxAuditThrusters) +
                    " thrusters for a failure sweep (subsets are 64-bit masks)",
                n);
  FailureSweep out;
  const geom::Layout unit = geom::unit_thrust_layout(layout);
  uint64_t stuck = 0;  // never in a failure subset
  for (int i : stuck_on) stuck |= uint64_t{1} << i;
  std::vector<uint64_t> subsets;
  for (uint64_t mask : geom::audit_subsets(n, max_failures)) {
    if ((mask & stuck) == 0) subsets.push_back(mask);
  }
  // Each subset's comparison on its own (its allocators built and used in one thread: GLPK's
  // environment is per thread), spread over the cores; merged below in subset order.
  std::vector<std::vector<AllocatorComparisonRow>> compared(subsets.size());
  geom::parallel_for(
      subsets.size(), 0,
      [&](std::size_t s) {
        std::vector<int> f = failed;
        for (int i : geom::mask_indices(subsets[s], n)) f.push_back(i);
        compared[s] = compare_allocators(unit, space, f, samples, std::nullopt, stuck_on).rows;
      },
      progress, nullptr, release_thread_lp_environment);
  for (std::size_t s = 0; s < subsets.size(); ++s) {
    const uint64_t mask = subsets[s];
    const int k = __builtin_popcountll(mask);
    for (const AllocatorComparisonRow& row : compared[s]) {
      if (!row.reach) continue;
      const AllocatorReach& r = *row.reach;
      WorstRatio& w = out.worst[k][row.name];
      if (r.volume_ratio < w.ratio.lower) w.ratio.lower = r.volume_ratio, w.mask = mask;
      w.ratio.upper = std::min(w.ratio.upper, r.volume_ratio_upper);
      w.exact = w.exact && r.exact();
      if (k <= tolerate && r.method != "finite set") {  // enum: its covering radius instead
        Bracket& b = out.smallest_radius[row.name];
        b.lower = std::min(b.lower, r.inscribed_radius);
        b.upper = std::min(b.upper, r.inscribed_radius_upper);
      }
    }
  }
  return out;
}

Bracket required_thrust(double sphere_radius, const Bracket& radius) {
  const auto over = [&](double r) { return r > 0.0 ? sphere_radius / r : HUGE_VAL; };
  return {over(radius.upper), over(radius.lower)};
}

PureComparison compare_pure(const geom::Layout& layout, const geom::PureSetOptions& options) {
  PureComparison out;
  out.set = geom::pure_set(layout, options);
  for (const std::string& name : allocator_names()) {
    PureComparisonRow row;
    row.name = name;
    if (name == "lp" || name == "direct" || name == "qp") {
      // Each meets any attainable 6-D demand exactly (alloc/README.md), so every (0, x) of the
      // wrench set: the pure set itself.
      row.method = "exact (= pure set)";
      row.reach = out.set;
    } else if (name == "pinv") {
      try {
        row.reach = geom::pinv_pure_set(layout, options);
        row.method = "exact";
      } catch (const geom::InputError& e) {
        row.skipped = std::string("not applicable: ") + e.what();
      }
    } else if (name == "rpi") {
      if (!options.stuck_on.empty()) {
        row.skipped = "not compared with jets stuck on";
      } else {
        row.rpi = rpi_pure_reach(allocation_problem(layout, geom::Space::kWrench, options.failed),
                                 out.set);
        row.method = row.rpi->method;
      }
    } else {
      row.skipped = "not compared: enum reaches a finite set of wrenches, not a pure set";
    }
    out.rows.push_back(std::move(row));
  }
  return out;
}

}  // namespace thrustspace::alloc
