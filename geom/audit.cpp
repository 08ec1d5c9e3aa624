#include "geom/audit.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <bit>
#include <climits>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "geom/attainable_set.h"
#include "geom/input_error.h"
#include "geom/internal/exact_attainable_set.h"
#include "geom/internal/integer_zonotope.h"
#include "geom/internal/side_tables.h"
#include "geom/parallel.h"
#include "geom/redundancy.h"

namespace thrustspace::geom {
namespace {

using internal::Hyperplane;
using internal::IntegerVector;

using internal::FixedPoint;

// Everything about a layout that subsets share. Sides: index 2p is +n_p, 2p+1 is -n_p.
struct Model {
  int n = 0;
  int dimension = 3;
  int rank = 0;
  int sides = 0;
  // support[i * sides + s]: thruster i's share of the support h(u_s) = max over Z of u_s . x,
  // with u_s the unit normal of side s (fixed point).
  std::vector<int64_t> support;
  // pushes[i * sides + s]: 1 when thruster i pushes strictly to side s.
  std::vector<int8_t> pushes;  // 0 or 1 (counts stay below 128: at most 64 thrusters)
  FixedPoint support_scale;
  // Closed-form volume terms of D-subsets (fixed point); 3-D: dense [i][j][k], 6-D: by mask.
  // 3-D: plane x of the term table, term(i, j, x) for i < j packed row by row (PairIndex), per x.
  std::vector<int64_t> planes;
  std::size_t pairs = 0;                       // n (n - 1) / 2
  std::size_t PairIndex(int i, int j) const {  // i < j
    return static_cast<std::size_t>(i) * n - static_cast<std::size_t>(i) * (i + 1) / 2 +
           (j - i - 1);
  }
  std::vector<std::pair<uint64_t, int64_t>> sextuples;
  FixedPoint volume_scale;
  // With few distinct column directions (classes), the volume comes from the class widths
  // instead: V = sum over D-subsets S of classes of |det(q_S)| prod_{c in S} W_c, W_c the summed
  // width ((max - min) |col_i|) of the class's live thrusters along its unit direction q_c.
  bool by_class = false;
  std::vector<int> class_of;         // per thruster, -1 for a zero column
  std::vector<int64_t> class_width;  // per thruster: its width along q_c (fixed point)
  FixedPoint width_scale;
  std::vector<std::pair<std::vector<int>, double>> class_terms;  // (classes, |det(q_S)|)
  int classes = 0;
};

mpq_class ExactDeterminant(const internal::RationalMatrix& columns, const std::vector<int>& pick) {
  const int d = static_cast<int>(pick.size());
  std::vector<std::vector<mpq_class>> m(d, std::vector<mpq_class>(d));
  for (int r = 0; r < d; ++r) {
    for (int c = 0; c < d; ++c) m[r][c] = internal::to_mpq(columns(r, pick[c]));
  }
  return internal::rational_determinant(std::move(m));
}

Model BuildModel(const Layout& layout, const AuditOptions& options) {
  Model model;
  model.n = layout.size();
  const internal::SideTables tables =
      internal::side_tables(layout, options.space, options.force_scale_m);
  const internal::RationalMatrix& exact = tables.exact;
  const Eigen::MatrixXd& columns = tables.columns;
  const int d = tables.dimension;
  model.dimension = d;
  model.rank = tables.rank;
  const internal::IntegerZonotope& z = tables.zonotope;

  // Supports and pushes per hyperplane side, in double first.
  std::vector<std::vector<double>> share;  // [side][thruster]
  std::vector<std::vector<int32_t>> push;
  for (int side = 0; side < tables.sides; ++side) {
    std::vector<double> s(model.n, 0.0);
    std::vector<int32_t> p(model.n, 0);
    for (int i = 0; i < model.n; ++i) {
      const double along = tables.projection[static_cast<std::size_t>(side) * model.n + i];
      if (along == 0.0) continue;
      const Thruster& t = layout.thrusters[i];
      // max over [min, max] of T * along: the bound on the side the column points to.
      const double reach = along > 0 ? t.max_thrust_N : -t.min_thrust_N;
      s[i] = reach * std::abs(along);
      p[i] = reach > 0.0 ? 1 : 0;
    }
    share.push_back(std::move(s));
    push.push_back(std::move(p));
  }
  model.sides = static_cast<int>(share.size());
  double largest = 0.0;
  for (const auto& s : share) {
    double sum = 0.0;
    for (double x : s) sum += x;
    largest = std::max(largest, sum);
  }
  model.support_scale = FixedPoint::For(largest);
  model.support.assign(static_cast<std::size_t>(model.n) * model.sides, 0);
  model.pushes.assign(static_cast<std::size_t>(model.n) * model.sides, 0);
  for (int s = 0; s < model.sides; ++s) {
    for (int i = 0; i < model.n; ++i) {
      model.support[static_cast<std::size_t>(i) * model.sides + s] =
          model.support_scale.Of(share[s][i]);
      model.pushes[static_cast<std::size_t>(i) * model.sides + s] = static_cast<int8_t>(push[s][i]);
    }
  }

  std::vector<double> width(model.n);
  for (int i = 0; i < model.n; ++i) {
    width[i] = layout.thrusters[i].max_thrust_N - layout.thrusters[i].min_thrust_N;
  }
  // The class formula when it has few terms (always exact in which terms vanish: the sign of each
  // class determinant is taken exactly).
  const int m = z.classes();
  std::vector<std::pair<std::vector<int>, double>> class_terms;
  bool small = m <= 12;
  if (small && m >= d) {
    std::vector<Eigen::VectorXd> unit(m);
    for (int c = 0; c < m; ++c) unit[c] = internal::unit_double(z.direction[c]);
    std::vector<int> pick(d);
    for (int i = 0; i < d; ++i) pick[i] = i;
    while (true) {
      std::vector<IntegerVector> rows;
      Eigen::MatrixXd q(d, d);
      for (int j = 0; j < d; ++j) {
        rows.push_back(z.direction[pick[j]]);
        q.col(j) = unit[pick[j]];
      }
      if (sgn(internal::determinant(rows)) != 0) {
        class_terms.emplace_back(pick, std::abs(q.determinant()));
      }
      if (!internal::next_combination(pick, m)) break;
    }
  }
  if (small && class_terms.size() <= 256) {
    model.by_class = true;
    model.classes = m;
    model.class_terms = std::move(class_terms);
    model.class_of = z.class_of;
    std::vector<double> along(model.n, 0.0);
    std::vector<double> class_total(m, 0.0);
    for (int i = 0; i < model.n; ++i) {
      if (z.class_of[i] < 0) continue;
      along[i] = width[i] * columns.col(i).norm();
      class_total[z.class_of[i]] += along[i];
    }
    model.width_scale =
        FixedPoint::For(m == 0 ? 0.0 : *std::max_element(class_total.begin(), class_total.end()));
    model.class_width.resize(model.n);
    for (int i = 0; i < model.n; ++i) model.class_width[i] = model.width_scale.Of(along[i]);
  }
  if (model.by_class) return model;

  // Closed-form volume terms |det| prod (max - min), each exact in sign and zero-ness.
  double total = 0.0;
  if (d == 3) {
    std::vector<double> terms(static_cast<std::size_t>(model.n) * model.n * model.n, 0.0);
    for (int i = 0; i < model.n; ++i) {
      for (int j = i + 1; j < model.n; ++j) {
        for (int k = j + 1; k < model.n; ++k) {
          const double term =
              internal::triple_determinant(tables, i, j, k) * width[i] * width[j] * width[k];
          total += term;
          for (const auto& [a, b, c] :
               {std::array{i, j, k}, std::array{i, k, j}, std::array{j, i, k}, std::array{j, k, i},
                std::array{k, i, j}, std::array{k, j, i}}) {
            terms[(static_cast<std::size_t>(a) * model.n + b) * model.n + c] = term;
          }
        }
      }
    }
    model.volume_scale = FixedPoint::For(total);
    const int n = model.n;
    model.pairs = static_cast<std::size_t>(n) * (n - 1) / 2;
    model.planes.resize(model.pairs * n);
    for (int x = 0; x < n; ++x) {
      for (int i = 0; i < n; ++i) {
        for (int j = i + 1; j < n; ++j) {
          model.planes[x * model.pairs + model.PairIndex(i, j)] =
              model.volume_scale.Of(terms[(static_cast<std::size_t>(x) * n + i) * n + j]);
        }
      }
    }
  } else {
    std::vector<std::pair<uint64_t, double>> terms;
    std::vector<int> pick(d);
    for (int i = 0; i < d; ++i) pick[i] = i;
    while (model.n >= d) {
      const double det = internal::to_double(ExactDeterminant(exact, pick));
      if (det != 0.0) {
        double term = std::abs(det);
        uint64_t mask = 0;
        for (int i : pick) {
          term *= width[i];
          mask |= uint64_t{1} << i;
        }
        terms.emplace_back(mask, term);
        total += term;
      }
      if (!internal::next_combination(pick, model.n)) break;
    }
    model.volume_scale = FixedPoint::For(total);
    for (const auto& [mask, term] : terms) {
      model.sextuples.emplace_back(mask, model.volume_scale.Of(term));
    }
  }
  return model;
}

// x[k] += sign * d[k] for k < count, returning the least x[k] (the largest value of T when
// count is 0). The audit's inner loop: compiled for AVX-512 and AVX2 as well as the baseline and
// picked at run time (GCC's target_clones), since the builds target generic x86-64; sixteen
// running minima, so that the vector minimum is not one long dependency chain.
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__) && \
    !defined(__SANITIZE_ADDRESS__)
#define THRUSTSPACE_VECTOR_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define THRUSTSPACE_VECTOR_CLONES
#endif
template <typename T, bool kSubtract>
THRUSTSPACE_VECTOR_CLONES T AddAndMinLoop(T* __restrict x, const T* __restrict d, int count) {
  constexpr int kLanes = 128 / sizeof(T) < 16 ? 16 : 128 / sizeof(T);
  T least[kLanes];
  for (T& l : least) l = std::numeric_limits<T>::max();
  int k = 0;
  for (; k + kLanes <= count; k += kLanes) {
    for (int j = 0; j < kLanes; ++j) {
      const T v = static_cast<T>(kSubtract ? x[k + j] - d[k + j] : x[k + j] + d[k + j]);
      x[k + j] = v;
      least[j] = v < least[j] ? v : least[j];
    }
  }
  for (; k < count; ++k) {
    x[k] = static_cast<T>(kSubtract ? x[k] - d[k] : x[k] + d[k]);
    least[0] = x[k] < least[0] ? x[k] : least[0];
  }
  T out = least[0];
  for (T l : least) out = l < out ? l : out;
  return out;
}
template <typename T>
inline T AddAndMin(T* x, const T* d, int count, int sign) {
  if (count < 64) {
    // Few sides (a layout with few column directions): a plain inline loop beats the dispatch.
    T least = std::numeric_limits<T>::max();
    for (int k = 0; k < count; ++k) {
      x[k] = static_cast<T>(x[k] + sign * d[k]);
      least = x[k] < least ? x[k] : least;
    }
    return least;
  }
  return sign > 0 ? AddAndMinLoop<T, false>(x, d, count) : AddAndMinLoop<T, true>(x, d, count);
}

// x[k] += sign * d[k] (no minimum).
template <bool kSubtract>
THRUSTSPACE_VECTOR_CLONES void AddLoop(int64_t* __restrict x, const int64_t* __restrict d,
                                       std::size_t count) {
  for (std::size_t k = 0; k < count; ++k) x[k] = kSubtract ? x[k] - d[k] : x[k] + d[k];
}

// The incremental state of one remainder (live = thrusters not failed). Each thruster toggle
// updates the supports and weak-side counts and takes their minima in the same pass; in 3-D the
// volume change of a toggle comes from pair sums Q[i][j] = sum over live k of term(i, j, k), kept
// up to date by one plane of the term table per toggle (the upper triangle: Q is symmetric).
class State {
 public:
  explicit State(const Model& model)
      : m_(model), support_(model.sides), count_(model.sides), class_weight_(model.classes) {
    if (!m_.by_class && m_.dimension == 3) pair_.assign(m_.pairs, 0);
  }

