#include "synth/synth.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <thread>

#include "synth/bvh_mapping.h"
#include "synth/effects.h"
#include "synth/png_io.h"
#include "synth/textures.h"
#include "tracker/model/error.h"
#include "tracker/model/output.h"
#include "tracker/model/pose_csv.h"
#include "tracker/model/progress.h"
#include "tracker/model/sequence.h"
#include "tracker/model/threads.h"
#include "tracker/model/version.h"

namespace qmocap::synth {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Parts whose surface a joint centre lies inside: the joint is visible when
// the frontmost surface at its pixel belongs to one of them.
constexpr std::array<std::array<int, 2>, kJointsPerArm> AdjacentParts(Side s) {
  return {{{Index(UpperArm(s)), Index(PartId::kTorso)},
           {Index(UpperArm(s)), Index(Forearm(s))},
           {Index(Forearm(s)), Index(Hand(s))},
           {Index(Hand(s)), -1}}};
}

}  // namespace

void SceneOverrides::Check() const {
  if (frames && *frames < 1) {
    throw InputError("", "--frames",
                     "must be >= 1, got " + std::to_string(*frames));
  }
  if (width.has_value() != height.has_value()) {
    throw InputError("", "--size", "needs both width and height");
  }
  if (width && (*width < 1 || *height < 1 || *width > 8192 || *height > 8192)) {
    throw InputError("", "--size", "must be WxH with 1 <= W, H <= 8192");
  }
}

Scene ApplyOverrides(Scene scene, const SceneOverrides& o) {
  o.Check();
  if (o.frames) scene.frames = *o.frames;
  if (o.width) scene.camera = RescaleCamera(scene.camera, *o.width, *o.height);
  if (o.seed) scene.seed = *o.seed;
  scene.Check();
  return scene;
}

RenderSetup MakeRenderSetup(const Scene& scene) {
  RenderSetup s;
  s.camera = scene.camera;
  s.model = scene.model;
  s.lighting = scene.lighting;
  s.appearance = ResolveAppearance(scene.appearance, scene.seed);
  s.background =
      MakeBackground(scene.background, scene.camera.width, scene.camera.height,
                     MixSeed(scene.seed, 0x6267ULL));
  s.background_brightness = scene.background.brightness;
  s.props = scene.props;
  for (const Prop& p : scene.props)
    s.prop_meshes.push_back(LoadPropMesh(p.file));
  s.effects = scene.effects;
  s.seed = MixSeed(scene.seed, 0x746578ULL);
  return s;
}

SequenceRenderer::SequenceRenderer(GlContext* context, const Scene& scene)
    : scene_(scene),
      motion_(scene_, scene_.frames),
      renderer_(context, MakeRenderSetup(scene_)) {}

void SequenceRenderer::Render(int frame, SynthFrame* out) {
  out->index = frame;
  out->time_s = frame / scene_.fps;
  out->pose = motion_.At(out->time_s);
  ForwardKinematics(scene_.model, out->pose, &out->kin);
  const int samples = scene_.effects.blur_samples;
  if (samples <= 1 || scene_.effects.shutter <= 0.0) {
    renderer_.Render(out->kin, out->time_s, true, &out->image);
    return;
  }
  // Sub-frames spread over the open shutter, centred on the frame time. With
  // an odd count the middle one is the frame time itself and gives the labels.
  const int middle = samples % 2 == 1 ? samples / 2 : -1;
  if (middle < 0) renderer_.Render(out->kin, out->time_s, true, &out->image);
  const std::size_t n =
      3 * static_cast<std::size_t>(scene_.camera.width) * scene_.camera.height;
  accum_.assign(n, 0);
  Kinematics kin;
  for (int k = 0; k < samples; ++k) {
    RenderedFrame* target = k == middle ? &out->image : &sub_;
    if (k == middle) {
      renderer_.Render(out->kin, out->time_s, true, target);
    } else {
      const double t = out->time_s + ((k + 0.5) / samples - 0.5) *
                                         scene_.effects.shutter / scene_.fps;
      ForwardKinematics(scene_.model, motion_.At(t), &kin);
      renderer_.Render(kin, t, false, target);
    }
    for (std::size_t i = 0; i < n; ++i) accum_[i] += target->rgb[i];
  }
  for (std::size_t i = 0; i < n; ++i) {
    out->image.rgb[i] =
        static_cast<std::uint8_t>((accum_[i] + samples / 2) / samples);
  }
}

void SynthOptions::Check() const {
  if (scene_path.empty())
    throw InputError("", "SCENE", "a scene file is required");
  if (out_dir.empty())
    throw InputError("", "-o", "an output folder is required");
  if (threads < 0) throw InputError("", "--threads", "must be >= 0");
  if (png_compression < 0 || png_compression > 9) {
    throw InputError("", "--png-level", "must be in [0, 9]");
  }
  overrides.Check();
}

