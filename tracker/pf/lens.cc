#include "tracker/pf/lens.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "tracker/model/error.h"

namespace qmocap::pf {
namespace {

class UndistortedSource : public FrameSource {
 public:
  UndistortedSource(std::unique_ptr<FrameSource> inner,
                    std::shared_ptr<const Undistorter> undistorter)
      : inner_(std::move(inner)), undistorter_(std::move(undistorter)) {}
  int count() const override { return inner_->count(); }
  bool Next(cv::Mat* bgr) override {
    if (!inner_->Next(&raw_)) return false;
    undistorter_->Apply(raw_, bgr);
    return true;
  }
  std::string name() const override { return inner_->name(); }
  double fps() const override { return inner_->fps(); }

 private:
  std::unique_ptr<FrameSource> inner_;
  std::shared_ptr<const Undistorter> undistorter_;
  cv::Mat raw_;
};

}  // namespace

LensDistortion::LensDistortion(std::vector<double> coefficients,
                               const std::string& source,
                               const std::string& field)
    : given_(std::move(coefficients)) {
  const std::size_t n = given_.size();
  if (n != 0 && n != 4 && n != 5 && n != 8 && n != 12) {
    throw InputError(source, field,
                     "must list 4, 5, 8 or 12 coefficients (k1 k2 p1 p2 [k3 "
                     "[k4 k5 k6 [s1 s2 s3 s4]]], OpenCV's order), got " +
                         std::to_string(n));
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(given_[i])) {
      throw InputError(
          source, field,
          "coefficient " + std::to_string(i + 1) + " is not a finite number");
    }
    c_[i] = given_[i];
  }
}

bool LensDistortion::IsIdentity() const {
  return std::all_of(c_.begin(), c_.end(), [](double c) { return c == 0.0; });
}

Eigen::Vector2d LensDistortion::Distort(const Eigen::Vector2d& p) const {
  const auto& [k1, k2, p1, p2, k3, k4, k5, k6, s1, s2, s3, s4] = c_;
  const double x = p.x();
  const double y = p.y();
  const double r2 = x * x + y * y;
  const double r4 = r2 * r2;
  const double r6 = r4 * r2;
  const double radial =
      (1.0 + k1 * r2 + k2 * r4 + k3 * r6) / (1.0 + k4 * r2 + k5 * r4 + k6 * r6);
  return {x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x) + s1 * r2 +
              s2 * r4,
          y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y + s3 * r2 +
              s4 * r4};
}

std::optional<Eigen::Vector2d> LensDistortion::Undistort(
    const Eigen::Vector2d& d) const {
  Eigen::Vector2d p = d;
  constexpr double kStep = 1e-7;
  for (int iter = 0; iter < 50; ++iter) {
    const Eigen::Vector2d residual = Distort(p) - d;
    if (!residual.allFinite()) return std::nullopt;
    if (residual.norm() < 1e-9) return p;
    Eigen::Matrix2d jacobian;
    for (int i = 0; i < 2; ++i) {
      Eigen::Vector2d h = Eigen::Vector2d::Zero();
      h[i] = kStep;
      jacobian.col(i) = (Distort(p + h) - Distort(p - h)) / (2.0 * kStep);
    }
    const double det = jacobian.determinant();
    if (!(std::abs(det) > 1e-12)) return std::nullopt;
    p -= jacobian.inverse() * residual;
  }
  return std::nullopt;
}

Undistorter::Undistorter(const Camera& camera, const LensDistortion& lens)
    : camera_(camera), lens_(lens) {
  const int w = camera.width;
  const int h = camera.height;
  cv::Mat map_x(h, w, CV_32F);
  cv::Mat map_y(h, w, CV_32F);
  const Eigen::Matrix3d k_inv = camera.K.inverse();
  for (int v = 0; v < h; ++v) {
    float* mx = map_x.ptr<float>(v);
    float* my = map_y.ptr<float>(v);
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3d ray = k_inv * Eigen::Vector3d(u, v, 1.0);
      const Eigen::Vector2d d = lens_.Distort(ray.head<2>() / ray.z());
      const Eigen::Vector3d px = camera.K * Eigen::Vector3d(d.x(), d.y(), 1.0);
      // A point the model throws far off (it diverges far outside the
      // calibrated region) samples the repeated border.
      const bool ok = px.allFinite() && std::abs(px.z()) > 0.0;
      mx[u] = ok ? static_cast<float>(std::clamp(px.x() / px.z(), -1e4, 1e4))
                 : -1.0f;
      my[u] = ok ? static_cast<float>(std::clamp(px.y() / px.z(), -1e4, 1e4))
                 : -1.0f;
    }
  }
  cv::convertMaps(map_x, map_y, map1_, map2_, CV_16SC2);
}

void Undistorter::Apply(const cv::Mat& distorted, cv::Mat* undistorted) const {
  cv::remap(distorted, *undistorted, map1_, map2_, cv::INTER_LINEAR,
            cv::BORDER_REPLICATE);
}

std::optional<Eigen::Vector2d> Undistorter::MapPoint(
    const Eigen::Vector2d& px) const {
  const Eigen::Vector3d ray =
      camera_.K.inverse() * Eigen::Vector3d(px.x(), px.y(), 1.0);
  const auto p = lens_.Undistort(ray.head<2>() / ray.z());
  if (!p) return std::nullopt;
  const Eigen::Vector3d h = camera_.K * Eigen::Vector3d(p->x(), p->y(), 1.0);
  return Eigen::Vector2d(h.x() / h.z(), h.y() / h.z());
}

cv::Rect Undistorter::MapRect(const cv::Rect& r) const {
  if (r.width <= 0 || r.height <= 0) return {};
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  const auto add = [&](double u, double v) {
    const auto p = MapPoint(Eigen::Vector2d(u, v));
    if (!p) return;
    x0 = std::min(x0, p->x());
    y0 = std::min(y0, p->y());
    x1 = std::max(x1, p->x());
    y1 = std::max(y1, p->y());
  };
  const int right = r.x + r.width - 1;
  const int bottom = r.y + r.height - 1;
  for (int u = r.x; u <= right; ++u) {
    add(u, r.y);
    add(u, bottom);
  }
  for (int v = r.y; v <= bottom; ++v) {
    add(r.x, v);
    add(right, v);
  }
  if (x0 > x1) return {};
  const cv::Rect mapped(cv::Point(static_cast<int>(std::floor(x0 + 0.5)),
                                  static_cast<int>(std::floor(y0 + 0.5))),
                        cv::Point(static_cast<int>(std::floor(x1 + 0.5)) + 1,
                                  static_cast<int>(std::floor(y1 + 0.5)) + 1));
  return mapped & cv::Rect(0, 0, camera_.width, camera_.height);
}

std::unique_ptr<FrameSource> UndistortedFrames(
    std::unique_ptr<FrameSource> source,
    std::shared_ptr<const Undistorter> undistorter) {
  return std::make_unique<UndistortedSource>(std::move(source),
                                             std::move(undistorter));
}

}  // namespace qmocap::pf
