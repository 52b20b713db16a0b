#include "synth/bvh.h"

#include <assimp/config.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include "synth/bvh_mapping.h"
#include "tracker/model/error.h"
#include "tracker/model/kinematics.h"

namespace qmocap::synth {
namespace {

Eigen::Affine3d ToEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4,
      m.d1, m.d2, m.d3, m.d4;
  return Eigen::Affine3d(e);
}

// Index of the last key with time <= t, and the blend weight to the next.
std::pair<std::size_t, double> Bracket(const std::vector<double>& times,
                                       double t) {
  if (times.size() <= 1 || t <= times.front()) return {0, 0.0};
  if (t >= times.back()) return {times.size() - 1, 0.0};
  const std::size_t i =
      std::upper_bound(times.begin(), times.end(), t) - times.begin() - 1;
  return {i, (t - times[i]) / (times[i + 1] - times[i])};
}

double Wrap(double a, double near) {
  while (a - near > M_PI) a -= 2.0 * M_PI;
  while (a - near < -M_PI) a += 2.0 * M_PI;
  return a;
}

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
}

// assimp reads a joint's name as one token, but 3ds Max and others write
// names with spaces ("JOINT Bip01 L UpperArm"). Such names are read with
// their blanks replaced by kBlank, which Load turns back into spaces.
constexpr char kBlank = '\x1f';

// The file's text with the blanks inside ROOT/JOINT names replaced, or
// nullopt when no name has one (or the file cannot be read: assimp says
// why).
std::optional<std::string> JoinSpacedNames(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  std::istringstream lines(text.str());
  std::string out, line;
  bool changed = false;
  while (std::getline(lines, line)) {
    const std::size_t key = line.find_first_not_of(" \t");
    for (const std::string_view word : {"ROOT", "JOINT"}) {
      if (key == std::string::npos || line.compare(key, word.size(), word) != 0)
        continue;
      std::size_t begin = key + word.size();
      if (begin >= line.size() || (line[begin] != ' ' && line[begin] != '\t'))
        continue;
      begin = line.find_first_not_of(" \t", begin);
      std::size_t end = line.find_last_not_of(" \t\r");
      if (begin == std::string::npos || end < begin) continue;
      if (line[end] == '{') end = line.find_last_not_of(" \t", end - 1);
      if (end == std::string::npos || end < begin) continue;
      for (std::size_t i = begin; i < end; ++i) {
        if (line[i] == ' ' || line[i] == '\t') {
          line[i] = kBlank;
          changed = true;
        }
      }
    }
    out += line;
    out += '\n';
  }
  if (!changed) return std::nullopt;
  return out;
}

}  // namespace

BvhClip BvhClip::Load(const std::string& path) {
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, true);
  const std::optional<std::string> joined = JoinSpacedNames(path);
  const aiScene* scene = joined ? importer.ReadFileFromMemory(
                                      joined->data(), joined->size(), 0, "bvh")
                                : importer.ReadFile(path, 0);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    throw InputError(
        path, "",
        std::string("cannot read the BVH file: ") + importer.GetErrorString());
  }
  if (scene->mNumAnimations == 0 || scene->mAnimations[0]->mNumChannels == 0) {
    throw InputError(path, "", "the file holds no animation");
  }
  const aiAnimation* anim = scene->mAnimations[0];
  const double tps = anim->mTicksPerSecond > 0 ? anim->mTicksPerSecond : 1.0;
  BvhClip clip;
  clip.file_ = path;
  clip.duration_s_ = anim->mDuration / tps;
  clip.frame_time_s_ = 1.0 / tps;
  std::function<void(const aiNode*, int)> visit = [&](const aiNode* node,
                                                      int parent) {
    const int index = static_cast<int>(clip.names_.size());
    std::string name = node->mName.C_Str();
    std::replace(name.begin(), name.end(), kBlank, ' ');
    clip.names_.push_back(std::move(name));
    clip.parents_.push_back(parent);
    clip.rest_.push_back(ToEigen(node->mTransformation));
    clip.track_of_.push_back(-1);
    for (unsigned c = 0; c < anim->mNumChannels; ++c) {
      const aiNodeAnim* ch = anim->mChannels[c];
      if (ch->mNodeName != node->mName) continue;
      Track t;
      for (unsigned k = 0; k < ch->mNumPositionKeys; ++k) {
        const aiVectorKey& key = ch->mPositionKeys[k];
        t.times.push_back(key.mTime / tps);
        t.positions.emplace_back(key.mValue.x, key.mValue.y, key.mValue.z);
      }
      for (unsigned k = 0; k < ch->mNumRotationKeys; ++k) {
        const aiQuatKey& key = ch->mRotationKeys[k];
        t.rot_times.push_back(key.mTime / tps);
        t.rotations.emplace_back(key.mValue.w, key.mValue.x, key.mValue.y,
                                 key.mValue.z);
      }
      clip.track_of_.back() = static_cast<int>(clip.tracks_.size());
      clip.tracks_.push_back(std::move(t));
      break;
    }
    for (unsigned i = 0; i < node->mNumChildren; ++i) {
      visit(node->mChildren[i], index);
    }
  };
  visit(scene->mRootNode, -1);
  return clip;
}

