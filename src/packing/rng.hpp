#pragma once
/// A small deterministic random number generator (SplitMix64 seeding a
/// xoshiro256**). The standard library's distributions are implementation-
/// defined, so packings made from one seed would differ between standard
/// libraries; these bits and the double made from them do not.
#include <cstdint>

namespace linkfem {

class PackingRng {
 public:
  /// Seed the state from one 64-bit number with SplitMix64, as recommended by
  /// the xoshiro authors (never an all-zero state).
  explicit PackingRng(std::uint64_t seed) {
    for (auto& s : s_) s = splitmix64(seed);
  }

  /// Next 64 random bits (xoshiro256**).
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  /// Uniform double in [0, 1) from the top 53 bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t splitmix64(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::uint64_t s_[4];
};

}  // namespace linkfem