  void Reset(uint64_t failed) {
    failed_ = failed;
    std::fill(support_.begin(), support_.end(), 0);
    std::fill(count_.begin(), count_.end(), 0);
    std::fill(class_weight_.begin(), class_weight_.end(), 0);
    for (int i = 0; i < m_.n; ++i) {
      if (!IsFailed(i)) AddThruster(i, 1);
    }
    Minima();
    volume_ = 0;
    if (m_.by_class) return;
    if (m_.dimension == 3) {
      const uint64_t live = Live();
      std::fill(pair_.begin(), pair_.end(), 0);
      for (uint64_t a = live; a != 0; a &= a - 1) AddPlane(std::countr_zero(a), 1);
      // Each triple is counted once per member: 3 V, which may pass 2^63 (V < 2^62) but not 2^64.
      uint64_t thrice = 0;
      for (uint64_t a = live; a != 0; a &= a - 1) {
        thrice += static_cast<uint64_t>(PairSum(std::countr_zero(a)));
      }
      volume_ = static_cast<int64_t>(thrice / 3);
    } else {
      const uint64_t live = Live();
      for (const auto& [mask, term] : m_.sextuples) {
        if ((mask & live) == mask) volume_ += term;
      }
    }
  }

  // Moves to another subset by toggling the thrusters that differ.
  void MoveTo(uint64_t failed) {
    uint64_t change = failed ^ failed_;
    // Revive first, then fail: the volume deltas are taken over the live set at each step.
    for (uint64_t x = change & failed_; x != 0; x &= x - 1) Toggle(std::countr_zero(x), true);
    for (uint64_t x = change & failed; x != 0; x &= x - 1) Toggle(std::countr_zero(x), false);
    failed_ = failed;
  }

