#include "geom/internal/fast_attainable_set.h"

// The fixed-width engine. Every input double is m 2^e with an integer m of at most 53 bits, so a
// layout's columns, bounds and everything derived from them are integers at one power-of-two
// scale. The layout is read into integers, its widths measured, and one of four instantiations
// Engine<P, G> is picked: P limbs for the primitive directions p_c, G for the generators
// G_c = w_c p_c, the base point and their sums. Each width below follows from the bounds checked
// in Read (|p| < 2^62 or 2^124; |G_c|, |base terms| < 2^112, 2^176 or 2^240; at most
// kMaxClasses3 = 1500 < 2^11 generators):
//   normal n = p_a x p_b           2P limbs   |n| < 2 |p|^2
//   n . p_c (exact sign)           3P limbs
//   S_P = sum sign_c G_c, 2 center G limbs     < 2^11 |G| (2 center < 3 2^11 |G|)
//   2 center x p_a                 P+G        < 2 |p| |2 center|
//   T_P = n . S_P, n . 2 center    2P+G       < 3 |n| |2 center|
//   sum_b w_b T_ab                 2P+2G      (the volume, grouped by a)
//   sum_a w_a sum_b w_b T_ab       2P+3G
//   |n|^2 (inscribed radius only)  4P
// The decisions, supports and the volume are exact; every double comes out exactly as the GMP
// engine makes it.
#include <gmp.h>

#include <algorithm>
#include <bit>
#include <climits>
#include <cmath>
#include <cstdint>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "geom/internal/exact_double.h"
#include "geom/internal/facet_numbers.h"
#include "geom/internal/wide_int.h"

