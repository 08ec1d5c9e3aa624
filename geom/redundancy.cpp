#include "geom/redundancy.h"

#include <algorithm>
#include <unordered_set>

#include "geom/input_error.h"
#include "geom/internal/bits.h"
#include "geom/internal/integer_zonotope.h"

namespace thrustspace::geom {
namespace {

using internal::Bits;
using internal::Hyperplane;
using internal::IntegerVector;

}  // namespace

Redundancy redundancy(const Layout& layout, Space space, const std::vector<int>& failed) {
  const int n = layout.size();
  const std::vector<bool> is_failed = failure_mask(layout, failed);
  const internal::RationalMatrix columns = internal::exact_effectiveness(layout, space);
  const internal::IntegerZonotope z = internal::integer_zonotope(columns, layout, is_failed);
  internal::check_enumerable(z, layout);

  Redundancy out;
  out.space = space;
  out.dimension = z.dimension;
  out.rank = internal::rank(z.direction, z.dimension);
  if (out.rank < z.dimension) {
    // A direction orthogonal to the span is reachable by nothing: already defeated.
    out.minimal_cut_sets = {{}};
    return out;
  }

  int best = n + 1;
  std::unordered_set<Bits, internal::BitsHash> candidates;
  internal::for_each_hyperplane(z.direction, z.dimension, [&](const Hyperplane& h) {
    ++out.hyperplanes;
    for (int side : {1, -1}) {
      Bits weak = internal::make_bits(n);
      Bits plane = internal::make_bits(n);
      for (int i = 0; i < n; ++i) {
        const int c = z.class_of[i];
        if (c < 0) continue;
        const int s = side * h.sign[c] * z.orientation[i];
        if (s == 0) {
          internal::set_bit(plane, i);
        } else if ((s > 0 && z.pushes_forward[i]) || (s < 0 && z.pushes_backward[i])) {
          internal::set_bit(weak, i);
        }
      }
      const int count = internal::count(weak);
      if (count < best) {
        best = count;
        out.critical.clear();
      }
      if (count == best) {
        IntegerVector normal = h.normal;
        if (side < 0) {
          for (auto& x : normal) x = -x;
        }
        out.critical.push_back(
            {internal::unit_double(normal), internal::members(plane), internal::members(weak)});
      }
      candidates.insert(std::move(weak));
    }
  });
  out.level = best - 1;
  out.positively_spanning = best >= 1;

  std::vector<Bits> sorted(candidates.begin(), candidates.end());
  std::vector<std::vector<int>> members;
  std::sort(sorted.begin(), sorted.end(), [](const Bits& a, const Bits& b) {
    const int ca = internal::count(a), cb = internal::count(b);
    if (ca != cb) return ca < cb;
    return internal::members(a) < internal::members(b);
  });
  std::vector<Bits> kept;
  for (const Bits& set : sorted) {
    const bool minimal = std::none_of(kept.begin(), kept.end(),
                                      [&](const Bits& k) { return internal::is_subset(k, set); });
    if (minimal) {
      kept.push_back(set);
      out.minimal_cut_sets.push_back(internal::members(set));
    }
  }
  return out;
}

}  // namespace thrustspace::geom
