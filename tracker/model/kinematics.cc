#include "tracker/model/kinematics.h"

#include <numbers>

namespace qmocap {
namespace {

// link_from_part: the limb runs along the link's -y and the part's +z.
const Eigen::Matrix3d& LinkFromPart() {
  static const Eigen::Matrix3d r =
      Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX())
          .toRotationMatrix();
  return r;
}

Eigen::Matrix3d Rx(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix();
}
Eigen::Matrix3d Ry(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
}
Eigen::Matrix3d Rz(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

Eigen::Isometry3d Make(const Eigen::Matrix3d& r, const Eigen::Vector3d& t) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = r;
  out.translation() = t;
  return out;
}

}  // namespace

Eigen::Isometry3d WorldFromTorso(const Model& model) {
  return Make(LinkFromPart(), Eigen::Vector3d(0.0, model.torso.top, 0.0));
}

Eigen::Isometry3d WorldFromHead(const Model& model) {
  // Head axis points up: world_from_head = Rx(-pi/2) maps part +z to world +y.
  const Eigen::Matrix3d r = Rx(-std::numbers::pi / 2);
  return Make(r, Eigen::Vector3d(0.0, model.torso.top + model.head.neck, 0.0));
}

ArmRotations ArmLinkRotations(Side side, const Eigen::Vector4d& angles) {
  const double s = side == Side::kRight ? -1.0 : 1.0;
  ArmRotations r;
  r.upper = Rx(-angles[0]) * Rz(s * angles[1]) * Ry(-s * angles[2]);
  r.fore = r.upper * Rx(-angles[3]);
  return r;
}

Eigen::Vector3d HandCentre(const Model& model, Side side,
                           const Eigen::Vector4d& angles) {
  const ArmDims& arm = model.arms[static_cast<int>(side)];
  const ArmRotations r = ArmLinkRotations(side, angles);
  const Eigen::Vector3d down = -Eigen::Vector3d::UnitY();
  return model.ShoulderInWorld(side) + r.upper * (arm.upper_arm.length * down) +
         r.fore * ((arm.forearm.length + 0.5 * arm.hand.length) * down);
}

void ForwardKinematics(const Model& model, const Pose& pose, Kinematics* out) {
  out->world_from_part[Index(PartId::kTorso)] = WorldFromTorso(model);
  out->world_from_part[Index(PartId::kHead)] = WorldFromHead(model);
  for (Side side : kSides) {
    const ArmDims& arm = model.arms[static_cast<int>(side)];
    const Eigen::Vector3d shoulder = model.ShoulderInWorld(side);
    const ArmRotations r =
        ArmLinkRotations(side, pose.segment<kDofsPerArm>(FirstDof(side)));
    const Eigen::Matrix3d& r_upper = r.upper;
    const Eigen::Matrix3d& r_fore = r.fore;
    const Eigen::Vector3d down = -Eigen::Vector3d::UnitY();
    const Eigen::Vector3d elbow =
        shoulder + r_upper * (arm.upper_arm.length * down);
    const Eigen::Vector3d wrist = elbow + r_fore * (arm.forearm.length * down);
    const Eigen::Vector3d tip = wrist + r_fore * (arm.hand.length * down);

    out->world_from_part[Index(UpperArm(side))] =
        Make(r_upper * LinkFromPart(), shoulder);
    out->world_from_part[Index(Forearm(side))] =
        Make(r_fore * LinkFromPart(), elbow);
    out->world_from_part[Index(Hand(side))] =
        Make(r_fore * LinkFromPart(), wrist);
    out->arms[static_cast<int>(side)] = {shoulder, elbow, wrist, tip};
  }
}

Kinematics ForwardKinematics(const Model& model, const Pose& pose) {
  Kinematics k;
  ForwardKinematics(model, pose, &k);
  return k;
}

}  // namespace qmocap