namespace thrustspace::geom::internal {

namespace {

constexpr int kMaxGenerators =
    1500;  // > kMaxClasses3: beyond that the GMP engine refuses the layout

using U128 = UInt128;

int BitLength(U128 x) {
  const uint64_t hi = static_cast<uint64_t>(x >> 64);
  if (hi != 0) return 128 - std::countl_zero(hi);
  const uint64_t lo = static_cast<uint64_t>(x);
  return lo == 0 ? 0 : 64 - std::countl_zero(lo);
}

U128 Abs(Int128 x) { return x < 0 ? -static_cast<U128>(x) : static_cast<U128>(x); }

int TrailingZeros(U128 x) {
  const uint64_t lo = static_cast<uint64_t>(x);
  return lo != 0 ? std::countr_zero(lo) : 64 + std::countr_zero(static_cast<uint64_t>(x >> 64));
}

U128 Gcd(U128 a, U128 b) {
  if (a == 0) return b;
  if (b == 0) return a;
  const int shift = std::min(TrailingZeros(a), TrailingZeros(b));
  a >>= TrailingZeros(a);
  while (b != 0) {
    b >>= TrailingZeros(b);
    if (a > b) std::swap(a, b);
    b -= a;
    if ((a >> 64) == 0 && (b >> 64) == 0) {  // the rest in 64 bits
      uint64_t x = static_cast<uint64_t>(a), y = static_cast<uint64_t>(b);
      while (y != 0) {
        y >>= std::countr_zero(y);
        if (x > y) std::swap(x, y);
        y -= x;
      }
      return static_cast<U128>(x) << shift;
    }
  }
  return a << shift;
}

// x = m 2^e with m odd (or zero); false for a non-finite x.
struct Dyadic {
  int64_t m = 0;
  int e = 0;
};

bool Decompose(double x, Dyadic& d) {
  const uint64_t bits = std::bit_cast<uint64_t>(x);
  const int field = static_cast<int>(bits >> 52 & 0x7ff);
  if (field == 0x7ff) return false;  // not finite
  d = {};
  uint64_t m = bits & ((uint64_t{1} << 52) - 1);
  int e = -1074;  // subnormal: m 2^-1074
  if (field != 0) {
    m |= uint64_t{1} << 52;
    e = field - 1075;
  }
  if (m == 0) return true;
  const int zeros = std::countr_zero(m);
  d.m = static_cast<int64_t>(m >> zeros);
  if (bits >> 63) d.m = -d.m;
  d.e = e + zeros;
  return true;
}

// values = ints 2^e at the smallest exponent among them; false when an integer would need more
// than `limit` bits.
bool Integers(const Dyadic* d, int count, int limit, Int128* ints, int& e) {
  e = INT_MAX;
  for (int k = 0; k < count; ++k) {
    if (d[k].m != 0) e = std::min(e, d[k].e);
  }
  if (e == INT_MAX) e = 0;
  for (int k = 0; k < count; ++k) {
    ints[k] = 0;
    if (d[k].m == 0) continue;
    const int shift = d[k].e - e;
    if (BitLength(Abs(d[k].m)) + shift > limit) return false;
    const U128 magnitude = Abs(d[k].m) << shift;
    ints[k] = d[k].m < 0 ? -static_cast<Int128>(magnitude) : static_cast<Int128>(magnitude);
  }
  return true;
}

bool Vector(const Eigen::Vector3d& v, Dyadic* d) {
  for (int k = 0; k < 3; ++k) {
    if (!Decompose(v[k], d[k])) return false;
  }
  return true;
}

// The layout read into integers at one scale 2^s (s <= 0), before the widths are chosen.
struct Input {
  int n = 0;
  int s = 0;
  std::vector<std::array<Int128, 3>> p;   // primitive direction per class (first non-zero > 0)
  std::vector<Wide<4>> w;                 // weight per class, at scale 2^s
  std::vector<std::array<Wide<6>, 3>> g;  // G_c = w_c p_c
  std::array<Wide<6>, 3> base{};          // base point at scale 2^s
  std::vector<int> class_of;              // per thruster: class, -1 for a zero column
  std::vector<signed char> orientation;   // per thruster: col_i = lambda_i p_c, sign(lambda_i)
  std::vector<bool> failed;
  int bits_p = 0;  // the largest bit length of any p_c component
  int bits_g = 0;  // ... of any G_c or base term component
};

// The exact column of thruster i as P 2^k (P integer, not necessarily primitive).
bool Column(const Layout& layout, Space space, int i, Int128* P, int& k) {
  const Thruster& t = layout.thrusters[i];
  Dyadic d[6];
  if (space == Space::kForce) {
    return Vector(*t.u_T_B, d) && Integers(d, 3, 124, P, k);
  }
  if (t.torque_arm_m) return Vector(*t.torque_arm_m, d) && Integers(d, 3, 124, P, k);
  // arm = r - c at one exponent (< 2^62, from parts < 2^61), u (< 2^62): the cross product's
  // terms stay below 2^124, its components below 2^125.
  if (!Vector(*t.r_TB_B_m, d) || !Vector(layout.center_of_mass_m, d + 3)) return false;
  Int128 rc[6];
  int e_arm = 0;
  if (!Integers(d, 6, 61, rc, e_arm)) return false;
  const Int128 arm[3] = {rc[0] - rc[3], rc[1] - rc[4], rc[2] - rc[5]};
  Int128 u[3];
  int e_u = 0;
  if (!Vector(*t.u_T_B, d) || !Integers(d, 3, 62, u, e_u)) return false;
  P[0] = arm[1] * u[2] - arm[2] * u[1];
  P[1] = arm[2] * u[0] - arm[0] * u[2];
  P[2] = arm[0] * u[1] - arm[1] * u[0];
  k = e_arm + e_u;
  return true;
}

// x 2^shift into a Wide<6>, given x's bit length plus shift stays within the width.
template <int N>
Wide<6> Shifted(const Wide<N>& x, int shift) {
  return shifted_left(resize<6>(x), shift);
}

bool Read(const Layout& layout, const AttainableSetOptions& options, Input& in) {
  const int n = layout.size();
  in.n = n;
  in.failed = failure_mask(layout, options.failed);
  in.class_of.assign(n, -1);
  in.orientation.assign(n, 0);
  // Per class before scaling: weight W 2^ew, base term B 2^eb (vector; zero when the lower end is
  // 0).
  struct Raw {
    Wide<4> weight;
    int ew = 0;
    std::array<Wide<4>, 3> base;
    int eb = 0;
    bool has_base = false;
  };
  std::vector<Raw> raw;
  int s = 0;
  for (int i = 0; i < n; ++i) {
    if (in.failed[i]) continue;
    Int128 P[3];
    int k = 0;
    if (!Column(layout, options.space, i, P, k)) return false;
    if (P[0] == 0 && P[1] == 0 && P[2] == 0) continue;  // a zero column: free on every facet
    const U128 g = Gcd(Gcd(Abs(P[0]), Abs(P[1])), Abs(P[2]));
    const int o = P[0] != 0   ? (P[0] > 0 ? 1 : -1)
                  : P[1] != 0 ? (P[1] > 0 ? 1 : -1)
                              : (P[2] > 0 ? 1 : -1);
    std::array<Int128, 3> p;
    for (int r = 0; r < 3; ++r) {
      const U128 q = g == 1 ? Abs(P[r]) : Abs(P[r]) / g;
      p[r] = (P[r] < 0) == (o < 0) ? static_cast<Int128>(q) : -static_cast<Int128>(q);
      in.bits_p = std::max(in.bits_p, BitLength(q));
    }
    if (static_cast<int>(in.p.size()) == kMaxGenerators) return false;
    in.class_of[i] = static_cast<int>(in.p.size());
    in.orientation[i] = static_cast<signed char>(o);
    in.p.push_back(p);
    // Width max - min, and the lower end along p_c: min for lambda > 0, max for lambda < 0.
    const Thruster& t = layout.thrusters[i];
    Dyadic bounds[2];
    if (!Decompose(t.max_thrust_N, bounds[0]) || !Decompose(t.min_thrust_N, bounds[1]))
      return false;
    Int128 ends[2];
    int et = 0;
    if (!Integers(bounds, 2, 100, ends, et) || ends[0] <= ends[1]) return false;
    Raw r;
    r.weight = mul<4>(Wide<2>::from(ends[0] - ends[1]), Wide<2>::from(static_cast<Int128>(g)));
    r.ew = et + k;
    const Dyadic& lower = o > 0 ? bounds[1] : bounds[0];
    if (lower.m != 0) {
      r.has_base = true;
      r.eb = lower.e + k;
      for (int c = 0; c < 3; ++c) r.base[c] = mul<4>(Wide<2>::from(lower.m), Wide<2>::from(P[c]));
    }
    s = std::min(s, r.ew);
    if (r.has_base) s = std::min(s, r.eb);
    raw.push_back(r);
  }
  in.s = s;
  const int m = static_cast<int>(in.p.size());
  in.w.resize(m);
  in.g.resize(m);
  for (int c = 0; c < m; ++c) {
    const Raw& r = raw[c];
    // Bit lengths first: nothing is shifted beyond what Wide<6> holds.
    int p_bits = 0;
    for (int k = 0; k < 3; ++k) p_bits = std::max(p_bits, BitLength(Abs(in.p[c][k])));
    if (bit_length(r.weight) + (r.ew - s) + p_bits > 250) return false;
    const Wide<6> w = Shifted(r.weight, r.ew - s);
    in.w[c] = resize<4>(w);
    for (int k = 0; k < 3; ++k) {
      in.g[c][k] = mul<6>(w, Wide<2>::from(in.p[c][k]));
      in.bits_g = std::max(in.bits_g, bit_length(in.g[c][k]));
    }
    if (r.has_base) {
      for (int k = 0; k < 3; ++k) {
        if (bit_length(r.base[k]) + (r.eb - s) > 250) return false;
        const Wide<6> b = Shifted(r.base[k], r.eb - s);
        in.bits_g = std::max(in.bits_g, bit_length(b));
        add_to(in.base[k], b);
      }
    }
  }
  return true;
}

template <int N>
Parts PartsOf(const Wide<N>& x) {
  Parts parts;
  parts.mantissa = get_d_2exp(x, parts.exponent);
  return parts;
}

// Vertex indices by the bitmask of generators at their upper end: open addressing, no allocation
// per vertex.
class VertexTable {
 public:
  explicit VertexTable(int expected) {
    int log = 4;
    while ((std::size_t{1} << log) < 2 * static_cast<std::size_t>(expected) + 2) ++log;
    keys_.assign(std::size_t{1} << log, 0);
    values_.assign(std::size_t{1} << log, -1);
    mask_ = (std::size_t{1} << log) - 1;
    shift_ = 64 - log;
  }
  // The index of `key`, or -1 with `slot` set for an insert.
  int Find(uint64_t key, std::size_t& slot) const {
    std::size_t i = static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_);
    while (values_[i] >= 0) {
      if (keys_[i] == key) return values_[i];
      i = (i + 1) & mask_;
    }
    slot = i;
    return -1;
  }
  void Insert(std::size_t slot, uint64_t key, int value) {
    keys_[slot] = key;
    values_[slot] = value;
  }

