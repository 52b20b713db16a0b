#include "tracker/model/model.h"

#include <cmath>
#include <numbers>
#include <string>

#include "tracker/model/error.h"

namespace qmocap {
namespace {

void CheckPositive(double v, const std::string& source,
                   const std::string& field) {
  if (!std::isfinite(v) || v <= 0.0) {
    throw InputError(source, field,
                     "must be a finite number > 0, got " + std::to_string(v));
  }
}

void CheckDims(const PartDims& d, bool has_radius1, const std::string& source,
               const std::string& field) {
  CheckPositive(d.length, source, field + ".length");
  CheckPositive(d.radius0, source, field + ".radius0");
  if (has_radius1) CheckPositive(d.radius1, source, field + ".radius1");
  CheckPositive(d.aspect, source, field + ".aspect");
}

}  // namespace

std::array<JointLimit, kNumDofs> Model::DefaultLimits() {
  constexpr double kDeg = std::numbers::pi / 180.0;
  const std::array<JointLimit, kDofsPerArm> arm = {
      JointLimit{-60 * kDeg, 180 * kDeg},  // shoulder_flex
      JointLimit{-40 * kDeg, 170 * kDeg},  // shoulder_abd
      JointLimit{-90 * kDeg, 90 * kDeg},   // shoulder_rot
      JointLimit{0 * kDeg, 150 * kDeg},    // elbow_flex
  };
  std::array<JointLimit, kNumDofs> limits;
  for (int i = 0; i < kNumDofs; ++i) limits[i] = arm[i % kDofsPerArm];
  return limits;
}

void Model::Check(const std::string& source) const {
  CheckPositive(shoulder_half_width, source, "shoulder_half_width");
  if (!std::isfinite(torso.top)) {
    throw InputError(source, "torso.top", "must be finite");
  }
  CheckDims(torso.body, true, source, "torso");
  if (!std::isfinite(head.neck) || head.neck < 0.0) {
    throw InputError(source, "head.neck", "must be finite and >= 0");
  }
  CheckDims(head.body, false, source, "head");
  for (Side s : kSides) {
    const std::string arm = s == Side::kRight ? "right_arm" : "left_arm";
    const ArmDims& a = arms[static_cast<int>(s)];
    CheckDims(a.upper_arm, true, source, arm + ".upper_arm");
    CheckDims(a.forearm, true, source, arm + ".forearm");
    CheckDims(a.hand, a.hand_shape == ShapeType::kCone, source, arm + ".hand");
  }
  for (int i = 0; i < kNumDofs; ++i) {
    const std::string field = "limits." + std::string(kDofNames[i]);
    if (!std::isfinite(limits[i].min) || !std::isfinite(limits[i].max) ||
        limits[i].min > limits[i].max) {
      throw InputError(source, field, "needs finite min <= max");
    }
    if (!std::isfinite(rest_pose[i])) {
      throw InputError(source, "rest_pose." + std::string(kDofNames[i]),
                       "must be finite");
    }
  }
}

std::array<PartShape, kNumParts> Model::Shapes() const {
  std::array<PartShape, kNumParts> shapes;
  shapes[Index(PartId::kTorso)] = {ShapeType::kCone, torso.body};
  PartDims head_dims = head.body;
  head_dims.radius1 = head_dims.radius0;
  shapes[Index(PartId::kHead)] = {ShapeType::kEllipsoid, head_dims};
  for (Side s : kSides) {
    const ArmDims& a = arms[static_cast<int>(s)];
    shapes[Index(UpperArm(s))] = {ShapeType::kCone, a.upper_arm};
    shapes[Index(Forearm(s))] = {ShapeType::kCone, a.forearm};
    PartDims hand = a.hand;
    if (a.hand_shape == ShapeType::kEllipsoid) hand.radius1 = hand.radius0;
    shapes[Index(Hand(s))] = {a.hand_shape, hand};
  }
  return shapes;
}

Eigen::Vector3d Model::ShoulderInWorld(Side side) const {
  const double x =
      side == Side::kRight ? -shoulder_half_width : shoulder_half_width;
  return {x, 0.0, 0.0};
}

int Model::NumFreeDofs() const {
  int n = 0;
  for (bool f : fixed) n += f ? 0 : 1;
  return n;
}

Pose Model::Clamp(const Pose& pose) const {
  Pose out = pose;
  for (int i = 0; i < kNumDofs; ++i) {
    out[i] = std::min(std::max(out[i], limits[i].min), limits[i].max);
  }
  return out;
}

}  // namespace qmocap
