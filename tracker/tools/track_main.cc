// qmocap-track: the particle-filter tracker of section IV.
//
//   qmocap-track SEQ_DIR -o OUT_DIR [--config tracker.yaml] [--particles N]
//                [--threads T] [--seed S] [--overlay] [--overlay-frames]
//                [--joints]
//                [--bvh] [--force]
//                [--quiet]
//   qmocap-track VIDEO_OR_FRAME_FOLDER --camera camera.yaml --init init.yaml
//                [--model model.yaml] -o OUT_DIR ...
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

#include "tracker/model/error.h"
#include "tracker/model/kinematics.h"
#include "tracker/model/model_io.h"
#include "tracker/model/output.h"
#include "tracker/model/pose_csv.h"
#include "tracker/model/sequence.h"
#include "tracker/model/threads.h"
#include "tracker/model/version.h"
#include "tracker/pf/camera_pose.h"
#include "tracker/pf/config.h"
#include "tracker/pf/features.h"
#include "tracker/pf/input.h"
#include "tracker/pf/lens.h"
#include "tracker/pf/likelihood.h"
#include "tracker/pf/outputs.h"
#include "tracker/pf/rng.h"
#include "tracker/pf/tracker.h"

namespace fs = std::filesystem;
using namespace qmocap;
using namespace qmocap::pf;

namespace {

struct Flags {
  std::string input;
  std::string out;
  std::string config;
  std::string camera;
  std::string model;
  std::string init;
  int particles = 0;
  bool particles_given = false;
  int threads = 0;  // read only when threads_given (else every hardware thread)
  bool threads_given = false;
  std::uint64_t seed = 0;
  bool seed_given = false;
  int frames = 0;    // 0: all
  double fps = 0.0;  // read only when fps_given
  bool fps_given = false;
  bool overlay = false;
  bool overlay_frames = false;
  bool joints = false;
  bool bvh = false;
  bool force = false;
  bool quiet = false;
  bool skip_bad_frames = false;
  bool benchmark = false;
};

// At most `limit` frames of another source.
class LimitedFrames : public FrameSource {
 public:
  LimitedFrames(std::unique_ptr<FrameSource> inner, int limit)
      : inner_(std::move(inner)), limit_(limit) {}
  int count() const override {
    const int n = inner_->count();
    return n < 0 ? limit_ : std::min(n, limit_);
  }
  bool Next(cv::Mat* bgr) override {
    if (read_ >= limit_) return false;
    ++read_;
    return inner_->Next(bgr);
  }
  std::string name() const override { return inner_->name(); }
  double fps() const override { return inner_->fps(); }

 private:
  std::unique_ptr<FrameSource> inner_;
  int limit_;
  int read_ = 0;
};

// The camera the frames were tracked with, for run.json.
nlohmann::json CameraJson(const Camera& c, const std::string& pose_source) {
  nlohmann::json k = nlohmann::json::array();
  nlohmann::json r = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) {
    k.push_back({c.K(i, 0), c.K(i, 1), c.K(i, 2)});
    const Eigen::Matrix3d& rot = c.camera_from_world.linear();
    r.push_back({rot(i, 0), rot(i, 1), rot(i, 2)});
  }
  const Eigen::Vector3d& t = c.camera_from_world.translation();
  return {{"width", c.width},
          {"height", c.height},
          {"K", k},
          {"camera_from_world",
           {{"rotation", r}, {"translation", {t.x(), t.y(), t.z()}}}},
          {"pose_source", pose_source}};
}

// The largest RMS error of joints that a fit may leave (pixels).
double JointsLimitPx(const Camera& camera) {
  return std::max(10.0, 0.03 * std::hypot(camera.width, camera.height));
}

// Refuses joints that the best fit of `what` leaves `rms_px` from the model's
// when that exceeds JointsLimitPx.
void CheckJointsFit(const InitSpec& init, const Flags& f, const Camera& camera,
                    const char* what, double rms_px, int worst, double max_px) {
  const double limit = JointsLimitPx(camera);
  if (!(rms_px > limit)) return;
  const JointPixel& j = init.joints_px[worst];
  char msg[320];
  std::snprintf(msg, sizeof(msg),
                "do not fit the model: the best %s leaves %.1f px RMS (%s "
                "%.1f px off; at most %.0f px accepted); check the joints, "
                "the pose and --model",
                what, rms_px, JointPixelName(j.side, j.joint).c_str(), max_px,
                limit);
  throw InputError(f.init, "joints_px", msg);
}

