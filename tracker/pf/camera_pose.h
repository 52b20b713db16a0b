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
#include <array>
#include <optional>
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

// What is known of how the camera is turned, for placing it from joints:
// the downward tilt of its optical axis and the roll of its image rows
// (positive when a row rises to the right), radians, each within about
// `sd` (0: not known); and optionally its pan, the optical axis's direction
// about the vertical (0 when it looks along -z, at a person who faces it;
// positive when it looks towards the person's right, from their left), within
// about `pan_sd`. World up is +y of the body frame.
struct LevelPrior {
  double tilt = 0.0;
  double roll = 0.0;
  double sd = 0.0;
  std::optional<double> pan;
  double pan_sd = 0.0;
};

// At least 4 joints, not all on one line in space. Throws InputError naming
// `source` and `field` when there are too few or they are degenerate.
// With `level` the tilt and roll are held near its by a Gaussian prior.
CameraPoseFit FitCameraPose(const Model& model, const Pose& pose,
                            const Camera& intrinsics,
                            std::span<const JointPixel> joints,
                            const std::string& source, const std::string& field,
                            const std::optional<LevelPrior>& level = {});

// The lengths of JointFit::scale, in its order.
inline constexpr std::array<const char*, 4> kLengthNames = {
    "upper arm", "forearm", "hand", "shoulder width"};

// How FitToJoints fits.
struct JointFitOptions {
  bool lengths = true;  // fit the limb lengths (see below)
  // The pose's prior deviation from the given pose, radians; 0 holds it.
  double pose_sd = 0.0;
  // The lengths' prior relative deviation from the model's; 0: none.
  double length_sd = 0.0;
  bool refine_camera = false;
  std::optional<LevelPrior> level;  // with refine_camera
};

// The model fitted to the same joints by Levenberg-Marquardt: its pose, its
// limb lengths and the camera's pose, as `options` says.
//
// The lengths: the upper arm, forearm and hand lengths of `model` scaled
// (one factor per limb, the same on both arms) so that the model projects
// its joints onto `joints` through `camera`. A limb's length is fitted only
// when the joint at its distal end is given (elbow: upper arm, wrist:
// forearm, hand tip: hand). A limb's length and how far it points out of
// the image plane trade off in one view, so a length fitted at a wrong pose
// would be wrong: fit the pose with them (pose_sd > 0), and the prior
// settles what the image cannot. With length_sd > 0 the factors have a
// prior too, N(1, length_sd^2), so that a length the joints do not
// determine stays near the model's.
//
// The pose, held near `pose` by a Gaussian prior of deviation pose_sd: the
// DOFs of an arm without a joint beyond its shoulder stay as in `pose`. The
// model's fixed DOFs are fitted too (the tracker then holds them at the
// fitted values).
//
// The camera: with refine_camera its pose is refined from
// `camera.camera_from_world`, and the shoulder width stays as in the model
// (it sets the scale); a camera's tilt against the arms' flexion is what one
// view tells least, which `level` settles. Otherwise the camera is taken as
// it is and, with the lengths, the shoulder width is fitted as well when
// both shoulders are given and they determine it (1 px of error moving it by
// less than 2 %).
struct JointFit {
  Model model;  // `model` with the fitted lengths
  // Upper arm, forearm, hand, shoulder width: factors on the model's.
  std::array<double, 4> scale{1, 1, 1, 1};
  std::array<bool, 4> fitted{};
  // The standard deviation of each fitted factor for 1 px of error on every
  // joint coordinate and the pose's prior; 0 when not fitted.
  std::array<double, 4> sd_1px{};
  // Both shoulders were given with the camera known, but they are too close
  // together in the image to fit their width, which was kept.
  bool shoulders_too_close = false;
  Eigen::Isometry3d camera_from_world = Eigen::Isometry3d::Identity();
  Pose given_pose = Pose::Zero();  // `pose` as given
  Pose pose = Pose::Zero();        // the fitted pose, within the joint limits
  std::array<bool, kNumDofs> pose_fitted{};
  bool camera_refined = false;
  double rms_px = 0.0;
  double max_px = 0.0;
  int worst = -1;
};

// Throws InputError naming `source` and `field` when no length can be
// fitted or one comes out outside 0.6-1.6 times the model's.
JointFit FitToJoints(const Model& model, const Pose& pose, const Camera& camera,
                     const JointFitOptions& options,
                     std::span<const JointPixel> joints,
                     const std::string& source, const std::string& field);

}  // namespace qmocap::pf

#endif  // QMOCAP_TRACKER_PF_CAMERA_POSE_H_
