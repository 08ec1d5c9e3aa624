// enum: paper 2's exhaustive search over quantised commands (section 3.2): each thruster fires for
// 0..L steps of a window (10 ms of 200 ms by default); back-to-back pairs (opposite columns) never
// fire together, so a pair is one command of -L..L. The command with the smallest |B T - M|,
// then the least thrust, wins. For small groups such as one SPHERES channel (41 x 41 = 1681 cases;
// 861 with one failed thruster).
#include <cmath>
#include <cstdio>
#include <string>

#include "alloc/internal/allocators.h"
#include "geom/input_error.h"

namespace thrustspace::alloc::internal {
namespace {

class Enumeration final : public Allocator {
 public:
  Enumeration(const AllocationProblem& problem, const AllocatorOptions& options)
      : problem_(problem), levels_(std::max(1, options.enum_levels)) {
    const std::vector<int> live = problem.live();
    std::vector<bool> used(problem.thrusters(), false);
    for (std::size_t a = 0; a < live.size(); ++a) {
      const int i = live[a];
      if (used[i]) continue;
      used[i] = true;
      Group group{i, -1};
      for (std::size_t b = a + 1; b < live.size(); ++b) {
        const int j = live[b];
        if (!used[j] && problem.columns.col(j) == -problem.columns.col(i) &&
            problem.min_thrust_N[i] == 0.0 && problem.min_thrust_N[j] == 0.0) {
          group.back = j;
          used[j] = true;
          break;
        }
      }
      groups_.push_back(group);
    }
    double combinations = 1.0;
    for (const Group& g : groups_) combinations *= g.back >= 0 ? 2 * levels_ + 1 : levels_ + 1;
    if (combinations > options.enum_max_combinations) {
      char limit[32];
      std::snprintf(limit, sizeof limit, "%.3g", options.enum_max_combinations);
      throw geom::InputError("--allocator enum", "",
                             std::string("a small group of thrusters (at most ") + limit +
                                 " quantised commands)",
                             std::to_string(static_cast<long long>(combinations)) +
                                 " combinations for " + std::to_string(groups_.size()) +
                                 " thruster groups");
    }
    combinations_ = static_cast<long long>(combinations);
  }
  const char* name() const override { return "enum"; }

  Allocation allocate(const Eigen::Ref<const Eigen::VectorXd>& desired) const override {
    Eigen::VectorXd best = Eigen::VectorXd::Zero(problem_.thrusters());
    double best_error = HUGE_VAL, best_fuel = HUGE_VAL;
    Eigen::VectorXd t = Eigen::VectorXd::Zero(problem_.thrusters());
    for (long long code = 0; code < combinations_; ++code) {
      long long rest = code;
      double fuel = 0.0;
      for (const Group& g : groups_) {
        const int span = g.back >= 0 ? 2 * levels_ + 1 : levels_ + 1;
        const int level = static_cast<int>(rest % span) - (g.back >= 0 ? levels_ : 0);
        rest /= span;
        t[g.front] = level > 0 ? problem_.max_thrust_N[g.front] * level / levels_ : 0.0;
        if (g.back >= 0) t[g.back] = level < 0 ? problem_.max_thrust_N[g.back] * -level / levels_ : 0.0;
        fuel += t[g.front] + (g.back >= 0 ? t[g.back] : 0.0);
      }
      const double error = (problem_.columns * t - desired).squaredNorm();
      if (error < best_error - 1e-15 || (error <= best_error + 1e-15 && fuel < best_fuel)) {
        best_error = error;
        best_fuel = fuel;
        best = t;
      }
    }
    return finish(problem_, best, desired, "no quantised command reaches it exactly");
  }

 private:
  struct Group {
    int front;
    int back;  // the back-to-back partner, or -1
  };
  const AllocationProblem problem_;
  int levels_;
  std::vector<Group> groups_;
  long long combinations_ = 1;
};

}  // namespace

std::unique_ptr<Allocator> make_enum(const AllocationProblem& problem, const AllocatorOptions& options) {
  return std::make_unique<Enumeration>(problem, options);
}

}  // namespace thrustspace::alloc::internal
