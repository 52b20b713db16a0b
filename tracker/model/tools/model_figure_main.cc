// qmocap-model-figure: draws the analytic projection of the model for one pose
// (left: every outline piece; right: the pieces kept by hidden-line removal
// over the parts filled far to near) into a PNG.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

#include "tracker/model/camera.h"
#include "tracker/model/error.h"
#include "tracker/model/kinematics.h"
#include "tracker/model/model.h"
#include "tracker/model/output.h"
#include "tracker/model/projection.h"

namespace qmocap {
namespace {

const cv::Scalar kPartColours[kNumParts] = {
    {180, 119, 31},  {14, 127, 255}, {44, 160, 44},   {40, 39, 214},
    {189, 103, 148}, {75, 86, 140},  {194, 119, 227}, {34, 189, 188}};

cv::Point Fixed(const Eigen::Vector2d& p) {
  // 4 fractional bits; pixel centres at integers (camera.h).
  return {static_cast<int>(std::lround(p.x() * 16.0)),
          static_cast<int>(std::lround(p.y() * 16.0))};
}

void DrawSegments(const std::vector<ContourSegment>& segments, int thickness,
                  bool grey, cv::Mat* image) {
  for (const ContourSegment& s : segments) {
    const cv::Scalar colour =
        grey ? cv::Scalar(150, 150, 150) : kPartColours[s.part];
    cv::line(*image, Fixed(s.a), Fixed(s.b), colour, thickness, cv::LINE_AA, 4);
  }
}

int Run(int argc, char** argv) {
  CLI::App app{"Draw the analytic projection of the two-arm model."};
  std::string out = "docs/model_projection.png";
  std::vector<double> pose_deg = {40, 10, 80, 95, 150, 20, 10, 50};
  bool force = false;
  bool quiet = false;
  std::uint64_t seed = 0;
  bool random_pose = false;
  app.add_option("--out", out, "PNG to write");
  app.add_option("--pose-deg", pose_deg, "8 joint angles in degrees")
      ->expected(kNumDofs);
  app.add_flag("--random-pose", random_pose,
               "draw a random pose within the joint limits (uses --seed)");
  app.add_option("--seed", seed, "seed of --random-pose");
  app.add_flag("--force", force, "overwrite --out");
  app.add_flag("--quiet", quiet, "print nothing");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  CheckOverwrite(out, force);
  const Model model;
  Pose pose;
  if (random_pose) {
    std::mt19937_64 rng(seed);
    for (int i = 0; i < kNumDofs; ++i) {
      std::uniform_real_distribution<double> u(model.limits[i].min,
                                               model.limits[i].max);
      pose[i] = u(rng);
    }
  } else {
    for (int i = 0; i < kNumDofs; ++i) {
      pose[i] = pose_deg[i] * std::numbers::pi / 180.0;
    }
  }
  const Camera camera = Camera::Default();
  const Kinematics kin = ForwardKinematics(model, pose);
  ProjectionOptions options;
  ModelProjector projector(model, options);
  ProjectedModel projected;
  projector.Project(kin, camera, &projected);

  cv::Mat left(camera.height, camera.width, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::Mat right = left.clone();
  DrawSegments(projected.outline, 1, false, &left);
  // Parts filled far to near (by the depth of their centres), then the
  // visible pieces on top.
  std::vector<int> order(kNumParts);
  for (int p = 0; p < kNumParts; ++p) order[p] = p;
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return projector.last_solids()[a].box_min.z() +
               projector.last_solids()[a].box_max.z() >
           projector.last_solids()[b].box_min.z() +
               projector.last_solids()[b].box_max.z();
  });
  for (int p : order) {
    std::vector<cv::Point> polygon;
    for (const ContourSegment& s : projected.outline) {
      if (s.part == p) polygon.push_back(Fixed(s.a));
    }
    if (polygon.size() < 3) continue;
    std::vector<cv::Point> hull;
    cv::convexHull(polygon, hull);
    cv::fillConvexPoly(right, hull, cv::Scalar(235, 235, 235), cv::LINE_AA, 4);
  }
  DrawSegments(projected.visible, 2, false, &right);
  cv::putText(left, "outline (all pieces)", {10, 25}, cv::FONT_HERSHEY_SIMPLEX,
              0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(right, "visible after hidden-line removal", {10, 25},
              cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  cv::Mat figure;
  cv::hconcat(left, right, figure);
  cv::line(figure, {camera.width, 0}, {camera.width, camera.height},
           cv::Scalar(0, 0, 0), 1);
  std::vector<uchar> png;
  if (!cv::imencode(".png", figure, png)) {
    throw InputError(out, "", "PNG encoding failed");
  }
  WriteFileAtomic(
      out,
      std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
  if (!quiet) {
    std::cout << "wrote " << out << ": " << projected.outline.size()
              << " outline pieces, " << projected.visible.size()
              << " visible pieces\n";
  }
  return kExitOk;
}

}  // namespace
}  // namespace qmocap

int main(int argc, char** argv) {
  try {
    return qmocap::Run(argc, argv);
  } catch (const qmocap::InputError& e) {
    std::cerr << "qmocap-model-figure: " << e.what() << "\n";
    return qmocap::kExitBadInput;
  }
}
