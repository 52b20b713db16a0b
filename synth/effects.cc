#include "synth/effects.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

namespace qmocap::synth {

std::uint64_t MixSeed(std::uint64_t seed, std::uint64_t a, std::uint64_t b) {
  auto step = [](std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
  };
  return step(step(step(seed) ^ a) ^ b);
}

bool HasSensorEffects(const Effects& effects) {
  return effects.noise_sigma > 0.0 || effects.jpeg_quality > 0;
}

void ApplySensorEffects(const Effects& effects, std::uint64_t seed, int frame,
                        int width, int height, std::vector<std::uint8_t>* rgb) {
  if (effects.noise_sigma > 0.0) {
    // Standard normal deviates from a table indexed by a counter-based hash
    // of (seed, frame, sample): fast, and the same whichever thread runs it.
    static const std::vector<float> table = [] {
      std::vector<float> t(1 << 16);
      std::mt19937_64 rng(0x6e6f726d616cULL);
      std::normal_distribution<float> n(0.0f, 1.0f);
      for (float& x : t) x = n(rng);
      return t;
    }();
    const std::uint64_t base =
        MixSeed(seed, 0x6e6f697365ULL, static_cast<std::uint64_t>(frame));
    const float sigma = static_cast<float>(effects.noise_sigma);
    std::uint8_t* v = rgb->data();
    const std::size_t n = rgb->size();
    for (std::size_t i = 0; i < n; i += 3) {
      std::uint64_t h = base + 0x9e3779b97f4a7c15ULL * (i / 3 + 1);
      h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ULL;
      h = (h ^ (h >> 27)) * 0x94d049bb133111ebULL;
      h ^= h >> 31;
      for (std::size_t c = 0; c < 3 && i + c < n; ++c) {
        const float x = v[i + c] + sigma * table[(h >> (16 * c)) & 0xffff];
        v[i + c] =
            static_cast<std::uint8_t>(std::clamp(std::lround(x), 0L, 255L));
      }
    }
  }
  if (effects.jpeg_quality > 0) {
    cv::Mat img(height, width, CV_8UC3, rgb->data());
    cv::Mat bgr;
    cv::cvtColor(img, bgr, cv::COLOR_RGB2BGR);
    std::vector<std::uint8_t> jpeg;
    cv::imencode(".jpg", bgr, jpeg,
                 {cv::IMWRITE_JPEG_QUALITY, effects.jpeg_quality});
    const cv::Mat decoded = cv::imdecode(jpeg, cv::IMREAD_COLOR);
    cv::cvtColor(decoded, img, cv::COLOR_BGR2RGB);  // writes into *rgb
  }
}

}  // namespace qmocap::synth
