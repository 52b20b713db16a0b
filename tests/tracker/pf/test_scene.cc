#include "tests/tracker/pf/test_scene.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <random>
#include <stdexcept>
#include <vector>

#include "tracker/model/kinematics.h"
#include "tracker/model/pose_csv.h"
#include "tracker/model/sequence.h"

namespace qmocap::pf::testing {

cv::Mat Background(int width, int height, bool clutter, std::uint64_t seed) {
  cv::Mat bg(height, width, CV_8UC3, cv::Scalar(70, 70, 70));
  if (!clutter) return bg;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> x(0, width - 1), y(0, height - 1),
      c(0, 255), s(4, std::max(8, width / 5));
  for (int i = 0; i < 25; ++i) {
    const cv::Point p(x(rng), y(rng));
    cv::rectangle(bg, cv::Rect(p.x, p.y, s(rng), s(rng)),
                  cv::Scalar(c(rng), c(rng), c(rng)), cv::FILLED);
  }
  for (int i = 0; i < 10; ++i) {
    cv::line(bg, cv::Point(x(rng), y(rng)), cv::Point(x(rng), y(rng)),
             cv::Scalar(c(rng), c(rng), c(rng)), 2);
  }
  return bg;
}

cv::Mat RenderScene(const Model& model, const Camera& camera, const Pose& pose,
                    const cv::Mat& background) {
  cv::Mat img = background.clone();
  const Kinematics kin = ForwardKinematics(model, pose);
  const auto shapes = model.Shapes();
  const cv::Scalar kSkin(110, 150, 215), kShirt(180, 90, 60),
      kSleeveR(60, 170, 60), kSleeveL(40, 140, 200);
  const cv::Scalar colours[kNumParts] = {kShirt, kSkin,    kSleeveR, kSleeveR,
                                         kSkin,  kSleeveL, kSleeveL, kSkin};
  std::vector<std::pair<double, int>> order;
  for (int p = 0; p < kNumParts; ++p) {
    const Eigen::Vector3d c =
        kin.world_from_part[p] *
        Eigen::Vector3d(0, 0, 0.5 * shapes[p].dims.length);
    order.push_back({-(camera.camera_from_world * c).z(), p});
  }
  std::sort(order.begin(), order.end());
  for (const auto& [neg_depth, p] : order) {
    (void)neg_depth;
    const PartShape& s = shapes[p];
    std::vector<cv::Point2f> pts;
    constexpr int kRing = 40;
    const int rings = s.type == ShapeType::kCone ? 2 : 24;
    for (int i = 0; i <= rings; ++i) {
      const double t = static_cast<double>(i) / rings;
      double z, r;
      if (s.type == ShapeType::kCone) {
        z = t * s.dims.length;
        r = s.dims.radius0 + (s.dims.radius1 - s.dims.radius0) * t;
      } else {
        const double phi = std::numbers::pi * t;
        z = 0.5 * s.dims.length * (1.0 - std::cos(phi));
        r = s.dims.radius0 * std::sin(phi);
      }
      for (int j = 0; j < kRing; ++j) {
        const double a = 2.0 * std::numbers::pi * j / kRing;
        const Eigen::Vector3d x_in_part(r * std::cos(a),
                                        s.dims.aspect * r * std::sin(a), z);
        const Eigen::Vector3d x_in_camera =
            camera.camera_from_world * (kin.world_from_part[p] * x_in_part);
        if (x_in_camera.z() <= 1e-3) continue;
        const Eigen::Vector2d uv = camera.ProjectInCamera(x_in_camera);
        pts.emplace_back(static_cast<float>(uv.x()),
                         static_cast<float>(uv.y()));
      }
    }
    if (pts.size() < 3) continue;
    std::vector<cv::Point2f> hull;
    cv::convexHull(pts, hull);
    std::vector<cv::Point> ihull;
    constexpr int kShift = 4;
    for (const cv::Point2f& q : hull) {
      ihull.emplace_back(static_cast<int>(std::lround(q.x * (1 << kShift))),
                         static_cast<int>(std::lround(q.y * (1 << kShift))));
    }
    cv::fillConvexPoly(img, ihull, colours[p], cv::LINE_AA, kShift);
  }
  return img;
}

cv::Mat ThroughLens(const cv::Mat& pinhole, const Camera& camera,
                    const LensDistortion& lens) {
  cv::Mat map_x(pinhole.size(), CV_32F), map_y(pinhole.size(), CV_32F);
  const Eigen::Matrix3d k_inv = camera.K.inverse();
  for (int v = 0; v < pinhole.rows; ++v) {
    for (int u = 0; u < pinhole.cols; ++u) {
      const Eigen::Vector3d ray = k_inv * Eigen::Vector3d(u, v, 1.0);
      const std::optional<Eigen::Vector2d> p = lens.Undistort(ray.head<2>());
      if (!p) throw std::runtime_error("ThroughLens: the lens folds here");
      const Eigen::Vector3d px = camera.K * Eigen::Vector3d(p->x(), p->y(), 1);
      map_x.at<float>(v, u) = static_cast<float>(px.x());
      map_y.at<float>(v, u) = static_cast<float>(px.y());
    }
  }
  cv::Mat out;
  cv::remap(pinhole, out, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

Pose TestMotion(int frame) {
  const double t = frame / 15.0;
  Pose x;
  x << 0.5 + 0.35 * std::sin(1.1 * t), 0.5 + 0.25 * std::sin(0.8 * t + 1.0),
      0.1 * std::sin(0.5 * t), 0.9 + 0.4 * std::sin(1.3 * t + 0.5),
      0.4 + 0.3 * std::sin(0.9 * t + 2.0), 0.6 + 0.2 * std::sin(1.2 * t),
      -0.1 + 0.1 * std::sin(0.7 * t), 0.8 + 0.4 * std::sin(1.0 * t + 1.5);
  return x;
}

void WriteTestSequence(const std::filesystem::path& dir, const Model& model,
                       const Camera& camera, int frames, bool clutter,
                       const std::function<Pose(int)>& motion) {
  namespace fs = std::filesystem;
  fs::create_directories(dir / "frames");
  fs::create_directories(dir / "masks");
  fs::create_directories(dir / "depth");
  SequenceInfo info;
  info.frame_count = frames;
  info.fps = 15.0;
  info.camera = camera;
  info.model = model;
  info.scene_file = "test";
  info.seed = 7;
  info.backend = "test";
  info.generator_version = "test";
  WriteSequenceInfo(dir / "sequence.yaml", info);
  const cv::Mat bg = Background(camera.width, camera.height, clutter, 11);
  PoseTable table;
  for (int k = 0; k < frames; ++k) {
    const Pose x = model.Clamp(motion(k));
    cv::Mat img = RenderScene(model, camera, x, bg);
    cv::imwrite(FramePath(dir, k).string(), img);
    cv::imwrite(MaskPath(dir, k).string(),
                cv::Mat::zeros(camera.height, camera.width, CV_8U));
    cv::imwrite(DepthPath(dir, k).string(),
                cv::Mat::zeros(camera.height, camera.width, CV_16U));
    table.frames.push_back(k);
    table.poses.push_back(x);
  }
  WritePoseCsv((dir / "groundtruth.csv").string(), table);
  std::ofstream(dir / "joints3d.csv") << "frame\n";
  std::ofstream(dir / "joints2d.csv") << "frame\n";
}

}  // namespace qmocap::pf::testing
