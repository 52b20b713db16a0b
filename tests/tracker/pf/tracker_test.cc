// The combined likelihood on drawn frames, the tracking loop, and the
// qmocap-track command (flags, outputs, the monocular check, bad input).
#include "tracker/pf/tracker.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>
#include <string>

#include "tests/tracker/pf/test_scene.h"
#include "tracker/model/error.h"
#include "tracker/model/kinematics.h"
#include "tracker/model/model_io.h"
#include "tracker/model/pose_csv.h"
#include "tracker/model/sequence.h"
#include "tracker/model/threads.h"
#include "tracker/pf/camera_pose.h"
#include "tracker/pf/config.h"
#include "tracker/pf/features.h"
#include "tracker/pf/hand_proposals.h"
#include "tracker/pf/input.h"
#include "tracker/pf/lens.h"
#include "tracker/pf/likelihood.h"
#include "tracker/pf/outputs.h"

namespace qmocap::pf {
namespace {

namespace fs = std::filesystem;
constexpr double kDeg = std::numbers::pi / 180.0;

fs::path TempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() /
                     ("qmocap_pf_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string ReadText(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Runs the built command `name` with `args`; its exit code.
int RunCommand(const std::string& name, const std::string& args) {
  const std::string cmd = std::string(QMOCAP_BINARY_DIR) + "/bin/" + name +
                          " " + args + " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

int RunTrack(const std::string& args) {
  return RunCommand("qmocap-track", args);
}

int RunSequenceVideo(const std::string& args) {
  return RunCommand("qmocap-sequence-video", args);
}

// The cells of a CSV text, row by row.
std::vector<std::vector<std::string>> CsvCells(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream cells_in(line);
    std::string cell;
    while (std::getline(cells_in, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

Camera SmallCamera() { return Camera::Default(160, 120); }

Pose LateralPose() {
  Pose x = Pose::Zero();
  x << 20 * kDeg, 60 * kDeg, 10 * kDeg, 60 * kDeg, 30 * kDeg, 50 * kDeg,
      -10 * kDeg, 70 * kDeg;
  return x;
}

TEST(Likelihood, TruePoseBeatsPerturbedPoses) {
  const Model model;
  const Camera camera = Camera::Default(320, 240);
  const Pose truth = LateralPose();
  const cv::Mat bg = testing::Background(camera.width, camera.height, false, 1);
  const cv::Mat img = testing::RenderScene(model, camera, truth, bg);
  FeatureExtractor fx(FeatureOptions{});
  ImageFeatures f;
  fx.Compute(img, &f, nullptr);
  Likelihood lik(model, camera, LikelihoodOptions{}, 1);
  lik.SetFrame(&f, model.rest_pose);
  const Kinematics kin = ForwardKinematics(model, truth);
  for (Side s : kSides) {
    lik.SetReference(s,
                     HistogramOfRect(f.bins, f.colour_bins,
                                     HandRectFromPose(model, kin, camera, s)));
  }
  const CostTerms t = lik.Terms(truth, 0);
  EXPECT_LT(t.edge_detail.mean_dt_px, 1.5);
  EXPECT_LT(t.colour, 0.5);
  EXPECT_EQ(t.collision, 0.0);
  for (int d = 0; d < kNumDofs; ++d) {
    for (double delta : {-15 * kDeg, 15 * kDeg}) {
      if (d % kDofsPerArm == 2) continue;  // axial rotation: weakly observable
      Pose p = truth;
      p[d] += delta;
      EXPECT_GT(lik.Cost(p, 0), t.total) << kDofNames[d] << " " << delta;
    }
  }
}

TEST(Likelihood, CollidingPoseIsPenalised) {
  const Model model;
  const Camera camera = SmallCamera();
  FeatureExtractor fx(FeatureOptions{});
  ImageFeatures f;
  fx.Compute(cv::Mat(120, 160, CV_8UC3, cv::Scalar(0, 0, 0)), &f, nullptr);
  LikelihoodOptions o;
  o.lambda3 = 7.0;
  Likelihood lik(model, camera, o, 1);
  lik.SetFrame(&f, model.rest_pose);
  Pose x = Pose::Zero();
  x[Index(Dof::kRShoulderAbd)] = -30 * kDeg;
  x[Index(Dof::kRShoulderRot)] = 90 * kDeg;
  x[Index(Dof::kRElbowFlex)] = 100 * kDeg;
  const CostTerms t = lik.Terms(x, 0);
  EXPECT_EQ(t.collision, 1.0);
  // The default stabilisation (eq. 14) pulls the shoulder rotations alone
  // towards x_def, here the rest pose: (90 deg)^2.
  EXPECT_NEAR(t.prior, (90 * kDeg) * (90 * kDeg), 1e-12);
  EXPECT_NEAR(t.total, t.edges + 7.0 + o.lambda2 * t.prior, 1e-9);
}

// Track's input for the synth sequence in `seq`, from frame 0 of its ground
// truth.
TrackSetup SequenceSetup(const fs::path& seq) {
  const SequenceInfo info = ReadSequenceInfo(seq);
  TrackSetup setup;
  setup.model = info.model;
  setup.camera = info.camera;
  setup.initial = ReadPoseCsv((seq / "groundtruth.csv").string()).poses[0];
  setup.frames = OpenSequenceFrames(seq, info.frame_count, info.camera.width,
                                    info.camera.height);
  return setup;
}

// The mean over the frames of `a` of the mean absolute DOF difference to
// `b`, in degrees.
double MeanAbsDiffDeg(const PoseTable& a, const PoseTable& b) {
  double sum = 0.0;
  for (std::size_t k = 0; k < a.poses.size(); ++k) {
    sum += (a.poses[k] - b.poses[k]).cwiseAbs().mean();
  }
  return sum / static_cast<double>(a.poses.size()) / kDeg;
}

TEST(Track, FollowsADrawnSequenceAndIsThreadIndependent) {
  const fs::path dir = TempDir("track");
  testing::WriteTestSequence(dir / "seq", Model{}, Camera::Default(320, 240),
                             12, false);
  PoseTable results[2];
  for (int r = 0; r < 2; ++r) {
    TrackSetup setup = SequenceSetup(dir / "seq");
    TrackRunOptions o;
    o.config.filter.particles = 150;
    o.threads = r == 0 ? 1 : 3;
    o.quiet = true;
    const TrackSummary s = Track(&setup, o);
    ASSERT_EQ(s.estimate.poses.size(), 12u);
    ASSERT_EQ(s.frames.size(), 12u);
    EXPECT_GT(s.fps, 0.0);
    results[r] = s.estimate;
  }
  const PoseTable gt = ReadPoseCsv((dir / "seq" / "groundtruth.csv").string());
  for (int k = 0; k < 12; ++k) {
    EXPECT_EQ(results[0].poses[k], results[1].poses[k]) << "frame " << k;
  }
  EXPECT_LT(MeanAbsDiffDeg(results[0], gt), 8.0);
  fs::remove_all(dir);
}

// An arm that jumps further in one frame than the particles and the random
// search reach: the hand-colour proposals find a pose that costs less and
// puts the hand where it is.
TEST(Track, HandColourProposalsReachAJumpTheSearchCannot) {
  const fs::path dir = TempDir("track_jump");
  const auto motion = [](int k) {
    Pose x = testing::TestMotion(0);
    if (k >= 3) {
      x[0] += 0.5;  // right shoulder flex
      x[1] += 0.3;  // abduction
      x[3] += 0.8;  // elbow
    }
    return x;
  };
  const Model model;
  const Camera camera = Camera::Default();
  testing::WriteTestSequence(dir / "seq", model, camera, 10, true, motion);
  // Per run (without, with the proposals): the proposals made, the search's
  // gain on the right arm at the jump, and the right hand's image error
  // there (px).
  std::array<int, 2> proposed{};
  std::array<double, 2> gain{}, hand_px{};
  for (int on = 0; on < 2; ++on) {
    TrackSetup setup = SequenceSetup(dir / "seq");
    TrackRunOptions o;
    o.config.filter.particles = 200;
    o.config.filter.smoothing_lag = 0;
    o.config.proposals.enabled = on == 1;
    o.threads = 2;
    o.quiet = true;
    const TrackSummary s = Track(&setup, o);
    for (const FrameStat& f : s.frames) proposed[on] += f.proposals;
    gain[on] = s.frames[3].search_gain[0];
    const auto hand = [&](const Pose& x) {
      return *camera.Project(HandCentre(model, Side::kRight, x.head<4>()));
    };
    hand_px[on] = (hand(s.estimate.poses[3]) - hand(motion(3))).norm();
  }
  EXPECT_EQ(proposed[0], 0);
  EXPECT_GT(proposed[1], 0);
  // Measured: gains 7.9 and 11.3, the hand 30.2 and 3.0 px off.
  EXPECT_GT(gain[1], gain[0] + 1.0);
  EXPECT_GT(hand_px[0], 15.0);
  EXPECT_LT(hand_px[1], 6.0);
  fs::remove_all(dir);
}

// Each frame's edges are computed during the previous frame's weighting:
// the track is the same bit for bit as computing them in turn, with
// unreadable frames (skipped) in a row and at the end.
TEST(Track, LookAheadGivesTheSameTrack) {
  const fs::path dir = TempDir("track_ahead");
  testing::WriteTestSequence(dir / "seq", Model{}, Camera::Default(320, 240),
                             12, false);
  for (int k : {3, 4, 11}) {
    std::ofstream(FramePath(dir / "seq", k), std::ios::trunc) << "bad";
  }
  // Also with the weak edges of moving limbs, whose first stage reads the
  // last frame's grey.
  for (const double weak : {1.0, 0.7}) {
    TrackSummary results[2];
    for (int r = 0; r < 2; ++r) {
      TrackSetup setup = SequenceSetup(dir / "seq");
      TrackRunOptions o;
      o.config.filter.particles = 100;
      o.config.features.moving_canny_scale = weak;
      o.threads = 2;
      o.quiet = true;
      o.skip_bad_frames = true;
      o.look_ahead = r == 1;
      results[r] = Track(&setup, o);
    }
    EXPECT_EQ(results[1].skipped_frames, (std::vector<int>{3, 4, 11}));
    EXPECT_EQ(results[0].skipped_frames, results[1].skipped_frames);
    ASSERT_EQ(results[0].estimate.poses.size(), 12u);
    ASSERT_EQ(results[1].estimate.poses.size(), 12u);
    for (int k = 0; k < 12; ++k) {
      EXPECT_EQ(results[0].estimate.poses[k], results[1].estimate.poses[k])
          << "frame " << k << ", moving_canny_scale " << weak;
    }
    EXPECT_EQ(results[0].frames[1].lookahead_ms, 0.0);
    EXPECT_GT(results[1].frames[1].lookahead_ms, 0.0);
  }
  fs::remove_all(dir);
}

// filter.smoothing_lag L: the estimate of frame k is revised once, at frame
// k + L, from the weights there; the filter itself runs as without it, so
// the last frame (and frame 0) stay the same bit for bit. The overlay waits
// for the revised estimates and still has every frame, in order.
TEST(Track, SmoothingRevisesEarlierFramesOnly) {
  const fs::path dir = TempDir("track_smooth");
  testing::WriteTestSequence(dir / "seq", Model{}, Camera::Default(320, 240),
                             12, false);
  TrackSummary results[2];
  for (int r = 0; r < 2; ++r) {
    TrackSetup setup = SequenceSetup(dir / "seq");
    TrackRunOptions o;
    o.config.filter.particles = 100;
    o.config.filter.smoothing_lag = r == 0 ? 0 : 3;
    o.threads = 2;
    o.quiet = true;
    o.overlay_dir = dir / ("overlay" + std::to_string(r));
    o.overlay_images = true;
    results[r] = Track(&setup, o);
  }
  ASSERT_EQ(results[0].estimate.poses.size(), 12u);
  ASSERT_EQ(results[1].estimate.poses.size(), 12u);
  EXPECT_EQ(results[0].estimate.poses[0], results[1].estimate.poses[0]);
  EXPECT_EQ(results[0].estimate.poses[11], results[1].estimate.poses[11]);
  int revised = 0;
  for (int k = 1; k < 11; ++k) {
    revised += results[0].estimate.poses[k] != results[1].estimate.poses[k];
  }
  EXPECT_EQ(revised, 10);
  for (int r = 0; r < 2; ++r) {
    for (int k = 0; k < 12; ++k) {
      EXPECT_TRUE(fs::exists(dir / ("overlay" + std::to_string(r)) / "overlay" /
                             FrameFileName(k)))
          << r << " " << k;
    }
  }
  for (int k : {0, 11}) {
    const cv::Mat a =
        cv::imread((dir / "overlay0" / "overlay" / FrameFileName(k)).string());
    const cv::Mat b =
        cv::imread((dir / "overlay1" / "overlay" / FrameFileName(k)).string());
    ASSERT_FALSE(a.empty());
    ASSERT_FALSE(b.empty());
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0) << "frame " << k;
  }
  fs::remove_all(dir);
}

// Frames at twice the VGA resolution and focal length are measured at about
// VGA size (features.scale auto), and the result is still a good track.
TEST(Track, SharpFramesAreProcessedAtTheReferenceScale) {
  const fs::path dir = TempDir("track_hd");
  testing::WriteTestSequence(dir / "seq", Model{}, Camera::Default(1280, 960),
                             8, false);
  const PoseTable gt = ReadPoseCsv((dir / "seq" / "groundtruth.csv").string());
  cv::Rect auto_rect;
  for (const double scale : {0.0, 1.0}) {
    TrackSetup setup = SequenceSetup(dir / "seq");
    TrackRunOptions o;
    o.config.filter.particles = 150;
    o.config.features.scale = scale;
    o.threads = 2;
    o.quiet = true;
    const TrackSummary s = Track(&setup, o);
    ASSERT_EQ(s.estimate.poses.size(), 8u);
    if (scale == 0.0) {
      EXPECT_NEAR(s.processing_width, 644, 1);
      EXPECT_NEAR(s.processing_height, 483, 1);
    } else {
      EXPECT_EQ(s.processing_width, 1280);
    }
    // The reference rectangles are reported in input pixels: the same at
    // both resolutions, up to the rounding of the smaller image.
    const cv::Rect r = s.reference_rect[0];
    if (scale == 0.0) {
      auto_rect = r;
    } else {
      EXPECT_LE(std::abs(r.x - auto_rect.x), 2);
      EXPECT_LE(std::abs(r.y - auto_rect.y), 2);
      EXPECT_LE(std::abs(r.width - auto_rect.width), 3);
    }
    const nlohmann::json j = RunJson(s, o, "seq");
    EXPECT_EQ(j["processing"]["width"], s.processing_width);
    EXPECT_LT(MeanAbsDiffDeg(s.estimate, gt), 8.0) << "scale " << scale;
  }
  fs::remove_all(dir);
}

// Frames taken at a fraction of the exposure: the auto gain (features.gain)
// brings them back to a normal level, reports it, and the track holds.
TEST(Track, DarkFramesAreBrightenedForTheFeatures) {
  const fs::path dir = TempDir("track_dark");
  testing::WriteTestSequence(dir / "seq", Model{}, Camera::Default(), 8, false);
  const PoseTable gt = ReadPoseCsv((dir / "seq" / "groundtruth.csv").string());
  for (const fs::directory_entry& e :
       fs::directory_iterator(dir / "seq" / "frames")) {
    const cv::Mat frame = cv::imread(e.path().string());
    ASSERT_FALSE(frame.empty());
    cv::Mat dark;
    frame.convertTo(dark, -1, 0.2);
    ASSERT_TRUE(cv::imwrite(e.path().string(), dark));
  }
  const auto mean_error_deg = [&](const TrackSummary& s) {
    return MeanAbsDiffDeg(s.estimate, gt);
  };
  TrackRunOptions o;
  o.config.filter.particles = 150;
  o.threads = 2;
  o.quiet = true;
  TrackSetup setup = SequenceSetup(dir / "seq");
  const TrackSummary s = Track(&setup, o);
  ASSERT_EQ(s.estimate.poses.size(), 8u);
  ASSERT_GE(s.grey_p99, 0);
  EXPECT_LT(s.grey_p99, o.config.features.auto_gain_below);
  EXPECT_DOUBLE_EQ(
      s.gain,
      std::min(kMaxGain, o.config.features.auto_gain_level / s.grey_p99));
  const nlohmann::json j = RunJson(s, o, "seq");
  EXPECT_EQ(j["processing"]["gain"], s.gain);
  EXPECT_EQ(j["processing"]["grey_p99"], s.grey_p99);
  EXPECT_LT(mean_error_deg(s), 4.0);
  // With the gain fixed at 1 the frames are used as they are.
  o.config.features.gain = 1.0;
  TrackSetup plain_setup = SequenceSetup(dir / "seq");
  const TrackSummary plain = Track(&plain_setup, o);
  EXPECT_EQ(plain.gain, 1.0);
  EXPECT_EQ(plain.grey_p99, -1);
  // Measured: 0.80 deg with the gain (x6.9), 6.21 without.
  EXPECT_GT(mean_error_deg(plain), 2.0 * mean_error_deg(s));
  fs::remove_all(dir);
}

// An arm that starts held behind the body (the right one here, 20 deg back)
// moves the extension prior's onset there (prior.extension_from_init); an arm
// that starts in front keeps it at the coronal plane.
TEST(Track, ExtensionPriorStartsAtTheInitialPose) {
  const fs::path dir = TempDir("track_extension");
  const auto motion = [](int frame) {
    Pose x = testing::TestMotion(frame);
    x[Index(Dof::kRShoulderFlex)] = -20 * kDeg + 0.01 * frame;
    x[Index(Dof::kRShoulderAbd)] = 15 * kDeg;
    return x;
  };
  testing::WriteTestSequence(dir / "seq", Model{}, Camera::Default(), 4, false,
                             motion);
  TrackRunOptions o;
  o.config.filter.particles = 100;
  o.threads = 2;
  o.quiet = true;
  TrackSetup setup = SequenceSetup(dir / "seq");
  const TrackSummary s = Track(&setup, o);
  EXPECT_NEAR(s.extension_allowance[0], 20 * kDeg, 1e-12);
  EXPECT_EQ(s.extension_allowance[1], 0.0);
  const nlohmann::json j = RunJson(s, o, "seq");
  EXPECT_NEAR(j["extension_allowance_deg"]["right"].get<double>(), 20.0, 1e-9);
  EXPECT_EQ(j["extension_allowance_deg"]["left"].get<double>(), 0.0);
  EXPECT_EQ(j["config"]["prior"]["extension_from_init"], true);
  // The charge the likelihood puts on the arm starts there.
  const Model model;
  Likelihood lik(model, Camera::Default(), o.config.likelihood, 1);
  const cv::Mat frame = cv::imread(FramePath(dir / "seq", 0).string());
  FeatureExtractor fx(o.config.features);
  ImageFeatures f;
  fx.Compute(frame, &f, nullptr);
  lik.SetFrame(&f, model.rest_pose);
  Pose x = motion(0);
  x[Index(Dof::kRShoulderFlex)] = -30 * kDeg;
  EXPECT_GT(lik.Terms(x, 0).extension, 0.0);
  lik.SetExtensionAllowance(Side::kRight, s.extension_allowance[0]);
  EXPECT_NEAR(lik.Terms(x, 0).extension,
              ExtensionCost(x, Side::kRight,
                            o.config.likelihood.prior.extension_k, 20 * kDeg),
              1e-12);
  x[Index(Dof::kRShoulderFlex)] = -15 * kDeg;
  EXPECT_EQ(lik.Terms(x, 0).extension, 0.0);
  // Switched off, the onset stays at the plane.
  o.config.likelihood.prior.extension_from_init = false;
  TrackSetup off_setup = SequenceSetup(dir / "seq");
  const TrackSummary off = Track(&off_setup, o);
  EXPECT_EQ(off.extension_allowance[0], 0.0);
  EXPECT_EQ(off.extension_allowance[1], 0.0);
  fs::remove_all(dir);
}

class TrackCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(TempDir("cli"));
    testing::WriteTestSequence(*dir_ / "seq", Model{}, SmallCamera(), 6, true);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static fs::path Seq() { return *dir_ / "seq"; }
  static fs::path Dir() { return *dir_; }
  // A copy of the sequence to break.
  static fs::path Copy(const std::string& name) {
    const fs::path p = *dir_ / name;
    fs::remove_all(p);
    fs::copy(Seq(), p, fs::copy_options::recursive);
    return p;
  }
  // Writes cam2.yaml and init2.yaml (the test sequence's camera and a
  // first-frame pose) and returns the --camera and --init flags that name
  // them, for a video or image folder.
  static std::string CameraAndInitFlags() {
    std::ofstream(Dir() / "cam2.yaml")
        << "width: 160\nheight: 120\nK: [[131.2, 0, 79.5], [0, 131.2, 59.5], "
           "[0, 0, 1]]\n"
           "look_at: {eye: [0, 0, 2.4], target: [0, 0, 0], up: [0, 1, 0]}\n";
    std::ofstream(Dir() / "init2.yaml")
        << "pose_deg: {r_shoulder_flex: 0, r_shoulder_abd: 10, "
           "r_shoulder_rot: 0, r_elbow_flex: 20, l_shoulder_flex: 0, "
           "l_shoulder_abd: 10, l_shoulder_rot: 0, l_elbow_flex: 20}\n"
           "hand_rect: {right: [50, 80, 4, 4]}\n";
    return " --camera " + (Dir() / "cam2.yaml").string() + " --init " +
           (Dir() / "init2.yaml").string();
  }
  // The `pose:` block of an init file: frame 0 of the sequence's ground
  // truth.
  static std::string GroundTruthPose() {
    const PoseTable gt = ReadPoseCsv((Seq() / "groundtruth.csv").string());
    std::ostringstream init;
    init.precision(17);
    init << "pose:\n";
    for (int d = 0; d < kNumDofs; ++d) {
      init << "  " << kDofNames[d] << ": " << gt.poses[0][d] << "\n";
    }
    return init.str();
  }
  // The `joints_px:` block: where the sequence's camera sees every joint of
  // `sides` (hand tips included) at that pose.
  static std::string GroundTruthJoints(std::initializer_list<Side> sides) {
    const PoseTable gt = ReadPoseCsv((Seq() / "groundtruth.csv").string());
    const Kinematics kin = ForwardKinematics(Model{}, gt.poses[0]);
    std::ostringstream joints;
    joints.precision(17);
    joints << "joints_px:\n";
    for (Side s : sides) {
      for (int j = 0; j < kJointsPerArm; ++j) {
        const Eigen::Vector2d uv =
            *SmallCamera().Project(JointOf(kin.arms[static_cast<int>(s)], j));
        joints << "  " << JointPixelName(s, j) << ": [" << uv.x() << ", "
               << uv.y() << "]\n";
      }
    }
    return joints.str();
  }
  // An init file with that pose and the hand rectangles of `run` (the
  // run.json of a track of the sequence).
  static std::string GroundTruthInit(const nlohmann::json& run) {
    std::ostringstream init;
    init << GroundTruthPose() << "hand_rect:\n";
    for (const char* side : {"right", "left"}) {
      const auto r = run["hand_rect"][side].get<std::vector<int>>();
      init << "  " << side << ": [" << r[0] << ", " << r[1] << ", " << r[2]
           << ", " << r[3] << "]\n";
    }
    return init.str();
  }
  static const std::string kFlags;
  static fs::path* dir_;
};
fs::path* TrackCommand::dir_ = nullptr;
const std::string TrackCommand::kFlags =
    " --particles 40 --threads 2 --seed 3 --quiet";

TEST_F(TrackCommand, WritesEstimateAndRunJson) {
  const fs::path out = Dir() / "out_basic";
  ASSERT_EQ(RunTrack(Seq().string() + " -o " + out.string() + kFlags), 0);
  const PoseTable est = ReadPoseCsv((out / "estimate.csv").string());
  EXPECT_EQ(est.frames.size(), 6u);
  const auto j = nlohmann::json::parse(ReadText(out / "run.json"));
  for (const char* key : {"version", "seed", "threads", "particles", "config",
                          "frame_count", "fps", "ms_per_frame_median",
                          "per_frame", "skipped_frames", "timing"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["seed"], 3);
  EXPECT_EQ(j["threads"], 2);
  EXPECT_EQ(j["particles"], 40);
  EXPECT_EQ(j["per_frame"].size(), 6u);
  EXPECT_TRUE(j["per_frame"][1].contains("ess"));
  // The local search is on by default: its gains per arm, and the number of
  // hand-colour proposals it weighed.
  EXPECT_EQ(j["per_frame"][1]["search_gain"].size(), 2u);
  EXPECT_TRUE(j["per_frame"][1]["proposals"].is_number_integer());
  EXPECT_TRUE(j["per_frame"][1]["proposals_ms"].is_number());
  for (const char* key :
       {"features_ms", "weighting_ms", "resampling_ms", "lookahead_ms"}) {
    EXPECT_TRUE(j["timing"].contains(key)) << key;
    EXPECT_TRUE(j["per_frame"][1].contains(key)) << key;
  }
  // The next frame's edges are computed during every frame's weighting but
  // the last.
  EXPECT_GT(j["per_frame"][1]["lookahead_ms"].get<double>(), 0.0);
  EXPECT_EQ(j["per_frame"][5]["lookahead_ms"].get<double>(), 0.0);
  // Existing output without --force: refused, left alone.
  EXPECT_EQ(RunTrack(Seq().string() + " -o " + out.string() + kFlags), 2);
  EXPECT_TRUE(fs::exists(out / "estimate.csv"));
  EXPECT_EQ(
      RunTrack(Seq().string() + " -o " + out.string() + kFlags + " --force"),
      0);
}

TEST_F(TrackCommand, SearchGainsInRunJsonSameOutputWhateverTheThreads) {
  const fs::path config = Dir() / "search.yaml";
  // min_gain 0: the search's pose is taken wherever it is any better.
  std::ofstream(config) << "filter: {search: {rounds: 2, min_gain: 0}}\n";
  std::string est[2];
  for (int t = 1; t <= 2; ++t) {
    const fs::path out = Dir() / ("out_search_" + std::to_string(t));
    ASSERT_EQ(RunTrack(Seq().string() + " -o " + out.string() +
                       " --particles 40 --seed 3 --quiet --config " +
                       config.string() + " --threads " + std::to_string(t)),
              0);
    est[t - 1] = ReadText(out / "estimate.csv");
    const auto j = nlohmann::json::parse(ReadText(out / "run.json"));
    EXPECT_EQ(j["config"]["filter"]["search"]["rounds"], 2);
    double taken = 0.0;
    for (const auto& f : j["per_frame"]) {
      ASSERT_TRUE(f.contains("search_gain"));
      for (double g : f["search_gain"].get<std::vector<double>>()) {
        EXPECT_GE(g, 0.0);
        taken += g;
      }
    }
    EXPECT_GT(taken, 0.0);
  }
  EXPECT_EQ(est[0], est[1]);
}

TEST_F(TrackCommand, ThreadsDefaultToEveryHardwareThreadSameOutput) {
  const fs::path one = Dir() / "out_threads_1";
  const fs::path all = Dir() / "out_threads_default";
  const std::string flags = " --particles 40 --seed 3 --quiet";
  ASSERT_EQ(
      RunTrack(Seq().string() + " -o " + one.string() + flags + " --threads 1"),
      0);
  ASSERT_EQ(RunTrack(Seq().string() + " -o " + all.string() + flags), 0);
  const auto j = nlohmann::json::parse(ReadText(all / "run.json"));
  EXPECT_EQ(j["threads"], HardwareThreads());
  EXPECT_EQ(ReadText(all / "estimate.csv"), ReadText(one / "estimate.csv"));
}

TEST_F(TrackCommand, MonocularOnlyFrameZeroOfTheGroundTruthIsRead) {
  const fs::path cut = Copy("seq_cut");
  PoseTable gt = ReadPoseCsv((cut / "groundtruth.csv").string());
  gt.frames.resize(1);
  gt.poses.resize(1);
  WritePoseCsv((cut / "groundtruth.csv").string(), gt);
  fs::remove_all(cut / "masks");
  fs::remove_all(cut / "depth");
  fs::remove(cut / "joints3d.csv");
  fs::remove(cut / "joints2d.csv");
  const fs::path a = Dir() / "out_full", b = Dir() / "out_cut";
  ASSERT_EQ(
      RunTrack(Seq().string() + " -o " + a.string() + kFlags + " --force"), 0);
  ASSERT_EQ(RunTrack(cut.string() + " -o " + b.string() + kFlags + " --force"),
            0);
  const std::string ea = ReadText(a / "estimate.csv");
  EXPECT_FALSE(ea.empty());
  EXPECT_EQ(ea, ReadText(b / "estimate.csv"));
}

TEST_F(TrackCommand, InitAndModelFilesReplaceTheSequencesOwn) {
  // The ground truth's frame 0 and the hand rectangles the tracker took from
  // it, written as an init file: the same track, bit for bit, with
  // groundtruth.csv gone.
  const fs::path ref = Dir() / "out_init_ref";
  ASSERT_EQ(RunTrack(Seq().string() + " -o " + ref.string() + kFlags), 0);
  auto run = nlohmann::json::parse(ReadText(ref / "run.json"));
  EXPECT_EQ(run["init_source"], "groundtruth.csv");
  EXPECT_EQ(run["model_source"], "sequence.yaml");
  std::ofstream(Dir() / "init_seq.yaml") << GroundTruthInit(run);
  const fs::path no_gt = Copy("seq_no_gt");
  fs::remove(no_gt / "groundtruth.csv");
  const fs::path out = Dir() / "out_init_file";
  ASSERT_EQ(RunTrack(no_gt.string() + " -o " + out.string() + " --init " +
                     (Dir() / "init_seq.yaml").string() + kFlags),
            0);
  EXPECT_EQ(ReadText(out / "estimate.csv"), ReadText(ref / "estimate.csv"));
  run = nlohmann::json::parse(ReadText(out / "run.json"));
  EXPECT_EQ(run["init_source"], "init file");
  // Without --init that copy has no initial pose.
  EXPECT_EQ(RunTrack(no_gt.string() + " -o " + (Dir() / "out_no_gt").string() +
                     kFlags),
            2);

  // A model with 20 % longer forearms tracks differently, and says so.
  Model longer;
  for (ArmDims& arm : longer.arms) arm.forearm.length *= 1.2;
  YAML::Emitter model_yaml;
  EmitModel(longer, &model_yaml);
  std::ofstream(Dir() / "model_long.yaml") << model_yaml.c_str() << "\n";
  const fs::path out_model = Dir() / "out_model_long";
  ASSERT_EQ(
      RunTrack(Seq().string() + " -o " + out_model.string() + " --model " +
               (Dir() / "model_long.yaml").string() + kFlags),
      0);
  run = nlohmann::json::parse(ReadText(out_model / "run.json"));
  EXPECT_EQ(run["model_source"], "--model");
  EXPECT_NE(ReadText(out_model / "estimate.csv"),
            ReadText(ref / "estimate.csv"));

  // A sequence's camera is its own.
  const fs::path bad = Dir() / "out_seq_camera";
  EXPECT_EQ(RunTrack(Seq().string() + " -o " + bad.string() + kFlags +
                     CameraAndInitFlags()),
            2);
  EXPECT_FALSE(fs::exists(bad));
}

TEST_F(TrackCommand, LimbLengthsAreFittedToTheJointsOfFrameZero) {
  const fs::path ref = Dir() / "out_fit_ref";
  ASSERT_EQ(
      RunTrack(Seq().string() + " -o " + ref.string() + kFlags + " --force"),
      0);
  const auto ref_run = nlohmann::json::parse(ReadText(ref / "run.json"));
  const std::string init =
      GroundTruthInit(ref_run) + GroundTruthJoints({Side::kRight, Side::kLeft});
  std::ofstream(Dir() / "init_fit.yaml") << init << "fit_lengths: true\n";
  std::ofstream(Dir() / "init_fit_pose_kept.yaml")
      << init << "fit_lengths: true\npose_sd_deg: 0\n";
  std::ofstream(Dir() / "init_no_fit.yaml") << init << "pose_sd_deg: 0\n";
  // A model with 20 % longer forearms than the person's.
  Model wrong;
  for (ArmDims& arm : wrong.arms) arm.forearm.length *= 1.2;
  YAML::Emitter model_yaml;
  EmitModel(wrong, &model_yaml);
  std::ofstream(Dir() / "model_wrong.yaml") << model_yaml.c_str() << "\n";
  const std::string model = " --model " + (Dir() / "model_wrong.yaml").string();

  const fs::path out = Dir() / "out_fit";
  ASSERT_EQ(
      RunTrack(Seq().string() + " -o " + out.string() + model + " --init " +
               (Dir() / "init_fit.yaml").string() + kFlags + " --force"),
      0);
  const auto run = nlohmann::json::parse(ReadText(out / "run.json"));
  EXPECT_EQ(run["model_source"], "--model (limb lengths fitted)");
  const auto scale = run["limb_lengths"]["scale"].get<std::vector<double>>();
  const auto fitted = run["limb_lengths"]["fitted"].get<std::vector<bool>>();
  const std::vector<double> truth = {1.0, 1.0 / 1.2, 1.0, 1.0};
  ASSERT_EQ(scale.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(scale[i], truth[i], 1e-6) << i;
    // At 160x120 the shoulders are 22 px apart: 1 px on each would move
    // their width by about 6 %, so it is not fitted.
    EXPECT_EQ(fitted[i], i < 3) << i;
  }
  EXPECT_TRUE(run["limb_lengths"]["shoulders_too_close"].get<bool>());
  EXPECT_NEAR(run["limb_lengths"]["forearm_m"].get<double>(),
              Model{}.arms[0].forearm.length, 1e-6);
  EXPECT_LT(run["limb_lengths"]["rms_px"].get<double>(), 1e-4);
  // Exact joints at the given pose: the pose, refined with the lengths,
  // stays.
  for (const auto& [dof, change] :
       run["initial_pose_fit"]["pose_change_deg"].items()) {
    EXPECT_LT(std::abs(change.get<double>()), 1e-4) << dof;
  }
  EXPECT_GT(run["limb_lengths"]["sd_1px"][1].get<double>(), 0.0);

  // With the pose kept as given, the track is the one with a model file of
  // the fitted lengths, bit for bit; without fit_lengths, and with the pose
  // kept, the same joints only check the camera.
  const fs::path out_kept = Dir() / "out_fit_pose_kept";
  ASSERT_EQ(RunTrack(Seq().string() + " -o " + out_kept.string() + model +
                     " --init " + (Dir() / "init_fit_pose_kept.yaml").string() +
                     kFlags + " --force"),
            0);
  const auto kept = nlohmann::json::parse(ReadText(
      out_kept / "run.json"))["limb_lengths"]["scale"]
                        .get<std::vector<double>>();
  ASSERT_EQ(kept.size(), 4u);
  Model fitted_model = wrong;
  for (ArmDims& arm : fitted_model.arms) {
    arm.upper_arm.length *= kept[0];
    arm.forearm.length *= kept[1];
    arm.hand.length *= kept[2];
  }
  fitted_model.shoulder_half_width *= kept[3];
  YAML::Emitter fitted_yaml;
  EmitModel(fitted_model, &fitted_yaml);
  std::ofstream(Dir() / "model_fitted.yaml") << fitted_yaml.c_str() << "\n";
  const fs::path out_file = Dir() / "out_fitted_file";
  ASSERT_EQ(
      RunTrack(Seq().string() + " -o " + out_file.string() + " --model " +
               (Dir() / "model_fitted.yaml").string() + " --init " +
               (Dir() / "init_no_fit.yaml").string() + kFlags + " --force"),
      0);
  EXPECT_EQ(ReadText(out_kept / "estimate.csv"),
            ReadText(out_file / "estimate.csv"));
  const fs::path out_no_fit = Dir() / "out_no_fit";
  ASSERT_EQ(RunTrack(Seq().string() + " -o " + out_no_fit.string() + model +
                     " --init " + (Dir() / "init_no_fit.yaml").string() +
                     kFlags + " --force"),
            0);
  const auto no_fit = nlohmann::json::parse(ReadText(out_no_fit / "run.json"));
  EXPECT_FALSE(no_fit.contains("limb_lengths"));
  EXPECT_FALSE(no_fit.contains("initial_pose_fit"));
  EXPECT_EQ(no_fit["model_source"], "--model");
  EXPECT_NE(ReadText(out_kept / "estimate.csv"),
            ReadText(out_no_fit / "estimate.csv"));

  // fit_lengths without joints: exit 2, naming the key.
  std::ofstream(Dir() / "init_fit_bad.yaml")
      << GroundTruthInit(ref_run) << "fit_lengths: true\n";
  const fs::path bad = Dir() / "out_fit_bad";
  EXPECT_EQ(RunTrack(Seq().string() + " -o " + bad.string() + " --init " +
                     (Dir() / "init_fit_bad.yaml").string() + kFlags),
            2);
  EXPECT_FALSE(fs::exists(bad));
}

TEST_F(TrackCommand, ModelFileKeepsTheSequencesFixedDofs) {
  // A one-arm sequence (the left arm held still) tracked with a model file
  // that fixes nothing: the left arm stays at its initial pose.
  Model one_arm;
  for (int d = FirstDof(Side::kLeft); d < kNumDofs; ++d)
    one_arm.fixed[d] = true;
  const fs::path seq = Dir() / "seq_one_arm";
  testing::WriteTestSequence(seq, one_arm, SmallCamera(), 4, true);
  YAML::Emitter model_yaml;
  EmitModel(Model{}, &model_yaml);
  std::ofstream(Dir() / "model_free.yaml") << model_yaml.c_str() << "\n";
  const fs::path out = Dir() / "out_one_arm_model";
  ASSERT_EQ(RunTrack(seq.string() + " -o " + out.string() + " --model " +
                     (Dir() / "model_free.yaml").string() + kFlags),
            0);
  const PoseTable est = ReadPoseCsv((out / "estimate.csv").string());
  ASSERT_EQ(est.poses.size(), 4u);
  bool right_moved = false;
  for (std::size_t k = 1; k < est.poses.size(); ++k) {
    for (int d = 0; d < kNumDofs; ++d) {
      if (d >= FirstDof(Side::kLeft)) {
        EXPECT_EQ(est.poses[k][d], est.poses[0][d]) << k << " " << d;
      } else if (est.poses[k][d] != est.poses[0][d]) {
        right_moved = true;
      }
    }
  }
  EXPECT_TRUE(right_moved);
}

TEST_F(TrackCommand, HandRectanglesComeFromMarkedHands) {
  // No hand_rect, the right arm's joints marked: the right hand's rectangle
  // is where the fitted pose projects it, as on the sequence itself, and
  // the left hand uses the right's histogram.
  const fs::path ref = Dir() / "out_rects_ref";
  ASSERT_EQ(
      RunTrack(Seq().string() + " -o " + ref.string() + kFlags + " --force"),
      0);
  const auto ref_rect =
      nlohmann::json::parse(ReadText(ref / "run.json"))["hand_rect"]["right"]
          .get<std::vector<int>>();
  std::ofstream(Dir() / "init_no_rects.yaml")
      << GroundTruthPose() << GroundTruthJoints({Side::kRight});
  const fs::path out = Dir() / "out_rects_from_joints";
  ASSERT_EQ(
      RunTrack(Seq().string() + " -o " + out.string() + " --init " +
               (Dir() / "init_no_rects.yaml").string() + kFlags + " --force"),
      0);
  const auto run = nlohmann::json::parse(ReadText(out / "run.json"));
  ASSERT_TRUE(run["hand_rect"].contains("right"));
  EXPECT_FALSE(run["hand_rect"].contains("left"));
  const auto rect = run["hand_rect"]["right"].get<std::vector<int>>();
  ASSERT_EQ(rect.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(rect[i], ref_rect[i], 1) << i;
}

TEST_F(TrackCommand, BadFlagsAndInputExitTwoWithoutOutput) {
  const fs::path out = Dir() / "out_bad";
  fs::remove_all(out);
  EXPECT_EQ(RunTrack(Seq().string() + " -o " + out.string() +
                     " --particles 0 --quiet"),
            2);
  EXPECT_EQ(RunTrack(Seq().string() + " -o " + out.string() +
                     " --particles -3 --quiet"),
            2);
  EXPECT_EQ(
      RunTrack(Seq().string() + " -o " + out.string() + " --threads 0 --quiet"),
      2);
  EXPECT_EQ(RunTrack((Dir() / "nothing").string() + " -o " + out.string()), 2);
  // Missing frame in the middle.
  const fs::path missing = Copy("seq_missing");
  fs::remove(FramePath(missing, 3));
  EXPECT_EQ(RunTrack(missing.string() + " -o " + out.string() + kFlags), 2);
  // No frames at all.
  const fs::path empty = Copy("seq_empty");
  fs::remove_all(empty / "frames");
  EXPECT_EQ(RunTrack(empty.string() + " -o " + out.string() + kFlags), 2);
  // Truncated frame.
  const fs::path trunc = Copy("seq_trunc");
  {
    const std::string png = ReadText(FramePath(trunc, 2));
    std::ofstream(FramePath(trunc, 2), std::ios::binary | std::ios::trunc)
        << png.substr(0, png.size() / 3);
  }
  EXPECT_EQ(RunTrack(trunc.string() + " -o " + out.string() + kFlags), 2);
  // Differently sized frame.
  const fs::path sized = Copy("seq_size");
  cv::imwrite(FramePath(sized, 4).string(),
              cv::Mat(60, 80, CV_8UC3, cv::Scalar(1, 2, 3)));
  EXPECT_EQ(RunTrack(sized.string() + " -o " + out.string() + kFlags), 2);
  // Empty image folder, unreadable video.
  fs::create_directories(Dir() / "empty_folder");
  std::ofstream(Dir() / "cam.yaml")
      << "width: 160\nheight: 120\nfx: 131\nfy: 131\n"
         "cx: 79.5\ncy: 59.5\n"
         "look_at: {eye: [0, 0, 2.4], target: [0, 0, 0]}\n";
  std::ofstream(Dir() / "init.yaml")
      << "pose: {r_shoulder_flex: 0, r_shoulder_abd: 0, r_shoulder_rot: 0, "
         "r_elbow_flex: 0, l_shoulder_flex: 0, l_shoulder_abd: 0, "
         "l_shoulder_rot: 0, l_elbow_flex: 0}\nhand_rect: {right: [10, 10, 5, "
         "5]}\n";
  const std::string video_flags = " --camera " + (Dir() / "cam.yaml").string() +
                                  " --init " + (Dir() / "init.yaml").string();
  EXPECT_EQ(RunTrack((Dir() / "empty_folder").string() + " -o " + out.string() +
                     video_flags + kFlags),
            2);
  std::ofstream(Dir() / "junk.mp4") << "this is not a video";
  EXPECT_EQ(RunTrack((Dir() / "junk.mp4").string() + " -o " + out.string() +
                     video_flags + kFlags),
            2);
  EXPECT_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(Dir())) {
    EXPECT_EQ(e.path().filename().string().find("out_bad"), std::string::npos)
        << "left behind: " << e.path();
  }
}

TEST_F(TrackCommand, SkipBadFramesPredictsThroughThem) {
  const fs::path bad = Copy("seq_skip");
  std::ofstream(FramePath(bad, 3), std::ios::binary | std::ios::trunc)
      << "garbage";
  const fs::path out = Dir() / "out_skip";
  EXPECT_EQ(RunTrack(bad.string() + " -o " + out.string() + kFlags), 2);
  EXPECT_FALSE(fs::exists(out));
  ASSERT_EQ(RunTrack(bad.string() + " -o " + out.string() + kFlags +
                     " --skip-bad-frames"),
            0);
  const auto j = nlohmann::json::parse(ReadText(out / "run.json"));
  EXPECT_EQ(j["skipped_frames"], nlohmann::json::array({3}));
  EXPECT_EQ(ReadPoseCsv((out / "estimate.csv").string()).frames.size(), 6u);

  // Two in a row right after the first frame, and the last: the next
  // frame's edges are computed during a frame's weighting, and a skipped
  // frame must neither use nor lose them. Whether the last frame is readable
  // changes nothing of the filter before it: with only 1 and 2 unreadable,
  // frames 0-4 come out the same, and frame 5 is measured instead of
  // predicted. (Without smoothing: with it, the last frame's weights revise
  // the estimates of the frames within the lag before it.)
  const fs::path config = Dir() / "no_smoothing.yaml";
  std::ofstream(config) << "filter: {smoothing_lag: 0}\n";
  const auto track_without = [&](const std::string& name,
                                 const std::vector<int>& unreadable) {
    const fs::path seq = Copy("seq_" + name);
    for (int k : unreadable) {
      std::ofstream(FramePath(seq, k), std::ios::binary | std::ios::trunc)
          << "garbage";
    }
    const fs::path dir = Dir() / ("out_" + name);
    EXPECT_EQ(RunTrack(seq.string() + " -o " + dir.string() + kFlags +
                       " --skip-bad-frames --config " + config.string()),
              0);
    const auto run = nlohmann::json::parse(ReadText(dir / "run.json"));
    EXPECT_EQ(run["skipped_frames"].get<std::vector<int>>(), unreadable);
    return ReadPoseCsv((dir / "estimate.csv").string());
  };
  const PoseTable est2 = track_without("skip2", {1, 2, 5});
  const PoseTable est3 = track_without("skip3", {1, 2});
  ASSERT_EQ(est2.frames.size(), 6u);
  ASSERT_EQ(est3.frames.size(), 6u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(est2.poses[k], est3.poses[k]) << "frame " << k;
  }
  EXPECT_NE(est2.poses[5], est3.poses[5]);
}

TEST_F(TrackCommand, ImageFolderWithCameraAndInit) {
  const fs::path out = Dir() / "out_folder";
  const std::string flags = CameraAndInitFlags();
  EXPECT_EQ(RunTrack((Seq() / "frames").string() + " -o " + out.string() +
                     flags + kFlags + " --force"),
            0);
  EXPECT_EQ(ReadPoseCsv((out / "estimate.csv").string()).frames.size(), 6u);
  // Camera with a missing field; init with a NaN.
  std::ofstream(Dir() / "cam_bad.yaml")
      << "width: 160\nfx: 131\nfy: 131\ncx: 79\ncy: 59\n"
         "look_at: {eye: [0, 0, 2.4], target: [0, 0, 0]}\n";
  const fs::path out_bad = Dir() / "out_folder_bad";
  EXPECT_EQ(RunTrack((Seq() / "frames").string() + " -o " + out_bad.string() +
                     " --camera " + (Dir() / "cam_bad.yaml").string() +
                     " --init " + (Dir() / "init2.yaml").string() + kFlags),
            2);
  std::ofstream(Dir() / "init_nan.yaml")
      << "pose: {r_shoulder_flex: .nan, r_shoulder_abd: 0, r_shoulder_rot: 0, "
         "r_elbow_flex: 0, l_shoulder_flex: 0, l_shoulder_abd: 0, "
         "l_shoulder_rot: 0, l_elbow_flex: 0}\nhand_rect: {right: [10, 10, 5, "
         "5]}\n";
  EXPECT_EQ(RunTrack((Seq() / "frames").string() + " -o " + out_bad.string() +
                     " --camera " + (Dir() / "cam2.yaml").string() +
                     " --init " + (Dir() / "init_nan.yaml").string() + kFlags),
            2);
  EXPECT_FALSE(fs::exists(out_bad));
}

TEST_F(TrackCommand, LensDistortionIsRemovedBeforeTracking) {
  const std::string flags = CameraAndInitFlags();  // writes cam2, init2
  const CameraFile pinhole =
      LoadCameraFileStrict((Dir() / "cam2.yaml").string());
  const std::vector<double> k = {-0.3, 0.1, 0.001, -0.001, -0.02};
  const LensDistortion lens(k, "test");
  const Camera& cam = pinhole.camera;
  const fs::path recorded = Dir() / "frames_lens";
  const fs::path restored = Dir() / "frames_restored";
  fs::create_directories(recorded);
  fs::create_directories(restored);
  const Undistorter undistorter(cam, lens);
  for (int i = 0; i < 6; ++i) {
    const cv::Mat frame = cv::imread(FramePath(Seq(), i).string());
    const cv::Mat through_lens = testing::ThroughLens(frame, cam, lens);
    cv::Mat back;
    undistorter.Apply(through_lens, &back);
    const fs::path name = FramePath(Seq(), i).filename();
    cv::imwrite((recorded / name).string(), through_lens);
    cv::imwrite((restored / name).string(), back);
  }
  std::ofstream(Dir() / "cam_lens.yaml")
      << ReadText(Dir() / "cam2.yaml")
      << "distortion: [-0.3, 0.1, 0.001, -0.001, -0.02]\n";
  // The right hand's rectangle of init2.yaml, drawn on the recorded frame,
  // in the undistorted frame.
  const cv::Rect hand = undistorter.MapRect(cv::Rect(50, 80, 4, 4));
  std::ofstream(Dir() / "init_restored.yaml")
      << "pose_deg: {r_shoulder_flex: 0, r_shoulder_abd: 10, "
         "r_shoulder_rot: 0, r_elbow_flex: 20, l_shoulder_flex: 0, "
         "l_shoulder_abd: 10, l_shoulder_rot: 0, l_elbow_flex: 20}\n"
         "hand_rect: {right: ["
      << hand.x << ", " << hand.y << ", " << hand.width << ", " << hand.height
      << "]}\n";
  const std::string init2 = " --init " + (Dir() / "init2.yaml").string();

  // Tracked with the lens given: the same track, bit for bit, as the frames
  // undistorted beforehand and tracked as a pinhole camera's.
  const fs::path out_lens = Dir() / "out_lens";
  const fs::path out_restored = Dir() / "out_restored";
  const fs::path out_ignored = Dir() / "out_lens_ignored";
  ASSERT_EQ(
      RunTrack(recorded.string() + " -o " + out_lens.string() + " --camera " +
               (Dir() / "cam_lens.yaml").string() + init2 + kFlags),
      0);
  ASSERT_EQ(
      RunTrack(restored.string() + " -o " + out_restored.string() +
               " --camera " + (Dir() / "cam2.yaml").string() + " --init " +
               (Dir() / "init_restored.yaml").string() + kFlags),
      0);
  EXPECT_EQ(ReadText(out_lens / "estimate.csv"),
            ReadText(out_restored / "estimate.csv"));
  auto run = nlohmann::json::parse(ReadText(out_lens / "run.json"));
  EXPECT_EQ(run["lens_distortion"].get<std::vector<double>>(), k);
  run = nlohmann::json::parse(ReadText(out_restored / "run.json"));
  EXPECT_TRUE(run["lens_distortion"].empty());
  // Without the coefficients the recorded frames give another track.
  ASSERT_EQ(RunTrack(recorded.string() + " -o " + out_ignored.string() + flags +
                     kFlags),
            0);
  EXPECT_NE(ReadText(out_lens / "estimate.csv"),
            ReadText(out_ignored / "estimate.csv"));

  // A coefficient list of the wrong length: exit 2, nothing written.
  std::ofstream(Dir() / "cam_lens_bad.yaml")
      << ReadText(Dir() / "cam2.yaml") << "distortion: [-0.3, 0.1, 0.001]\n";
  const fs::path out_bad = Dir() / "out_lens_bad";
  EXPECT_EQ(
      RunTrack(recorded.string() + " -o " + out_bad.string() + " --camera " +
               (Dir() / "cam_lens_bad.yaml").string() + init2 + kFlags),
      2);
  EXPECT_FALSE(fs::exists(out_bad));
}

TEST_F(TrackCommand, CameraIsPlacedFromTheJointsOfFrameZero) {
  const std::string flags = CameraAndInitFlags();  // writes cam2, init2
  const Camera placed =
      LoadCameraFileStrict((Dir() / "cam2.yaml").string()).camera;
  std::ofstream(Dir() / "cam_intrinsics.yaml")
      << "width: 160\nheight: 120\nK: [[131.2, 0, 79.5], [0, 131.2, 59.5], "
         "[0, 0, 1]]\n";
  // init2.yaml's pose and hand, and where cam2.yaml sees its joints.
  Pose pose;
  pose << 0, 10 * kDeg, 0, 20 * kDeg, 0, 10 * kDeg, 0, 20 * kDeg;
  const Kinematics kin = ForwardKinematics(Model{}, pose);
  const auto write_init = [&](const std::string& name,
                              const std::string& joints) {
    std::ofstream(Dir() / name)
        << ReadText(Dir() / "init2.yaml") << "joints_px: {" << joints << "}\n";
    return " --init " + (Dir() / name).string();
  };
  std::ostringstream exact;
  exact.precision(17);
  for (Side s : kSides) {
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector2d uv =
          *placed.Project(JointOf(kin.arms[static_cast<int>(s)], j));
      exact << (exact.tellp() > 0 ? ", " : "") << JointPixelName(s, j) << ": ["
            << uv.x() << ", " << uv.y() << "]";
    }
  }
  const std::string joints_init = write_init("init_joints.yaml", exact.str());
  const std::string intrinsics =
      " --camera " + (Dir() / "cam_intrinsics.yaml").string();

  // No pose in the camera file: placed from the joints, where cam2.yaml is,
  // and the same track as with cam2.yaml. Both tracks without the local
  // search, whose all-or-nothing hand-over (filter.search.min_gain) turns the
  // cameras' rounding differences into different tracks on some frames.
  const fs::path no_search = Dir() / "no_search.yaml";
  std::ofstream(no_search) << "filter: {search: {rounds: 0}}\n";
  const std::string track_flags = kFlags + " --config " + no_search.string();
  const fs::path out = Dir() / "out_placed";
  ASSERT_EQ(RunTrack((Seq() / "frames").string() + " -o " + out.string() +
                     intrinsics + joints_init + track_flags),
            0);
  auto run = nlohmann::json::parse(ReadText(out / "run.json"));
  EXPECT_EQ(run["camera"]["pose_source"], "joints_px");
  EXPECT_LT(run["camera"]["joints_rms_px"].get<double>(), 1e-4);
  // The pose was refined with the camera (pose_sd_deg defaults to 10), and
  // exact joints leave it where it was.
  EXPECT_TRUE(run["initial_pose_fit"]["camera_refined"].get<bool>());
  for (const auto& [dof, change] :
       run["initial_pose_fit"]["pose_change_deg"].items()) {
    EXPECT_LT(std::abs(change.get<double>()), 1e-3) << dof;
  }
  const auto t = run["camera"]["camera_from_world"]["translation"]
                     .get<std::vector<double>>();
  ASSERT_EQ(t.size(), 3u);
  const auto r = run["camera"]["camera_from_world"]["rotation"]
                     .get<std::vector<std::vector<double>>>();
  ASSERT_EQ(r.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(t[i], placed.camera_from_world.translation()[i], 1e-6);
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(r[i][j], placed.camera_from_world.linear()(i, j), 1e-6);
    }
  }
  const fs::path out_given = Dir() / "out_placed_given";
  ASSERT_EQ(RunTrack((Seq() / "frames").string() + " -o " + out_given.string() +
                     flags + track_flags),
            0);
  const PoseTable a = ReadPoseCsv((out / "estimate.csv").string());
  const PoseTable b = ReadPoseCsv((out_given / "estimate.csv").string());
  ASSERT_EQ(a.poses.size(), b.poses.size());
  // The cameras differ by rounding, which the filter's resampling can
  // amplify, so the tracks agree closely rather than bit for bit.
  // Measured: 0.02 deg on average.
  EXPECT_LT(MeanAbsDiffDeg(a, b), 1.0);
  run = nlohmann::json::parse(ReadText(out_given / "run.json"));
  EXPECT_EQ(run["camera"]["pose_source"], "camera file");
  EXPECT_FALSE(run["camera"].contains("joints_rms_px"));

  // With a pose in the camera file the joints only check it.
  const fs::path out_check = Dir() / "out_placed_check";
  ASSERT_EQ(RunTrack((Seq() / "frames").string() + " -o " + out_check.string() +
                     " --camera " + (Dir() / "cam2.yaml").string() +
                     joints_init + kFlags),
            0);
  run = nlohmann::json::parse(ReadText(out_check / "run.json"));
  EXPECT_EQ(run["camera"]["pose_source"], "camera file");
  EXPECT_LT(run["camera"]["joints_rms_px"].get<double>(), 1e-6);
  EXPECT_FALSE(run["initial_pose_fit"]["camera_refined"].get<bool>());

  // Frame 0 of the overlay marks the joints with white crosses.
  const fs::path out_marked = Dir() / "out_placed_marked";
  ASSERT_EQ(
      RunTrack((Seq() / "frames").string() + " -o " + out_marked.string() +
               " --camera " + (Dir() / "cam2.yaml").string() + joints_init +
               kFlags + " --overlay-frames --frames 1"),
      0);
  const cv::Mat first =
      cv::imread((out_marked / "overlay" / "000000.png").string());
  ASSERT_FALSE(first.empty());
  const Eigen::Vector2d elbow = *placed.Project(JointOf(kin.arms[0], 1));
  const cv::Point at(static_cast<int>(std::lround(elbow.x())),
                     static_cast<int>(std::lround(elbow.y())));
  EXPECT_EQ(first.at<cv::Vec3b>(at), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(first.at<cv::Vec3b>(at + cv::Point(3, 0)),
            cv::Vec3b(255, 255, 255));

  // Refused, exit 2 and nothing written: no pose and no joints; joints that
  // no camera pose fits; an unknown joint; a joint outside the image; too
  // few joints.
  const fs::path bad = Dir() / "out_placed_bad";
  const std::string frames =
      (Seq() / "frames").string() + " -o " + bad.string() + intrinsics + kFlags;
  EXPECT_EQ(RunTrack(frames + " --init " + (Dir() / "init2.yaml").string()), 2);
  EXPECT_EQ(RunTrack(frames + write_init("init_j1.yaml",
                                         "r_shoulder: [5, 5], r_elbow: [150, "
                                         "8], r_wrist: [20, 110], l_shoulder: "
                                         "[80, 60], l_elbow: [82, 61], "
                                         "l_wrist: [150, 115]")),
            2);
  EXPECT_EQ(RunTrack(frames + write_init("init_j2.yaml",
                                         exact.str() + ", r_knee: [5, 5]")),
            2);
  EXPECT_EQ(RunTrack(frames + write_init("init_j3.yaml",
                                         "r_shoulder: [500, 5], r_elbow: [50, "
                                         "50], r_wrist: [60, 60], l_wrist: "
                                         "[70, 50]")),
            2);
  EXPECT_EQ(RunTrack(frames + write_init("init_j4.yaml",
                                         "r_shoulder: [50, 40], r_elbow: [50, "
                                         "50], r_wrist: [60, 60]")),
            2);
  EXPECT_FALSE(fs::exists(bad));
}

// The "Frame Time:" line of a BVH file, in seconds.
double BvhFrameTime(const fs::path& bvh) {
  const std::string text = ReadText(bvh);
  const std::string key = "Frame Time:";
  const std::size_t at = text.find(key);
  if (at == std::string::npos) return -1.0;
  return std::stod(text.substr(at + key.size()));
}

// qmocap-sequence-video writes a sequence as a video with the camera, model
// and init files of the real-video path: frame 0's pose, the hand rectangles
// the tracker takes on the sequence itself, and a video the tracker reads.
TEST_F(TrackCommand, SequenceVideoFeedsTheRealVideoPath) {
  const fs::path seq_out = Dir() / "out_seq_for_video";
  ASSERT_EQ(RunTrack(Seq().string() + " -o " + seq_out.string() + kFlags +
                     " --force"),
            0);
  const auto run = nlohmann::json::parse(ReadText(seq_out / "run.json"));
  const fs::path v = Dir() / "as_video";
  fs::remove_all(v);
  ASSERT_EQ(
      RunSequenceVideo(Seq().string() + " " + v.string() + " --codec MJPG"), 0);
  for (const char* f :
       {"video.avi", "camera.yaml", "model.yaml", "init.yaml"}) {
    EXPECT_TRUE(fs::exists(v / f)) << f;
  }
  const InitSpec init = LoadInitFile((v / "init.yaml").string(), SmallCamera());
  const PoseTable gt = ReadPoseCsv((Seq() / "groundtruth.csv").string());
  EXPECT_EQ(init.pose, gt.poses[0]);
  for (int i = 0; i < 2; ++i) {
    const auto r =
        run["hand_rect"][i == 0 ? "right" : "left"].get<std::vector<int>>();
    ASSERT_TRUE(init.hand_rect[i]);
    EXPECT_EQ(*init.hand_rect[i], cv::Rect(r[0], r[1], r[2], r[3]));
  }
  const fs::path out = Dir() / "out_from_video";
  ASSERT_EQ(RunTrack((v / "video.avi").string() + " --camera " +
                     (v / "camera.yaml").string() + " --model " +
                     (v / "model.yaml").string() + " --init " +
                     (v / "init.yaml").string() + " -o " + out.string() +
                     kFlags + " --force"),
            0);
  EXPECT_EQ(ReadPoseCsv((out / "estimate.csv").string()).frames.size(), 6u);
  EXPECT_EQ(ReadPoseCsv((out / "estimate.csv").string()).poses[0], gt.poses[0]);
  // An existing folder needs --force; a bad codec or sequence writes nothing.
  EXPECT_EQ(RunSequenceVideo(Seq().string() + " " + v.string()), 2);
  const fs::path bad = Dir() / "as_video_bad";
  EXPECT_EQ(
      RunSequenceVideo(Seq().string() + " " + bad.string() + " --codec h264"),
      2);
  EXPECT_EQ(
      RunSequenceVideo((Dir() / "no_such_seq").string() + " " + bad.string()),
      2);
  EXPECT_FALSE(fs::exists(bad));
}

TEST_F(TrackCommand, VideoFileIsTrackedAtItsOwnFrameRate) {
  // The test sequence's frames as a Motion-JPEG AVI at 30 frames/s (OpenCV's
  // own encoder, no codec library needed).
  const fs::path video = Dir() / "clip.avi";
  {
    cv::VideoWriter writer(video.string(),
                           cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30.0,
                           cv::Size(160, 120), true);
    ASSERT_TRUE(writer.isOpened());
    for (int i = 0; i < 6; ++i) {
      writer.write(cv::imread(
          (Seq() / "frames" / (std::string("00000") + char('0' + i) + ".png"))
              .string()));
    }
  }
  const std::string flags = CameraAndInitFlags() + kFlags + " --bvh --force";
  const fs::path out = Dir() / "out_video";
  ASSERT_EQ(RunTrack(video.string() + " -o " + out.string() + flags), 0);
  EXPECT_EQ(ReadPoseCsv((out / "estimate.csv").string()).frames.size(), 6u);
  auto run = nlohmann::json::parse(ReadText(out / "run.json"));
  EXPECT_DOUBLE_EQ(run["input_fps"].get<double>(), 30.0);
  EXPECT_EQ(run["input_fps_source"], "video");
  EXPECT_NEAR(BvhFrameTime(out / "motion.bvh"), 1.0 / 30.0, 1e-6);

  // --fps overrides the container's rate.
  ASSERT_EQ(
      RunTrack(video.string() + " -o " + out.string() + flags + " --fps 25"),
      0);
  run = nlohmann::json::parse(ReadText(out / "run.json"));
  EXPECT_DOUBLE_EQ(run["input_fps"].get<double>(), 25.0);
  EXPECT_EQ(run["input_fps_source"], "--fps");
  EXPECT_NEAR(BvhFrameTime(out / "motion.bvh"), 0.04, 1e-6);

  // An image folder says no rate: 15 is assumed, and said so.
  const fs::path folder_out = Dir() / "out_folder_fps";
  ASSERT_EQ(RunTrack((Seq() / "frames").string() + " -o " +
                     folder_out.string() + flags),
            0);
  run = nlohmann::json::parse(ReadText(folder_out / "run.json"));
  EXPECT_DOUBLE_EQ(run["input_fps"].get<double>(), 15.0);
  EXPECT_EQ(run["input_fps_source"], "assumed");

  // A sequence folder's rate is its sequence.yaml's.
  const fs::path seq_out = Dir() / "out_seq_fps";
  ASSERT_EQ(RunTrack(Seq().string() + " -o " + seq_out.string() + kFlags), 0);
  run = nlohmann::json::parse(ReadText(seq_out / "run.json"));
  EXPECT_EQ(run["input_fps_source"], "sequence.yaml");

  // Bad rates, and --fps with a sequence folder: exit 2, nothing written.
  const fs::path bad = Dir() / "out_bad_fps";
  for (const char* rate : {"0", "-5", "nan", "2000", "fast"}) {
    EXPECT_EQ(RunTrack(video.string() + " -o " + bad.string() + flags +
                       " --fps " + rate),
              2)
        << rate;
  }
  EXPECT_EQ(
      RunTrack(Seq().string() + " -o " + bad.string() + kFlags + " --fps 30"),
      2);
  EXPECT_FALSE(fs::exists(bad));
}

TEST_F(TrackCommand, OverlayAndBvhAreWritten) {
  const fs::path out = Dir() / "out_extras";
  ASSERT_EQ(RunTrack(Seq().string() + " -o " + out.string() + kFlags +
                     " --overlay --bvh --force"),
            0);
  EXPECT_TRUE(fs::exists(out / "overlay.mp4") ||
              fs::exists(out / "overlay" / "000005.png"));
  EXPECT_TRUE(fs::exists(out / "motion.bvh"));
  // joints.csv: a row per frame of the estimate.
  const fs::path joints = Dir() / "out_joints";
  ASSERT_EQ(RunTrack(Seq().string() + " -o " + joints.string() + kFlags +
                     " --joints"),
            0);
  EXPECT_EQ(CsvCells(ReadText(joints / "joints.csv")).size(), 7u);
  // As images, and of frame 0 alone: the model at the initial pose, with the
  // hands' reference rectangles drawn in white.
  const fs::path frames = Dir() / "out_overlay_frames";
  ASSERT_EQ(RunTrack(Seq().string() + " -o " + frames.string() + kFlags +
                     " --overlay-frames --frames 1"),
            0);
  EXPECT_FALSE(fs::exists(frames / "overlay.mp4"));
  const cv::Mat first =
      cv::imread((frames / "overlay" / "000000.png").string());
  ASSERT_FALSE(first.empty());
  EXPECT_FALSE(fs::exists(frames / "overlay" / "000001.png"));
  const auto run = nlohmann::json::parse(ReadText(frames / "run.json"));
  EXPECT_EQ(run["overlay"], "overlay");
  const auto rect = run["hand_rect"]["right"].get<std::vector<int>>();
  EXPECT_EQ(first.at<cv::Vec3b>(rect[1], rect[0]), cv::Vec3b(255, 255, 255));
}

TEST(Init, MissingAndNanFieldsAreNamed) {
  const fs::path dir = TempDir("init");
  const Camera camera = SmallCamera();
  std::ofstream(dir / "a.yaml")
      << "pose: {r_shoulder_flex: 0}\nhand_rect: {right: [1, 1, 4, 4]}\n";
  try {
    LoadInitFile((dir / "a.yaml").string(), camera);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("r_shoulder_abd"), std::string::npos)
        << e.what();
  }
  std::ofstream(dir / "b.yaml")
      << "pose_deg: {r_shoulder_flex: 0, r_shoulder_abd: 0, r_shoulder_rot: 0, "
         "r_elbow_flex: 90, l_shoulder_flex: 0, l_shoulder_abd: 0, "
         "l_shoulder_rot: 0, l_elbow_flex: 0}\n";
  try {
    LoadInitFile((dir / "b.yaml").string(), camera);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("hand_rect"), std::string::npos)
        << e.what();
  }
  // Without rectangles a marked wrist or hand tip will do (the hands are
  // then found where the fitted pose projects them); shoulders and elbows
  // will not.
  const std::string b_pose = ReadText(dir / "b.yaml");
  std::ofstream(dir / "b_wrist.yaml")
      << b_pose << "joints_px: {r_shoulder: [60, 50], r_wrist: [50, 90]}\n";
  EXPECT_TRUE(LoadInitFile((dir / "b_wrist.yaml").string(), camera).hand_rect ==
              (std::array<std::optional<cv::Rect>, 2>{}));
  std::ofstream(dir / "b_elbow.yaml")
      << b_pose << "joints_px: {r_shoulder: [60, 50], r_elbow: [55, 70]}\n";
  EXPECT_THROW(LoadInitFile((dir / "b_elbow.yaml").string(), camera),
               InputError);
  std::ofstream(dir / "c.yaml")
      << "pose_deg: {r_shoulder_flex: 0, r_shoulder_abd: 0, r_shoulder_rot: 0, "
         "r_elbow_flex: 90, l_shoulder_flex: 0, l_shoulder_abd: 0, "
         "l_shoulder_rot: 0, l_elbow_flex: 0}\nhand_rect: {left: [150, 100, "
         "40, 40]}\n";
  const InitSpec init = LoadInitFile((dir / "c.yaml").string(), camera);
  EXPECT_NEAR(init.pose[3], 90 * kDeg, 1e-12);
  ASSERT_TRUE(init.hand_rect[1].has_value());
  EXPECT_EQ(*init.hand_rect[1], cv::Rect(150, 100, 10, 20));  // clipped
  std::ofstream(dir / "cam.yaml")
      << "width: 160\nheight: 120\nfx: .nan\nfy: 1\ncx: 1\ncy: 1\n"
         "look_at: {eye: [0, 0, 2.4], target: [0, 0, 0]}\n";
  EXPECT_THROW(LoadCameraFileStrict((dir / "cam.yaml").string()), InputError);
  // The tilt prior: read without a pose, refused with one or out of range,
  // naming the key.
  const std::string intrinsics =
      "width: 160\nheight: 120\nK: [[131.2, 0, 79.5], [0, 131.2, 59.5], [0, "
      "0, 1]]\n";
  std::ofstream(dir / "tilt.yaml") << intrinsics << "tilt_deg: 20\n";
  const CameraFile tilted = LoadCameraFileStrict((dir / "tilt.yaml").string());
  ASSERT_TRUE(tilted.level.has_value());
  EXPECT_NEAR(tilted.level->tilt, 20 * kDeg, 1e-12);
  EXPECT_NEAR(tilted.level->sd, 3 * kDeg, 1e-12);
  EXPECT_FALSE(tilted.has_pose);
  const auto refused = [&](const std::string& text, const std::string& key) {
    std::ofstream(dir / "tilt_bad.yaml") << intrinsics << text;
    try {
      LoadCameraFileStrict((dir / "tilt_bad.yaml").string());
      ADD_FAILURE() << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  refused("tilt_deg: 10\nlook_at: {eye: [0, 0, 2.4], target: [0, 0, 0]}\n",
          "tilt_deg");
  refused("tilt_deg: 95\n", "tilt_deg");
  refused("roll_deg: .nan\n", "roll_deg");
  refused("tilt_deg: 0\ntilt_sd_deg: 0\n", "tilt_sd_deg");
  refused("pan_deg: 200\n", "pan_deg");
  refused("pan_deg: 0\npan_sd_deg: -1\n", "pan_sd_deg");
  // The pan alone: no tilt prior.
  std::ofstream(dir / "pan.yaml") << intrinsics << "pan_deg: -30\n";
  const CameraFile panned = LoadCameraFileStrict((dir / "pan.yaml").string());
  ASSERT_TRUE(panned.level.has_value());
  ASSERT_TRUE(panned.level->pan.has_value());
  EXPECT_NEAR(*panned.level->pan, -30 * kDeg, 1e-12);
  EXPECT_NEAR(panned.level->pan_sd, 5 * kDeg, 1e-12);
  EXPECT_EQ(panned.level->sd, 0.0);
  EXPECT_FALSE(tilted.level->pan.has_value());
  fs::remove_all(dir);
}

TEST(Init, ShippedExamplesLoadAndTheirJointsPlaceTheCamera) {
  const std::string examples =
      std::string(QMOCAP_SOURCE_DIR) + "/scenes/examples/";
  const CameraFile camera = LoadCameraFileStrict(examples + "camera.yaml");
  EXPECT_TRUE(camera.has_pose);
  EXPECT_TRUE(camera.distortion.empty());
  const InitSpec init = LoadInitFile(examples + "init.yaml", camera.camera);
  EXPECT_TRUE(init.joints_px.empty());
  // model.yaml writes out the default model.
  const Model model = LoadModelFile(examples + "model.yaml");
  const Model standard;
  EXPECT_EQ(model.shoulder_half_width, standard.shoulder_half_width);
  for (PartId p : {PartId::kTorso, PartId::kHead, PartId::kRUpperArm,
                   PartId::kRForearm, PartId::kRHand, PartId::kLUpperArm,
                   PartId::kLForearm, PartId::kLHand}) {
    const PartShape a = model.Shapes()[Index(p)];
    const PartShape b = standard.Shapes()[Index(p)];
    EXPECT_EQ(a.type, b.type) << Index(p);
    EXPECT_EQ(a.dims.length, b.dims.length) << Index(p);
    EXPECT_EQ(a.dims.radius0, b.dims.radius0) << Index(p);
    EXPECT_EQ(a.dims.radius1, b.dims.radius1) << Index(p);
    EXPECT_EQ(a.dims.aspect, b.dims.aspect) << Index(p);
  }
  // The commented-out joints_px of init.yaml, uncommented, place the camera
  // where camera.yaml's look_at has it.
  const fs::path dir = TempDir("examples");
  std::string text = ReadText(examples + "init.yaml");
  const std::size_t at = text.find("# joints_px:");
  ASSERT_NE(at, std::string::npos);
  std::string joints = text.substr(at);
  for (std::size_t p = 0; (p = joints.find("# ", p)) != std::string::npos;) {
    joints.erase(p, 2);
  }
  std::ofstream(dir / "init.yaml") << text.substr(0, at) << joints;
  const InitSpec with_joints =
      LoadInitFile((dir / "init.yaml").string(), camera.camera);
  ASSERT_EQ(with_joints.joints_px.size(), 6u);
  const CameraPoseFit fit =
      FitCameraPose(Model{}, with_joints.pose, camera.camera,
                    with_joints.joints_px, "init.yaml", "joints_px");
  EXPECT_LT(fit.rms_px, 0.1);  // the joints are rounded to 0.1 px
  const Eigen::Vector3d eye = -(fit.camera_from_world.linear().transpose() *
                                fit.camera_from_world.translation());
  // Measured: 0.014 m off, from the rounding alone.
  EXPECT_LT((eye - camera.camera.CentreInWorld()).norm(), 0.05);
  fs::remove_all(dir);
}

// Loading `text` as a tracker config fails with an error naming `field`.
void ExpectConfigErrorNaming(const fs::path& dir, const std::string& text,
                             const std::string& field) {
  const fs::path file = dir / "bad.yaml";
  std::ofstream(file) << text;
  try {
    LoadTrackerConfig(file.string());
    ADD_FAILURE() << "accepted: " << text;
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find(field), std::string::npos)
        << err.what();
  }
}

TEST(Config, ShippedExampleLoadsAndTyposAreRejected) {
  const std::string example =
      std::string(QMOCAP_SOURCE_DIR) + "/scenes/examples/tracker.yaml";
  const TrackerConfig c = LoadTrackerConfig(example);
  const TrackerConfig d = TrackerConfig::Defaults();
  // The example documents the defaults.
  EXPECT_EQ(ConfigToJson(c).dump(), ConfigToJson(d).dump());
  const fs::path dir = TempDir("config");
  ExpectConfigErrorNaming(dir, "edges: {k_chh: 1}\n", "k_chh");
  std::ofstream(dir / "nan.yaml") << "filter: {ar_damping: .nan}\n";
  EXPECT_THROW(LoadTrackerConfig((dir / "nan.yaml").string()), InputError);
  std::ofstream(dir / "neg.yaml") << "particles: -1\n";
  EXPECT_THROW(LoadTrackerConfig((dir / "neg.yaml").string()), InputError);
  std::ofstream(dir / "ok.yaml")
      << "particles: 77\nfilter: {process_noise_deg: {default: 2, "
         "r_elbow_flex: 5}}\n";
  const TrackerConfig e = LoadTrackerConfig((dir / "ok.yaml").string());
  EXPECT_EQ(e.filter.particles, 77);
  EXPECT_NEAR(e.filter.process_noise[0], 2 * kDeg, 1e-12);
  EXPECT_NEAR(e.filter.process_noise[3], 5 * kDeg, 1e-12);
  std::ofstream(dir / "flips.yaml")
      << "filter: {flip_fraction: 0.1, flip_prior: 0.01}\n";
  const TrackerConfig fl = LoadTrackerConfig((dir / "flips.yaml").string());
  EXPECT_EQ(fl.filter.flip_fraction, 0.1);
  EXPECT_EQ(fl.filter.flip_prior, 0.01);
  std::ofstream(dir / "bad_flip.yaml") << "filter: {flip_fraction: 1.0}\n";
  EXPECT_THROW(LoadTrackerConfig((dir / "bad_flip.yaml").string()), InputError);
  std::ofstream(dir / "weights.yaml")
      << "prior: {dof_weight: {default: 0, l_shoulder_rot: 2.5}}\n";
  const TrackerConfig w = LoadTrackerConfig((dir / "weights.yaml").string());
  EXPECT_EQ(w.likelihood.prior.dof_weight[0], 0.0);
  EXPECT_EQ(w.likelihood.prior.dof_weight[6], 2.5);
  std::ofstream(dir / "scale.yaml") << "features: {scale: 0.5}\n";
  EXPECT_EQ(LoadTrackerConfig((dir / "scale.yaml").string()).features.scale,
            0.5);
  std::ofstream(dir / "auto.yaml") << "features: {scale: auto}\n";
  EXPECT_EQ(LoadTrackerConfig((dir / "auto.yaml").string()).features.scale,
            0.0);
  std::ofstream(dir / "gain.yaml") << "features: {gain: 2.5}\n";
  EXPECT_EQ(LoadTrackerConfig((dir / "gain.yaml").string()).features.gain, 2.5);
  std::ofstream(dir / "auto_gain.yaml") << "features: {gain: auto}\n";
  EXPECT_EQ(LoadTrackerConfig((dir / "auto_gain.yaml").string()).features.gain,
            0.0);
  for (const char* bad : {"9", "0", "bright"}) {
    ExpectConfigErrorNaming(dir, std::string("features: {gain: ") + bad + "}\n",
                            "gain");
  }
  for (const char* bad : {"3", "0", "big"}) {
    ExpectConfigErrorNaming(
        dir, std::string("features: {scale: ") + bad + "}\n", "scale");
  }
  EXPECT_EQ(d.likelihood.prior.target, StabilisationOptions::Target::kInitial);
  std::ofstream(dir / "target.yaml") << "prior: {target: rest}\n";
  EXPECT_EQ(
      LoadTrackerConfig((dir / "target.yaml").string()).likelihood.prior.target,
      StabilisationOptions::Target::kRest);
  ExpectConfigErrorNaming(dir, "prior: {target: sideways}\n", "target");
  std::ofstream(dir / "from_init.yaml") << "prior: {extension_from_init: no}\n";
  EXPECT_FALSE(LoadTrackerConfig((dir / "from_init.yaml").string())
                   .likelihood.prior.extension_from_init);
  ExpectConfigErrorNaming(dir, "prior: {extension_from_init: sometimes}\n",
                          "extension_from_init");
  ExpectConfigErrorNaming(dir, "prior: {dof_weight: {r_elbow_flex: -1}}\n",
                          "prior.dof_weight.r_elbow_flex");
  EXPECT_EQ(d.filter.search_rounds, 3);
  std::ofstream(dir / "search.yaml")
      << "filter: {search: {rounds: 3, candidates: 16, scale: 5, min_gain: "
         "1.5, share: 0.1}}\n";
  const TrackerConfig sr = LoadTrackerConfig((dir / "search.yaml").string());
  EXPECT_EQ(sr.filter.search_rounds, 3);
  EXPECT_EQ(sr.filter.search_candidates, 16);
  EXPECT_EQ(sr.filter.search_scale, 5.0);
  EXPECT_EQ(sr.filter.search_min_gain, 1.5);
  EXPECT_EQ(sr.filter.search_share, 0.1);
  ExpectConfigErrorNaming(dir, "filter: {search: {roundz: 1}}\n", "roundz");
  ExpectConfigErrorNaming(dir, "filter: {search: {share: 0.9}}\n",
                          "filter.search.share");
  ExpectConfigErrorNaming(dir, "filter: {search: {rounds: -1}}\n",
                          "filter.search.rounds");
  EXPECT_TRUE(d.proposals.enabled);
  std::ofstream(dir / "proposals.yaml")
      << "filter: {search: {hand_proposals: {enabled: false, peaks: 3, "
         "ratio_cap: 4, min_score: 2, step_px: 3, swivel_rad: 0.25, "
         "skip_hand_fraction: 1}}}\n";
  const TrackerConfig hp = LoadTrackerConfig((dir / "proposals.yaml").string());
  EXPECT_FALSE(hp.proposals.enabled);
  EXPECT_EQ(hp.proposals.peaks, 3);
  EXPECT_EQ(hp.proposals.ratio_cap, 4.0);
  EXPECT_EQ(hp.proposals.min_score, 2.0);
  EXPECT_EQ(hp.proposals.step_px, 3);
  EXPECT_EQ(hp.proposals.swivel_rad, 0.25);
  EXPECT_EQ(hp.proposals.skip_hand_fraction, 1.0);
  EXPECT_EQ(ConfigToJson(hp)["filter"]["search"]["hand_proposals"]["peaks"], 3);
  ExpectConfigErrorNaming(
      dir, "filter: {search: {hand_proposals: {peak: 1}}}\n", "peak");
  ExpectConfigErrorNaming(
      dir, "filter: {search: {hand_proposals: {min_score: 9}}}\n",
      "filter.search.hand_proposals.min_score");
  fs::remove_all(dir);
}

// Rotation of an assimp node's animation key as a matrix.
Eigen::Matrix3d KeyRotation(const aiNodeAnim* ch, int frame) {
  const aiQuaternion q = ch->mRotationKeys[frame].mValue;
  return Eigen::Quaterniond(q.w, q.x, q.y, q.z).toRotationMatrix();
}

TEST(Joints, PositionsPixelsAndVisibilityOfTheEstimate) {
  const Model model;
  Pose forward = Pose::Zero();  // both arms straight out at the camera
  forward[Index(Dof::kRShoulderFlex)] = 90 * kDeg;
  forward[Index(Dof::kLShoulderFlex)] = 90 * kDeg;
  PoseTable table;
  table.frames = {0, 1};
  table.poses = {LateralPose(), forward};
  const Camera front = Camera::Default();
  const auto rows = CsvCells(JointsCsv(model, front, table));
  ASSERT_EQ(rows.size(), 3u);
  ASSERT_EQ(rows[0].size(), 1u + 8u * 6u);
  EXPECT_EQ(rows[0][1], "r_shoulder_x");
  EXPECT_EQ(rows[0][48], "l_hand_tip_visible");
  for (int k = 0; k < 2; ++k) {
    const Kinematics kin = ForwardKinematics(model, table.poses[k]);
    for (Side s : kSides) {
      for (int j = 0; j < kJointsPerArm; ++j) {
        const int c = 1 + 6 * (static_cast<int>(s) * kJointsPerArm + j);
        const Eigen::Vector3d& x = JointOf(kin.arms[static_cast<int>(s)], j);
        const Eigen::Vector2d uv = *front.Project(x);
        for (int i = 0; i < 3; ++i) {
          EXPECT_NEAR(std::stod(rows[k + 1][c + i]), x[i], 1e-6);
        }
        EXPECT_NEAR(std::stod(rows[k + 1][c + 3]), uv.x(), 1e-3);
        EXPECT_NEAR(std::stod(rows[k + 1][c + 4]), uv.y(), 1e-3);
        // Seen from the front, nothing hides the joints of the lateral
        // pose; of arms pointing at the camera, the forearm and hand hide
        // the shoulder and the elbow.
        const bool hidden = k == 1 && j < 2;
        EXPECT_EQ(rows[k + 1][c + 5], hidden ? "0" : "1")
            << rows[0][c + 5] << " " << k;
      }
    }
  }
  // From behind, the torso hides the hands of arms held out in front, not
  // the shoulders.
  const Camera behind =
      Camera::LookAt(640, 480, 525.0, {0.0, 0.05, -2.4}, {0.0, 0.05, 0.0},
                     Eigen::Vector3d::UnitY());
  const auto back = CsvCells(JointsCsv(model, behind, table));
  for (Side s : kSides) {
    const int c = 1 + 6 * static_cast<int>(s) * kJointsPerArm;
    EXPECT_EQ(back[2][c + 5], "1") << "shoulder";
    EXPECT_EQ(back[2][c + 6 * 2 + 5], "0") << "wrist";
    EXPECT_EQ(back[2][c + 6 * 3 + 5], "0") << "hand tip";
  }
}

TEST(Bvh, AssimpReadsTheAnglesBack) {
  const Model model;
  PoseTable table;
  for (int k = 0; k < 3; ++k) {
    Pose x;
    x << 0.3 + 0.1 * k, 0.5, -0.2 + 0.05 * k, 1.0, 0.7, 0.2 * k, 0.4,
        0.3 + 0.2 * k;
    table.frames.push_back(k);
    table.poses.push_back(x);
  }
  const std::string bvh = MotionToBvh(model, table, 15.0);
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, true);
  const aiScene* scene =
      importer.ReadFileFromMemory(bvh.data(), bvh.size(), 0, "bvh");
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  ASSERT_GE(scene->mNumAnimations, 1u);
  const aiAnimation* anim = scene->mAnimations[0];
  auto channel = [&](const std::string& name) -> const aiNodeAnim* {
    for (unsigned i = 0; i < anim->mNumChannels; ++i) {
      if (name == anim->mChannels[i]->mNodeName.C_Str())
        return anim->mChannels[i];
    }
    return nullptr;
  };
  for (Side side : kSides) {
    const std::string p = side == Side::kRight ? "r_" : "l_";
    const aiNodeAnim* shoulder = channel(p + "shoulder");
    const aiNodeAnim* elbow = channel(p + "elbow");
    ASSERT_NE(shoulder, nullptr);
    ASSERT_NE(elbow, nullptr);
    ASSERT_EQ(shoulder->mNumRotationKeys, 3u);
    const double s = side == Side::kRight ? -1.0 : 1.0;
    const int d = FirstDof(side);
    for (int k = 0; k < 3; ++k) {
      // R = Rx(a) Rz(b) Ry(c) with a = -flex, b = s abd, c = -s rot:
      // R(0,1) = -sin b, R(2,1) / R(1,1) = tan a, R(0,2) / R(0,0) = tan c.
      const Eigen::Matrix3d r = KeyRotation(shoulder, k);
      const double flex = -std::atan2(r(2, 1), r(1, 1));
      const double abd = s * std::asin(std::clamp(-r(0, 1), -1.0, 1.0));
      const double rot = -s * std::atan2(r(0, 2), r(0, 0));
      const Pose& x = table.poses[k];
      EXPECT_NEAR(flex, x[d], 0.01 * kDeg) << p << " flex " << k;
      EXPECT_NEAR(abd, x[d + 1], 0.01 * kDeg) << p << " abd " << k;
      EXPECT_NEAR(rot, x[d + 2], 0.01 * kDeg) << p << " rot " << k;
      const Eigen::Matrix3d e = KeyRotation(elbow, k);
      EXPECT_NEAR(-std::atan2(e(2, 1), e(1, 1)), x[d + 3], 0.01 * kDeg)
          << p << " elbow";
    }
  }
}

}  // namespace
}  // namespace qmocap::pf