 private:
  std::vector<uint64_t> keys_;
  std::vector<int> values_;
  std::size_t mask_ = 0;
  int shift_ = 60;
};

// det(q_a, q_b, q_c) in double against the exact determinant: see integer_zonotope.cpp's filter.
constexpr double kFilterRelative = 32.0 * 0x1p-53;
constexpr double kFilterAbsolute = 1e-290;

template <int P, int G>
class Engine {
  static constexpr int kN = 2 * P;
  static constexpr int kT = 2 * P + G;
  static constexpr int kV1 = 2 * P + 2 * G;
  static constexpr int kV2 = 2 * P + 3 * G;
  using Vec = std::array<Wide<G>, 3>;

 public:
  Engine(const Input& in, const AttainableSetOptions& options)
      : in_(in), options_(options), m_(static_cast<int>(in.p.size())) {
    p_.resize(m_);
    g_.resize(m_);
    w_.resize(m_);
    for (auto& column : soa_) column.assign(m_ + 1, 0.0);  // padded for two at a time
    for (int c = 0; c < m_; ++c) {
      int largest = 0;
      for (int k = 0; k < 3; ++k) {
        p_[c][k] = resize<P>(Wide<2>::from(in.p[c][k]));
        g_[c][k] = resize<G>(in.g[c][k]);
        largest = std::max(largest, bit_length(p_[c][k]));
      }
      w_[c] = resize<G>(in.w[c]);
      for (int k = 0; k < 3; ++k) {
        soa_[k][c] = to_double_nearest(p_[c][k], -largest);
        soa_[3 + k][c] = std::abs(soa_[k][c]);
      }
    }
    // Per thruster, for the facet lists: its class (0 when it has none), orientation (0 for a
    // zero column, free everywhere) and whether it is live.
    all_ = m_ >= 64 ? ~uint64_t{0} : (uint64_t{1} << m_) - 1;
    class_thruster_.assign(m_, 0);
    one_thruster_per_class_ = true;
    for (int i = 0; i < in.n; ++i) {
      const int c = in.class_of[i];
      if (c >= 0) {
        class_thruster_[c] = i;
        if (in.orientation[i] > 0) forward_ |= uint64_t{1} << c;
      } else if (!in.failed[i]) {
        one_thruster_per_class_ = false;  // a zero column: free on every facet
      }
    }
    for (int i = 0; i < in.n; ++i) {
      thruster_class_.push_back(std::max(in.class_of[i], 0));
      thruster_orientation_.push_back(in.class_of[i] < 0 ? 0 : in.orientation[i]);
      thruster_used_.push_back(in.failed[i] ? 0 : 1);
    }
    // Subset sums of the generators four classes at a time: sum_{c in mask} G_c in m/4 additions.
    chunks_ = (m_ + 3) / 4;
    subset_.assign(static_cast<std::size_t>(chunks_) * 16, Vec{});
    for (int chunk = 0; chunk < chunks_; ++chunk) {
      for (int e = 1; e < 16; ++e) {
        const int c = 4 * chunk + std::countr_zero(static_cast<unsigned>(e));
        Vec& entry = subset_[chunk * 16 + e];
        entry = subset_[chunk * 16 + (e & (e - 1))];
        if (c < m_) {
          for (int k = 0; k < 3; ++k) add_to(entry[k], g_[c][k]);
        }
      }
    }
    for (int k = 0; k < 3; ++k) {
      base_[k] = resize<G>(in.base[k]);
      total_[k] = Wide<G>{};
      for (int c = 0; c < m_; ++c) add_to(total_[k], g_[c][k]);
      center2_[k] = base_[k] + base_[k] + total_[k];
    }
    // 2 center x p_a, so that n_ab . 2 center = p_b . (2 center x p_a) takes 3 short products.
    center_cross_.resize(m_);
    for (int c = 0; c < m_; ++c) {
      const std::array<Wide<P>, 3>& x = p_[c];
      const Vec& y = center2_;
      center_cross_[c] = {mul<P + G>(y[1], x[2]) - mul<P + G>(y[2], x[1]),
                          mul<P + G>(y[2], x[0]) - mul<P + G>(y[0], x[2]),
                          mul<P + G>(y[0], x[1]) - mul<P + G>(y[1], x[0])};
    }
  }

