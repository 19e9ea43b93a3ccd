#pragma once

#include <cstdint>

namespace odori::session {

/// A small deterministic generator (SplitMix64) with an unbiased bounded draw. The standard
/// library's distributions differ between implementations; sessions must replay bit for bit
/// from their seed anywhere, so odori draws its own numbers.
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}

  std::uint64_t Next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }

  /// Uniform in [0, n). Precondition: n > 0.
  std::uint64_t Below(std::uint64_t n) {
    // Rejection of the short last bucket keeps every value equally likely.
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    std::uint64_t x = Next();
    while (x >= limit) x = Next();
    return x % n;
  }

  /// The whole state: two generators with equal states draw the same numbers.
  [[nodiscard]] std::uint64_t state() const { return state_; }

  /// Uniform in [0, 1), 53 bits.
  double Unit() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

}  // namespace odori::session
