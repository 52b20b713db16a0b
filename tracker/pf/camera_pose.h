// Where the camera is, from the image positions of the arm joints in the
// first frame of a real video.
//
// The camera file of a video needs the camera's pose in the person's body
// frame (camera_from_world), which is hard to measure. The init file already
// gives the first frame's joint angles; given also where some joints are in
// that frame (`joints_px`), their body-frame positions follow from the model
// and the pose, and the camera pose is the one that projects them there
// (perspective-n-point with the camera file's K): Levenberg-Marquardt on the
// reprojection error in pixels, started from cameras all around the person,
// keeping the fit with the smallest error that has every joint in front.
#ifndef QMOCAP_TRACKER_PF_CAMERA_POSE_H_
#define QMOCAP_TRACKER_PF_CAMERA_POSE_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>
#include <string>

#include "tracker/model/camera.h"
#include "tracker/model/dof.h"
#include "tracker/model/model.h"

namespace qmocap::pf {

// One joint's image position: joint 0 shoulder, 1 elbow, 2 wrist, 3 hand tip
// (kJointNames) of arm `side`, in pixels (camera.h's convention).
struct JointPixel {
  Side side = Side::kRight;
  int joint = 0;
  Eigen::Vector2d px = Eigen::Vector2d::Zero();
};

// "r_shoulder", "l_hand_tip", ...
std::string JointPixelName(Side side, int joint);

struct CameraPoseFit {
  Eigen::Isometry3d camera_from_world = Eigen::Isometry3d::Identity();
  double rms_px = 0.0;  // reprojection error over the joints
  double max_px = 0.0;
  int worst = -1;  // index of the joint with the largest error
  // The smallest error of a clearly different pose (rotated by more than
  // 10 deg from the fit), or infinity; near rms_px the image does not decide.
  double runner_up_rms_px = 0.0;
};

// At least 4 joints, not all on one line in space. Throws InputError naming
// `source` and `field` when there are too few or they are degenerate.
CameraPoseFit FitCameraPose(const Model& model, const Pose& pose,
                            const Camera& intrinsics,
                            std::span<const JointPixel> joints,
                            const std::string& source,
                            const std::string& field);

}  // namespace qmocap::pf

#endif  // QMOCAP_TRACKER_PF_CAMERA_POSE_H_
