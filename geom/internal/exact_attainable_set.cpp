// The exact attainable set engine (GMP, every decision exact): the general path behind
// geom::attainable_set, and the reference the fast path is tested against.
#include "geom/internal/exact_attainable_set.h"

#include <mpfr.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

#include "geom/input_error.h"
#include "geom/internal/bits.h"
#include "geom/internal/facet_numbers.h"

namespace thrustspace::geom {
namespace internal {
namespace {

Integer Triple(const IntegerVector& a, const IntegerVector& b, const IntegerVector& n) {
  // (a x b) . n
  return (a[1] * b[2] - a[2] * b[1]) * n[0] + (a[2] * b[0] - a[0] * b[2]) * n[1] +
         (a[0] * b[1] - a[1] * b[0]) * n[2];
}

// Directions +-p_c (c in `plane`) sorted counter-clockwise about `normal`, starting at +p of the
// first class. Each entry is (class, +1 or -1). Exactly one of +-p_c falls in the first half.
std::vector<std::pair<int, int>> AngularOrder(const std::vector<IntegerVector>& p,
                                              const std::vector<int>& plane,
                                              const IntegerVector& normal) {
  const IntegerVector& reference = p[plane[0]];
  std::vector<std::pair<int, int>> first_half;
  for (int c : plane) {
    // +p_c is in [0, pi) when (ref x p_c) . n > 0, or when it is the reference itself.
    const int side = c == plane[0] ? 1 : sgn(Triple(reference, p[c], normal));
    first_half.emplace_back(c, side > 0 ? 1 : -1);
  }
  const auto oriented = [&](const std::pair<int, int>& e) {
    IntegerVector v = p[e.first];
    if (e.second < 0) {
      for (Integer& x : v) x = -x;
    }
    return v;
  };
  std::sort(first_half.begin(), first_half.end(), [&](const auto& u, const auto& v) {
    if (u.first == v.first) return false;
    return sgn(Triple(oriented(u), oriented(v), normal)) > 0;
  });
  std::vector<std::pair<int, int>> order = first_half;
  for (const auto& [c, s] : first_half) order.emplace_back(c, -s);
  return order;
}

class Builder {
 public:
  Builder(const IntegerZonotope& z, bool with_vertices, ExactAttainableSet& out)
      : z_(z), with_vertices_(with_vertices), out_(out), classes_(z.classes()) {
    const int d = z.dimension;
    for (int c = 0; c < classes_; ++c) generators_.push_back(z.generator(c));
    total_.assign(d, 0);
    for (const IntegerVector& g : generators_) {
      for (int k = 0; k < d; ++k) total_[k] += g[k];
    }
    center2_ = z.base;  // 2 D center = 2 base + sum G
    for (int k = 0; k < d; ++k) center2_[k] = 2 * center2_[k] + total_[k];
    signed_sum_.assign(d, 0);
  }

