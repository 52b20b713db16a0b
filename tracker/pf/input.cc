#include "tracker/pf/input.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <system_error>

#include "tracker/model/kinematics.h"
#include "tracker/model/model_io.h"
#include "tracker/model/sequence.h"
#include "tracker/model/yaml_util.h"

namespace qmocap::pf {
namespace {

namespace fs = std::filesystem;

// Decodes an image file into 8-bit BGR of the expected size.
cv::Mat ReadImage(const fs::path& path, int width, int height) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw BadFrameError(path.string(), "", "frame is missing");
  }
  cv::Mat img = cv::imread(path.string(), cv::IMREAD_COLOR);
  if (img.empty()) {
    throw BadFrameError(path.string(), "",
                        "cannot be decoded (truncated or not an image)");
  }
  if (img.cols != width || img.rows != height) {
    throw BadFrameError(path.string(), "size",
                        "frame is " + std::to_string(img.cols) + "x" +
                            std::to_string(img.rows) + ", camera is " +
                            std::to_string(width) + "x" +
                            std::to_string(height));
  }
  return img;
}

class SequenceFrames : public FrameSource {
 public:
  SequenceFrames(fs::path dir, int count, int w, int h)
      : dir_(std::move(dir)), count_(count), w_(w), h_(h) {}
  int count() const override { return count_; }
  bool Next(cv::Mat* bgr) override {
    if (next_ >= count_) return false;
    const int i = next_++;
    *bgr = ReadImage(FramePath(dir_, i), w_, h_);
    return true;
  }
  std::string name() const override { return (dir_ / "frames").string(); }

 private:
  fs::path dir_;
  int count_, w_, h_;
  int next_ = 0;
};

class FolderFrames : public FrameSource {
 public:
  FolderFrames(fs::path dir, std::vector<fs::path> files, int w, int h)
      : dir_(std::move(dir)), files_(std::move(files)), w_(w), h_(h) {}
  int count() const override { return static_cast<int>(files_.size()); }
  bool Next(cv::Mat* bgr) override {
    if (next_ >= files_.size()) return false;
    *bgr = ReadImage(files_[next_++], w_, h_);
    return true;
  }
  std::string name() const override { return dir_.string(); }

 private:
  fs::path dir_;
  std::vector<fs::path> files_;
  int w_, h_;
  std::size_t next_ = 0;
};

class VideoFrames : public FrameSource {
 public:
  VideoFrames(fs::path file, cv::VideoCapture cap, int count, double fps, int w,
              int h)
      : file_(std::move(file)),
        cap_(std::move(cap)),
        count_(count),
        fps_(fps),
        w_(w),
        h_(h) {}
  int count() const override { return count_; }
  double fps() const override { return fps_; }
  bool Next(cv::Mat* bgr) override {
    cv::Mat frame;
    if (!cap_.read(frame) || frame.empty()) return false;
    const int i = read_++;
    if (frame.type() == CV_8UC1) {
      cv::cvtColor(frame, *bgr, cv::COLOR_GRAY2BGR);
    } else if (frame.type() == CV_8UC4) {
      cv::cvtColor(frame, *bgr, cv::COLOR_BGRA2BGR);
    } else if (frame.type() == CV_8UC3) {
      *bgr = frame;
    } else {
      throw BadFrameError(file_.string(), "frame " + std::to_string(i),
                          "unsupported pixel format");
    }
    if (bgr->cols != w_ || bgr->rows != h_) {
      throw BadFrameError(file_.string(), "frame " + std::to_string(i),
                          "frame is " + std::to_string(bgr->cols) + "x" +
                              std::to_string(bgr->rows) + ", camera is " +
                              std::to_string(w_) + "x" + std::to_string(h_));
    }
    return true;
  }
  std::string name() const override { return file_.string(); }

 private:
  fs::path file_;
  cv::VideoCapture cap_;
  int count_;
  double fps_;
  int w_, h_;
  int read_ = 0;
};

class MemoryFrames : public FrameSource {
 public:
  MemoryFrames(std::vector<cv::Mat> frames, std::string name)
      : frames_(std::move(frames)), name_(std::move(name)) {}
  int count() const override { return static_cast<int>(frames_.size()); }
  bool Next(cv::Mat* bgr) override {
    if (next_ >= frames_.size()) return false;
    *bgr = frames_[next_++];
    return true;
  }
  std::string name() const override { return name_; }

 private:
  std::vector<cv::Mat> frames_;
  std::string name_;
  std::size_t next_ = 0;
};

bool IsImageFile(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" ||
         ext == ".tif" || ext == ".tiff" || ext == ".ppm";
}

}  // namespace

