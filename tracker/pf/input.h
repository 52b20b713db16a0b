// Inputs of the tracker: frame sources (a synthetic sequence folder, a video
// file, a folder of images), the manual initialisation file init.yaml and a
// strictly checked camera file (docs/init-format.md).
#ifndef QMOCAP_TRACKER_PF_INPUT_H_
#define QMOCAP_TRACKER_PF_INPUT_H_

#include <array>
#include <filesystem>
#include <memory>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tracker/model/camera.h"
#include "tracker/model/dof.h"
#include "tracker/model/error.h"
#include "tracker/pf/camera_pose.h"

namespace qmocap::pf {

// A frame that cannot be used (missing, undecodable, wrong size). With
// --skip-bad-frames the tracker skips it; otherwise it is bad input.
class BadFrameError : public InputError {
 public:
  using InputError::InputError;
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // Number of frames, or -1 when unknown in advance (some videos).
  virtual int count() const = 0;
  // Reads the next frame (index = number of frames read before) as 8-bit
  // BGR into `bgr`. Returns false at the end. Throws BadFrameError for a frame
  // that exists but cannot be used.
  virtual bool Next(cv::Mat* bgr) = 0;
  // What the frames are read from, for messages.
  virtual std::string name() const = 0;
  // Frames per second as the source declares it (a video's container), or 0
  // when it does not say (image folders, some videos).
  virtual double fps() const { return 0.0; }
};

// SEQ_DIR/frames/000000.png ... for `frame_count` frames of size w x h.
// Throws InputError when frames/ has no frame 0; missing later frames are
// BadFrameErrors when reached.
std::unique_ptr<FrameSource> OpenSequenceFrames(
    const std::filesystem::path& seq_dir, int frame_count, int width,
    int height);
// Every .png/.jpg/.jpeg/.bmp/.tif/.tiff/.ppm file of a folder in name order.
// Throws InputError for an empty folder.
std::unique_ptr<FrameSource> OpenImageFolder(const std::filesystem::path& dir,
                                             int width, int height);
// Anything cv::VideoCapture reads. Throws InputError when it cannot be
// opened or has no frame.
std::unique_ptr<FrameSource> OpenVideo(const std::filesystem::path& file,
                                       int width, int height);
// All frames of `source` in memory (benchmarks).
std::unique_ptr<FrameSource> InMemoryFrames(std::vector<cv::Mat> frames,
                                            std::string name);

// init.yaml (docs/init-format.md).
struct InitSpec {
  Pose pose = Pose::Zero();  // radians
  // Image rectangle (x, y, width, height in pixels) of each hand for its
  // reference colour histogram; a hand without one uses the other's.
  std::array<std::optional<cv::Rect>, 2> hand_rect;
  // Image positions of arm joints in frame 0 (`joints_px`), for placing the
  // camera (camera_pose.h) or checking its pose; empty when not given.
  std::vector<JointPixel> joints_px;
  // Fit the model's limb lengths to joints_px (`fit_lengths: true`), with
  // the pose refined under a prior of this deviation (`pose_sd_deg`, radians
  // here; 0 keeps the pose).
  bool fit_lengths = false;
  double pose_sd = 10.0 * std::numbers::pi / 180.0;
  // The relative deviation of the person's limb lengths from the model's
  // before the fit (`length_sd`; 0: no prior).
  double length_sd = 0.0;
};

InitSpec LoadInitFile(const std::string& path, const Camera& camera);

// A camera file for real video: every intrinsic field required (width,
// height, K or fx/fy/cx/cy), the pose (camera_from_world or look_at) unless
// it is to be found from the init file's joints, all finite,
// and optionally the lens's `distortion` coefficients (lens.h: 4, 5, 8 or
// 12 numbers in OpenCV's order).
// Without camera_from_world and look_at, `camera` has the default camera's
// pose and `has_pose` is false: the caller must place it (from the init
// file's joints_px) or refuse the file.
struct CameraFile {
  Camera camera;
  std::vector<double> distortion;  // empty when the file gives none
  bool has_pose = true;
  // `tilt_deg`, `roll_deg`, `tilt_sd_deg`: how the camera is turned, for
  // placing it from joints; only without a pose.
  std::optional<LevelPrior> level;
};
CameraFile LoadCameraFileStrict(const std::string& path);

}  // namespace qmocap::pf

#endif  // QMOCAP_TRACKER_PF_INPUT_H_
