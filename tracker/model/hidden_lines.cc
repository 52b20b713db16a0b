#include "tracker/model/hidden_lines.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace qmocap {
namespace {

// Evaluates all four comparisons (no short circuit): the outcome is
// data-dependent, so one branch on the combined result mispredicts less than
// four.
bool BoxesOverlap(const Eigen::Vector4d& p, const Eigen::Vector4d& q) {
  return (p[0] <= q[2]) & (q[0] <= p[2]) & (p[1] <= q[3]) & (q[1] <= p[3]);
}

}  // namespace

PartSolid MakePartSolid(const TruncatedQuadric& q_in_part,
                        const PartShape& shape,
                        const Eigen::Isometry3d& camera_from_part,
                        double near_m) {
  PartSolid s;
  s.type = shape.type;
  s.length = shape.dims.length;
  s.part_from_camera = camera_from_part.inverse(Eigen::Isometry);
  // Q' = A^T Q A with A = part_from_camera = [R^T, u; 0, 1] (section II-A),
  // by blocks: Q = [D e; e^T q].
  const Eigen::Matrix3d& r = camera_from_part.linear();
  const Eigen::Vector3d u = s.part_from_camera.translation();
  const Eigen::Matrix3d d_block = q_in_part.Q.topLeftCorner<3, 3>();
  const Eigen::Vector3d e = q_in_part.Q.col(3).head<3>();
  const Eigen::Vector3d du_e = d_block * u + e;
  s.Q_in_camera.topLeftCorner<3, 3>() = r * d_block * r.transpose();
  const Eigen::Vector3d b = r * du_e;
  s.Q_in_camera.col(3).head<3>() = b;
  s.Q_in_camera.row(3).head<3>() = b.transpose();
  s.Q_in_camera(3, 3) = u.dot(d_block * u) + 2.0 * e.dot(u) + q_in_part.Q(3, 3);
  s.z_row << r.col(2), u.z();
  // An axis-aligned box (camera frame) around the part: the hull of the two
  // cap discs for a cone; the ellipsoid's extent along each axis.
  const PartDims& d = shape.dims;
  if (shape.type == ShapeType::kCone) {
    s.box_min.setConstant(std::numeric_limits<double>::infinity());
    s.box_max = -s.box_min;
    for (int cap = 0; cap < 2; ++cap) {
      const double radius = cap == 0 ? d.radius0 : d.radius1;
      const Eigen::Vector3d c =
          camera_from_part *
          Eigen::Vector3d(0.0, 0.0, cap == 0 ? 0.0 : d.length);
      const Eigen::Vector3d half =
          ((r.col(0) * radius).cwiseAbs2() +
           (r.col(1) * (radius * d.aspect)).cwiseAbs2())
              .cwiseSqrt();
      s.box_min = s.box_min.cwiseMin(c - half);
      s.box_max = s.box_max.cwiseMax(c + half);
    }
  } else {
    const Eigen::Vector3d c =
        camera_from_part * Eigen::Vector3d(0.0, 0.0, d.length / 2.0);
    const Eigen::Vector3d semi(d.radius0, d.radius0 * d.aspect, d.length / 2.0);
    Eigen::Vector3d half;
    for (int i = 0; i < 3; ++i)
      half[i] = r.row(i).cwiseProduct(semi.transpose()).norm();
    s.box_min = c - half;
    s.box_max = c + half;
  }
  s.z_min = s.box_min.z();
  s.z_max = s.box_max.z();
  s.present = s.z_max > near_m;
  s.fully_in_front = s.z_min >= near_m;
  return s;
}

