// Degrees of freedom and parts of the two-arm model.
//
// Conventions shared by every module (see docs/model.md):
//   * angles are radians, lengths metres;
//   * the DOF order below is fixed and is the column order of every pose CSV;
//   * part ids below are fixed; a mask image stores part id + 1 (0 =
//   background).
#ifndef QMOCAP_TRACKER_MODEL_DOF_H_
#define QMOCAP_TRACKER_MODEL_DOF_H_

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string_view>

namespace qmocap {

inline constexpr int kNumDofs = 8;
inline constexpr int kDofsPerArm = 4;

enum class Dof : int {
  kRShoulderFlex = 0,
  kRShoulderAbd = 1,
  kRShoulderRot = 2,
  kRElbowFlex = 3,
  kLShoulderFlex = 4,
  kLShoulderAbd = 5,
  kLShoulderRot = 6,
  kLElbowFlex = 7,
};

inline constexpr std::array<std::string_view, kNumDofs> kDofNames = {
    "r_shoulder_flex", "r_shoulder_abd", "r_shoulder_rot", "r_elbow_flex",
    "l_shoulder_flex", "l_shoulder_abd", "l_shoulder_rot", "l_elbow_flex"};

// A configuration of the model: the 8 joint angles in kDofNames order.
using Pose = Eigen::Matrix<double, kNumDofs, 1>;

enum class Side : int { kRight = 0, kLeft = 1 };
inline constexpr std::array<Side, 2> kSides = {Side::kRight, Side::kLeft};

// Index of the first DOF of an arm (shoulder_flex); the arm's 4 DOFs follow in
// the order flex, abd, rot, elbow.
constexpr int FirstDof(Side side) {
  return static_cast<int>(side) * kDofsPerArm;
}

inline constexpr int kNumParts = 8;

enum class PartId : int {
  kTorso = 0,
  kHead = 1,
  kRUpperArm = 2,
  kRForearm = 3,
  kRHand = 4,
  kLUpperArm = 5,
  kLForearm = 6,
  kLHand = 7,
};

inline constexpr std::array<std::string_view, kNumParts> kPartNames = {
    "torso",  "head",        "r_upper_arm", "r_forearm",
    "r_hand", "l_upper_arm", "l_forearm",   "l_hand"};

// Parts of one arm, proximal to distal.
constexpr PartId UpperArm(Side s) {
  return s == Side::kRight ? PartId::kRUpperArm : PartId::kLUpperArm;
}
constexpr PartId Forearm(Side s) {
  return s == Side::kRight ? PartId::kRForearm : PartId::kLForearm;
}
constexpr PartId Hand(Side s) {
  return s == Side::kRight ? PartId::kRHand : PartId::kLHand;
}
// The arm a part belongs to, or nullopt for the torso and head.
constexpr std::optional<Side> ArmOf(PartId p) {
  const int i = static_cast<int>(p);
  if (i >= 2 && i <= 4) return Side::kRight;
  if (i >= 5 && i <= 7) return Side::kLeft;
  return std::nullopt;
}

constexpr int Index(Dof d) { return static_cast<int>(d); }
constexpr int Index(PartId p) { return static_cast<int>(p); }

// The index of a DOF name in kDofNames, or nullopt.
std::optional<int> DofIndex(std::string_view name);
// The index of a part name in kPartNames, or nullopt.
std::optional<int> PartIndex(std::string_view name);

}  // namespace qmocap

#endif  // QMOCAP_TRACKER_MODEL_DOF_H_
