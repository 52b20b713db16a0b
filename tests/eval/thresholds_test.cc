#include "eval/thresholds.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/eval/eval_test_util.h"
#include "tracker/model/error.h"

namespace qmocap::eval {
namespace {

std::string ErrorOf(const std::string& yaml) {
  try {
    ParseThresholds(yaml, "t.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

Metrics ScoreWithElbowOffset(double offset_deg) {
  const PoseTable gt = testing::SmoothMotion(20);
  return ComputeMetrics(Model{}, Camera::Default(320, 240), gt,
                        testing::Perturbed(gt, 3, offset_deg), nullptr,
                        EvalOptions{});
}

TEST(ParseThresholds, ReadsTheDocumentedForm) {
  const Thresholds t = ParseThresholds(
      "mae_deg: {max: 5.0}\n"
      "pck3d: {min: 0.9}\n"
      "lost_fraction: {max: 0.0}\n"
      "per_dof:\n"
      "  r_elbow_flex: {mae_deg: {max: 6}, max_deg: {max: 20}}\n"
      "per_scene:\n"
      "  occlusion: {mae_deg: {max: 9}, per_dof: {r_elbow_flex: {mae_deg: "
      "{max: 12}}}}\n"
      "settings: {pck_3d_mm: 40}\n",
      "t.yaml");
  EXPECT_EQ(*t.base.global.at("mae_deg").max, 5.0);
  EXPECT_EQ(*t.base.global.at("pck3d").min, 0.9);
  EXPECT_FALSE(t.base.global.at("pck3d").max);
  EXPECT_EQ(*t.base.per_dof.at(3).at("max_deg").max, 20.0);
  EXPECT_EQ(*t.settings.pck_3d_mm, 40.0);

  const ThresholdSet occlusion = t.ForScene("occlusion");
  EXPECT_EQ(*occlusion.global.at("mae_deg").max, 9.0);
  EXPECT_EQ(*occlusion.global.at("lost_fraction").max, 0.0);  // inherited
  EXPECT_EQ(*occlusion.per_dof.at(3).at("mae_deg").max, 12.0);
  EXPECT_EQ(*occlusion.per_dof.at(3).at("max_deg").max, 20.0);
  EXPECT_EQ(*t.ForScene("other").global.at("mae_deg").max, 5.0);
}

TEST(ParseThresholds, UnknownNamesAreErrorsWithTheirLine) {
  EXPECT_NE(ErrorOf("mae_deg: {max: 5}\nmpjpe: {max: 4}\n").find("t.yaml:2"),
            std::string::npos);
  EXPECT_NE(ErrorOf("mpjpe: {max: 4}\n").find("unknown metric"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf("per_dof: {r_elbow: {mae_deg: {max: 1}}}\n").find("unknown DOF"),
      std::string::npos);
  // mpjpe_mm is global only.
  EXPECT_NE(ErrorOf("per_dof: {r_elbow_flex: {mpjpe_mm: {max: 1}}}\n")
                .find("unknown per-DOF metric"),
            std::string::npos);
  EXPECT_NE(ErrorOf("mae_deg: {maximum: 5}\n").find("maximum"),
            std::string::npos);
  EXPECT_NE(ErrorOf("mae_deg: 5\n").find("mapping"), std::string::npos);
  EXPECT_NE(ErrorOf("mae_deg: {}\n").find("needs max or min"),
            std::string::npos);
  EXPECT_NE(ErrorOf("per_scene: {a: {per_scene: {}}}\n").find("per_scene"),
            std::string::npos);
  EXPECT_NE(ErrorOf("settings: {pck_3d_mm: -1}\n").find("settings.pck_3d_mm"),
            std::string::npos);
  EXPECT_NE(ErrorOf("settings: {pck_mm: 3}\n").find("pck_mm"),
            std::string::npos);
  EXPECT_EQ(ErrorOf(""), "");  // an empty file bounds nothing
}

TEST(CheckThresholds, OffsetOnOneDofFailsOnlyThatDof) {
  const Thresholds t = ParseThresholds(
      "mae_deg: {max: 5.0}\n"
      "per_dof:\n"
      "  r_elbow_flex: {mae_deg: {max: 6}}\n"
      "  l_elbow_flex: {mae_deg: {max: 6}}\n",
      "t.yaml");
  const std::vector<ThresholdCheck> pass =
      CheckThresholds(ScoreWithElbowOffset(0.0), t.base, "s");
  EXPECT_EQ(pass.size(), 3u);
  EXPECT_TRUE(AllPassed(pass));

  const std::vector<ThresholdCheck> fail =
      CheckThresholds(ScoreWithElbowOffset(20.0), t.base, "s");
  ASSERT_EQ(fail.size(), 3u);
  EXPECT_FALSE(AllPassed(fail));
  EXPECT_TRUE(fail[0].passed);   // mae_deg = 20 / 8 = 2.5
  EXPECT_FALSE(fail[1].passed);  // r_elbow_flex
  EXPECT_EQ(fail[1].dof, "r_elbow_flex");
  EXPECT_TRUE(fail[2].passed);  // l_elbow_flex
  EXPECT_EQ(fail[1].Describe(), "r_elbow_flex.mae_deg = 20 > max 6 (scene s)");
}

TEST(CheckThresholds, MinBoundsAndMissingValues) {
  const Thresholds t =
      ParseThresholds("pck3d: {min: 0.99}\nfps: {min: 1}\n", "t.yaml");
  const std::vector<ThresholdCheck> c =
      CheckThresholds(ScoreWithElbowOffset(10.0), t.base, "");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_FALSE(c[0].passed);  // 5/6 of the joints within 50 mm
  EXPECT_EQ(c[0].Describe(), "pck3d = 0.8333 < min 0.99");
  EXPECT_FALSE(c[1].passed);  // no run.json, no fps
  EXPECT_TRUE(std::isnan(c[1].value));
}

TEST(JUnitXml, OneTestCasePerCheckWithEscapedNames) {
  ThresholdCheck ok{"a&b", "", "mae_deg", true, 5.0, 1.0, true};
  ThresholdCheck bad{"a&b", "r_elbow_flex", "max_deg", true, 20.0, 25.0, false};
  const std::string xml = JUnitXml({ok, bad}, "suite");
  EXPECT_NE(xml.find("tests=\"2\" failures=\"1\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<testsuite name=\"a&amp;b\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("name=\"r_elbow_flex.max_deg &lt;= 20\""),
            std::string::npos)
      << xml;
  EXPECT_NE(
      xml.find("<failure message=\"r_elbow_flex.max_deg = 25 &gt; max 20"),
      std::string::npos)
      << xml;
}

}  // namespace
}  // namespace qmocap::eval
