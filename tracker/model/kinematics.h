// Forward kinematics of the two-arm chain (section II): a change at part i
// moves every part after it.
//
// For an arm with side sign s (-1 right, +1 left), joint angles
// (flex, abd, rot, elbow) and Rx, Ry, Rz the right-handed rotations about the
// body axes:
//   world_from_upper_link = T(shoulder) Rx(-flex) Rz(s abd) Ry(-s rot)
//   world_from_fore_link  = world_from_upper_link T(0, -L_upper, 0) Rx(-elbow)
//   world_from_hand_link  = world_from_fore_link T(0, -L_forearm, 0)
// Each link frame has the limb along its -y axis; the part frame (limb along
// +z, see model.h) is link_from_part = Rx(+pi/2).
// So positive flex swings the arm forward, positive abd raises it sideways away
// from the body, positive rot turns it inwards (internal rotation) and positive
// elbow bends the forearm forward.
#ifndef QMOCAP_TRACKER_MODEL_KINEMATICS_H_
#define QMOCAP_TRACKER_MODEL_KINEMATICS_H_

#include <Eigen/Geometry>
#include <array>

#include "tracker/model/dof.h"
#include "tracker/model/model.h"

namespace qmocap {

struct ArmJoints {
  Eigen::Vector3d shoulder;
  Eigen::Vector3d elbow;
  Eigen::Vector3d wrist;
  Eigen::Vector3d hand_tip;
};

// Joint order used by every joints CSV: shoulder, elbow, wrist, hand_tip.
inline constexpr int kJointsPerArm = 4;
inline constexpr std::array<std::string_view, kJointsPerArm> kJointNames = {
    "shoulder", "elbow", "wrist", "hand_tip"};

inline const Eigen::Vector3d& JointOf(const ArmJoints& a, int j) {
  return j == 0 ? a.shoulder : j == 1 ? a.elbow : j == 2 ? a.wrist : a.hand_tip;
}

struct Kinematics {
  std::array<Eigen::Isometry3d, kNumParts> world_from_part;
  std::array<ArmJoints, 2> arms;  // indexed by Side
};

void ForwardKinematics(const Model& model, const Pose& pose, Kinematics* out);

// One arm's link rotations at its angles (flex, abd, rot, elbow):
// world_from_upper_link and world_from_fore_link of the chain above.
struct ArmRotations {
  Eigen::Matrix3d upper;
  Eigen::Matrix3d fore;
};
ArmRotations ArmLinkRotations(Side side, const Eigen::Vector4d& angles);

// The centre of arm `side`'s hand (the middle of its axis) at the arm's
// angles, without the rest of the model.
Eigen::Vector3d HandCentre(const Model& model, Side side,
                           const Eigen::Vector4d& angles);
Kinematics ForwardKinematics(const Model& model, const Pose& pose);

// world_from_part of the torso and head, which do not depend on the pose.
Eigen::Isometry3d WorldFromTorso(const Model& model);
Eigen::Isometry3d WorldFromHead(const Model& model);

}  // namespace qmocap

#endif  // QMOCAP_TRACKER_MODEL_KINEMATICS_H_