// Whether the init file asks for the model to be fitted to its joints.
bool FitsToJoints(const InitSpec& init) {
  return !init.joints_px.empty() && (init.fit_lengths || init.pose_sd > 0.0);
}

// With the init file's joints of frame 0: places the camera from them when
// the camera file gives no pose, otherwise says how well its pose fits them.
void PlaceOrCheckCamera(const InitSpec& init, bool camera_has_pose,
                        const std::optional<LevelPrior>& level, const Flags& f,
                        TrackSetup* setup) {
  const int n = static_cast<int>(init.joints_px.size());
  if (camera_has_pose) {
    const Kinematics kin = ForwardKinematics(setup->model, setup->initial);
    double sum2 = 0.0;
    for (const JointPixel& j : init.joints_px) {
      const auto uv = setup->camera.Project(
          JointOf(kin.arms[static_cast<int>(j.side)], j.joint));
      sum2 += uv ? (*uv - j.px).squaredNorm() : 1e12;
    }
    setup->joints_rms_px = std::sqrt(sum2 / n);
    // A fit of the pose to the joints follows and says how well they fit.
    if (!f.quiet && !FitsToJoints(init)) {
      std::fprintf(stderr,
                   "qmocap-track: note: the camera pose of %s puts the %d "
                   "joints of %s %.1f px (RMS) from where frame 0 has them\n",
                   f.camera.empty() ? setup->camera_pose_source.c_str()
                                    : f.camera.c_str(),
                   n, f.init.c_str(), *setup->joints_rms_px);
    }
    return;
  }
  const CameraPoseFit fit =
      FitCameraPose(setup->model, setup->initial, setup->camera, init.joints_px,
                    f.init, "joints_px", level);
  // With the pose fitted next, its fit is what must meet the limit.
  if (!FitsToJoints(init)) {
    CheckJointsFit(init, f, setup->camera, "camera pose at the init pose",
                   fit.rms_px, fit.worst, fit.max_px);
  }
  const JointPixel& worst = init.joints_px[fit.worst];
  setup->camera.camera_from_world = fit.camera_from_world;
  setup->camera_pose_source = "joints_px";
  setup->joints_rms_px = fit.rms_px;
  if (!f.quiet) {
    const Eigen::Vector3d eye = setup->camera.CentreInWorld();
    std::fprintf(stderr,
                 "qmocap-track: placed the camera from %d joints of frame 0: "
                 "eye at (%.2f, %.2f, %.2f) m in the body frame, %.1f px RMS "
                 "(largest: %s, %.1f px)\n",
                 n, eye.x(), eye.y(), eye.z(), fit.rms_px,
                 JointPixelName(worst.side, worst.joint).c_str(), fit.max_px);
    if (fit.runner_up_rms_px < 2.0 * fit.rms_px + 2.0) {
      std::fprintf(stderr,
                   "qmocap-track: warning: another camera pose fits the "
                   "joints nearly as well (%.1f px RMS); check the overlay "
                   "(--overlay), and give more joints or the pose "
                   "(camera_from_world, look_at) if it is wrong\n",
                   fit.runner_up_rms_px);
    }
  }
}