  bool Run(AttainableSet& out) {
    const bool with_vertices = options_.vertices;
    const int n = in_.n;
    int live = 0;
    for (int i = 0; i < n; ++i) live += in_.failed[i] ? 0 : 1;
    const int corners = with_vertices ? 4 : 0;
    const std::size_t facets = static_cast<std::size_t>(m_) * (m_ - 1);
    FacetList::Storage storage =
        out.facets.allocate(3, facets, facets * static_cast<std::size_t>(live + corners));
    const int vertex_count = m_ * (m_ - 1) + 2;  // a generic 3-D zonotope's
    VertexTable table(with_vertices ? vertex_count : 0);
    out.vertices.resize(3, with_vertices ? vertex_count : 0);
    int vertices = 0;
    std::vector<int> scratch(3 * static_cast<std::size_t>(n) + 3);
    std::vector<double> estimate(facets);
    std::vector<Wide<kT>> supports(facets);
    bool interior = true;
    Wide<kV2> volume{};
    const Parts scale_parts{0.5, 1 - in_.s};  // scale = 2^-s
    std::size_t f = 0;                        // facet
    std::size_t position = 0;                 // in the index storage
    for (int a = 0; a < m_; ++a) {
      Wide<kV1> inner{};
      for (int b = a + 1; b < m_; ++b) {
        const std::array<Wide<kN>, 3> normal = Cross(p_[a], p_[b]);
        if (normal[0].zero() && normal[1].zero() && normal[2].zero()) return false;  // parallel
        uint64_t positive = 0;
        if (!SignsOffPlane(a, b, normal, positive)) return false;  // three generators in one plane
        const uint64_t off_plane = OffPlane(a, b);
        const uint64_t negative = off_plane & ~positive;
        const Vec sum = SignedSum(a, b, positive);
        const Wide<kT> t = Dot<kT>(normal, sum);
        const Wide<kT> center = Dot<kT>(p_[b], center_cross_[a]);  // det(p_a, p_b, 2 center)
        add_to(inner, mul<kV1>(w_[b], t));
        Parts np[3];
        for (int k = 0; k < 3; ++k) np[k] = PartsOf(normal[k]);
        double unit[3];
        double norm_mantissa = 0.0;
        long norm_exponent = 0;
        unit_normal(np, 3, unit, norm_mantissa, norm_exponent);
        const FacetThrusters lists = Classify(positive, negative, scratch.data());
        Vec off{};
        if (with_vertices) {
          for (int k = 0; k < 3; ++k) off[k] = total_[k] - g_[a][k] - g_[b][k];
        }
        for (int side : {1, -1}) {
          const Wide<kT> support = side > 0 ? t + center : t - center;
          const int support_sign = support.sign();
          if (support_sign <= 0) interior = false;
          const Parts sp = PartsOf(support);
          const double ratio = sp.mantissa / norm_mantissa;
          estimate[f] = support_sign > 0
                            ? scaled(ratio * ratio,
                                     std::clamp(2 * (sp.exponent - norm_exponent), -2000L, 2000L))
                            : HUGE_VAL;
          supports[f] = support;
          // -n's zero components stay +0.0, as the GMP engine converts them.
          double* facet_normal = storage.normals + 3 * f;
          for (int k = 0; k < 3; ++k) {
            facet_normal[k] = side > 0 || unit[k] == 0.0 ? unit[k] : -unit[k];
          }
          storage.offsets[f] = facet_distance(sp, norm_mantissa, norm_exponent, scale_parts);
          int* ids = storage.indices + position;
          std::array<int, 5>& starts = storage.starts[f];
          starts[0] = static_cast<int>(position);
          WriteThrusters(lists, side, a, b, ids, starts);
          if (with_vertices) {
            const uint64_t bits = side > 0 ? positive : ~positive & OffPlane(a, b);
            Polygon(a, b, side, bits, sum, off, out, table, vertices,
                    ids + (starts[3] - starts[0]));
          }
          starts[4] = starts[3] + corners;
          position = static_cast<std::size_t>(starts[4]);
          ++f;
        }
      }
      add_to(volume, mul<kV2>(w_[a], inner));
    }
    if (with_vertices && vertices != vertex_count) return false;  // not generic after all
    Finish(out, interior, volume, estimate, supports);
    return true;
  }