GlContext CreateContext(Backend backend, bool allow_fallback) {
  std::string first, second;
  if (auto c = GlContext::TryCreate(backend, &first)) return std::move(*c);
  if (allow_fallback) {
    const Backend other =
        backend == Backend::kOsmesa ? Backend::kEgl : Backend::kOsmesa;
    if (auto c = GlContext::TryCreate(other, &second)) return std::move(*c);
    throw std::runtime_error("no headless OpenGL 3.3 context: " + first + "; " +
                             second);
  }
  throw std::runtime_error("no headless OpenGL 3.3 context: " + first);
}

namespace {

// Bounded pool of frame buffers between the render thread and the writers.
class WriterPool {
 public:
  using Work = std::function<void(SynthFrame&)>;
  WriterPool(int threads, Work work) : work_(std::move(work)) {
    for (int i = 0; i < threads + 2; ++i)
      free_.push_back(std::make_unique<SynthFrame>());
    for (int i = 0; i < threads; ++i) workers_.emplace_back([this] { Loop(); });
  }
  ~WriterPool() { Stop(); }

  // A buffer to render into; waits while all are in flight.
  std::unique_ptr<SynthFrame> Acquire() {
    std::unique_lock lock(mutex_);
    cv_free_.wait(lock, [&] { return !free_.empty() || error_; });
    if (error_) std::rethrow_exception(error_);
    auto f = std::move(free_.back());
    free_.pop_back();
    return f;
  }
  void Submit(std::unique_ptr<SynthFrame> frame) {
    {
      std::lock_guard lock(mutex_);
      todo_.push_back(std::move(frame));
    }
    cv_todo_.notify_one();
  }
  // Waits for every submitted frame, stops the threads, rethrows a failure.
  void Finish() {
    Stop();
    Rethrow();
  }

 private:
  void Loop() {
    for (;;) {
      std::unique_ptr<SynthFrame> f;
      bool failed = false;
      {
        std::unique_lock lock(mutex_);
        cv_todo_.wait(lock, [&] { return !todo_.empty() || stop_; });
        if (todo_.empty()) return;
        f = std::move(todo_.front());
        todo_.pop_front();
        failed = error_ != nullptr;
      }
      try {
        if (!failed) work_(*f);
      } catch (...) {
        std::lock_guard lock(mutex_);
        if (!error_) error_ = std::current_exception();
      }
      {
        std::lock_guard lock(mutex_);
        free_.push_back(std::move(f));
      }
      cv_free_.notify_one();
    }
  }
  void Stop() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    cv_todo_.notify_all();
    for (std::thread& t : workers_) {
      if (t.joinable()) t.join();
    }
  }
  void Rethrow() {
    std::exception_ptr e;
    {
      std::lock_guard lock(mutex_);
      e = error_;
    }
    if (e) std::rethrow_exception(e);
  }

  Work work_;
  std::mutex mutex_;
  std::condition_variable cv_todo_, cv_free_;
  std::deque<std::unique_ptr<SynthFrame>> todo_;
  std::vector<std::unique_ptr<SynthFrame>> free_;
  std::vector<std::thread> workers_;
  bool stop_ = false;
  std::exception_ptr error_;
};

void AppendJointRows(const Camera& camera, const SynthFrame& f,
                     std::string* row3d, std::string* row2d) {
  const std::string frame = std::to_string(f.index);
  *row3d = frame;
  *row2d = frame;
  const int w = camera.width, h = camera.height;
  for (Side side : kSides) {
    const auto adjacent = AdjacentParts(side);
    for (int j = 0; j < kJointsPerArm; ++j) {
      const Eigen::Vector3d x = camera.camera_from_world *
                                JointOf(f.kin.arms[static_cast<int>(side)], j);
      for (int c = 0; c < 3; ++c) *row3d += "," + FormatDouble(x[c]);
      if (x.z() <= 0.0) {
        *row2d += ",nan,nan,0";
        continue;
      }
      const Eigen::Vector2d uv = camera.ProjectInCamera(x);
      bool visible = false;
      if (camera.InImage(uv)) {
        const int px = static_cast<int>(std::lround(uv.x()));
        const int py = static_cast<int>(std::lround(uv.y()));
        if (px >= 0 && py >= 0 && px < w && py < h) {
          const int label =
              f.image.mask[static_cast<std::size_t>(py) * w + px] - 1;
          visible = label == adjacent[j][0] || label == adjacent[j][1] ||
                    (j == kJointsPerArm - 1 && label < 0);
        }
      }
      *row2d += "," + FormatDouble(uv.x()) + "," + FormatDouble(uv.y()) +
                (visible ? ",1" : ",0");
    }
  }
  *row3d += "\n";
  *row2d += "\n";
}

std::string JointsHeader(bool two_d) {
  std::string h = "frame";
  for (Side side : kSides) {
    const std::string arm = side == Side::kRight ? "r_" : "l_";
    for (std::string_view j : kJointNames) {
      const std::string base = arm + std::string(j);
      if (two_d) {
        h += "," + base + "_u," + base + "_v," + base + "_visible";
      } else {
        h += "," + base + "_x," + base + "_y," + base + "_z";
      }
    }
  }
  return h + "\n";
}

}  // namespace