  void Full() {
    const int d = z_.dimension;
    bool interior = true;
    // The smallest support^2 / |n|^2 so far: a double estimate, and the exact pair behind it.
    double best_estimate = HUGE_VAL;
    Integer best_support_squared = -1;
    Integer best_norm_squared = 1;
    // sum over planes of A_P T_P: integer while every plane is generic in 3-D (A_P = w_a w_b),
    // rational for the others.
    Integer integer_sum = 0;
    mpq_class rational_sum = 0;
    Integer total, center_dot, support_squared, norm_squared;
    for_each_hyperplane(z_.direction, d, [&](const Hyperplane& h) {
      // S_P = sum_c sign_c G_c; then T_P = sum_c w_c |n . p_c| = n . S_P, and the two facets'
      // supports are T_P +- n . (2 D center).
      for (int k = 0; k < d; ++k) mpz_set_ui(signed_sum_[k].get_mpz_t(), 0);
      for (int c = 0; c < classes_; ++c) {
        if (h.sign[c] == 0) continue;
        for (int k = 0; k < d; ++k) {
          if (h.sign[c] > 0) {
            mpz_add(signed_sum_[k].get_mpz_t(), signed_sum_[k].get_mpz_t(),
                    generators_[c][k].get_mpz_t());
          } else {
            mpz_sub(signed_sum_[k].get_mpz_t(), signed_sum_[k].get_mpz_t(),
                    generators_[c][k].get_mpz_t());
          }
        }
      }
      dot_into(total, h.normal, signed_sum_);
      if (d == 3 && h.in_plane.size() == 2) {
        // The visitor's normal is p_a x p_b of this very pair: mu = 1.
        integer_sum += total * z_.weight[h.in_plane[0]] * z_.weight[h.in_plane[1]];
      } else {
        rational_sum += mpq_class(total) * PlaneArea(h);
      }
      dot_into(center_dot, h.normal, center2_);
      dot_into(norm_squared, h.normal, h.normal);
      if (with_vertices_ && d == 3) {
        // Off-plane total: sum of G_c over the classes off this plane, for both facets' corners.
        for (int k = 0; k < 3; ++k) {
          mpz_set(off_plane_[k].get_mpz_t(), total_[k].get_mpz_t());
          for (int c : h.in_plane) {
            mpz_sub(off_plane_[k].get_mpz_t(), off_plane_[k].get_mpz_t(),
                    generators_[c][k].get_mpz_t());
          }
        }
      }
      for (int side : {1, -1}) {
        ExactFacet facet;
        facet.normal = h.normal;
        if (side < 0) {
          for (Integer& x : facet.normal) x = -x;
        }
        facet.support = side > 0 ? Integer(total + center_dot) : Integer(total - center_dot);
        facet.class_sign.resize(classes_);
        for (int c = 0; c < classes_; ++c) {
          facet.class_sign[c] = static_cast<signed char>(side * h.sign[c]);
        }
        if (sgn(facet.support) <= 0) interior = false;
        const double estimate = Estimate(facet.support, norm_squared);
        if (estimate <= best_estimate * (1 + 1e-9)) {
          support_squared = facet.support * facet.support;
          if (sgn(best_support_squared) < 0 ||
              support_squared * best_norm_squared < best_support_squared * norm_squared) {
            best_support_squared = support_squared;
            best_norm_squared = norm_squared;
            best_estimate = std::min(best_estimate, estimate);
          }
        }
        if (with_vertices_ && d == 3) facet.vertices = FacetPolygon(h, side, facet.normal);
        out_.facets.push_back(std::move(facet));
      }
    });
    out_.origin_interior = interior;
    out_.volume = (mpq_class(integer_sum) + rational_sum) / (mpq_class(d) * Power(z_.scale, d));
    if (interior) {
      out_.inscribed_radius_squared =
          mpq_class(best_support_squared, 4 * z_.scale * z_.scale * best_norm_squared);
      out_.inscribed_radius_squared.canonicalize();
    }
  }

  // The flat cases in 3-D: a polygon (rank 2), a segment (rank 1), a point (rank 0).
  void Flat(int rank, double& measure) {
    if (rank == 0) {
      out_.vertices.push_back(z_.base);
      return;
    }
    if (rank == 1) {
      out_.vertices.push_back(z_.base);
      IntegerVector end = z_.base;
      for (int k = 0; k < 3; ++k) end[k] += generators_[0][k];
      out_.vertices.push_back(end);
      measure =
          std::sqrt(to_double(mpq_class(dot(generators_[0], generators_[0]), z_.scale * z_.scale)));
      return;
    }
    Hyperplane h;
    h.normal = normal_of({&z_.direction[0], &z_.direction[1]}, 3);
    h.sign.assign(classes_, 0);
    for (int c = 0; c < classes_; ++c) h.in_plane.push_back(c);
    for (Integer& x : signed_sum_) x = 0;
    for (Integer& x : off_plane_) x = 0;
    if (with_vertices_) FacetPolygon(h, 1, h.normal);
    Integer area = 0;  // sum_{a<b} w_a w_b |n . (p_a x p_b)|
    for (int a = 0; a < classes_; ++a) {
      for (int b = a + 1; b < classes_; ++b) {
        area +=
            z_.weight[a] * z_.weight[b] * abs(Triple(z_.direction[a], z_.direction[b], h.normal));
      }
    }
    measure = to_double(mpq_class(area, z_.scale * z_.scale)) /
              std::sqrt(to_double(mpq_class(dot(h.normal, h.normal))));
  }

