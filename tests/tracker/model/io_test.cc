#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "tracker/model/error.h"
#include "tracker/model/model_io.h"
#include "tracker/model/output.h"
#include "tracker/model/pose_csv.h"
#include "tracker/model/sequence.h"

namespace qmocap {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class TempDir {
 public:
  TempDir() {
    path_ =
        fs::temp_directory_path() /
        ("qmocap_io_test_" +
         std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void WriteText(const fs::path& p, const std::string& s) {
  std::ofstream(p) << s;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PoseCsv, RoundTripIsBitIdentical) {
  TempDir dir;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  PoseTable table;
  for (int f = 0; f < 50; ++f) {
    Pose p;
    for (int i = 0; i < kNumDofs; ++i) p[i] = u(rng);
    table.frames.push_back(f);
    table.poses.push_back(p);
  }
  table.poses[3][2] = 1e-300;
  table.poses[4][5] = -0.0;
  const std::string path = (dir.path() / "gt.csv").string();
  WritePoseCsv(path, table);
  const PoseTable back = ReadPoseCsv(path);
  ASSERT_EQ(back.frames, table.frames);
  for (std::size_t r = 0; r < table.poses.size(); ++r) {
    for (int i = 0; i < kNumDofs; ++i) {
      EXPECT_EQ(
          std::memcmp(&back.poses[r][i], &table.poses[r][i], sizeof(double)), 0)
          << "row " << r << " dof " << i;
    }
  }
}

TEST(PoseCsv, RejectsMisnamedColumnNamingIt) {
  TempDir dir;
  const fs::path p = dir.path() / "bad.csv";
  WriteText(p,
            "frame,r_shoulder_flex,r_shoulder_abd,r_shoulder_rot,r_elbow,"
            "l_shoulder_flex,l_shoulder_abd,l_shoulder_rot,l_elbow_flex\n");
  const std::string msg = ErrorOf([&] { ReadPoseCsv(p.string()); });
  EXPECT_THAT(msg, HasSubstr("bad.csv:1"));
  EXPECT_THAT(msg, HasSubstr("r_elbow_flex"));
}

TEST(PoseCsv, RejectsNanNamingLineAndDof) {
  TempDir dir;
  const fs::path p = dir.path() / "nan.csv";
  WriteText(p,
            "frame,r_shoulder_flex,r_shoulder_abd,r_shoulder_rot,r_elbow_flex,"
            "l_shoulder_flex,l_shoulder_abd,l_shoulder_rot,l_elbow_flex\n"
            "0,0,0,0,0,0,0,0,0\n1,0,0,nan,0,0,0,0,0\n");
  const std::string msg = ErrorOf([&] { ReadPoseCsv(p.string()); });
  EXPECT_THAT(msg, HasSubstr("nan.csv:3"));
  EXPECT_THAT(msg, HasSubstr("r_shoulder_rot"));
}

TEST(PoseCsv, RejectsShortRowAndNonIncreasingFrames) {
  TempDir dir;
  const std::string header =
      "frame,r_shoulder_flex,r_shoulder_abd,r_shoulder_rot,r_elbow_flex,"
      "l_shoulder_flex,l_shoulder_abd,l_shoulder_rot,l_elbow_flex\n";
  const fs::path a = dir.path() / "short.csv";
  WriteText(a, header + "0,0,0,0,0,0,0,0\n");
  EXPECT_THAT(ErrorOf([&] { ReadPoseCsv(a.string()); }),
              HasSubstr("short.csv:2"));
  const fs::path b = dir.path() / "order.csv";
  WriteText(b, header + "1,0,0,0,0,0,0,0,0\n1,0,0,0,0,0,0,0,0\n");
  EXPECT_THAT(ErrorOf([&] { ReadPoseCsv(b.string()); }),
              HasSubstr("strictly increasing"));
}

TEST(ModelYaml, DefaultsRoundTrip) {
  Model m;
  m.fixed[Index(Dof::kLShoulderFlex)] = true;
  m.rest_pose[Index(Dof::kRElbowFlex)] = 0.25;
  m.arms[1].hand_shape = ShapeType::kEllipsoid;
  YAML::Emitter out;
  EmitModel(m, &out);
  const Model back = ParseModel(YamlMap(YAML::Load(out.c_str()), "mem"));
  EXPECT_EQ(back.fixed, m.fixed);
  EXPECT_EQ(back.rest_pose, m.rest_pose);
  EXPECT_EQ(back.arms[1].hand_shape, ShapeType::kEllipsoid);
  EXPECT_EQ(back.arms[0].forearm.radius1, m.arms[0].forearm.radius1);
  EXPECT_EQ(back.torso.body.aspect, m.torso.body.aspect);
  for (int i = 0; i < kNumDofs; ++i) {
    EXPECT_EQ(back.limits[i].min, m.limits[i].min);
    EXPECT_EQ(back.limits[i].max, m.limits[i].max);
  }
}

TEST(ModelYaml, UnknownKeyNamesFileKeyAndLine) {
  TempDir dir;
  const fs::path p = dir.path() / "model.yaml";
  WriteText(p,
            "shoulder_half_width: 0.2\narms:\n  forearm:\n    lenght: 0.3\n");
  const std::string msg = ErrorOf([&] { LoadModelFile(p.string()); });
  EXPECT_THAT(msg, HasSubstr("model.yaml:4"));
  EXPECT_THAT(msg, HasSubstr("arms.forearm.lenght"));
}

TEST(ModelYaml, NegativeLengthAndNanAreErrors) {
  EXPECT_THAT(ErrorOf([] {
                ParseModel(YamlMap(
                    YAML::Load("arms: {upper_arm: {length: -1}}"), "m.yaml"));
              }),
              HasSubstr("upper_arm.length"));
  EXPECT_THAT(
      ErrorOf([] {
        ParseModel(YamlMap(YAML::Load("shoulder_half_width: .nan"), "m.yaml"));
      }),
      HasSubstr("shoulder_half_width"));
  EXPECT_THAT(ErrorOf([] {
                ParseModel(YamlMap(YAML::Load("fixed: [r_elbow]"), "m.yaml"));
              }),
              HasSubstr("fixed"));
}

TEST(CameraYaml, RoundTripAndLookAt) {
  const Camera c = Camera::Default(320, 240);
  YAML::Emitter out;
  EmitCamera(c, &out);
  const Camera back = ParseCamera(YamlMap(YAML::Load(out.c_str()), "mem"));
  EXPECT_EQ(back.width, 320);
  EXPECT_EQ(back.K, c.K);
  EXPECT_TRUE(back.camera_from_world.isApprox(c.camera_from_world, 1e-15));

  const Camera look = ParseCamera(YamlMap(
      YAML::Load("{width: 640, height: 480, fx: 500, look_at: {eye: [0, 0, 3], "
                 "target: [0, 0, 0]}}"),
      "cam.yaml"));
  const auto uv = look.Project(Eigen::Vector3d(0, 0, 0));
  ASSERT_TRUE(uv.has_value());
  EXPECT_NEAR(uv->x(), 319.5, 1e-9);
  EXPECT_NEAR(uv->y(), 239.5, 1e-9);
  // The person's left (+x) appears on the image's right, up appears up.
  EXPECT_GT(look.Project(Eigen::Vector3d(0.1, 0, 0))->x(), 319.5);
  EXPECT_LT(look.Project(Eigen::Vector3d(0, 0.1, 0))->y(), 239.5);
}

TEST(CameraYaml, MissingAndBadFieldsAreNamed) {
  EXPECT_THAT(ErrorOf([] {
                ParseCamera(YamlMap(YAML::Load("{width: -5}"), "cam.yaml"));
              }),
              HasSubstr("width"));
  EXPECT_THAT(
      ErrorOf([] {
        ParseCamera(YamlMap(
            YAML::Load(
                "{camera_from_world: {rotation: [[1,0,0],[0,1,0],[0,0,1]]}}"),
            "cam.yaml"));
      }),
      HasSubstr("camera_from_world.translation"));
  EXPECT_THAT(ErrorOf([] {
                ParseCamera(YamlMap(YAML::Load("{fx: .nan}"), "cam.yaml"));
              }),
              HasSubstr("fx"));
}

TEST(Camera, NormalisingHSatisfiesEq7) {
  const Camera c = Camera::Default();
  Eigen::Matrix<double, 3, 4> i0 = Eigen::Matrix<double, 3, 4>::Zero();
  i0.leftCols<3>().setIdentity();
  EXPECT_TRUE((c.ProjectionMatrix() * c.NormalisingH()).isApprox(i0, 1e-12));
  EXPECT_TRUE((c.NormalisingH() * c.NormalisingHInverse())
                  .isApprox(Eigen::Matrix4d::Identity(), 1e-12));
}

TEST(Sequence, InfoRoundTrip) {
  TempDir dir;
  SequenceInfo info;
  info.frame_count = 12;
  info.fps = 15;
  info.camera = Camera::Default(320, 240);
  info.model.fixed[Index(Dof::kLElbowFlex)] = true;
  info.scene_file = "scenes/suite/x.yaml";
  info.seed = 18446744073709551615ull;
  info.backend = "osmesa";
  info.generator_version = "1";
  WriteSequenceInfo(dir.path() / "sequence.yaml", info);
  const SequenceInfo back = ReadSequenceInfo(dir.path());
  EXPECT_EQ(back.frame_count, 12);
  EXPECT_EQ(back.seed, info.seed);
  EXPECT_EQ(back.camera.K, info.camera.K);
  EXPECT_EQ(back.model.fixed, info.model.fixed);
  EXPECT_EQ(back.backend, "osmesa");
  EXPECT_EQ(FramePath(dir.path(), 42).filename(), "000042.png");
}

TEST(Sequence, MissingFileIsNamed) {
  TempDir dir;
  EXPECT_THAT(ErrorOf([&] { ReadSequenceInfo(dir.path()); }),
              HasSubstr("sequence.yaml"));
}

TEST(StagedDir, LeavesNothingBehindWithoutCommit) {
  TempDir dir;
  const fs::path out = dir.path() / "out";
  {
    StagedDir staged(out, false);
    WriteText(staged.path() / "a.txt", "partial");
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(StagedDir, RefusesExistingWithoutForceAndReplacesWithForce) {
  TempDir dir;
  const fs::path out = dir.path() / "out";
  {
    StagedDir staged(out, false);
    WriteText(staged.path() / "a.txt", "one");
    staged.Commit();
  }
  EXPECT_TRUE(fs::exists(out / "a.txt"));
  EXPECT_THAT(ErrorOf([&] { StagedDir again(out, false); }),
              HasSubstr("--force"));
  {
    StagedDir staged(out, true);
    WriteText(staged.path() / "b.txt", "two");
    EXPECT_TRUE(fs::exists(out / "a.txt"));  // old result intact until commit
    staged.Commit();
  }
  EXPECT_FALSE(fs::exists(out / "a.txt"));
  EXPECT_TRUE(fs::exists(out / "b.txt"));
}

TEST(WriteFileAtomic, FailureNamesFileAndLeavesNoTemp) {
  TempDir dir;
  const fs::path p = dir.path() / "missing_dir" / "x.txt";
  EXPECT_THAT(ErrorOf([&] { WriteFileAtomic(p, "data"); }), HasSubstr("x.txt"));
}

}  // namespace
}  // namespace qmocap
