// The sequence folder written by qmocap-synth and read by qmocap-track and
// qmocap-eval (docs/sequence-format.md):
//   sequence.yaml      this struct
//   frames/000000.png  RGB frames
//   groundtruth.csv    pose table (pose_csv.h)
//   joints3d.csv, joints2d.csv, masks/, depth/   ground truth for eval only
#ifndef QMOCAP_TRACKER_MODEL_SEQUENCE_H_
#define QMOCAP_TRACKER_MODEL_SEQUENCE_H_

#include <cstdint>
#include <filesystem>
#include <string>

#include "tracker/model/camera.h"
#include "tracker/model/model.h"

namespace qmocap {

struct SequenceInfo {
  int frame_count = 0;
  double fps = 15.0;
  Camera camera;  // carries the image size
  Model model;
  std::string scene_file;
  std::uint64_t seed = 0;
  std::string backend;
  std::string generator_version;
  // Part ids in masks/: mask value = part id + 1, listed for readers.
};

// Reads SEQ_DIR/sequence.yaml; throws InputError naming file and key.
SequenceInfo ReadSequenceInfo(const std::filesystem::path& seq_dir);
// Writes `path` (normally SEQ_DIR/sequence.yaml) atomically.
void WriteSequenceInfo(const std::filesystem::path& path,
                       const SequenceInfo& info);

// SEQ_DIR/frames/000042.png and friends.
std::filesystem::path FramePath(const std::filesystem::path& seq_dir,
                                int frame);
std::filesystem::path MaskPath(const std::filesystem::path& seq_dir, int frame);
std::filesystem::path DepthPath(const std::filesystem::path& seq_dir,
                                int frame);
std::string FrameFileName(int frame);  // "000042.png"

}  // namespace qmocap

#endif  // QMOCAP_TRACKER_MODEL_SEQUENCE_H_
