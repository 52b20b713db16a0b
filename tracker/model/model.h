// The articulated two-arm model of section II of the paper: a fixed torso and
// head, and two arms that are kinematic chains of truncated cones.
//
// Body frame ("world"): origin midway between the two shoulder joint centres,
// +x towards the person's left, +y up, +z forward (out of the chest). The
// camera's placement is carried by Camera::camera_from_world, never by the
// model.
//
// Part frame: every part occupies 0 <= z <= length along its own +z axis.
//   * Truncated cone: cross-section at height z is an ellipse with semi-axis
//     r(z) = radius0 + (radius1 - radius0) z / length along x and
//     aspect * r(z) along y (aspect = 1: circular; radius0 = radius1:
//     cylinder).
//   * Ellipsoid: centred at (0, 0, length/2) with semi-axes radius0,
//     aspect * radius0 and length/2.
//
// Zero pose: both arms hang straight down (-y), palms facing the thighs, elbows
// straight. See docs/model.md for the axis and sign of every DOF.
#ifndef QMOCAP_TRACKER_MODEL_MODEL_H_
#define QMOCAP_TRACKER_MODEL_MODEL_H_

#include <Eigen/Core>
#include <array>
#include <string>

#include "tracker/model/dof.h"

namespace qmocap {

enum class ShapeType { kCone, kEllipsoid };

struct PartDims {
  double length = 0.0;
  double radius0 = 0.0;  // at z = 0 (the proximal end), along part x
  double radius1 = 0.0;  // at z = length (the distal end), along part x
  double aspect = 1.0;   // semi-axis along part y / semi-axis along part x
};

// The geometry of one part in its own frame (see the header comment).
struct PartShape {
  ShapeType type = ShapeType::kCone;
  PartDims dims;
};

struct ArmDims {
  PartDims upper_arm{0.29, 0.050, 0.040, 1.0};
  PartDims forearm{0.26, 0.040, 0.030, 1.0};
  PartDims hand{0.18, 0.032, 0.024, 1.0};
  ShapeType hand_shape = ShapeType::kCone;
};

struct TorsoDims {
  double top = 0.04;  // height of the torso's top above the shoulder centres
  PartDims body{0.55, 0.15, 0.13, 0.65};  // from the top downwards
};

struct HeadDims {
  double neck = 0.05;  // gap between the torso top and the head
  PartDims body{0.23, 0.075, 0.075, 1.25};  // an ellipsoid, from the neck up
};

struct JointLimit {
  double min = 0.0;
  double max = 0.0;
};

struct Model {
  // Shoulder joint centres sit at (-/+ shoulder_half_width, 0, 0): right, left.
  double shoulder_half_width = 0.20;
  TorsoDims torso;
  HeadDims head;
  std::array<ArmDims, 2> arms;  // indexed by Side

  std::array<JointLimit, kNumDofs> limits = DefaultLimits();
  // A fixed DOF keeps the value of the initial pose (one-arm scenes).
  std::array<bool, kNumDofs> fixed{};
  // The resting configuration of the stabilisation prior, eq. (14).
  Pose rest_pose = Pose::Zero();

  static std::array<JointLimit, kNumDofs> DefaultLimits();

  // Throws InputError naming `source` and the offending field.
  void Check(const std::string& source = "model") const;

  std::array<PartShape, kNumParts> Shapes() const;
  Eigen::Vector3d ShoulderInWorld(Side side) const;
  int NumFreeDofs() const;
  // Clamps every DOF to its limits.
  Pose Clamp(const Pose& pose) const;
};

}  // namespace qmocap

#endif  // QMOCAP_TRACKER_MODEL_MODEL_H_
