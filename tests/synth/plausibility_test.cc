// The suite's ground truth is physically possible: in no frame of a scripted
// suite scene does an arm pass through the other arm, the torso or the head,
// by the tracker's own collision test (eq. 15, tracker/pf/priors.h) with its
// default tolerance. A scene that breaks this makes the tracker's collision
// term penalise the true pose. Motion-capture scenes replay a real person on
// the model's approximate body, where a hand may graze the torso model: they
// may touch it in at most 5% of their frames (CMU 131_03: 2 of 150).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "synth/motion.h"
#include "synth/scene.h"
#include "tests/synth/suite_scenes.h"
#include "tracker/model/kinematics.h"
#include "tracker/pf/priors.h"

namespace qmocap::synth {
namespace {

namespace fs = std::filesystem;

const char* KindName(pf::CollisionKind kind) {
  switch (kind) {
    case pf::CollisionKind::kArmArm:
      return "arm-arm";
    case pf::CollisionKind::kArmTorso:
      return "arm-torso";
    case pf::CollisionKind::kArmHead:
      return "arm-head";
    case pf::CollisionKind::kNone:
      break;
  }
  return "none";
}

TEST(SuitePlausibility, NoSceneInterpenetrates) {
  int scenes = 0;
  for (const fs::path& path : testing::SuiteScenes()) {
    const Scene scene = LoadScene(path.string());
    const MotionSource motion(scene, scene.frames);
    const pf::CollisionOptions options;
    int colliding = 0;
    int first = -1;
    pf::CollisionKind first_kind = pf::CollisionKind::kNone;
    for (int f = 0; f < scene.frames; ++f) {
      const Kinematics kin =
          ForwardKinematics(scene.model, motion.At(f / scene.fps));
      pf::CollisionKind kind = pf::CollisionKind::kNone;
      if (pf::InCollision(scene.model, kin, options, &kind)) {
        if (first < 0) {
          first = f;
          first_kind = kind;
        }
        ++colliding;
      }
    }
    const int allowed =
        scene.motion.type == MotionType::kBvh ? scene.frames / 20 : 0;
    EXPECT_LE(colliding, allowed)
        << path.filename().string() << ": " << colliding << " of "
        << scene.frames << " frames collide, the first at frame " << first
        << " (" << KindName(first_kind) << ")";
    ++scenes;
  }
  EXPECT_GE(scenes, 8);
}

}  // namespace
}  // namespace qmocap::synth
