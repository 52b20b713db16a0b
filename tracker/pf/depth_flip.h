// Kinematic depth flips of one arm (after Sminchisescu and Triggs, "Kinematic
// jump processes for monocular 3D human tracking", CVPR 2003).
//
// Seen through one camera, a limb of known length whose near end is fixed can
// point towards or away from the camera: its far joint lies on the viewing ray
// through its image at one of two depths, and both project alike. For an arm
// (shoulder S fixed, elbow E, wrist W) that gives up to three other poses with
// the same image of E and W:
//   * forearm flip: W moved along the ray C-W to the other point at distance
//     L_forearm from E;
//   * upper-arm flip: E moved along the ray C-E to the other point at
//     distance L_upper from S, and W put on its ray at distance L_forearm
//     from the new E (two roots, so two poses).
// A particle filter that only diffuses locally cannot cross from one such
// mode to the other (the poses in between fit the image badly); proposing the
// flips lets the likelihood choose.
//
// The joint angles of a flipped arm come from the inverse of the rotation
// chain of tracker/model/kinematics.h; flips outside the joint limits are
// dropped.
#ifndef QMOCAP_TRACKER_PF_DEPTH_FLIP_H_
#define QMOCAP_TRACKER_PF_DEPTH_FLIP_H_

#include <Eigen/Core>
#include <array>
#include <optional>

#include "tracker/model/dof.h"
#include "tracker/model/model.h"

namespace qmocap::pf {

// The four angles of one arm: flex, abd, rot, elbow (radians).
using ArmAngles = Eigen::Matrix<double, kDofsPerArm, 1>;

// Joint angles that put the arm's elbow and wrist at the given body-frame
// points (each at its link length from the previous joint, up to rounding).
// Of the two shoulder solutions, (flex, abd) and (flex + pi, pi - abd), the
// one on the branch of `near` is taken (cos abd >= 0 or < 0); with a straight
// arm the rotation is undetermined and `near`'s is kept. nullopt where that
// solution is outside the joint limits.
std::optional<ArmAngles> ArmInverseKinematics(const Model& model, Side side,
                                              const Eigen::Vector3d& elbow,
                                              const Eigen::Vector3d& wrist,
                                              const ArmAngles& near);

enum class FlipKind { kForearm, kUpperArm };

struct ArmFlips {
  std::array<ArmAngles, 3> angles;
  std::array<FlipKind, 3> kind{};
  int count = 0;
};

// The depth flips of arm `side` of `pose` as seen from `camera_in_world` (the
// camera centre in the body frame): forearm flip first, then the upper-arm
// flips; only those within the joint limits. No heap allocation.
ArmFlips DepthFlips(const Model& model, const Pose& pose, Side side,
                    const Eigen::Vector3d& camera_in_world);

}  // namespace qmocap::pf

#endif  // QMOCAP_TRACKER_PF_DEPTH_FLIP_H_
