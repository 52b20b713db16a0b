// qmocap-eval as a command: exit codes, messages, and the files it writes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>

#include "tests/eval/eval_test_util.h"

namespace qmocap::eval {
namespace {

namespace fs = std::filesystem;
using testing::FreshDir;
using testing::ReadText;
using testing::RunCommand;
using testing::WriteText;

const std::string kEval = std::string(QMOCAP_BINARY_DIR) + "/bin/qmocap-eval";
constexpr int kRElbow = 3;

// The gate the issue asks for, in the form of docs/metrics.md.
const char* kGate =
    "mae_deg: {max: 5.0}\n"
    "mpjpe_mm: {max: 40}\n"
    "lost_fraction: {max: 0.0}\n"
    "per_dof:\n"
    "  r_elbow_flex: {mae_deg: {max: 6}, max_deg: {max: 20}}\n";

class EvalCli : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = FreshDir("work");
    seq_ = root_ / "seq";
    gt_ = testing::SmoothMotion(60);
    testing::WriteSequence(seq_, gt_);
    thresholds_ = root_ / "thresholds.yaml";
    WriteText(thresholds_, kGate);
  }

  int Eval(const fs::path& out, const std::string& extra, std::string* output) {
    return RunCommand(kEval + " " + seq_.string() + " " + out.string() +
                          " --no-plots " + extra,
                      output);
  }

  fs::path root_, seq_, thresholds_;
  PoseTable gt_;
};

TEST_F(EvalCli, UnperturbedEstimatePassesTheGate) {
  const fs::path out = root_ / "exact";
  testing::WriteEstimate(out, gt_, 12.5);
  std::string output;
  EXPECT_EQ(Eval(out, "--thresholds " + thresholds_.string(), &output), 0)
      << output;
  EXPECT_NE(output.find("PASS"), std::string::npos) << output;
  EXPECT_TRUE(fs::exists(out / "report" / "report.json"));
  EXPECT_TRUE(fs::exists(out / "report" / "report.md"));
  EXPECT_TRUE(fs::exists(out / "report" / "errors.csv"));
}

TEST_F(EvalCli, TwentyDegreesOnOneDofFailsTheGateAndNamesIt) {
  const fs::path out = root_ / "perturbed";
  testing::WriteEstimate(out, testing::Perturbed(gt_, kRElbow, 20.0));
  const fs::path junit = root_ / "junit.xml";
  std::string output;
  EXPECT_EQ(Eval(out,
                 "--thresholds " + thresholds_.string() + " --junit " +
                     junit.string(),
                 &output),
            1)
      << output;
  EXPECT_NE(output.find("FAIL r_elbow_flex.mae_deg = 20 > max 6"),
            std::string::npos)
      << output;
  // No other DOF is blamed.
  EXPECT_EQ(output.find("FAIL r_shoulder"), std::string::npos) << output;
  EXPECT_EQ(output.find("FAIL l_"), std::string::npos) << output;
  const std::string xml = ReadText(junit);
  EXPECT_NE(xml.find("<failure message=\"r_elbow_flex.mae_deg = 20 &gt; max 6"),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("name=\"mpjpe_mm &lt;= 40\""), std::string::npos) << xml;

  const nlohmann::json report =
      nlohmann::json::parse(ReadText(out / "report" / "report.json"));
  EXPECT_FALSE(report["thresholds"]["passed"].get<bool>());
  EXPECT_NEAR(report["per_dof"]["r_elbow_flex"]["mae_deg"].get<double>(), 20.0,
              1e-9);
}

TEST_F(EvalCli, QuietJsonPrintsTheReportAndStillNamesTheFailure) {
  const fs::path out = root_ / "perturbed";
  testing::WriteEstimate(out, testing::Perturbed(gt_, kRElbow, 20.0));
  std::string output;
  const std::string report_dir = (root_ / "elsewhere").string();
  EXPECT_EQ(
      RunCommand("(" + kEval + " " + seq_.string() + " " + out.string() +
                     " --no-plots --json --report " + report_dir +
                     " --thresholds " + thresholds_.string() + " 2>/dev/null)",
                 &output),
      1);
  const nlohmann::json j = nlohmann::json::parse(output);
  EXPECT_EQ(j["scene"], "test");
  EXPECT_TRUE(fs::exists(fs::path(report_dir) / "report.json"));
  EXPECT_FALSE(fs::exists(out / "report"));
}

TEST_F(EvalCli, ExistingReportNeedsForce) {
  const fs::path out = root_ / "exact";
  testing::WriteEstimate(out, gt_);
  std::string output;
  ASSERT_EQ(Eval(out, "", &output), 0) << output;
  EXPECT_EQ(Eval(out, "", &output), 2) << output;
  EXPECT_NE(output.find("--force"), std::string::npos) << output;
  EXPECT_EQ(Eval(out, "--force", &output), 0) << output;
}

// Each bad estimate must be refused with exit 2 and a message naming it.
struct BadEstimate {
  const char* name;
  const char* expect_in_message;
};

class EvalCliBadInput : public EvalCli,
                        public ::testing::WithParamInterface<BadEstimate> {};

