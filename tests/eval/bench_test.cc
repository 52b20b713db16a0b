// qmocap-bench against stand-in synth and track executables (fake_synth.cc,
// fake_track.cc): the pipeline, the cache, quick mode, shards and merge, and
// how failures are reported.
#include "eval/bench.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/eval/eval_test_util.h"
#include "tracker/model/error.h"

namespace qmocap::eval {
namespace {

namespace fs = std::filesystem;
using testing::FreshDir;
using testing::ReadText;
using testing::RunCommand;
using testing::WriteText;

const std::string kBench = std::string(QMOCAP_BINARY_DIR) + "/bin/qmocap-bench";

int CountLines(const fs::path& file) {
  std::istringstream in(ReadText(file));
  int n = 0;
  for (std::string line; std::getline(in, line);) n += line.empty() ? 0 : 1;
  return n;
}

class Bench : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = FreshDir("work");
    suite_ = root_ / "suite";
    fs::create_directories(suite_);
    WriteText(suite_ / "arms_up.yaml", "frames: 24\n");
    WriteText(suite_ / "crossing.yaml", "frames: 20\n");
    WriteText(suite_ / "elbow_off.yaml",
              "frames: 20\nperturb_deg: {r_elbow_flex: 20}\n");
    WriteText(
        suite_ / "one_arm.yaml",
        "frames: 16\nfixed: [l_shoulder_flex, l_shoulder_abd, "
        "l_shoulder_rot, l_elbow_flex]\nperturb_deg: {l_elbow_flex: 45}\n");
    WriteText(suite_ / "quick.yaml",
              "scenes: [arms_up, one_arm]\nframes: 10\nsize: [64, 48]\n");
    WriteText(suite_ / "thresholds.yaml",
              "mae_deg: {max: 5.0}\nlost_fraction: {max: 0.0}\n"
              "per_dof:\n  r_elbow_flex: {mae_deg: {max: 6}}\n");
    calls_ = root_ / "synth_calls.txt";
    setenv("FAKE_SYNTH_CALLS", calls_.c_str(), 1);
    unsetenv("FAKE_SYNTH_VERSION");
  }

  BenchOptions Options(const std::string& results) const {
    BenchOptions o;
    o.suite_dir = suite_;
    o.results_dir = root_ / results;
    o.synth = FAKE_SYNTH_PATH;
    o.track = FAKE_TRACK_PATH;
    o.plots = false;
    o.quiet = true;
    return o;
  }

  const SceneResult& Row(const BenchSummary& s, const std::string& name) {
    for (const SceneResult& r : s.scenes) {
      if (r.name == name) return r;
    }
    ADD_FAILURE() << "no row " << name;
    return s.scenes.front();
  }

  std::string Cli(const std::string& args) const {
    return kBench + " " + suite_.string() + " --synth " + FAKE_SYNTH_PATH +
           " --track " + FAKE_TRACK_PATH + " --no-plots " + args;
  }

  fs::path root_, suite_, calls_;
};

TEST_F(Bench, RunsEveryScenePerturbedOneFailsNamingSceneAndDof) {
  const BenchSummary s = RunBench(Options("results"));
  ASSERT_EQ(s.scenes.size(), 4u);
  EXPECT_EQ(s.ExitCode(), 1);
  EXPECT_EQ(Row(s, "arms_up").status, "pass");
  EXPECT_EQ(Row(s, "arms_up").frames, 24);
  EXPECT_EQ(Row(s, "crossing").status, "pass");
  // The left arm is fixed in one_arm, so its 45 deg error is not scored.
  EXPECT_EQ(Row(s, "one_arm").status, "pass");
  const SceneResult& off = Row(s, "elbow_off");
  EXPECT_EQ(off.status, "fail");
  EXPECT_NEAR(off.mae_deg, 20.0 / 8.0, 1e-9);
  EXPECT_DOUBLE_EQ(off.fps, 25.0);

  const fs::path results = root_ / "results";
  const nlohmann::json j =
      nlohmann::json::parse(ReadText(results / "summary.json"));
  EXPECT_EQ(j["exit_code"], 1);
  EXPECT_EQ(j["scenes"][2]["name"], "elbow_off");
  ASSERT_EQ(j["scenes"][2]["failures"].size(), 1u);
  EXPECT_EQ(j["scenes"][2]["failures"][0],
            "r_elbow_flex.mae_deg = 20 > max 6 (scene elbow_off)");
  const std::string md = ReadText(results / "summary.md");
  EXPECT_NE(md.find("| [elbow_off](scenes/elbow_off/report/report.md) | 20 |"),
            std::string::npos)
      << md;
  EXPECT_TRUE(fs::exists(results / "scenes/elbow_off/report/report.json"));
  EXPECT_TRUE(fs::exists(results / "scenes/elbow_off/track/estimate.csv"));
  EXPECT_NE(ReadText(results / "scenes/elbow_off/track.log")
                .find("fake track: tracking"),
            std::string::npos);
  EXPECT_NE(ReadText(results / "junit.xml")
                .find("classname=\"qmocap.eval.elbow_off\""),
            std::string::npos);
  // The report names the final track folder, not the staging one.
  const nlohmann::json report = nlohmann::json::parse(
      ReadText(results / "scenes/elbow_off/report/report.json"));
  EXPECT_EQ(report["estimate"]["dir"],
            (results / "scenes" / "elbow_off" / "track").string());
}

