// qmocap-synth as a library: a scene file in, a sequence folder out
// (docs/sequence-format.md).
//
// Frames stream: the render thread renders frame k while writer threads apply
// the sensor effects and encode frames k-1, k-2, ... into PNG; frame buffers
// are recycled, so memory does not grow with the sequence length. Every
// per-frame random draw is seeded by (seed, frame), so the output is
// bit-identical whatever the number of threads.
#ifndef QMOCAP_SYNTH_SYNTH_H_
#define QMOCAP_SYNTH_SYNTH_H_

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "synth/gl_context.h"
#include "synth/motion.h"
#include "synth/renderer.h"
#include "synth/scene.h"
#include "tracker/model/kinematics.h"

namespace qmocap::synth {

// Scene after the command-line overrides.
struct SceneOverrides {
  std::optional<int> frames;
  std::optional<int> width, height;
  std::optional<std::uint64_t> seed;
  // Throws InputError naming the flag.
  void Check() const;
};
Scene ApplyOverrides(Scene scene, const SceneOverrides& overrides);

// Everything the renderer needs for a scene: resolved appearance, background
// image, prop meshes. Throws InputError for unreadable images or props.
RenderSetup MakeRenderSetup(const Scene& scene);

// One frame of ground truth and pixels.
struct SynthFrame {
  int index = 0;
  double time_s = 0.0;
  Pose pose = Pose::Zero();
  Kinematics kin;
  RenderedFrame image;
};

// Renders the frames of one scene with motion blur; sensor effects are left
// to ApplySensorEffects (the writer threads).
class SequenceRenderer {
 public:
  SequenceRenderer(GlContext* context, const Scene& scene);
  int frames() const { return scene_.frames; }
  const Scene& scene() const { return scene_; }
  const MotionSource& motion() const { return motion_; }
  void Render(int frame, SynthFrame* out);

 private:
  Scene scene_;
  MotionSource motion_;
  Renderer renderer_;
  RenderedFrame sub_;                 // motion-blur sub-frame
  std::vector<std::uint16_t> accum_;  // motion-blur sum
};

struct SynthOptions {
  std::string scene_path;
  std::string out_dir;
  SceneOverrides overrides;
  std::optional<Backend> backend;  // default: the scene's, else osmesa
  bool force = false;
  bool quiet = false;
  int threads = 0;  // writer threads; 0 = hardware concurrency
  int png_compression = 1;
  // Throws InputError naming the field.
  void Check() const;
};

struct SynthSummary {
  int frames = 0;
  double seconds = 0.0;         // wall time for the frames
  double render_seconds = 0.0;  // in Render() (GL + readback)
  std::string backend;          // what was used, e.g. "osmesa: 4.5 ..."
  std::optional<RetargetReport> retarget;
  std::string out_dir;
  double FramesPerSecond() const {
    return seconds > 0 ? frames / seconds : 0.0;
  }
};

// Creates a context on `backend`, falling back to the other one when
// `allow_fallback`; throws std::runtime_error naming both failures.
GlContext CreateContext(Backend backend, bool allow_fallback);

SynthSummary RunSynth(const SynthOptions& options);

}  // namespace qmocap::synth

#endif  // QMOCAP_SYNTH_SYNTH_H_
