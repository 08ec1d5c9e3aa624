// The fixed-width fast path of attainable_set against the GMP engine: the same result bit for bit
// wherever it applies, and it declines (leaving the GMP engine to answer) everything degenerate.
#include <gmp.h>
#include <gtest/gtest.h>
#include <mpfr.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <random>

#include "geom/attainable_set.h"
#include "geom/internal/wide_int.h"
#include "geom/polytope_check.h"
#include "tests/geom/layout_builders.h"

namespace thrustspace::geom {
namespace {

using internal::Wide;
using testing::GeometricThruster;
using testing::MatrixLayout;

// n thrusters with random torque columns: unit directions times a 0.1-0.5 m arm (the benchmark's
// layouts), each with probability `two_sided` a two-sided actuator with random bounds.
Layout RandomArms(std::mt19937& rng, int n, double two_sided = 0.0) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> arm(0.1, 0.5), unit(0.0, 1.0);
  Layout layout;
  layout.source = "random";
  for (int i = 0; i < n; ++i) {
    Thruster t;
    t.id = std::to_string(i + 1);
    t.torque_arm_m = arm(rng) * Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    t.max_thrust_N = 1.0;
    if (unit(rng) < two_sided) {
      t.min_thrust_N = -0.2 - unit(rng);
      t.max_thrust_N = 0.1 + unit(rng);
    }
    layout.thrusters.push_back(t);
  }
  return layout;
}

// Geometric thrusters 0.05-0.3 m out on each axis with random directions and thrusts, about an
// offset centre of mass.
Layout RandomGeometric(std::mt19937& rng, int n) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> side(0.05, 0.3), thrust(0.2, 2.0);
  std::bernoulli_distribution flip(0.5);
  const auto coordinate = [&] { return flip(rng) ? side(rng) : -side(rng); };
  Layout layout;
  layout.source = "random";
  layout.center_of_mass_m = Eigen::Vector3d(0.01, -0.02, 0.003);
  for (int i = 0; i < n; ++i) {
    layout.thrusters.push_back(GeometricThruster(
        std::to_string(i + 1), Eigen::Vector3d(coordinate(), coordinate(), coordinate()),
        Eigen::Vector3d(normal(rng), normal(rng), normal(rng)), thrust(rng)));
  }
  return layout;
}

void ExpectFastAndIdentical(const Layout& layout, const AttainableSetOptions& options = {}) {
  const FastPathCheck check = check_fast_attainable_set(layout, options);
  EXPECT_TRUE(check.taken);
  EXPECT_TRUE(check.identical) << check.difference;
}

void ExpectDeclined(const Layout& layout, const AttainableSetOptions& options = {}) {
  const FastPathCheck check = check_fast_attainable_set(layout, options);
  EXPECT_FALSE(check.taken);
  EXPECT_TRUE(check.identical) << check.difference;  // attainable_set still gives the GMP result
}

TEST(FastAttainableSet, BenchmarkLayoutsMatchTheGmpEngineBitForBit) {
  std::mt19937 rng(7);
  std::map<int, int> limbs;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 3 + trial % 38;
    const Layout layout = RandomArms(rng, n);
    AttainableSetOptions options;
    options.sphere_radius = 0.05 + 0.001 * (trial % 50);
    if (trial % 4 == 1 && n >= 5) options.failed = {0, n - 1};
    if (trial % 5 == 2) options.vertices = false;
    const FastPathCheck check = check_fast_attainable_set(layout, options);
    ASSERT_TRUE(check.taken) << "trial " << trial;
    ASSERT_TRUE(check.identical) << "trial " << trial << ": " << check.difference;
    ++limbs[check.limbs];
  }
  // Most columns fit 62-bit directions; those with a small component need the 2-limb ones.
  EXPECT_GT(limbs[12], 100);
  EXPECT_GT(limbs[22], 0);
}

TEST(FastAttainableSet, TwoSidedBoundsAndSpheresOnBothSidesOfTheRadius) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 100; ++trial) {
    const Layout layout = RandomArms(rng, 4 + trial % 20, 0.5);
    const AttainableSet set = attainable_set(layout);
    for (double factor : {0.5, 1.0, 1.5}) {
      AttainableSetOptions options;
      options.sphere_radius = set.inscribed_radius > 0 ? factor * set.inscribed_radius : 0.1;
      ExpectFastAndIdentical(layout, options);
    }
  }
}