bool RayHitsSolid(const PartSolid& solid, const Eigen::Vector3d& x_in_camera,
                  double t_min, double t_max) {
  if (!solid.present) return false;
  const Eigen::Matrix4d& q = solid.Q_in_camera;
  const Eigen::Vector3d& x = x_in_camera;
  double lo = t_min;
  double hi = t_max;
  if (solid.type == ShapeType::kCone) {
    // Between the cap planes: 0 <= z(t) <= length, z(t) = z0 + t dz.
    const double dz = solid.z_row.head<3>().dot(x);
    const double z0 = solid.z_row[3];
    if (dz == 0.0) {
      if (z0 < 0.0 || z0 > solid.length) return false;
    } else {
      double ta = -z0 / dz;
      double tb = (solid.length - z0) / dz;
      if (ta > tb) std::swap(ta, tb);
      lo = std::max(lo, ta);
      hi = std::min(hi, tb);
    }
  }
  if (!(lo < hi)) return false;
  // g(t) = (t x, 1)^T Q (t x, 1) = qa t^2 + 2 qb t + qc, negative inside.
  const double qa = x.dot(q.topLeftCorner<3, 3>() * x);
  const double qb = q.col(3).head<3>().dot(x);
  const double qc = q(3, 3);
  const auto g = [&](double t) { return (qa * t + 2.0 * qb) * t + qc; };
  if (g(lo) < 0.0 || g(hi) < 0.0) return true;
  if (qa > 0.0) {
    const double t_star = -qb / qa;
    if (t_star > lo && t_star < hi && g(t_star) < 0.0) return true;
  }
  return false;
}

int ChordCrossings(const PartSolid& solid, const Eigen::Vector3d& a,
                   const Eigen::Vector3d& b, double* u) {
  if (!solid.present) return 0;
  const bool cone = solid.type == ShapeType::kCone;
  const Eigen::Vector3d d = b - a;
  const double z0 = solid.z_row.head<3>().dot(a) + solid.z_row[3];
  const double dz = solid.z_row.head<3>().dot(d);
  if (cone) {
    // z(u) = z0 + u dz lies between z0 and z0 + dz (in floating point too:
    // rounding is monotone), so a chord wholly beyond one cap plane crosses
    // neither the lateral surface between the caps nor a cap disc.
    const double z1 = z0 + dz;
    if ((z0 < 0.0 && z1 < 0.0) || (z0 > solid.length && z1 > solid.length)) {
      return 0;
    }
  }
  const Eigen::Matrix4d& q = solid.Q_in_camera;
  const Eigen::Vector3d qa_d = q.topLeftCorner<3, 3>() * d;
  const Eigen::Vector3d bq = q.col(3).head<3>();
  // g(u) = c2 u^2 + 2 c1 u + c0 along the chord, negative inside.
  const double c2 = d.dot(qa_d);
  const double c1 = a.dot(qa_d) + bq.dot(d);
  const double c0 =
      a.dot(q.topLeftCorner<3, 3>() * a) + 2.0 * bq.dot(a) + q(3, 3);
  const auto in_slab = [&](double t) {
    const double z = z0 + t * dz;
    return !cone || (z >= 0.0 && z <= solid.length);
  };
  int count = 0;
  const auto add = [&](double t) {
    if (t > 0.0 && t < 1.0) u[count++] = t;
  };
  if (c2 != 0.0) {
    const double disc = c1 * c1 - c2 * c0;
    if (disc > 0.0) {
      const double root = std::sqrt(disc);
      // Stable roots of c2 u^2 + 2 c1 u + c0.
      const double qq = -(c1 + std::copysign(root, c1));
      const double r0 = qq / c2;
      const double r1 = qq != 0.0 ? c0 / qq : r0;
      if (in_slab(r0)) add(r0);
      if (in_slab(r1)) add(r1);
    }
  } else if (c1 != 0.0) {
    const double r = -c0 / (2.0 * c1);
    if (in_slab(r)) add(r);
  }
  if (cone && dz != 0.0) {
    for (const double z_cap : {0.0, solid.length}) {
      const double t = (z_cap - z0) / dz;
      if (t > 0.0 && t < 1.0 && (c2 * t + 2.0 * c1) * t + c0 < 0.0) add(t);
    }
  }
  return count;
}

int HiddenLineRemover::Near(int begin, int end, bool has_box,
                            const Eigen::Vector4d& box, std::vector<int>* out) {
  int count = 0;
  int* dst = out->data();
  for (int i = begin; i < end; ++i) {
    dst[count] = i;
    count += (!has_box || BoxesOverlap(piece_boxes_[i], box)) ? 1 : 0;
  }
  return count;
}