  int MinCount() const { return m_.sides == 0 ? 0 : min_count_; }
  int64_t MinSupport() const { return m_.sides == 0 ? 0 : min_support_; }
  double Volume() const {
    if (!m_.by_class) return m_.volume_scale.Value(volume_);
    double volume = 0.0;
    for (const auto& [classes, det] : m_.class_terms) {
      double term = det;
      for (int c : classes) term *= m_.width_scale.Value(class_weight_[c]);
      volume += term;
    }
    return volume;
  }

 private:
  bool IsFailed(int i) const { return (failed_ >> i) & 1; }
  uint64_t Live() const {
    const uint64_t all = m_.n == 64 ? ~uint64_t{0} : (uint64_t{1} << m_.n) - 1;
    return all & ~failed_;
  }

  void Minima() {
    int64_t support = INT64_MAX;
    int8_t count = std::numeric_limits<int8_t>::max();
    for (int k = 0; k < m_.sides; ++k) {
      support = std::min(support, support_[k]);
      count = std::min(count, count_[k]);
    }
    min_support_ = support;
    min_count_ = count;
  }

  // Adds (sign 1) or removes (-1) thruster i's supports and pushes, and takes the minima.
  void AddThruster(int i, int sign) {
    // data() + offset, not &v[offset]: with no hyperplanes (a layout of rank < 3) the tables are
    // empty, and indexing an empty vector is undefined (found by layout_json_fuzzer with UBSan).
    const std::size_t at = static_cast<std::size_t>(i) * m_.sides;
    min_support_ = AddAndMin(support_.data(), m_.support.data() + at, m_.sides, sign);
    min_count_ = AddAndMin(count_.data(), m_.pushes.data() + at, m_.sides, sign);
    if (m_.by_class && m_.class_of[i] >= 0)
      class_weight_[m_.class_of[i]] += sign * m_.class_width[i];
  }

  // Q += sign * plane x of the term table (term(i, j, x) for all i < j).
  void AddPlane(int x, int sign) {
    const int64_t* plane = m_.planes.data() + x * m_.pairs;
    if (sign > 0) {
      AddLoop<false>(pair_.data(), plane, m_.pairs);
    } else {
      AddLoop<true>(pair_.data(), plane, m_.pairs);
    }
  }
  // 2 x the sum over live pairs j < k of term(x, j, k), from Q (Q[x][j] = Q[j][x], stored once).
  int64_t PairSum(int x) const {
    int64_t sum = 0;
    for (uint64_t b = Live(); b != 0; b &= b - 1) {
      const int j = std::countr_zero(b);
      if (j != x) sum += pair_[j < x ? m_.PairIndex(j, x) : m_.PairIndex(x, j)];
    }
    return sum / 2;
  }

  // Thruster i becomes live (revive) or failed; failed_ is updated bit by bit.
  void Toggle(int i, bool revive) {
    if (revive) failed_ &= ~(uint64_t{1} << i);
    if (m_.by_class) {
      AddThruster(i, revive ? 1 : -1);
      if (!revive) failed_ |= uint64_t{1} << i;
      return;
    }
    int64_t delta = 0;
    if (m_.dimension == 3) {
      // Q[i][j] sums over live k, and term(i, j, i) = 0: i's own state does not enter.
      delta = PairSum(i);
      AddPlane(i, revive ? 1 : -1);
    } else {
      const uint64_t others = Live() & ~(uint64_t{1} << i);
      const uint64_t bit = uint64_t{1} << i;
      for (const auto& [mask, term] : m_.sextuples) {
        if ((mask & bit) && ((mask & ~bit) & others) == (mask & ~bit)) delta += term;
      }
    }
    if (revive) {
      volume_ += delta;
      AddThruster(i, 1);
    } else {
      volume_ -= delta;
      AddThruster(i, -1);
      failed_ |= uint64_t{1} << i;
    }
  }