TEST(FastAttainableSet, GeometricLayoutsInTorqueAndForceSpace) {
  std::mt19937 rng(5);
  std::map<std::pair<Space, int>, int> limbs;
  for (int trial = 0; trial < 120; ++trial) {
    const Layout layout = RandomGeometric(rng, 3 + trial % 16);
    for (Space space : {Space::kTorque, Space::kForce}) {
      AttainableSetOptions options;
      options.space = space;
      options.sphere_radius = 0.1;
      const FastPathCheck check = check_fast_attainable_set(layout, options);
      ASSERT_TRUE(check.identical) << "trial " << trial << ": " << check.difference;
      ++limbs[{space, check.limbs}];
    }
  }
  // Torque: r x u of two 53-bit doubles needs the 2-limb directions, and 53-bit thrust ranges the
  // wider sums; a direction with a tiny component now and then exceeds 124 bits and goes to the
  // GMP engine. Force: unit directions fit one limb.
  const Space torque = Space::kTorque, force = Space::kForce;
  const auto count = [&](Space space, int width) { return limbs[std::make_pair(space, width)]; };
  EXPECT_EQ(count(torque, 12), 0);
  EXPECT_GT(count(torque, 23) + count(torque, 24), 80);
  EXPECT_LT(count(torque, 0), 30);
  EXPECT_EQ(count(force, 0), 0);
  EXPECT_GT(count(force, 12), 90);
  for (const auto& [key, layouts] : limbs) {
    std::printf("%s limbs %d: %d layouts\n", space_name(key.first), key.second, layouts);
  }
}

TEST(FastAttainableSet, ZeroColumnsAreFreeOnEveryFacetAndFailedOnesAbsent) {
  const Layout layout = MatrixLayout(
      {{0.3, 0.1, -0.2}, {0, 0, 0}, {-0.1, 0.25, 0.05}, {0.05, -0.15, 0.3}, {0.2, 0.2, 0.2}});
  AttainableSetOptions options;
  options.failed = {4};
  ExpectFastAndIdentical(layout, options);
  const AttainableSet set = attainable_set(layout, options);
  EXPECT_EQ(set.generators, 3);
  for (const AttainableFacet& f : set.facets) {
    EXPECT_NE(std::find(f.free.begin(), f.free.end(), 1), f.free.end());
    for (auto list : {f.at_max, f.at_min, f.free}) {
      EXPECT_EQ(std::find(list.begin(), list.end(), 4), list.end());
    }
  }
}

TEST(FastAttainableSet, DegenerateLayoutsAreLeftToTheGmpEngine) {
  // Dyadic columns, so that the sums below are exact and the degeneracies real.
  const Eigen::Vector3d a(0.375, 0.125, -0.25), b(-0.125, 0.25, 0.0625), c(0.0625, -0.1875, 0.375);
  ExpectFastAndIdentical(MatrixLayout({a, b, c}));             // generic: taken
  ExpectDeclined(MatrixLayout({a, b, c, 2 * a}));              // parallel
  ExpectDeclined(MatrixLayout({a, b, c, -a}));                 // antiparallel
  ExpectDeclined(MatrixLayout({a, b, c, a}));                  // duplicated
  ExpectDeclined(MatrixLayout({a, b, c, a + b}));              // three in one plane
  ExpectDeclined(MatrixLayout({a, b, a + b, a - 2 * b}));      // rank 2
  ExpectDeclined(MatrixLayout({a, 2 * a, -a}));                // rank 1
  ExpectDeclined(MatrixLayout({a, b}));                        // fewer than three generators
  ExpectDeclined(MatrixLayout({a, b, c, {3e-30, 0.2, 0.1}}));  // beyond the fixed widths
  AttainableSetOptions wrench;
  wrench.space = Space::kWrench;
  std::mt19937 rng(3);
  ExpectDeclined(RandomGeometric(rng, 8), wrench);
}

TEST(FastAttainableSet, SixtyFourGeneratorsAtMost) {
  std::mt19937 rng(13);
  ExpectFastAndIdentical(RandomArms(rng, 64));
  const Layout layout = RandomArms(rng, 65);
  ExpectDeclined(layout);
  AttainableSetOptions options;
  options.vertices = false;
  ExpectDeclined(layout, options);
}

// Lattice layouts make every kind of degeneracy common: whichever path answers, the result is the
// GMP engine's.
TEST(FastAttainableSet, LatticeLayoutsGiveTheGmpResultEitherWay) {
  std::mt19937 rng(17);
  int taken = 0, declined = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Layout layout = testing::RandomLatticeLayout(rng, 3, 9, [](Thruster& t, auto& r) {
      std::uniform_int_distribution<int> pick(0, 3);
      t.max_thrust_N = 1.0 + pick(r);
      t.min_thrust_N = pick(r) == 0 ? -1.0 : 0.0;
    });
    AttainableSetOptions options;
    options.sphere_radius = 0.5;
    const FastPathCheck check = check_fast_attainable_set(layout, options);
    ASSERT_TRUE(check.identical) << "trial " << trial << ": " << check.difference;
    (check.taken ? taken : declined)++;
  }
  EXPECT_GT(taken, 20);
  EXPECT_GT(declined, 100);
}

