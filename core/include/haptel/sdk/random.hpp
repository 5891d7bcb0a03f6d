// haptel plug-in SDK: seeded, platform-independent random numbers (header-only).
//
// Same config + same seed must give byte-identical runs on any machine. The standard library's engines
// are specified, but its distributions (std::normal_distribution, std::uniform_real_distribution) are
// not, bit for bit, across standard libraries; so this header writes out the whole chain: xoshiro256**
// (Blackman & Vigna), doubles from its top 53 bits, Gaussians by Box–Muller. The runtime's own random
// draws (the contact benchmark's episode plans) and the Bullet backend's sensor noise come from here too.
//
//   haptel::sdk::Xoshiro256ss noise(host.seed() ^ 0x51);  // one stream per noise source
//   const double q_measured = q + noise.gaussian(sigma_q);
//
// The numbers a given seed draws are part of the SDK's contract: they never change, since recorded logs
// and benchmark figures depend on them.
#ifndef HAPTEL_SDK_RANDOM_HPP
#define HAPTEL_SDK_RANDOM_HPP

#include <array>
#include <cmath>
#include <cstdint>

namespace haptel::sdk {

// splitmix64 (Steele, Lea & Flood) of x: x + 0x9E3779B97F4A7C15, then its output mix. A bijection of the
// 64-bit words that scatters nearby inputs, for deriving seeds from a seed (one per stream, per episode).
constexpr uint64_t splitmix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// xoshiro256**: 256 bits of state, period 2^256 − 1. Not for cryptography.
class Xoshiro256ss {
 public:
  using State = std::array<uint64_t, 4>;

  // Seeded as its authors recommend: the state is the first four outputs of a splitmix64 generator
  // started at `seed`, i.e. splitmix64(seed + k · 0x9E3779B97F4A7C15) for k = 0..3.
  explicit Xoshiro256ss(uint64_t seed) {
    for (auto& word : s_) {
      word = splitmix64(seed);
      seed += 0x9E3779B97F4A7C15ull;
    }
  }
  // A state derived some other way. It must not be all zeros (the generator would draw zeros for ever).
  explicit Xoshiro256ss(const State& state) : s_(state) {}

  // The next 64 random bits.
  uint64_t next() {
    const uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Uniform in [0, 1): the top 53 bits of next(), every double a multiple of 2^-53.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  // Standard normal, by Box–Muller: each pair of uniforms gives two, the second kept for the next call.
  double gaussian() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 6.283185307179586 * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

  // Normal with standard deviation sigma; 0 (and no draw) for sigma <= 0, so a noise source switched off
  // leaves the stream where it was.
  double gaussian(double sigma) { return sigma > 0.0 ? sigma * gaussian() : 0.0; }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

  State s_{};
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace haptel::sdk

#endif  // HAPTEL_SDK_RANDOM_HPP
