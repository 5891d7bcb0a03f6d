// haptel/sdk/random.hpp: splitmix64 and xoshiro256** against their authors' published outputs, and the
// exact sequences the two generators it replaced drew (the Bullet backend's noise, the contact benchmark's
// planner), so recorded logs and benchmark figures stay reproducible.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "haptel/sdk/random.hpp"

namespace haptel::sdk::testing {
namespace {

// The generator the Bullet backend and the contact benchmark's planner each carried before the SDK had
// one, written out again independently of the SDK: xoshiro256** with Box–Muller on top. The two differed
// only in how a seed became the state (below).
class ReferenceXoshiro {
 public:
  explicit ReferenceXoshiro(const uint64_t (&state)[4]) {
    for (int i = 0; i < 4; ++i) s_[i] = state[i];
  }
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
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double gaussian(double sigma) {
    if (!(sigma > 0.0)) return 0.0;
    if (has_spare_) {
      has_spare_ = false;
      return sigma * spare_;
    }
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 6.283185307179586 * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    const double g = r * std::cos(a);
    return sigma * g;
  }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4]{};
  bool has_spare_ = false;
  double spare_ = 0.0;
};

uint64_t reference_mix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// The backend's seeding: the splitmix64 stream from the seed (the state advances by the golden gamma).
ReferenceXoshiro backend_reference(uint64_t seed) {
  uint64_t state[4];
  for (int i = 0; i < 4; ++i) state[i] = reference_mix(seed + static_cast<uint64_t>(i) * 0x9E3779B97F4A7C15ull);
  return ReferenceXoshiro(state);
}

// The planner's seeding: each word the mix of the previous one.
ReferenceXoshiro planner_reference(uint64_t seed) {
  uint64_t state[4];
  for (auto& word : state) word = seed = reference_mix(seed);
  return ReferenceXoshiro(state);
}

TEST(SdkRandom, Splitmix64IsTheReferenceMix) {
  // A splitmix64 generator's first output from state 0 and from 1234567 (the authors' test vectors).
  EXPECT_EQ(splitmix64(0), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(splitmix64(1234567), 6457827717110365317ull);
  static_assert(splitmix64(0) == 0xE220A8397B1DCDAFull, "usable in constant expressions");
}

TEST(SdkRandom, Xoshiro256ssFromAStateIsTheReferenceGenerator) {
  // xoshiro256** from the state {1, 2, 3, 4}, as the authors' C code draws it.
  Xoshiro256ss g(Xoshiro256ss::State{1, 2, 3, 4});
  for (uint64_t want :
       {11520ull, 0ull, 1509978240ull, 1215971899390074240ull, 1216172134540287360ull, 607988272756665600ull})
    EXPECT_EQ(g.next(), want);
}

TEST(SdkRandom, SeedDrawsTheBulletBackendsNoiseBitForBit) {
  for (uint64_t seed : {0ull, 1ull, 1ull ^ 0x51ull, 1ull ^ 0xA3ull, 0xFFFFFFFFFFFFFFFFull, 0x123456789ABCDEFull}) {
    ReferenceXoshiro want = backend_reference(seed);
    Xoshiro256ss got(seed);
    for (int i = 0; i < 20000; ++i) {
      // Mixed as the backend draws: uniforms, Gaussian pairs split across calls, switched-off sources.
      const int kind = i % 7;
      if (kind == 0) {
        ASSERT_EQ(got.uniform(), want.uniform()) << "seed " << seed << " draw " << i;
      } else if (kind == 3) {
        ASSERT_EQ(got.gaussian(0.0), want.gaussian(0.0)) << "seed " << seed << " draw " << i;
      } else {
        ASSERT_EQ(got.gaussian(0.05), want.gaussian(0.05)) << "seed " << seed << " draw " << i;
      }
    }
  }
}

TEST(SdkRandom, ChainedStateDrawsThePlannersSequenceBitForBit) {
  for (uint64_t seed : {0ull, 1ull, 5ull, 0xC0A7AC7ull, 0xFFFFFFFFFFFFFFFFull}) {
    ReferenceXoshiro want = planner_reference(seed);
    Xoshiro256ss::State s{};
    uint64_t x = seed;
    for (auto& word : s) word = x = splitmix64(x);
    Xoshiro256ss got(s);
    for (int i = 0; i < 20000; ++i) ASSERT_EQ(got.next(), want.next()) << "seed " << seed << " draw " << i;
  }
}

}  // namespace
}  // namespace haptel::sdk::testing
