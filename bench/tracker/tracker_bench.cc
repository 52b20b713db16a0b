// Benchmarks of the tracker's hot paths at 640x480 on frames drawn by the
// tests' scene renderer:
//   BM_ParticleCost      one particle: FK + projection + hidden lines + edge
//                        sampling + colour + priors, one core (_NoCapArcs:
//                        the outline without the cap arcs; _NoHiddenLines:
//                        without hidden-line removal);
//   BM_ParticleStages/K  the same poses through the particle's stages,
//                        cumulative (0 kinematics, 1 + projection, 2 +
//                        hidden lines, 3 + contour term; 4 kinematics +
//                        colour term);
//   BM_Features/T/C      the per-frame image features on T workers; C: edges
//                        from the colour gradient (features.colour_edges) or
//                        the grey one (0);
//   BM_ChamferDt/O/I     the DT of all edges of one frame, whole image, one
//                        core; O: with orientation (the default); I: the
//                        instruction set (0 baseline, 1 AVX2);
//   BM_FilterStep/T/S    one filter step of 500 particles (prediction,
//                        weighting on T threads, resampling), features
//                        precomputed; S: with the local search (the
//                        default, filter.search) or without it (0);
//   BM_HandProposals     one frame's hand-colour proposals, one core;
//   BM_Frame/T           features + hand-colour proposals + filter step: one
//                        whole frame in memory, the next frame's edges and
//                        this frame's proposals computed during the
//                        weighting as qmocap-track does.
// OpenCV runs single-threaded, as in qmocap-track.
#include <benchmark/benchmark.h>

#include <functional>
#include <utility>
#include <vector>

#include "tests/tracker/pf/test_scene.h"
#include "tracker/model/kinematics.h"
#include "tracker/pf/chamfer.h"
#include "tracker/pf/colour_cost.h"
#include "tracker/pf/config.h"
#include "tracker/pf/features.h"
#include "tracker/pf/hand_proposals.h"
#include "tracker/pf/likelihood.h"
#include "tracker/pf/particle_filter.h"
#include "tracker/pf/rng.h"
#include "tracker/pf/thread_pool.h"

