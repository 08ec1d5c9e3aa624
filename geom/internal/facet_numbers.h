#pragma once

// The doubles of a facet (unit normal, offset) from the truncated mantissas of its exact integers,
// shared by the GMP engine and the fixed-width fast path so that both give the same bits.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

namespace thrustspace::geom::internal {

// x 2^e as one correctly rounded operation (what std::ldexp gives, without the library call).
inline double scaled(double x, long e) {
  if (e >= -1022 && e <= 1023) {
    return x * std::bit_cast<double>(static_cast<uint64_t>(e + 1023) << 52);
  }
  return std::ldexp(x, static_cast<int>(std::clamp(e, -100000L, 100000L)));
}

// x = mantissa * 2^exponent with 0.5 <= |mantissa| < 1 truncated towards zero (mpz_get_d_2exp's
// convention); (0, 0) for zero.
struct Parts {
  double mantissa = 0.0;
  long exponent = 0;
};

// The unit vector along the integer vector given by its components' parts (any size, no
// overflow), and its length |n| = norm_mantissa 2^norm_exponent.
inline void unit_normal(const Parts* parts, int dimension, double* out, double& norm_mantissa,
                        long& norm_exponent) {
  long largest = 0;
  for (int k = 0; k < dimension; ++k) {
    if (parts[k].mantissa != 0.0 && parts[k].exponent > largest) largest = parts[k].exponent;
  }
  double squared = 0.0;
  for (int k = 0; k < dimension; ++k) {
    out[k] = scaled(parts[k].mantissa, parts[k].exponent - largest);
    squared += out[k] * out[k];
  }
  const double norm = std::sqrt(squared);
  for (int k = 0; k < dimension; ++k) out[k] /= norm;
  norm_mantissa = norm;
  norm_exponent = largest;
}

// support / (2 scale |n|) from the parts of support and scale and |n| as unit_normal gives it,
// without overflow; a few ulps from the exact quotient.
inline double facet_distance(Parts support, double norm_mantissa, long norm_exponent, Parts scale) {
  if (support.mantissa == 0.0) return 0.0;
  return scaled(support.mantissa / (2 * norm_mantissa * scale.mantissa),
                support.exponent - norm_exponent - scale.exponent);
}

}  // namespace thrustspace::geom::internal