  const Model& m_;
  uint64_t failed_ = 0;
  std::vector<int64_t> support_;
  std::vector<int8_t> count_;
  std::vector<int64_t> class_weight_;
  std::vector<int64_t> pair_;  // 3-D closed form: Q[i][j] for i < j, packed as Model::planes
  int64_t volume_ = 0;
  int64_t min_support_ = 0;
  int8_t min_count_ = 0;
};

// One worker's results; cache-line aligned so that workers never write to a shared line.
struct alignas(64) Partial {
  std::vector<SubsetRecord> records;
  std::vector<uint64_t> active, checked, covered;
  std::vector<WorstRadius> worst;
  std::vector<bool> has_worst;
  std::vector<double> smallest_volume;
  uint64_t fallbacks = 0;
};

class Auditor {
 public:
  Auditor(const Layout& layout, const AuditOptions& options)
      : layout_(layout), options_(options), model_(BuildModel(layout, options)) {
    State nominal(model_);
    nominal.Reset(0);
    nominal_radius_ = model_.support_scale.Value(nominal.MinSupport());
  }

  const Model& model() const { return model_; }
  double nominal_radius() const { return nominal_radius_; }

  // Evaluates the subsets mask_at(first..last) in order.
  template <typename MaskAt>
  Partial Run(const MaskAt& mask_at, uint64_t first, uint64_t last, bool keep_records) const {
    Partial out;
    Run(mask_at, first, last, keep_records, out);
    return out;
  }

  // The same into `out`, reusing its record storage (no fresh pages per chunk).
  template <typename MaskAt>
  void Run(const MaskAt& mask_at, uint64_t first, uint64_t last, bool keep_records,
           Partial& out) const {
    const int n = model_.n;
    out.records.clear();
    out.fallbacks = 0;
    out.active.assign(n + 1, 0);
    out.smallest_volume.assign(n + 1, HUGE_VAL);
    out.checked.assign(n + 1, 0);
    out.covered.assign(n + 1, 0);
    out.worst.assign(n + 1, {});
    out.has_worst.assign(n + 1, false);
    if (keep_records) out.records.reserve(last - first);
    State state(model_);
    for (uint64_t k = first; k < last; ++k) {
      const uint64_t mask = mask_at(k);
      if (k == first) {
        state.Reset(mask);
      } else {
        state.MoveTo(mask);
      }
      SubsetRecord r = Evaluate(state, mask, out.fallbacks);
      const int f = r.failures;
      ++out.checked[f];
      if (r.active) ++out.active[f];
      if (r.covered.value_or(false)) ++out.covered[f];
      out.smallest_volume[f] = std::min(out.smallest_volume[f], r.ams_volume);
      if (!out.has_worst[f] || r.inscribed_radius < out.worst[f].inscribed_radius) {
        out.worst[f] = {f, r.inscribed_radius, mask};
        out.has_worst[f] = true;
      }
      if (keep_records) out.records.push_back(r);
    }
  }

 private:
  SubsetRecord Evaluate(const State& state, uint64_t mask, uint64_t& fallbacks) const {
    SubsetRecord r;
    r.failed = mask;
    r.failures = std::popcount(mask);
    const bool full_rank = model_.rank == model_.dimension;
    r.redundancy_level = full_rank ? state.MinCount() - 1 : -1;
    r.active = r.redundancy_level >= 0;
    r.ams_volume = state.Volume();
    r.inscribed_radius = r.active ? model_.support_scale.Value(state.MinSupport()) : 0.0;
    if (options_.sphere_radius) {
      const double radius = *options_.sphere_radius;
      if (!r.active) {
        r.covered = false;
      } else if (std::abs(r.inscribed_radius - radius) <=
                 1e-12 * std::max(radius, nominal_radius_)) {
        r.covered = exact_subset_record(layout_, options_, mask).covered;
        ++fallbacks;
      } else {
        r.covered = r.inscribed_radius >= radius;
      }
    }
    return r;
  }