std::optional<int> BvhClip::FindJoint(std::string_view name) const {
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == name) return static_cast<int>(i);
  }
  return std::nullopt;
}

bool BvhClip::IsEndSite(int joint) const {
  return names_[joint].rfind("EndSite_", 0) == 0;
}

void BvhClip::RestPositions(std::vector<Eigen::Vector3d>* out) const {
  std::vector<Eigen::Affine3d> global(names_.size());
  out->resize(names_.size());
  for (std::size_t j = 0; j < names_.size(); ++j) {
    global[j] = parents_[j] < 0 ? rest_[j] : global[parents_[j]] * rest_[j];
    (*out)[j] = global[j].translation();
  }
}

void BvhClip::Positions(double time_s,
                        std::vector<Eigen::Vector3d>* out) const {
  const double t = std::clamp(time_s, 0.0, duration_s_);
  std::vector<Eigen::Affine3d> global(names_.size());
  out->resize(names_.size());
  for (std::size_t j = 0; j < names_.size(); ++j) {
    Eigen::Affine3d local = rest_[j];
    if (track_of_[j] >= 0) {
      const Track& tr = tracks_[track_of_[j]];
      Eigen::Vector3d p = local.translation();
      if (!tr.positions.empty()) {
        const auto [i, w] = Bracket(tr.times, t);
        const std::size_t k = std::min(i + 1, tr.positions.size() - 1);
        p = (1.0 - w) * tr.positions[i] + w * tr.positions[k];
      }
      Eigen::Quaterniond q = Eigen::Quaterniond(local.linear());
      if (!tr.rotations.empty()) {
        const auto [i, w] = Bracket(tr.rot_times, t);
        const std::size_t k = std::min(i + 1, tr.rotations.size() - 1);
        q = tr.rotations[i].slerp(w, tr.rotations[k]);
      }
      local = Eigen::Translation3d(p) * q;
    }
    global[j] = parents_[j] < 0 ? local : global[parents_[j]] * local;
    (*out)[j] = global[j].translation();
  }
}

