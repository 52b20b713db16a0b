// Lens distortion of a real camera and its removal from the frames.
//
// The tracker's projection (section III) is that of a pinhole. A real lens
// bends straight lines, most near the image's edges, so a video whose camera
// file gives `distortion` coefficients is undistorted frame by frame before
// anything else sees it: every frame is resampled onto the pinhole image of
// the same K, and the rest of the tracker runs on that.
//
// The coefficients are OpenCV's (the output of cv::calibrateCamera): for a
// normalised pinhole point (x, y) = (X/Z, Y/Z) and r^2 = x^2 + y^2,
//
//   radial = (1 + k1 r^2 + k2 r^4 + k3 r^6) / (1 + k4 r^2 + k5 r^4 + k6 r^6)
//   x_d = x radial + 2 p1 x y + p2 (r^2 + 2 x^2) + s1 r^2 + s2 r^4
//   y_d = y radial + p1 (r^2 + 2 y^2) + 2 p2 x y + s3 r^2 + s4 r^4
//
// and the distorted pixel is K (x_d, y_d, 1). The list is k1 k2 p1 p2, then
// optionally k3, then k4 k5 k6, then s1 s2 s3 s4: 4, 5, 8 or 12 numbers
// (coefficients missing from the list are zero). OpenCV's 14-coefficient
// tilted-sensor model is not supported.
#ifndef QMOCAP_TRACKER_PF_LENS_H_
#define QMOCAP_TRACKER_PF_LENS_H_

#include <Eigen/Core>
#include <array>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tracker/model/camera.h"
#include "tracker/pf/input.h"

namespace qmocap::pf {

class LensDistortion {
 public:
  LensDistortion() = default;
  // Throws InputError naming `source` and `field` unless `coefficients` has
  // 0, 4, 5, 8 or 12 finite entries.
  LensDistortion(std::vector<double> coefficients, const std::string& source,
                 const std::string& field = "distortion");

  // No coefficients, or all of them zero.
  bool IsIdentity() const;
  // The coefficients as given.
  const std::vector<double>& coefficients() const { return given_; }

  // The distorted normalised point of the pinhole's normalised point `p`.
  Eigen::Vector2d Distort(const Eigen::Vector2d& p) const;
  // The pinhole point whose distortion is `d`, by Newton's method on
  // Distort; nullopt where it does not converge to 1e-9 (far outside the
  // region the calibration covers, where the model folds over).
  std::optional<Eigen::Vector2d> Undistort(const Eigen::Vector2d& d) const;

 private:
  std::vector<double> given_;
  // k1 k2 p1 p2 k3 k4 k5 k6 s1 s2 s3 s4, zeros where not given.
  std::array<double, 12> c_{};
};

// Resamples frames of `camera`'s size taken through the lens onto the pinhole
// image of the same K: bilinear, with the frame's border pixels repeated
// where the pinhole image sees beyond the frame (so that the border makes no
// edge). The maps are computed once.
class Undistorter {
 public:
  Undistorter(const Camera& camera, const LensDistortion& lens);

  // `distorted` must be camera-sized 8-bit BGR; `undistorted` gets the same.
  void Apply(const cv::Mat& distorted, cv::Mat* undistorted) const;
  // The smallest rectangle of the undistorted image holding the image of the
  // distorted image's rectangle `r` (its border sampled every pixel),
  // clipped to the image; empty when none of it maps inside.
  cv::Rect MapRect(const cv::Rect& r) const;
  // Where the distorted image's point `px` is in the undistorted image;
  // nullopt where the lens model cannot be inverted.
  std::optional<Eigen::Vector2d> MapPoint(const Eigen::Vector2d& px) const;

 private:
  Camera camera_;
  LensDistortion lens_;
  cv::Mat map1_;  // fixed-point maps of cv::convertMaps
  cv::Mat map2_;
};

// The frames of `source` through an Undistorter.
std::unique_ptr<FrameSource> UndistortedFrames(
    std::unique_ptr<FrameSource> source,
    std::shared_ptr<const Undistorter> undistorter);

}  // namespace qmocap::pf

#endif  // QMOCAP_TRACKER_PF_LENS_H_