 private:
  // The classes c off the plane (a, b) with n . p_c > 0, n = p_a x p_b (`normal`), as a bitmask:
  // the filtered double determinants first, then the exact ones the filter cannot decide (rare).
  // False when some n . p_c is exactly 0 (three generators in one plane: not generic).
  bool SignsOffPlane(int a, int b, const std::array<Wide<kN>, 3>& normal,
                     uint64_t& positive) const {
    const double u[3] = {soa_[0][a], soa_[1][a], soa_[2][a]};
    const double ua[3] = {soa_[3][a], soa_[4][a], soa_[5][a]};
    const double v[3] = {soa_[0][b], soa_[1][b], soa_[2][b]};
    const double va[3] = {soa_[3][b], soa_[4][b], soa_[5][b]};
    const double nd[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                          u[0] * v[1] - u[1] * v[0]};
    const double bound[3] = {ua[1] * va[2] + ua[2] * va[1], ua[2] * va[0] + ua[0] * va[2],
                             ua[0] * va[1] + ua[1] * va[0]};
    const uint64_t off_plane = OffPlane(a, b);
    uint64_t unsure = 0;
    positive = 0;
    const double* qx = soa_[0].data();
    const double* qy = soa_[1].data();
    const double* qz = soa_[2].data();
    const double* ax = soa_[3].data();
    const double* ay = soa_[4].data();
    const double* az = soa_[5].data();
#if defined(__SSE2__)
    // Two classes at a time (the arrays are padded to an even length with zeros).
    {
      const __m128d n0 = _mm_set1_pd(nd[0]), n1 = _mm_set1_pd(nd[1]), n2 = _mm_set1_pd(nd[2]);
      const __m128d b0 = _mm_set1_pd(bound[0]), b1 = _mm_set1_pd(bound[1]),
                    b2 = _mm_set1_pd(bound[2]);
      const __m128d relative = _mm_set1_pd(kFilterRelative);
      const __m128d absolute = _mm_set1_pd(kFilterAbsolute);
      const __m128d sign_bit = _mm_set1_pd(-0.0);
      const __m128d zero = _mm_setzero_pd();
      for (int c = 0; c < m_; c += 2) {
        const __m128d d = _mm_add_pd(
            _mm_add_pd(_mm_mul_pd(n0, _mm_loadu_pd(qx + c)), _mm_mul_pd(n1, _mm_loadu_pd(qy + c))),
            _mm_mul_pd(n2, _mm_loadu_pd(qz + c)));
        const __m128d permanent = _mm_add_pd(
            _mm_add_pd(_mm_mul_pd(b0, _mm_loadu_pd(ax + c)), _mm_mul_pd(b1, _mm_loadu_pd(ay + c))),
            _mm_mul_pd(b2, _mm_loadu_pd(az + c)));
        const int pos = _mm_movemask_pd(_mm_cmpgt_pd(d, zero));
        const int sure = _mm_movemask_pd(_mm_cmpgt_pd(
            _mm_andnot_pd(sign_bit, d), _mm_add_pd(_mm_mul_pd(relative, permanent), absolute)));
        positive |= static_cast<uint64_t>(pos) << c;
        unsure |= static_cast<uint64_t>(~sure & 3) << c;
      }
    }
#else
    for (int c = 0; c < m_; ++c) {
      const double d = nd[0] * qx[c] + nd[1] * qy[c] + nd[2] * qz[c];
      const double permanent = bound[0] * ax[c] + bound[1] * ay[c] + bound[2] * az[c];
      positive |= static_cast<uint64_t>(d > 0) << c;
      unsure |=
          static_cast<uint64_t>(!(std::abs(d) > kFilterRelative * permanent + kFilterAbsolute))
          << c;
    }
#endif
    unsure &= off_plane;
    positive &= off_plane & ~unsure;
    while (unsure != 0) {
      const int c = std::countr_zero(unsure);
      unsure &= unsure - 1;
      const int exact = Dot<3 * P>(normal, p_[c]).sign();
      if (exact == 0) return false;
      if (exact > 0) positive |= uint64_t{1} << c;
    }
    return true;
  }

