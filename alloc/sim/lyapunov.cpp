#include "alloc/sim/lyapunov.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace thrustspace::alloc::sim {

Eigen::Matrix3d mrp_kinematics(const Eigen::Vector3d& p) {
  Eigen::Matrix3d cross;
  cross << 0, -p.z(), p.y(), p.z(), 0, -p.x(), -p.y(), p.x(), 0;
  return (1.0 - p.squaredNorm()) * Eigen::Matrix3d::Identity() + 2.0 * cross +
         2.0 * p * p.transpose();
}

std::pair<double, double> lyapunov_switching_weights(double k1, double k2, double q) {
  const double p12 = q / (2.0 * k2);
  return {p12, (p12 + q / 2.0) / k1};
}

void ReferenceAxis::Advance(double k1, double k2, double h) {
  // x' = v, v' = -k1 v - k2 x: RK4 (the model is linear; its step error is O(h^5)).
  const auto a = [&](double px, double pv) { return -k1 * pv - k2 * px; };
  const double x1 = v, v1 = a(x, v);
  const double x2 = v + h / 2 * v1, v2 = a(x + h / 2 * x1, v + h / 2 * v1);
  const double x3 = v + h / 2 * v2, v3 = a(x + h / 2 * x2, v + h / 2 * v2);
  const double x4 = v + h * v3, v4 = a(x + h * x3, v + h * v3);
  x += h / 6 * (x1 + 2 * x2 + 2 * x3 + x4);
  v += h / 6 * (v1 + 2 * v2 + 2 * v3 + v4);
}

namespace {

// The sum of squared residuals of the model (k1, k2) at the samples; once past `limit` (a poll
// that cannot win) the partial sum.
double Residual(const std::vector<double>& t, const std::vector<double>& x, double v0, double k1,
                double k2, double step_s, double limit = HUGE_VAL) {
  ReferenceAxis m{x[0], v0};
  double time = t[0], sum = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    while (time < t[i] - 1e-9) {
      const double h = std::min(step_s, t[i] - time);
      m.Advance(k1, k2, h);
      time += h;
    }
    sum += (m.x - x[i]) * (m.x - x[i]);
    if (sum > limit) break;
  }
  return sum;
}

}  // namespace

ReferenceFit fit_reference_axis(const std::vector<double>& t, const std::vector<double>& x,
                                double v0, double k1, double k2, double step_s) {
  if (t.size() != x.size() || t.empty() || !(k1 > 0 && k2 > 0 && step_s > 0)) {
    throw std::invalid_argument("fit_reference_axis: samples and positive gains and step");
  }
  ReferenceFit fit{k1, k2, 0.0, 1};
  double best = Residual(t, x, v0, k1, k2, step_s);
  double a = std::log(k1), b = std::log(k2);
  // Generalized pattern search: a successful poll doubles the step (up to ln 2), a failed one
  // halves it.
  for (double step = std::log(2.0); step >= 1e-4 && fit.evaluations < 3000;) {
    bool improved = false;
    for (const auto& [da, db] : {std::pair{1.0, 0.0}, {-1.0, 0.0}, {0.0, 1.0}, {0.0, -1.0}}) {
      const double ta = a + da * step, tb = b + db * step;
      const double r = Residual(t, x, v0, std::exp(ta), std::exp(tb), step_s, best);
      ++fit.evaluations;
      if (r < best) {
        best = r;
        a = ta;
        b = tb;
        improved = true;
        break;
      }
    }
    step = improved ? std::min(2.0 * step, std::log(2.0)) : step / 2.0;
  }
  fit.k1 = std::exp(a);
  fit.k2 = std::exp(b);
  fit.rms = std::sqrt(best / t.size());
  return fit;
}

LyapunovSelection::LyapunovSelection(const Eigen::MatrixXd& columns,
                                     const std::vector<bool>& commandable)
    : columns_(columns) {
  const int n = static_cast<int>(columns.cols());
  if (columns.rows() != 6 || static_cast<int>(commandable.size()) != n || n > 32) {
    throw std::invalid_argument("LyapunovSelection: 6 x n columns, n <= 32, one flag each");
  }
  std::vector<int> usable;
  for (int i = 0; i < n; ++i) {
    if (commandable[i]) usable.push_back(i);
  }
  if (usable.size() > 16) {
    throw std::invalid_argument("LyapunovSelection: at most 16 commandable thrusters, found " +
                                std::to_string(usable.size()));
  }
  const std::uint32_t subsets = 1u << usable.size();
  sets_.reserve(subsets);
  for (std::uint32_t k = 0; k < subsets; ++k) {
    Set set{0u, 0, Eigen::Matrix<double, 6, 1>::Zero()};
    for (std::size_t b = 0; b < usable.size(); ++b) {
      if (!(k >> b & 1u)) continue;
      set.mask |= 1u << usable[b];
      ++set.count;
      set.wrench += columns.col(usable[b]);
    }
    sets_.push_back(set);
  }
  std::sort(sets_.begin(), sets_.end(), [](const Set& a, const Set& b) {
    return a.count != b.count ? a.count < b.count : a.mask < b.mask;
  });
}

namespace {

// How far a wrench is from keeping every component's part of V' non-positive: the positive parts
// of s_k (w_k - w̄_k), each divided by its part's weight (V' scales with it), summed; 0 when
// admissible.
double Violation(const Eigen::Matrix<double, 6, 1>& w, const LyapunovDemand& d) {
  double violation = 0.0;
  for (int k = 0; k < 6; ++k) {
    const double term = d.s[k] * (w[k] - d.ideal[k]);
    if (term > 0.0) violation += term / (k < 3 ? d.weight_force : d.weight_torque);
  }
  return violation;
}

}  // namespace

std::uint32_t LyapunovSelection::select(const LyapunovDemand& d) const {
  // The sets come by count: once an admissible set is found only sets of its count can still
  // win; among them the most negative s^T w (the whole V', weights included), the first on ties.
  const Set* best = nullptr;
  double best_violation = 0.0, best_rate = 0.0;
  for (const Set& set : sets_) {
    if (best && best_violation == 0.0 && set.count > best->count) break;
    const double violation = Violation(set.wrench, d);
    const double rate = d.s.dot(set.wrench);
    if (!best || violation < best_violation ||
        (violation == best_violation && (set.count < best->count || rate < best_rate))) {
      best = &set;
      best_violation = violation;
      best_rate = rate;
    }
  }
  return best->mask;
}

bool LyapunovSelection::admissible(std::uint32_t mask, const LyapunovDemand& d) const {
  return Violation(wrench(mask), d) == 0.0;
}

Eigen::Matrix<double, 6, 1> LyapunovSelection::wrench(std::uint32_t mask) const {
  Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Zero();
  for (int i = 0; i < columns_.cols(); ++i) {
    if (mask >> i & 1u) w += columns_.col(i);
  }
  return w;
}

}  // namespace thrustspace::alloc::sim
