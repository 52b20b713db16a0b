// The lens model of lens.h, the undistortion of frames and the camera file's
// `distortion` key.
#include "tracker/pf/lens.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "tests/tracker/pf/test_scene.h"
#include "tracker/model/error.h"
#include "tracker/pf/input.h"

namespace qmocap::pf {
namespace {

namespace fs = std::filesystem;

// A wide-angle webcam's barrel distortion (k1 k2 p1 p2 k3).
const std::vector<double> kWebcam = {-0.32, 0.12, 0.0012, -0.0007, -0.02};

// Mean absolute difference over `roi` after a slight blur, which leaves
// the misalignment of the clutter's edges and removes most of what the two
// bilinear resamplings (Distorted, then the undistortion) cost in sharpness.
double MeanAbsDiff(const cv::Mat& a, const cv::Mat& b, const cv::Rect& roi) {
  cv::Mat blur_a, blur_b, diff;
  cv::GaussianBlur(a, blur_a, cv::Size(0, 0), 1.0);
  cv::GaussianBlur(b, blur_b, cv::Size(0, 0), 1.0);
  cv::absdiff(blur_a(roi), blur_b(roi), diff);
  const cv::Scalar m = cv::mean(diff);
  return (m[0] + m[1] + m[2]) / 3.0;
}

TEST(Lens, DistortFollowsOpenCvsModel) {
  const Eigen::Vector2d p(0.3, 0.4);  // r^2 = 0.25
  // Radial only: p (1 + k1 r^2).
  Eigen::Vector2d d = LensDistortion({0.1, 0, 0, 0}, "t").Distort(p);
  EXPECT_NEAR(d.x(), 0.3 * 1.025, 1e-15);
  EXPECT_NEAR(d.y(), 0.4 * 1.025, 1e-15);
  // Tangential: p1 adds (2 p1 x y, p1 (r^2 + 2 y^2)), p2 the mirror terms.
  d = LensDistortion({0, 0, 0.01, 0.02}, "t").Distort(p);
  EXPECT_NEAR(d.x(), 0.3 + 2 * 0.01 * 0.12 + 0.02 * (0.25 + 0.18), 1e-15);
  EXPECT_NEAR(d.y(), 0.4 + 0.01 * (0.25 + 0.32) + 2 * 0.02 * 0.12, 1e-15);
  // Rational radial (k4) and thin prism (s1, s4).
  d = LensDistortion({0.1, 0, 0, 0, 0, 0.2, 0, 0, 0.01, 0, 0, 0.03}, "t")
          .Distort(p);
  const double radial = 1.025 / 1.05;
  EXPECT_NEAR(d.x(), 0.3 * radial + 0.01 * 0.25, 1e-15);
  EXPECT_NEAR(d.y(), 0.4 * radial + 0.03 * 0.0625, 1e-15);
  // No coefficients, or zeros: the identity.
  EXPECT_TRUE(LensDistortion().IsIdentity());
  EXPECT_TRUE(LensDistortion({0, 0, 0, 0, 0}, "t").IsIdentity());
  EXPECT_FALSE(LensDistortion(kWebcam, "t").IsIdentity());
  EXPECT_EQ(LensDistortion().Distort(p), p);
}

TEST(Lens, UndistortInvertsDistort) {
  const LensDistortion lens(kWebcam, "t");
  double worst = 0.0;
  for (double x = -0.6; x <= 0.6; x += 0.05) {
    for (double y = -0.45; y <= 0.45; y += 0.05) {
      const Eigen::Vector2d p(x, y);
      const auto back = lens.Undistort(lens.Distort(p));
      ASSERT_TRUE(back.has_value()) << x << " " << y;
      worst = std::max(worst, (*back - p).norm());
    }
  }
  EXPECT_LT(worst, 1e-8);
}

TEST(Lens, BadCoefficientsAreNamed) {
  for (const std::vector<double>& bad :
       {std::vector<double>{0.1, 0.2, 0.3}, std::vector<double>(6, 0.0),
        std::vector<double>(14, 0.0),
        std::vector<double>{std::numeric_limits<double>::quiet_NaN(), 0, 0,
                            0}}) {
    try {
      LensDistortion(bad, "cam.yaml");
      FAIL() << bad.size();
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("distortion"), std::string::npos)
          << e.what();
    }
  }
  const fs::path dir =
      fs::temp_directory_path() / ("qmocap_lens_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string base =
      "width: 160\nheight: 120\nfx: 131\nfy: 131\ncx: 79.5\ncy: 59.5\n"
      "look_at: {eye: [0, 0, 2.4], target: [0, 0, 0]}\n";
  std::ofstream(dir / "ok.yaml") << base << "distortion: [-0.3, 0.1, 0, 0]\n";
  const CameraFile ok = LoadCameraFileStrict((dir / "ok.yaml").string());
  EXPECT_EQ(ok.distortion, (std::vector<double>{-0.3, 0.1, 0, 0}));
  std::ofstream(dir / "none.yaml") << base;
  EXPECT_TRUE(
      LoadCameraFileStrict((dir / "none.yaml").string()).distortion.empty());
  for (const char* bad :
       {"distortion: [-0.3, 0.1, 0]\n", "distortion: [.nan, 0, 0, 0]\n",
        "distortion: -0.3\n"}) {
    std::ofstream(dir / "bad.yaml") << base << bad;
    try {
      LoadCameraFileStrict((dir / "bad.yaml").string());
      FAIL() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("distortion"), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos)
          << e.what();
    }
  }
  fs::remove_all(dir);
}

TEST(Lens, UndistorterRestoresThePinholeImage) {
  const Camera camera = Camera::Default(320, 240);
  const cv::Mat pinhole = testing::RenderScene(
      Model{}, camera, testing::TestMotion(2),
      testing::Background(camera.width, camera.height, true, 5));
  const LensDistortion lens(kWebcam, "t");
  const cv::Mat recorded = testing::ThroughLens(pinhole, camera, lens);
  const Undistorter undistorter(camera, lens);
  cv::Mat restored;
  undistorter.Apply(recorded, &restored);
  ASSERT_EQ(restored.size(), pinhole.size());
  ASSERT_EQ(restored.type(), CV_8UC3);
  // Inside the region the lens sees (the corners of the pinhole image lie
  // outside the recorded frame for barrel distortion).
  const cv::Rect inner(40, 30, 240, 180);
  const double before = MeanAbsDiff(recorded, pinhole, inner);
  const double after = MeanAbsDiff(restored, pinhole, inner);
  // Measured: 8.87 grey levels before, 0.76 after.
  EXPECT_GT(before, 5.0);
  EXPECT_LT(after, 0.25 * before);
  EXPECT_LT(after, 2.0);
  // The identity lens copies the frame.
  const Undistorter identity(camera, LensDistortion());
  identity.Apply(recorded, &restored);
  EXPECT_EQ(cv::norm(restored, recorded, cv::NORM_INF), 0.0);
}

TEST(Lens, MapRectHoldsTheRectanglesImage) {
  const Camera camera = Camera::Default(320, 240);
  const LensDistortion lens(kWebcam, "t");
  const Undistorter undistorter(camera, lens);
  const Eigen::Matrix3d k_inv = camera.K.inverse();
  for (const cv::Rect r : {cv::Rect(20, 30, 12, 10), cv::Rect(150, 110, 20, 20),
                           cv::Rect(280, 200, 30, 30)}) {
    const cv::Rect m = undistorter.MapRect(r);
    ASSERT_FALSE(m.empty());
    for (const cv::Point c : {r.tl(), r.br() - cv::Point(1, 1),
                              cv::Point(r.x + r.width / 2, r.y)}) {
      const Eigen::Vector3d ray = k_inv * Eigen::Vector3d(c.x, c.y, 1.0);
      const auto p = lens.Undistort(ray.head<2>());
      ASSERT_TRUE(p.has_value());
      const Eigen::Vector3d px = camera.K * Eigen::Vector3d(p->x(), p->y(), 1);
      const cv::Point q(static_cast<int>(std::lround(px.x())),
                        static_cast<int>(std::lround(px.y())));
      if (q.x < 0 || q.y < 0 || q.x >= camera.width || q.y >= camera.height) {
        continue;
      }
      EXPECT_TRUE(m.contains(q)) << r << " -> " << m << " misses " << q;
    }
    // Barrel distortion pulls the image inwards: undistorted, a rectangle
    // off the centre moves out and grows.
    if (r.x < 100) {
      EXPECT_LT(m.x, r.x);
      EXPECT_GT(m.area(), r.area());
    }
  }
  const Undistorter identity(camera, LensDistortion());
  EXPECT_EQ(identity.MapRect(cv::Rect(20, 30, 12, 10)),
            cv::Rect(20, 30, 12, 10));
}

}  // namespace
}  // namespace qmocap::pf
