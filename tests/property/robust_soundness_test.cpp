// Issue 21 "must show": on random layouts with random uncertainty, no Monte Carlo sample's exact
// radius is below the certified lower bound, and the witness is an admissible realisation whose
// exact radius is the upper bound. 200 layouts x 2,000 samples in the Release suite; a lighter
// variant under the sanitizers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "geom/attainable_set.h"
#include "geom/parallel.h"
#include "geom/robust.h"

namespace thrustspace::geom {
namespace {

#ifdef THRUSTSPACE_SANITIZED
constexpr int kLayouts = 20;
constexpr int kSamples = 200;
#else
constexpr int kLayouts = 200;
constexpr int kSamples = 2000;
#endif

Layout RandomUncertainLayout(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0), share(0.0, 1.0);
  std::uniform_int_distribution<int> count(6, 14);
  Layout layout;
  layout.name = layout.source = "random";
  const int n = count(rng);
  const bool two_sided = share(rng) < 0.2;
  for (int i = 0; i < n; ++i) {
    Thruster t;
    t.id = std::to_string(i + 1);
    t.r_TB_B_m = Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    Eigen::Vector3d d(unit(rng), unit(rng), unit(rng));
    if (d.norm() < 1e-3) d = Eigen::Vector3d::UnitZ();
    t.u_T_B = unit_direction(d);
    t.max_thrust_N = 0.5 + share(rng);
    t.min_thrust_N = two_sided ? -t.max_thrust_N : 0.0;
    t.errors.direction_error_deg = share(rng) < 0.8 ? 5.0 * share(rng) : 0.0;
    t.errors.thrust_error_fraction = share(rng) < 0.6 ? 0.1 * share(rng) : 0.0;
    t.errors.position_error_m = share(rng) < 0.5 ? 0.02 * share(rng) : 0.0;
    layout.thrusters.push_back(t);
  }
  if (share(rng) < 0.5) {
    layout.uncertainty.center_of_mass_box_m =
        Eigen::Vector3d(0.03 * share(rng), 0.03 * share(rng), 0.03 * share(rng));
  }
  if (share(rng) < 0.3) {
    layout.uncertainty.center_of_mass_path_m = {
        {0.0, Eigen::Vector3d::Zero()},
        {100.0, Eigen::Vector3d(0.05 * unit(rng), 0.05 * unit(rng), 0.05 * unit(rng))},
        {250.0, Eigen::Vector3d(0.05 * unit(rng), 0.05 * unit(rng), 0.05 * unit(rng))}};
  }
  return layout;
}

TEST(RobustSoundness, NoSampleBeatsTheCertifiedBoundAndTheWitnessIsAdmissible) {
  std::mt19937_64 rng(2021);
  std::vector<Layout> layouts;
  for (int l = 0; l < kLayouts; ++l) layouts.push_back(RandomUncertainLayout(rng));
  // Layouts in parallel (each call is independent); findings collected per layout.
  std::vector<std::string> failures(kLayouts);
  std::vector<char> converged(kLayouts, 0), interior(kLayouts, 0);
  parallel_for(layouts.size(), 0, [&](std::size_t l) {
    const Layout& layout = layouts[l];
    const Space space = l % 5 == 4 ? Space::kForce : Space::kTorque;
    RobustOptions o;
    o.space = space;
    o.max_cells = 200'000;  // soundness does not need the gap closed
    const RobustBracket b = certified_radius(layout, o);
    std::string& why = failures[l];
    const std::string admissible = admissibility(layout, b.witness);
    if (!admissible.empty()) why += "witness not admissible: " + admissible + "; ";
    AttainableSetOptions a;
    a.space = space;
    a.vertices = false;
    const double exact = attainable_set(realised_layout(layout, b.witness), a).inscribed_radius;
    if (std::abs(exact - b.witness_upper) > 1e-12 * std::max(1.0, b.witness_upper)) {
      why += "witness radius " + std::to_string(exact) + " is not the upper bound; ";
    }
    if (b.guaranteed_lower > b.witness_upper) why += "lower above upper; ";
    converged[l] = b.converged;
    interior[l] = b.witness_upper > 0.0;
    MonteCarloOptions mc;
    mc.space = space;
    mc.samples = kSamples;
    mc.seed = 1000 + l;
    mc.threads = 1;
    mc.distribution =
        l % 2 ? ThrustErrorDistribution::kGaussian : ThrustErrorDistribution::kUniform;
    const MonteCarloResult r = monte_carlo(layout, mc);
    const double worst = r.inscribed_radius[r.worst_index];
    if (worst < b.guaranteed_lower) {
      char text[160];
      std::snprintf(text, sizeof text, "sample %lld radius %.17g below the bound %.17g; ",
                    r.worst_index, worst, b.guaranteed_lower);
      why += text;
    }
    const std::string sample = admissibility(layout, r.worst);
    if (!sample.empty()) why += "sample not admissible: " + sample + "; ";
  });
  for (int l = 0; l < kLayouts; ++l) EXPECT_EQ(failures[l], "") << "layout " << l;
  const int closed = std::count(converged.begin(), converged.end(), 1);
  // The bracket closes to 1 % on most random layouts within the cap (not every one: a centre of
  // mass box or path crossing many kinks needs many regions).
  EXPECT_GE(closed, kLayouts * 7 / 10) << closed << " of " << kLayouts << " converged";
  EXPECT_GE(std::count(interior.begin(), interior.end(), 1), kLayouts / 4);
}

}  // namespace
}  // namespace thrustspace::geom