// The fixed-width integers against GMP and MPFR on random values of every width used.
template <int N>
Wide<N> RandomWide(std::mt19937_64& rng, int bits) {
  Wide<N> x;
  for (int k = 0; k < N; ++k) {
    const int remaining = bits - 64 * k;
    x.limb[k] = remaining <= 0 ? 0 : remaining >= 64 ? rng() : rng() >> (64 - remaining);
  }
  return rng() % 2 ? internal::negated(x) : x;
}

template <int N>
void ToMpz(mpz_t out, const Wide<N>& x) {
  internal::to_mpz(out, x);
}

TEST(WideInt, ArithmeticAndConversionsMatchGmp) {
  std::mt19937_64 rng(1);
  mpz_t x, y, z, expected;
  mpz_inits(x, y, z, expected, nullptr);
  mpfr_t f;
  mpfr_init2(f, 53);
  for (int trial = 0; trial < 20000; ++trial) {
    const int bits_a = 1 + static_cast<int>(rng() % 190),
              bits_b = 1 + static_cast<int>(rng() % 190);
    const Wide<3> a = RandomWide<3>(rng, bits_a);
    const Wide<3> b = RandomWide<3>(rng, bits_b);
    ToMpz(x, a);
    ToMpz(y, b);
    // product, sum, difference
    mpz_mul(expected, x, y);
    ToMpz(z, internal::mul<6>(a, b));
    ASSERT_EQ(mpz_cmp(z, expected), 0) << "product, trial " << trial;
    const Wide<2> a2 = RandomWide<2>(rng, 1 + static_cast<int>(rng() % 126));
    const Wide<1> b1 = RandomWide<1>(rng, 1 + static_cast<int>(rng() % 62));
    ToMpz(x, a2);
    ToMpz(y, b1);
    mpz_mul(expected, x, y);
    ToMpz(z, internal::mul<5>(a2, b1));  // wider than the product: sign-extended
    ASSERT_EQ(mpz_cmp(z, expected), 0) << "2 x 1 limbs, trial " << trial;
    ToMpz(z, internal::mul<2>(b1, b1));
    mpz_mul(expected, y, y);
    ASSERT_EQ(mpz_cmp(z, expected), 0) << "1 x 1 limbs";
    ToMpz(x, a);
    ToMpz(y, b);
    mpz_add(expected, x, y);
    ToMpz(z, internal::resize<4>(a) + internal::resize<4>(b));
    ASSERT_EQ(mpz_cmp(z, expected), 0) << "sum";
    mpz_sub(expected, x, y);
    ToMpz(z, internal::resize<4>(a) - internal::resize<4>(b));
    ASSERT_EQ(mpz_cmp(z, expected), 0) << "difference";
    // shift, halving, sign, bit length
    const int shift = static_cast<int>(rng() % 60);
    mpz_mul_2exp(expected, x, shift);
    ToMpz(z, internal::shifted_left(internal::resize<5>(a), shift));
    ASSERT_EQ(mpz_cmp(z, expected), 0) << "shift";
    mpz_mul_2exp(expected, x, 1);
    ToMpz(z, internal::halved(internal::resize<4>(a) + internal::resize<4>(a)));
    ASSERT_EQ(mpz_cmp(z, x), 0) << "halving";
    ASSERT_EQ(a.sign(), mpz_sgn(x));
    if (mpz_sgn(x) != 0) {
      ASSERT_EQ(internal::bit_length(a), static_cast<int>(mpz_sizeinbase(x, 2)));
    }
    // mpz_get_d_2exp's truncation, and the nearest double (ties to even) of x 2^-100
    long e1 = 0, e2 = 0;
    const double d1 = mpz_get_d_2exp(&e1, x);
    const double d2 = internal::get_d_2exp(a, e2);
    ASSERT_EQ(d1, d2) << "mantissa, trial " << trial;
    ASSERT_EQ(e1, e2);
    mpfr_set_z(f, x, MPFR_RNDN);
    mpfr_div_2ui(f, f, 100, MPFR_RNDN);
    ASSERT_EQ(mpfr_get_d(f, MPFR_RNDN), internal::to_double_nearest(a, -100)) << "nearest";
  }
  // Ties to even past 64 bits: 2^70 + 2^17 (exactly halfway) rounds down, one more bit up.
  Wide<2> tie;
  tie.limb = {uint64_t{1} << 17, uint64_t{1} << 6};
  EXPECT_EQ(internal::to_double_nearest(tie, 0), std::ldexp(1.0, 70));
  tie.limb[0] |= 1;
  EXPECT_EQ(internal::to_double_nearest(tie, 0), std::ldexp(1.0, 70) + std::ldexp(1.0, 18));
  mpfr_clear(f);
  mpz_clears(x, y, z, expected, nullptr);
}

}  // namespace
}  // namespace thrustspace::geom