void HiddenLineRemover::FindPartPairs(std::span<const OutlinePiece> outline,
                                      unsigned output_parts) {
  hits_.clear();
  const std::size_t n = outline.size();
  if (near_p_.size() < n) {
    near_p_.resize(n);
    near_q_.resize(n);
    pair_j_.resize(n);
  }
  for (int p = 0; p < kNumParts; ++p) {
    if (part_begin_[p] == part_begin_[p + 1]) continue;
    for (int q = p + 1; q < kNumParts; ++q) {
      if (part_begin_[q] == part_begin_[q + 1]) continue;
      // Crossings only cut pieces of the parts that are output.
      if ((output_parts & ((1u << p) | (1u << q))) == 0) continue;
      if (has_box_[p] && has_box_[q] && !BoxesOverlap(boxes_[p], boxes_[q])) {
        continue;
      }
      // Only the pieces of each part that reach into the other's box.
      // The candidate lists are compacted without branching on the box
      // tests, whose outcomes do not follow a pattern the branch predictor
      // could learn.
      const int np = Near(part_begin_[p], part_begin_[p + 1], has_box_[q],
                          boxes_[q], &near_p_);
      if (np == 0) continue;
      const int nq = Near(part_begin_[q], part_begin_[q + 1], has_box_[p],
                          boxes_[p], &near_q_);
      for (int a = 0; a < np; ++a) {
        const int i = near_p_[a];
        const Eigen::Vector4d& bi = piece_boxes_[i];
        int count = 0;
        for (int b = 0; b < nq; ++b) {
          const int j = near_q_[b];
          pair_j_[count] = j;
          count += BoxesOverlap(bi, piece_boxes_[j]) ? 1 : 0;
        }
        for (int c = 0; c < count; ++c) {
          const int j = pair_j_[c];
          double ti = 0.0;
          double tj = 0.0;
          if (StrictIntersect(outline[i].a, outline[i].b, outline[j].a,
                              outline[j].b, &ti, &tj)) {
            hits_.push_back({i, j, ti, tj});
          }
        }
      }
    }
  }
}