SynthSummary RunSynth(const SynthOptions& options) {
  options.Check();
  CheckOverwrite(options.out_dir, options.force);
  const Scene scene =
      ApplyOverrides(LoadScene(options.scene_path), options.overrides);
  const Backend backend = options.backend.value_or(Backend::kOsmesa);
  GlContext context = CreateContext(backend, !options.backend.has_value());
  SequenceRenderer renderer(&context, scene);  // loads props, retargets BVH
  const Camera& camera = scene.camera;
  const int w = camera.width, h = camera.height;

  SynthSummary summary;
  summary.backend = context.description();
  summary.retarget = renderer.motion().retarget();
  if (!options.quiet) {
    std::fprintf(stderr,
                 "qmocap-synth: %s -> %s, %d frames %dx%d at %g Hz, %s\n",
                 options.scene_path.c_str(), options.out_dir.c_str(),
                 scene.frames, w, h, scene.fps, summary.backend.c_str());
    if (summary.retarget && summary.retarget->auto_mapping) {
      const RetargetReport& r = *summary.retarget;
      std::fprintf(
          stderr, "qmocap-synth: detected the joints of %s: mapping: %s\n",
          scene.motion.bvh.file.c_str(), MappingYaml(r.arms, r.root).c_str());
    }
    if (summary.retarget) {
      const RetargetReport& r = *summary.retarget;
      std::fprintf(
          stderr,
          "qmocap-synth: retargeted %s: residual mean %.2f deg, max %.2f "
          "deg (frame %d), limits active on %d frames, %d frames past "
          "the clip's end\n",
          scene.motion.bvh.file.c_str(), r.mean_residual_deg,
          r.max_residual_deg, r.max_residual_frame, r.clamped_frames,
          r.held_frames);
    }
  }

  StagedDir staged(options.out_dir, options.force);
  const fs::path dir = staged.path();
  for (const char* sub : {"frames", "masks", "depth"})
    fs::create_directories(dir / sub);
  std::ofstream joints3d(dir / "joints3d.csv"), joints2d(dir / "joints2d.csv");
  joints3d << JointsHeader(false);
  joints2d << JointsHeader(true);

  PngOptions png;
  png.compression_level = options.png_compression;
  const Effects effects = scene.effects;
  const std::uint64_t seed = scene.seed;
  const int threads = options.threads > 0 ? options.threads : HardwareThreads();
  WriterPool pool(threads, [&](SynthFrame& f) {
    if (HasSensorEffects(effects)) {
      ApplySensorEffects(effects, seed, f.index, w, h, &f.image.rgb);
    }
    WritePng(FramePath(dir, f.index), f.image.rgb.data(), w, h,
             PngFormat::kRgb8, png);
    WritePng(MaskPath(dir, f.index), f.image.mask.data(), w, h,
             PngFormat::kGray8, png);
    WritePng(DepthPath(dir, f.index), f.image.depth_mm.data(), w, h,
             PngFormat::kGray16, png);
  });

  PoseTable truth;
  Progress progress("synth", scene.frames, options.quiet);
  const auto start = Clock::now();
  std::string row3d, row2d;
  for (int k = 0; k < scene.frames; ++k) {
    std::unique_ptr<SynthFrame> f = pool.Acquire();
    const auto t0 = Clock::now();
    renderer.Render(k, f.get());
    summary.render_seconds += Seconds(t0, Clock::now());
    truth.frames.push_back(k);
    truth.poses.push_back(f->pose);
    AppendJointRows(camera, *f, &row3d, &row2d);
    joints3d << row3d;
    joints2d << row2d;
    pool.Submit(std::move(f));
    progress.Update(k + 1);
  }
  pool.Finish();
  summary.seconds = Seconds(start, Clock::now());
  summary.frames = scene.frames;
  joints3d.close();
  joints2d.close();
  if (!joints3d || !joints2d) {
    throw InputError((dir / "joints3d.csv").string(), "",
                     "write failed (disk full?)");
  }
  WritePoseCsv((dir / "groundtruth.csv").string(), truth);

  SequenceInfo info;
  info.frame_count = scene.frames;
  info.fps = scene.fps;
  info.camera = camera;
  info.model = scene.model;
  info.scene_file = options.scene_path;
  info.seed = scene.seed;
  info.backend = std::string(BackendName(context.backend()));
  info.generator_version = std::string("qmocap-synth ") + kVersion;
  WriteSequenceInfo(dir / "sequence.yaml", info);
  staged.Commit();
  char extra[96];
  std::snprintf(extra, sizeof(extra), "%.1f frames/s (render %.1f frames/s)",
                summary.FramesPerSecond(),
                summary.render_seconds > 0
                    ? summary.frames / summary.render_seconds
                    : 0.0);
  progress.Finish(extra);
  summary.out_dir = options.out_dir;
  return summary;
}

}  // namespace qmocap::synth
