#include "tracker/pf/depth_flip.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "tracker/model/kinematics.h"

namespace qmocap::pf {
namespace {

// Angle a wrapped into (-pi, pi].
double Wrap(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

bool Within(const JointLimit& l, double v) { return v >= l.min && v <= l.max; }

// The other point of the ray from `origin` through `through` (origin !=
// through) at distance `length` from `centre`, given that `through` is one
// such point. A tangent ray gives `through` back.
Eigen::Vector3d OtherRoot(const Eigen::Vector3d& origin,
                          const Eigen::Vector3d& through,
                          const Eigen::Vector3d& centre) {
  const Eigen::Vector3d u = (through - origin).normalized();
  const double t = (through - origin).norm();
  const double b = u.dot(centre - origin);
  return origin + (2.0 * b - t) * u;
}

// The points of the ray from `origin` along unit `u` at distance `length`
// from `centre`: 0, 1 (tangent) or 2 of them, in front of the origin.
int RayRoots(const Eigen::Vector3d& origin, const Eigen::Vector3d& u,
             const Eigen::Vector3d& centre, double length,
             std::array<Eigen::Vector3d, 2>* out) {
  const Eigen::Vector3d oc = centre - origin;
  const double b = u.dot(oc);
  const double disc = b * b - oc.squaredNorm() + length * length;
  if (disc < 0.0) return 0;
  const double root = std::sqrt(disc);
  int n = 0;
  for (double t : {b - root, b + root}) {
    if (t > 0.0) (*out)[n++] = origin + t * u;
    if (root == 0.0) break;
  }
  return n;
}

}  // namespace

std::optional<ArmAngles> ArmInverseKinematics(const Model& model, Side side,
                                              const Eigen::Vector3d& elbow,
                                              const Eigen::Vector3d& wrist,
                                              const ArmAngles& near) {
  const int d0 = FirstDof(side);
  const double s = side == Side::kRight ? -1.0 : 1.0;
  const Eigen::Vector3d shoulder = model.ShoulderInWorld(side);
  const Eigen::Vector3d up_dir = (elbow - shoulder).normalized();
  const Eigen::Vector3d fore_dir = (wrist - elbow).normalized();
  // Upper arm direction (kinematics.h): Rx(-flex) Rz(s abd) (0, -1, 0) =
  // (s sin abd, -cos abd cos flex, cos abd sin flex).
  const double abd0 = std::asin(std::clamp(s * up_dir.x(), -1.0, 1.0));
  const double flex0 = std::atan2(up_dir.z(), -up_dir.y());
  // Two shoulder solutions give the same upper-arm direction: (flex, abd)
  // and (flex + pi, pi - abd). Keep the branch of `near` (the sign of
  // cos abd), so that a flip never moves a particle between the two
  // parametrisations of one direction.
  const bool principal = std::cos(near[1]) >= 0.0;
  const double flex = principal ? flex0 : Wrap(flex0 + std::numbers::pi);
  const double abd = principal ? abd0 : Wrap(std::numbers::pi - abd0);
  const double cos_elbow = std::clamp(up_dir.dot(fore_dir), -1.0, 1.0);
  const double elbow_flex = std::acos(cos_elbow);
  const Eigen::Matrix3d r_shoulder =
      (Eigen::AngleAxisd(-flex, Eigen::Vector3d::UnitX()) *
       Eigen::AngleAxisd(s * abd, Eigen::Vector3d::UnitZ()))
          .toRotationMatrix();
  // Forearm in the shoulder frame: Ry(-s rot) (0, -cos e, sin e) =
  // (sin e sin(-s rot), -cos e, sin e cos(-s rot)).
  const Eigen::Vector3d f = r_shoulder.transpose() * fore_dir;
  const double rot =
      std::sin(elbow_flex) > 1e-6 ? -s * std::atan2(f.x(), f.z()) : near[2];
  const ArmAngles a(flex, abd, rot, elbow_flex);
  for (int k = 0; k < kDofsPerArm; ++k) {
    if (!Within(model.limits[d0 + k], a[k])) return std::nullopt;
  }
  return a;
}

ArmFlips DepthFlips(const Model& model, const Pose& pose, Side side,
                    const Eigen::Vector3d& camera_in_world) {
  ArmFlips flips;
  const int d0 = FirstDof(side);
  const ArmAngles current = pose.segment<kDofsPerArm>(d0);
  Kinematics kin;
  ForwardKinematics(model, pose, &kin);
  const ArmJoints& j = kin.arms[static_cast<int>(side)];
  const double fore_length = model.arms[static_cast<int>(side)].forearm.length;
  auto add = [&](FlipKind kind, const Eigen::Vector3d& elbow,
                 const Eigen::Vector3d& wrist) {
    if (flips.count >= static_cast<int>(flips.angles.size())) return;
    const std::optional<ArmAngles> a =
        ArmInverseKinematics(model, side, elbow, wrist, current);
    if (!a) return;
    flips.angles[flips.count] = *a;
    flips.kind[flips.count] = kind;
    ++flips.count;
  };
  // Forearm flip.
  add(FlipKind::kForearm, j.elbow,
      OtherRoot(camera_in_world, j.wrist, j.elbow));
  // Upper-arm flip, the wrist kept on its viewing ray.
  const Eigen::Vector3d elbow = OtherRoot(camera_in_world, j.elbow, j.shoulder);
  std::array<Eigen::Vector3d, 2> wrists;
  const int n =
      RayRoots(camera_in_world, (j.wrist - camera_in_world).normalized(), elbow,
               fore_length, &wrists);
  for (int k = 0; k < n; ++k) add(FlipKind::kUpperArm, elbow, wrists[k]);
  return flips;
}

}  // namespace qmocap::pf
