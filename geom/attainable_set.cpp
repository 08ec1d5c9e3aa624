#include "geom/attainable_set.h"

#include "geom/internal/exact_attainable_set.h"
#include "geom/internal/fast_attainable_set.h"

namespace thrustspace::geom {

AttainableFacet FacetList::operator[](std::size_t k) const {
  const std::array<int, 5>& s = starts_[k];
  const int* ids = indices_.data();
  return {Eigen::Map<const Eigen::VectorXd>(normals_.data() + k * dimension_, dimension_),
          offsets_[k],
          {ids + s[0], ids + s[1]},
          {ids + s[1], ids + s[2]},
          {ids + s[2], ids + s[3]},
          {ids + s[3], ids + s[4]}};
}

void FacetList::reset(int dimension) {
  dimension_ = dimension;
  normals_.clear();
  offsets_.clear();
  indices_.clear();
  starts_.clear();
}

void FacetList::reserve(std::size_t facets, std::size_t indices) {
  normals_.reserve(facets * dimension_);
  offsets_.reserve(facets);
  starts_.reserve(facets);
  indices_.reserve(indices);
}

FacetList::Storage FacetList::allocate(int dimension, std::size_t facets, std::size_t indices) {
  dimension_ = dimension;
  normals_.assign(facets * dimension, 0.0);
  offsets_.assign(facets, 0.0);
  starts_.assign(facets, {0, 0, 0, 0, 0});
  indices_.assign(indices, 0);
  return {normals_.data(), offsets_.data(), starts_.data(), indices_.data()};
}

void FacetList::add(const double* normal, double offset, std::span<const int> at_max,
                    std::span<const int> at_min, std::span<const int> free,
                    std::span<const int> vertices) {
  normals_.insert(normals_.end(), normal, normal + dimension_);
  offsets_.push_back(offset);
  std::array<int, 5> s;
  s[0] = static_cast<int>(indices_.size());
  indices_.insert(indices_.end(), at_max.begin(), at_max.end());
  s[1] = static_cast<int>(indices_.size());
  indices_.insert(indices_.end(), at_min.begin(), at_min.end());
  s[2] = static_cast<int>(indices_.size());
  indices_.insert(indices_.end(), free.begin(), free.end());
  s[3] = static_cast<int>(indices_.size());
  indices_.insert(indices_.end(), vertices.begin(), vertices.end());
  s[4] = static_cast<int>(indices_.size());
  starts_.push_back(s);
}

AttainableSet attainable_set(const Layout& layout, const AttainableSetOptions& options) {
  internal::check_attainable_set_options(options);
  AttainableSet fast;
  // Generic 3-D layouts within the fixed-width bounds take the allocation-free path; it gives the
  // very same result (tests/geom/fast_attainable_set_test.cpp) and declines everything else.
  if (internal::fast_attainable_set(layout, options, fast)) return fast;
  return internal::exact_attainable_set(layout, options).result;
}

std::optional<long long> vertex_count(const AttainableSet& set) {
  if (set.ambient_dimension != 6) return static_cast<long long>(set.vertices.cols());
  if (set.dimension != 6) return std::nullopt;
  const auto choose = [](long long n, int k) {
    if (k < 0 || n < k) return 0LL;
    long long c = 1;
    for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
    return c;
  };
  const long long m = set.generators;
  if (static_cast<long long>(set.facets.size()) != 2 * choose(m, 5)) return std::nullopt;
  long long count = 0;
  for (int i = 0; i < 6; ++i) count += choose(m - 1, i);
  return 2 * count;
}

}  // namespace thrustspace::geom