  const Layout& layout_;
  const AuditOptions& options_;
  Model model_;
  double nominal_radius_ = 0.0;
};

void CheckAuditable(const Layout& layout, const AuditOptions& options) {
  const int n = layout.size();
  if (n > kMaxAuditThrusters) {
    throw InputError(layout.source, "thrusters",
                     "at most " + std::to_string(kMaxAuditThrusters) + " thrusters for an audit",
                     std::to_string(n));
  }
  if (options.max_failures && *options.max_failures < 0) {
    throw InputError("AuditOptions::max_failures", "", "a number of failures >= 0",
                     std::to_string(*options.max_failures));
  }
  const bool full = !options.max_failures || *options.max_failures >= n;
  if (!full && !options.allow_long_runs) {
    const AuditWork work = audit_work_estimate(n, options.max_failures);
    if (work.estimated_seconds > kMaxAuditEstimate_s) {
      int smaller = *options.max_failures;
      while (smaller > 0 && audit_work_estimate(n, smaller).estimated_seconds > kMaxAuditEstimate_s)
        --smaller;
      char found[200];
      std::snprintf(found, sizeof found,
                    "%.3g subsets of at most %d failures of %d thrusters, about %.2g hours",
                    work.subsets, *options.max_failures, n, work.estimated_seconds / 3600.0);
      throw InputError("AuditOptions::max_failures", "",
                       "an audit estimated at most one hour (AuditOptions::max_failures " +
                           std::to_string(smaller) +
                           " fits; AuditOptions::allow_long_runs runs it anyway)",
                       found);
    }
  }
  // The required-thrust sizing keeps one record per subset of at most `tolerate` failures.
  const int tolerate = options.tolerate.value_or(layout.mission.redundancy_level.value_or(0));
  if (options.sphere_radius && tolerate > 0 && !options.allow_long_runs) {
    const AuditWork sizing = audit_work_estimate(n, tolerate);
    if (sizing.subsets > 1e7 || sizing.estimated_seconds > kMaxAuditEstimate_s) {
      char found[160];
      std::snprintf(found, sizeof found, "%.3g subsets of at most %d failures of %d thrusters",
                    sizing.subsets, tolerate, n);
      throw InputError("AuditOptions::tolerate", "",
                       "a thrust sizing of at most 1e7 subsets and about an hour "
                       "(AuditOptions::allow_long_runs runs it anyway)",
                       found);
    }
  }
  if (full && n > kMaxFullEnumerationThrusters) {
    throw InputError(layout.source, "",
                     "at most " + std::to_string(kMaxFullEnumerationThrusters) +
                         " thrusters for a full enumeration of 2^n failure subsets (use "
                         "AuditOptions::max_failures K, or reliability::layout_reliability for "
                         "the cut-set method)",
                     std::to_string(n) + " thrusters");
  }
  if (options.space == Space::kWrench && n > 24) {
    throw InputError(layout.source, "", "at most 24 thrusters for a wrench-space audit",
                     std::to_string(n));
  }
  for (int i = 0; i < n; ++i) {
    if (layout.thrusters[i].min_thrust_N > 0.0) {
      throw InputError(layout.source, "thrusters[" + std::to_string(i) + "].min_thrust_N",
                       "min_thrust_N <= 0 for an audit (zero thrust must be attainable)",
                       std::to_string(layout.thrusters[i].min_thrust_N));
    }
  }
  if (options.tolerate && *options.tolerate < 0) {
    throw InputError("AuditOptions::tolerate", "", "a number of failures >= 0",
                     std::to_string(*options.tolerate));
  }
}

// Subsets of at most k failures, by size then lexicographic (the next combination of equal size
// by Gosper's hack).
// C(n, k) for n <= 64, exactly (C(64, 32) < 2^63).
uint64_t Binomial(int n, int k) {
  if (k < 0 || k > n) return 0;
  k = std::min(k, n - k);
  uint64_t c = 1;
  for (int i = 1; i <= k; ++i) {
    // c * m / i without overflowing c * m: c = q i + r, and i divides c * m, so it divides r * m.
    const uint64_t m = static_cast<uint64_t>(n - k + i);
    c = c / i * m + c % i * m / i;
  }
  return c;
}

std::vector<uint64_t> LimitedSubsets(int n, int k) {
  std::vector<uint64_t> out;
  out.push_back(0);
  for (int size = 1; size <= std::min(k, n); ++size) {
    uint64_t x = size == 64 ? ~uint64_t{0} : (uint64_t{1} << size) - 1;
    while (true) {
      out.push_back(x);
      const uint64_t lowest = x & (~x + 1);
      const uint64_t ripple = x + lowest;
      if (ripple == 0) break;  // x held the top bits of a 64-bit word
      const uint64_t next = (((ripple ^ x) >> 2) / lowest) | ripple;
      if (n < 64 && next >= (uint64_t{1} << n)) break;
      x = next;
    }
  }
  return out;
}

// The smallest common max thrust covering the sphere after every subset of <= tolerate failures.
std::optional<double> RequiredThrust(const Layout& layout, const AuditOptions& options,
                                     int tolerate) {
  if (!options.sphere_radius) return std::nullopt;
  const Layout unit = unit_thrust_layout(layout);
  AuditOptions unit_options;
  unit_options.space = options.space;
  unit_options.force_scale_m = options.force_scale_m;
  const Auditor auditor(unit, unit_options);
  const std::vector<uint64_t> masks = LimitedSubsets(layout.size(), tolerate);
  const Partial p = auditor.Run([&](uint64_t k) { return masks[k]; }, 0, masks.size(), true);

  double worst = HUGE_VAL;
  for (const SubsetRecord& r : p.records) worst = std::min(worst, r.inscribed_radius);
  if (!(worst > 0.0)) return std::nullopt;
  // The exact worst radius among the subsets that come near the double estimate.
  mpq_class best = -1;
  for (const SubsetRecord& r : p.records) {
    if (r.inscribed_radius > worst * (1 + 1e-9)) continue;
    AttainableSetOptions set;
    set.space = options.space;
    set.force_scale_m = options.force_scale_m;
    set.failed = mask_indices(r.failed, layout.size());
    const mpq_class q = internal::exact_attainable_set(unit, set).inscribed_radius_squared;
    if (sgn(best) < 0 || q < best) best = q;
  }
  return *options.sphere_radius / std::sqrt(internal::to_double(best));
}

}  // namespace

AuditWork audit_work_estimate(int thrusters, std::optional<int> max_failures) {
  AuditWork work;
  const int bound = max_failures ? std::min(*max_failures, thrusters) : thrusters;
  for (int k = 0; k <= bound; ++k) work.subsets += static_cast<double>(Binomial(thrusters, k));
  work.estimated_seconds = work.subsets * 1e-9 * thrusters * thrusters * thrusters;
  return work;
}

uint64_t limited_subset(int n, int bound, uint64_t k) {
  int size = 0;
  while (size < bound && k >= Binomial(n, size)) k -= Binomial(n, size++);
  // Colex unranking: the largest c with C(c, i) <= k for i = size, ..., 1.
  uint64_t mask = 0;
  int c = n;
  for (int i = size; i >= 1; --i) {
    do {
      --c;
    } while (Binomial(c, i) > k);
    mask |= uint64_t{1} << c;
    k -= Binomial(c, i);
  }
  return mask;
}

std::vector<int> mask_indices(uint64_t mask, int n) {
  std::vector<int> out;
  for (int i = 0; i < n && i < 64; ++i) {
    if ((mask >> i) & 1) out.push_back(i);
  }
  return out;
}