std::unique_ptr<FrameSource> OpenSequenceFrames(const fs::path& seq_dir,
                                                int frame_count, int width,
                                                int height) {
  if (frame_count <= 0) {
    throw InputError((seq_dir / "sequence.yaml").string(), "frame_count",
                     "must be > 0");
  }
  std::error_code ec;
  if (!fs::is_regular_file(FramePath(seq_dir, 0), ec)) {
    throw InputError(FramePath(seq_dir, 0).string(), "",
                     "frame 0 is missing (no frames in the sequence)");
  }
  return std::make_unique<SequenceFrames>(seq_dir, frame_count, width, height);
}

std::unique_ptr<FrameSource> OpenImageFolder(const fs::path& dir, int width,
                                             int height) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    if (e.is_regular_file() && IsImageFile(e.path())) files.push_back(e.path());
  }
  if (ec) throw InputError(dir.string(), "", "cannot list: " + ec.message());
  if (files.empty()) {
    throw InputError(dir.string(), "", "folder holds no image files");
  }
  std::sort(files.begin(), files.end());
  return std::make_unique<FolderFrames>(dir, std::move(files), width, height);
}

std::unique_ptr<FrameSource> OpenVideo(const fs::path& file, int width,
                                       int height) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    throw InputError(file.string(), "", "no such file or folder");
  }
  cv::VideoCapture cap;
  bool opened = false;
  try {
    opened = cap.open(file.string());
  } catch (const cv::Exception&) {
    opened = false;
  }
  if (!opened || !cap.isOpened()) {
    throw InputError(file.string(), "", "cannot be read as a video");
  }
  const double n = cap.get(cv::CAP_PROP_FRAME_COUNT);
  const int count =
      std::isfinite(n) && n >= 1 && n < 1e8 ? static_cast<int>(n) : -1;
  // Containers without a rate report 0 (or garbage); 0 means unknown.
  const double fps = cap.get(cv::CAP_PROP_FPS);
  const double rate =
      std::isfinite(fps) && fps > 0.0 && fps <= 1000.0 ? fps : 0.0;
  return std::make_unique<VideoFrames>(file, std::move(cap), count, rate, width,
                                       height);
}

std::unique_ptr<FrameSource> InMemoryFrames(std::vector<cv::Mat> frames,
                                            std::string name) {
  return std::make_unique<MemoryFrames>(std::move(frames), std::move(name));
}

InitSpec LoadInitFile(const std::string& path, const Camera& camera) {
  YamlMap root(LoadYamlFile(path), path);
  InitSpec init;
  const bool has_rad = root.Has("pose");
  const bool has_deg = root.Has("pose_deg");
  if (has_rad == has_deg) {
    root.Fail("pose", "give exactly one of 'pose' (radians) or 'pose_deg'");
  }
  {
    const std::string key = has_rad ? "pose" : "pose_deg";
    YamlMap pose = root.Map(key);
    const double scale = has_rad ? 1.0 : std::acos(-1.0) / 180.0;
    for (int d = 0; d < kNumDofs; ++d) {
      init.pose[d] = pose.RequiredDouble(std::string(kDofNames[d])) * scale;
    }
    pose.CheckNoUnknownKeys();
  }
  {
    YamlMap rects = root.Map("hand_rect");
    for (Side s : kSides) {
      const std::string key = s == Side::kRight ? "right" : "left";
      const auto v = rects.OptionalDoubles(key, 4);
      if (!v) continue;
      const std::vector<double>& r = *v;
      if (r[2] < 1 || r[3] < 1)
        rects.Fail(key, "width and height must be >= 1");
      const cv::Rect rect(static_cast<int>(std::lround(r[0])),
                          static_cast<int>(std::lround(r[1])),
                          static_cast<int>(std::lround(r[2])),
                          static_cast<int>(std::lround(r[3])));
      const cv::Rect inside =
          rect & cv::Rect(0, 0, camera.width, camera.height);
      if (inside.area() < 1)
        rects.Fail(key, "rectangle lies outside the image");
      init.hand_rect[static_cast<int>(s)] = inside;
    }
    rects.CheckNoUnknownKeys();
  }
  {
    YamlMap joints = root.Map("joints_px");
    for (Side s : kSides) {
      for (int j = 0; j < kJointsPerArm; ++j) {
        const std::string key = JointPixelName(s, j);
        const auto v = joints.OptionalDoubles(key, 2);
        if (!v) continue;
        const Eigen::Vector2d px((*v)[0], (*v)[1]);
        if (!camera.InImage(px)) {
          joints.Fail(key, "lies outside the " + std::to_string(camera.width) +
                               "x" + std::to_string(camera.height) + " image");
        }
        init.joints_px.push_back({s, j, px});
      }
    }
    joints.CheckNoUnknownKeys();
  }
  // Without rectangles the hands are found where the (fitted) pose projects
  // them, which a marked wrist or hand tip pins down.
  const bool hand_marked =
      std::any_of(init.joints_px.begin(), init.joints_px.end(),
                  [](const JointPixel& j) { return j.joint >= 2; });
  if (!init.hand_rect[0] && !init.hand_rect[1] && !hand_marked) {
    root.Fail("hand_rect",
              "needs at least one of 'right' or 'left': [x, y, w, h] (or "
              "joints_px with a wrist or hand tip, from which the hands are "
              "found)");
  }
  init.fit_lengths = root.Bool("fit_lengths", false);
  if (init.fit_lengths && init.joints_px.empty()) {
    root.Fail("fit_lengths", "needs joints_px to fit the limb lengths to");
  }
  const double pose_sd_deg = root.Double("pose_sd_deg", 10.0);
  if (!(pose_sd_deg >= 0.0 && pose_sd_deg <= 90.0)) {
    root.Fail("pose_sd_deg", "must be in [0, 90] degrees");
  }
  init.pose_sd = pose_sd_deg * std::numbers::pi / 180.0;
  init.length_sd = root.Double("length_sd", 0.0);
  if (!(init.length_sd >= 0.0 && init.length_sd <= 1.0)) {
    root.Fail("length_sd", "must be in [0, 1] (a fraction of the model's)");
  }
  root.CheckNoUnknownKeys();
  return init;
}

