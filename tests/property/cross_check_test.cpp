// Three independent answers to "does this layout (minus this failure subset) still positively span
// torque space?", over 5,000 seeded random layouts: the fast audit, the exact per-subset path
// (exact attainable set and hyperplane-cut redundancy), and GLPK's exact rational simplex deciding
// whether the cone of the columns contains +-e_x, +-e_y, +-e_z. Most layouts are snapped to a small
// integer lattice, so parallel, antiparallel, coplanar, zero and rank-deficient columns are common.
// Zero mismatches allowed.
#include <glpk.h>
#include <gtest/gtest.h>

#include <random>

#include "geom/audit.h"
#include "geom/effectiveness.h"
#include "geom/layout.h"

namespace thrustspace::geom {
namespace {

// 5,000 in the Release test run (about 55 s); the sanitizer run, about 10x slower, repeats the
// first 500, which already reach every kind of column (the memory checks are about code paths,
// not about the sample's size).
#ifdef THRUSTSPACE_SANITIZED
constexpr int kLayouts = 500;
#else
constexpr int kLayouts = 5000;
#endif
constexpr uint64_t kSeed = 20261213;

// True when the columns' cone contains every +-e_k, decided by GLPK's exact (rational) simplex.
bool ConeContainsUnitVectors(const Eigen::MatrixXd& columns) {
  const int n = static_cast<int>(columns.cols());
  if (n == 0) return false;
  glp_term_out(GLP_OFF);
  glp_prob* lp = glp_create_prob();
  glp_add_rows(lp, 3);
  glp_add_cols(lp, n);
  std::vector<int> rows(4);
  std::vector<double> values(4);
  for (int i = 0; i < n; ++i) {
    glp_set_col_bnds(lp, i + 1, GLP_LO, 0.0, 0.0);
    for (int r = 0; r < 3; ++r) {
      rows[r + 1] = r + 1;
      values[r + 1] = columns(r, i);
    }
    glp_set_mat_col(lp, i + 1, 3, rows.data(), values.data());
  }
  glp_smcp parameters;
  glp_init_smcp(&parameters);
  parameters.msg_lev = GLP_MSG_OFF;
  bool contains = true;
  for (int axis = 0; axis < 3 && contains; ++axis) {
    for (double sign : {1.0, -1.0}) {
      for (int r = 0; r < 3; ++r) {
        const double target = r == axis ? sign : 0.0;
        glp_set_row_bnds(lp, r + 1, GLP_FX, target, target);
      }
      glp_adv_basis(lp, 0);
      glp_exact(lp, &parameters);  // rational arithmetic on the exact doubles
      const int status = glp_get_status(lp);
      if (status != GLP_OPT && status != GLP_FEAS) {
        contains = false;
        break;
      }
    }
  }
  glp_delete_prob(lp);
  return contains;
}

Layout RandomLayout(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> count(3, 8), kind(0, 3), lattice2(-2, 2), lattice1(-1, 1);
  std::normal_distribution<double> normal(0.0, 1.0);
  Layout layout;
  layout.source = "random";
  const int n = count(rng);
  const int k = kind(rng);
  for (int i = 0; i < n; ++i) {
    Thruster t;
    t.id = std::to_string(i + 1);
    if (k <= 1) {
      t.torque_arm_m = Eigen::Vector3d(lattice2(rng), lattice2(rng), lattice2(rng));
    } else if (k == 2) {
      t.torque_arm_m = Eigen::Vector3d(lattice1(rng), lattice1(rng), lattice1(rng));
    } else {
      t.torque_arm_m = Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    }
    t.max_thrust_N = 1.0 + (i % 3);
    t.min_thrust_N = 0.0;
    layout.thrusters.push_back(t);
  }
  return layout;
}

TEST(CrossCheck, FastAuditExactPathAndLpAgreeOnRandomLayouts) {
  std::mt19937_64 rng(kSeed);
  long subsets_fast_vs_exact = 0, subsets_vs_lp = 0, active_seen = 0, inactive_seen = 0;
  int mismatches = 0;
  for (int trial = 0; trial < kLayouts; ++trial) {
    const Layout layout = RandomLayout(rng);
    const int n = layout.size();
    AuditOptions options;
    options.threads = 1;
    std::vector<SubsetRecord> records;
    options.on_records = [&](const std::vector<SubsetRecord>& batch) {
      records.insert(records.end(), batch.begin(), batch.end());
    };
    const AuditSummary summary = audit(layout, options);
    ASSERT_EQ(records.size(), uint64_t{1} << n);
    const SubsetRecord nominal = exact_subset_record(layout, options, 0);
    const Eigen::MatrixXd b = effectiveness_matrix(layout, Space::kTorque);
    // Every subset against the exact path for small layouts; a seeded sample beyond 6 thrusters.
    std::uniform_int_distribution<std::size_t> pick(0, records.size() - 1);
    std::vector<std::size_t> chosen;
    if (n <= 6) {
      for (std::size_t k = 0; k < records.size(); ++k) chosen.push_back(k);
    } else {
      for (int k = 0; k < 24; ++k) chosen.push_back(pick(rng));
    }
    int lp_checks = 0;
    for (std::size_t k : chosen) {
      const SubsetRecord& fast = records[k];
      const SubsetRecord exact = exact_subset_record(layout, options, fast.failed);
      const std::string diff =
          compare_records(fast, exact, nominal.ams_volume, nominal.inscribed_radius);
      ++subsets_fast_vs_exact;
      if (!diff.empty()) {
        ++mismatches;
        ADD_FAILURE() << "trial " << trial << " subset " << fast.failed << ": " << diff;
      }
      // The LP on the nominal layout and on up to 8 subsets per layout.
      if (lp_checks < 8 || fast.failed == 0) {
        ++lp_checks;
        std::vector<int> live;
        for (int i = 0; i < n; ++i) {
          if (!((fast.failed >> i) & 1)) live.push_back(i);
        }
        Eigen::MatrixXd remaining(3, live.size());
        for (std::size_t j = 0; j < live.size(); ++j) remaining.col(j) = b.col(live[j]);
        const bool lp_active = ConeContainsUnitVectors(remaining);
        ++subsets_vs_lp;
        (lp_active ? active_seen : inactive_seen)++;
        if (lp_active != fast.active || lp_active != exact.active) {
          ++mismatches;
          ADD_FAILURE() << "trial " << trial << " subset " << fast.failed << ": LP says "
                        << lp_active << ", fast " << fast.active << ", exact " << exact.active;
        }
      }
    }
    if (mismatches > 20) FAIL() << "stopping after 20 mismatches";
    (void)summary;
  }
  EXPECT_EQ(mismatches, 0);
  // The sample is not degenerate: both outcomes are common.
  EXPECT_GT(active_seen, kLayouts / 10);
  EXPECT_GT(inactive_seen, kLayouts / 10);
  std::printf(
      "cross-checked %d layouts: %ld subsets fast vs exact, %ld against the LP (%ld active, "
      "%ld not)\n",
      kLayouts, subsets_fast_vs_exact, subsets_vs_lp, active_seen, inactive_seen);
}

}  // namespace
}  // namespace thrustspace::geom