  // S_P = sum_c sign_c G_c over the classes off the plane (a, b), sign_c = +1 in `positive`:
  // 2 sum_{positive} G_c - sum_{off} G_c, from the subset sums four classes at a time.
  Vec SignedSum(int a, int b, uint64_t positive) const {
    Vec sum{};
    for (int chunk = 0; chunk < chunks_; ++chunk) {
      const Vec& part = subset_[chunk * 16 + (positive >> (4 * chunk) & 15)];
      for (int k = 0; k < 3; ++k) add_to(sum[k], part[k]);
    }
    for (int k = 0; k < 3; ++k) sum[k] = sum[k] + sum[k] - total_[k] + g_[a][k] + g_[b][k];
    return sum;
  }

  // The thrusters at max / min on the side +1 facet of a plane (the side -1 facet swaps them),
  // and free: as class bitmasks when every live thruster has its own class, else as lists built
  // thruster by thruster (a zero column is free everywhere).
  struct FacetThrusters {
    uint64_t max_mask = 0, min_mask = 0;
    const int* plus_max = nullptr;
    const int* plus_min = nullptr;
    const int* free = nullptr;
    int count_max = 0, count_min = 0, count_free = 0;
  };

  // `scratch` holds 3 n + 3 ints.
  FacetThrusters Classify(uint64_t positive, uint64_t negative, int* scratch) const {
    FacetThrusters t;
    t.max_mask = (positive & forward_) | (negative & ~forward_ & all_);
    t.min_mask = (positive & ~forward_ & all_) | (negative & forward_);
    if (one_thruster_per_class_) return t;
    const int n = in_.n;
    int* const plus_max = scratch;
    int* const plus_min = plus_max + n + 1;
    int* const free = plus_min + n + 1;
    for (int i = 0; i < n; ++i) {
      const int c = thruster_class_[i];
      const int s = (static_cast<int>(positive >> c & 1) - static_cast<int>(negative >> c & 1)) *
                    thruster_orientation_[i];
      const bool used = thruster_used_[i] != 0;
      plus_max[t.count_max] = i;
      t.count_max += used && s > 0;
      plus_min[t.count_min] = i;
      t.count_min += used && s < 0;
      free[t.count_free] = i;
      t.count_free += used && s == 0;
    }
    t.plus_max = plus_max;
    t.plus_min = plus_min;
    t.free = free;
    return t;
  }

  // Writes the facet's thruster lists into `ids` (at max, at min, free: FacetList's order) and
  // their ends into starts[1..3]; starts[0] is the facet's first index.
  void WriteThrusters(const FacetThrusters& t, int side, int a, int b, int* ids,
                      std::array<int, 5>& starts) const {
    if (one_thruster_per_class_) {
      // Straight from the masks: at max, at min, then the plane's two thrusters.
      const int first = WriteThrusters(side > 0 ? t.max_mask : t.min_mask, ids);
      const int second = WriteThrusters(side > 0 ? t.min_mask : t.max_mask, ids + first);
      ids[first + second] = class_thruster_[a];
      ids[first + second + 1] = class_thruster_[b];
      starts[1] = starts[0] + first;
      starts[2] = starts[1] + second;
      starts[3] = starts[2] + 2;
      return;
    }
    const int* first = side > 0 ? t.plus_max : t.plus_min;
    const int* second = side > 0 ? t.plus_min : t.plus_max;
    const int first_count = side > 0 ? t.count_max : t.count_min;
    const int second_count = side > 0 ? t.count_min : t.count_max;
    std::copy(first, first + first_count, ids);
    starts[1] = starts[0] + first_count;
    std::copy(second, second + second_count, ids + first_count);
    starts[2] = starts[1] + second_count;
    std::copy(t.free, t.free + t.count_free, ids + first_count + second_count);
    starts[3] = starts[2] + t.count_free;
  }