std::vector<uint64_t> audit_subsets(int thrusters, std::optional<int> max_failures) {
  if (max_failures && *max_failures < thrusters) return LimitedSubsets(thrusters, *max_failures);
  std::vector<uint64_t> out(uint64_t{1} << thrusters);
  for (uint64_t k = 0; k < out.size(); ++k) out[k] = k ^ (k >> 1);  // Gray code
  return out;
}

SubsetRecord exact_subset_record(const Layout& layout, const AuditOptions& options,
                                 uint64_t failed) {
  AttainableSetOptions set;
  set.space = options.space;
  set.force_scale_m = options.force_scale_m;
  set.sphere_radius = options.sphere_radius;
  set.failed = mask_indices(failed, layout.size());
  set.stuck_on = options.stuck_on;
  const AttainableSet ams = attainable_set(layout, set);
  std::vector<int> uncommanded = set.failed;
  uncommanded.insert(uncommanded.end(), options.stuck_on.begin(), options.stuck_on.end());
  const Redundancy red = redundancy(layout, options.space, uncommanded);
  SubsetRecord r;
  r.failed = failed;
  r.failures = std::popcount(failed);
  r.active = options.stuck_on.empty() ? red.positively_spanning : ams.origin_interior;
  r.redundancy_level = red.level;
  r.ams_volume = ams.volume;
  r.inscribed_radius = ams.inscribed_radius;
  r.covered = ams.sphere_covered;
  return r;
}

std::string compare_records(const SubsetRecord& fast, const SubsetRecord& exact,
                            double nominal_volume, double nominal_radius) {
  std::ostringstream out;
  if (fast.active != exact.active)
    out << "active " << fast.active << " vs " << exact.active << "; ";
  if (fast.redundancy_level != exact.redundancy_level) {
    out << "redundancy level " << fast.redundancy_level << " vs " << exact.redundancy_level << "; ";
  }
  if (fast.covered != exact.covered) out << "covered differs; ";
  if (std::abs(fast.ams_volume - exact.ams_volume) > 1e-9 * std::max(nominal_volume, 1e-300)) {
    out << "volume " << fast.ams_volume << " vs " << exact.ams_volume << "; ";
  }
  if (std::abs(fast.inscribed_radius - exact.inscribed_radius) >
      1e-9 * std::max(nominal_radius, 1e-300)) {
    out << "inscribed radius " << fast.inscribed_radius << " vs " << exact.inscribed_radius << "; ";
  }
  return out.str();
}

namespace {

// The audit with jets stuck on: every subset (not touching them) by the exact per-subset path.
AuditSummary StuckAudit(const Layout& layout, const AuditOptions& options) {
  const int n = layout.size();
  uint64_t stuck = 0;
  for (int i : options.stuck_on) {
    require(i >= 0 && i < n, layout.source, "AuditOptions::stuck_on", "thruster indices", i);
    stuck |= uint64_t{1} << i;
  }
  const int controlled = n - std::popcount(stuck);
  const int bound = std::min(options.max_failures.value_or(controlled), controlled);
  require(audit_work_estimate(controlled, bound).subsets <= double(kMaxStuckAuditSubsets),
          layout.source, "AuditOptions::max_failures",
          "at most " + std::to_string(kMaxStuckAuditSubsets) +
              " subsets with jets stuck on (each takes the exact path): fewer failures",
          bound);
  // Subsets of the commanded thrusters, by size then lexicographically, as bits of the layout.
  std::vector<int> commanded;
  for (int i = 0; i < n; ++i) {
    if (!((stuck >> i) & 1)) commanded.push_back(i);
  }
  std::vector<uint64_t> masks;
  for (uint64_t compact : LimitedSubsets(controlled, bound)) {
    uint64_t mask = 0;
    for (int j : mask_indices(compact, controlled)) mask |= uint64_t{1} << commanded[j];
    masks.push_back(mask);
  }
  std::vector<SubsetRecord> records(masks.size());
  parallel_for(
      masks.size(), options.threads,
      [&](std::size_t k) { records[k] = exact_subset_record(layout, options, masks[k]); }, {},
      options.cancel);

  AuditSummary summary;
  summary.thrusters = n;
  summary.active_states_by_failures.assign(bound + 1, 0);
  summary.subsets_by_failures.assign(bound + 1, 0);
  summary.smallest_volume_by_failures.assign(bound + 1, HUGE_VAL);
  std::vector<uint64_t> covered(bound + 1, 0);
  std::vector<bool> has_worst(bound + 1, false);
  std::vector<WorstRadius> worst(bound + 1);
  std::set<uint64_t> inactive;
  for (const SubsetRecord& r : records) {
    const int f = r.failures;
    ++summary.subsets_by_failures[f];
    if (r.active) ++summary.active_states_by_failures[f];
    if (!r.active) inactive.insert(r.failed);
    if (r.covered && *r.covered) ++covered[f];
    summary.smallest_volume_by_failures[f] =
        std::min(summary.smallest_volume_by_failures[f], r.ams_volume);
    if (!has_worst[f] || r.inscribed_radius < worst[f].inscribed_radius) {
      worst[f] = {f, r.inscribed_radius, r.failed};
      has_worst[f] = true;
    }
  }
  if (options.cancel && options.cancel->load()) summary.cancelled = true;
  for (uint64_t c : summary.subsets_by_failures) summary.subsets_checked += c;
  for (int f = 0; f <= bound; ++f) {
    if (has_worst[f]) summary.worst_inscribed_radius_by_failures.push_back(worst[f]);
  }
  if (options.sphere_radius) summary.covered_states_by_failures = covered;
  // Activity is monotone: a subset is a minimal cut set when no subset one smaller is one.
  summary.redundancy_level = bound;
  for (uint64_t mask : inactive) {
    bool minimal = true;
    for (uint64_t rest = mask; rest && minimal; rest &= rest - 1) {
      minimal = inactive.count(mask & ~(rest & -rest)) == 0;
    }
    if (!minimal) continue;
    summary.minimal_cut_sets.push_back(mask_indices(mask, n));
    summary.redundancy_level =
        std::min(summary.redundancy_level, static_cast<int>(std::popcount(mask)) - 1);
  }
  std::sort(summary.minimal_cut_sets.begin(), summary.minimal_cut_sets.end(),
            [](const std::vector<int>& a, const std::vector<int>& b) {
              return a.size() != b.size() ? a.size() < b.size() : a < b;
            });
  summary.tolerate = options.tolerate.value_or(layout.mission.redundancy_level.value_or(0));
  if (options.sphere_radius && !summary.cancelled) {
    // At a common max thrust T every set (the stuck jets' shift too) scales by T: the sphere over
    // the least exact radius at unit thrust, over the subsets of at most `tolerate` failures.
    const Layout unit = unit_thrust_layout(layout);
    mpq_class best = -1;
    for (uint64_t mask : masks) {
      if (std::popcount(mask) > summary.tolerate) continue;
      AttainableSetOptions set;
      set.space = options.space;
      set.force_scale_m = options.force_scale_m;
      set.failed = mask_indices(mask, n);
      set.stuck_on = options.stuck_on;
      const mpq_class q = internal::exact_attainable_set(unit, set).inscribed_radius_squared;
      if (sgn(best) < 0 || q < best) best = q;
    }
    if (sgn(best) > 0) {
      summary.required_thrust_N = *options.sphere_radius / std::sqrt(internal::to_double(best));
    }
  }
  if (options.on_records) options.on_records(records);
  if (options.on_progress) options.on_progress(records.size(), records.size());
  return summary;
}

}  // namespace