// With joints in the init file and `pose_sd_deg` > 0 (the default) or
// `fit_lengths`: the initial pose, and the limb lengths when asked, fitted to
// them, with the camera's pose refined too when it was placed from them.
void FitToJointsIfAsked(const InitSpec& init,
                        const std::optional<LevelPrior>& level, const Flags& f,
                        TrackSetup* setup) {
  if (!FitsToJoints(init)) return;
  JointFitOptions options;
  options.lengths = init.fit_lengths;
  options.pose_sd = init.pose_sd;
  options.length_sd = init.length_sd;
  options.refine_camera = setup->camera_pose_source == "joints_px";
  options.level = level;
  const JointFit fit =
      FitToJoints(setup->model, setup->initial, setup->camera, options,
                  init.joints_px, f.init, "joints_px");
  CheckJointsFit(init, f, setup->camera,
                 options.refine_camera ? "pose and camera" : "pose", fit.rms_px,
                 fit.worst, fit.max_px);
  if (options.lengths) {
    setup->model = fit.model;
    setup->model_source += " (limb lengths fitted)";
  }
  const Pose given = setup->initial;
  setup->initial = fit.pose;
  if (options.refine_camera) {
    setup->camera.camera_from_world = fit.camera_from_world;
  }
  setup->joints_rms_px = fit.rms_px;
  setup->joint_fit = fit;
  if (f.quiet) return;
  int moved = 0;
  for (int d = 1; d < kNumDofs; ++d) {
    if (std::abs(fit.pose[d] - given[d]) >
        std::abs(fit.pose[moved] - given[moved])) {
      moved = d;
    }
  }
  char camera_note[96] = "";
  if (options.refine_camera) {
    const Eigen::Vector3d eye = setup->camera.CentreInWorld();
    std::snprintf(camera_note, sizeof(camera_note),
                  "; the camera's eye now at (%.2f, %.2f, %.2f) m", eye.x(),
                  eye.y(), eye.z());
  }
  std::fprintf(
      stderr,
      "qmocap-track: fitted the initial pose%s to the %zu joints: moved by up "
      "to %.1f deg (%s), %.1f px RMS%s\n",
      options.refine_camera ? " and the camera" : "", init.joints_px.size(),
      std::abs(fit.pose[moved] - given[moved]) * 180.0 / std::numbers::pi,
      std::string(kDofNames[moved]).c_str(), fit.rms_px, camera_note);
  if (!options.lengths) return;
  if (fit.shoulders_too_close) {
    std::fprintf(stderr,
                 "qmocap-track: the shoulder width is kept as in the model: "
                 "the shoulders are too close together in the image to fit "
                 "it (1 px on them would move it by more than 2 %%)\n");
  }
  for (int i = 0; i < 4; ++i) {
    if (fit.fitted[i] && fit.sd_1px[i] > 0.05) {
      std::fprintf(stderr,
                   "qmocap-track: warning: the joints hardly determine the "
                   "%s at this pose (1 px on them moves it by %.0f %%): the "
                   "limb points out of the image plane; measure it or mark "
                   "a frame where it lies across the image\n",
                   kLengthNames[i], 100.0 * fit.sd_1px[i]);
    }
  }
  const ArmDims& arm = fit.model.arms[0];
  std::fprintf(stderr,
               "qmocap-track: fitted limb lengths: upper arm %.3f m (x%.3f), "
               "forearm %.3f m (x%.3f), hand %.3f m (x%.3f), shoulder width "
               "%.3f m (x%.3f)\n",
               arm.upper_arm.length, fit.scale[0], arm.forearm.length,
               fit.scale[1], arm.hand.length, fit.scale[2],
               2.0 * fit.model.shoulder_half_width, fit.scale[3]);
}

