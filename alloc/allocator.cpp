#include "alloc/allocator.h"

#include <Eigen/SVD>
#include <algorithm>

#include "alloc/internal/allocators.h"
#include "geom/input_error.h"

namespace thrustspace::alloc {

std::vector<int> AllocationProblem::live() const {
  std::vector<int> out;
  for (int i = 0; i < thrusters(); ++i) {
    if (!failed[i]) out.push_back(i);
  }
  return out;
}

AllocationProblem allocation_problem(const geom::Layout& layout, geom::Space space,
                                     const std::vector<int>& failed) {
  AllocationProblem p;
  p.layout = layout;
  p.space = space;
  p.columns = geom::effectiveness_matrix(layout, space);
  const int n = layout.size();
  p.min_thrust_N.resize(n);
  p.max_thrust_N.resize(n);
  p.failed = geom::failure_mask(layout, failed);
  for (int i = 0; i < n; ++i) {
    p.min_thrust_N[i] = layout.thrusters[i].min_thrust_N;
    p.max_thrust_N[i] = layout.thrusters[i].max_thrust_N;
    p.ids.push_back(layout.thrusters[i].id);
  }
  return p;
}

const char* status_name(AllocationStatus status) {
  switch (status) {
    case AllocationStatus::kExact:
      return "exact";
    case AllocationStatus::kSaturated:
      return "saturated";
    case AllocationStatus::kInfeasible:
      return "infeasible";
  }
  return "?";
}

Allocation finish(const AllocationProblem& problem, const Eigen::VectorXd& thrust,
                  const Eigen::Ref<const Eigen::VectorXd>& desired, const std::string& why) {
  Allocation a;
  a.thrust_N = thrust.cwiseMax(problem.min_thrust_N).cwiseMin(problem.max_thrust_N);
  for (int i = 0; i < problem.thrusters(); ++i) {
    if (problem.failed[i]) a.thrust_N[i] = 0.0;
  }
  a.achieved = problem.columns * a.thrust_N;
  a.residual = desired - a.achieved;
  // Relative to the desired vector, with a floor far below anything the layout can produce, so
  // that a tiny demand is not "reached" by doing nothing.
  const double floor =
      1e-6 * problem.columns.cwiseAbs().maxCoeff() * problem.max_thrust_N.cwiseAbs().maxCoeff();
  const bool exact = a.residual.norm() <= kExactTolerance * std::max(floor, desired.norm());
  a.status = exact ? AllocationStatus::kExact : AllocationStatus::kSaturated;
  if (!exact) a.why = why.empty() ? "the desired vector is beyond this allocator's reach" : why;
  return a;
}

namespace internal {

Eigen::MatrixXd pseudo_inverse(const Eigen::MatrixXd& columns, int rank) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(columns, Eigen::ComputeThinU | Eigen::ComputeThinV);
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(columns.cols(), columns.rows());
  for (int k = 0; k < rank; ++k) {
    out += svd.matrixV().col(k) * (svd.matrixU().col(k).transpose() / svd.singularValues()[k]);
  }
  return out;
}

LiveColumns live_columns(const AllocationProblem& problem) {
  LiveColumns live;
  live.index = problem.live();
  const int m = static_cast<int>(live.index.size());
  live.columns.resize(problem.dimension(), m);
  live.min.resize(m);
  live.max.resize(m);
  for (int k = 0; k < m; ++k) {
    live.columns.col(k) = problem.columns.col(live.index[k]);
    live.min[k] = problem.min_thrust_N[live.index[k]];
    live.max[k] = problem.max_thrust_N[live.index[k]];
  }
  return live;
}

}  // namespace internal

namespace {

// Every thruster failed: nothing to allocate. Each allocator answers with zero thrust (a zero
// demand is met exactly, any other is infeasible), rather than building an empty matrix or an
// LP without columns.
class NoLiveThrusters final : public Allocator {
 public:
  NoLiveThrusters(std::string name, const AllocationProblem& problem)
      : name_(std::move(name)), problem_(problem) {}
  const char* name() const override { return name_.c_str(); }
  Allocation allocate(const Eigen::Ref<const Eigen::VectorXd>& desired) const override {
    Allocation a = finish(problem_, Eigen::VectorXd::Zero(problem_.thrusters()), desired,
                          "no live thrusters: every thruster has failed");
    if (a.status != AllocationStatus::kExact) a.status = AllocationStatus::kInfeasible;
    return a;
  }

 private:
  std::string name_;
  AllocationProblem problem_;
};

}  // namespace

std::vector<std::string> allocator_names() { return {"pinv", "rpi", "direct", "lp", "qp", "enum"}; }

namespace {

class StuckOn : public Allocator {
 public:
  StuckOn(std::unique_ptr<Allocator> inner, const AllocationProblem& problem,
          const std::vector<int>& stuck_on)
      : inner_(std::move(inner)), stuck_on_(stuck_on), share_(stuck_share(problem, stuck_on)) {
    for (int i : stuck_on) max_.push_back(problem.layout.thrusters.at(i).max_thrust_N);
  }
  const char* name() const override { return inner_->name(); }
  Allocation allocate(const Eigen::Ref<const Eigen::VectorXd>& desired) const override {
    Allocation a = inner_->allocate(desired - share_);
    for (std::size_t k = 0; k < stuck_on_.size(); ++k) a.thrust_N[stuck_on_[k]] = max_[k];
    a.achieved += share_;
    return a;
  }

 private:
  std::unique_ptr<Allocator> inner_;
  std::vector<int> stuck_on_;
  std::vector<double> max_;
  Eigen::VectorXd share_;
};

}  // namespace

Eigen::VectorXd stuck_share(const AllocationProblem& problem, const std::vector<int>& stuck_on) {
  Eigen::VectorXd share = Eigen::VectorXd::Zero(problem.dimension());
  for (int i : stuck_on) {
    share += problem.columns.col(i) * problem.layout.thrusters.at(i).max_thrust_N;
  }
  return share;
}

std::unique_ptr<Allocator> with_stuck_on(std::unique_ptr<Allocator> inner,
                                         const AllocationProblem& problem,
                                         const std::vector<int>& stuck_on) {
  for (int i : stuck_on) {
    if (i < 0 || i >= problem.thrusters() || !problem.failed[i]) {
      throw geom::InputError("with_stuck_on(stuck_on)", "",
                             "indices of thrusters failed in the inner allocator's problem",
                             std::to_string(i));
    }
  }
  if (stuck_on.empty()) return inner;
  return std::make_unique<StuckOn>(std::move(inner), problem, stuck_on);
}

std::unique_ptr<Allocator> make_allocator(const std::string& name, const AllocationProblem& problem,
                                          const AllocatorOptions& options) {
  const std::vector<std::string> names = allocator_names();
  if (problem.live().empty() && std::find(names.begin(), names.end(), name) != names.end()) {
    return std::make_unique<NoLiveThrusters>(name, problem);
  }
  if (name == "pinv") return internal::make_pinv(problem);
  if (name == "rpi") return internal::make_rpi(problem);
  if (name == "lp") return internal::make_lp(problem, options);
  if (name == "qp") return internal::make_qp(problem, options);
  if (name == "enum") return internal::make_enum(problem, options);
  if (name == "direct") return internal::make_direct(problem);
  throw geom::InputError("make_allocator(name)", "", "one of pinv, rpi, direct, lp, qp, enum",
                         "\"" + name + "\"");
}

}  // namespace thrustspace::alloc
