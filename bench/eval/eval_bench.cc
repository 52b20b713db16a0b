// Cost of scoring: metrics of a long sequence (forward kinematics and
// projection of both angle sets per frame) and the report forms.
#include <benchmark/benchmark.h>

#include <cmath>

#include "eval/metrics.h"
#include "eval/plots.h"

namespace {

using namespace qmocap;

PoseTable Motion(int frames, double offset) {
  PoseTable t;
  for (int f = 0; f < frames; ++f) {
    Pose p;
    for (int d = 0; d < kNumDofs; ++d) {
      p[d] =
          0.5 + 0.4 * std::sin(0.05 * f + d) + offset * std::cos(0.3 * f + d);
    }
    t.frames.push_back(f);
    t.poses.push_back(p);
  }
  return t;
}

void BM_ComputeMetrics(benchmark::State& state) {
  const int frames = static_cast<int>(state.range(0));
  const PoseTable gt = Motion(frames, 0.0);
  const PoseTable est = Motion(frames, 0.05);
  const Model model;
  const Camera camera = Camera::Default();
  for (auto _ : state) {
    const eval::Metrics m = eval::ComputeMetrics(model, camera, gt, est,
                                                 nullptr, eval::EvalOptions{});
    benchmark::DoNotOptimize(m.mae_deg);
  }
  state.SetItemsProcessed(state.iterations() * frames);
}
BENCHMARK(BM_ComputeMetrics)->Arg(180)->Arg(3000);

void BM_ErrorsCsv(benchmark::State& state) {
  const PoseTable gt = Motion(3000, 0.0);
  const eval::Metrics m =
      eval::ComputeMetrics(Model{}, Camera::Default(), gt, Motion(3000, 0.05),
                           nullptr, eval::EvalOptions{});
  for (auto _ : state) benchmark::DoNotOptimize(eval::ErrorsCsv(m).size());
  state.SetItemsProcessed(state.iterations() * 3000);
}
BENCHMARK(BM_ErrorsCsv);

}  // namespace

BENCHMARK_MAIN();
