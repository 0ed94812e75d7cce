#pragma once
// Seeds and uniform draws of a campaign, the same on every platform and standard library
// (std::uniform_*_distribution are implementation-defined, so they are not used).
//
// Run k of a campaign with seed s uses run_seed(s, k) = mix64(mix64(s) + k) with the top bit
// cleared (the scenario's seed is a signed 64-bit integer), where mix64 is SplitMix64's output
// function (Steele, Lea, Flood 2014: x + 0x9e3779b97f4a7c15, then two xor-shift-multiplies).
// The draws of run k come from a SplitMix64 stream started at run_seed(s, k).
#include <cstdint>

namespace hitch::hil::campaign {

constexpr std::uint64_t mix64(std::uint64_t x) noexcept {
  std::uint64_t z = x + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

constexpr std::uint64_t run_seed(std::uint64_t campaign_seed, std::uint64_t run_index) noexcept {
  return mix64(mix64(campaign_seed) + run_index) & 0x7fffffffffffffffULL;
}

class SplitMix64 {
 public:
  explicit constexpr SplitMix64(std::uint64_t seed) noexcept : state_(seed) {}

  constexpr std::uint64_t next() noexcept {
    const std::uint64_t out = mix64(state_);
    state_ += 0x9e3779b97f4a7c15ULL;
    return out;
  }
  // Uniform in [0, 1) with 53 random bits.
  constexpr double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  // Uniform integer in [0, n), n > 0 (the bias of a modulo on 64 bits is below 2^-40 here).
  constexpr std::uint64_t below(std::uint64_t n) noexcept { return next() % n; }

 private:
  std::uint64_t state_;
};

}  // namespace hitch::hil::campaign