 private:
  static Integer Power(const Integer& x, int k) {
    Integer out = 1;
    for (int i = 0; i < k; ++i) out *= x;
    return out;
  }

  // support^2 / |n|^2 in double, safe for integers of any size.
  static double Estimate(const Integer& support, const Integer& norm_squared) {
    long e1 = 0, e2 = 0;
    const double m1 = mpz_get_d_2exp(&e1, support.get_mpz_t());
    const double m2 = mpz_get_d_2exp(&e2, norm_squared.get_mpz_t());
    return std::ldexp(m1 * m1 / m2, static_cast<int>(std::clamp(2 * e1 - e2, -2000L, 2000L)));
  }

  // sum over (d-1)-subsets Q of the plane's classes of |mu_Q| prod w, normal(Q) = mu_Q n.
  mpq_class PlaneArea(const Hyperplane& h) const {
    const int k = z_.dimension - 1;
    const std::vector<int>& s = h.in_plane;
    int pivot = 0;  // a non-zero component of the normal
    while (sgn(h.normal[pivot]) == 0) ++pivot;
    mpq_class area = 0;
    std::vector<int> pick(k);
    for (int i = 0; i < k; ++i) pick[i] = i;
    std::vector<const IntegerVector*> rows(k);
    while (true) {
      for (int i = 0; i < k; ++i) rows[i] = &z_.direction[s[pick[i]]];
      const IntegerVector normal = normal_of(rows, z_.dimension);
      if (sgn(normal[pivot]) != 0) {
        mpq_class mu(normal[pivot], h.normal[pivot]);
        mu.canonicalize();
        Integer weights = 1;
        for (int i = 0; i < k; ++i) weights *= z_.weight[s[pick[i]]];
        area += abs(mu) * mpq_class(weights);
      }
      if (!next_combination(pick, static_cast<int>(s.size()))) break;
    }
    return area;
  }

  int VertexIndex(const Bits& bits, const IntegerVector& coordinates) {
    const int next = static_cast<int>(out_.vertices.size());
    // Up to 64 classes a vertex's bits are one word: no allocation per lookup.
    int index;
    bool inserted;
    if (classes_ <= 64) {
      const auto result = small_index_.emplace(bits[0], next);
      index = result.first->second;
      inserted = result.second;
    } else {
      const auto result = large_index_.emplace(bits, next);
      index = result.first->second;
      inserted = result.second;
    }
    if (inserted) out_.vertices.push_back(coordinates);
    return index;
  }

  // The generators of the plane in counter-clockwise order about the outward normal, as
  // (class, +1 or -1) edge directions; the first half holds one of +-p_c for every class.
  std::vector<std::pair<int, int>> EdgeOrder(const Hyperplane& h, int side,
                                             const IntegerVector& outward) const {
    if (h.in_plane.size() == 2) {
      // (p_a x p_b) . outward = side |n|^2: +p_b follows +p_a exactly when side > 0.
      const int a = h.in_plane[0], b = h.in_plane[1];
      return {{a, 1}, {b, side}, {a, -1}, {b, -side}};
    }
    return AngularOrder(z_.direction, h.in_plane, outward);
  }

