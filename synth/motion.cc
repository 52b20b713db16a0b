#include "synth/motion.h"

#include <algorithm>
#include <cmath>

#include "synth/bvh.h"

namespace qmocap::synth {

double InterpolatePchip(const std::vector<double>& times,
                        const std::vector<double>& values, double t) {
  const std::size_t n = times.size();
  if (n == 0) return 0.0;
  if (n == 1 || t <= times.front()) return values.front();
  if (t >= times.back()) return values.back();
  const std::size_t i =
      std::upper_bound(times.begin(), times.end(), t) - times.begin() - 1;
  auto slope = [&](std::size_t k) {  // secant k -> k+1
    return (values[k + 1] - values[k]) / (times[k + 1] - times[k]);
  };
  // Fritsch-Carlson tangents: zero at extrema, weighted harmonic mean inside.
  auto tangent = [&](std::size_t k) {
    if (k == 0) return n > 2 && slope(0) * slope(1) <= 0.0 ? 0.0 : slope(0);
    if (k == n - 1) {
      return n > 2 && slope(n - 2) * slope(n - 3) <= 0.0 ? 0.0 : slope(n - 2);
    }
    const double d0 = slope(k - 1), d1 = slope(k);
    if (d0 * d1 <= 0.0) return 0.0;
    const double h0 = times[k] - times[k - 1], h1 = times[k + 1] - times[k];
    const double w0 = 2.0 * h1 + h0, w1 = h1 + 2.0 * h0;
    return (w0 + w1) / (w0 / d0 + w1 / d1);
  };
  const double h = times[i + 1] - times[i];
  const double s = (t - times[i]) / h;
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s,
               h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  return h00 * values[i] + h10 * h * tangent(i) + h01 * values[i + 1] +
         h11 * h * tangent(i + 1);
}

MotionSource::MotionSource(const Scene& scene, int frames)
    : scene_(&scene), fps_(scene.fps) {
  if (scene.motion.type == MotionType::kBvh) {
    const BvhClip clip = BvhClip::Load(scene.motion.bvh.file);
    RetargetedClip r = RetargetClip(clip, scene.motion.bvh, scene.model,
                                    scene.motion.scripted.initial, scene.fps,
                                    frames + 1, scene.file);
    table_ = std::move(r.poses);
    report_ = r.report;
  }
}

Pose MotionSource::At(double time_s) const {
  const Model& model = scene_->model;
  const ScriptedMotion& script = scene_->motion.scripted;
  Pose pose = script.initial;
  if (!table_.empty()) {
    const double f =
        std::clamp(time_s * fps_, 0.0, static_cast<double>(table_.size() - 1));
    const auto i = static_cast<std::size_t>(std::floor(f));
    const std::size_t j = std::min(i + 1, table_.size() - 1);
    const double w = f - static_cast<double>(i);
    pose = (1.0 - w) * table_[i] + w * table_[j];
  } else {
    for (int d = 0; d < kNumDofs; ++d) {
      const DofScript& s = script.dofs[d];
      double v = s.key_times_s.empty()
                     ? script.initial[d]
                     : InterpolatePchip(s.key_times_s, s.key_values, time_s);
      for (const Sinusoid& sin : s.sines) {
        v += sin.amplitude *
             std::sin(2.0 * M_PI * time_s / sin.period_s + sin.phase);
      }
      pose[d] = v;
    }
  }
  for (int d = 0; d < kNumDofs; ++d) {
    if (model.fixed[d]) pose[d] = script.initial[d];
  }
  return model.Clamp(pose);
}

}  // namespace qmocap::synth
