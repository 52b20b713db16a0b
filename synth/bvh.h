// BVH motion capture through assimp, and retargeting to the two-arm model.
//
// Retargeting uses only joint positions, so it does not depend on the BVH's
// rest pose, rotation orders or bone lengths:
//   1. body frame per frame from the skeleton: x from the right to the left
//      shoulder, y from the root joint (the pelvis, BodyRootJoint in
//      bvh_mapping.h, unless the scene names one) towards the shoulders'
//      midpoint, made orthogonal to x, z = x cross y (forward);
//   2. upper-arm direction d_u = elbow - shoulder and forearm direction
//      d_f = wrist - elbow, both in that body frame;
//   3. closed-form inverse kinematics of kinematics.h (side sign s):
//        d_u = (s sin abd, -cos abd cos flex, cos abd sin flex)
//        abd = asin(s d_u.x), flex = atan2(d_u.z, -d_u.y)
//        elbow = angle(d_u, d_f)
//        rot from the elbow plane: g = (Rx(-flex) Rz(s abd))^T d_f
//            = (sin e sin(-s rot), -cos e, sin e cos(-s rot))
//      with rot held from the previous frame while the elbow is straight
//      and flex held while the arm points straight out sideways;
//   4. joint limits, then the residual angle between the model's limb
//      directions and the captured ones. See docs/retargeting.md.
#ifndef QMOCAP_SYNTH_BVH_H_
#define QMOCAP_SYNTH_BVH_H_

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "synth/motion.h"
#include "synth/scene.h"
#include "tracker/model/dof.h"
#include "tracker/model/model.h"

namespace qmocap::synth {

// A skeleton animation: joints in parent-before-child order.
class BvhClip {
 public:
  // Throws InputError naming the file when assimp cannot read it or it has no
  // animation. Joint names may contain spaces ("Bip01 L UpperArm", as 3ds Max
  // exports them).
  static BvhClip Load(const std::string& path);

  const std::string& file() const { return file_; }
  double duration_s() const { return duration_s_; }
  double frame_time_s() const { return frame_time_s_; }
  // assimp names an End Site "EndSite_<parent>"; IsEndSite tells them apart.
  const std::vector<std::string>& joint_names() const { return names_; }
  const std::vector<int>& parents() const { return parents_; }  // root: -1
  bool IsEndSite(int joint) const;
  std::optional<int> FindJoint(std::string_view name) const;

  // Global positions of every joint in the rest pose (the hierarchy's
  // offsets, no animation).
  void RestPositions(std::vector<Eigen::Vector3d>* out) const;

  // Global positions of every joint at `time_s` (clamped to the clip),
  // rotations interpolated by slerp between the neighbouring frames.
  void Positions(double time_s, std::vector<Eigen::Vector3d>* out) const;

 private:
  struct Track {
    std::vector<double> times;  // seconds
    std::vector<Eigen::Vector3d> positions;
    std::vector<double> rot_times;
    std::vector<Eigen::Quaterniond> rotations;
  };
  std::string file_;
  std::vector<std::string> names_;
  std::vector<int> parents_;
  std::vector<Eigen::Affine3d> rest_;  // parent_from_joint without animation
  std::vector<int> track_of_;          // -1: not animated
  std::vector<Track> tracks_;
  double duration_s_ = 0.0;
  double frame_time_s_ = 0.0;
};

struct ArmAngles {
  double flex = 0.0, abd = 0.0, rot = 0.0, elbow = 0.0;
};

// Step 3 above; directions in the body frame, any length > 0. `previous`
// supplies the angles that the directions leave undefined (rot for a
// straight elbow, flex for an arm straight out sideways) and picks between
// the two solutions (flex, abd) and (flex + pi, pi - abd): the one inside
// `limits` (when given, flex/abd/rot/elbow) and nearest `previous`.
ArmAngles RetargetArm(
    Side side, const Eigen::Vector3d& upper_dir,
    const Eigen::Vector3d& fore_dir, const ArmAngles& previous,
    const std::array<JointLimit, kDofsPerArm>* limits = nullptr);

struct RetargetedClip {
  std::vector<Pose> poses;
  std::vector<double> residual_deg;  // per frame, the worse arm
  RetargetReport report;
};

// Retargets `frames` frames at `fps` (times start_s + k speed / fps). Throws
// InputError naming `scene_file` and the mapping key when a joint is missing.
RetargetedClip RetargetClip(const BvhClip& clip, const BvhMotion& motion,
                            const Model& model, const Pose& initial, double fps,
                            int frames, const std::string& scene_file);

}  // namespace qmocap::synth

#endif  // QMOCAP_SYNTH_BVH_H_
