// qmocap-sequence-video SEQ_DIR OUT_DIR [--codec mp4v|MJPG] [--force]:
// a synth sequence as the input of qmocap-track's real-video path. Writes
// OUT_DIR/video.mp4 (MPEG-4 part 2, OpenCV's mp4v; video.avi with MJPG) of
// the sequence's frames at its frame rate, and the files that path reads:
// camera.yaml (the sequence's camera), model.yaml (its model) and init.yaml
// (the pose of frame 0 from groundtruth.csv and the hands' rectangles where
// that pose projects them, as qmocap-track takes them on the sequence with
// its default configuration). So
//   qmocap-track OUT_DIR/video.mp4 --camera OUT_DIR/camera.yaml
//       --model OUT_DIR/model.yaml --init OUT_DIR/init.yaml -o TRACK
//   qmocap-eval SEQ_DIR TRACK
// measures the tracker on the compressed video against the sequence's
// ground truth (docs/tracker.md, "Tracking your own video").
#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <opencv2/videoio.hpp>
#include <sstream>
#include <string>

#include "tracker/model/dof.h"
#include "tracker/model/error.h"
#include "tracker/model/kinematics.h"
#include "tracker/model/model_io.h"
#include "tracker/model/output.h"
#include "tracker/model/pose_csv.h"
#include "tracker/model/sequence.h"
#include "tracker/model/version.h"
#include "tracker/pf/colour_cost.h"
#include "tracker/pf/config.h"
#include "tracker/pf/features.h"
#include "tracker/pf/input.h"

namespace qmocap {
namespace {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;

std::string Emitted(const YAML::Emitter& out) {
  return std::string(out.c_str()) + "\n";
}

int Run(const std::filesystem::path& seq, const std::filesystem::path& out,
        const std::string& codec, bool force, bool quiet) {
  if (codec != "mp4v" && codec != "MJPG") {
    throw InputError("", "--codec", "must be mp4v or MJPG, got " + codec);
  }
  const SequenceInfo info = ReadSequenceInfo(seq);
  const std::filesystem::path gt_path = seq / "groundtruth.csv";
  const PoseTable gt = ReadPoseCsv(gt_path.string());
  if (gt.poses.empty() || gt.frames[0] != 0) {
    throw InputError(gt_path.string(), "frame 0", "no row for frame 0");
  }
  const Pose& initial = gt.poses[0];
  StagedDir staged(out, force);
  const std::string video_name = codec == "mp4v" ? "video.mp4" : "video.avi";
  const std::filesystem::path video = staged.path() / video_name;
  cv::VideoWriter writer;
  const int fourcc =
      cv::VideoWriter::fourcc(codec[0], codec[1], codec[2], codec[3]);
  if (!writer.open(video.string(), fourcc, info.fps,
                   cv::Size(info.camera.width, info.camera.height))) {
    throw InputError(video.string(), "--codec",
                     "OpenCV opens no " + codec + " encoder");
  }
  std::unique_ptr<pf::FrameSource> frames = pf::OpenSequenceFrames(
      seq, info.frame_count, info.camera.width, info.camera.height);
  cv::Mat frame;
  int written = 0;
  while (frames->Next(&frame)) {
    writer.write(frame);
    ++written;
  }
  writer.release();
  // The encoder does not report a failed write (a full disk): the video must
  // read back whole.
  {
    cv::VideoCapture check(video.string());
    int readable = 0;
    cv::Mat f;
    while (check.isOpened() && check.read(f)) ++readable;
    if (readable != written) {
      throw InputError(
          video.string(), "",
          "write failed (disk full?): " + std::to_string(readable) + " of " +
              std::to_string(written) + " frames read back");
    }
  }

  YAML::Emitter camera;
  EmitCamera(info.camera, &camera);
  WriteFileAtomic(staged.path() / "camera.yaml", Emitted(camera));
  YAML::Emitter model;
  EmitModel(info.model, &model);
  WriteFileAtomic(staged.path() / "model.yaml", Emitted(model));
  YAML::Emitter init;
  init.SetDoublePrecision(17);
  init << YAML::BeginMap << YAML::Key << "pose" << YAML::Value
       << YAML::BeginMap;
  for (int d = 0; d < kNumDofs; ++d) {
    init << YAML::Key << std::string(kDofNames[d]) << YAML::Value << initial[d];
  }
  init << YAML::EndMap << YAML::Key << "hand_rect" << YAML::Value
       << YAML::BeginMap;
  // As qmocap-track takes them on the sequence (default configuration): at
  // the processing size, mapped back to the frames' pixels.
  const pf::ProcessingView view = pf::MakeProcessingView(
      pf::TrackerConfig::Defaults().features, info.camera);
  const Kinematics kin = ForwardKinematics(info.model, initial);
  for (Side s : kSides) {
    const cv::Rect processing =
        pf::HandRectFromPose(info.model, kin, view.camera, s);
    if (processing.area() <= 0) continue;
    const cv::Rect r = view.ToInput(processing);
    init << YAML::Key << (s == Side::kRight ? "right" : "left") << YAML::Value
         << YAML::Flow << YAML::BeginSeq << r.x << r.y << r.width << r.height
         << YAML::EndSeq;
  }
  init << YAML::EndMap << YAML::EndMap;
  WriteFileAtomic(staged.path() / "init.yaml", Emitted(init));
  staged.Commit();
  if (!quiet) {
    std::printf("qmocap-sequence-video: %d frames at %g frames/s -> %s\n",
                written, info.fps, (out / video_name).string().c_str());
  }
  return kExitOk;
}

}  // namespace
}  // namespace qmocap

int main(int argc, char** argv) {
  std::string seq, out, codec = "mp4v";
  bool force = false;
  bool quiet = false;
  CLI::App app{
      "A synth sequence as a video with the camera, model and init files of "
      "qmocap-track's real-video path"};
  app.add_option("SEQ_DIR", seq, "sequence folder written by qmocap-synth")
      ->required();
  app.add_option("OUT_DIR", out, "folder to write")->required();
  app.add_option("--codec", codec, "mp4v (video.mp4) or MJPG (video.avi)");
  app.add_flag("--force", force, "replace an existing OUT_DIR");
  app.add_flag("--quiet", quiet, "print nothing but errors");
  app.set_version_flag("--version", std::string(qmocap::kVersion));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? qmocap::kExitOk : qmocap::kExitBadInput;
  }
  try {
    return qmocap::Run(seq, out, codec, force, quiet);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "qmocap-sequence-video: error: %s\n", e.what());
    return qmocap::kExitBadInput;
  }
}
