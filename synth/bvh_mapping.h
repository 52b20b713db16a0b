// Automatic joint mapping: which joints of a BVH skeleton are each arm's
// shoulder, elbow and wrist centres, found from the hierarchy and the joint
// names, for scenes that give no `motion.mapping` (docs/retargeting.md).
//
// Names are read after dropping a namespace (up to the last ':' or '|', as
// in "mixamorig:LeftArm"), split into words at blanks, '_', '.', '-' and
// case changes ("LeftForeArm" -> Left Fore Arm, "LHipJoint" -> L Hip Joint).
// The structure then decides, since the same word means different joints in
// different conventions ("LeftShoulder" is the glenohumeral joint in CMU's
// ASF-derived files and the clavicle in MotionBuilder's):
//   1. per side, the elbow: the one joint named like an elbow (elbow, then
//      forearm/lowerarm/loarm, then radius/ulna) with that side's marker and
//      not a twist joint;
//   2. the shoulder: the elbow's nearest ancestor that is neither a twist
//      joint nor at the elbow's own centre in the rest pose;
//   3. the wrist: the nearest joints below the elbow past twist joints and
//      joints at the elbow's centre, the one named wrist/hand preferred;
//   4. checks: sides consistent (no joint of the chain marked for the other
//      side, the shoulder not above the other arm), the shoulder not a
//      clavicle, and in the rest pose distinct shoulders, upper arm and
//      forearm of comparable non-zero length, shoulders above the root.
#ifndef QMOCAP_SYNTH_BVH_MAPPING_H_
#define QMOCAP_SYNTH_BVH_MAPPING_H_

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "synth/bvh.h"
#include "synth/scene.h"
#include "tracker/model/dof.h"

namespace qmocap::synth {

// The name after the last ':' or '|'.
std::string_view StripNamespace(std::string_view name);

// Lower-case words of a joint name (namespace dropped), split as above.
std::vector<std::string> NameWords(std::string_view name);

// The side a joint name marks: a word left/right/l/r ("Bip01 L Forearm",
// "hand_r", "L_Elbow"), a word starting with left/right ("leftarm"), or a
// single l/r glued to a body word ("lShldr", "rradius", "handl"). nullopt
// when there is no marker or both.
std::optional<Side> SideOfName(std::string_view name);

// Twist or roll helper ("LeftArmRoll", "upperarm_twist_01_l").
bool IsTwistName(std::string_view name);

// Detects the arms' joints (ArmMapping::line 0). Throws InputError(`where`,
// "key 'motion.mapping'", ...) saying what is missing or ambiguous, listing
// the clip's joints and how to give the mapping explicitly.
std::array<ArmMapping, 2> DetectArmMapping(const BvhClip& clip,
                                           const std::string& where);

// The joint the body frame's up axis starts from when the scene names no
// root: going from the BVH root towards the shoulders' lowest common
// ancestor (excluded), the first joint with two or more children that are
// not End Sites: the pelvis, where the legs branch off, so that a static
// top joint ("Reference", a world origin the actor stands away from) is
// passed over. The BVH root (0) when no such joint branches (a skeleton
// without legs).
int BodyRootJoint(const BvhClip& clip, int right_shoulder, int left_shoulder);

// The mapping as a scene writes it, names quoted where YAML needs it:
// {right: {shoulder: RightArm, elbow: RightForeArm, wrist: RightHand},
//  left: {...}, root: Hips}.
std::string MappingYaml(const std::array<ArmMapping, 2>& arms,
                        const std::string& root);

}  // namespace qmocap::synth

#endif  // QMOCAP_SYNTH_BVH_MAPPING_H_
