// enum: paper 2's exhaustive search over quantised commands (section 3.2): each thruster fires for
// 0..L steps of a window (10 ms of 200 ms by default); back-to-back pairs (opposite columns) never
// fire together, so a pair is one command of -L..L. The command with the smallest weighted error
// sum_r w_r (B T - M)_r^2, then the least thrust, wins. Groups whose columns share no non-zero row
// are independent blocks searched one by one: SPHERES' wrench problem is three channels of
// 41 x 41 = 1681 commands each (861 in a channel with one failed thruster), not 41^6.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <numeric>
#include <optional>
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

  // Every distinct vector B T the quantised commands produce with |B T| <= radius, or empty when
  // more than `limit` lie there (or 10 x `limit` partial sums would be kept at a step). Each block
  // is built group by group (dynamic programming: the distinct partial sums, merged on a 1e-12 grid
  // of the scale), keeping only partial sums whose completions can still end in the ball: n . (s +
  // z) >= n . s + sum_rest min_t n . c t for every unit n among the axes and the block's columns,
  // so one such bound above the radius drops s. Blocks touch disjoint rows: their sums combine with
  // the norm.
  std::optional<std::vector<Eigen::VectorXd>> Commands(double radius, std::size_t limit) const {
    const int d = problem_.dimension();
    const double grid = 1e-12 * (1.0 + problem_.columns.cwiseAbs().maxCoeff() *
                                           problem_.max_thrust_N.cwiseAbs().maxCoeff());
    std::vector<std::vector<Eigen::VectorXd>> per_block;
    for (const Block& block : blocks_) {
      const std::size_t n = block.groups.size();
      // A group's contribution is t c_front with t in [low, high] (a pair's back is -c_front).
      std::vector<Eigen::VectorXd> column(n);
      std::vector<double> low(n), high(n);
      for (std::size_t g = 0; g < n; ++g) {
        const Group& group = block.groups[g];
        column[g] = problem_.columns.col(group.front);
        high[g] = problem_.max_thrust_N[group.front];
        low[g] = group.back >= 0 ? -problem_.max_thrust_N[group.back] : 0.0;
      }
      std::vector<Eigen::VectorXd> normals;
      for (int r : block.rows) {
        normals.push_back(Eigen::VectorXd::Unit(d, r));
        normals.push_back(-Eigen::VectorXd::Unit(d, r));
      }
      for (const Eigen::VectorXd& c : column) {
        if (c.norm() > 0.0) {
          normals.push_back(c.normalized());
          normals.push_back(-c.normalized());
        }
      }
      // rest[g][k]: the least n_k . z over the groups from g on.
      std::vector<std::vector<double>> rest(n + 1, std::vector<double>(normals.size(), 0.0));
      for (std::size_t g = n; g-- > 0;) {
        for (std::size_t k = 0; k < normals.size(); ++k) {
          const double along = normals[k].dot(column[g]);
          rest[g][k] = rest[g + 1][k] + std::min(along * low[g], along * high[g]);
        }
      }
      // Partial sums in double, merged when they round to the same point of a 1e-12 grid (sums
      // reached in different orders differ in the last bits).
      const std::size_t rows = block.rows.size();
      using Key = std::array<long long, 6>;
      using Sum = std::array<double, 6>;
      struct KeyHash {
        std::size_t operator()(const Key& k) const {
          std::size_t h = 1469598103934665603ull;
          for (long long v : k) h = (h ^ static_cast<std::size_t>(v)) * 1099511628211ull;
          return h;
        }
      };
      // A candidate's bound is one addition per normal: its partial sum's projections (computed
      // once per partial sum from its block rows, where every column of the block lives) plus the
      // offset's.
      const std::size_t normal_count = normals.size();
      struct Layer {
        std::vector<Key> keys;
        std::vector<Sum> sums;
      };
      Layer layer, next;  // swapped per group: their storage is reused
      layer.keys.push_back(Key{});
      layer.sums.push_back(Sum{});
      std::vector<double> normal_rows(normal_count * rows);  // normals restricted to the rows
      for (std::size_t k = 0; k < normal_count; ++k) {
        for (std::size_t r = 0; r < rows; ++r) {
          normal_rows[k * rows + r] = normals[k][block.rows[r]];
        }
      }
      std::vector<double> base(normal_count);
      // An open-addressing index of next.keys (slot: key index + 1, 0 empty), doubled at half load.
      std::vector<uint32_t> slots;
      std::size_t mask = 0;
      const KeyHash hash;
      const auto rehash = [&](std::size_t capacity) {
        slots.assign(capacity, 0);
        mask = capacity - 1;
        for (std::size_t e = 0; e < next.keys.size(); ++e) {
          std::size_t at = hash(next.keys[e]) & mask;
          while (slots[at] != 0) at = (at + 1) & mask;
          slots[at] = static_cast<uint32_t>(e + 1);
        }
      };
      for (std::size_t g = 0; g < n; ++g) {
        const Group& group = block.groups[g];
        std::vector<Sum> offsets;
        std::vector<double> offset_along;
        for (int level = group.back >= 0 ? -levels_ : 0; level <= levels_; ++level) {
          const int i = level >= 0 ? group.front : group.back;
          const double thrust = problem_.max_thrust_N[i] * std::abs(level) / levels_;
          Sum offset{};
          for (std::size_t r = 0; r < rows; ++r) {
            offset[r] = problem_.columns(block.rows[r], i) * thrust;
          }
          offsets.push_back(offset);
          for (std::size_t k = 0; k < normal_count; ++k) {
            offset_along.push_back(normals[k].dot(problem_.columns.col(i)) * thrust);
          }
        }
        const double bound = radius * (1.0 + 1e-12) + grid;
        next.keys.clear();
        next.sums.clear();
        rehash(std::max<std::size_t>(1024, std::bit_ceil(2 * layer.keys.size())));
        std::vector<double> along(normal_count);
        for (std::size_t e = 0; e < layer.sums.size(); ++e) {
          for (std::size_t k = 0; k < normal_count; ++k) {
            double dot = 0.0;
            for (std::size_t r = 0; r < rows; ++r) {
              dot += normal_rows[k * rows + r] * layer.sums[e][r];
            }
            base[k] = dot;
          }
          for (std::size_t o = 0; o < offsets.size(); ++o) {
            const double* add = &offset_along[o * normal_count];
            bool reachable = true;
            for (std::size_t k = 0; k < normal_count && reachable; ++k) {
              along[k] = base[k] + add[k];
              reachable = along[k] + rest[g + 1][k] <= bound;
            }
            if (!reachable) continue;
            Sum sum{};
            Key key{};
            for (std::size_t r = 0; r < rows; ++r) {
              sum[r] = layer.sums[e][r] + offsets[o][r];
              key[r] = std::llround(sum[r] / grid);
            }
            std::size_t at = hash(key) & mask;
            bool seen = false;
            for (; slots[at] != 0; at = (at + 1) & mask) {
              if (next.keys[slots[at] - 1] == key) {
                seen = true;
                break;
              }
            }
            if (seen) continue;
            slots[at] = static_cast<uint32_t>(next.keys.size() + 1);
            next.keys.push_back(key);
            next.sums.push_back(sum);
            if (next.sums.size() > 10 * limit) return std::nullopt;  // partial sums: 10x the room
            if (2 * next.keys.size() > slots.size()) rehash(2 * slots.size());
          }
        }
        std::swap(layer, next);
      }
      per_block.emplace_back();
      // In key order: the same points in the same order whatever the search visited first.
      std::vector<std::size_t> order(layer.keys.size());
      for (std::size_t e = 0; e < order.size(); ++e) order[e] = e;
      std::sort(order.begin(), order.end(),
                [&](std::size_t a, std::size_t b) { return layer.keys[a] < layer.keys[b]; });
      for (std::size_t e : order) {
        Eigen::VectorXd v = Eigen::VectorXd::Zero(d);
        for (std::size_t r = 0; r < rows; ++r) v[block.rows[r]] = layer.sums[e][r];
        if (v.norm() <= radius) per_block.back().push_back(std::move(v));
      }
    }
    if (per_block.size() == 1) {  // one block: its sums are the commands
      if (per_block[0].size() > limit) return std::nullopt;
      return std::move(per_block[0]);
    }
    std::vector<Eigen::VectorXd> out{Eigen::VectorXd::Zero(d)};
    for (const std::vector<Eigen::VectorXd>& block : per_block) {
      std::vector<Eigen::VectorXd> next;
      for (const Eigen::VectorXd& partial : out) {
        for (const Eigen::VectorXd& v : block) {
          Eigen::VectorXd sum = partial + v;
          if (sum.norm() > radius) continue;
          next.push_back(std::move(sum));
          if (next.size() > limit) return std::nullopt;
        }
      }
      out = std::move(next);
    }
    return out;
  }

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

std::optional<std::vector<Eigen::VectorXd>> enum_commands_within(const AllocationProblem& problem,
                                                                 const AllocatorOptions& options,
                                                                 double radius, std::size_t limit) {
  return Enumeration(problem, options).Commands(radius, limit);
}

}  // namespace thrustspace::alloc::internal