  // The thrusters of the classes in `mask`, ascending; returns how many.
  int WriteThrusters(uint64_t mask, int* out) const {
    int count = 0;
    for (; mask != 0; mask &= mask - 1) out[count++] = class_thruster_[std::countr_zero(mask)];
    return count;
  }

  // Every class but a and b, as a bitmask.
  uint64_t OffPlane(int a, int b) const {
    const uint64_t all = m_ >= 64 ? ~uint64_t{0} : (uint64_t{1} << m_) - 1;
    return all & ~(uint64_t{1} << a) & ~(uint64_t{1} << b);
  }

  std::array<Wide<kN>, 3> Cross(const std::array<Wide<P>, 3>& x,
                                const std::array<Wide<P>, 3>& y) const {
    return {mul<kN>(x[1], y[2]) - mul<kN>(x[2], y[1]), mul<kN>(x[2], y[0]) - mul<kN>(x[0], y[2]),
            mul<kN>(x[0], y[1]) - mul<kN>(x[1], y[0])};
  }

  template <int M, int A, int B>
  static Wide<M> Dot(const std::array<Wide<A>, 3>& x, const std::array<Wide<B>, 3>& y) {
    return mul<M>(x[0], y[0]) + mul<M>(x[1], y[1]) + mul<M>(x[2], y[2]);
  }

  // The facet's four corners in the GMP engine's order (attainable_set.cpp's FacetPolygon for a
  // parallelogram): from the corner with every off-plane generator on the facet's side at its
  // upper end, along +G_a, side G_b, -G_a. `bits`: the off-plane classes at their upper end.
  void Polygon(int a, int b, int side, uint64_t bits, const Vec& sum, const Vec& off,
               AttainableSet& out, VertexTable& table, int& vertices, int* polygon) const {
    const uint64_t bit_a = uint64_t{1} << a, bit_b = uint64_t{1} << b;
    if (side < 0) bits |= bit_b;
    const uint64_t keys[4] = {bits, bits | bit_a,
                              side > 0 ? bits | bit_a | bit_b : (bits | bit_a) & ~bit_b,
                              side > 0 ? bits | bit_b : bits & ~bit_b};
    // Corner offsets from the lowest corner, in units of G_a and G_b.
    const int steps[4][2] = {{0, side < 0}, {1, side < 0}, {1, side > 0}, {0, side > 0}};
    bool have_corner = false;
    Vec corner;
    for (int j = 0; j < 4; ++j) {
      std::size_t slot = 0;
      int index = table.Find(keys[j], slot);
      if (index < 0) {
        if (!have_corner) {
          // base + (side S_P + sum of the off-plane generators) / 2
          for (int k = 0; k < 3; ++k) {
            corner[k] = base_[k] + halved(side > 0 ? off[k] + sum[k] : off[k] - sum[k]);
          }
          have_corner = true;
        }
        index = vertices++;
        if (index >= out.vertices.cols()) return;  // counted and refused by Run
        table.Insert(slot, keys[j], index);
        for (int k = 0; k < 3; ++k) {
          Wide<G> x = corner[k];
          if (steps[j][0]) add_to(x, g_[a][k]);
          if (steps[j][1]) add_to(x, g_[b][k]);
          out.vertices(k, index) = to_double_nearest(x, in_.s);
        }
      }
      polygon[j] = index;
    }
  }

  // The plane (a, b) of facet f: planes come in the order (0,1), (0,2), ..., (1,2), ...
  std::pair<int, int> PlaneOf(std::size_t f) const {
    std::size_t plane = f / 2;
    int a = 0;
    while (plane >= static_cast<std::size_t>(m_ - 1 - a)) plane -= m_ - 1 - a++;
    return {a, a + 1 + static_cast<int>(plane)};
  }

