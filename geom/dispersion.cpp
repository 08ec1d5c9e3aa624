// Monte Carlo dispersions of an uncertain layout (geom/robust.h): seeded realisations and the
// exact attainable set of each.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "geom/attainable_set.h"
#include "geom/input_error.h"
#include "geom/parallel.h"
#include "geom/robust.h"

namespace thrustspace::geom {
namespace {

using Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

// SplitMix64: a counter-based stream, the same on every platform (std distributions are not).
class Stream {
 public:
  Stream(uint64_t seed, uint64_t index) : state_(Mix(seed ^ Mix(index + 0x9E3779B97F4A7C15ull))) {}
  uint64_t Next() { return Mix(state_ += 0x9E3779B97F4A7C15ull); }
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double Symmetric() { return 2.0 * Uniform() - 1.0; }                        // [-1, 1)
  double Normal() {                                                           // Box-Muller
    const double u1 = 1.0 - Uniform();                                        // (0, 1]
    const double u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  }

 private:
  static uint64_t Mix(uint64_t z) {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  uint64_t state_;
};

Vector3d Perpendicular(const Vector3d& v) {
  const Vector3d axis = std::abs(v.x()) < 0.6 ? Vector3d::UnitX() : Vector3d::UnitY();
  return v.cross(axis).normalized();
}

// log of the regularised incomplete beta function's continued fraction (Lentz).
double BetaFraction(double a, double b, double x) {
  const double tiny = 1e-300;
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < tiny) d = tiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 10000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((a - 1.0 + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + 1.0 + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < 1e-15) break;
  }
  return h;
}

// I_x(a, b).
double RegularisedBeta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                                a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1.0) / (a + b + 2.0)) return front * BetaFraction(a, b, x) / a;
  return 1.0 - front * BetaFraction(b, a, 1.0 - x) / b;
}

