// Speed of qmocap-synth on the default scene at 640x480:
//   BM_RenderOnly   render + readback of colour, labels and depth (no disk)
//   BM_RenderColour render + colour readback only (motion-blur sub-frames)
//   BM_EncodePng    the three PNGs of one frame on one thread
//   BM_EndToEnd     RunSynth: render, effects, PNG, CSV, atomic folder
// Run: build/bin/synth_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <ctime>
#include <filesystem>
#include <string>

#include "synth/png_io.h"
#include "synth/synth.h"

namespace {

using namespace qmocap::synth;

// CPU time of the whole process (every llvmpipe and writer thread), so that a
// figure measured on a busy machine still says what an idle one would do.
double ProcessCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

const std::string kScene =
    std::string(QMOCAP_SOURCE_DIR) + "/scenes/suite/two_arms_mild_clutter.yaml";

void RenderOnly(benchmark::State& state, Backend backend) {
  GlContext context = CreateContext(backend, false);
  SequenceRenderer renderer(&context, LoadScene(kScene));
  SynthFrame frame;
  int k = 0;
  renderer.Render(0, &frame);  // warm up shaders
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) {
    renderer.Render(k++ % renderer.frames(), &frame);
    benchmark::DoNotOptimize(frame.image.rgb.data());
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
  state.counters["process_cpu_ms_per_frame"] =
      1e3 * (ProcessCpuSeconds() - cpu0) / state.iterations();
}
void BM_RenderOnly(benchmark::State& state) {
  RenderOnly(state, Backend::kOsmesa);
}
void BM_RenderOnlyEgl(benchmark::State& state) {
  RenderOnly(state, Backend::kEgl);
}
BENCHMARK(BM_RenderOnly)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderOnlyEgl)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_EncodePng(benchmark::State& state) {
  GlContext context = CreateContext(Backend::kOsmesa, true);
  SequenceRenderer renderer(&context, LoadScene(kScene));
  SynthFrame frame;
  renderer.Render(10, &frame);
  PngOptions png;
  png.compression_level = static_cast<int>(state.range(0));
  std::size_t bytes = 0;
  const int w = frame.image.width, h = frame.image.height;
  for (auto _ : state) {
    bytes =
        EncodePng(frame.image.rgb.data(), w, h, PngFormat::kRgb8, png).size() +
        EncodePng(frame.image.mask.data(), w, h, PngFormat::kGray8, png)
            .size() +
        EncodePng(frame.image.depth_mm.data(), w, h, PngFormat::kGray16, png)
            .size();
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_EncodePng)->Arg(1)->Arg(3)->Arg(6)->Unit(benchmark::kMillisecond);

void BM_EndToEnd(benchmark::State& state) {
  const std::string out =
      (std::filesystem::temp_directory_path() / "qmocap_synth_bench").string();
  SynthOptions options;
  options.scene_path = kScene;
  options.out_dir = out;
  options.overrides.frames = 120;
  options.force = true;
  options.quiet = true;
  double fps = 0.0;
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) {
    fps = RunSynth(options).FramesPerSecond();
  }
  std::filesystem::remove_all(out);
  state.counters["frames_per_s"] = fps;
  state.counters["process_cpu_ms_per_frame"] =
      1e3 * (ProcessCpuSeconds() - cpu0) / (state.iterations() * 120.0);
}
BENCHMARK(BM_EndToEnd)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
