// Scene files: every suite scene parses; bad input names the file, the key
// and the line; the motion curves and the camera rescale behave.
#include "synth/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "synth/motion.h"
#include "synth/props.h"
#include "synth/textures.h"
#include "tests/synth/suite_scenes.h"
#include "tracker/model/error.h"
#include "tracker/model/yaml_util.h"

namespace qmocap::synth {
namespace {

namespace fs = std::filesystem;

const fs::path kSuite = testing::SuiteDir();

// Writes `text` to a fresh file in a per-test folder and returns its path.
std::string WriteScene(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "qmocap_synth_scene_test" /
                       ::testing::UnitTest::GetInstance()
                           ->current_test_info()
                           ->name();  // per test: ctest runs them in parallel
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

// The message of the InputError that loading `text` throws ("" if none).
std::string LoadError(const std::string& text) {
  const std::string path = WriteScene("bad.yaml", text);
  try {
    LoadScene(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SuiteScenes, EveryScenePassesTheStrictParser) {
  int count = 0;
  for (const fs::path& path : testing::SuiteScenes()) {
    SCOPED_TRACE(path.string());
    const Scene s = LoadScene(path.string());
    EXPECT_EQ(s.camera.width, 640);
    EXPECT_EQ(s.camera.height, 480);
    EXPECT_DOUBLE_EQ(s.fps, 15.0);
    EXPECT_GE(s.frames, 150);
    EXPECT_LE(s.frames, 300);
    ++count;
  }
  EXPECT_GE(count, 8);
}

// The variants keep the base scene's motion and seed over the same
// duration; they differ in camera, frame rate, light, clothing, background,
// the person's size or camera effects only.
TEST(VariantScenes, ParseAndKeepTheBaseMotion) {
  const Scene base =
      LoadScene((kSuite / "two_arms_mild_clutter.yaml").string());
  const MotionSource base_motion(base, base.frames);
  int count = 0;
  for (const fs::path& path : testing::VariantScenes()) {
    SCOPED_TRACE(path.string());
    const Scene s = LoadScene(path.string());
    EXPECT_EQ(s.seed, base.seed);
    EXPECT_DOUBLE_EQ(s.frames / s.fps, base.frames / base.fps);
    const MotionSource motion(s, s.frames);
    for (int f = 0; f < base.frames; f += 17) {
      const double t = f / base.fps;
      EXPECT_EQ(motion.At(t), base_motion.At(t)) << "t = " << t;
    }
    ++count;
  }
  EXPECT_GE(count, 18);
}

TEST(SuiteScenes, QuickSubsetNamesExistingScenes) {
  const YAML::Node q = LoadYamlFile((kSuite / "quick.yaml").string());
  ASSERT_TRUE(q["scenes"].IsSequence());
  EXPECT_GE(q["scenes"].size(), 3u);
  for (const auto& n : q["scenes"]) {
    EXPECT_TRUE(fs::exists(kSuite / (n.as<std::string>() + ".yaml")))
        << n.as<std::string>();
  }
  EXPECT_GT(q["frames"].as<int>(), 0);
  ASSERT_EQ(q["size"].size(), 2u);
}

TEST(SceneErrors, UnknownKeyNamesFileKeyAndLine) {
  const std::string msg =
      LoadError("fps: 15\nlighting:\n  ambient: 0.3\n  colour: [1, 1, 1]\n");
  EXPECT_NE(msg.find("bad.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("lighting.colour"), std::string::npos) << msg;
  EXPECT_NE(msg.find(":4"), std::string::npos) << msg;
}

TEST(SceneErrors, WrongTypeNamesTheKey) {
  const std::string msg = LoadError("fps: fast\n");
  EXPECT_NE(msg.find("fps"), std::string::npos) << msg;
  EXPECT_NE(msg.find("bad.yaml"), std::string::npos) << msg;
}

TEST(SceneErrors, NegativeSize) {
  const std::string msg = LoadError("size: [-640, 480]\n");
  EXPECT_NE(msg.find("size"), std::string::npos) << msg;
}

TEST(SceneErrors, NanKeyframe) {
  const std::string msg = LoadError(
      "motion:\n  dofs:\n    r_elbow_flex:\n      keyframes: [[0, 0.1], [1, "
      ".nan]]\n");
  EXPECT_NE(msg.find("motion.dofs.r_elbow_flex.keyframes[1]"),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find(":4"), std::string::npos) << msg;
}

TEST(SceneErrors, UnknownDofName) {
  const std::string msg = LoadError("motion:\n  dofs:\n    r_wrist_flex: {}\n");
  EXPECT_NE(msg.find("r_wrist_flex"), std::string::npos) << msg;
}

TEST(SceneErrors, MissingBvhFile) {
  const std::string msg = LoadError(
      "motion:\n  type: bvh\n  file: no_such.bvh\n  mapping:\n"
      "    right: {shoulder: a, elbow: b, wrist: c}\n"
      "    left: {shoulder: d, elbow: e, wrist: f}\n");
  EXPECT_NE(msg.find("motion.file"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no_such.bvh"), std::string::npos) << msg;
}

TEST(SceneBvh, MappingIsAutomaticWhenAbsentOrAuto) {
  const std::string bvh =
      (fs::path(QMOCAP_SOURCE_DIR) / "scenes/motion/cmu_102_01.bvh").string();
  for (const std::string mapping : {"", "  mapping: auto\n", "  mapping:\n"}) {
    const Scene s = LoadScene(WriteScene(
        "auto.yaml", "fps: 15\nmotion:\n  type: bvh\n  file: " + bvh + "\n" +
                         mapping + "  speed: 0.5\n"));
    EXPECT_TRUE(s.motion.bvh.auto_mapping) << mapping;
    EXPECT_GT(s.motion.bvh.mapping_line, 0) << mapping;
    EXPECT_TRUE(s.motion.bvh.root.empty());
    EXPECT_TRUE(s.motion.bvh.arms[0].shoulder.empty());
  }
  const Scene given = LoadScene((kSuite / "mocap_cmu_131.yaml").string());
  EXPECT_FALSE(given.motion.bvh.auto_mapping);
  EXPECT_EQ(given.motion.bvh.arms[0].shoulder, "RightShoulder");
  EXPECT_EQ(given.motion.bvh.root, "Hips");
}

// The natural-pace CMU example named in README.md: the clip shipped in
// scenes/motion, its joints found by the automatic mapping, at 30 frames/s
// and the clip's own speed.
TEST(ExampleScenes, NaturalPaceMocapLoadsWithTheAutomaticMapping) {
  const Scene s = LoadScene((fs::path(QMOCAP_SOURCE_DIR) /
                             "scenes/examples/mocap_cmu_102_natural.yaml")
                                .string());
  EXPECT_EQ(s.motion.type, MotionType::kBvh);
  EXPECT_TRUE(s.motion.bvh.auto_mapping);
  EXPECT_EQ(fs::path(s.motion.bvh.file).filename(), "cmu_102_01.bvh");
  EXPECT_DOUBLE_EQ(s.motion.bvh.speed, 1.0);
  EXPECT_DOUBLE_EQ(s.fps, 30.0);
}

TEST(SceneErrors, MappingNeitherAutoNorJoints) {
  const std::string bvh =
      (fs::path(QMOCAP_SOURCE_DIR) / "scenes/motion/cmu_102_01.bvh").string();
  for (const std::string bad : {"automatic", "[a, b]"}) {
    const std::string msg = LoadError("motion:\n  type: bvh\n  file: " + bvh +
                                      "\n  mapping: " + bad + "\n");
    EXPECT_NE(msg.find("motion.mapping"), std::string::npos) << msg;
    EXPECT_NE(msg.find("must be 'auto'"), std::string::npos) << msg;
  }
}

TEST(SceneErrors, KeyframeTimesMustIncrease) {
  const std::string msg = LoadError(
      "motion:\n  dofs:\n    r_elbow_flex:\n      keyframes: [[1, 0.1], [1, "
      "0.2]]\n");
  EXPECT_NE(msg.find("increasing"), std::string::npos) << msg;
}

TEST(SceneErrors, BadPatternAndColour) {
  EXPECT_NE(LoadError("appearance:\n  shirt: {pattern: tartan}\n")
                .find("appearance.shirt.pattern"),
            std::string::npos);
  EXPECT_NE(
      LoadError("appearance:\n  skin: [1.5, 0, 0]\n").find("appearance.skin"),
      std::string::npos);
}

TEST(SceneDefaults, EmptySceneIsValid) {
  const Scene s = LoadScene(WriteScene("empty.yaml", "{}\n"));
  EXPECT_EQ(s.frames, 150);
  EXPECT_EQ(s.camera.width, 640);
  EXPECT_EQ(s.name, "empty");
}

TEST(Appearance, SleevesAvoidSkinHuesAndSeedsDiffer) {
  const Appearance base;
  const Appearance a = ResolveAppearance(base, 1),
                   b = ResolveAppearance(base, 2);
  EXPECT_NE(a.parts[2].colour_a, b.parts[2].colour_a);
  // Both parts of a sleeve share a colour; hands are skin.
  EXPECT_EQ(a.parts[2].colour_a, a.parts[3].colour_a);
  EXPECT_EQ(a.parts[4].colour_a, a.parts[1].colour_a);
  EXPECT_EQ(ResolveAppearance(base, 1).parts[5].colour_a, a.parts[5].colour_a);
}

TEST(RescaleCamera, KeepsThePixelGridConvention) {
  const Camera c = Camera::Default(640, 480);
  const Camera half = RescaleCamera(c, 320, 240);
  // The same 3D point projects to the same continuous image position.
  const Eigen::Vector3d x(0.1, -0.2, 0.3);
  const Eigen::Vector2d a = *c.Project(x), b = *half.Project(x);
  EXPECT_NEAR((b.x() + 0.5) * 2.0, a.x() + 0.5, 1e-9);
  EXPECT_NEAR((b.y() + 0.5) * 2.0, a.y() + 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(half.K(0, 2), Camera::Default(320, 240).K(0, 2));
}

TEST(Pchip, InterpolatesWithoutOvershoot) {
  const std::vector<double> t = {0, 1, 2, 3}, v = {0, 1, 1, 0};
  for (int i = 0; i <= 300; ++i) {
    const double x = InterpolatePchip(t, v, i / 100.0);
    EXPECT_GE(x, -1e-12);
    EXPECT_LE(x, 1.0 + 1e-12);
  }
  EXPECT_DOUBLE_EQ(InterpolatePchip(t, v, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(InterpolatePchip(t, v, -5.0), 0.0);
  EXPECT_DOUBLE_EQ(InterpolatePchip(t, v, 9.0), 0.0);
  // C1: the slope is continuous across a knot.
  const double h = 1e-6;
  const double left =
      (InterpolatePchip(t, v, 0.5) - InterpolatePchip(t, v, 0.5 - h)) / h;
  const double right =
      (InterpolatePchip(t, v, 0.5 + h) - InterpolatePchip(t, v, 0.5)) / h;
  EXPECT_NEAR(left, right, 1e-3);
}

TEST(MotionSource, ScriptedSumsKeyframesAndSinesAndKeepsFixedDofs) {
  Scene s;
  s.model.fixed[Index(Dof::kLElbowFlex)] = true;
  s.motion.scripted.initial[Index(Dof::kLElbowFlex)] = 0.4;
  DofScript& d = s.motion.scripted.dofs[Index(Dof::kRElbowFlex)];
  d.key_times_s = {0.0, 2.0};
  d.key_values = {0.5, 1.5};
  d.sines.push_back(Sinusoid{0.1, 4.0, 0.0});
  s.motion.scripted.dofs[Index(Dof::kLElbowFlex)].sines.push_back(
      Sinusoid{1.0, 1.0, 0.0});
  const MotionSource m(s, 10);
  EXPECT_NEAR(m.At(1.0)[Index(Dof::kRElbowFlex)], 1.0 + 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(m.At(0.25)[Index(Dof::kLElbowFlex)], 0.4);
}

}  // namespace
}  // namespace qmocap::synth

namespace qmocap::synth {
namespace {

TEST(Props, ShippedFilesLoadInEveryFormat) {
  const fs::path props = fs::path(QMOCAP_SOURCE_DIR) / "scenes" / "props";
  for (const char* name : {"bookshelf.obj", "plant_pot.ply", "ball.gltf"}) {
    SCOPED_TRACE(name);
    const PropMesh m = LoadPropMesh((props / name).string());
    EXPECT_GT(m.mesh.indices.size(), 300u);
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
    for (const Vertex& v : m.mesh.vertices) {
      const Eigen::Vector3f p(v.position[0], v.position[1], v.position[2]);
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
      EXPECT_NEAR(Eigen::Vector3f(v.normal[0], v.normal[1], v.normal[2]).norm(),
                  1.0f, 1e-3f);
    }
    // Metres, +y up, furniture-sized.
    EXPECT_GT((hi - lo).maxCoeff(), 0.2f);
    EXPECT_LT((hi - lo).maxCoeff(), 2.0f);
    EXPECT_GE(lo.y(), -0.2f);
  }
  EXPECT_TRUE(LoadPropMesh((props / "plant_pot.ply").string()).vertex_colours);
  EXPECT_THROW(LoadPropMesh((props / "make_props.py").string()), InputError);
}

TEST(Props, DistractorMovesAndSpins) {
  Prop p;
  p.position = {0.5, 0.0, -0.3};
  p.amplitude = {0.4, 0.0, 0.0};
  p.period_s = 2.0;
  p.spin_deg_per_s = 90.0;
  EXPECT_NEAR(
      (WorldFromProp(p, 0.5).translation() - Eigen::Vector3d(0.9, 0, -0.3))
          .norm(),
      0, 1e-12);
  const Eigen::Vector3d x =
      WorldFromProp(p, 1.0).linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(x.z(), -1.0, 1e-12);  // a quarter turn about +y
}

TEST(Background, ClutterIsDeterministicAndScalesWithSize) {
  Background b;
  const cv::Mat a = MakeBackground(b, 320, 240, 5),
                c = MakeBackground(b, 320, 240, 5);
  EXPECT_EQ(cv::norm(a, c, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, MakeBackground(b, 320, 240, 6), cv::NORM_L1),
            320 * 240 * 10.0);
  b.type = BackgroundType::kPlain;
  const cv::Mat plain = MakeBackground(b, 64, 48, 5);
  EXPECT_EQ(plain.at<cv::Vec3b>(10, 10), plain.at<cv::Vec3b>(40, 60));
}

}  // namespace
}  // namespace qmocap::synth
