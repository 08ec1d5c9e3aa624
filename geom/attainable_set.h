#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "geom/effectiveness.h"
#include "geom/layout.h"

namespace thrustspace::geom {

struct AttainableSetOptions {
  Space space = Space::kTorque;
  std::vector<int> failed;  // thruster indices that produce no thrust
  // Thruster indices stuck open at max_thrust_N (not in `failed`): the set of the others is
  // shifted by their columns times max_thrust_N.
  std::vector<int> stuck_on;
  // [m] wrench space only: force rows are multiplied by this length so that force and torque
  // share the unit N·m; distances (inscribed radius, facet offsets) are in that scaled space.
  double force_scale_m = 1.0;
  std::optional<double> sphere_radius;  // [N·m or N] required sphere to test, > 0
  bool vertices = true;                 // 3-D: compute vertices and facet polygons
};

// One facet of a full-dimensional attainable set: { x : normal . x = offset } ∩ Z. A view into the
// AttainableSet it came from (valid while that set lives; copy the spans out to keep them longer).
struct AttainableFacet {
  Eigen::Map<const Eigen::VectorXd> normal;  // unit outward normal, ambient dimension
  double offset = 0.0;            // [N·m, N] signed distance of the facet plane from the origin
  std::span<const int> at_max;    // thrusters at max_thrust_N on every point of the facet
  std::span<const int> at_min;    // thrusters at min_thrust_N
  std::span<const int> free;      // thrusters that vary along the facet (columns in its plane)
  std::span<const int> vertices;  // 3-D: polygon, counter-clockwise seen from outside
};

// The facets of an attainable set, stored flat (no allocation per facet): a zonotope with
// thousands of facets is built and copied in a few allocations.
class FacetList {
 public:
  explicit FacetList(int dimension = 3) : dimension_(dimension) {}

  std::size_t size() const { return offsets_.size(); }
  bool empty() const { return offsets_.empty(); }
  AttainableFacet operator[](std::size_t k) const;

  class Iterator {
   public:
    using value_type = AttainableFacet;
    using difference_type = std::ptrdiff_t;
    Iterator() = default;
    Iterator(const FacetList* list, std::size_t k) : list_(list), k_(k) {}
    AttainableFacet operator*() const { return (*list_)[k_]; }
    Iterator& operator++() {
      ++k_;
      return *this;
    }
    Iterator operator++(int) {
      Iterator before = *this;
      ++k_;
      return before;
    }
    bool operator==(const Iterator& other) const { return k_ == other.k_; }

   private:
    const FacetList* list_ = nullptr;
    std::size_t k_ = 0;
  };
  Iterator begin() const { return {this, 0}; }
  Iterator end() const { return {this, size()}; }

  // Building: the normal has `dimension` entries.
  void reset(int dimension);
  void reserve(std::size_t facets, std::size_t indices);
  void add(const double* normal, double offset, std::span<const int> at_max,
           std::span<const int> at_min, std::span<const int> free, std::span<const int> vertices);
  // Building in one go: room for `facets` facets and `indices` list entries in all, to be filled
  // in place. starts[k] = {at_max, at_min, free, vertices, end} as positions in `indices`.
  struct Storage {
    double* normals;
    double* offsets;
    std::array<int, 5>* starts;
    int* indices;
  };
  Storage allocate(int dimension, std::size_t facets, std::size_t indices);

 private:
  int dimension_ = 3;
  std::vector<double> normals_;  // dimension per facet
  std::vector<double> offsets_;
  std::vector<int> indices_;  // every facet's at_max, at_min, free, vertices, concatenated
  std::vector<std::array<int, 5>> starts_;  // per facet: at_max, at_min, free, vertices, end
};

// The exact attainable set Z = { sum_i T_i col_i : min_i <= T_i <= max_i } of a layout minus a
// failure subset, a zonotope built from its generators (parallel columns merged; every decision
// exact). Lengths are in N·m (torque), N (force) or scaled N·m (wrench).
struct AttainableSet {
  Space space = Space::kTorque;
  int ambient_dimension = 3;
  int dimension = 0;   // affine dimension: the rank of the live columns
  int generators = 0;  // distinct column directions after merging
  std::vector<int> failed;
  std::vector<int> stuck_on;   // increasing
  double force_scale_m = 1.0;  // wrench only
  // 3-D: ambient_dimension x V. For dimension 2 the polygon in order, 1 the two ends, 0 the point.
  Eigen::MatrixXd vertices;
  FacetList facets;      // only when dimension == ambient_dimension
  double volume = 0.0;   // ambient-dimensional volume; 0 when flat
  double measure = 0.0;  // dimension-dimensional measure: volume, area, length (0 for a point)
  bool origin_interior = false;
  double inscribed_radius = 0.0;  // largest ball about the origin inside Z; 0 unless interior
  std::optional<double> sphere_radius;
  std::optional<bool> sphere_covered;  // exact: sphere_radius <= inscribed radius
};

// How many vertices the set has: the listed ones in 3-D; in 6-D (where vertices are not listed)
// 2 sum_{i<6} C(m - 1, i) for m generators in general position, recognised by its facet count
// 2 C(m, 5) (every 5 generators span their own hyperplane); empty for a non-generic 6-D set.
std::optional<long long> vertex_count(const AttainableSet& set);

// Throws InputError for a space the layout lacks, a non-finite or non-positive force scale, or a
// failed index out of range.
AttainableSet attainable_set(const Layout& layout, const AttainableSetOptions& options = {});

}  // namespace thrustspace::geom