TrackSetup SetupFromSequence(const fs::path& dir, const Flags& f) {
  if (f.fps_given) {
    throw InputError(dir.string(), "--fps",
                     "a sequence folder's frame rate is the fps of its "
                     "sequence.yaml; --fps is for videos and image folders");
  }
  if (!f.camera.empty()) {
    throw InputError(dir.string(), "--camera",
                     "a sequence folder's camera is the camera of its "
                     "sequence.yaml; --camera is for videos and image folders");
  }
  const SequenceInfo info = ReadSequenceInfo(dir);
  TrackSetup setup;
  // --model replaces the dimensions the sequence was rendered with (to
  // measure how a wrong body model tracks).
  setup.model = f.model.empty() ? info.model : LoadModelFile(f.model);
  if (!f.model.empty()) {
    setup.model.Check(f.model);
    setup.model_source = "--model";
    // The DOFs the scene holds still stay fixed (one-arm scenes).
    for (int d = 0; d < kNumDofs; ++d) {
      setup.model.fixed[d] = setup.model.fixed[d] || info.model.fixed[d];
    }
  }
  setup.camera = info.camera;
  setup.fps = info.fps;
  setup.fps_source = "sequence.yaml";
  setup.camera_pose_source = "sequence.yaml";
  if (!f.init.empty()) {
    // A manual initialisation instead of the ground truth's (to measure how
    // an imprecise one tracks); groundtruth.csv is then not read at all.
    const InitSpec init = LoadInitFile(f.init, setup.camera);
    setup.initial = init.pose;
    setup.hand_rect = init.hand_rect;
    setup.init_source = "init file";
    if (!init.joints_px.empty()) {
      PlaceOrCheckCamera(init, true, std::nullopt, f, &setup);
    }
    FitToJointsIfAsked(init, std::nullopt, f, &setup);
    setup.marked_joints = init.joints_px;
  } else {
    // The manual initialisation of section V, taken from the ground truth:
    // frame 0 of groundtruth.csv and nothing else of it.
    const fs::path gt = dir / "groundtruth.csv";
    const PoseTable table = ReadPoseCsv(gt.string());
    if (table.frames.empty() || table.frames[0] != 0) {
      throw InputError(gt.string(), "frame", "needs a row for frame 0");
    }
    setup.initial = table.poses[0];
    setup.init_source = "groundtruth.csv";
  }
  setup.frames = OpenSequenceFrames(dir, info.frame_count, info.camera.width,
                                    info.camera.height);
  return setup;
}