  // The facet's polygon: its lowest corner from the signs off the plane, then one edge per
  // generator of the plane in angular order about the outward normal.
  std::vector<int> FacetPolygon(const Hyperplane& h, int side, const IntegerVector& outward) {
    // Corner = base + sum_{c off the plane, side * sign_c > 0} G_c
    //        = base + (side * S_P + sum_{c off the plane} G_c) / 2.
    IntegerVector& point = point_;
    for (int k = 0; k < 3; ++k) {
      mpz_ptr x = point[k].get_mpz_t();
      if (side > 0) {
        mpz_add(x, off_plane_[k].get_mpz_t(), signed_sum_[k].get_mpz_t());
      } else {
        mpz_sub(x, off_plane_[k].get_mpz_t(), signed_sum_[k].get_mpz_t());
      }
      mpz_divexact_ui(x, x, 2);
      mpz_add(x, x, z_.base[k].get_mpz_t());
    }
    Bits bits = make_bits(classes_);
    for (int c = 0; c < classes_; ++c) {
      if (side * h.sign[c] > 0) set_bit(bits, c);
    }
    const std::vector<std::pair<int, int>> order = EdgeOrder(h, side, outward);
    const int half = static_cast<int>(h.in_plane.size());
    // Start where every generator whose + direction comes in the second half is at its upper end.
    for (int j = half; j < 2 * half; ++j) {
      if (order[j].second > 0) {
        const int c = order[j].first;
        set_bit(bits, c);
        for (int k = 0; k < 3; ++k) {
          mpz_add(point[k].get_mpz_t(), point[k].get_mpz_t(), generators_[c][k].get_mpz_t());
        }
      }
    }
    std::vector<int> polygon;
    polygon.reserve(2 * half);
    for (int j = 0; j < 2 * half; ++j) {
      polygon.push_back(VertexIndex(bits, point));
      const auto [c, s] = order[j];
      set_bit(bits, c, s > 0);
      for (int k = 0; k < 3; ++k) {
        if (s > 0) {
          mpz_add(point[k].get_mpz_t(), point[k].get_mpz_t(), generators_[c][k].get_mpz_t());
        } else {
          mpz_sub(point[k].get_mpz_t(), point[k].get_mpz_t(), generators_[c][k].get_mpz_t());
        }
      }
    }
    return polygon;
  }

