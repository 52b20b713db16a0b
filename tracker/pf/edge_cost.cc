#include "tracker/pf/edge_cost.h"

#include <algorithm>
#include <cmath>

#include "tracker/model/error.h"

namespace qmocap::pf {

void EdgeCostOptions::Check(const std::string& source) const {
  if (!std::isfinite(sample_step_px) || sample_step_px < 0.5) {
    throw InputError(source, "edges.sample_step_px", "must be >= 0.5");
  }
  if (!std::isfinite(k_ch) || k_ch < 0.0) {
    throw InputError(source, "edges.k_ch", "must be finite and >= 0");
  }
  if (!std::isfinite(hidden_cost_px) || hidden_cost_px < 0.0) {
    throw InputError(source, "edges.hidden_cost_px", "must be finite and >= 0");
  }
  if (!std::isfinite(orientation_tolerance_deg) ||
      orientation_tolerance_deg < 0.0 || orientation_tolerance_deg > 90.0) {
    throw InputError(source, "edges.orientation_tolerance_deg",
                     "must be in [0, 90]");
  }
  if (!std::isfinite(orientation_mismatch_px) ||
      orientation_mismatch_px < 0.0) {
    throw InputError(source, "edges.orientation_mismatch_px",
                     "must be finite and >= 0");
  }
}

bool ClipToImage(Eigen::Vector2d* a, Eigen::Vector2d* b, int width,
                 int height) {
  // Liang-Barsky against [0, w-1] x [0, h-1].
  const Eigen::Vector2d d = *b - *a;
  double t0 = 0.0, t1 = 1.0;
  const double lo[2] = {0.0, 0.0};
  const double hi[2] = {width - 1.0, height - 1.0};
  for (int k = 0; k < 2; ++k) {
    const double p0 = (*a)[k];
    if (d[k] == 0.0) {
      if (p0 < lo[k] || p0 > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - p0) / d[k];
    double tb = (hi[k] - p0) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  const Eigen::Vector2d a0 = *a;
  *a = a0 + t0 * d;
  *b = a0 + t1 * d;
  return true;
}

EdgeCostResult EdgeCost(const ProjectedModel& projection,
                        const ImageFeatures& features,
                        const std::array<bool, kNumParts>& parts,
                        const EdgeCostOptions& options) {
  EdgeCostResult r;
  const cv::Mat& dt = features.dt;
  const int w = features.width, h = features.height;
  const bool oriented =
      options.orientation_tolerance_deg > 0.0 && !features.orientation.empty();
  const int tol = static_cast<int>(options.orientation_tolerance_deg + 0.5);
  const float mismatch = static_cast<float>(options.orientation_mismatch_px);
  double sum = 0.0;
  double outline = 0.0;
  for (int p = 0; p < kNumParts; ++p) {
    if (parts[p]) outline += projection.outline_length_px[p];
  }
  for (const ContourSegment& s : projection.visible) {
    if (s.part < 0 || s.part >= kNumParts || !parts[s.part]) continue;
    Eigen::Vector2d a = s.a, b = s.b;
    if (!ClipToImage(&a, &b, w, h)) continue;
    const Eigen::Vector2d d = b - a;
    const double len = d.norm();
    if (!(len > 0.0)) continue;
    const int n =
        std::max(1, static_cast<int>(len / options.sample_step_px + 0.5));
    const double piece = len / n;
    double seg_sum = 0.0;
    // The image gradient across this outline piece: its normal, in degrees
    // [0, 180).
    int normal_deg = 0;
    if (oriented) {
      double deg = std::atan2(d.x(), -d.y()) * (180.0 / 3.14159265358979323846);
      if (deg < 0.0) deg += 180.0;
      normal_deg = static_cast<int>(deg + 0.5) % 180;
    }
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector2d q = a + ((j + 0.5) / n) * d;
      const int x = static_cast<int>(q.x() + 0.5);
      const int y = static_cast<int>(q.y() + 0.5);
      float v = dt.ptr<float>(y)[x];
      if (oriented) {
        const int o = features.orientation.ptr<unsigned char>(y)[x];
        int diff = o == kAnyOrientation  ? 0
                   : o == kNoOrientation ? 90
                                         : std::abs(o - normal_deg);
        if (diff > 90) diff = 180 - diff;
        if (diff > tol && v < mismatch) v = mismatch;
      }
      seg_sum += v;
    }
    sum += seg_sum * piece;
    r.visible_px += len;
    r.samples += n;
  }
  r.missing_px = std::max(0.0, outline - r.visible_px);
  const double total = r.visible_px + r.missing_px;
  r.mean_dt_px = r.visible_px > 0.0 ? sum / r.visible_px : 0.0;
  const double mean =
      total > 0.0 ? (sum + options.hidden_cost_px * r.missing_px) / total
                  : options.hidden_cost_px;
  r.cost = options.k_ch * mean;
  return r;
}

}  // namespace qmocap::pf
