// Cost of the analytic projection and hidden-line removal of the full model
// (torso, head, two arms of three parts) for one pose, the inner loop of the
// tracker's particle weighting. Run with --benchmark_repetitions=10
// --benchmark_report_aggregates_only=true for medians.
#include <benchmark/benchmark.h>

#include <numbers>
#include <random>
#include <vector>

#include "tracker/model/camera.h"
#include "tracker/model/kinematics.h"
#include "tracker/model/model.h"
#include "tracker/model/projection.h"
#include "tracker/model/segment_sweep.h"

namespace qmocap {
namespace {

// A fixed set of plausible poses (arms raised, crossed in front, bent).
std::vector<Kinematics> Poses(const Model& model, int count) {
  std::mt19937_64 rng(1);
  std::vector<Kinematics> out;
  for (int i = 0; i < count; ++i) {
    Pose pose;
    for (int d = 0; d < kNumDofs; ++d) {
      std::uniform_real_distribution<double> u(model.limits[d].min,
                                               model.limits[d].max);
      pose[d] = u(rng);
    }
    out.push_back(ForwardKinematics(model, pose));
  }
  return out;
}

// The tracker's workload: a cloud of particles around one pose (both arms
// raised and bent in front of the body), 3 deg of noise per DOF.
std::vector<Kinematics> Cloud(const Model& model, int count) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> noise(0.0, 3.0 * std::numbers::pi / 180.0);
  const Pose centre =
      (Pose() << 0.6, 0.3, 0.1, 0.9, 0.4, 0.5, -0.1, 1.1).finished();
  std::vector<Kinematics> out;
  for (int i = 0; i < count; ++i) {
    Pose pose = centre;
    for (int d = 0; d < kNumDofs; ++d) pose[d] += noise(rng);
    out.push_back(ForwardKinematics(model, model.Clamp(pose)));
  }
  return out;
}

void RunProject(benchmark::State& state, ProjectionOptions options,
                bool cloud = false) {
  const Model model;
  const Camera camera = Camera::Default();
  const std::vector<Kinematics> poses =
      cloud ? Cloud(model, 500) : Poses(model, 64);
  // Like the tracker, the cloud asks for the arms' visible pieces only.
  unsigned parts = HiddenLineRemover::kAllParts;
  if (cloud) {
    parts &= ~((1u << Index(PartId::kTorso)) | (1u << Index(PartId::kHead)));
  }
  ModelProjector projector(model, options);
  ProjectedModel out;
  for (const Kinematics& k : poses) projector.Project(k, camera, &out, parts);
  std::size_t i = 0;
  double segments = 0.0;
  double visible = 0.0;
  double crossings = 0.0;
  for (auto _ : state) {
    projector.Project(poses[i], camera, &out, parts);
    segments += static_cast<double>(out.outline.size());
    visible += static_cast<double>(out.visible.size());
    crossings += static_cast<double>(projector.last_intersections().size());
    benchmark::DoNotOptimize(out.visible.data());
    i = (i + 1) % poses.size();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["outline_segments"] = segments / n;
  state.counters["visible_segments"] = visible / n;
  state.counters["crossings"] = crossings / n;
}

void BM_ProjectFullModel(benchmark::State& state) {
  RunProject(state, ProjectionOptions{});
}
BENCHMARK(BM_ProjectFullModel);

// Poses near each other, as in one frame of the tracker: the branches of the
// hidden-line tests are far more predictable than over random poses.
void BM_ProjectFullModel_Cloud(benchmark::State& state) {
  RunProject(state, ProjectionOptions{}, /*cloud=*/true);
}
BENCHMARK(BM_ProjectFullModel_Cloud);

void BM_ProjectFullModel_Sweep(benchmark::State& state) {
  ProjectionOptions o;
  o.intersections = IntersectionMethod::kSweep;
  RunProject(state, o);
}
BENCHMARK(BM_ProjectFullModel_Sweep);

void BM_ProjectFullModel_BruteForce(benchmark::State& state) {
  ProjectionOptions o;
  o.intersections = IntersectionMethod::kBruteForce;
  RunProject(state, o);
}
BENCHMARK(BM_ProjectFullModel_BruteForce);

void BM_ProjectFullModel_NoHiddenLines(benchmark::State& state) {
  ProjectionOptions o;
  o.hidden_lines = false;
  RunProject(state, o);
}
BENCHMARK(BM_ProjectFullModel_NoHiddenLines);

// The paper's outline: the two contour generators of each cone (and the
// head's ellipse), without the cap arcs the tracker samples.
void BM_ProjectFullModel_NoCapArcs(benchmark::State& state) {
  ProjectionOptions o;
  o.cap_arcs = false;
  RunProject(state, o);
}
BENCHMARK(BM_ProjectFullModel_NoCapArcs);

void BM_ProjectFullModel_EllipseSegments(benchmark::State& state) {
  ProjectionOptions o;
  o.ellipse_segments = static_cast<int>(state.range(0));
  RunProject(state, o);
}
BENCHMARK(BM_ProjectFullModel_EllipseSegments)
    ->Arg(8)
    ->Arg(12)
    ->Arg(16)
    ->Arg(48);

void BM_ForwardKinematics(benchmark::State& state) {
  const Model model;
  Kinematics k;
  Pose pose = Pose::Constant(0.3);
  for (auto _ : state) {
    ForwardKinematics(model, pose, &k);
    benchmark::DoNotOptimize(k.world_from_part[4].matrix().data());
    pose[3] += 1e-9;
  }
}
BENCHMARK(BM_ForwardKinematics);

std::vector<Segment2> RandomSegments(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 640.0);
  std::normal_distribution<double> len(0.0, 30.0);
  std::vector<Segment2> out;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d a(u(rng), u(rng) * 0.75);
    out.push_back({a, a + Eigen::Vector2d(len(rng), len(rng))});
  }
  return out;
}

void BM_StrictIntersectionsBruteForce(benchmark::State& state) {
  std::mt19937_64 rng(5);
  const auto segs = RandomSegments(static_cast<int>(state.range(0)), rng);
  std::vector<StrictIntersection> out;
  for (auto _ : state) {
    FindStrictIntersectionsBruteForce(segs, {}, &out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_StrictIntersectionsBruteForce)->Arg(100)->Arg(200)->Arg(1000);

void BM_StrictIntersectionsSweep(benchmark::State& state) {
  std::mt19937_64 rng(5);
  const auto segs = RandomSegments(static_cast<int>(state.range(0)), rng);
  std::vector<StrictIntersection> out;
  SegmentSweep sweep;
  for (auto _ : state) {
    sweep.Find(segs, {}, &out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_StrictIntersectionsSweep)->Arg(100)->Arg(200)->Arg(1000);

}  // namespace
}  // namespace qmocap

BENCHMARK_MAIN();
