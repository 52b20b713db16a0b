#include "tracker/pf/colour_cost.h"

#include <algorithm>
#include <cmath>

#include "tracker/model/error.h"

namespace qmocap::pf {
namespace {

constexpr int kMaxGrid = 16;

// Hand axis (wrist to tip), in world, and the radius at fraction t of it.
struct HandAxis {
  Eigen::Vector3d wrist;
  Eigen::Vector3d axis;  // unit
  double length;
  double r0, r1;
};

// std::lround for a finite |v| < 2^31, without the library call: v - trunc(v)
// is exact there.
int RoundHalfAway(double v) {
  const int i = static_cast<int>(v);
  const double f = v - static_cast<double>(i);
  // Without branches: the fraction's side is as good as random.
  return i + static_cast<int>(f >= 0.5) - static_cast<int>(f <= -0.5);
}

HandAxis AxisOf(const Model& model, const Kinematics& kin, Side side) {
  const ArmDims& arm = model.arms[static_cast<int>(side)];
  const Eigen::Isometry3d& world_from_hand =
      kin.world_from_part[Index(Hand(side))];
  HandAxis h;
  h.wrist = world_from_hand.translation();
  h.axis = world_from_hand.linear().col(2);
  h.length = arm.hand.length;
  h.r0 = arm.hand.radius0;
  h.r1 =
      arm.hand_shape == ShapeType::kCone ? arm.hand.radius1 : arm.hand.radius0;
  return h;
}

}  // namespace

void ColourCostOptions::Check(const std::string& source) const {
  if (!std::isfinite(k_bh) || k_bh < 0.0) {
    throw InputError(source, "colour.k_bh", "must be finite and >= 0");
  }
  if (grid_along < 1 || grid_along > kMaxGrid) {
    throw InputError(source, "colour.grid_along", "must be in [1, 16]");
  }
  if (grid_across < 1 || grid_across > kMaxGrid) {
    throw InputError(source, "colour.grid_across", "must be in [1, 16]");
  }
  if (!std::isfinite(width_fraction) || width_fraction <= 0.0 ||
      width_fraction > 1.0) {
    throw InputError(source, "colour.width_fraction", "must be in (0, 1]");
  }
}

namespace {

// One pixel's channel value (soft) or bin into a channel's histogram.
void AddToHistogram(unsigned char value, int nbins, bool soft,
                    std::array<double, kMaxColourBins>* h) {
  if (!soft) {
    (*h)[value] += 1.0;
    return;
  }
  int lower;
  double upper;
  SoftBin(value, nbins, &lower, &upper);
  (*h)[lower] += 1.0 - upper;
  if (upper > 0.0) (*h)[lower + 1] += upper;
}

}  // namespace

ColourHistogram HistogramOfRect(const cv::Mat& bins, int nbins, cv::Rect rect,
                                bool soft) {
  ColourHistogram hist;
  hist.bins = nbins;
  rect &= cv::Rect(0, 0, bins.cols, bins.rows);
  for (int y = rect.y; y < rect.y + rect.height; ++y) {
    const unsigned char* row = bins.ptr<unsigned char>(y);
    for (int x = rect.x; x < rect.x + rect.width; ++x) {
      for (int c = 0; c < 3; ++c)
        AddToHistogram(row[3 * x + c], nbins, soft, &hist.h[c]);
    }
    hist.count += rect.width;
  }
  if (hist.count > 0) {
    for (int c = 0; c < 3; ++c) {
      for (int j = 0; j < nbins; ++j) hist.h[c][j] /= hist.count;
    }
  }
  return hist;
}

double BhattacharyyaSum(const ColourHistogram& a, const ColourHistogram& b) {
  double d = 0.0;
  const int n = std::min(a.bins, b.bins);
  for (int c = 0; c < 3; ++c) {
    double rho = 0.0;
    for (int j = 0; j < n; ++j) rho += std::sqrt(a.h[c][j] * b.h[c][j]);
    d += std::sqrt(std::max(0.0, 1.0 - rho));
  }
  return d;
}

int HandGrid(const Model& model, const Kinematics& kin, const Camera& camera,
             Side side, const ColourCostOptions& options, Eigen::Vector2d* uv,
             bool* in_image) {
  const HandAxis h = AxisOf(model, kin, side);
  const Eigen::Vector3d centre_in_world = h.wrist + 0.5 * h.length * h.axis;
  const Eigen::Vector3d eye = camera.CentreInWorld();
  Eigen::Vector3d across = h.axis.cross(centre_in_world - eye);
  const double norm = across.norm();
  across = norm > 1e-12 ? Eigen::Vector3d(across / norm)
                        : Eigen::Vector3d(h.axis.unitOrthogonal());
  int k = 0;
  for (int i = 0; i < options.grid_along; ++i) {
    const double t = (i + 0.5) / options.grid_along;
    const double r = h.r0 + (h.r1 - h.r0) * t;
    const Eigen::Vector3d c = h.wrist + t * h.length * h.axis;
    for (int j = 0; j < options.grid_across; ++j) {
      const double s = options.grid_across == 1
                           ? 0.0
                           : options.width_fraction *
                                 (2.0 * j / (options.grid_across - 1) - 1.0);
      const Eigen::Vector3d x_in_camera =
          camera.camera_from_world * (c + s * r * across);
      if (x_in_camera.z() > 1e-6) {
        uv[k] = camera.ProjectInCamera(x_in_camera);
        in_image[k] = camera.InImage(uv[k]);
      } else {
        uv[k] = Eigen::Vector2d::Zero();
        in_image[k] = false;
      }
      ++k;
    }
  }
  return k;
}

double ColourCost(const Model& model, const Kinematics& kin,
                  const Camera& camera, const cv::Mat& bins, int nbins,
                  Side side, const ColourHistogram& reference,
                  const ColourCostOptions& options, bool soft) {
  std::array<Eigen::Vector2d, kMaxGrid * kMaxGrid> uv;
  std::array<bool, kMaxGrid * kMaxGrid> in_image;
  const int n =
      HandGrid(model, kin, camera, side, options, uv.data(), in_image.data());
  ColourHistogram hist;
  hist.bins = nbins;
  int inside = 0;
  for (int i = 0; i < n; ++i) {
    if (!in_image[i]) continue;
    const int x = std::clamp(RoundHalfAway(uv[i].x()), 0, bins.cols - 1);
    const int y = std::clamp(RoundHalfAway(uv[i].y()), 0, bins.rows - 1);
    const unsigned char* px = bins.ptr<unsigned char>(y) + 3 * x;
    for (int c = 0; c < 3; ++c) AddToHistogram(px[c], nbins, soft, &hist.h[c]);
    ++inside;
  }
  double d = 3.0;
  if (inside > 0) {
    for (int c = 0; c < 3; ++c) {
      for (int j = 0; j < nbins; ++j) hist.h[c][j] /= inside;
    }
    const double frac = static_cast<double>(inside) / n;
    d = frac * BhattacharyyaSum(hist, reference) + (1.0 - frac) * 3.0;
  }
  return options.k_bh * d;
}

cv::Rect HandRectFromPose(const Model& model, const Kinematics& kin,
                          const Camera& camera, Side side) {
  const HandAxis h = AxisOf(model, kin, side);
  const Eigen::Vector3d centre = h.wrist + 0.5 * h.length * h.axis;
  const Eigen::Vector3d c_in_camera = camera.camera_from_world * centre;
  if (c_in_camera.z() <= 1e-6) return {};
  const Eigen::Vector2d uv = camera.ProjectInCamera(c_in_camera);
  const double r = 0.5 * (h.r0 + h.r1);
  const double r_px = camera.K(0, 0) * r / c_in_camera.z();
  const int half = std::max(1, static_cast<int>(0.6 * r_px));
  cv::Rect rect(static_cast<int>(std::lround(uv.x())) - half,
                static_cast<int>(std::lround(uv.y())) - half, 2 * half + 1,
                2 * half + 1);
  return rect & cv::Rect(0, 0, camera.width, camera.height);
}

}  // namespace qmocap::pf