// The x in [0, 1] with I_x(a, b) = target (increasing in x), by bisection.
double BetaQuantile(double a, double b, double target) {
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 200 && hi - lo > 1e-15; ++k) {
    const double mid = 0.5 * (lo + hi);
    (RegularisedBeta(a, b, mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

ThrustErrorDistribution parse_thrust_error_distribution(const std::string& text,
                                                        const std::string& source) {
  if (text == "uniform") return ThrustErrorDistribution::kUniform;
  if (text == "gaussian") return ThrustErrorDistribution::kGaussian;
  throw InputError(source, "", "uniform or gaussian", "\"" + text + "\"");
}

const char* thrust_error_distribution_name(ThrustErrorDistribution distribution) {
  return distribution == ThrustErrorDistribution::kGaussian ? "gaussian" : "uniform";
}

Realisation sample_realisation(const Layout& layout, uint64_t seed, uint64_t index,
                               ThrustErrorDistribution distribution) {
  Stream rng(seed, index);
  Realisation r = drawn_realisation(layout);
  for (int i = 0; i < layout.size(); ++i) {
    const Thruster& t = layout.thrusters[i];
    // Uniform on the spherical cap of the cone about `axis`.
    const auto in_cone = [&](const Vector3d& axis) {
      const double cos_gamma =
          1.0 - rng.Uniform() * (1.0 - std::cos(t.errors.direction_error_deg * kPi / 180.0));
      const double psi = 2.0 * kPi * rng.Uniform();
      if (!(t.errors.direction_error_deg > 0.0)) return axis;
      const Vector3d e1 = Perpendicular(axis), e2 = axis.cross(e1);
      const double sin_gamma = std::sqrt(std::max(0.0, 1.0 - cos_gamma * cos_gamma));
      return Vector3d(
          (cos_gamma * axis + sin_gamma * (std::cos(psi) * e1 + std::sin(psi) * e2)).normalized());
    };
    if (t.u_T_B) r.directions[i] = in_cone(*t.u_T_B);
    if (r.torque_axes[i].norm() > 0.0) r.torque_axes[i] = in_cone(r.torque_axes[i]);
    double e = rng.Symmetric();
    if (distribution == ThrustErrorDistribution::kGaussian) {
      double z = rng.Normal();
      while (std::abs(z) > 3.0) z = rng.Normal();
      e = z / 3.0;
    }
    r.thrust_scale[i] = 1.0 + t.errors.thrust_error_fraction * e;
    Vector3d offset(rng.Symmetric(), rng.Symmetric(), rng.Symmetric());
    if (t.r_TB_B_m) r.positions_m[i] = *t.r_TB_B_m + t.errors.position_error_m * offset;
  }
  const auto& path = layout.uncertainty.center_of_mass_path_m;
  const double u = rng.Uniform();
  Vector3d centre = layout.center_of_mass_m;
  if (!path.empty()) {
    const double time = path.front().t_s + u * (path.back().t_s - path.front().t_s);
    r.time_s = time;
    centre = center_of_mass_at(layout, time);
  }
  const Vector3d box(rng.Symmetric(), rng.Symmetric(), rng.Symmetric());
  r.center_of_mass_m = centre + layout.uncertainty.center_of_mass_box_m.cwiseProduct(box);
  return r;
}

MonteCarloResult monte_carlo(const Layout& layout, const MonteCarloOptions& options) {
  if (options.samples < 1 || options.samples > 100'000'000) {
    throw InputError(layout.source, "MonteCarloOptions::samples", "1 to 100,000,000 samples",
                     std::to_string(options.samples));
  }
  if (options.space != Space::kTorque && options.space != Space::kForce) {
    throw InputError(layout.source, "MonteCarloOptions::space", "torque or force",
                     space_name(options.space));
  }
  failure_mask(layout, options.failed);
  const std::size_t n = static_cast<std::size_t>(options.samples);
  MonteCarloResult out;
  out.first_sample = options.first_sample;
  out.inscribed_radius.assign(n, 0.0);
  out.volume.assign(n, 0.0);
  out.sample_covered.assign(n, 0);
  AttainableSetOptions o;
  o.space = options.space;
  o.failed = options.failed;
  o.vertices = false;
  o.sphere_radius = options.sphere_radius;
  parallel_for(
      n, options.threads,
      [&](std::size_t k) {
        const Realisation r = sample_realisation(layout, options.seed, options.first_sample + k,
                                                 options.distribution);
        const AttainableSet set = attainable_set(realised_layout(layout, r), o);
        out.inscribed_radius[k] = set.inscribed_radius;
        out.volume[k] = set.volume;
        out.sample_covered[k] = set.sphere_covered.value_or(false) ? 1 : 0;
      },
      options.progress);
  return merge_monte_carlo(layout, {std::move(out)}, options.seed, options.distribution);
}

MonteCarloResult merge_monte_carlo(const Layout& layout, const std::vector<MonteCarloResult>& parts,
                                   uint64_t seed, ThrustErrorDistribution distribution) {
  if (parts.empty()) throw std::invalid_argument("merge_monte_carlo: no parts");
  MonteCarloResult out;
  out.first_sample = parts.front().first_sample;
  for (const MonteCarloResult& part : parts) {
    if (part.first_sample != out.first_sample + out.inscribed_radius.size() ||
        part.volume.size() != part.inscribed_radius.size() ||
        part.sample_covered.size() != part.inscribed_radius.size()) {
      throw std::invalid_argument("merge_monte_carlo: parts out of order or incomplete");
    }
    out.inscribed_radius.insert(out.inscribed_radius.end(), part.inscribed_radius.begin(),
                                part.inscribed_radius.end());
    out.volume.insert(out.volume.end(), part.volume.begin(), part.volume.end());
    out.sample_covered.insert(out.sample_covered.end(), part.sample_covered.begin(),
                              part.sample_covered.end());
  }
  if (out.inscribed_radius.empty()) throw std::invalid_argument("merge_monte_carlo: no samples");
  out.covered = std::count(out.sample_covered.begin(), out.sample_covered.end(), 1);
  const std::size_t worst = static_cast<std::size_t>(
      std::min_element(out.inscribed_radius.begin(), out.inscribed_radius.end()) -
      out.inscribed_radius.begin());
  out.worst_index = static_cast<long long>(out.first_sample + worst);
  out.worst_covered = out.sample_covered[worst] != 0;
  out.worst =
      sample_realisation(layout, seed, static_cast<uint64_t>(out.worst_index), distribution);
  return out;
}

std::pair<double, double> clopper_pearson(long long successes, long long trials,
                                          double confidence) {
  const double alpha = 1.0 - confidence;
  const double x = static_cast<double>(successes), n = static_cast<double>(trials);
  const double lower = successes == 0 ? 0.0 : BetaQuantile(x, n - x + 1.0, 0.5 * alpha);
  const double upper = successes == trials ? 1.0 : BetaQuantile(x + 1.0, n - x, 1.0 - 0.5 * alpha);
  return {lower, upper};
}

}  // namespace thrustspace::geom