  const IntegerZonotope& z_;
  bool with_vertices_;
  ExactAttainableSet& out_;
  int classes_;
  std::vector<IntegerVector> generators_;
  IntegerVector total_;                         // sum of all generators
  IntegerVector center2_;                       // 2 D center
  IntegerVector signed_sum_;                    // S_P of the current plane
  IntegerVector off_plane_ = IntegerVector(3);  // sum of G_c off the current plane
  IntegerVector point_ = IntegerVector(3);      // the walk's current vertex
  std::unordered_map<uint64_t, int> small_index_;
  std::unordered_map<Bits, int, BitsHash> large_index_;
};

// num / den rounded to the nearest double: one correctly rounded step for a power-of-two
// denominator (the usual case: every input is a double), the rational path otherwise.
double Quotient(const Integer& num, const Integer& den) {
  const std::size_t bits = mpz_sizeinbase(den.get_mpz_t(), 2);
  if (mpz_scan1(den.get_mpz_t(), 0) == bits - 1) {
    // One 53-bit scratch per thread, released when the thread ends (LeakSanitizer found the
    // earlier plain thread_local mpfr_t leaking on every audit worker thread).
    struct Scratch {
      mpfr_t x;
      Scratch() { mpfr_init2(x, 53); }
      ~Scratch() { mpfr_clear(x); }
    };
    thread_local Scratch scratch;
    mpfr_set_z(scratch.x, num.get_mpz_t(), MPFR_RNDN);
    mpfr_div_2ui(scratch.x, scratch.x, bits - 1, MPFR_RNDN);
    return mpfr_get_d(scratch.x, MPFR_RNDN);
  }
  return to_double(mpq_class(num, den));
}

Parts PartsOf(const Integer& x) {
  Parts parts;
  parts.mantissa = mpz_get_d_2exp(&parts.exponent, x.get_mpz_t());
  return parts;
}

void Convert(ExactAttainableSet& exact, const Layout& layout, const AttainableSetOptions& options,
             double measure) {
  AttainableSet& out = exact.result;
  const IntegerZonotope& z = exact.zonotope;
  out.space = options.space;
  out.ambient_dimension = z.dimension;
  out.dimension = exact.dimension;
  out.generators = z.classes();
  out.failed = options.failed;
  std::sort(out.failed.begin(), out.failed.end());
  out.stuck_on = options.stuck_on;
  std::sort(out.stuck_on.begin(), out.stuck_on.end());
  out.force_scale_m = options.force_scale_m;
  out.volume = to_double(exact.volume);
  out.measure = exact.dimension == z.dimension ? out.volume : measure;
  out.origin_interior = exact.origin_interior;
  out.inscribed_radius = std::sqrt(to_double(exact.inscribed_radius_squared));
  out.vertices.resize(z.dimension, static_cast<Eigen::Index>(exact.vertices.size()));
  for (std::size_t v = 0; v < exact.vertices.size(); ++v) {
    for (int k = 0; k < z.dimension; ++k) {
      out.vertices(k, v) = Quotient(exact.vertices[v][k], z.scale);
    }
  }
  out.facets.reset(z.dimension);
  out.facets.reserve(exact.facets.size(), exact.facets.size() * (layout.size() + 8));
  std::vector<int> at_max, at_min, free;
  std::vector<Parts> parts(z.dimension);
  std::vector<double> normal(z.dimension);
  const Parts scale = PartsOf(z.scale);
  for (const ExactFacet& f : exact.facets) {
    for (int k = 0; k < z.dimension; ++k) parts[k] = PartsOf(f.normal[k]);
    double norm_mantissa = 0.0;
    long norm_exponent = 0;
    unit_normal(parts.data(), z.dimension, normal.data(), norm_mantissa, norm_exponent);
    const double offset = facet_distance(PartsOf(f.support), norm_mantissa, norm_exponent, scale);
    at_max.clear();
    at_min.clear();
    free.clear();
    for (int i = 0; i < layout.size(); ++i) {
      if (z.failed[i]) continue;
      const int c = z.class_of[i];
      const int s = c < 0 ? 0 : f.class_sign[c] * z.orientation[i];
      (s > 0 ? at_max : s < 0 ? at_min : free).push_back(i);
    }
    out.facets.add(normal.data(), offset, at_max, at_min, free, f.vertices);
  }
  if (options.sphere_radius) {
    out.sphere_radius = options.sphere_radius;
    const mpq_class r(*options.sphere_radius);
    out.sphere_covered = exact.origin_interior && r * r <= exact.inscribed_radius_squared;
  }
}

}  // namespace

void check_attainable_set_options(const AttainableSetOptions& options) {
  if (!std::isfinite(options.force_scale_m) || !(options.force_scale_m > 0.0)) {
    throw InputError("AttainableSetOptions::force_scale_m", "", "a length > 0 [m]",
                     std::to_string(options.force_scale_m));
  }
  if (options.sphere_radius &&
      (!std::isfinite(*options.sphere_radius) || !(*options.sphere_radius > 0.0))) {
    throw InputError("AttainableSetOptions::sphere_radius", "", "a radius > 0",
                     std::to_string(*options.sphere_radius));
  }
  for (int i : options.stuck_on) {
    if (std::find(options.failed.begin(), options.failed.end(), i) != options.failed.end()) {
      throw InputError("AttainableSetOptions::stuck_on", "",
                       "thrusters not also in AttainableSetOptions::failed",
                       "thruster index " + std::to_string(i) + " in both");
    }
  }
}

ExactAttainableSet exact_attainable_set(const Layout& layout, const AttainableSetOptions& options) {
  check_attainable_set_options(options);
  ExactAttainableSet exact;
  exact.columns = exact_effectiveness(layout, options.space);
  if (options.space == Space::kWrench) {
    const Rational scale(options.force_scale_m);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < exact.columns.cols; ++c) exact.columns(r, c) *= scale;
    }
  }
  exact.zonotope = integer_zonotope(
      exact.columns, layout, failure_mask(layout, options.failed),
      options.stuck_on.empty() ? std::vector<bool>{} : failure_mask(layout, options.stuck_on));
  internal::check_enumerable(exact.zonotope, layout);
  const IntegerZonotope& z = exact.zonotope;
  exact.dimension = rank(z.direction, z.dimension);
  Builder builder(z, options.vertices, exact);
  double measure = 0.0;
  if (exact.dimension == z.dimension) {
    builder.Full();
  } else if (z.dimension == 3) {
    builder.Flat(exact.dimension, measure);
  }
  Convert(exact, layout, options, measure);
  return exact;
}

}  // namespace internal
}  // namespace thrustspace::geom
