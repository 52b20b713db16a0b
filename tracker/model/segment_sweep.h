// Strict intersections among 2D line segments (section III-B).
//
// A strict intersection of two segments is a single crossing point interior to
// both: touching at an endpoint, an endpoint lying on the other segment, and
// collinear overlaps are not strict. Both finders below evaluate the same
// floating-point predicate (StrictIntersect) on the same ordered pairs, so they
// return bit-identical results; the brute force one is the reference for
// tests, the sweep the one to use when the segments are many.
#ifndef QMOCAP_TRACKER_MODEL_SEGMENT_SWEEP_H_
#define QMOCAP_TRACKER_MODEL_SEGMENT_SWEEP_H_

#include <Eigen/Core>
#include <span>
#include <vector>

namespace qmocap {

struct Segment2 {
  Eigen::Vector2d a;
  Eigen::Vector2d b;
};

// Segments i < j cross at a_i + ti (b_i - a_i) = a_j + tj (b_j - a_j),
// 0 < ti, tj < 1.
struct StrictIntersection {
  int i = -1;
  int j = -1;
  double ti = 0.0;
  double tj = 0.0;
  friend bool operator==(const StrictIntersection&,
                         const StrictIntersection&) = default;
};

// Whether [a, b] and [c, d] cross strictly; fills the parameters along each.
bool StrictIntersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                     const Eigen::Vector2d& c, const Eigen::Vector2d& d,
                     double* t_ab, double* t_cd);

// All strict intersections, sorted by (i, j). When `groups` is not empty (one
// entry per segment), pairs within the same group are skipped.
void FindStrictIntersectionsBruteForce(std::span<const Segment2> segments,
                                       std::span<const int> groups,
                                       std::vector<StrictIntersection>* out);

// The same by a plane sweep: a vertical line sweeps the segments in order of
// their left ends and keeps the active set of those whose x-extent it crosses;
// each segment entering the sweep is tested against the active set only (after
// a y-extent check). Cost O(n log n + p), p the number of pairs whose
// x-extents overlap. Reuses its scratch: no allocation once warmed up.
class SegmentSweep {
 public:
  void Find(std::span<const Segment2> segments, std::span<const int> groups,
            std::vector<StrictIntersection>* out);

 private:
  struct Entry {
    double x_min, x_max, y_min, y_max;
    int index;
  };
  std::vector<Entry> entries_;
  std::vector<Entry> active_;
};

}  // namespace qmocap

#endif  // QMOCAP_TRACKER_MODEL_SEGMENT_SWEEP_H_