CameraFile LoadCameraFileStrict(const std::string& path) {
  YamlMap map(LoadYamlFile(path), path);
  CameraFile file;
  // Read (and so marked as known) before the pinhole fields are parsed.
  file.distortion =
      map.OptionalDoubles("distortion", -1).value_or(std::vector<double>{});
  const std::size_t n = file.distortion.size();
  if (map.Has("distortion") && n != 4 && n != 5 && n != 8 && n != 12) {
    map.Fail("distortion",
             "must list 4, 5, 8 or 12 coefficients (k1 k2 p1 p2 [k3 [k4 k5 "
             "k6 [s1 s2 s3 s4]]], OpenCV's order), got " +
                 std::to_string(n));
  }
  if (map.Has("tilt_deg") || map.Has("roll_deg") || map.Has("tilt_sd_deg") ||
      map.Has("pan_deg") || map.Has("pan_sd_deg")) {
    constexpr double kRad = std::numbers::pi / 180.0;
    LevelPrior level;
    level.tilt = map.Double("tilt_deg", 0.0) * kRad;
    level.roll = map.Double("roll_deg", 0.0) * kRad;
    level.sd = map.Double("tilt_sd_deg", 3.0) * kRad;
    const bool tilt_given = map.Has("tilt_deg") || map.Has("roll_deg");
    if (!(std::abs(level.tilt) <= 89.0 * kRad)) {
      map.Fail("tilt_deg", "must be within [-89, 89] degrees");
    }
    if (!(std::abs(level.roll) <= 89.0 * kRad)) {
      map.Fail("roll_deg", "must be within [-89, 89] degrees");
    }
    if (!(level.sd > 0.0 && level.sd <= 45.0 * kRad)) {
      map.Fail("tilt_sd_deg", "must be in (0, 45] degrees");
    }
    if (map.Has("pan_deg")) {
      level.pan = map.Double("pan_deg", 0.0) * kRad;
      if (!(std::abs(*level.pan) <= 180.0 * kRad)) {
        map.Fail("pan_deg", "must be within [-180, 180] degrees");
      }
    }
    level.pan_sd = map.Double("pan_sd_deg", 5.0) * kRad;
    if (!(level.pan_sd > 0.0 && level.pan_sd <= 90.0 * kRad)) {
      map.Fail("pan_sd_deg", "must be in (0, 90] degrees");
    }
    if (!tilt_given) level.sd = 0.0;  // the pan alone
    file.level = level;
  }
  for (const char* key : {"width", "height"}) {
    if (!map.Has(key)) map.Fail(key, "is required");
  }
  if (!map.Has("K")) {
    for (const char* key : {"fx", "fy", "cx", "cy"}) {
      if (!map.Has(key)) map.Fail(key, "is required (or give K)");
    }
  }
  file.has_pose = map.Has("camera_from_world") || map.Has("look_at");
  if (file.has_pose && file.level) {
    map.Fail(map.Has("tilt_deg")      ? "tilt_deg"
             : map.Has("roll_deg")    ? "roll_deg"
             : map.Has("pan_deg")     ? "pan_deg"
             : map.Has("tilt_sd_deg") ? "tilt_sd_deg"
                                      : "pan_sd_deg",
             "is for a camera placed from the init file's joints_px; this "
             "file gives the camera's pose");
  }
  file.camera = ParseCamera(map);
  file.camera.Check(path);
  return file;
}

}  // namespace qmocap::pf
