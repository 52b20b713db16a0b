// Renders the model, the props and the background of a scene into an own
// framebuffer and reads back colour, part labels and depth once per frame.
//
// Projection: the GL clip matrix is built from the camera's K so that GL's
// window coordinates (pixel centres at +0.5, rows from the bottom) land on
// camera.h's convention (pixel centres at integers, rows from the top) after
// the row flip on readback: x_window = u + 0.5, y_window = H - (v + 0.5). A
// pixel is covered when its centre is inside a triangle, so a mask is exactly
// the set of pixel centres inside the projected tessellated surface.
#ifndef QMOCAP_SYNTH_RENDERER_H_
#define QMOCAP_SYNTH_RENDERER_H_

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "synth/gl_context.h"
#include "synth/mesh.h"
#include "synth/props.h"
#include "synth/scene.h"
#include "tracker/model/camera.h"
#include "tracker/model/kinematics.h"

namespace qmocap::synth {

// One rendered frame, top row first, tightly packed.
struct RenderedFrame {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;        // width*height*3
  std::vector<std::uint8_t> mask;       // part id + 1, 0 = background
  std::vector<std::uint16_t> depth_mm;  // camera z of the person, 0 = none
  void Resize(int w, int h);
};

struct RendererOptions {
  double near_m = 0.05;
  double far_m = 100.0;
  TessellationOptions tessellation;
  void Check() const;
};

struct RenderSetup {
  Camera camera;
  Model model;
  Lighting lighting;
  Appearance appearance;  // resolved (no random fields left)
  cv::Mat background;     // display RGB, camera.width x camera.height
  double background_brightness = 1.0;
  std::vector<Prop> props;
  std::vector<PropMesh> prop_meshes;  // one per prop
  Effects effects;         // exposure and gamma are applied by the shader
  std::uint64_t seed = 1;  // part textures
};

// Builds every GL resource in the constructor; Render() allocates nothing once
// `out` has the right size. Needs `context` current on the calling thread.
class Renderer {
 public:
  Renderer(GlContext* context, const RenderSetup& setup,
           RendererOptions options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders the person at `kin` and the props at `time_s`. Fills out->rgb and,
  // when `with_labels`, out->mask and out->depth_mm.
  void Render(const Kinematics& kin, double time_s, bool with_labels,
              RenderedFrame* out);

  // The 4x4 clip_from_camera matrix for a camera (OpenCV frame in, GL clip
  // coordinates out); exposed for tests.
  static Eigen::Matrix4d ClipFromCamera(const Camera& camera, double near_m,
                                        double far_m);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace qmocap::synth

#endif  // QMOCAP_SYNTH_RENDERER_H_