uint64_t audit_subset_count(int thrusters, std::optional<int> max_failures) {
  if (!max_failures || *max_failures >= thrusters) return uint64_t{1} << thrusters;
  uint64_t sum = 0, c = 1;  // C(n, k), exact in 64 bits for n <= 64 and the counts audits allow
  for (int k = 0; k <= *max_failures; ++k) {
    sum += c;
    c = c * static_cast<uint64_t>(thrusters - k) / static_cast<uint64_t>(k + 1);
  }
  return sum;
}

std::pair<uint64_t, uint64_t> audit_shard_range(uint64_t total, int shard, int shards) {
  require(shards >= 1, "audit_shard_range(shards)", "", "at least one shard", shards);
  require(shard >= 0 && shard < shards, "audit_shard_range(shard)", "",
          "a shard index in [0, " + std::to_string(shards) + ")", shard);
  const auto edge = [&](uint64_t i) {
    // floor(i total / shards) without overflow: total = q shards + r, i r < shards^2 < 2^62.
    const uint64_t q = total / static_cast<uint64_t>(shards),
                   r = total % static_cast<uint64_t>(shards);
    return i * q + i * r / static_cast<uint64_t>(shards);
  };
  return {edge(static_cast<uint64_t>(shard)), edge(static_cast<uint64_t>(shard) + 1)};
}

AuditSummary merge_audit_summaries(const std::vector<AuditSummary>& parts) {
  require(!parts.empty(), "merge_audit_summaries(parts)", "", "at least one part", 0);
  AuditSummary out = parts.front();
  const auto differ = [](const char* what) {
    throw InputError("merge_audit_summaries(parts)", what,
                     "the same in every part (shards of one audit)", "parts that differ");
  };
  for (std::size_t p = 1; p < parts.size(); ++p) {
    const AuditSummary& s = parts[p];
    if (s.thrusters != out.thrusters) differ("thrusters");
    if (s.redundancy_level != out.redundancy_level) differ("redundancy_level");
    if (s.minimal_cut_sets != out.minimal_cut_sets) differ("minimal_cut_sets");
    if (s.tolerate != out.tolerate) differ("tolerate");
    if (s.required_thrust_N != out.required_thrust_N) differ("required_thrust_N");
    if (s.subsets_by_failures.size() != out.subsets_by_failures.size())
      differ("subsets_by_failures");
    if (s.covered_states_by_failures.has_value() != out.covered_states_by_failures.has_value()) {
      differ("covered_states_by_failures");
    }
    out.subsets_checked += s.subsets_checked;
    out.exact_fallbacks += s.exact_fallbacks;
    out.cancelled = out.cancelled || s.cancelled;
    for (std::size_t k = 0; k < s.subsets_by_failures.size(); ++k) {
      out.subsets_by_failures[k] += s.subsets_by_failures[k];
      out.active_states_by_failures[k] += s.active_states_by_failures[k];
      out.smallest_volume_by_failures[k] =
          std::min(out.smallest_volume_by_failures[k], s.smallest_volume_by_failures[k]);
      if (s.covered_states_by_failures)
        (*out.covered_states_by_failures)[k] += (*s.covered_states_by_failures)[k];
    }
    // Per number of failures, the worst radius; a later part replaces only a strictly smaller one
    // (the first subset in record order attains it, as in one run).
    for (const WorstRadius& w : s.worst_inscribed_radius_by_failures) {
      auto it = std::find_if(out.worst_inscribed_radius_by_failures.begin(),
                             out.worst_inscribed_radius_by_failures.end(),
                             [&](const WorstRadius& o) { return o.failures == w.failures; });
      if (it == out.worst_inscribed_radius_by_failures.end()) {
        out.worst_inscribed_radius_by_failures.push_back(w);
      } else if (w.inscribed_radius < it->inscribed_radius) {
        *it = w;
      }
    }
  }
  std::sort(out.worst_inscribed_radius_by_failures.begin(),
            out.worst_inscribed_radius_by_failures.end(),
            [](const WorstRadius& a, const WorstRadius& b) { return a.failures < b.failures; });
  return out;
}

