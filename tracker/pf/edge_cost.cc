#include "tracker/pf/edge_cost.h"

#include <algorithm>
#include <cmath>
#include <numbers>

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

int OutlineNormalDegreesReference(const Eigen::Vector2d& d) {
  double deg = std::atan2(d.x(), -d.y()) * (180.0 / std::numbers::pi);
  if (deg < 0.0) deg += 180.0;
  return static_cast<int>(deg + 0.5) % 180;
}

int OutlineNormalDegrees(const Eigen::Vector2d& d) {
  // The angle of (x, y) = (-d.y, d.x) modulo 180 deg: turn it into the half
  // plane x >= 0, then reduce to |ratio| <= 1.
  double x = -d.y();
  double y = d.x();
  if (x < 0.0 || (x == 0.0 && y < 0.0)) {
    x = -x;
    y = -y;
  }
  const double ax = x, ay = std::abs(y);
  const bool steep = ay > ax;
  const double z = steep ? ax / ay : ay / ax;
  // atan on [0, 1] by Abramowitz and Stegun 4.4.47: absolute error below
  // 1.2e-5 rad (6.6e-4 deg, measured on 1e7 points), well inside the
  // 0.002 deg guard below.
  const double z2 = z * z;
  double a = z * (0.9998660 +
                  z2 * (-0.3302995 +
                        z2 * (0.1801410 + z2 * (-0.0851330 + z2 * 0.0208351))));
  if (steep) a = std::numbers::pi / 2.0 - a;
  double deg = a * (180.0 / std::numbers::pi);  // [0, 90]
  if (y < 0.0) deg = 180.0 - deg;               // [90, 180)
  const double r = deg + 0.5;
  const double frac = r - std::floor(r);
  // Near a rounding boundary (or for a zero or non-finite d): the formula.
  if (!(frac >= 0.002 && frac <= 0.998)) {
    return OutlineNormalDegreesReference(d);
  }
  return static_cast<int>(r) % 180;
}

bool ClipToImage(Eigen::Vector2d* a, Eigen::Vector2d* b, int width,
                 int height) {
  // Liang-Barsky against [0, w-1] x [0, h-1].
  const Eigen::Vector2d d = *b - *a;
  const double w1 = width - 1.0, h1 = height - 1.0;
  if (a->x() >= 0.0 && a->x() <= w1 && a->y() >= 0.0 && a->y() <= h1 &&
      b->x() >= 0.0 && b->x() <= w1 && b->y() >= 0.0 && b->y() <= h1) {
    // Both ends inside: t0 = 0 and t1 = 1, with the same arithmetic below.
    const Eigen::Vector2d a0 = *a;
    *a = a0 + 0.0 * d;
    *b = a0 + 1.0 * d;
    return true;
  }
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
    const int normal_deg = oriented ? OutlineNormalDegrees(d) : 0;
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