TEST_F(Bench, CachedSequencesAreReusedUntilSceneOrGeneratorChange) {
  BenchOptions o = Options("results");
  RunBench(o);
  EXPECT_EQ(CountLines(calls_), 4);

  o.force = true;
  BenchSummary s = RunBench(o);
  EXPECT_EQ(CountLines(calls_), 4);  // nothing synthesised again
  for (const SceneResult& r : s.scenes) EXPECT_TRUE(r.cached) << r.name;

  WriteText(suite_ / "crossing.yaml", "frames: 21\n");
  s = RunBench(o);
  EXPECT_EQ(CountLines(calls_), 5);
  EXPECT_FALSE(Row(s, "crossing").cached);
  EXPECT_EQ(Row(s, "crossing").frames, 21);
  EXPECT_TRUE(Row(s, "arms_up").cached);

  setenv("FAKE_SYNTH_VERSION", "fake-synth 2", 1);
  s = RunBench(o);
  EXPECT_EQ(CountLines(calls_), 9);  // a new generator renders everything
}

TEST_F(Bench, QuickRunsTheSubsetWithItsOverrides) {
  BenchOptions o = Options("quick");
  o.quick = true;
  const BenchSummary s = RunBench(o);
  ASSERT_EQ(s.scenes.size(), 2u);
  EXPECT_EQ(s.scenes[0].name, "arms_up");
  EXPECT_EQ(s.scenes[0].frames, 10);
  EXPECT_EQ(s.ExitCode(), 0);
  EXPECT_NE(ReadText(calls_).find("--frames 10 --size 64x48"),
            std::string::npos)
      << ReadText(calls_);
  // The same scene at full length is a different cache entry.
  o.quick = false;
  o.scenes = {"arms_up"};
  o.results_dir = root_ / "full";
  o.cache_dir = root_ / "quick" / "cache";
  EXPECT_EQ(RunBench(o).scenes[0].frames, 24);
}

TEST_F(Bench, ShardsMergeIntoTheFullSummary) {
  BenchOptions o = Options("shard0");
  o.shard = ParseShard("0/2");
  const BenchSummary s0 = RunBench(o);
  o.results_dir = root_ / "shard1";
  o.shard = ParseShard("1/2");
  const BenchSummary s1 = RunBench(o);
  EXPECT_EQ(s0.scenes.size(), 2u);
  EXPECT_EQ(s1.scenes.size(), 2u);
  EXPECT_EQ(s0.scenes[0].name, "arms_up");
  EXPECT_EQ(s1.scenes[0].name, "crossing");

  std::string output;
  EXPECT_EQ(RunCommand(kBench + " merge " + (root_ / "shard0").string() + " " +
                           (root_ / "shard1").string() + " -o " +
                           (root_ / "merged").string(),
                       &output),
            1)
      << output;
  const nlohmann::json j =
      nlohmann::json::parse(ReadText(root_ / "merged" / "summary.json"));
  ASSERT_EQ(j["scenes"].size(), 4u);
  EXPECT_EQ(j["scenes"][0]["name"], "arms_up");
  EXPECT_EQ(j["scenes"][1]["name"], "crossing");
  EXPECT_EQ(j["scenes"][2]["name"], "elbow_off");
  EXPECT_EQ(j["scenes"][2]["status"], "fail");
  EXPECT_TRUE(fs::exists(root_ / "merged/scenes/crossing/report/report.md"));

  EXPECT_EQ(RunCommand(kBench + " merge " + (root_ / "shard0").string() + " " +
                           (root_ / "shard0").string() + " -o " +
                           (root_ / "dup").string(),
                       &output),
            2);
  EXPECT_NE(output.find("more than one"), std::string::npos) << output;
}

TEST_F(Bench, FailingTrackerIsAnErrorRowWithItsLogShown) {
  WriteText(suite_ / "broken.yaml", "frames: 8\ntrack_fail: true\n");
  std::string output;
  EXPECT_EQ(RunCommand(Cli("-o " + (root_ / "r").string()), &output), 2)
      << output;
  EXPECT_NE(output.find("scene broken: qmocap-track failed (exit code 4)"),
            std::string::npos)
      << output;
  EXPECT_NE(output.find("fake track: simulated failure"), std::string::npos)
      << output;
  const nlohmann::json j =
      nlohmann::json::parse(ReadText(root_ / "r" / "summary.json"));
  EXPECT_EQ(j["scenes"][1]["status"], "error");
  EXPECT_EQ(j["scenes"][0]["status"], "pass");  // the others still ran
  EXPECT_NE(ReadText(root_ / "r" / "junit.xml").find("<error message="),
            std::string::npos);

  WriteText(suite_ / "broken.yaml", "synth_fail: true\n");
  EXPECT_EQ(RunCommand(Cli("-o " + (root_ / "r2").string() + " --scene broken"),
                       &output),
            2);
  EXPECT_NE(output.find("fake synth: simulated failure"), std::string::npos)
      << output;
}

