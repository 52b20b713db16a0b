// Project() does no heap allocation once its scratch has grown: counted by
// replacing the global operator new in this test binary.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "test_scene.h"
#include "tracker/model/kinematics.h"
#include "tracker/model/projection.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace qmocap {
namespace {

TEST(ModelProjector, NoHeapAllocationOnceWarm) {
  const Model model;
  std::mt19937_64 rng(4);
  std::vector<Kinematics> kins;
  std::vector<Camera> cameras;
  for (int i = 0; i < 50; ++i) {
    kins.push_back(ForwardKinematics(model, test::RandomPose(model, rng)));
    cameras.push_back(i % 2 == 0 ? Camera::Default()
                                 : test::RandomCamera(rng, 1.0, 4.0));
  }
  for (const bool cap_arcs : {true, false}) {
    for (IntersectionMethod method :
         {IntersectionMethod::kPartPairs, IntersectionMethod::kSweep}) {
      SCOPED_TRACE(cap_arcs ? "cap arcs" : "the paper's outline");
      ProjectionOptions options;
      options.cap_arcs = cap_arcs;
      options.intersections = method;
      const long at_start = g_allocations.load();
      ModelProjector projector(model, options);
      ProjectedModel out;
      for (std::size_t i = 0; i < kins.size(); ++i) {
        projector.Project(kins[i], cameras[i], &out);
      }
      const long before = g_allocations.load();
      EXPECT_GT(before, at_start);  // the counter sees the warm-up growing
      std::size_t pieces = 0;
      for (std::size_t i = 0; i < kins.size(); ++i) {
        projector.Project(kins[i], cameras[i], &out);
        pieces += out.visible.size();
      }
      EXPECT_EQ(g_allocations.load() - before, 0);
      EXPECT_GT(pieces, 1000u);
    }
  }
}

}  // namespace
}  // namespace qmocap
