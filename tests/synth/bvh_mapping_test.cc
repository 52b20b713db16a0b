// Automatic BVH joint mapping: hand-written skeletons in the common naming
// conventions (with clavicles, twist joints, fingers and legs around the
// arm) are mapped to the right joints and retarget to the known angles; a
// skeleton that cannot be mapped is an error naming `motion.mapping`; the
// CMU clips map exactly as the suite's explicit mapping.
#include "synth/bvh_mapping.h"

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <functional>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "synth/scene.h"
#include "tests/synth/bvh_clips.h"
#include "tests/synth/suite_scenes.h"
#include "tracker/model/error.h"
#include "tracker/model/model.h"

namespace qmocap::synth {
namespace {

namespace fs = std::filesystem;
using testing::Channels;
using testing::ElbowRotation;
using testing::kDeg;
using testing::KnownPoses;
using testing::ShoulderRotation;

// A skeleton naming: joint names with the side written as {Side} (Left,
// Right), {side} (left, right), {S} (L, R) or {s} (l, r); "" leaves the
// joint out.
struct Skeleton {
  std::string label;
  std::string root, spine;
  std::string collar, shoulder, upper_twist, elbow, fore_twist, wrist, hand,
      finger;
  std::string hip, knee;
  bool twist_beside = false;  // twist joints beside the chain, not in it
  double forearm = 2.5;       // elbow to wrist; the upper arm is 3
  // The names the mapping must find (sides substituted like the joints).
  std::string want_shoulder, want_elbow, want_wrist;
};

void PrintTo(const Skeleton& k, std::ostream* os) { *os << k.label; }

std::string Name(const std::string& pattern, Side side) {
  const bool r = side == Side::kRight;
  std::string out = pattern;
  const std::array<std::pair<std::string, std::string>, 4> subs = {{
      {"{Side}", r ? "Right" : "Left"},
      {"{side}", r ? "right" : "left"},
      {"{S}", r ? "R" : "L"},
      {"{s}", r ? "r" : "l"},
  }};
  for (const auto& [key, value] : subs) {
    for (std::size_t at = out.find(key); at != std::string::npos;
         at = out.find(key)) {
      out.replace(at, key.size(), value);
    }
  }
  return out;
}

// Writes a BVH of `k` whose frames hold `poses`: the rest pose has the arms
// hanging down, the shoulder joint carries the model's shoulder rotation
// and the elbow joint the elbow flexion; every other joint (collar, twist,
// hand) has rotation channels at zero, so a mapping that picks another
// joint gets other angles.
std::string MakeBvh(const Skeleton& k, const std::vector<Pose>& poses) {
  struct Joint {
    std::string name;
    Eigen::Vector3d offset;
    int parent;
    Side side;
    int role;  // 1 shoulder, 2 elbow, 0 other
  };
  std::vector<Joint> joints;
  auto add = [&](const std::string& name, const Eigen::Vector3d& offset,
                 int parent, Side side, int role = 0) {
    joints.push_back({name, offset, parent, side, role});
    return static_cast<int>(joints.size()) - 1;
  };
  const int root = add(k.root, Eigen::Vector3d::Zero(), -1, Side::kRight);
  const int spine = add(k.spine, {0, 5, 0}, root, Side::kRight);
  add("Neck", {0, 1.5, 0}, spine, Side::kRight);
  for (const Side side : kSides) {
    const double x = side == Side::kRight ? -2.0 : 2.0;
    auto name = [&](const std::string& pattern) { return Name(pattern, side); };
    int at = spine;
    Eigen::Vector3d to_shoulder(x, 1, 0);
    if (!k.collar.empty()) {
      at = add(name(k.collar), {0.4 * x, 1, 0}, at, side);
      to_shoulder = {0.6 * x, 0, 0};
    }
    const int shoulder = add(name(k.shoulder), to_shoulder, at, side, 1);
    at = shoulder;
    Eigen::Vector3d to_elbow(0, -3, 0);
    if (!k.upper_twist.empty()) {
      const int t = add(name(k.upper_twist), {0, -1.5, 0}, at, side);
      if (!k.twist_beside) {
        at = t;
        to_elbow = {0, -1.5, 0};
      }
    }
    const int elbow = add(name(k.elbow), to_elbow, at, side, 2);
    at = elbow;
    Eigen::Vector3d to_wrist(0, -k.forearm, 0);
    if (!k.fore_twist.empty()) {
      const int t = add(name(k.fore_twist), {0, -0.5 * k.forearm, 0}, at, side);
      if (!k.twist_beside) {
        at = t;
        to_wrist = {0, -0.5 * k.forearm, 0};
      }
    }
    at = add(name(k.wrist), to_wrist, at, side);
    if (!k.hand.empty()) at = add(name(k.hand), {0, -0.3, 0}, at, side);
    if (!k.finger.empty()) add(name(k.finger), {0, -0.5, 0}, at, side);
    if (!k.hip.empty()) {
      const int hip = add(name(k.hip), {0.5 * x, -0.5, 0}, root, side);
      add(name(k.knee), {0, -4, 0}, hip, side);
    }
  }

  std::ostringstream b;
  b.precision(10);
  std::vector<int> order;  // depth first, as the file lists the joints
  std::function<void(int, int)> write = [&](int j, int depth) {
    const std::string pad(2 * depth, ' ');
    order.push_back(j);
    b << pad << (j == root ? "ROOT " : "JOINT ") << joints[j].name << "\n"
      << pad << "{\n"
      << pad << "  OFFSET " << joints[j].offset.transpose() << "\n"
      << pad << "  CHANNELS "
      << (j == root ? "6 Xposition Yposition Zposition " : "3 ")
      << "Zrotation Yrotation Xrotation\n";
    bool leaf = true;
    for (int c = 0; c < static_cast<int>(joints.size()); ++c) {
      if (joints[c].parent != j) continue;
      write(c, depth + 1);
      leaf = false;
    }
    if (leaf) {
      b << pad << "  End Site\n"
        << pad << "  {\n"
        << pad << "    OFFSET 0 -0.5 0\n"
        << pad << "  }\n";
    }
    b << pad << "}\n";
  };
  b << "HIERARCHY\n";
  write(root, 0);
  b << "MOTION\nFrames: " << poses.size() << "\nFrame Time: 0.05\n";
  for (const Pose& p : poses) {
    for (const int j : order) {
      const int d = FirstDof(joints[j].side);
      if (j == root) {
        b << "0 30 0 0 0 0";
      } else if (joints[j].role == 1) {
        b << " "
          << Channels(
                 ShoulderRotation(joints[j].side, p[d], p[d + 1], p[d + 2]));
      } else if (joints[j].role == 2) {
        b << " " << Channels(ElbowRotation(p[d + 3]));
      } else {
        b << " 0 0 0";
      }
    }
    b << "\n";
  }
  return b.str();
}

std::string WriteFile(const std::string& name, const std::string& text) {
  return testing::WriteTestFile("qmocap_synth_bvh_mapping_test", name, text);
}

BvhMotion AutoMotion(const std::string& file) {
  BvhMotion m;
  m.file = file;
  m.auto_mapping = true;
  m.mapping_line = 7;
  return m;
}

// Skeleton fields: label, root, spine, collar, shoulder, upper_twist, elbow,
// fore_twist, wrist, hand, finger, hip, knee, twist_beside, forearm, and the
// wanted shoulder, elbow, wrist.
const Skeleton kCmuAsfDerived{
    "CmuAsfDerived",  "Hips",       "Chest",       "{Side}Collar",
    "{Side}Shoulder", "",           "{Side}Elbow", "",
    "{Side}Wrist",    "{s}hand",    "{S}Fingers",  "{Side}Hip",
    "{Side}Knee",     false,        2.5,           "{Side}Shoulder",
    "{Side}Elbow",    "{Side}Wrist"};
const Skeleton kMotionBuilder{"MotionBuilder",
                              "Hips",
                              "Spine",
                              "{Side}Shoulder",
                              "{Side}Arm",
                              "",
                              "{Side}ForeArm",
                              "",
                              "{Side}Hand",
                              "",
                              "{Side}HandIndex1",
                              "{Side}UpLeg",
                              "{Side}Leg",
                              false,
                              2.5,
                              "{Side}Arm",
                              "{Side}ForeArm",
                              "{Side}Hand"};
const Skeleton kMotionBuilderRolls{"MotionBuilderRollJoints",
                                   "Hips",
                                   "Spine",
                                   "{Side}Shoulder",
                                   "{Side}Arm",
                                   "{Side}ArmRoll",
                                   "{Side}ForeArm",
                                   "{Side}ForeArmRoll",
                                   "{Side}Hand",
                                   "",
                                   "{Side}HandThumb1",
                                   "{Side}UpLeg",
                                   "{Side}Leg",
                                   false,
                                   2.5,
                                   "{Side}Arm",
                                   "{Side}ForeArm",
                                   "{Side}Hand"};
const Skeleton kMixamo{"Mixamo",
                       "mixamorig:Hips",
                       "mixamorig:Spine",
                       "mixamorig:{Side}Shoulder",
                       "mixamorig:{Side}Arm",
                       "",
                       "mixamorig:{Side}ForeArm",
                       "",
                       "mixamorig:{Side}Hand",
                       "",
                       "mixamorig:{Side}HandIndex1",
                       "mixamorig:{Side}UpLeg",
                       "mixamorig:{Side}Leg",
                       false,
                       2.5,
                       "mixamorig:{Side}Arm",
                       "mixamorig:{Side}ForeArm",
                       "mixamorig:{Side}Hand"};
const Skeleton kMaxBiped{"MaxBiped",
                         "Bip01",
                         "Bip01 Spine",
                         "Bip01 {S} Clavicle",
                         "Bip01 {S} UpperArm",
                         "Bip01 {S} UpArmTwist",
                         "Bip01 {S} Forearm",
                         "Bip01 {S} ForeTwist",
                         "Bip01 {S} Hand",
                         "",
                         "Bip01 {S} Finger0",
                         "Bip01 {S} Thigh",
                         "Bip01 {S} Calf",
                         true,
                         2.5,
                         "Bip01 {S} UpperArm",
                         "Bip01 {S} Forearm",
                         "Bip01 {S} Hand"};
const Skeleton kPoser{
    "PoserHahne", "hip", "abdomen", "{s}Collar", "{s}Shldr",   "",
    "{s}ForeArm", "",    "{s}Hand", "",          "{s}Index1",  "{s}Thigh",
    "{s}Shin",    false, 2.5,       "{s}Shldr",  "{s}ForeArm", "{s}Hand"};
const Skeleton kAsfBones{
    "AsfBones",  "root", "lowerback", "{s}clavicle", "{s}humerus", "",
    "{s}radius", "",     "{s}wrist",  "{s}hand",     "{s}fingers", "{s}femur",
    "{s}tibia",  false,  2.5,         "{s}humerus",  "{s}radius",  "{s}wrist"};
const Skeleton kUnreal{"Unreal",
                       "pelvis",
                       "spine_01",
                       "clavicle_{s}",
                       "upperarm_{s}",
                       "upperarm_twist_01_{s}",
                       "lowerarm_{s}",
                       "lowerarm_twist_01_{s}",
                       "hand_{s}",
                       "",
                       "index_01_{s}",
                       "thigh_{s}",
                       "calf_{s}",
                       true,
                       2.5,
                       "upperarm_{s}",
                       "lowerarm_{s}",
                       "hand_{s}"};
const Skeleton kBlender{"Blender",
                        "hips",
                        "spine",
                        "shoulder.{S}",
                        "upper_arm.{S}",
                        "",
                        "forearm.{S}",
                        "",
                        "hand.{S}",
                        "",
                        "f_index.01.{S}",
                        "thigh.{S}",
                        "shin.{S}",
                        false,
                        2.5,
                        "upper_arm.{S}",
                        "forearm.{S}",
                        "hand.{S}"};
const Skeleton kSmpl{"Smpl",         "Pelvis",   "Spine3",    "{S}_Collar",
                     "{S}_Shoulder", "",         "{S}_Elbow", "",
                     "{S}_Wrist",    "{S}_Hand", "",          "{S}_Hip",
                     "{S}_Knee",     false,      2.5,         "{S}_Shoulder",
                     "{S}_Elbow",    "{S}_Wrist"};
const Skeleton kSmplLower{"SmplLowerCase",
                          "pelvis",
                          "spine3",
                          "{side}_collar",
                          "{side}_shoulder",
                          "",
                          "{side}_elbow",
                          "",
                          "{side}_wrist",
                          "{side}_hand",
                          "",
                          "{side}_hip",
                          "{side}_knee",
                          false,
                          2.5,
                          "{side}_shoulder",
                          "{side}_elbow",
                          "{side}_wrist"};
const Skeleton kDaz{"DazBendTwist",
                    "hip",
                    "abdomenLower",
                    "{s}Collar",
                    "{s}ShldrBend",
                    "{s}ShldrTwist",
                    "{s}ForearmBend",
                    "{s}ForearmTwist",
                    "{s}Hand",
                    "",
                    "{s}Index1",
                    "{s}Thigh",
                    "{s}Shin",
                    false,
                    2.5,
                    "{s}ShldrBend",
                    "{s}ForearmBend",
                    "{s}Hand"};
const Skeleton kSidePrefix{"SidePrefix",
                           "torso",
                           "spine",
                           "",
                           "{s}_shoulder",
                           "",
                           "{s}_elbow",
                           "",
                           "{s}_wrist",
                           "",
                           "",
                           "",
                           "",
                           false,
                           2.5,
                           "{s}_shoulder",
                           "{s}_elbow",
                           "{s}_wrist"};

// OptiTrack Motive: clavicle LShoulder, then LUArm, LFArm, LHand.
const Skeleton kMotive{"OptiTrackMotive", "Hip",    "Ab",      "{S}Shoulder",
                       "{S}UArm",         "",       "{S}FArm", "",
                       "{S}Hand",         "",       "",        "{S}Thigh",
                       "{S}Shin",         false,    2.5,       "{S}UArm",
                       "{S}FArm",         "{S}Hand"};
const Skeleton kXsens{"XsensMvn",
                      "Pelvis",
                      "T8",
                      "{Side}Shoulder",
                      "{Side}UpperArm",
                      "",
                      "{Side}ForeArm",
                      "",
                      "{Side}Hand",
                      "",
                      "",
                      "{Side}UpperLeg",
                      "{Side}LowerLeg",
                      false,
                      2.5,
                      "{Side}UpperArm",
                      "{Side}ForeArm",
                      "{Side}Hand"};
const Skeleton kUnityHumanoid{"UnityHumanoid",
                              "Hips",
                              "Spine",
                              "{Side}Shoulder",
                              "{Side}UpperArm",
                              "",
                              "{Side}LowerArm",
                              "",
                              "{Side}Hand",
                              "",
                              "{Side}IndexProximal",
                              "{Side}UpperLeg",
                              "{Side}LowerLeg",
                              false,
                              2.5,
                              "{Side}UpperArm",
                              "{Side}LowerArm",
                              "{Side}Hand"};
const Skeleton kKinect{"Kinect",
                       "SpineBase",
                       "SpineShoulder",
                       "",
                       "Shoulder{Side}",
                       "",
                       "Elbow{Side}",
                       "",
                       "Wrist{Side}",
                       "Hand{Side}",
                       "HandTip{Side}",
                       "Hip{Side}",
                       "Knee{Side}",
                       false,
                       2.5,
                       "Shoulder{Side}",
                       "Elbow{Side}",
                       "Wrist{Side}"};
// MakeHuman: the upper arm and forearm in two segments each, the second
// not named a twist.
const Skeleton kMakeHuman{"MakeHuman",
                          "root",
                          "spine01",
                          "clavicle.{S}",
                          "upperarm01.{S}",
                          "upperarm02.{S}",
                          "lowerarm01.{S}",
                          "lowerarm02.{S}",
                          "wrist.{S}",
                          "",
                          "finger1-1.{S}",
                          "upperleg01.{S}",
                          "lowerleg01.{S}",
                          false,
                          2.5,
                          "upperarm01.{S}",
                          "lowerarm01.{S}",
                          "wrist.{S}"};

class AutoMapping : public ::testing::TestWithParam<Skeleton> {};

TEST_P(AutoMapping, FindsTheJointsAndRetargetsTheKnownAngles) {
  const Skeleton& k = GetParam();
  const std::vector<Pose> poses = KnownPoses();
  const std::string file = WriteFile("clip.bvh", MakeBvh(k, poses));
  const BvhClip clip = BvhClip::Load(file);
  const std::array<ArmMapping, 2> m = DetectArmMapping(clip, "scene.yaml");
  for (const Side side : kSides) {
    const ArmMapping& a = m[static_cast<int>(side)];
    EXPECT_EQ(a.shoulder, Name(k.want_shoulder, side));
    EXPECT_EQ(a.elbow, Name(k.want_elbow, side));
    EXPECT_EQ(a.wrist, Name(k.want_wrist, side));
  }
  const RetargetedClip r =
      RetargetClip(clip, AutoMotion(file), Model(), Pose::Zero(), 20.0,
                   static_cast<int>(poses.size()), "scene.yaml");
  EXPECT_TRUE(r.report.auto_mapping);
  EXPECT_EQ(r.report.root, k.root);
  EXPECT_EQ(r.report.arms[0].elbow, m[0].elbow);
  ASSERT_EQ(r.poses.size(), poses.size());
  for (std::size_t f = 0; f < poses.size(); ++f) {
    for (int d = 0; d < kNumDofs; ++d) {
      EXPECT_NEAR(r.poses[f][d] / kDeg, poses[f][d] / kDeg, 0.5)
          << "frame " << f << " " << kDofNames[d];
    }
    EXPECT_LT(r.residual_deg[f], 0.5);
  }
}

INSTANTIATE_TEST_SUITE_P(Namings, AutoMapping,
                         ::testing::Values(kCmuAsfDerived, kMotionBuilder,
                                           kMotionBuilderRolls, kMixamo,
                                           kMaxBiped, kPoser, kAsfBones,
                                           kUnreal, kBlender, kSmpl, kSmplLower,
                                           kDaz, kSidePrefix, kMotive, kXsens,
                                           kUnityHumanoid, kKinect, kMakeHuman),
                         [](const ::testing::TestParamInfo<Skeleton>& param) {
                           return param.param.label;
                         });

TEST(JointNames, WordsAndSides) {
  EXPECT_EQ(NameWords("mixamorig:LeftForeArm"),
            (std::vector<std::string>{"left", "fore", "arm"}));
  EXPECT_EQ(NameWords("LHipJoint"),
            (std::vector<std::string>{"l", "hip", "joint"}));
  EXPECT_EQ(NameWords("Bip01 R Finger0Nub"),
            (std::vector<std::string>{"bip01", "r", "finger0", "nub"}));
  EXPECT_EQ(StripNamespace("a|b:c|RightHand"), "RightHand");
  const std::vector<std::pair<std::string, std::optional<Side>>> cases = {
      {"LeftArm", Side::kLeft},         {"RightForeArm", Side::kRight},
      {"Bip01 L Forearm", Side::kLeft}, {"lShldr", Side::kLeft},
      {"rradius", Side::kRight},        {"lowerarm_r", Side::kRight},
      {"forearm.L", Side::kLeft},       {"L_Elbow", Side::kLeft},
      {"right_shoulder", Side::kRight}, {"upperarm_twist_01_l", Side::kLeft},
      {"leftarm", Side::kLeft},         {"mixamorig:RightHand", Side::kRight},
      {"radius", std::nullopt},         {"lowerarm", std::nullopt},
      {"lowerback", std::nullopt},      {"Spine", std::nullopt},
      {"Left_r", std::nullopt},         {"ring_01", std::nullopt},
      {"LUArm", Side::kLeft},           {"RFArm", Side::kRight},
      {"Reference", std::nullopt},      {"Root", std::nullopt},
      {"ElbowLeft", Side::kLeft},       {"upperarm02.R", Side::kRight},
  };
  for (const auto& [name, side] : cases) {
    EXPECT_EQ(SideOfName(name), side) << name;
  }
  for (const std::string twist :
       {"LeftArmRoll", "LeftForeArmRoll", "upperarm_twist_01_l",
        "Bip01 L ForeTwist", "lForearmTwist", "rightforearmroll"}) {
    EXPECT_TRUE(IsTwistName(twist)) << twist;
  }
  for (const std::string plain :
       {"LeftForeArm", "ArmController", "lForearmBend", "hand_l"}) {
    EXPECT_FALSE(IsTwistName(plain)) << plain;
  }
}

// Detection must fail with `reason` in the message, naming the key.
void ExpectNoMapping(const Skeleton& k, const std::string& reason) {
  const std::string file = WriteFile("bad.bvh", MakeBvh(k, KnownPoses()));
  try {
    RetargetClip(BvhClip::Load(file), AutoMotion(file), Model(), Pose::Zero(),
                 20.0, 2, "scene.yaml");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("scene.yaml:7"), std::string::npos) << msg;
    EXPECT_NE(msg.find("key 'motion.mapping'"), std::string::npos) << msg;
    EXPECT_NE(msg.find(file), std::string::npos) << msg;
    EXPECT_NE(msg.find(reason), std::string::npos) << msg;
    EXPECT_NE(msg.find("(joints: " + k.root + ", "), std::string::npos) << msg;
    EXPECT_NE(msg.find("give them explicitly"), std::string::npos) << msg;
    EXPECT_EQ(msg.find("EndSite"), std::string::npos) << msg;
  }
}

TEST(AutoMappingFails, UnrecognisableNames) {
  Skeleton k = kCmuAsfDerived;
  k.collar = "{S}1";
  k.shoulder = "{S}2";
  k.elbow = "{S}3";
  k.wrist = "{S}4";
  k.hand = k.finger = "";
  ExpectNoMapping(k, "no right elbow");
}

TEST(AutoMappingFails, NoSideMarkers) {
  Skeleton k = kCmuAsfDerived;  // both arms: Collar/Shoulder/Elbow/Wrist
  k.collar = "Collar";
  k.shoulder = "Shoulder";
  k.elbow = "Elbow";
  k.wrist = "Wrist";
  k.hand = k.finger = k.hip = "";
  ExpectNoMapping(k, "no right elbow");
}

TEST(AutoMappingFails, TwoRightElbows) {
  Skeleton k = kMotionBuilder;
  k.elbow = "RightForeArm";  // the left arm mislabelled
  ExpectNoMapping(k,
                  "several joints could be the right elbow: "
                  "'RightForeArm', 'RightForeArm'");
}

TEST(AutoMappingFails, ClavicleRightAboveTheElbow) {
  Skeleton k = kUnreal;
  k.shoulder = "clavicle2_{s}";  // no upper-arm joint between
  k.collar = "";
  k.upper_twist = "";
  ExpectNoMapping(k, "a clavicle: no upper-arm joint between them");
}

TEST(AutoMappingFails, TwoJointsBelowTheElbow) {
  Skeleton k = kMotionBuilder;
  k.wrist = "{Side}Pad";
  k.fore_twist = "{Side}Marker";  // beside the chain, not a twist joint
  k.twist_beside = true;
  k.finger = "";
  ExpectNoMapping(k, "could be the wrist: 'RightMarker', 'RightPad'");
}

TEST(AutoMappingFails, WristOfTheOtherSide) {
  Skeleton k = kMotionBuilder;
  k.wrist = "LeftHand";
  k.finger = "";
  ExpectNoMapping(k, "holds 'LeftHand', marked left");
}

TEST(AutoMappingFails, ImplausibleForearm) {
  Skeleton k = kMotionBuilder;
  k.forearm = 0.2;  // a wrist at the elbow's end site, say
  ExpectNoMapping(k,
                  "implausible right arm 'RightArm' -> 'RightForeArm' -> "
                  "'RightHand' in the rest pose");
}

TEST(AutoMapping, SpacedNamesKeepTheirSpaces) {
  const std::string file =
      WriteFile("max.bvh", MakeBvh(kMaxBiped, KnownPoses()));
  const BvhClip clip = BvhClip::Load(file);
  EXPECT_TRUE(clip.FindJoint("Bip01 L UpperArm"));
  EXPECT_TRUE(clip.FindJoint("EndSite_Bip01 L Finger0"));
  EXPECT_EQ(clip.joint_names()[0], "Bip01");
}

// A static top joint at the world origin ("Reference", as some exporters
// write) with the actor standing away from it: the body frame starts from
// the pelvis, where the legs branch off, and not from that joint, which
// would tilt the frame's up axis towards the origin.
TEST(AutoMapping, StaticReferenceRootAboveTheHipsIsPassedOver) {
  const std::vector<Pose> poses = KnownPoses();
  const std::string inner = MakeBvh(kCmuAsfDerived, poses);
  // Re-root: ROOT Hips becomes JOINT Hips under ROOT Reference, and every
  // frame gains Reference's six channels (all zero) in front. The hips move
  // 20 units to the side and 15 forward (the shoulders are 4 apart).
  std::istringstream in(inner);
  std::ostringstream out;
  std::string line;
  bool motion = false;
  int frame_lines = 0;
  while (std::getline(in, line)) {
    if (line == "HIERARCHY") {
      out << line << "\nROOT Reference\n{\n  OFFSET 0 0 0\n  CHANNELS 6 "
          << "Xposition Yposition Zposition Zrotation Yrotation Xrotation\n";
      continue;
    }
    if (line.rfind("ROOT ", 0) == 0) {
      out << "JOINT " << line.substr(5) << "\n";
      continue;
    }
    if (line == "MOTION") {
      out << "}\n" << line << "\n";
      motion = true;
      continue;
    }
    if (motion && line.rfind("0 30 0 ", 0) == 0) {
      out << "0 0 0 0 0 0 20 30 15 " << line.substr(7) << "\n";
      ++frame_lines;
      continue;
    }
    out << line << "\n";
  }
  ASSERT_EQ(frame_lines, static_cast<int>(poses.size()));
  const std::string file = WriteFile("reference.bvh", out.str());
  const BvhClip clip = BvhClip::Load(file);
  ASSERT_EQ(clip.joint_names()[0], "Reference");
  const std::optional<int> hips = clip.FindJoint("Hips");
  ASSERT_TRUE(hips);
  const std::optional<int> rs = clip.FindJoint("RightShoulder");
  const std::optional<int> ls = clip.FindJoint("LeftShoulder");
  ASSERT_TRUE(rs && ls);
  EXPECT_EQ(BodyRootJoint(clip, *rs, *ls), *hips);
  const RetargetedClip r =
      RetargetClip(clip, AutoMotion(file), Model(), Pose::Zero(), 20.0,
                   static_cast<int>(poses.size()), "scene.yaml");
  EXPECT_EQ(r.report.root, "Hips");
  ASSERT_EQ(r.poses.size(), poses.size());
  for (std::size_t f = 0; f < poses.size(); ++f) {
    for (int d = 0; d < kNumDofs; ++d) {
      EXPECT_NEAR(r.poses[f][d] / kDeg, poses[f][d] / kDeg, 0.5)
          << "frame " << f << " " << kDofNames[d];
    }
  }
  // Naming the static joint as the root tilts the body frame by about
  // 35 deg (the hips 25 units from the origin, the shoulders 36 up), and
  // the angles with it.
  BvhMotion given = AutoMotion(file);
  given.root = "Reference";
  const RetargetedClip tilted =
      RetargetClip(clip, given, Model(), Pose::Zero(), 20.0,
                   static_cast<int>(poses.size()), "scene.yaml");
  double worst = 0.0;
  for (std::size_t f = 0; f < poses.size(); ++f) {
    worst = std::max(worst, (tilted.poses[f] - poses[f]).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(worst / kDeg, 10.0);
  // A skeleton whose root has the spine as its only child (no legs): the
  // BVH root.
  Skeleton legless = kCmuAsfDerived;
  legless.hip = "";
  legless.knee = "";
  const BvhClip no_legs =
      BvhClip::Load(WriteFile("no_legs.bvh", MakeBvh(legless, poses)));
  const std::array<ArmMapping, 2> m = DetectArmMapping(no_legs, "s.yaml");
  EXPECT_EQ(BodyRootJoint(no_legs, *no_legs.FindJoint(m[0].shoulder),
                          *no_legs.FindJoint(m[1].shoulder)),
            0);
}

TEST(AutoMapping, LoggedMappingReadsBackAsTheSameExplicitMapping) {
  for (const Skeleton& k : {kMaxBiped, kMixamo, kCmuAsfDerived}) {
    const std::string bvh = WriteFile("clip.bvh", MakeBvh(k, KnownPoses()));
    const BvhClip clip = BvhClip::Load(bvh);
    const std::array<ArmMapping, 2> m = DetectArmMapping(clip, "s.yaml");
    const std::string yaml = MappingYaml(m, k.root);
    const std::string scene = WriteFile(
        "scene.yaml",
        "motion:\n  type: bvh\n  file: clip.bvh\n  mapping: " + yaml + "\n");
    const BvhMotion read = LoadScene(scene).motion.bvh;
    EXPECT_FALSE(read.auto_mapping) << yaml;
    EXPECT_EQ(read.root, k.root) << yaml;
    for (int a = 0; a < 2; ++a) {
      EXPECT_EQ(read.arms[a].shoulder, m[a].shoulder) << yaml;
      EXPECT_EQ(read.arms[a].elbow, m[a].elbow) << yaml;
      EXPECT_EQ(read.arms[a].wrist, m[a].wrist) << yaml;
    }
  }
}

// The real CMU clips: the detected joints are exactly those of the suite's
// explicit mapping (scenes/suite/mocap_cmu_131.yaml), the root is its root.
TEST(AutoMapping, CmuClipsMapAsTheSuiteScene) {
  const Scene explicit_scene =
      LoadScene((testing::SuiteDir() / "mocap_cmu_131.yaml").string());
  const BvhMotion& want = explicit_scene.motion.bvh;
  ASSERT_FALSE(want.auto_mapping);
  for (const char* name : {"cmu_131_03.bvh", "cmu_102_01.bvh"}) {
    const fs::path file =
        fs::path(QMOCAP_SOURCE_DIR) / "scenes" / "motion" / name;
    const BvhClip clip = BvhClip::Load(file.string());
    const std::array<ArmMapping, 2> m = DetectArmMapping(clip, "s.yaml");
    for (int a = 0; a < 2; ++a) {
      EXPECT_EQ(m[a].shoulder, want.arms[a].shoulder) << name;
      EXPECT_EQ(m[a].elbow, want.arms[a].elbow) << name;
      EXPECT_EQ(m[a].wrist, want.arms[a].wrist) << name;
    }
    EXPECT_EQ(clip.joint_names()[0], want.root) << name;
    // And the retargeted poses are the same.
    BvhMotion automatic = want;
    automatic.file = file.string();
    automatic.auto_mapping = true;
    automatic.arms = {};
    automatic.root = "";
    BvhMotion given = want;
    given.file = file.string();
    const RetargetedClip ra =
        RetargetClip(clip, automatic, Model(), Pose::Zero(), 15.0, 20, "s");
    const RetargetedClip rg =
        RetargetClip(clip, given, Model(), Pose::Zero(), 15.0, 20, "s");
    ASSERT_EQ(ra.poses.size(), rg.poses.size());
    for (std::size_t f = 0; f < ra.poses.size(); ++f) {
      EXPECT_EQ(ra.poses[f], rg.poses[f]) << name << " frame " << f;
    }
  }
}

}  // namespace
}  // namespace qmocap::synth