TEST_F(Bench, BadInputIsRefusedBeforeAnyWork) {
  std::string output;
  ASSERT_EQ(RunCommand(Cli("-o " + (root_ / "r").string() + " --scene arms_up"),
                       &output),
            0)
      << output;
  EXPECT_NE(output.find("1/1 scenes pass"), std::string::npos) << output;
  // --scene takes one name per use, wherever it stands.
  ASSERT_EQ(RunCommand(kBench + " --scene crossing " + suite_.string() +
                           " --scene one_arm --synth " + FAKE_SYNTH_PATH +
                           " --track " + FAKE_TRACK_PATH + " --no-plots -o " +
                           (root_ / "two").string(),
                       &output),
            0)
      << output;
  EXPECT_NE(output.find("2/2 scenes pass"), std::string::npos) << output;
  // Existing results need --force.
  EXPECT_EQ(RunCommand(Cli("-o " + (root_ / "r").string()), &output), 2);
  EXPECT_NE(output.find("--force"), std::string::npos) << output;
  EXPECT_EQ(RunCommand(Cli("-o " + (root_ / "x").string() + " --scene nope"),
                       &output),
            2);
  EXPECT_NE(output.find("'nope' is not a scene"), std::string::npos) << output;
  EXPECT_EQ(
      RunCommand(Cli("-o " + (root_ / "x").string() + " --shard 2/2"), &output),
      2);
  EXPECT_NE(output.find("--shard"), std::string::npos) << output;
  EXPECT_EQ(
      RunCommand(kBench + " " + suite_.string() + " -o " +
                     (root_ / "x").string() + " --synth /nonexistent/synth",
                 &output),
      2);
  EXPECT_NE(output.find("/nonexistent/synth"), std::string::npos) << output;
  WriteText(suite_ / "thresholds.yaml",
            "per_scene: {arms_upp: {mae_deg: {max: 1}}}\n");
  EXPECT_EQ(RunCommand(Cli("-o " + (root_ / "x").string()), &output), 2);
  EXPECT_NE(output.find("per_scene.arms_upp"), std::string::npos) << output;
  WriteText(suite_ / "quick.yaml",
            "scenes: [arms_up]\nframes: 10\nsizes: [1, 2]\n");
  EXPECT_EQ(
      RunCommand(Cli("-o " + (root_ / "x").string() + " --quick"), &output), 2);
  EXPECT_NE(output.find("sizes"), std::string::npos) << output;
}

TEST_F(Bench, PerSceneThresholdsApplyToTheirScene) {
  WriteText(
      suite_ / "thresholds.yaml",
      "mae_deg: {max: 5.0}\nper_dof: {r_elbow_flex: {mae_deg: {max: 6}}}\n"
      "per_scene:\n  elbow_off: {per_dof: {r_elbow_flex: {mae_deg: {max: "
      "25}}}}\n"
      "  crossing: {fps: {min: 30}}\n");
  const BenchSummary s = RunBench(Options("r"));
  EXPECT_EQ(Row(s, "elbow_off").status, "pass");
  EXPECT_EQ(Row(s, "crossing").status, "fail");  // fake fps is 25
  EXPECT_EQ(Row(s, "arms_up").status, "pass");
}

TEST(ParseShard, AcceptsOnlyKOverN) {
  EXPECT_EQ(ParseShard("3/4").index, 3);
  EXPECT_EQ(ParseShard("3/4").count, 4);
  EXPECT_THROW(ParseShard("4/4"), InputError);
  EXPECT_THROW(ParseShard("1"), InputError);
  EXPECT_THROW(ParseShard("1/2x"), InputError);
  EXPECT_THROW(ParseShard("-1/2"), InputError);
}

TEST(SequenceCacheKey, ChangesWithEveryInput) {
  const std::string k = SequenceCacheKey("a: 1\n", "v1", std::nullopt,
                                         std::nullopt, std::nullopt);
  EXPECT_EQ(k.size(), 16u);
  EXPECT_EQ(k, SequenceCacheKey("a: 1\n", "v1", std::nullopt, std::nullopt,
                                std::nullopt));
  EXPECT_NE(k, SequenceCacheKey("a: 2\n", "v1", std::nullopt, std::nullopt,
                                std::nullopt));
  EXPECT_NE(k, SequenceCacheKey("a: 1\n", "v2", std::nullopt, std::nullopt,
                                std::nullopt));
  EXPECT_NE(k,
            SequenceCacheKey("a: 1\n", "v1", 10, std::nullopt, std::nullopt));
  EXPECT_NE(k, SequenceCacheKey("a: 1\n", "v1", std::nullopt, 64, 48));
}

}  // namespace
}  // namespace qmocap::eval
