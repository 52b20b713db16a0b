// Strict segment intersections: the plane sweep against the brute force
// reference, and the strictness rules on hand-made cases.
#include "tracker/model/segment_sweep.h"

#include <gtest/gtest.h>

#include <random>

namespace qmocap {
namespace {

Segment2 S(double ax, double ay, double bx, double by) {
  return {Eigen::Vector2d(ax, ay), Eigen::Vector2d(bx, by)};
}

std::vector<StrictIntersection> Brute(const std::vector<Segment2>& s,
                                      const std::vector<int>& groups = {}) {
  std::vector<StrictIntersection> out;
  FindStrictIntersectionsBruteForce(s, groups, &out);
  return out;
}

std::vector<StrictIntersection> Sweep(const std::vector<Segment2>& s,
                                      const std::vector<int>& groups = {}) {
  std::vector<StrictIntersection> out;
  SegmentSweep sweep;
  sweep.Find(s, groups, &out);
  return out;
}

TEST(StrictIntersect, CrossingIsStrict) {
  double t = 0.0, u = 0.0;
  EXPECT_TRUE(StrictIntersect({0, 0}, {2, 2}, {0, 2}, {2, 0}, &t, &u));
  EXPECT_DOUBLE_EQ(t, 0.5);
  EXPECT_DOUBLE_EQ(u, 0.5);
}

TEST(StrictIntersect, TouchingCollinearAndTJunctionsAreNot) {
  double t = 0.0, u = 0.0;
  // Shared endpoint.
  EXPECT_FALSE(StrictIntersect({0, 0}, {1, 1}, {1, 1}, {2, 0}, &t, &u));
  // An endpoint on the other's interior (T junction).
  EXPECT_FALSE(StrictIntersect({0, 0}, {2, 0}, {1, 0}, {1, 1}, &t, &u));
  // Collinear overlap.
  EXPECT_FALSE(StrictIntersect({0, 0}, {2, 0}, {1, 0}, {3, 0}, &t, &u));
  // Parallel.
  EXPECT_FALSE(StrictIntersect({0, 0}, {2, 0}, {0, 1}, {2, 1}, &t, &u));
  // Disjoint.
  EXPECT_FALSE(StrictIntersect({0, 0}, {1, 0}, {2, -1}, {2, 1}, &t, &u));
  // Vertical crossing horizontal.
  EXPECT_TRUE(StrictIntersect({1, -1}, {1, 1}, {0, 0}, {2, 0}, &t, &u));
}

TEST(SegmentSweep, GridOfLines) {
  // 5 horizontal and 5 vertical segments crossing in 25 points.
  std::vector<Segment2> s;
  for (int i = 0; i < 5; ++i) s.push_back(S(-1, i, 5, i));
  for (int i = 0; i < 5; ++i) s.push_back(S(i, -1, i, 5));
  EXPECT_EQ(Brute(s).size(), 25u);
  EXPECT_EQ(Sweep(s), Brute(s));
}

TEST(SegmentSweep, GroupsSkipPairsOfTheSamePart) {
  const std::vector<Segment2> s = {S(0, 0, 2, 2), S(0, 2, 2, 0),
                                   S(1, -1, 1, 3)};
  EXPECT_EQ(Brute(s).size(), 3u);
  EXPECT_EQ(Brute(s, {0, 0, 1}).size(), 2u);
  EXPECT_EQ(Sweep(s, {0, 0, 1}), Brute(s, {0, 0, 1}));
}

// Random sets on a coarse integer grid, so that collinear, touching,
// overlapping, vertical, zero-length and repeated segments are frequent.
TEST(SegmentSweep, MatchesBruteForceOnDegenerateRandomSets) {
  std::mt19937_64 rng(17);
  std::uniform_int_distribution<int> coord(0, 6);
  std::uniform_int_distribution<int> count(0, 60);
  std::size_t total = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<Segment2> s;
    std::vector<int> groups;
    const int n = count(rng);
    for (int i = 0; i < n; ++i) {
      s.push_back(S(coord(rng), coord(rng), coord(rng), coord(rng)));
      if (i % 5 == 0 && i > 0) s.push_back(s[i - 1]);  // a repeated segment
      if (i % 7 == 0) s.push_back(S(3, coord(rng), 3, coord(rng)));  // vertical
    }
    for (std::size_t i = 0; i < s.size(); ++i) {
      groups.push_back(static_cast<int>(i % 3));
    }
    const auto brute = Brute(s);
    total += brute.size();
    ASSERT_EQ(Sweep(s), brute) << "trial " << trial;
    ASSERT_EQ(Sweep(s, groups), Brute(s, groups)) << "trial " << trial;
  }
  EXPECT_GT(total, 1000u);
}

TEST(SegmentSweep, MatchesBruteForceOnRandomRealSets) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(0.0, 640.0);
  std::normal_distribution<double> len(0.0, 60.0);
  SegmentSweep sweep;  // reused: no state leaks between calls
  std::vector<StrictIntersection> out;
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<Segment2> s;
    for (int i = 0; i < 150; ++i) {
      const Eigen::Vector2d a(u(rng), u(rng));
      s.push_back({a, a + Eigen::Vector2d(len(rng), len(rng))});
    }
    sweep.Find(s, {}, &out);
    ASSERT_EQ(out, Brute(s)) << "trial " << trial;
  }
}

}  // namespace
}  // namespace qmocap
