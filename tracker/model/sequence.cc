#include "tracker/model/sequence.h"

#include <yaml-cpp/yaml.h>

#include <cstdio>

#include "tracker/model/error.h"
#include "tracker/model/model_io.h"
#include "tracker/model/output.h"
#include "tracker/model/yaml_util.h"

namespace qmocap {
namespace fs = std::filesystem;

std::string FrameFileName(int frame) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%06d.png", frame);
  return buf;
}

fs::path FramePath(const fs::path& seq_dir, int frame) {
  return seq_dir / "frames" / FrameFileName(frame);
}
fs::path MaskPath(const fs::path& seq_dir, int frame) {
  return seq_dir / "masks" / FrameFileName(frame);
}
fs::path DepthPath(const fs::path& seq_dir, int frame) {
  return seq_dir / "depth" / FrameFileName(frame);
}

SequenceInfo ReadSequenceInfo(const fs::path& seq_dir) {
  const std::string file = (seq_dir / "sequence.yaml").string();
  YamlMap map(LoadYamlFile(file), file);
  SequenceInfo info;
  info.frame_count = map.RequiredInt("frame_count");
  if (info.frame_count <= 0) map.Fail("frame_count", "must be > 0");
  info.fps = map.RequiredDouble("fps");
  if (info.fps <= 0) map.Fail("fps", "must be > 0");
  if (!map.Has("camera")) map.Fail("camera", "is required");
  info.camera = ParseCamera(map.Map("camera"));
  info.model = ParseModel(map.Map("model"));
  info.scene_file = map.String("scene_file", "");
  info.seed = map.Uint64("seed", 0);
  info.backend = map.String("backend", "");
  info.generator_version = map.String("generator_version", "");
  // Informational keys, written for readers of the file; checked for shape.
  YAML::Node names = map.Node("dof_names");
  if (names.IsDefined()) {
    if (!names.IsSequence() || names.size() != kNumDofs) {
      map.Fail("dof_names", "must list the 8 DOF names");
    }
    for (int i = 0; i < kNumDofs; ++i) {
      if (names[i].Scalar() != kDofNames[i]) {
        map.Fail("dof_names", "DOF " + std::to_string(i) + " must be '" +
                                  std::string(kDofNames[i]) + "'");
      }
    }
  }
  map.Node("parts");
  map.Node("joint_names");
  map.Node("extra");
  map.CheckNoUnknownKeys();
  return info;
}

void WriteSequenceInfo(const fs::path& path, const SequenceInfo& info) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "frame_count" << YAML::Value << info.frame_count;
  out << YAML::Key << "fps" << YAML::Value << info.fps;
  out << YAML::Key << "camera" << YAML::Value;
  EmitCamera(info.camera, &out);
  out << YAML::Key << "model" << YAML::Value;
  EmitModel(info.model, &out);
  out << YAML::Key << "dof_names" << YAML::Value << YAML::Flow
      << YAML::BeginSeq;
  for (auto n : kDofNames) out << std::string(n);
  out << YAML::EndSeq;
  out << YAML::Key << "parts" << YAML::Value << YAML::BeginMap;
  for (int i = 0; i < kNumParts; ++i) {
    out << YAML::Key << std::string(kPartNames[i]) << YAML::Value << i + 1;
  }
  out << YAML::EndMap;
  out << YAML::Key << "joint_names" << YAML::Value << YAML::Flow
      << YAML::BeginSeq << "shoulder"
      << "elbow"
      << "wrist"
      << "hand_tip" << YAML::EndSeq;
  out << YAML::Key << "scene_file" << YAML::Value << info.scene_file;
  out << YAML::Key << "seed" << YAML::Value << info.seed;
  out << YAML::Key << "backend" << YAML::Value << info.backend;
  out << YAML::Key << "generator_version" << YAML::Value
      << info.generator_version;
  out << YAML::EndMap;
  if (!out.good()) {
    throw InputError(path.string(), "", "YAML emitter: " + out.GetLastError());
  }
  WriteFileAtomic(path, std::string(out.c_str()) + "\n");
}

}  // namespace qmocap
