// Motion sources: the model's pose as a function of time for a scene.
//   * Scripted: per DOF a monotone cubic (PCHIP) through keyframes, held
//     constant outside them, plus sinusoids; DOFs without a script keep the
//     initial value. Fixed DOFs of the model always keep the initial value.
//   * BVH: a motion-capture clip retargeted frame by frame (bvh.h); between
//     frames (motion-blur sub-frames) the angles are interpolated linearly.
// Every pose is clamped to the model's joint limits.
#ifndef QMOCAP_SYNTH_MOTION_H_
#define QMOCAP_SYNTH_MOTION_H_

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "synth/scene.h"
#include "tracker/model/dof.h"

namespace qmocap::synth {

// Monotone piecewise-cubic Hermite interpolation (Fritsch-Carlson): smooth
// (C1), and never overshoots the keyframe values.
double InterpolatePchip(const std::vector<double>& times,
                        const std::vector<double>& values, double t);

// Residual of a retargeted clip: the angle between each model limb direction
// and the captured one, after joint limits.
struct RetargetReport {
  int frames = 0;
  double mean_residual_deg = 0.0;
  double max_residual_deg = 0.0;
  int max_residual_frame = 0;
  int clamped_frames = 0;  // frames where a joint limit was active
  double clip_duration_s = 0.0;
  int held_frames = 0;  // frames past the clip's end (last pose held)
  // The joints that drove the model, and whether they were detected.
  bool auto_mapping = false;
  std::array<ArmMapping, 2> arms;  // indexed by Side
  std::string root;
};

class MotionSource {
 public:
  // `frames` is the number of frames to be rendered at scene.fps.
  MotionSource(const Scene& scene, int frames);

  Pose At(double time_s) const;
  const std::optional<RetargetReport>& retarget() const { return report_; }

 private:
  const Scene* scene_;
  double fps_;
  std::vector<Pose> table_;  // BVH: one pose per frame
  std::optional<RetargetReport> report_;
};

}  // namespace qmocap::synth

#endif  // QMOCAP_SYNTH_MOTION_H_