AuditSummary audit(const Layout& layout, const AuditOptions& options) {
  require(!(options.record_range && !options.stuck_on.empty()), layout.source,
          "AuditOptions::record_range", "no shard of an audit with jets stuck on", 1);
  if (!options.stuck_on.empty()) {
    require(layout.size() <= kMaxAuditThrusters, layout.source, "thrusters",
            "at most " + std::to_string(kMaxAuditThrusters) + " thrusters for an audit",
            layout.size());
    return StuckAudit(layout, options);
  }
  CheckAuditable(layout, options);
  const int n = layout.size();
  const Auditor auditor(layout, options);
  AuditSummary summary;
  summary.thrusters = n;
  summary.active_states_by_failures.assign(n + 1, 0);
  summary.subsets_by_failures.assign(n + 1, 0);
  std::vector<uint64_t> covered(n + 1, 0);
  std::vector<double> smallest_volume(n + 1, HUGE_VAL);
  std::vector<bool> has_worst(n + 1, false);
  std::vector<WorstRadius> worst(n + 1);

  const bool full = !options.max_failures || *options.max_failures >= n;
  const int bound = full ? n : *options.max_failures;
  const uint64_t subsets = audit_subset_count(n, options.max_failures);
  // A shard visits [begin, total) of the record order; every chunk starts from scratch, so its
  // records are those of the whole run.
  const uint64_t begin = options.record_range ? options.record_range->first : 0;
  const uint64_t total = options.record_range ? options.record_range->second : subsets;
  require(begin <= total && total <= subsets, layout.source, "AuditOptions::record_range",
          "a range of record indices within [0, " + std::to_string(subsets) + "]",
          static_cast<double>(total));
  // A full enumeration runs in Gray-code order: one thruster toggles from each subset to the next.
  // A bounded one ranks its subsets, so that none is listed in memory beforehand.
  const auto gray = [](uint64_t k) { return k ^ (k >> 1); };
  const auto listed = [&](uint64_t k) { return limited_subset(n, bound, k); };

  const int threads =
      std::max(1, options.threads > 0 ? options.threads
                                      : static_cast<int>(std::thread::hardware_concurrency()));
  // Large chunks: few thread starts; each chunk starts from scratch, so results do not depend on
  // the chunking.
  const uint64_t chunk = 1 << 15;
  const bool keep = static_cast<bool>(options.on_records);
  // A batch is one chunk per thread. The next batch is computed while the calling thread merges
  // and emits the previous one, in order.
  struct Batch {
    uint64_t first = 0, last = 0;
    std::vector<Partial> parts;
    std::vector<std::thread> workers;
  };
  std::vector<std::unique_ptr<Batch>> spare;  // finished batches, their storage reused
  const auto launch = [&](uint64_t start) {
    std::unique_ptr<Batch> batch;
    if (spare.empty()) {
      batch = std::make_unique<Batch>();
    } else {
      batch = std::move(spare.back());
      spare.pop_back();
      batch->workers.clear();
    }
    batch->first = start;
    batch->last = std::min(total, start + chunk * threads);
    batch->parts.resize(threads);
    for (int t = 0; t < threads; ++t) {
      const uint64_t first = start + t * chunk;
      const uint64_t last = std::min(batch->last, first + chunk);
      if (first >= last) break;
      Partial* part = &batch->parts[t];
      batch->workers.emplace_back([&, part, first, last] {
        if (full) {
          auditor.Run(gray, first, last, keep, *part);
        } else {
          auditor.Run(listed, first, last, keep, *part);
        }
      });
    }
    return batch;
  };
  std::unique_ptr<Batch> current = begin < total ? launch(begin) : nullptr;
  while (current && current->first < total) {
    for (std::thread& w : current->workers) w.join();
    const bool stop = options.cancel && options.cancel->load();
    std::unique_ptr<Batch> next = !stop && current->last < total ? launch(current->last) : nullptr;
    for (std::size_t t = 0; t < current->workers.size(); ++t) {
      const Partial& p = current->parts[t];
      for (int f = 0; f <= n; ++f) {
        summary.active_states_by_failures[f] += p.active[f];
        summary.subsets_by_failures[f] += p.checked[f];
        covered[f] += p.covered[f];
        smallest_volume[f] = std::min(smallest_volume[f], p.smallest_volume[f]);
        if (p.has_worst[f] &&
            (!has_worst[f] || p.worst[f].inscribed_radius < worst[f].inscribed_radius)) {
          worst[f] = p.worst[f];
          has_worst[f] = true;
        }
      }
      summary.exact_fallbacks += p.fallbacks;
      if (keep) {
        options.on_records(p.records);
      }
    }
    if (options.on_progress) options.on_progress(current->last - begin, total - begin);
    if (stop) {
      summary.cancelled = current->last < total;
      break;
    }
    spare.push_back(std::move(current));
    current = std::move(next);
  }
  for (uint64_t c : summary.subsets_by_failures) summary.subsets_checked += c;
  // Trim to the sizes visited.
  int largest = full ? n : std::min(n, *options.max_failures);
  summary.active_states_by_failures.resize(largest + 1);
  summary.subsets_by_failures.resize(largest + 1);
  covered.resize(largest + 1);
  smallest_volume.resize(largest + 1);
  summary.smallest_volume_by_failures = smallest_volume;
  for (int f = 0; f <= largest; ++f) {
    if (has_worst[f]) summary.worst_inscribed_radius_by_failures.push_back(worst[f]);
  }
  if (options.sphere_radius) summary.covered_states_by_failures = covered;

  const Redundancy nominal = redundancy(layout, options.space);
  summary.redundancy_level = nominal.level;
  summary.minimal_cut_sets = nominal.minimal_cut_sets;
  summary.tolerate = options.tolerate.value_or(layout.mission.redundancy_level.value_or(0));
  if (!summary.cancelled) {
    summary.required_thrust_N = RequiredThrust(layout, options, std::min(summary.tolerate, n));
  }
  return summary;
}

}  // namespace thrustspace::geom
