#pragma once

// Fixed-width two's-complement integers of N 64-bit limbs for the exact fast path of the 3-D
// attainable set: no allocation, no rounding. Callers bound every operand's bit length up front so
// that no result overflows its width (fast_attainable_set.cpp states each bound).
#include <gmp.h>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>

#include "geom/internal/facet_numbers.h"

namespace thrustspace::geom::internal {

__extension__ typedef __int128 Int128;
__extension__ typedef unsigned __int128 UInt128;

template <int N>
struct Wide {
  std::array<uint64_t, N> limb{};  // little-endian

  static Wide from(Int128 x) {
    Wide r;
    const uint64_t fill = x < 0 ? ~uint64_t{0} : 0;
    for (int k = 0; k < N; ++k) {
      r.limb[k] = k == 0   ? static_cast<uint64_t>(x)
                  : k == 1 ? static_cast<uint64_t>(x >> 64)
                           : fill;
    }
    return r;
  }
  bool negative() const { return (limb[N - 1] >> 63) != 0; }
  bool zero() const {
    uint64_t any = 0;
    for (uint64_t w : limb) any |= w;
    return any == 0;
  }
  int sign() const { return negative() ? -1 : zero() ? 0 : 1; }
};

// One limb of a carry chain: x + y + carry_in, carry out (adc on x86-64).
inline uint64_t add_carry(uint64_t x, uint64_t y, unsigned char& carry) {
#if defined(__x86_64__)
  unsigned long long out;
  carry = _addcarry_u64(carry, x, y, &out);
  return out;
#else
  const UInt128 s = static_cast<UInt128>(x) + y + carry;
  carry = static_cast<unsigned char>(s >> 64);
  return static_cast<uint64_t>(s);
#endif
}

inline uint64_t sub_borrow(uint64_t x, uint64_t y, unsigned char& borrow) {
#if defined(__x86_64__)
  unsigned long long out;
  borrow = _subborrow_u64(borrow, x, y, &out);
  return out;
#else
  const UInt128 d = static_cast<UInt128>(x) - y - borrow;
  borrow = static_cast<unsigned char>((d >> 64) & 1);
  return static_cast<uint64_t>(d);
#endif
}

template <int N>
inline void add_to(Wide<N>& a, const Wide<N>& b) {
  unsigned char carry = 0;
  for (int k = 0; k < N; ++k) a.limb[k] = add_carry(a.limb[k], b.limb[k], carry);
}

template <int N>
inline void sub_from(Wide<N>& a, const Wide<N>& b) {
  unsigned char borrow = 0;
  for (int k = 0; k < N; ++k) a.limb[k] = sub_borrow(a.limb[k], b.limb[k], borrow);
}

// (a ^ mask) - mask: a for mask 0, -a for mask ~0, without a branch.
template <int N>
inline Wide<N> conditional_negated(const Wide<N>& a, uint64_t mask) {
  Wide<N> r;
  unsigned char carry = static_cast<unsigned char>(mask & 1);
  for (int k = 0; k < N; ++k) r.limb[k] = add_carry(a.limb[k] ^ mask, 0, carry);
  return r;
}

template <int N>
inline uint64_t sign_mask(const Wide<N>& a) {
  return static_cast<uint64_t>(-static_cast<int64_t>(a.limb[N - 1] >> 63));
}

template <int N>
inline Wide<N> negated(const Wide<N>& a) {
  return conditional_negated(a, ~uint64_t{0});
}

template <int N>
inline Wide<N> operator+(Wide<N> a, const Wide<N>& b) {
  add_to(a, b);
  return a;
}
template <int N>
inline Wide<N> operator-(Wide<N> a, const Wide<N>& b) {
  sub_from(a, b);
  return a;
}

// Sign-extends (M >= N) or keeps the low M limbs (M < N; the caller knows the value fits).
template <int M, int N>
inline Wide<M> resize(const Wide<N>& a) {
  Wide<M> r;
  const uint64_t fill = sign_mask(a);
  for (int k = 0; k < M; ++k) r.limb[k] = k < N ? a.limb[k] : fill;
  return r;
}

// |a| as N unsigned limbs (the most negative value does not occur under the callers' bounds).
template <int N>
inline Wide<N> magnitude(const Wide<N>& a) {
  return conditional_negated(a, sign_mask(a));
}

// The signed product a * b in M limbs; M >= A + B or the caller knows the product fits. The
// unsigned product of the two's-complement limbs, less b 2^(64 A) when a < 0 and a 2^(64 B) when
// b < 0, is the signed product modulo 2^(64 (A + B)): no negation, no branch.
template <int M, int A, int B>
inline Wide<M> mul(const Wide<A>& a, const Wide<B>& b) {
  if constexpr (A == 1 && B == 1 && M == 2) {  // one signed 64 x 64 -> 128 multiply
    return Wide<2>::from(static_cast<Int128>(static_cast<int64_t>(a.limb[0])) *
                         static_cast<int64_t>(b.limb[0]));
  }
  constexpr int K = A + B < M ? A + B : M;  // limbs computed; the rest sign-extends
  Wide<M> r;
  for (int i = 0; i < A && i < K; ++i) {
    uint64_t carry = 0;
    for (int j = 0; j < B && i + j < K; ++j) {
      const UInt128 t = static_cast<UInt128>(a.limb[i]) * b.limb[j] + r.limb[i + j] + carry;
      r.limb[i + j] = static_cast<uint64_t>(t);
      carry = static_cast<uint64_t>(t >> 64);
    }
    if (i + B < K) r.limb[i + B] = carry;
  }
  const uint64_t ma = sign_mask(a), mb = sign_mask(b);
  unsigned char borrow = 0;
  for (int j = 0; A + j < K; ++j) {
    r.limb[A + j] = sub_borrow(r.limb[A + j], j < B ? b.limb[j] & ma : 0, borrow);
  }
  borrow = 0;
  for (int j = 0; B + j < K; ++j) {
    r.limb[B + j] = sub_borrow(r.limb[B + j], j < A ? a.limb[j] & mb : 0, borrow);
  }
  if constexpr (K < M) {
    const uint64_t fill = static_cast<uint64_t>(-static_cast<int64_t>(r.limb[K - 1] >> 63));
    for (int k = K; k < M; ++k) r.limb[k] = fill;
  }
  return r;
}

// a << bits for 0 <= bits < 64 * N (the caller knows the result fits).
template <int N>
inline Wide<N> shifted_left(const Wide<N>& a, int bits) {
  const bool neg = a.negative();
  const Wide<N> m = magnitude(a);
  Wide<N> r;
  const int words = bits / 64, rest = bits % 64;
  for (int k = N - 1; k >= words; --k) {
    uint64_t v = m.limb[k - words] << rest;
    if (rest != 0 && k - words - 1 >= 0) v |= m.limb[k - words - 1] >> (64 - rest);
    r.limb[k] = v;
  }
  return neg ? negated(r) : r;
}

// Exact halving of an even value.
template <int N>
inline Wide<N> halved(const Wide<N>& a) {
  Wide<N> r;
  for (int k = 0; k < N; ++k) {
    r.limb[k] =
        (a.limb[k] >> 1) | (k + 1 < N ? a.limb[k + 1] << 63 : (a.limb[k] & (uint64_t{1} << 63)));
  }
  return r;
}

// Bit length of a non-negative value (its magnitude limbs).
template <int N>
inline int unsigned_bit_length(const Wide<N>& m) {
  for (int k = N - 1; k >= 0; --k) {
    if (m.limb[k] != 0) return 64 * k + 64 - std::countl_zero(m.limb[k]);
  }
  return 0;
}

// Bit length of |a| (0 for zero), like mpz_sizeinbase(., 2) for non-zero values.
template <int N>
inline int bit_length(const Wide<N>& a) {
  return unsigned_bit_length(magnitude(a));
}

// The top 64 bits of |a| (bits length-1 .. length-64), and whether any lower bit is set.
template <int N>
inline uint64_t top_bits(const Wide<N>& m, int length, bool& sticky) {
  sticky = false;
  if (length <= 64) return m.limb[0];
  const int low = length - 64;  // index of the lowest bit taken
  const int word = low / 64, rest = low % 64;
  uint64_t t = m.limb[word] >> rest;
  if (rest != 0 && word + 1 < N) t |= m.limb[word + 1] << (64 - rest);
  for (int k = 0; k < word && !sticky; ++k) sticky = m.limb[k] != 0;
  if (!sticky && rest != 0) sticky = (m.limb[word] & ((uint64_t{1} << rest) - 1)) != 0;
  return t;
}

// Like mpz_get_d_2exp: a = d * 2^exponent with 0.5 <= |d| < 1, d truncated towards zero; (0, 0)
// for zero.
template <int N>
inline double get_d_2exp(const Wide<N>& a, long& exponent) {
  const Wide<N> m = magnitude(a);
  const int length = unsigned_bit_length(m);
  exponent = length;
  if (length == 0) return 0.0;
  bool sticky = false;
  uint64_t t = top_bits(m, length, sticky);
  if (length > 53) {
    t = length >= 64 ? t >> 11 : t >> (length - 53);
  }
  const int kept = length > 53 ? 53 : length;
  const double d = scaled(static_cast<double>(t), -kept);
  return a.negative() ? -d : d;
}

// The nearest double (ties to even) of a * 2^shift.
template <int N>
inline double to_double_nearest(const Wide<N>& a, int shift) {
  const Wide<N> m = magnitude(a);
  const int length = unsigned_bit_length(m);
  if (length == 0) return 0.0;
  bool sticky = false;
  uint64_t t = top_bits(m, length, sticky);
  long scale = shift;
  if (length > 64) {
    t |= sticky ? 1 : 0;  // 11 bits below the rounding position: decides ties correctly
    scale += length - 64;
  }
  const double d = scaled(static_cast<double>(t), scale);
  return a.negative() ? -d : d;
}

template <int N>
inline void to_mpz(mpz_t out, const Wide<N>& a) {
  const Wide<N> m = magnitude(a);
  mpz_import(out, N, -1, sizeof(uint64_t), 0, 0, m.limb.data());
  if (a.negative()) mpz_neg(out, out);
}

}  // namespace thrustspace::geom::internal