  void Finish(AttainableSet& out, bool interior, const Wide<kV2>& volume,
              const std::vector<double>& estimate, const std::vector<Wide<kT>>& supports) const {
    out.space = options_.space;
    out.ambient_dimension = 3;
    out.dimension = 3;
    out.generators = m_;
    out.failed = options_.failed;
    std::sort(out.failed.begin(), out.failed.end());
    out.force_scale_m = options_.force_scale_m;
    // volume = sum / (3 scale^3), scale = 2^-s
    mpq_t q;
    mpq_init(q);
    to_mpz(mpq_numref(q), volume);
    mpz_set_ui(mpq_denref(q), 3);
    mpz_mul_2exp(mpq_denref(q), mpq_denref(q), static_cast<unsigned long>(-3 * in_.s));
    mpq_canonicalize(q);
    out.volume = to_double(q);
    out.measure = out.volume;
    out.origin_interior = interior;
    out.inscribed_radius = 0.0;
    mpz_set_ui(mpq_numref(q), 0);
    mpz_set_ui(mpq_denref(q), 1);
    if (interior) {
      // The exact minimum of support^2 / |n|^2 among the facets whose estimate ties the smallest.
      const double best = *std::min_element(estimate.begin(), estimate.end());
      mpz_t s2, nn, best_s2, best_nn, x, y;
      mpz_inits(s2, nn, best_s2, best_nn, x, y, nullptr);
      bool have = false;
      for (std::size_t f = 0; f < estimate.size(); ++f) {
        if (!(estimate[f] <= best * (1 + 1e-9))) continue;
        to_mpz(s2, supports[f]);
        mpz_mul(s2, s2, s2);
        const auto [a, b] = PlaneOf(f);
        to_mpz(nn, Dot<4 * P>(Cross(p_[a], p_[b]), Cross(p_[a], p_[b])));
        mpz_mul(x, s2, best_nn);
        mpz_mul(y, best_s2, nn);
        if (!have || mpz_cmp(x, y) < 0) {
          mpz_swap(best_s2, s2);
          mpz_swap(best_nn, nn);
          have = true;
        }
      }
      // r^2 = support^2 / (4 scale^2 |n|^2)
      mpz_set(mpq_numref(q), best_s2);
      mpz_mul_2exp(mpq_denref(q), best_nn, static_cast<unsigned long>(2 - 2 * in_.s));
      mpq_canonicalize(q);
      out.inscribed_radius = std::sqrt(to_double(q));
      mpz_clears(s2, nn, best_s2, best_nn, x, y, nullptr);
    }
    if (options_.sphere_radius) {
      out.sphere_radius = options_.sphere_radius;
      mpq_t r;
      mpq_init(r);
      mpq_set_d(r, *options_.sphere_radius);
      mpq_mul(r, r, r);
      out.sphere_covered = interior && mpq_cmp(r, q) <= 0;
      mpq_clear(r);
    }
    mpq_clear(q);
  }

  const Input& in_;
  const AttainableSetOptions& options_;
  int m_;
  std::vector<std::array<Wide<P>, 3>> p_;
  std::vector<Vec> g_;
  std::vector<Wide<G>> w_;
  std::array<std::vector<double>, 6> soa_;  // q_x, q_y, q_z, |q_x|, |q_y|, |q_z| per class
  std::vector<std::array<Wide<P + G>, 3>> center_cross_;  // |.| < 2 |p| |2 center|
  bool one_thruster_per_class_ = true;  // no live zero column (classes never merge here)
  std::vector<int> class_thruster_;     // class -> its thruster
  uint64_t forward_ = 0;                // classes whose thruster has col_i = +lambda p_c
  uint64_t all_ = 0;                    // every class
  std::vector<int> thruster_class_;
  std::vector<signed char> thruster_orientation_;
  std::vector<unsigned char> thruster_used_;
  int chunks_ = 0;
  std::vector<Vec> subset_;  // chunk * 16 + mask -> sum of G_c over the mask
  Vec base_, total_, center2_;
};

}  // namespace

bool fast_attainable_set(const Layout& layout, const AttainableSetOptions& options,
                         AttainableSet& out, int* limbs) {
  if (limbs) *limbs = 0;
  if (options.space == Space::kWrench || !has_space(layout, options.space)) return false;
  if (!options.stuck_on.empty()) return false;  // a shifted set: the exact engine's
  Input in;
  if (!Read(layout, options, in)) return false;
  const int m = static_cast<int>(in.p.size());
  if (m < 3 || m > 64) return false;
  AttainableSet result;
  bool built = false;
  int used = 0;
  if (in.bits_p <= 62 && in.bits_g <= 112) {
    built = Engine<1, 2>(in, options).Run(result);
    used = 12;
  } else if (in.bits_p <= 124 && in.bits_g <= 112) {
    built = Engine<2, 2>(in, options).Run(result);
    used = 22;
  } else if (in.bits_p <= 124 && in.bits_g <= 176) {
    built = Engine<2, 3>(in, options).Run(result);
    used = 23;
  } else if (in.bits_p <= 124 && in.bits_g <= 240) {
    built = Engine<2, 4>(in, options).Run(result);
    used = 24;
  }
  if (built) {
    out = std::move(result);
    if (limbs) *limbs = used;
  }
  return built;
}

}  // namespace thrustspace::geom::internal
