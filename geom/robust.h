#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "geom/effectiveness.h"
#include "geom/layout.h"

namespace thrustspace::geom {

// What a layout guarantees when it is not built as drawn (layout `uncertainty`, Thruster::errors):
// the realisations of a layout are every vehicle whose thruster i pushes along a direction within
// direction_error_deg of u_T_B, from a point within the box of half-width position_error_m about
// r_TB_B_m, with bounds scaled by (1 + e), |e| <= thrust_error_fraction, and whose centre of mass
// is in center_of_mass_box_m about center_of_mass_m (or about a point of center_of_mass_path_m).
// A matrix-form thruster (no position) has its torque column within the cone about the drawn one
// (length kept) and its force_direction within the cone about the drawn one, independently; its
// torque column moves with the centre of mass by -dc x force_direction.
// Torque and force spaces (the wrench space is not handled here).

// One built vehicle. Entries for every thruster in layout order (failed ones included).
struct Realisation {
  std::vector<Eigen::Vector3d> directions;   // unit force directions (the drawn one in matrix form)
  std::vector<Eigen::Vector3d> positions_m;  // [m] geometric thrusters; zero for matrix form
  std::vector<Eigen::Vector3d> torque_axes;  // matrix form: unit torque column; zero otherwise
  std::vector<double> thrust_scale;          // 1 + e
  Eigen::Vector3d center_of_mass_m = Eigen::Vector3d::Zero();
  std::optional<double> time_s;  // the path time of the centre of mass, with a path
};

// The layout as drawn: u_T_B, r_TB_B_m, scale 1, center_of_mass_m (with a path, its first point).
Realisation drawn_realisation(const Layout& layout);

// The realisation as a layout with no uncertainty: directions, positions and the centre of mass
// replaced, thrust bounds scaled; a matrix-form arm moves with the centre of mass, b - dc x u.
Layout realised_layout(const Layout& layout, const Realisation& realisation);

// "" when `realisation` is admissible for the layout (within a relative 1e-9, for rounding),
// otherwise what is not (e.g. "thrusters[3] direction 2.1 deg from u_T_B, cone 2 deg").
std::string admissibility(const Layout& layout, const Realisation& realisation);

// The centre of mass on the path at time t (clamped to the path's ends); center_of_mass_m
// without a path.
Eigen::Vector3d center_of_mass_at(const Layout& layout, double t_s);

// --- the certified guarantee ---------------------------------------------------------------

enum class RobustVerdict { kGuaranteed, kViolated, kUndecided };
const char* robust_verdict_name(RobustVerdict verdict);  // "guaranteed", "violated", "undecided"

struct RobustOptions {
  Space space = Space::kTorque;         // kTorque or kForce
  std::vector<int> failed;              // thruster indices off
  std::optional<double> sphere_radius;  // [N·m or N] > 0: the sphere to decide
  double relative_gap = 0.01;           // refine until (upper - lower) <= it * upper
  long long max_cells = 1'000'000;      // cap on spherical cells, over all refinement
  int max_regions = 512;                // cap on centre-of-mass regions
  // Stop refining once the sphere's verdict is decided (lower >= R or witness < R), gap or not:
  // what a yes/no question such as a margin's bisection needs.
  bool stop_when_decided = false;
};

// The largest origin-centred ball inside the attainable set of every admissible realisation,
// bracketed. `guaranteed_lower` is proven: at every unit direction u, each live thruster's term of
// the support function h(u) = sum_i max(min_i u.g_i, max_i u.g_i) is bounded below over all its
// admissible columns g_i (cone, box, thrust scale and the centre-of-mass region, interval bounds),
// and the minimum of the summed bound over the unit sphere is found by branch and bound on
// cube-sphere cells whose bound over a whole cell is rigorous (every point of a cell lies within
// its angular radius of the centre, |u.g - u_c.g| <= 2 sin(rho/2) |g|); a relative 1e-12 is
// given away for rounding. `witness_upper` is the exact inscribed radius (the exact attainable
// set) of `witness`, an admissible realisation built against the bound's worst direction.
struct RobustBracket {
  double guaranteed_lower = 0.0;
  double witness_upper = 0.0;
  Realisation witness;
  Eigen::Vector3d worst_direction = Eigen::Vector3d::UnitX();  // where the witness is weakest
  double relative_gap = 0.0;             // (upper - lower) / upper; 0 when both are 0
  bool converged = false;                // relative_gap <= the asked gap
  bool exact = false;                    // no uncertainty: both are the drawn layout's exact radius
  long long cells = 0;                   // spherical cells evaluated
  int regions = 0;                       // centre-of-mass regions the box or path was cut into
  std::optional<RobustVerdict> verdict;  // with a sphere: lower >= R, upper < R, or neither
};

// Throws InputError for a space other than torque or force, one the layout lacks, or a failed
// index out of range.
RobustBracket certified_radius(const Layout& layout, const RobustOptions& options = {});

// One bracket per failure subset of at most `max_failures` thrusters (as in `audit`, with
// `options.failed` always off), in the audit's order: by size, then lexicographic.
struct RobustSubset {
  std::vector<int> failed;
  RobustBracket bracket;
};
// `range`: only the subsets [first, last) of that order (a part of the audit: shards, MPI pieces,
// checkpoints); certified_subset_count gives their number.
std::vector<RobustSubset> certified_radius_by_subset(
    const Layout& layout, const RobustOptions& options, int max_failures, int threads = 0,
    const std::function<void(std::size_t, std::size_t)>& progress = {},
    std::optional<std::pair<std::size_t, std::size_t>> range = std::nullopt);
std::size_t certified_subset_count(const Layout& layout, const RobustOptions& options,
                                   int max_failures);

// --- tolerance margins ---------------------------------------------------------------------

// One uncertainty, applied to every thruster alike with the others zero.
enum class MarginParameter { kDirectionError, kThrustError, kCenterOfMassOffset };
// "direction_error_deg", "thrust_error_fraction", "center_of_mass_offset_m" (the half-width of a
// cube about the centre of mass).
const char* margin_parameter_name(MarginParameter parameter);

// The layout with every uncertainty zero but `parameter`, at `value` for every thruster.
Layout with_uniform_error(const Layout& layout, MarginParameter parameter, double value);

// The largest value of one uncertainty for which the sphere stays guaranteed after any `failures`
// thrusters off, as a bracket: `tolerated` is proven (certified at that value for every subset,
// hence for every smaller value, the realisation sets being nested); `not_tolerated` is the
// smallest value found where some subset is not certified (a witness below the sphere when
// `violation_proven`), unset when even the search cap `cap` is tolerated.
struct Margin {
  MarginParameter parameter = MarginParameter::kDirectionError;
  int failures = 0;                     // any subset of at most this many
  bool covered_as_drawn = true;         // every such subset covers the sphere without error
  double tolerated = 0.0;               // proven
  std::optional<double> not_tolerated;  // smallest value not certified
  bool violation_proven = false;
  double cap = 0.0;                  // largest value searched
  std::vector<int> limiting_failed;  // the subset that sets not_tolerated
  std::string not_applicable;        // why the parameter has no margin here, or ""
};

struct MarginOptions {
  Space space = Space::kTorque;
  double sphere_radius = 0.0;  // > 0
  int max_failures = 0;
  std::vector<int> failed;  // always off
  std::vector<MarginParameter> parameters = {MarginParameter::kDirectionError,
                                             MarginParameter::kThrustError,
                                             MarginParameter::kCenterOfMassOffset};
  double relative_precision = 2e-3;  // bisection until not_tolerated - tolerated <= it * value
  int threads = 0;
  std::function<void(std::size_t, std::size_t)> progress;
};

// One Margin per parameter and failure count 0..max_failures (parameter-major).
std::vector<Margin> tolerance_margins(const Layout& layout, const MarginOptions& options);

// --- Monte Carlo dispersions ---------------------------------------------------------------

enum class ThrustErrorDistribution {
  kUniform,
  kGaussian
};  // Gaussian: sigma = e_max / 3, cut at e_max
// Parses "uniform" or "gaussian"; throws InputError naming `source`.
ThrustErrorDistribution parse_thrust_error_distribution(const std::string& text,
                                                        const std::string& source);
const char* thrust_error_distribution_name(ThrustErrorDistribution distribution);

// Realisation `index` of the seeded stream: each direction uniform in its cone (uniform on the
// spherical cap), each position uniform in its box, each thrust error by `distribution`, the
// centre of mass uniform in its box about the drawn one or about the path at a time uniform over
// the path. The same (seed, index) gives the same realisation on every machine and thread count.
Realisation sample_realisation(const Layout& layout, uint64_t seed, uint64_t index,
                               ThrustErrorDistribution distribution);

struct MonteCarloOptions {
  Space space = Space::kTorque;
  std::vector<int> failed;
  long long samples = 1000;  // >= 1
  uint64_t seed = 1;
  // The samples are realisations first_sample .. first_sample + samples - 1 of the seeded stream
  // (a part of a larger run: shards, MPI pieces; merge_monte_carlo joins the parts).
  uint64_t first_sample = 0;
  ThrustErrorDistribution distribution = ThrustErrorDistribution::kUniform;
  std::optional<double> sphere_radius;
  int threads = 0;
  std::function<void(std::size_t, std::size_t)> progress;
};

struct MonteCarloResult {
  uint64_t first_sample = 0;             // the stream index of inscribed_radius[0]
  std::vector<double> inscribed_radius;  // per sample, exact (the exact attainable set)
  std::vector<double> volume;
  std::vector<char> sample_covered;  // per sample: covers the sphere (exact predicate)
  long long covered = 0;             // samples covering the sphere
  long long worst_index = 0;         // stream index of the smallest radius (first of equals)
  bool worst_covered = false;        // the worst sample covers the sphere (exact predicate)
  Realisation worst;
};

MonteCarloResult monte_carlo(const Layout& layout, const MonteCarloOptions& options);

// Consecutive parts of one run (in stream order) as one result, the same as the whole run's;
// `worst` is drawn again from (seed, worst_index). Throws std::invalid_argument when the parts do
// not join up.
MonteCarloResult merge_monte_carlo(const Layout& layout, const std::vector<MonteCarloResult>& parts,
                                   uint64_t seed, ThrustErrorDistribution distribution);

// The two-sided Clopper-Pearson interval for a binomial proportion at `confidence`: an estimate's
// confidence interval (not a bound the truth cannot leave).
std::pair<double, double> clopper_pearson(long long successes, long long trials,
                                          double confidence = 0.95);

}  // namespace thrustspace::geom
