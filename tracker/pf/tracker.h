// The tracking loop: frames in, per-frame estimates and a summary out.
// Frame 0 carries the manual initialisation (section V): its pose is the
// initial pose and its image gives the reference colour histogram of the
// hands. Every later frame: image features once, then one filter step whose
// particles are weighted in parallel.
#ifndef QMOCAP_TRACKER_PF_TRACKER_H_
#define QMOCAP_TRACKER_PF_TRACKER_H_

#include <array>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tracker/model/camera.h"
#include "tracker/model/model.h"
#include "tracker/model/pose_csv.h"
#include "tracker/pf/camera_pose.h"
#include "tracker/pf/config.h"
#include "tracker/pf/input.h"

namespace qmocap::pf {

// The frame rate taken for an input that does not say its own.
inline constexpr double kAssumedFps = 15.0;

struct TrackSetup {
  Model model;
  Camera camera;
  // Frames per second of the input, which dates the outputs (motion.bvh,
  // the overlay); the filter works per frame.
  double fps = kAssumedFps;
  // Where fps came from: "sequence.yaml", "video" (the container), "--fps"
  // or "assumed" (kAssumedFps); recorded in run.json.
  std::string fps_source = "assumed";
  Pose initial = Pose::Zero();
  // Reference rectangles of the hands in frame 0; when neither is given they
  // come from the projection of the initial pose (HandRectFromPose).
  std::array<std::optional<cv::Rect>, 2> hand_rect;
  // The init file's joints of frame 0 (input pixels, undistorted), drawn on
  // frame 0 of the overlay next to the model's. With joints and no
  // rectangles, only hands with a marked wrist or hand tip take theirs from
  // the projection (the other uses their histogram).
  std::vector<JointPixel> marked_joints;
  std::unique_ptr<FrameSource> frames;
  // The lens distortion removed from `frames` before they got here (lens.h;
  // empty: none), for run.json.
  std::vector<double> lens_distortion;
  // Where the camera's pose came from: "sequence.yaml", "camera file" or
  // "joints_px" (placed from the init file's joints, camera_pose.h), and how
  // far the init file's joints of frame 0 are from the pose's projection of
  // them (RMS, pixels) when it gives any. For run.json.
  std::string camera_pose_source = "camera file";
  // Where the initial pose and hand rectangles came from ("groundtruth.csv",
  // frame 0 of a sequence's, or "init file") and the body model from
  // ("sequence.yaml", "--model" or "default"). For run.json.
  std::string init_source = "init file";
  // The limb-length factors fitted to the init file's joints (upper arm,
  // forearm, hand, shoulder width; camera_pose.h), when it asked for them. For
  // run.json.
  std::optional<JointFit> joint_fit;
  std::string model_source = "sequence.yaml";
  std::optional<double> joints_rms_px;
};

struct TrackRunOptions {
  TrackerConfig config = TrackerConfig::Defaults();
  int threads = 1;
  bool quiet = false;
  bool skip_bad_frames = false;
  // Compute each frame's first feature stage during the previous frame's
  // weighting, on one worker (the same output either way).
  bool look_ahead = true;
  // Where to write the overlay (empty: no overlay), and whether as images
  // (overlay/000000.png ...) rather than overlay.mp4.
  std::filesystem::path overlay_dir;
  bool overlay_images = false;
  void Check() const;
};

struct FrameStat {
  int frame = 0;
  double ms = 0.0;  // compute time, frame I/O excluded
  // This frame's image features that the weighting waited for: both stages
  // for frame 0 (and where the first was not done ahead), else the DTs.
  double features_ms = 0.0;
  double weighting_ms = 0.0;  // wall time, lookahead_ms overlapped in it
  double resampling_ms = 0.0;
  // The next frame's first feature stage, run on one worker during this
  // frame's weighting.
  double lookahead_ms = 0.0;
  double ess = 0.0;
  double min_cost = 0.0;
  std::array<double, 2> search_gain{};  // FilterStepSummary::search_gain
  // The hand-colour proposals handed to the search, and their time.
  int proposals = 0;
  double proposals_ms = 0.0;
  bool skipped = false;
};

struct TrackSummary {
  PoseTable estimate;
  std::vector<FrameStat> frames;
  std::vector<int> skipped_frames;
  double features_ms = 0.0;  // totals
  double weighting_ms = 0.0;
  double resampling_ms = 0.0;
  double lookahead_ms = 0.0;
  double fps = 0.0;  // frames / total compute time
  double ms_per_frame_median = 0.0;
  std::array<cv::Rect, 2> reference_rect;  // input pixels
  // The size frames were measured at (features.scale) and its factor.
  int processing_width = 0;
  int processing_height = 0;
  double processing_scale = 1.0;
  // The grey-level gain of the features (features.gain) and the 99th
  // percentile of frame 0's grey levels it was chosen on (-1: fixed gain).
  double gain = 1.0;
  int grey_p99 = -1;
  // Per arm (indexed by Side): where the extension prior starts, radians
  // behind the coronal plane (prior.extension_from_init; 0: at the plane).
  std::array<double, 2> extension_allowance{};
  std::string overlay_target;
};

// Runs the tracker over all frames of `setup.frames`. Throws InputError for
// bad input (BadFrameError for a bad frame unless skipping).
TrackSummary Track(TrackSetup* setup, const TrackRunOptions& options);

// run.json (keys in COMMON.md) for a finished run.
nlohmann::json RunJson(const TrackSummary& summary,
                       const TrackRunOptions& options,
                       const std::string& input);

}  // namespace qmocap::pf

#endif  // QMOCAP_TRACKER_PF_TRACKER_H_