ArmAngles RetargetArm(Side side, const Eigen::Vector3d& upper_dir,
                      const Eigen::Vector3d& fore_dir,
                      const ArmAngles& previous,
                      const std::array<JointLimit, kDofsPerArm>* limits) {
  const double s = side == Side::kRight ? -1.0 : 1.0;
  const Eigen::Vector3d u = upper_dir.normalized();
  const Eigen::Vector3d f = fore_dir.normalized();
  const double elbow = std::atan2(u.cross(f).norm(), u.dot(f));
  // rot is undefined for a straight elbow: blend towards the previous value
  // over sin(elbow) from sin(1 deg) to sin(3 deg), where rot moves the hand
  // by at most 5 % of its change.
  const double lo = std::sin(1.0 * M_PI / 180.0),
               hi = std::sin(3.0 * M_PI / 180.0);
  const double w = std::clamp((std::sin(elbow) - lo) / (hi - lo), 0.0, 1.0);
  auto complete = [&](double flex, double abd) {
    ArmAngles a;
    a.flex = flex;
    a.abd = abd;
    a.elbow = elbow;
    // g = (Rx(-flex) Rz(s abd))^T f = Rz(-s abd) Rx(flex) f.
    const Eigen::Vector3d g =
        (Eigen::AngleAxisd(-s * abd, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(flex, Eigen::Vector3d::UnitX())) *
        f;
    const double measured = -s * std::atan2(g.x(), g.z());
    a.rot = w * Wrap(measured, previous.rot) + (1.0 - w) * previous.rot;
    return a;
  };
  const double abd = std::asin(std::clamp(s * u.x(), -1.0, 1.0));
  // flex is undefined where cos(abd) = 0 (within half a degree of it the
  // direction changes by less than 0.01 rad per radian of flex): keep the
  // previous value there.
  if (std::cos(abd) < std::sin(0.5 * M_PI / 180.0)) {
    return complete(previous.flex, Wrap(abd, previous.abd));
  }
  const double flex = std::atan2(u.z(), -u.y());
  // Two branches give the same upper-arm direction: (flex, abd) and
  // (flex + pi, pi - abd), e.g. an arm raised sideways above the shoulder.
  // Prefer the one within the joint limits, then the one nearer the previous
  // frame.
  const std::array<ArmAngles, 2> branch = {
      complete(Wrap(flex, previous.flex), abd),
      complete(Wrap(flex + M_PI, previous.flex),
               Wrap(M_PI - abd, previous.abd))};
  auto cost = [&](const ArmAngles& a) {
    const std::array<double, 4> v = {a.flex, a.abd, a.rot, a.elbow};
    const std::array<double, 4> p = {previous.flex, previous.abd, previous.rot,
                                     previous.elbow};
    double c = 0.0;
    for (int i = 0; i < 4; ++i) {
      c += std::abs(v[i] - p[i]);
      if (limits != nullptr) {
        const JointLimit& l = (*limits)[i];
        c +=
            100.0 * (std::max(0.0, l.min - v[i]) + std::max(0.0, v[i] - l.max));
      }
    }
    return c;
  };
  return cost(branch[1]) < cost(branch[0]) ? branch[1] : branch[0];
}

RetargetedClip RetargetClip(const BvhClip& clip, const BvhMotion& motion,
                            const Model& model, const Pose& initial, double fps,
                            int frames, const std::string& scene_file) {
  auto find = [&](const std::string& name, const std::string& key, int line) {
    const std::optional<int> j = clip.FindJoint(name);
    if (!j) {
      std::string names;
      for (const std::string& n : clip.joint_names()) {
        if (n.rfind("EndSite_", 0) == 0) continue;
        names += (names.empty() ? "" : ", ") + n;
      }
      throw InputError(
          scene_file + (line > 0 ? ":" + std::to_string(line) : ""),
          "key 'motion.mapping." + key + "'",
          "no joint '" + name + "' in " + motion.file + " (joints: " + names +
              ")");
    }
    return *j;
  };
  std::array<ArmMapping, 2> arms = motion.arms;
  if (motion.auto_mapping) {
    arms = DetectArmMapping(
        clip, scene_file + (motion.mapping_line > 0
                                ? ":" + std::to_string(motion.mapping_line)
                                : ""));
  }
  std::array<std::array<int, 3>, 2> joints;
  for (Side side : kSides) {
    const ArmMapping& m = arms[static_cast<int>(side)];
    const std::string arm = side == Side::kRight ? "right." : "left.";
    joints[static_cast<int>(side)] = {
        find(m.shoulder, arm + "shoulder", m.line),
        find(m.elbow, arm + "elbow", m.line),
        find(m.wrist, arm + "wrist", m.line)};
  }
  const int root = motion.root.empty()
                       ? BodyRootJoint(clip, joints[0][0], joints[1][0])
                       : find(motion.root, "root", motion.root_line);

  RetargetedClip out;
  out.report.clip_duration_s = clip.duration_s();
  out.report.auto_mapping = motion.auto_mapping;
  out.report.arms = arms;
  out.report.root = clip.joint_names()[root];
  const double end = motion.end_s >= 0.0
                         ? std::min(motion.end_s, clip.duration_s())
                         : clip.duration_s();
  std::vector<Eigen::Vector3d> p;
  Pose previous = model.Clamp(initial);
  Kinematics kin;
  double sum = 0.0;
  for (int k = 0; k < frames; ++k) {
    double t = motion.start_s + k * motion.speed / fps;
    if (t > end) {
      t = end;
      ++out.report.held_frames;
    }
    clip.Positions(t, &p);
    const Eigen::Vector3d& rs = p[joints[0][0]];
    const Eigen::Vector3d& ls = p[joints[1][0]];
    const Eigen::Vector3d x = (ls - rs).normalized();
    Eigen::Vector3d up = 0.5 * (ls + rs) - p[root];
    up -= up.dot(x) * x;
    Eigen::Matrix3d world_from_bvh;  // rows: body axes in BVH coordinates
    world_from_bvh.row(0) = x;
    world_from_bvh.row(1) = up.normalized();
    world_from_bvh.row(2) = x.cross(up.normalized());
    Pose pose = previous;
    std::array<Eigen::Vector3d, 2> du, df;
    for (Side side : kSides) {
      const int a = static_cast<int>(side);
      du[a] = world_from_bvh * (p[joints[a][1]] - p[joints[a][0]]);
      df[a] = world_from_bvh * (p[joints[a][2]] - p[joints[a][1]]);
      const int d0 = FirstDof(side);
      const ArmAngles before{previous[d0], previous[d0 + 1], previous[d0 + 2],
                             previous[d0 + 3]};
      std::array<JointLimit, kDofsPerArm> limits;
      for (int i = 0; i < kDofsPerArm; ++i) limits[i] = model.limits[d0 + i];
      const ArmAngles ang = RetargetArm(side, du[a], df[a], before, &limits);
      pose[d0] = ang.flex;
      pose[d0 + 1] = ang.abd;
      pose[d0 + 2] = ang.rot;
      pose[d0 + 3] = ang.elbow;
    }
    for (int d = 0; d < kNumDofs; ++d) {
      if (model.fixed[d]) pose[d] = initial[d];
    }
    const Pose clamped = model.Clamp(pose);
    if ((clamped - pose).cwiseAbs().maxCoeff() > 1e-12)
      ++out.report.clamped_frames;
    ForwardKinematics(model, clamped, &kin);
    double residual = 0.0;
    for (Side side : kSides) {
      const int a = static_cast<int>(side);
      const int d0 = FirstDof(side);
      if (model.fixed[d0] && model.fixed[d0 + 1] && model.fixed[d0 + 2] &&
          model.fixed[d0 + 3]) {
        continue;  // an arm the scene does not move has no residual
      }
      const ArmJoints& j = kin.arms[a];
      residual = std::max({residual, AngleDeg(j.elbow - j.shoulder, du[a]),
                           AngleDeg(j.wrist - j.elbow, df[a])});
    }
    out.poses.push_back(clamped);
    out.residual_deg.push_back(residual);
    sum += residual;
    if (residual > out.report.max_residual_deg) {
      out.report.max_residual_deg = residual;
      out.report.max_residual_frame = k;
    }
    previous = clamped;
  }
  out.report.frames = frames;
  out.report.mean_residual_deg = frames > 0 ? sum / frames : 0.0;
  return out;
}

}  // namespace qmocap::synth
