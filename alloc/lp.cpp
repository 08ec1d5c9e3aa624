// lp: paper 1 Eq. 19, min c'T subject to B T = M and the bounds, by GLPK's simplex (warm-started
// from the previous call's basis). When M is outside the attainable set, the documented fallback
// keeps its direction at the largest reachable scale: max s subject to B T = s M, 0 <= s <= 1
// (Durham's LP formulation of direct allocation), with a tiny fuel cost as tie-break.
#include <glpk.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cstdio>
#include <mutex>

#include "alloc/internal/allocators.h"
#include "geom/input_error.h"

namespace thrustspace::alloc::internal {
namespace {

class Lp final : public Allocator {
 public:
  Lp(const AllocationProblem& problem, const AllocatorOptions& options)
      : problem_(problem), live_(live_columns(problem)) {
    const int m = static_cast<int>(live_.index.size());
    const int d = problem.dimension();
    cost_ = Eigen::VectorXd::Ones(m);
    if (options.lp_cost.size() > 0) {
      if (options.lp_cost.size() != problem.thrusters()) {
        throw geom::InputError("lp_cost", "", "one cost per thruster",
                               std::to_string(options.lp_cost.size()) + " values");
      }
      for (int k = 0; k < m; ++k) cost_[k] = options.lp_cost[live_.index[k]];
    }
    // GLPK's terminal output (and the message before an abort) goes to stderr, never stdout,
    // so that `--json` output stays clean whatever GLPK says.
    glp_term_hook(ToStderr, nullptr);
    glp_term_out(GLP_OFF);
    exact_ = Build(m, d, false);
    scaled_ = Build(m, d, true);
    glp_init_smcp(&parameters_);
    parameters_.msg_lev = GLP_MSG_OFF;
    parameters_.tol_bnd = 1e-10;
    parameters_.tol_dj = 1e-10;
  }
  static int ToStderr(void* /*info*/, const char* text) {
    std::fputs(text, stderr);
    return 1;  // handled: GLPK prints nothing itself
  }
  ~Lp() override {
    glp_delete_prob(exact_);
    glp_delete_prob(scaled_);
  }
  const char* name() const override { return "lp"; }

  Allocation allocate(const Eigen::Ref<const Eigen::VectorXd>& desired) const override {
    std::lock_guard<std::mutex> guard(lock_);
    const int m = static_cast<int>(live_.index.size());
    const int d = problem_.dimension();
    for (int r = 0; r < d; ++r) glp_set_row_bnds(exact_, r + 1, GLP_FX, desired[r], desired[r]);
    Eigen::VectorXd t(m);
    std::string why;
    if (Solve(exact_)) {
      for (int k = 0; k < m; ++k) t[k] = glp_get_col_prim(exact_, k + 1);
    } else {
      // B T - s M = 0 with s in [0, 1]: set the s column to -M.
      std::vector<int> rows(d + 1);
      std::vector<double> values(d + 1);
      for (int r = 0; r < d; ++r) {
        rows[r + 1] = r + 1;
        values[r + 1] = -desired[r];
      }
      glp_set_mat_col(scaled_, m + 1, d, rows.data(), values.data());
      if (!Solve(scaled_)) {
        Allocation a = finish(problem_, Eigen::VectorXd::Zero(problem_.thrusters()), desired);
        a.status = AllocationStatus::kInfeasible;
        a.why = "not even the origin is attainable in this direction (GLPK found no solution)";
        return a;
      }
      for (int k = 0; k < m; ++k) t[k] = glp_get_col_prim(scaled_, k + 1);
      why = "beyond the attainable set: the direction kept at scale " +
            std::to_string(glp_get_col_prim(scaled_, m + 1));
    }
    const Eigen::VectorXd target =
        why.empty() ? Eigen::VectorXd(desired) : Eigen::VectorXd(live_.columns * t);
    Polish(t, target);
    Eigen::VectorXd thrust = Eigen::VectorXd::Zero(problem_.thrusters());
    for (int k = 0; k < m; ++k) thrust[live_.index[k]] = t[k];
    return finish(problem_, thrust, desired, why);
  }

 private:
  glp_prob* Build(int m, int d, bool scaled) const {
    glp_prob* lp = glp_create_prob();
    glp_set_obj_dir(lp, scaled ? GLP_MAX : GLP_MIN);
    glp_add_rows(lp, d);
    glp_add_cols(lp, m + (scaled ? 1 : 0));
    for (int r = 0; r < d; ++r) glp_set_row_bnds(lp, r + 1, GLP_FX, 0.0, 0.0);
    for (int k = 0; k < m; ++k) {
      glp_set_col_bnds(lp, k + 1, live_.min[k] == live_.max[k] ? GLP_FX : GLP_DB, live_.min[k],
                       live_.max[k]);
      glp_set_obj_coef(lp, k + 1, scaled ? -1e-9 * cost_[k] : cost_[k]);
      std::vector<int> rows(d + 1);
      std::vector<double> values(d + 1);
      for (int r = 0; r < d; ++r) {
        rows[r + 1] = r + 1;
        values[r + 1] = live_.columns(r, k);
      }
      glp_set_mat_col(lp, k + 1, d, rows.data(), values.data());
    }
    if (scaled) {
      glp_set_col_bnds(lp, m + 1, GLP_DB, 0.0, 1.0);
      glp_set_obj_coef(lp, m + 1, 1.0);
    }
    glp_adv_basis(lp, 0);
    return lp;
  }

  bool Solve(glp_prob* lp) const {
    if (glp_simplex(lp, &parameters_) != 0) {
      glp_adv_basis(lp, 0);
      if (glp_simplex(lp, &parameters_) != 0) return false;
    }
    return glp_get_status(lp) == GLP_OPT;
  }

  // Removes the simplex's tolerance-sized residual: a least-squares correction on the thrusters
  // strictly inside their bounds.
  void Polish(Eigen::VectorXd& t, const Eigen::VectorXd& target) const {
    std::vector<int> inside;
    for (int k = 0; k < t.size(); ++k) {
      if (t[k] > live_.min[k] + 1e-12 && t[k] < live_.max[k] - 1e-12) inside.push_back(k);
    }
    if (inside.empty()) return;
    Eigen::MatrixXd b(live_.columns.rows(), inside.size());
    for (std::size_t j = 0; j < inside.size(); ++j) b.col(j) = live_.columns.col(inside[j]);
    const Eigen::VectorXd correction =
        b.completeOrthogonalDecomposition().solve(target - live_.columns * t);
    for (std::size_t j = 0; j < inside.size(); ++j) {
      const int k = inside[j];
      t[k] = std::clamp(t[k] + correction[j], live_.min[k], live_.max[k]);
    }
  }

  const AllocationProblem problem_;
  LiveColumns live_;
  Eigen::VectorXd cost_;
  glp_prob* exact_ = nullptr;
  glp_prob* scaled_ = nullptr;
  mutable glp_smcp parameters_;
  mutable std::mutex lock_;
};

}  // namespace

std::unique_ptr<Allocator> make_lp(const AllocationProblem& problem,
                                   const AllocatorOptions& options) {
  return std::make_unique<Lp>(problem, options);
}

}  // namespace thrustspace::alloc::internal

namespace thrustspace::alloc {

void release_thread_lp_environment() { glp_free_env(); }

}  // namespace thrustspace::alloc