namespace qmocap::pf {
namespace {

struct Fixture {
  Fixture() {
    const cv::Mat bg =
        testing::Background(camera.width, camera.height, true, 3);
    for (int k = 0; k < 8; ++k) {
      frames.push_back(
          testing::RenderScene(model, camera, testing::TestMotion(k), bg));
    }
  }
  Model model;
  Camera camera = Camera::Default(640, 480);
  TrackerConfig config = TrackerConfig::Defaults();
  std::vector<cv::Mat> frames;
};

const Fixture& Get() {
  static const Fixture f;
  return f;
}

// The hands' reference histograms, from the pose of frame 0.
std::array<ColourHistogram, 2> HandReferences(const Fixture& f,
                                              const ImageFeatures& features) {
  const Kinematics kin = ForwardKinematics(f.model, testing::TestMotion(0));
  std::array<ColourHistogram, 2> references;
  for (Side s : kSides) {
    references[static_cast<int>(s)] =
        HistogramOfRect(features.bins, features.colour_bins,
                        HandRectFromPose(f.model, kin, f.camera, s));
  }
  return references;
}

template <typename T>
void SetReferences(const Fixture& f, const ImageFeatures& features, T* lik) {
  const std::array<ColourHistogram, 2> references = HandReferences(f, features);
  for (Side s : kSides) lik->SetReference(s, references[static_cast<int>(s)]);
}

// The features of frame 1, with frame 0 before it for the motion.
void FeaturesOfFrame1(const Fixture& f, ImageFeatures* features) {
  FeatureExtractor fx(f.config.features);
  fx.Compute(f.frames[0], features, nullptr);
  fx.Compute(f.frames[1], features, nullptr);
}

// 500 particles as one filter step would draw them around frame 1's pose.
std::vector<Pose> ParticlePoses(const Fixture& f) {
  std::vector<Pose> poses(500);
  Stream rng(StreamKey(1, 2));
  for (Pose& p : poses) {
    for (int d = 0; d < kNumDofs; ++d) {
      p[d] = testing::TestMotion(1)[d] +
             f.config.filter.process_noise[d] * rng.Normal();
    }
    p = f.model.Clamp(p);
  }
  return poses;
}

void RunParticleCost(benchmark::State& state,
                     const LikelihoodOptions& options) {
  const Fixture& f = Get();
  ImageFeatures features;
  FeaturesOfFrame1(f, &features);
  Likelihood lik(f.model, f.camera, options, 1);
  SetReferences(f, features, &lik);
  lik.SetFrame(&features, f.model.rest_pose);
  const std::vector<Pose> poses = ParticlePoses(f);
  std::size_t i = 0;
  std::array<double, 2> arm;
  double shared;
  for (auto _ : state) {
    lik.CostParts(poses[i++ % poses.size()], 0, &shared, &arm);
    benchmark::DoNotOptimize(shared);
  }
}

void BM_ParticleCost(benchmark::State& state) {
  RunParticleCost(state, Get().config.likelihood);
}
BENCHMARK(BM_ParticleCost);

// The same with the paper's outline (no cap arcs), for comparison: the
// tracker needs the arcs (docs/tracker.md).
void BM_ParticleCost_NoCapArcs(benchmark::State& state) {
  LikelihoodOptions options = Get().config.likelihood;
  options.projection.cap_arcs = false;
  RunParticleCost(state, options);
}
BENCHMARK(BM_ParticleCost_NoCapArcs);

// The same without hidden-line removal (every outline piece sampled), for
// how much of the particle's time the rest of it takes.
void BM_ParticleCost_NoHiddenLines(benchmark::State& state) {
  LikelihoodOptions options = Get().config.likelihood;
  options.projection.hidden_lines = false;
  RunParticleCost(state, options);
}
BENCHMARK(BM_ParticleCost_NoHiddenLines);

// The particle's stages, cumulative, on the poses of BM_ParticleCost: 0 =
// forward kinematics; 1 = + projection of the outline; 2 = + hidden lines
// (the parts the contour term samples); 3 = + the contour term of both arms;
// 4 = forward kinematics + the colour term of both hands. The differences
// give each stage's share.
void BM_ParticleStages(benchmark::State& state) {
  const Fixture& f = Get();
  const int stage = static_cast<int>(state.range(0));
  ImageFeatures features;
  FeaturesOfFrame1(f, &features);
  const LikelihoodOptions& lo = f.config.likelihood;
  ProjectionOptions projection = lo.projection;
  projection.hidden_lines = stage >= 2;
  ModelProjector projector(f.model, projection);
  std::array<std::array<bool, kNumParts>, 2> arm_parts{};
  unsigned sampled = 0;
  for (Side s : kSides) {
    for (PartId p : {UpperArm(s), Forearm(s), Hand(s)}) {
      arm_parts[static_cast<int>(s)][Index(p)] = true;
      sampled |= 1u << Index(p);
    }
  }
  const std::array<ColourHistogram, 2> references = HandReferences(f, features);
  const std::vector<Pose> poses = ParticlePoses(f);
  Kinematics kin;
  ProjectedModel out;
  out.with_outline = false;
  std::size_t i = 0;
  double sink = 0.0;
  for (auto _ : state) {
    ForwardKinematics(f.model, poses[i++ % poses.size()], &kin);
    if (stage == 4) {
      for (Side s : kSides) {
        sink += ColourCost(
            f.model, kin, f.camera, features.bins, features.colour_bins, s,
            references[static_cast<int>(s)], lo.colour, features.colour_soft);
      }
    } else if (stage >= 1) {
      projector.Project(kin, f.camera, &out, sampled);
      if (stage == 3) {
        for (const auto& parts : arm_parts) {
          sink += EdgeCost(out, features, parts, lo.edges).cost;
        }
      }
      sink += static_cast<double>(out.visible.size());
    }
    benchmark::DoNotOptimize(sink);
    benchmark::DoNotOptimize(kin);
  }
}
BENCHMARK(BM_ParticleStages)->DenseRange(0, 4);

void BM_Features(benchmark::State& state) {
  const Fixture& f = Get();
  ThreadPool pool(static_cast<int>(state.range(0)));
  FeatureOptions options = f.config.features;
  options.colour_edges = state.range(1) != 0;
  FeatureExtractor fx(options);
  ImageFeatures features;
  std::size_t k = 0;
  for (auto _ : state) {
    fx.Compute(f.frames[k++ % f.frames.size()], &features, &pool);
    benchmark::DoNotOptimize(features.dt.data);
  }
}
BENCHMARK(BM_Features)->ArgsProduct({{1, 2}, {0, 1}})->UseRealTime();

void BM_ChamferDt(benchmark::State& state) {
  const Fixture& f = Get();
  const bool orient = state.range(0) != 0;
  const ChamferIsa isa =
      state.range(1) != 0 ? ChamferIsa::kAvx2 : ChamferIsa::kBaseline;
  if (!ChamferIsaAvailable(isa)) {
    state.SkipWithError("instruction set not available");
    return;
  }
  FeatureExtractor fx(f.config.features);
  ImageFeatures features;
  fx.Compute(f.frames[0], &features, nullptr);
  const int w = features.width, h = features.height;
  cv::Mat dt(h, w, CV_32F), orientation(h, w, CV_8U);
  ChamferBuffers buffers;
  const ChamferMask mask = ChamferMaskOf(5);
  for (auto _ : state) {
    ChamferDt(features.edges, 0, w, h, mask, f.config.features.dt_truncate_px,
              {0, h}, orient ? &features.grey : nullptr, &dt,
              orient ? &orientation : nullptr, &buffers, isa);
    benchmark::DoNotOptimize(dt.data);
  }
}
BENCHMARK(BM_ChamferDt)->ArgsProduct({{0, 1}, {0, 1}});

// The hand-colour proposals of one frame (score maps, peaks, inverse
// kinematics) from an estimate 0.4 rad off on every DOF, one core.
void BM_HandProposals(benchmark::State& state) {
  const Fixture& f = Get();
  FeatureExtractor fx(f.config.features);
  ImageFeatures features;
  fx.Compute(f.frames[0], &features, nullptr);
  HandProposer proposer(f.model, f.camera, f.config.proposals);
  SetReferences(f, features, &proposer);
  fx.Compute(f.frames[1], &features, nullptr);
  Pose from = testing::TestMotion(1);
  from.array() -= 0.4;
  from = f.model.Clamp(from);
  std::vector<Pose> poses;
  std::vector<Side> sides;
  for (auto _ : state) {
    proposer.Propose(features.bins, features.colour_bins, features.colour_soft,
                     from, &poses, &sides);
    benchmark::DoNotOptimize(poses.data());
  }
  state.counters["poses"] = static_cast<double>(poses.size());
}
BENCHMARK(BM_HandProposals)->Unit(benchmark::kMillisecond);

void BM_FilterStep(benchmark::State& state) {
  const Fixture& f = Get();
  const int threads = static_cast<int>(state.range(0));
  ThreadPool pool(threads);
  ImageFeatures features;
  FeaturesOfFrame1(f, &features);
  Likelihood lik(f.model, f.camera, f.config.likelihood, threads);
  SetReferences(f, features, &lik);
  lik.SetFrame(&features, f.model.rest_pose);
  ParticleFilterOptions options = f.config.filter;
  if (state.range(1) == 0) options.search_rounds = 0;
  ParticleFilter filter(f.model, options, &pool);
  filter.Initialise(testing::TestMotion(1));
  int k = 1;
  for (auto _ : state) {
    filter.Step(k++, &lik);
  }
}
BENCHMARK(BM_FilterStep)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

void BM_Frame(benchmark::State& state) {
  const Fixture& f = Get();
  const int threads = static_cast<int>(state.range(0));
  ThreadPool pool(threads);
  FeatureExtractor fx(f.config.features);
  ImageFeatures features;
  Likelihood lik(f.model, f.camera, f.config.likelihood, threads);
  fx.Compute(f.frames[0], &features, &pool);
  SetReferences(f, features, &lik);
  ParticleFilter filter(f.model, f.config.filter, &pool);
  filter.Initialise(testing::TestMotion(0));
  HandProposer proposer(f.model, f.camera, f.config.proposals);
  SetReferences(f, features, &proposer);
  std::vector<Pose> poses;
  std::vector<Side> sides;
  // As Track runs: each frame's edges during the previous frame's weighting.
  ImageFeatures ahead;
  fx.ComputeEdges(f.frames[1], &ahead, &pool);
  int k = 1;
  for (auto _ : state) {
    std::swap(features, ahead);
    fx.ComputeDistances(&features, &pool);
    lik.SetFrame(&features, f.model.rest_pose);
    const Pose from = filter.estimate();
    const std::function<void()> next = [&] {
      fx.ComputeEdges(f.frames[(k + 1) % f.frames.size()], &ahead, nullptr);
      proposer.Propose(features.bins, features.colour_bins,
                       features.colour_soft, from, &poses, &sides);
    };
    filter.SetSearchProposalsFrom(&poses, &sides);
    filter.Step(k++, &lik, true, &next);
  }
  state.counters["fps"] = benchmark::Counter(
      static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Frame)->Arg(1)->Arg(2)->UseRealTime()->Unit(
    benchmark::kMillisecond);

}  // namespace
}  // namespace qmocap::pf

int main(int argc, char** argv) {
  // As qmocap-track runs: the tracker's own workers do the parallel work,
  // OpenCV runs on the calling thread.
  cv::setNumThreads(1);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
