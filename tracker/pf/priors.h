// The observation-free terms of the measurement model:
//   * eq. (14), stabilisation: f_s = k_s ||x_def - x||^2 over the free DOFs,
//     x_def the model's rest pose or the last estimate;
//   * eq. (15), collision: f_c = 1 when two non-adjacent parts interpenetrate
//     by more than a margin, else 0. Arm parts are capsules (segment + the
//     larger radius); the torso is its elliptic truncated cone and the head
//     its ellipsoid, both inflated by the capsule radius. Tested pairs: the
//     forearm and hand of each arm against the torso; every arm part against
//     the head; every part of one arm against every part of the other. The
//     upper arm against the torso is adjacent (the shoulder) and not tested.
#ifndef QMOCAP_TRACKER_PF_PRIORS_H_
#define QMOCAP_TRACKER_PF_PRIORS_H_

#include <Eigen/Core>
#include <array>
#include <string>

#include "tracker/model/dof.h"
#include "tracker/model/kinematics.h"
#include "tracker/model/model.h"

namespace qmocap::pf {

inline std::array<double, kNumDofs> UniformDofWeight(double w) {
  std::array<double, kNumDofs> a;
  a.fill(w);
  return a;
}

// 1 for the two shoulder rotations, 0 for the other DOFs: eq. (14) on the
// DOFs the image tells least about.
inline std::array<double, kNumDofs> RotationDofWeight() {
  std::array<double, kNumDofs> a{};
  a[Index(Dof::kRShoulderRot)] = 1.0;
  a[Index(Dof::kLShoulderRot)] = 1.0;
  return a;
}

struct StabilisationOptions {
  double k_s = 1.0;  // eq. (14)
  // x_def of eq. (14): the model's rest_pose, the last estimate or the
  // initial pose.
  enum class Target { kRest, kLast, kInitial };
  Target target = Target::kInitial;
  // Per-DOF factors on k_s (eq. 14 with a diagonal weight; all 1 is the
  // paper's form). By default only the shoulder rotations are pulled.
  std::array<double, kNumDofs> dof_weight = RotationDofWeight();
  // Beyond-paper: a weak prior against shoulder extension (the upper arm
  // swung behind the body's coronal plane), ExtensionCost below, per free
  // arm. From a camera in front, an arm swung forward by t and one swung back
  // by t project almost alike; people gesture in front of the body. 0 = off.
  double extension_k = 20.0;
  // The charge starts where the initial pose holds the upper arm, when that
  // is behind the coronal plane, instead of at the plane itself.
  bool extension_from_init = true;
  void Check(const std::string& source = "tracker config") const;
};

// x_def of eq. (14) for `options.target`, from the candidates.
inline const Pose& StabilisationTarget(const StabilisationOptions& options,
                                       const Pose& initial, const Pose& rest,
                                       const Pose& last_estimate) {
  using Target = StabilisationOptions::Target;
  return options.target == Target::kLast      ? last_estimate
         : options.target == Target::kInitial ? initial
                                              : rest;
}

// sum_d k_s w_d (x_def,d - x_d)^2 over the free DOFs (w_d = 1: eq. 14).
double StabilisationCost(
    const Pose& pose, const Pose& x_def,
    const std::array<bool, kNumDofs>& fixed, double k_s,
    const std::array<double, kNumDofs>& weight = UniformDofWeight(1.0));

// The shoulder-extension prior of `side`: extension_k flex^2 where the upper
// arm points behind the body's coronal plane (flex < 0 below the shoulder,
// flex > 0 above it), times min(1, |cos abd| / 0.5)^2, which fades it out
// between abd = 60 deg and 90 deg (and 120 deg), where flexion turns the upper
// arm about its own axis and the image cannot tell it from rotation.
// `allowance` (radians, >= 0) moves the onset: only the part of the
// extension beyond it is charged.
double ExtensionCost(const Pose& pose, Side side, double extension_k,
                     double allowance = 0.0);

// How far the upper arm of `side` points behind the coronal plane, in the
// sense of ExtensionCost (radians; <= 0 in front of it).
double ExtensionAngle(const Pose& pose, Side side);

// The `allowance` of ExtensionCost for `side`: with
// options.extension_from_init, how far the initial pose holds that upper arm
// behind the coronal plane (0 where it is in front); else 0.
double ExtensionAllowance(const StabilisationOptions& options,
                          const Pose& initial, Side side);

struct CollisionOptions {
  // Interpenetration tolerated before f_c = 1 (metres): the model's shapes
  // are approximate and real limbs touch.
  double margin_m = 0.03;
  int torso_samples = 6;  // points per capsule tested against torso and head
  void Check(const std::string& source = "tracker config") const;
};

// Distance between segments p0-p1 and q0-q1.
double SegmentDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                       const Eigen::Vector3d& q0, const Eigen::Vector3d& q1);

enum class CollisionKind { kNone, kArmArm, kArmTorso, kArmHead };

// eq. (15): true when the pose in `kin` collides; `kind` (optional) says
// which test fired first.
bool InCollision(const Model& model, const Kinematics& kin,
                 const CollisionOptions& options,
                 CollisionKind* kind = nullptr);

}  // namespace qmocap::pf

#endif  // QMOCAP_TRACKER_PF_PRIORS_H_
