#include "tracker/model/segment_sweep.h"

#include <algorithm>

namespace qmocap {
namespace {

double Cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  return u.x() * v.y() - u.y() * v.x();
}

// Without short circuits: one branch on the result instead of four.
bool OppositeSigns(double p, double q) {
  return ((p > 0.0) & (q < 0.0)) | ((p < 0.0) & (q > 0.0));
}

void TestPair(std::span<const Segment2> segments, int i, int j,
              std::vector<StrictIntersection>* out) {
  if (i > j) std::swap(i, j);
  double ti = 0.0;
  double tj = 0.0;
  if (StrictIntersect(segments[i].a, segments[i].b, segments[j].a,
                      segments[j].b, &ti, &tj)) {
    out->push_back({i, j, ti, tj});
  }
}

}  // namespace

bool StrictIntersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                     const Eigen::Vector2d& c, const Eigen::Vector2d& d,
                     double* t_ab, double* t_cd) {
  const Eigen::Vector2d ab = b - a;
  const Eigen::Vector2d cd = d - c;
  const double o1 = Cross(ab, c - a);
  const double o2 = Cross(ab, d - a);
  if (!OppositeSigns(o1, o2)) return false;
  const double o3 = Cross(cd, a - c);
  const double o4 = Cross(cd, b - c);
  if (!OppositeSigns(o3, o4)) return false;
  *t_ab = o3 / (o3 - o4);
  *t_cd = o1 / (o1 - o2);
  return true;
}

void FindStrictIntersectionsBruteForce(std::span<const Segment2> segments,
                                       std::span<const int> groups,
                                       std::vector<StrictIntersection>* out) {
  out->clear();
  const int n = static_cast<int>(segments.size());
  const bool use_groups = !groups.empty();
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (use_groups && groups[i] == groups[j]) continue;
      TestPair(segments, i, j, out);
    }
  }
}

void SegmentSweep::Find(std::span<const Segment2> segments,
                        std::span<const int> groups,
                        std::vector<StrictIntersection>* out) {
  out->clear();
  const int n = static_cast<int>(segments.size());
  const bool use_groups = !groups.empty();
  entries_.clear();
  for (int i = 0; i < n; ++i) {
    const Segment2& s = segments[i];
    entries_.push_back({std::min(s.a.x(), s.b.x()), std::max(s.a.x(), s.b.x()),
                        std::min(s.a.y(), s.b.y()), std::max(s.a.y(), s.b.y()),
                        i});
  }
  std::sort(
      entries_.begin(), entries_.end(), [](const Entry& p, const Entry& q) {
        return p.x_min < q.x_min || (p.x_min == q.x_min && p.index < q.index);
      });
  active_.clear();
  for (const Entry& e : entries_) {
    // Retire the segments that end strictly left of the sweep line; those
    // ending exactly on it may still cross at their right endpoint's x (not
    // strictly, but the predicate decides, identically to the brute force).
    std::size_t kept = 0;
    for (std::size_t k = 0; k < active_.size(); ++k) {
      if (active_[k].x_max >= e.x_min) active_[kept++] = active_[k];
    }
    active_.resize(kept);
    for (const Entry& f : active_) {
      if (f.y_max < e.y_min || f.y_min > e.y_max) continue;
      if (use_groups && groups[f.index] == groups[e.index]) continue;
      TestPair(segments, f.index, e.index, out);
    }
    active_.push_back(e);
  }
  std::sort(out->begin(), out->end(),
            [](const StrictIntersection& p, const StrictIntersection& q) {
              return p.i < q.i || (p.i == q.i && p.j < q.j);
            });
}

}  // namespace qmocap
