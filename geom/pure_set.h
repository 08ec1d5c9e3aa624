#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "geom/layout.h"

namespace thrustspace::geom {

// Pure-torque and pure-force capability of a geometric layout: the torques reachable with zero
// net force, T0 = { tau : (0, tau) in W }, and the forces reachable with zero torque,
// F0 = { f : (f, 0) in W }, W the exact 6-D wrench zonotope minus the failed thrusters. Each is the
// slice of W by a 3-D coordinate subspace, cut exactly from W's facets: every facet
// n_f . f + n_t . tau <= h of W gives the half-space n_t . tau <= h of T0 (n_f . f <= h of F0).
// Every decision and the volume are exact (rational arithmetic); the doubles are the exact values
// rounded once.
enum class PureKind { kTorque, kForce };
const char* pure_kind_name(PureKind kind);  // "torque", "force"
// Parses "torque" or "force"; throws InputError naming `source`.
PureKind parse_pure_kind(const std::string& text, const std::string& source);

// How the slice is computed; both exact. kFacets cuts it from W's facets (W must be
// full-dimensional); kProjection builds it as the image of the zero-force commands by exact LPs,
// one per facet and vertex found (any W). kAuto: facets when W has rank 6, else projection.
enum class PureMethod { kAuto, kFacets, kProjection };

struct PureSetOptions {
  PureKind kind = PureKind::kTorque;
  std::vector<int> failed = {};                        // thruster indices that produce no thrust
  std::optional<double> sphere_radius = std::nullopt;  // [N·m or N] required sphere to test, > 0
  PureMethod method = PureMethod::kAuto;
  // Thruster indices stuck open at max_thrust_N (not in `failed`): W is the others' zonotope
  // shifted by their wrench, so the slice is of the shifted set (what is reachable with zero net
  // force, the stuck jets firing).
  std::vector<int> stuck_on = {};
};

// What the slice is.
enum class PureStatus {
  kFull,   // a 3-D polytope (volume > 0)
  kFlat,   // not empty, but of dimension < 3 (volume 0)
  kEmpty,  // no command gives zero force (zero torque): e.g. every thruster at min > 0
};
const char* pure_status_name(PureStatus status);  // "full", "flat", "empty"

struct PureSet {
  PureKind kind = PureKind::kTorque;
  std::vector<int> failed;    // sorted
  std::vector<int> stuck_on;  // sorted
  PureStatus status = PureStatus::kFull;
  int wrench_rank = 0;  // rank of the live wrench columns (6 for a full-rank layout)
  PureMethod method = PureMethod::kFacets;  // the one used (never kAuto)
  int wrench_facets = 0;                    // kFacets: facets of W the slice was cut from
  int dimension = -1;  // affine dimension of the slice: 3 full, 0 to 2 flat, -1 empty
  // kFull: the vertices; kFlat: the point, the segment's two ends or the polygon in order.
  Eigen::MatrixXd vertices;  // 3 x V [N·m or N]
  double measure = 0.0;      // volume, area (polygon) or length (segment)
  Eigen::Vector3d plane_normal = Eigen::Vector3d::Zero();  // a polygon's unit normal
  // kFull only:
  std::vector<std::array<int, 3>> triangles;  // the boundary, counter-clockwise seen from outside
  int facets = 0;                             // the slice's facets (non-redundant half-spaces)
  std::vector<std::vector<int>> facet_polygons;  // per facet: its vertices, counter-clockwise
                                                 // seen from outside
  Eigen::MatrixXd facet_normals;                 // 3 x facets, unit outward
  Eigen::VectorXd facet_offsets;                 // signed distances of the facet planes from 0
  double volume = 0.0;                           // [(N·m)^3 or N^3], exact then rounded
  bool origin_interior = false;
  double inscribed_radius = 0.0;  // largest ball about 0 inside the slice; 0 unless interior
  std::optional<double> sphere_radius;
  std::optional<bool> sphere_covered;  // exact: sphere_radius <= inscribed radius
};

const char* pure_method_name(PureMethod method);  // "facets of W", "projection"

// Throws InputError when the layout has no force directions (a torque-only layout), for a failed
// index out of range, a sphere radius that is not finite and > 0, or kFacets on a flat W.
PureSet pure_set(const Layout& layout, const PureSetOptions& options = {});

// What the pseudo-inverse allocator reaches with a pure demand (0, x) (zero force, torque x; or
// the force case): { x : min_i <= (B+ (0, x))_i <= max_i }, B+ = B^T (B B^T)^-1 of the live wrench
// columns, exact (B+ in rationals). A subset of the pure set. kFlat with dimension -1 when it has
// no interior (e.g. one-sided thrusters, whose pseudo-inverse commands go negative). Throws
// InputError when the live wrench columns have rank below 6 (then pinv misses pure demands
// outside its range). With stuck-on jets, pinv is given (0, x) minus their wrench on the others:
// the bounds of each row shift by (B+ s)_i.
PureSet pinv_pure_set(const Layout& layout, const PureSetOptions& options);

// Coupling: for each unit direction d (of torque for PureKind::kTorque, of force for kForce) and
// the magnitude `magnitude`, the least parasitic force (torque) any allocator must accept to
// produce magnitude x d: min |f| over { f : (f, magnitude d) in W } (Euclidean). 0 where the pure
// set reaches magnitude x d; +inf where no command produces it at all; NaN where that set is flat
// (magnitude x d on the boundary of what is reachable: not computed). The set is cut exactly from
// W's facets (rank 6 needed: InputError otherwise, as for a torque-only layout); the distance is
// then computed in double from its exact vertices.
// `stuck_on`: jets held at max_thrust_N, as in PureSetOptions.
std::vector<double> least_parasitic(const Layout& layout, PureKind kind,
                                    const std::vector<int>& failed, double magnitude,
                                    const std::vector<Eigen::Vector3d>& directions,
                                    const std::vector<int>& stuck_on = {});

// The pure set under every failure subset of at most `max_failures` thrusters (all 2^n when
// unset; at most geom::kMaxAuditThrusters thrusters), at the layout's thrust and at unit common
// max thrust (geom::unit_thrust_layout) for the sizing: the required thrust is the sphere over
// the smallest unit radius after any `tolerate` failures (slices scale with the common thrust).
struct PureAuditOptions {
  PureKind kind = PureKind::kTorque;
  std::optional<int> max_failures;
  int tolerate = 0;
  std::optional<double> sphere_radius;
  PureMethod method = PureMethod::kAuto;
  std::function<void(uint64_t done, uint64_t total)> on_progress;
  std::function<void(uint64_t mask, const PureSet& set)> on_subset;  // in audit_subsets order
  // A part: only the subsets [first, last) of audit_subsets(n, max_failures); the result is then
  // the part's, and merge_pure_audits of the parts in order is the whole's.
  std::optional<std::pair<uint64_t, uint64_t>> subset_range;
};

struct PureFailureRow {
  int failures = 0;
  uint64_t subsets = 0;
  uint64_t full = 0, flat = 0, empty = 0;  // by PureStatus
  uint64_t covered = 0;                    // with a sphere: subsets whose slice covers it
  double worst_radius = HUGE_VAL;          // the smallest inscribed radius, and its subset
  uint64_t worst_radius_mask = 0;
  double worst_volume = HUGE_VAL;  // the smallest volume, and its subset
  uint64_t worst_volume_mask = 0;
};

struct PureAudit {
  PureKind kind = PureKind::kTorque;
  std::vector<PureFailureRow> rows;  // by number of failures, 0 first
  int tolerate = 0;
  std::optional<double> sphere_radius;
  // After any `tolerate` failures or fewer: the smallest radius (and subset), whether every
  // slice covers the sphere, and the common max thrust that would (+inf: none; the unit radius is
  // 0 for some subset).
  double worst_radius = HUGE_VAL;
  uint64_t worst_mask = 0;
  std::optional<bool> sphere_covered;
  std::optional<double> required_thrust_N;
  double worst_unit_radius = HUGE_VAL;  // with a sphere: the sizing's (unit common max thrust)
};

// Throws InputError as pure_set does, for more than kMaxAuditThrusters thrusters, or a tolerance
// beyond max_failures.
PureAudit pure_audit(const Layout& layout, const PureAuditOptions& options);

// The whole audit from its parts in subset order: counts summed, the first least radius and
// volume per size kept, coverage and sizing recomputed. InputError for parts of other audits.
PureAudit merge_pure_audits(const std::vector<PureAudit>& parts);

}  // namespace thrustspace::geom
