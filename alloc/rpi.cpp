// rpi: the redistributed (cascaded) pseudo-inverse: saturate the violators, remove them, re-solve
// for the rest (Bordignon; Durham's "cascaded generalised inverse").
#include <algorithm>
#include <map>
#include <mutex>
#include <shared_mutex>

#include "alloc/internal/allocators.h"
#include "geom/effectiveness.h"

namespace thrustspace::alloc::internal {
namespace {

class Rpi final : public Allocator {
 public:
  explicit Rpi(const AllocationProblem& problem)
      : problem_(problem), live_(live_columns(problem)) {}
  const char* name() const override { return "rpi"; }

  Allocation allocate(const Eigen::Ref<const Eigen::VectorXd>& desired) const override {
    const int m = static_cast<int>(live_.index.size());
    Eigen::VectorXd t = Eigen::VectorXd::Zero(m);
    std::vector<bool> fixed(m, false);
    for (int round = 0; round <= m; ++round) {
      std::vector<int> free;
      Eigen::VectorXd rest = desired;
      for (int k = 0; k < m; ++k) {
        if (fixed[k]) {
          rest -= live_.columns.col(k) * t[k];
        } else {
          free.push_back(k);
        }
      }
      if (free.empty()) break;
      const Eigen::VectorXd solution = Inverse(fixed, free) * rest;
      bool violated = false;
      for (std::size_t j = 0; j < free.size(); ++j) {
        const int k = free[j];
        t[k] = solution[j];
        if (t[k] < live_.min[k] || t[k] > live_.max[k]) {
          t[k] = std::clamp(t[k], live_.min[k], live_.max[k]);
          fixed[k] = true;
          violated = true;
        }
      }
      if (!violated) break;
    }
    Eigen::VectorXd thrust = Eigen::VectorXd::Zero(problem_.thrusters());
    for (int k = 0; k < m; ++k) thrust[live_.index[k]] = t[k];
    return finish(problem_, thrust, desired, "every redistribution saturated");
  }

 private:
  // The pseudo-inverse of the free columns, by free set: computed once (its rank is decided
  // exactly, which costs rational arithmetic), then shared by every later call.
  const Eigen::MatrixXd& Inverse(const std::vector<bool>& fixed,
                                 const std::vector<int>& free) const {
    {
      // Found by every thread at once (a vectorised batch): readers share the lock.
      const std::shared_lock<std::shared_mutex> reading(lock_);
      const auto found = inverses_.find(fixed);
      if (found != inverses_.end()) return found->second;
    }
    const std::unique_lock<std::shared_mutex> writing(lock_);
    auto it = inverses_.find(fixed);
    if (it == inverses_.end()) {
      Eigen::MatrixXd b(live_.columns.rows(), free.size());
      for (std::size_t j = 0; j < free.size(); ++j) b.col(j) = live_.columns.col(free[j]);
      it = inverses_.emplace(fixed, pseudo_inverse(b, geom::exact_rank(b))).first;
    }
    return it->second;  // std::map: references stay valid as entries are added
  }

  const AllocationProblem problem_;
  LiveColumns live_;
  mutable std::shared_mutex lock_;
  mutable std::map<std::vector<bool>, Eigen::MatrixXd> inverses_;
};

}  // namespace

std::unique_ptr<Allocator> make_rpi(const AllocationProblem& problem) {
  return std::make_unique<Rpi>(problem);
}

}  // namespace thrustspace::alloc::internal