std::string EstimateText(const PoseTable& t, const std::string& variant) {
  std::string header = "frame";
  for (auto n : kDofNames) header += "," + std::string(n);
  if (variant == "extra_column") header += ",r_wrist_flex";
  if (variant == "misnamed_column")
    header.replace(header.find("r_elbow_flex"), 12, "r_elbow_bend");
  std::string text = header + "\n";
  for (std::size_t i = 0; i < t.frames.size(); ++i) {
    if (variant == "missing_frames" && (i == 7 || i == 8)) continue;
    if (variant == "short" && i >= 30) break;
    std::string row = std::to_string(t.frames[i]);
    for (int d = 0; d < kNumDofs; ++d) {
      row += ",";
      row += (variant == "nan" && i == 4 && d == 2)
                 ? std::string("nan")
                 : std::to_string(t.poses[i][d]);
    }
    if (variant == "extra_column") row += ",0";
    text += row + "\n";
  }
  if (variant == "extra_frames") {
    text += "60,0,0,0,0,0,0,0,0\n61,0,0,0,0,0,0,0,0\n";
  }
  return text;
}

TEST_P(EvalCliBadInput, IsRefusedWithExit2) {
  const BadEstimate& bad = GetParam();
  const fs::path out = root_ / bad.name;
  fs::create_directories(out);
  WriteText(out / "estimate.csv", EstimateText(gt_, bad.name));
  std::string output;
  EXPECT_EQ(Eval(out, "", &output), 2) << output;
  EXPECT_NE(output.find(bad.expect_in_message), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(out / "report"));
}

INSTANTIATE_TEST_SUITE_P(
    All, EvalCliBadInput,
    ::testing::Values(BadEstimate{"missing_frames", "2 of 60"},
                      BadEstimate{"short", "30 of 60"},
                      BadEstimate{"extra_frames", "frame 60"},
                      BadEstimate{"extra_column", "10 columns"},
                      BadEstimate{"misnamed_column", "r_elbow_bend"},
                      BadEstimate{"nan", "r_shoulder_rot"}),
    [](const auto& p) { return std::string(p.param.name); });

TEST_F(EvalCli, PartialEstimateIsScoredWithAllowPartial) {
  const fs::path out = root_ / "partial";
  fs::create_directories(out);
  WriteText(out / "estimate.csv", EstimateText(gt_, "missing_frames"));
  std::string output;
  EXPECT_EQ(Eval(out, "--allow-partial --json", &output), 0) << output;
  const nlohmann::json j = nlohmann::json::parse(output);
  EXPECT_EQ(j["metrics"]["missing_frames"], 2);
  EXPECT_EQ(j["metrics"]["lost_frames"], 2);
  EXPECT_EQ(j["metrics"]["longest_lost_run"], 2);
  // Missing frames are lost, but not in depth: there is nothing to fit.
  EXPECT_EQ(j["metrics"]["depth_lost_frames"], 0);
}

TEST_F(EvalCli, MissingEstimateAndUnknownThresholdAreBadInput) {
  const fs::path out = root_ / "empty";
  fs::create_directories(out);
  std::string output;
  EXPECT_EQ(Eval(out, "", &output), 2);
  EXPECT_NE(output.find("estimate.csv"), std::string::npos) << output;

  testing::WriteEstimate(out, gt_);
  WriteText(root_ / "typo.yaml", "mea_deg: {max: 5}\n");
  EXPECT_EQ(
      Eval(out, "--thresholds " + (root_ / "typo.yaml").string(), &output), 2);
  EXPECT_NE(output.find("mea_deg"), std::string::npos) << output;
  EXPECT_EQ(Eval(out, "--pck-mm -3", &output), 2);
  EXPECT_NE(output.find("--pck-mm: must be a positive number"),
            std::string::npos)
      << output;
}

TEST_F(EvalCli, SpeedThresholdWithoutRunJsonFails) {
  const fs::path out = root_ / "norun";
  testing::WriteEstimate(out, gt_);  // no run.json
  WriteText(root_ / "fps.yaml", "fps: {min: 1}\n");
  std::string output;
  EXPECT_EQ(Eval(out, "--thresholds " + (root_ / "fps.yaml").string(), &output),
            1);
  EXPECT_NE(output.find("FAIL fps = n/a"), std::string::npos) << output;
}

TEST_F(EvalCli, PlotsAreDrawnOrSkippedWithAMessage) {
  const fs::path out = root_ / "plots";
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 3.0 * std::numbers::pi / 180.0);
  PoseTable est = gt_;
  for (Pose& p : est.poses) {
    for (int d = 0; d < kNumDofs; ++d) p[d] += noise(rng);
  }
  testing::WriteEstimate(out, est, 4.0);
  std::string output;
  // A gnuplot that does not exist: every number is still written.
  EXPECT_EQ(RunCommand("QMOCAP_GNUPLOT=/nonexistent/gnuplot " + kEval + " " +
                           seq_.string() + " " + out.string(),
                       &output),
            0)
      << output;
  EXPECT_NE(output.find("plots skipped"), std::string::npos) << output;
  EXPECT_TRUE(fs::exists(out / "report" / "report.json"));
  EXPECT_FALSE(fs::exists(out / "report" / "angles.png"));
  const nlohmann::json skipped =
      nlohmann::json::parse(ReadText(out / "report" / "report.json"));
  EXPECT_FALSE(skipped["plots"]["written"].get<bool>());

  if (system("command -v gnuplot > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "gnuplot not installed";
  }
  EXPECT_EQ(
      RunCommand(kEval + " " + seq_.string() + " " + out.string() + " --force",
                 &output),
      0)
      << output;
  for (const char* png : {"angles.png", "errors.png", "error_box.png"}) {
    const fs::path p = out / "report" / png;
    ASSERT_TRUE(fs::exists(p)) << png << "\n" << output;
    EXPECT_GT(fs::file_size(p), 10000u) << png;
    // A PNG signature.
    EXPECT_EQ(ReadText(p).substr(1, 3), "PNG");
  }
  EXPECT_FALSE(fs::exists(out / "report" / "plots.log"))
      << ReadText(out / "report" / "plots.log");
}

}  // namespace
}  // namespace qmocap::eval
