// Counter-based random streams for the particle filter.
//
// Every particle draws from its own stream, keyed by (seed, frame, layer,
// particle), so the draws do not depend on how particles are split between
// threads. A stream is a SplitMix64 sequence started at a hash of the key;
// SplitMix64 passes BigCrush and costs a few cycles per draw.
#ifndef QMOCAP_TRACKER_PF_RNG_H_
#define QMOCAP_TRACKER_PF_RNG_H_

#include <cmath>
#include <cstdint>
#include <numbers>

namespace qmocap::pf {

// One SplitMix64 finaliser step: a bijective 64-bit mix.
constexpr std::uint64_t Mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Hash of a key tuple into a stream start.
constexpr std::uint64_t StreamKey(std::uint64_t seed, std::uint64_t a,
                                  std::uint64_t b = 0, std::uint64_t c = 0) {
  std::uint64_t h = Mix64(seed + 0x9e3779b97f4a7c15ULL);
  h = Mix64(h ^ (a + 0x632be59bd9b4e019ULL));
  h = Mix64(h ^ (b + 0x8cb92ba72f3d8dd7ULL));
  h = Mix64(h ^ (c + 0xd6e8feb86659fd93ULL));
  return h;
}

class Stream {
 public:
  explicit Stream(std::uint64_t key) : state_(key) {}

  std::uint64_t Next() {
    state_ += 0x9e3779b97f4a7c15ULL;
    return Mix64(state_);
  }
  // Uniform in [0, 1), 53 bits.
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  // Standard normal (Box-Muller; the second value is cached).
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - Uniform();  // (0, 1]
    const double u2 = Uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double t = 2.0 * std::numbers::pi * u2;
    spare_ = r * std::sin(t);
    has_spare_ = true;
    return r * std::cos(t);
  }

 private:
  std::uint64_t state_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace qmocap::pf

#endif  // QMOCAP_TRACKER_PF_RNG_H_