void HiddenLineRemover::Run(std::span<const OutlinePiece> outline,
                            std::span<const PartSolid> solids, double near_m,
                            IntersectionMethod method,
                            std::vector<ContourSegment>* visible,
                            std::array<double, kNumParts>* visible_length_px,
                            std::vector<SubPiece>* sub_pieces,
                            unsigned output_parts) {
  const auto output = [&](int part) {
    return ((output_parts >> part) & 1u) != 0;
  };
  const int n = static_cast<int>(outline.size());
  // Per-part ranges (the outline is grouped by part, in id order) and image
  // boxes: of the pieces (for the crossings) and, with a margin for the arcs'
  // bulge beyond their chords, of the part's image (for the ray test; only
  // when the part lies in front of the near plane).
  bool grouped = true;
  part_begin_.fill(0);
  for (int i = 1; i < n; ++i) {
    if (outline[i].part < outline[i - 1].part) grouped = false;
  }
  for (int p = 0; p < kNumParts; ++p) {
    has_box_[p] = false;
    boxes_[p] = Eigen::Vector4d(1e300, 1e300, -1e300, -1e300);
  }
  piece_boxes_.resize(n);
  // Each run of pieces of one part grows a box in registers, merged into
  // its part's when the run ends (min and max are exact, so the order does
  // not matter).
  for (int i = 0; i < n;) {
    const int part = outline[i].part;
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    int j = i;
    for (; j < n && outline[j].part == part; ++j) {
      const OutlinePiece& s = outline[j];
      const Eigen::Vector4d pb(
          std::min(s.a.x(), s.b.x()), std::min(s.a.y(), s.b.y()),
          std::max(s.a.x(), s.b.x()), std::max(s.a.y(), s.b.y()));
      piece_boxes_[j] = pb;
      x0 = std::min(x0, pb[0]);
      y0 = std::min(y0, pb[1]);
      x1 = std::max(x1, pb[2]);
      y1 = std::max(y1, pb[3]);
    }
    part_begin_[part + 1] += j - i;
    Eigen::Vector4d& b = boxes_[part];
    b[0] = std::min(b[0], x0);
    b[1] = std::min(b[1], y0);
    b[2] = std::max(b[2], x1);
    b[3] = std::max(b[3], y1);
    i = j;
  }
  for (int p = 0; p < kNumParts; ++p) {
    part_begin_[p + 1] += part_begin_[p];
    if (part_begin_[p + 1] > part_begin_[p] && solids[p].fully_in_front) {
      has_box_[p] = true;
      const Eigen::Vector4d& b = boxes_[p];
      const double margin = 2.0 + 0.1 * std::max(b[2] - b[0], b[3] - b[1]);
      occlusion_boxes_[p] =
          b + Eigen::Vector4d(-margin, -margin, margin, margin);
    }
  }

  // The parts that may hide part p: present, overlapping p's box and not
  // wholly behind it.
  for (int p = 0; p < kNumParts; ++p) {
    occluders_[p] = 0;
    if (part_begin_[p + 1] == part_begin_[p] || !output(p)) continue;
    for (int q = 0; q < kNumParts; ++q) {
      if (q == p || !solids[q].present || solids[q].z_min >= solids[p].z_max) {
        continue;
      }
      if (has_box_[p] && has_box_[q] &&
          !BoxesOverlap(occlusion_boxes_[p], occlusion_boxes_[q])) {
        continue;
      }
      occluders_[p] |= 1u << q;
    }
  }
  touching_.fill(0);
  for (int p = 0; p < kNumParts; ++p) {
    if (!solids[p].present) continue;
    for (int q = p + 1; q < kNumParts; ++q) {
      if (!solids[q].present) continue;
      if ((solids[p].box_min.array() <= solids[q].box_max.array()).all() &&
          (solids[q].box_min.array() <= solids[p].box_max.array()).all()) {
        touching_[p] |= 1u << q;
        touching_[q] |= 1u << p;
      }
    }
  }

  if (method == IntersectionMethod::kPartPairs && grouped) {
    FindPartPairs(outline, output_parts);
  } else {
    segments_.clear();
    groups_.clear();
    for (const OutlinePiece& s : outline) {
      segments_.push_back({s.a, s.b});
      groups_.push_back(s.part);
    }
    if (method == IntersectionMethod::kSweep) {
      sweep_.Find(segments_, groups_, &hits_);
    } else {
      FindStrictIntersectionsBruteForce(segments_, groups_, &hits_);
    }
  }

  cuts_.clear();
  for (const StrictIntersection& h : hits_) {
    if (output(outline[h.i].part)) cuts_.emplace_back(h.i, h.ti);
    if (output(outline[h.j].part)) cuts_.emplace_back(h.j, h.tj);
  }
  // Where a chord pierces another part, mapped to the image parameter (the
  // inverse of the perspective-correct interpolation below).
  for (int i = 0; i < n; ++i) {
    const OutlinePiece& s = outline[i];
    if (!output(s.part)) continue;
    const unsigned candidates = touching_[s.part] & occluders_[s.part];
    if (candidates == 0) continue;
    const Eigen::Vector3d lo = s.a_in_camera.cwiseMin(s.b_in_camera);
    const Eigen::Vector3d hi = s.a_in_camera.cwiseMax(s.b_in_camera);
    for (unsigned bits = candidates; bits != 0; bits &= bits - 1) {
      const int q = std::countr_zero(bits);
      // A piercing point projects inside q's image.
      if (has_box_[q] && !BoxesOverlap(piece_boxes_[i], occlusion_boxes_[q])) {
        continue;
      }
      const PartSolid& solid = solids[q];
      if (!(lo.array() <= solid.box_max.array()).all() ||
          !(solid.box_min.array() <= hi.array()).all()) {
        continue;
      }
      double u[4];
      const int found = ChordCrossings(solid, s.a_in_camera, s.b_in_camera, u);
      const double za = s.a_in_camera.z();
      const double zb = s.b_in_camera.z();
      for (int k = 0; k < found; ++k) {
        const double denom = (1.0 - u[k]) * za + u[k] * zb;
        if (!(denom > 0.0)) continue;
        const double t = u[k] * zb / denom;
        if (t > 0.0 && t < 1.0) cuts_.emplace_back(i, t);
      }
    }
  }
  // Cuts grouped by piece (a counting sort) and ordered along each piece;
  // most pieces have none or one.
  cut_begin_.assign(n + 1, 0);
  for (const auto& [piece, t] : cuts_) ++cut_begin_[piece + 1];
  for (int i = 0; i < n; ++i) cut_begin_[i + 1] += cut_begin_[i];
  cut_t_.resize(cuts_.size());
  cut_fill_.assign(cut_begin_.begin(), cut_begin_.end() - 1);
  for (const auto& [piece, t] : cuts_) cut_t_[cut_fill_[piece]++] = t;
  for (int i = 0; i < n; ++i) {
    if (cut_begin_[i + 1] - cut_begin_[i] > 1) {
      std::sort(cut_t_.begin() + cut_begin_[i],
                cut_t_.begin() + cut_begin_[i + 1]);
    }
  }

  // Sub-pieces are gathered into runs (consecutive, continuing, no cut in
  // between); each run is tested once, at the midpoint of its longest
  // sub-piece, which keeps the test point away from the run's end cuts (where
  // the chords' crossing and the true one may differ by a fraction of a
  // pixel).
  run_.clear();
  const auto flush = [&]() {
    if (run_.empty()) return;
    std::size_t best = 0;
    double best_len2 = -1.0;
    // Most runs are a single sub-piece, which is its own probe.
    const std::size_t probes = run_.size() > 1 ? run_.size() : 0;
    for (std::size_t k = 0; k < probes; ++k) {
      const OutlinePiece& s = outline[run_[k].parent];
      const double len = run_[k].t1 - run_[k].t0;
      const double len2 = len * len * (s.b - s.a).squaredNorm();
      if (len2 > best_len2) {
        best_len2 = len2;
        best = k;
      }
    }
    const SubPiece& probe = run_[best];
    const OutlinePiece& s = outline[probe.parent];
    // The 3D point of the probe's midpoint pixel: depth is interpolated
    // perspective-correctly along the chord.
    const double tm = 0.5 * (probe.t0 + probe.t1);
    const double za = s.a_in_camera.z();
    const double zb = s.b_in_camera.z();
    const double denom = (1.0 - tm) * zb + tm * za;
    const double u = denom > 0.0 ? tm * za / denom : tm;
    const Eigen::Vector3d x =
        s.a_in_camera + u * (s.b_in_camera - s.a_in_camera);
    const Eigen::Vector2d m = s.a + tm * (s.b - s.a);
    const double t_near = near_m / x.z();
    bool hidden = false;
    for (unsigned bits = occluders_[s.part]; bits != 0 && !hidden;
         bits &= bits - 1) {
      const int p = std::countr_zero(bits);
      if (solids[p].z_min >= x.z()) continue;
      if (has_box_[p]) {
        const Eigen::Vector4d& bx = occlusion_boxes_[p];
        if (m.x() < bx[0] || m.x() > bx[2] || m.y() < bx[1] || m.y() > bx[3]) {
          continue;
        }
      }
      hidden = RayHitsSolid(solids[p], x, t_near, 1.0 - 1e-7);
    }
    for (SubPiece& sub : run_) {
      sub.visible = !hidden;
      if (sub_pieces != nullptr) sub_pieces->push_back(sub);
      if (hidden) continue;
      const OutlinePiece& piece = outline[sub.parent];
      const Eigen::Vector2d d = piece.b - piece.a;
      const Eigen::Vector2d a = piece.a + sub.t0 * d;
      const Eigen::Vector2d b = piece.a + sub.t1 * d;
      visible->push_back({a, b, piece.part});
      (*visible_length_px)[piece.part] += (b - a).norm();
    }
    run_.clear();
  };

  for (int i = 0; i < n; ++i) {
    const OutlinePiece& s = outline[i];
    if (!(s.continues && i > 0 && outline[i - 1].part == s.part)) flush();
    if (!output(s.part)) continue;  // no cuts were kept for it
    double t0 = 0.0;
    int next_cut = cut_begin_[i];
    const int last_cut = cut_begin_[i + 1];
    while (true) {
      double t1 = 1.0;
      if (next_cut < last_cut) t1 = cut_t_[next_cut++];
      if (t0 > 0.0) flush();  // a cut ends the run
      if (t1 > t0) run_.push_back({i, t0, t1, true});
      t0 = t1;
      if (t1 >= 1.0) break;
    }
  }
  flush();
}

}  // namespace qmocap