TrackSetup SetupFromVideo(const Flags& f) {
  if (f.camera.empty()) {
    throw InputError(f.input, "--camera",
                     "a video or image folder needs --camera camera.yaml");
  }
  if (f.init.empty()) {
    throw InputError(f.input, "--init",
                     "a video or image folder needs --init init.yaml");
  }
  TrackSetup setup;
  const CameraFile camera_file = LoadCameraFileStrict(f.camera);
  setup.camera = camera_file.camera;
  const LensDistortion lens(camera_file.distortion, f.camera);
  setup.model = f.model.empty() ? Model{} : LoadModelFile(f.model);
  setup.model.Check(f.model.empty() ? "model" : f.model);
  setup.model_source = f.model.empty() ? "default" : "--model";
  setup.init_source = "init file";
  InitSpec init = LoadInitFile(f.init, setup.camera);
  if (!camera_file.has_pose && init.joints_px.empty()) {
    throw InputError(f.camera, "camera_from_world",
                     "is required (or give look_at, or joints_px in " + f.init +
                         " to place the camera from frame 0)");
  }
  setup.initial = init.pose;
  setup.hand_rect = init.hand_rect;
  std::shared_ptr<const Undistorter> undistorter;
  if (!lens.IsIdentity()) {
    // Everything after this sees the pinhole image of the camera's K; the
    // hand rectangles and joints were marked on the frames as recorded.
    undistorter = std::make_shared<const Undistorter>(setup.camera, lens);
    const std::string cannot =
        "lies where the lens model of " + f.camera + " cannot be inverted";
    for (int s = 0; s < 2; ++s) {
      if (!setup.hand_rect[s]) continue;
      const cv::Rect mapped = undistorter->MapRect(*setup.hand_rect[s]);
      if (mapped.empty()) {
        throw InputError(
            f.init, std::string("hand_rect.") + (s == 0 ? "right" : "left"),
            cannot);
      }
      setup.hand_rect[s] = mapped;
    }
    for (JointPixel& j : init.joints_px) {
      const auto mapped = undistorter->MapPoint(j.px);
      if (!mapped) {
        throw InputError(f.init, "joints_px." + JointPixelName(j.side, j.joint),
                         cannot);
      }
      j.px = *mapped;
    }
    setup.lens_distortion = lens.coefficients();
  }
  if (!init.joints_px.empty()) {
    PlaceOrCheckCamera(init, camera_file.has_pose, camera_file.level, f,
                       &setup);
  }
  FitToJointsIfAsked(init, camera_file.level, f, &setup);
  setup.marked_joints = init.joints_px;
  std::error_code ec;
  if (fs::is_directory(f.input, ec)) {
    setup.frames =
        OpenImageFolder(f.input, setup.camera.width, setup.camera.height);
  } else {
    setup.frames = OpenVideo(f.input, setup.camera.width, setup.camera.height);
  }
  if (undistorter) {
    setup.frames = UndistortedFrames(std::move(setup.frames), undistorter);
  }
  if (f.fps_given) {
    setup.fps = f.fps;
    setup.fps_source = "--fps";
  } else if (setup.frames->fps() > 0.0) {
    setup.fps = setup.frames->fps();
    setup.fps_source = "video";
  } else if (!f.quiet) {
    // setup keeps kAssumedFps.
    std::fprintf(stderr,
                 "qmocap-track: note: %s does not say its frame rate; "
                 "assuming %g frames/s for motion.bvh and the overlay "
                 "(--fps)\n",
                 f.input.c_str(), kAssumedFps);
  }
  return setup;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// Per-particle cost on one core, on the second frame of the in-memory input.
void BenchmarkParticle(const TrackSetup& setup,
                       const std::vector<cv::Mat>& frames,
                       const TrackerConfig& config) {
  if (frames.size() < 2) return;
  ProcessingView view = MakeProcessingView(config.features, setup.camera);
  view.gain = ChooseGain(config.features, frames[0]).gain;
  FeatureExtractor extractor(config.features);
  ImageFeatures features;
  cv::Mat processed;
  view.Prepare(frames[0], &processed);
  extractor.Compute(processed, &features, nullptr);
  view.Prepare(frames[1], &processed);
  extractor.Compute(processed, &features, nullptr);
  Likelihood likelihood(setup.model, view.camera, config.likelihood, 1);
  likelihood.SetFrame(&features, setup.model.rest_pose);
  const int n = config.filter.particles;
  std::vector<Pose> poses(n);
  Stream rng(StreamKey(config.filter.seed, 99));
  for (Pose& p : poses) {
    for (int d = 0; d < kNumDofs; ++d) {
      p[d] = setup.initial[d] + config.filter.process_noise[d] * rng.Normal();
    }
    p = setup.model.Clamp(p);
  }
  std::vector<double> per_us, proj_us;
  double sink = 0.0;
  for (int rep = 0; rep < 9; ++rep) {
    auto t0 = std::chrono::steady_clock::now();
    for (const Pose& p : poses) sink += likelihood.Cost(p, 0);
    per_us.push_back(std::chrono::duration<double, std::micro>(
                         std::chrono::steady_clock::now() - t0)
                         .count() /
                     n);
    t0 = std::chrono::steady_clock::now();
    for (const Pose& p : poses) sink += likelihood.Project(p).visible.size();
    proj_us.push_back(std::chrono::duration<double, std::micro>(
                          std::chrono::steady_clock::now() - t0)
                          .count() /
                      n);
  }
  std::printf(
      "per particle (1 core, median of 9 x %d): %.2f us total, "
      "%.2f us FK + projection + hidden lines (checksum %.3g)\n",
      n, Median(per_us), Median(proj_us), sink);
}

int Run(const Flags& f) {
  TrackerConfig config = f.config.empty() ? TrackerConfig::Defaults()
                                          : LoadTrackerConfig(f.config);
  if (f.particles_given) {
    if (f.particles <= 0) {
      throw InputError("", "--particles",
                       "must be > 0, got " + std::to_string(f.particles));
    }
    config.filter.particles = f.particles;
  }
  if (f.threads_given && f.threads <= 0) {
    throw InputError("", "--threads",
                     "must be > 0, got " + std::to_string(f.threads));
  }
  // The output does not depend on the thread count, so by default use them
  // all.
  const int threads = f.threads_given ? f.threads : HardwareThreads();
  if (f.frames < 0) throw InputError("", "--frames", "must be >= 0");
  if (f.fps_given &&
      !(std::isfinite(f.fps) && f.fps > 0.0 && f.fps <= 1000.0)) {
    throw InputError("", "--fps", "must be in (0, 1000] frames/s");
  }
  if (f.seed_given) config.filter.seed = f.seed;
  config.Check(f.config.empty() ? "tracker config" : f.config);

  std::error_code ec;
  if (!fs::exists(f.input, ec)) {
    throw InputError(f.input, "", "no such file or folder");
  }
  const bool is_sequence =
      fs::is_regular_file(fs::path(f.input) / "sequence.yaml", ec);
  TrackSetup setup =
      is_sequence ? SetupFromSequence(f.input, f) : SetupFromVideo(f);
  if (f.frames > 0) {
    setup.frames =
        std::make_unique<LimitedFrames>(std::move(setup.frames), f.frames);
  }

  std::vector<cv::Mat> in_memory;
  if (f.benchmark) {
    cv::Mat frame;
    while (setup.frames->Next(&frame)) in_memory.push_back(frame.clone());
    setup.frames = InMemoryFrames(in_memory, f.input);
  }

  CheckOverwrite(f.out, f.force);
  StagedDir staged(f.out, f.force);
  TrackRunOptions options;
  options.config = config;
  options.threads = threads;
  options.quiet = f.quiet;
  options.skip_bad_frames = f.skip_bad_frames;
  if (f.overlay || f.overlay_frames) options.overlay_dir = staged.path();
  options.overlay_images = f.overlay_frames;
  const Model model = setup.model;
  const Camera camera = setup.camera;
  const double fps = setup.fps;
  TrackSummary summary = Track(&setup, options);
  if (!f.quiet && summary.grey_p99 >= 0 && summary.gain != 1.0) {
    std::fprintf(stderr,
                 "qmocap-track: dark input (99th percentile of frame 0's grey "
                 "levels %d, below features.auto_gain_below %.0f): frames "
                 "brightened x%.2f for the image features\n",
                 summary.grey_p99, config.features.auto_gain_below,
                 summary.gain);
  }

  WritePoseCsv((staged.path() / "estimate.csv").string(), summary.estimate);
  nlohmann::json run = RunJson(summary, options, f.input);
  run["input_fps"] = fps;
  run["input_fps_source"] = setup.fps_source;
  run["lens_distortion"] = setup.lens_distortion;
  run["camera"] = CameraJson(setup.camera, setup.camera_pose_source);
  run["init_source"] = setup.init_source;
  run["model_source"] = setup.model_source;
  if (setup.joint_fit) {
    const JointFit& fit = *setup.joint_fit;
    nlohmann::json pose_deg, change_deg;
    for (int d = 0; d < kNumDofs; ++d) {
      const std::string name(kDofNames[d]);
      constexpr double kToDeg = 180.0 / std::numbers::pi;
      pose_deg[name] = fit.pose[d] * kToDeg;
      change_deg[name] = (fit.pose[d] - fit.given_pose[d]) * kToDeg;
    }
    run["initial_pose_fit"] = {{"initial_pose_deg", pose_deg},
                               {"pose_change_deg", change_deg},
                               {"pose_fitted", fit.pose_fitted},
                               {"camera_refined", fit.camera_refined},
                               {"rms_px", fit.rms_px},
                               {"max_px", fit.max_px}};
    if (std::any_of(fit.fitted.begin(), fit.fitted.end(),
                    [](bool b) { return b; })) {
      const ArmDims& arm = fit.model.arms[0];
      run["limb_lengths"] = {
          {"scale", fit.scale},
          {"fitted", fit.fitted},
          {"sd_1px", fit.sd_1px},
          {"shoulders_too_close", fit.shoulders_too_close},
          {"upper_arm_m", arm.upper_arm.length},
          {"forearm_m", arm.forearm.length},
          {"hand_m", arm.hand.length},
          {"shoulder_width_m", 2.0 * fit.model.shoulder_half_width},
          {"rms_px", fit.rms_px},
          {"max_px", fit.max_px}};
    }
  }
  if (setup.joints_rms_px)
    run["camera"]["joints_rms_px"] = *setup.joints_rms_px;
  WriteFileAtomic(staged.path() / "run.json", run.dump(2) + "\n");
  if (f.bvh) {
    WriteFileAtomic(staged.path() / "motion.bvh",
                    MotionToBvh(model, summary.estimate, fps));
  }
  if (f.joints) {
    WriteFileAtomic(staged.path() / "joints.csv",
                    JointsCsv(model, camera, summary.estimate));
  }
  staged.Commit();

  if (f.benchmark) {
    const double n = static_cast<double>(summary.frames.size());
    std::printf(
        "qmocap-track --benchmark: %zu frames %dx%d in memory (processed at "
        "%dx%d), %d particles, %d threads\n",
        summary.frames.size(), setup.camera.width, setup.camera.height,
        summary.processing_width, summary.processing_height,
        config.filter.particles, threads);
    std::printf("  %.1f frames/s compute, median %.2f ms/frame\n", summary.fps,
                summary.ms_per_frame_median);
    std::printf(
        "  per frame: features %.2f ms, weighting %.2f ms (with the next "
        "frame's edges, %.2f ms, on one worker), prediction+resampling %.2f "
        "ms\n",
        summary.features_ms / n, summary.weighting_ms / n,
        summary.lookahead_ms / n, summary.resampling_ms / n);
    BenchmarkParticle(setup, in_memory, config);
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Markerless two-arm motion capture from one camera: the particle-filter "
      "tracker (section IV).\nInput: a sequence folder (sequence.yaml, "
      "frames/, groundtruth.csv for frame 0), or a video file / image folder "
      "with --camera and --init."};
  Flags f;
  app.add_option("input", f.input,
                 "sequence folder, video file or image folder")
      ->required();
  app.add_option("-o,--out", f.out, "output folder")->required();
  app.add_option("--config", f.config, "tracker.yaml (docs/tracker.md)");
  auto* particles = app.add_option("--particles", f.particles,
                                   "number of particles (default 500)");
  auto* threads = app.add_option(
      "--threads", f.threads,
      "worker threads (default: every hardware thread); the output does not "
      "depend on it");
  auto* seed = app.add_option("--seed", f.seed, "random seed (default 1)");
  app.add_option("--camera", f.camera,
                 "camera.yaml for a video or image folder");
  app.add_option("--model", f.model,
                 "model.yaml (default: the standard adult; for a sequence "
                 "folder, replaces the model it was rendered with)");
  app.add_option("--init", f.init,
                 "init.yaml: first-frame pose and hand rectangle (for a "
                 "sequence folder, instead of frame 0 of groundtruth.csv)");
  app.add_option("--frames", f.frames, "track at most this many frames");
  auto* fps = app.add_option(
      "--fps", f.fps,
      "frame rate of a video or image folder, for motion.bvh and the overlay "
      "(default: the video's own, else 15)");
  app.add_flag("--overlay", f.overlay,
               "write overlay.mp4 (or overlay/) of the contours");
  app.add_flag("--joints", f.joints,
               "write joints.csv: the estimated joint centres per frame "
               "(body frame and pixels)");
  app.add_flag("--overlay-frames", f.overlay_frames,
               "write the overlay as overlay/000000.png ... (with --frames 1: "
               "the model at the initial pose over frame 0, to check an init "
               "file)");
  app.add_flag("--bvh", f.bvh, "write motion.bvh");
  app.add_flag("--force", f.force, "replace an existing output folder");
  app.add_flag("--quiet", f.quiet, "no progress bar");
  app.add_flag("--skip-bad-frames", f.skip_bad_frames,
               "predict without measuring on unreadable frames");
  app.add_flag("--benchmark", f.benchmark,
               "load the frames into memory first and print timings");
  app.set_version_flag("--version", std::string(kVersion));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitBadInput;
  }
  f.seed_given = seed->count() > 0;
  f.particles_given = particles->count() > 0;
  f.threads_given = threads->count() > 0;
  f.fps_given = fps->count() > 0;
  cv::setNumThreads(1);
  try {
    return Run(f);
  } catch (const InputError& e) {
    std::fprintf(stderr, "qmocap-track: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "qmocap-track: error: %s\n", e.what());
    return kExitBadInput;
  }
}
