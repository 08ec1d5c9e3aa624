#pragma once

// Small dynamic bitsets over thrusters or generator classes, hashable.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace thrustspace::geom::internal {

using Bits = std::vector<uint64_t>;

struct BitsHash {
  std::size_t operator()(const Bits& bits) const {
    std::size_t h = 1469598103934665603ull;
    for (uint64_t word : bits) h = (h ^ word) * 1099511628211ull;
    return h;
  }
};

inline Bits make_bits(int size) { return Bits((size + 63) / 64, 0); }

inline void set_bit(Bits& bits, int i, bool on = true) {
  const uint64_t mask = uint64_t{1} << (i % 64);
  if (on) {
    bits[i / 64] |= mask;
  } else {
    bits[i / 64] &= ~mask;
  }
}

inline int count(const Bits& bits) {
  int n = 0;
  for (uint64_t word : bits) n += __builtin_popcountll(word);
  return n;
}

inline bool is_subset(const Bits& small, const Bits& large) {
  for (std::size_t w = 0; w < small.size(); ++w) {
    if ((small[w] & ~large[w]) != 0) return false;
  }
  return true;
}

inline std::vector<int> members(const Bits& bits) {
  std::vector<int> out;
  for (std::size_t w = 0; w < bits.size(); ++w) {
    for (uint64_t word = bits[w]; word != 0; word &= word - 1) {
      out.push_back(static_cast<int>(w * 64 + __builtin_ctzll(word)));
    }
  }
  return out;
}

}  // namespace thrustspace::geom::internal
