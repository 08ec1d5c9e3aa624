// enum: paper 2's exhaustive search over quantised commands (section 3.2): each thruster fires for
// 0..L steps of a window (10 ms of 200 ms by default); back-to-back pairs (opposite columns) never
// fire together, so a pair is one command of -L..L. The command with the smallest weighted error
// sum_r w_r (B T - M)_r^2, then the least thrust, wins. Groups whose columns share no non-zero row
// are independent blocks searched one by one: SPHERES' wrench problem is three channels of
// 41 x 41 = 1681 commands each (861 in a channel with one failed thruster), not 41^6.
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

#include "alloc/internal/allocators.h"
#include "geom/input_error.h"

namespace thrustspace::alloc::internal {
namespace {

class Enumeration final : public Allocator {
 public:
  Enumeration(const AllocationProblem& problem, const AllocatorOptions& options)
      : problem_(problem), levels_(std::max(1, options.enum_levels)) {
    const int d = problem.dimension();
    weights_ = options.enum_axis_weights.size() == d ? options.enum_axis_weights
                                                     : Eigen::VectorXd::Ones(d);
    for (int r = 0; r < d; ++r) {
      if (!(std::isfinite(weights_[r]) && weights_[r] >= 0.0)) {
        throw geom::InputError("enum allocator", "axis weight " + std::to_string(r),
                               "a finite weight >= 0", std::to_string(weights_[r]));
      }
    }
    const std::vector<Group> groups = Groups(problem);
    // Blocks: connected components of groups over shared non-zero rows.
    std::vector<int> parent(groups.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int g) {
      while (parent[g] != g) g = parent[g] = parent[parent[g]];
      return g;
    };
    for (int r = 0; r < d; ++r) {
      int first = -1;
      for (std::size_t g = 0; g < groups.size(); ++g) {
        if (problem.columns(r, groups[g].front) == 0.0) continue;
        if (first < 0) {
          first = static_cast<int>(g);
        } else {
          parent[find(static_cast<int>(g))] = find(first);
        }
      }
    }
    std::vector<int> block_of(groups.size(), -1);
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const int root = find(static_cast<int>(g));
      if (block_of[root] < 0) {
        block_of[root] = static_cast<int>(blocks_.size());
        blocks_.emplace_back();
      }
      blocks_[block_of[root]].groups.push_back(groups[g]);
    }
    double combinations = 0.0;
    for (Block& block : blocks_) {
      for (int r = 0; r < d; ++r) {
        for (const Group& g : block.groups) {
          if (problem.columns(r, g.front) != 0.0) {
            block.rows.push_back(r);
            break;
          }
        }
      }
      double count = 1.0;
      for (const Group& g : block.groups) count *= Span(g);
      block.combinations = count;
      combinations += count;
    }
    if (combinations > options.enum_max_combinations) {
      // The count as a double ("%.4g"): it can pass any integer type (5e31 for 24 thrusters).
      char limit[32], found[32];
      std::snprintf(limit, sizeof limit, "%.3g", options.enum_max_combinations);
      std::snprintf(found, sizeof found, "%.4g", combinations);
      throw geom::InputError("make_allocator(\"enum\")", "",
                             std::string("independent groups of thrusters small enough to search "
                                         "(at most ") +
                                 limit + " quantised commands in all)",
                             std::string(found) + " combinations for " +
                                 std::to_string(groups.size()) + " thruster groups in " +
                                 std::to_string(blocks_.size()) + " independent blocks");
    }
  }
  const char* name() const override { return "enum"; }

  Allocation allocate(const Eigen::Ref<const Eigen::VectorXd>& desired) const override {
    Eigen::VectorXd t = Eigen::VectorXd::Zero(problem_.thrusters());
    for (const Block& block : blocks_) Search(block, desired, t);
    return finish(problem_, t, desired, "no quantised command reaches it exactly");
  }

 private:
  struct Group {
    int front;
    int back;  // the back-to-back partner, or -1
  };
  struct Block {
    std::vector<Group> groups;
    std::vector<int> rows;  // the rows its columns touch
    double combinations = 1.0;
  };

  static std::vector<Group> Groups(const AllocationProblem& problem) {
    const std::vector<int> live = problem.live();
    std::vector<bool> used(problem.thrusters(), false);
    std::vector<Group> groups;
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
      groups.push_back(group);
    }
    return groups;
  }
  int Span(const Group& g) const { return g.back >= 0 ? 2 * levels_ + 1 : levels_ + 1; }

  // Thrusts of one group at a signed level.
  void Set(const Group& g, int level, Eigen::VectorXd& t) const {
    t[g.front] = level > 0 ? problem_.max_thrust_N[g.front] * level / levels_ : 0.0;
    if (g.back >= 0) t[g.back] = level < 0 ? problem_.max_thrust_N[g.back] * -level / levels_ : 0.0;
  }

  void Search(const Block& block, const Eigen::Ref<const Eigen::VectorXd>& desired,
              Eigen::VectorXd& t) const {
    const long long combinations = static_cast<long long>(block.combinations);
    const int rows = static_cast<int>(block.rows.size());
    Eigen::VectorXd achieved(rows);
    std::vector<int> best_level(block.groups.size(), 0), level(block.groups.size(), 0);
    double best_error = HUGE_VAL, best_fuel = HUGE_VAL;
    for (long long code = 0; code < combinations; ++code) {
      long long rest = code;
      double fuel = 0.0;
      achieved.setZero();
      for (std::size_t g = 0; g < block.groups.size(); ++g) {
        const Group& group = block.groups[g];
        const int span = Span(group);
        level[g] = static_cast<int>(rest % span) - (group.back >= 0 ? levels_ : 0);
        rest /= span;
        if (level[g] == 0) continue;
        const int i = level[g] > 0 ? group.front : group.back;
        const double thrust = problem_.max_thrust_N[i] * std::abs(level[g]) / levels_;
        fuel += thrust;
        for (int r = 0; r < rows; ++r) achieved[r] += problem_.columns(block.rows[r], i) * thrust;
      }
      double error = 0.0;
      for (int r = 0; r < rows; ++r) {
        const double e = achieved[r] - desired[block.rows[r]];
        error += weights_[block.rows[r]] * e * e;
      }
      if (error < best_error - 1e-15 || (error <= best_error + 1e-15 && fuel < best_fuel)) {
        best_error = error;
        best_fuel = fuel;
        best_level = level;
      }
    }
    for (std::size_t g = 0; g < block.groups.size(); ++g) Set(block.groups[g], best_level[g], t);
  }

  const AllocationProblem problem_;
  int levels_;
  Eigen::VectorXd weights_;
  std::vector<Block> blocks_;
};

}  // namespace

std::unique_ptr<Allocator> make_enum(const AllocationProblem& problem,
                                     const AllocatorOptions& options) {
  return std::make_unique<Enumeration>(problem, options);
}

}  // namespace thrustspace::alloc::internal
