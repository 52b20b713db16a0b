#include "tracker/pf/outputs.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <sstream>
#include <vector>

#include "tracker/model/error.h"
#include "tracker/model/kinematics.h"
#include "tracker/model/sequence.h"
#include "tracker/pf/camera_pose.h"

namespace qmocap::pf {
namespace {

constexpr double kToDeg = 180.0 / std::numbers::pi;
constexpr double kToCm = 100.0;

std::string Num(double v) {
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

void Offset(std::ostringstream& o, const std::string& indent, double x,
            double y, double z) {
  o << indent << "OFFSET " << Num(x * kToCm) << " " << Num(y * kToCm) << " "
    << Num(z * kToCm) << "\n";
}

}  // namespace

std::string MotionToBvh(const Model& model, const PoseTable& table,
                        double fps) {
  std::ostringstream o;
  o << "HIERARCHY\n";
  o << "ROOT torso\n{\n";
  Offset(o, "  ", 0, 0, 0);
  o << "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
       "Yrotation\n";
  for (Side side : kSides) {
    const std::string p = side == Side::kRight ? "r_" : "l_";
    const ArmDims& arm = model.arms[static_cast<int>(side)];
    const Eigen::Vector3d sh = model.ShoulderInWorld(side);
    o << "  JOINT " << p << "shoulder\n  {\n";
    Offset(o, "    ", sh.x(), sh.y(), sh.z());
    o << "    CHANNELS 3 Xrotation Zrotation Yrotation\n";
    o << "    JOINT " << p << "elbow\n    {\n";
    Offset(o, "      ", 0, -arm.upper_arm.length, 0);
    o << "      CHANNELS 1 Xrotation\n";
    o << "      JOINT " << p << "wrist\n      {\n";
    Offset(o, "        ", 0, -arm.forearm.length, 0);
    o << "        CHANNELS 3 Zrotation Xrotation Yrotation\n";
    o << "        End Site\n        {\n";
    Offset(o, "          ", 0, -arm.hand.length, 0);
    o << "        }\n      }\n    }\n  }\n";
  }
  o << "}\n";
  o << "MOTION\n";
  o << "Frames: " << table.poses.size() << "\n";
  o << "Frame Time: " << Num(1.0 / fps) << "\n";
  for (const Pose& x : table.poses) {
    o << "0 0 0 0 0 0";
    for (Side side : kSides) {
      const double s = side == Side::kRight ? -1.0 : 1.0;
      const int d = FirstDof(side);
      o << " " << Num(-x[d] * kToDeg) << " " << Num(s * x[d + 1] * kToDeg)
        << " " << Num(-s * x[d + 2] * kToDeg);
      o << " " << Num(-x[d + 3] * kToDeg);
      o << " 0 0 0";
    }
    o << "\n";
  }
  return o.str();
}

void DrawContours(const ProjectedModel& projection, cv::Mat* bgr,
                  const Eigen::Vector2d& scale) {
  static const cv::Scalar kColours[kNumParts] = {
      {200, 200, 200}, {200, 200, 200}, {0, 0, 255},   {0, 128, 255},
      {0, 255, 255},   {255, 0, 0},     {255, 128, 0}, {255, 255, 0}};
  constexpr int kShift = 4;
  constexpr double kScale = 1 << kShift;
  for (const ContourSegment& s : projection.visible) {
    const cv::Scalar c = s.part >= 0 && s.part < kNumParts
                             ? kColours[s.part]
                             : cv::Scalar(0, 255, 0);
    if (!s.a.allFinite() || !s.b.allFinite()) continue;
    if (s.a.cwiseAbs().maxCoeff() > 1e5 || s.b.cwiseAbs().maxCoeff() > 1e5)
      continue;
    const Eigen::Vector2d half(0.5, 0.5);
    const Eigen::Vector2d a = (s.a + half).cwiseProduct(scale) - half;
    const Eigen::Vector2d b = (s.b + half).cwiseProduct(scale) - half;
    cv::line(*bgr,
             cv::Point(static_cast<int>(std::lround(a.x() * kScale)),
                       static_cast<int>(std::lround(a.y() * kScale))),
             cv::Point(static_cast<int>(std::lround(b.x() * kScale)),
                       static_cast<int>(std::lround(b.y() * kScale))),
             c, 2, cv::LINE_AA, kShift);
  }
}

std::string JointsCsv(const Model& model, const Camera& camera,
                      const PoseTable& table) {
  std::string out = "frame";
  for (Side side : kSides) {
    for (int j = 0; j < kJointsPerArm; ++j) {
      const std::string base = JointPixelName(side, j);
      for (const char* c : {"_x", "_y", "_z", "_u", "_v", "_visible"}) {
        out += "," + base + c;
      }
    }
  }
  out += "\n";
  const ModelProjector projector(model);
  char buf[96];
  for (std::size_t k = 0; k < table.frames.size(); ++k) {
    const Kinematics kin = ForwardKinematics(model, table.poses[k]);
    out += std::to_string(table.frames[k]);
    for (Side side : kSides) {
      const int s = static_cast<int>(side);
      // The limbs each joint is inside, which do not hide it.
      const std::array<std::vector<int>, kJointsPerArm> inside = {
          std::vector<int>{Index(UpperArm(side)), Index(PartId::kTorso)},
          {Index(UpperArm(side)), Index(Forearm(side))},
          {Index(Forearm(side)), Index(Hand(side))},
          {Index(Hand(side))}};
      for (int j = 0; j < kJointsPerArm; ++j) {
        const Eigen::Vector3d& x = JointOf(kin.arms[s], j);
        const std::optional<Eigen::Vector2d> uv = camera.Project(x);
        const bool visible = uv && camera.InImage(*uv) &&
                             !projector.IsOccluded(kin, camera, x, inside[j]);
        if (uv) {
          std::snprintf(buf, sizeof(buf), ",%.6f,%.6f,%.6f,%.3f,%.3f,%d", x.x(),
                        x.y(), x.z(), uv->x(), uv->y(), visible ? 1 : 0);
        } else {
          std::snprintf(buf, sizeof(buf), ",%.6f,%.6f,%.6f,nan,nan,0", x.x(),
                        x.y(), x.z());
        }
        out += buf;
      }
    }
    out += "\n";
  }
  return out;
}

OverlayWriter::OverlayWriter(const std::filesystem::path& out_dir, double fps,
                             int width, int height, bool images)
    : dir_(out_dir) {
  const std::filesystem::path video = out_dir / "overlay.mp4";
  bool ok = false;
  if (!images) {
    try {
      ok = writer_.open(video.string(),
                        cv::VideoWriter::fourcc('m', 'p', '4', 'v'),
                        fps > 0 ? fps : 15.0, cv::Size(width, height), true);
    } catch (const cv::Exception&) {
      ok = false;
    }
  }
  if (ok && writer_.isOpened()) {
    target_ = "overlay.mp4";
  } else {
    writer_.release();
    std::error_code ec;
    std::filesystem::remove(video, ec);
    std::filesystem::create_directories(out_dir / "overlay");
    target_ = "overlay";
  }
}

void OverlayWriter::Write(const cv::Mat& bgr) {
  if (writer_.isOpened()) {
    writer_.write(bgr);
  } else {
    const std::filesystem::path p = dir_ / "overlay" / FrameFileName(next_);
    if (!cv::imwrite(p.string(), bgr, {cv::IMWRITE_PNG_COMPRESSION, 1})) {
      throw InputError(p.string(), "", "cannot write overlay frame");
    }
  }
  ++next_;
}

void OverlayWriter::Close() {
  if (writer_.isOpened()) writer_.release();
}

}  // namespace qmocap::pf
