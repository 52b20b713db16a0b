#include "tracker/model/projection.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "tracker/model/error.h"
#include "tracker/model/internal/conic.h"

namespace qmocap {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Pixel of a camera-frame point in front of the camera.
Eigen::Vector2d Project(const Eigen::Matrix3d& k, const Eigen::Vector3d& x) {
  const double inv_z = 1.0 / x.z();
  return Eigen::Vector2d((k(0, 0) * x.x() + k(0, 1) * x.y()) * inv_z + k(0, 2),
                         k(1, 1) * x.y() * inv_z + k(1, 2));
}

// Clips the 3D chord [a, b] (camera frame) to depth >= near_m, projects it and
// appends it.
void AddPiece(Eigen::Vector3d a, Eigen::Vector3d b, const Eigen::Matrix3d& k,
              double near_m, int part, std::vector<OutlinePiece>* pieces) {
  if (!(a.z() >= near_m) && !(b.z() >= near_m)) return;
  if (a.z() < near_m) {
    a += (near_m - a.z()) / (b.z() - a.z()) * (b - a);
    a.z() = near_m;
  } else if (b.z() < near_m) {
    b += (near_m - b.z()) / (a.z() - b.z()) * (a - b);
    b.z() = near_m;
  }
  const Eigen::Vector2d pa = Project(k, a);
  const Eigen::Vector2d pb = Project(k, b);
  if (!pa.allFinite() || !pb.allFinite() || pa == pb) return;
  pieces->push_back({pa, pb, a, b, part});
}

// A planar ellipse in the camera frame, X(theta) = c + cos(theta) u +
// sin(theta) v: a cap's rim or an ellipsoid's contour generator.
struct Ellipse3 {
  Eigen::Vector3d c, u, v;
  Eigen::Vector3d At(double theta) const {
    return c + std::cos(theta) * u + std::sin(theta) * v;
  }
};

// Pieces for an arc of `sweep` radians: ellipse_segments per full turn, or
// fewer where the chords stay within max_chord_error_px of the curve (judged
// on the image radius f r / depth), but at least 6 per full turn.
int ArcPieces(const Ellipse3& e, double sweep, const Eigen::Matrix3d& k,
              const ProjectionOptions& options) {
  const double turns = sweep / kTwoPi;
  const int max_count = std::max(
      1, static_cast<int>(std::ceil(options.ellipse_segments * turns - 1e-9)));
  if (!(options.max_chord_error_px > 0.0)) return max_count;
  const double radius_m =
      std::sqrt(std::max(e.u.squaredNorm(), e.v.squaredNorm()));
  const double depth = e.c.z() - radius_m;
  if (!(depth > options.near_m)) return max_count;
  const double radius_px = std::max(k(0, 0), k(1, 1)) * radius_m / depth;
  const int min_count =
      std::max(1, static_cast<int>(std::ceil(6.0 * turns - 1e-9)));
  if (!(radius_px > options.max_chord_error_px)) {
    return std::min(min_count, max_count);
  }
  // 2 acos(1 - e / r) >= sqrt(8 e / r): the chord error stays below e.
  const double step = std::sqrt(8.0 * options.max_chord_error_px / radius_px);
  const int count = static_cast<int>(std::ceil(sweep / step - 1e-9));
  return std::clamp(count, std::min(min_count, max_count), max_count);
}

// Appends the arc that starts at angle theta0 (given as cos, sin) and runs
// over `sweep`, whose end points are given exactly (so that it closes on the
// generator segments).
void EmitArc(const Ellipse3& e, const Eigen::Vector2d& start_dir, double sweep,
             const Eigen::Vector3d& start_in_camera,
             const Eigen::Vector3d& end_in_camera, const Eigen::Matrix3d& k,
             const ProjectionOptions& options, int part,
             std::vector<OutlinePiece>* pieces) {
  const int count = ArcPieces(e, sweep, k, options);
  const double step = sweep / count;
  const double cos_step = std::cos(step);
  const double sin_step = std::sin(step);
  double cs = start_dir.x();
  double sn = start_dir.y();
  // Wholly in front of the near plane (the usual case): project every vertex
  // once. Otherwise clip piece by piece.
  const double reach = std::sqrt(e.u.z() * e.u.z() + e.v.z() * e.v.z());
  const bool in_front = e.c.z() - reach >= options.near_m &&
                        start_in_camera.z() >= options.near_m &&
                        end_in_camera.z() >= options.near_m;
  Eigen::Vector3d prev = start_in_camera;
  bool chained = false;
  Eigen::Vector2d prev_px =
      in_front ? Project(k, prev) : Eigen::Vector2d::Zero();
  bool prev_finite = prev_px.allFinite();
  for (int i = 1; i <= count; ++i) {
    const double next_cs = cs * cos_step - sn * sin_step;
    sn = sn * cos_step + cs * sin_step;
    cs = next_cs;
    const Eigen::Vector3d next =
        i == count ? end_in_camera : Eigen::Vector3d(e.c + cs * e.u + sn * e.v);
    if (in_front) {
      const Eigen::Vector2d next_px = Project(k, next);
      const bool next_finite = next_px.allFinite();
      if (next_px != prev_px && next_finite && prev_finite) {
        pieces->push_back({prev_px, next_px, prev, next, part, chained});
        chained = true;
      } else {
        chained = false;
      }
      prev_px = next_px;
      prev_finite = next_finite;
    } else {
      AddPiece(prev, next, k, options.near_m, part, pieces);
    }
    prev = next;
  }
}

struct ConeGeometry {
  double length, radius[2], aspect, slope;
};

// The two generator segments of the contour (eqs. 5, 6, 8, 10): gens[j][cap]
// is the camera-frame end of line j on cap 0 (z = 0) or cap 1 (z = length).
bool ContourGenerators(const ConeGeometry& g, const PartSolid& solid,
                       const Eigen::Isometry3d& camera_from_part,
                       std::array<std::array<Eigen::Vector3d, 2>, 2>* gens) {
  const Eigen::Matrix4d& q = solid.Q_in_camera;
  const Eigen::Matrix3d a = q.topLeftCorner<3, 3>();
  const Eigen::Vector3d b = q.col(3).head<3>();
  const double c = q(3, 3);
  // c is the quadric at the camera centre: <= 0 inside the infinite cone,
  // where no real tangent plane exists.
  if (!(c > 1e-14)) return false;
  // eq. (5)
  const Eigen::Matrix3d conic = b * b.transpose() - c * a;
  // The apex (0, 0, -r0, k) in the part frame, at infinity for a cylinder, is
  // the null vector of Q; its image is the conic's singular point.
  const Eigen::Vector3d p =
      camera_from_part.linear() * Eigen::Vector3d(0.0, 0.0, -g.radius[0]) +
      g.slope * camera_from_part.translation();
  Eigen::Vector3d lines[2], points[2];
  if (!internal::SplitDegenerateConic(conic, p, &lines[0], &lines[1],
                                      &points[0], &points[1])) {
    return false;
  }
  const Eigen::Vector3d p_unit = p.normalized();
  const Eigen::Isometry3d& part_from_camera = solid.part_from_camera;
  for (int j = 0; j < 2; ++j) {
    // Image points of line j: x = alpha p + beta x_j. Their 3D contour points
    // are [c x; -b^T x] (eq. 6/8, scaled by c), linear in (alpha, beta).
    Eigen::Matrix<double, 4, 2> gen;
    gen.topRows<3>() << c * p_unit, c * points[j];
    gen(3, 0) = -b.dot(p_unit);
    gen(3, 1) = -b.dot(points[j]);
    // eq. (10): the line meets the plane pair where w^T (G^T Pi G) w = 0. In
    // the camera frame Pi = z z^T - (L/2)(z e4^T + e4 z^T), z = solid.z_row.
    const Eigen::Vector2d gz = gen.transpose() * solid.z_row;
    const Eigen::Vector2d g4 = gen.row(3).transpose();
    const Eigen::Matrix2d n =
        gz * gz.transpose() -
        (0.5 * g.length) * (gz * g4.transpose() + g4 * gz.transpose());
    Eigen::Vector2d w[2];
    if (!internal::SolveBinaryQuadratic(n, &w[0], &w[1])) return false;
    Eigen::Vector3d ends[2];
    double z[2];
    for (int e = 0; e < 2; ++e) {
      const Eigen::Vector4d x = gen * w[e];
      if (!(std::abs(x[3]) > 1e-12 * x.head<3>().norm())) return false;
      ends[e] = x.head<3>() / x[3];
      if (!ends[e].allFinite()) return false;
      z[e] = solid.z_row.head<3>().dot(ends[e]) + solid.z_row[3];
    }
    // The root with the smaller part z is on cap 0.
    const int first = z[0] <= z[1] ? 0 : 1;
    (*gens)[j][0] = ends[first];
    (*gens)[j][1] = ends[1 - first];
    // Each end must lie on its cap plane and on the cone (a loose sanity check
    // against a numerically broken split).
    for (int cap = 0; cap < 2; ++cap) {
      const Eigen::Vector3d x = part_from_camera * (*gens)[j][cap];
      const double z_cap = cap == 0 ? 0.0 : g.length;
      const double r = g.radius[cap];
      if (!(std::abs(x.z() - z_cap) < 1e-6 + 1e-6 * g.length) ||
          !(std::abs(std::sqrt(x.x() * x.x() +
                               x.y() * x.y() / (g.aspect * g.aspect)) -
                     r) < 1e-6 + 1e-5 * r)) {
        return false;
      }
    }
  }
  return true;
}

// (cos, sin) of the rim angle of a camera-frame rim point.
Eigen::Vector2d RimDirection(const ConeGeometry& g,
                             const Eigen::Isometry3d& part_from_camera,
                             const Eigen::Vector3d& x_in_camera) {
  const Eigen::Vector3d x = part_from_camera * x_in_camera;
  const Eigen::Vector2d d(x.x(), x.y() / g.aspect);
  const double n = d.norm();
  return n > 0.0 ? Eigen::Vector2d(d / n) : Eigen::Vector2d(1.0, 0.0);
}

OutlineKind ProjectCone(const PartShape& shape, const PartSolid& solid,
                        const Eigen::Isometry3d& camera_from_part,
                        const Eigen::Matrix3d& k,
                        const ProjectionOptions& options, int part,
                        std::vector<OutlinePiece>* pieces, bool* closed_form) {
  const PartDims& d = shape.dims;
  const ConeGeometry g{d.length,
                       {d.radius0, d.radius1},
                       d.aspect,
                       (d.radius1 - d.radius0) / d.length};
  const Eigen::Isometry3d& part_from_camera = solid.part_from_camera;
  const Eigen::Vector3d o = part_from_camera.translation();  // camera centre
  std::array<Ellipse3, 2> rims;
  for (int cap = 0; cap < 2; ++cap) {
    rims[cap] = {
        camera_from_part * Eigen::Vector3d(0.0, 0.0, cap == 0 ? 0.0 : d.length),
        camera_from_part.linear().col(0) * g.radius[cap],
        camera_from_part.linear().col(1) * (g.radius[cap] * d.aspect)};
  }

  const std::size_t before = pieces->size();
  std::array<std::array<Eigen::Vector3d, 2>, 2> gens;
  bool lines = ContourGenerators(g, solid, camera_from_part, &gens);
  // Lateral facing at the rim angle theta: the outward normal there is
  // (cos, sin / aspect, -slope) and the viewing direction X - o, whose product
  // is f(theta) = r(o_z) - rho cos(theta - phi), the same on both caps; the
  // lateral surface faces away from the camera where f > 0.
  const double r_at_camera = d.radius0 + g.slope * o.z();
  const double rho =
      std::sqrt(o.x() * o.x() + o.y() * o.y() / (d.aspect * d.aspect));
  if (!lines && rho > std::abs(r_at_camera) && rho > 0.0) {
    // Fallback in closed form when the split failed numerically (the camera
    // almost on the cone): the generators are the rulings where f = 0.
    const double alpha = std::acos(std::clamp(r_at_camera / rho, -1.0, 1.0));
    const double phi = std::atan2(o.y() / d.aspect, o.x());
    for (int j = 0; j < 2; ++j) {
      const double theta = phi + (j == 0 ? alpha : -alpha);
      for (int cap = 0; cap < 2; ++cap) gens[j][cap] = rims[cap].At(theta);
    }
    lines = true;
    *closed_form = true;
  }
  const auto lateral_back = [&](const Eigen::Vector2d& dir) {
    return r_at_camera - (o.x() * dir.x() + o.y() / d.aspect * dir.y()) > 0.0;
  };
  if (lines) {
    for (int j = 0; j < 2; ++j) {
      AddPiece(gens[j][0], gens[j][1], k, options.near_m, part, pieces);
    }
    if (options.cap_arcs) {
      for (int cap = 0; cap < 2; ++cap) {
        // A rim point is on the silhouette where exactly one of the cap disc
        // and the lateral surface faces the camera.
        const bool cap_front = cap == 0 ? o.z() <= 0.0 : o.z() >= d.length;
        const Eigen::Vector2d da =
            RimDirection(g, part_from_camera, gens[0][cap]);
        const Eigen::Vector2d db =
            RimDirection(g, part_from_camera, gens[1][cap]);
        // The arc counter-clockwise from a to b and its middle direction.
        const double cross = da.x() * db.y() - da.y() * db.x();
        double delta = std::atan2(cross, da.dot(db));
        if (delta <= 0.0) delta += kTwoPi;
        Eigen::Vector2d mid = da + db;
        if (mid.squaredNorm() < 1e-24) mid = Eigen::Vector2d(-da.y(), da.x());
        if (delta > std::numbers::pi) mid = -mid;
        if (lateral_back(mid) == cap_front) {
          EmitArc(rims[cap], da, delta, gens[0][cap], gens[1][cap], k, options,
                  part, pieces);
        } else {
          EmitArc(rims[cap], db, kTwoPi - delta, gens[1][cap], gens[0][cap], k,
                  options, part, pieces);
        }
      }
    }
    return pieces->size() > before ? OutlineKind::kContourLines
                                   : OutlineKind::kNone;
  }
  // No tangent plane: the camera is inside the infinite cone and the lateral
  // surface faces away everywhere (r_at_camera > 0) or towards the camera
  // everywhere; only a cap whose disc faces the other way bounds the image.
  for (int cap = 0; cap < 2; ++cap) {
    const bool cap_front = cap == 0 ? o.z() <= 0.0 : o.z() >= d.length;
    if (r_at_camera == 0.0 || (r_at_camera > 0.0) != cap_front) continue;
    const Eigen::Vector3d start = rims[cap].At(0.0);
    EmitArc(rims[cap], Eigen::Vector2d(1.0, 0.0), kTwoPi, start, start, k,
            options, part, pieces);
  }
  return pieces->size() > before ? OutlineKind::kCapEllipse
                                 : OutlineKind::kNone;
}

OutlineKind ProjectEllipsoid(const PartShape& shape, const PartSolid& solid,
                             const Eigen::Isometry3d& camera_from_part,
                             const Eigen::Matrix3d& k,
                             const ProjectionOptions& options, int part,
                             std::vector<OutlinePiece>* pieces) {
  const PartDims& d = shape.dims;
  const Eigen::Vector3d centre(0.0, 0.0, d.length / 2.0);
  const Eigen::Vector3d semi(d.radius0, d.radius0 * d.aspect, d.length / 2.0);
  // In the frame where the ellipsoid is the unit sphere, the contour generator
  // seen from o is the circle where the polar plane x . o = 1 cuts the sphere:
  // centre o / |o|^2, radius sqrt(1 - 1 / |o|^2). Its image is the conic of
  // eq. (5).
  const Eigen::Vector3d o =
      (solid.part_from_camera.translation() - centre).cwiseQuotient(semi);
  const double n2 = o.squaredNorm();
  if (!(n2 > 1.0 + 1e-9)) return OutlineKind::kNone;
  const Eigen::Vector3d o_unit = o / std::sqrt(n2);
  const double radius = std::sqrt(1.0 - 1.0 / n2);
  const Eigen::Vector3d w1 = o_unit.unitOrthogonal() * radius;
  const Eigen::Vector3d w2 = o_unit.cross(w1);
  const Eigen::Matrix3d& r = camera_from_part.linear();
  const Ellipse3 e{camera_from_part * (centre + semi.cwiseProduct(o / n2)),
                   r * semi.cwiseProduct(w1), r * semi.cwiseProduct(w2)};
  const std::size_t before = pieces->size();
  const Eigen::Vector3d start = e.c + e.u;
  EmitArc(e, Eigen::Vector2d(1.0, 0.0), kTwoPi, start, start, k, options, part,
          pieces);
  return pieces->size() > before ? OutlineKind::kEllipse : OutlineKind::kNone;
}

OutlineKind ProjectWithSolid(const PartShape& shape, const PartSolid& solid,
                             const Eigen::Isometry3d& camera_from_part,
                             const Eigen::Matrix3d& k,
                             const ProjectionOptions& options, int part,
                             std::vector<OutlinePiece>* pieces,
                             bool* closed_form) {
  *closed_form = false;
  if (!solid.present) return OutlineKind::kNone;
  if (shape.type == ShapeType::kEllipsoid) {
    return ProjectEllipsoid(shape, solid, camera_from_part, k, options, part,
                            pieces);
  }
  return ProjectCone(shape, solid, camera_from_part, k, options, part, pieces,
                     closed_form);
}

}  // namespace

void ProjectionOptions::Check() const {
  if (ellipse_segments < 3 || ellipse_segments > 4096) {
    throw InputError(
        "", "projection.ellipse_segments",
        "must be in 3..4096, got " + std::to_string(ellipse_segments));
  }
  if (!std::isfinite(max_chord_error_px) || max_chord_error_px < 0.0) {
    throw InputError("", "projection.max_chord_error_px",
                     "must be a finite number >= 0, got " +
                         std::to_string(max_chord_error_px));
  }
  if (!std::isfinite(near_m) || near_m <= 0.0) {
    throw InputError(
        "", "projection.near_m",
        "must be a finite number > 0, got " + std::to_string(near_m));
  }
}

void ProjectedModel::Clear() {
  outline.clear();
  visible.clear();
  outline_length_px.fill(0.0);
  visible_length_px.fill(0.0);
}

Eigen::Matrix3d ContourConic(const Eigen::Matrix4d& Q_in_camera) {
  const Eigen::Vector3d b = Q_in_camera.col(3).head<3>();
  return b * b.transpose() -
         Q_in_camera(3, 3) * Q_in_camera.topLeftCorner<3, 3>();
}

OutlineKind ProjectPartOutline(const PartShape& shape,
                               const TruncatedQuadric& q_in_part,
                               const Eigen::Isometry3d& camera_from_part,
                               const Eigen::Matrix3d& K,
                               const ProjectionOptions& options, int part,
                               std::vector<OutlinePiece>* pieces,
                               bool* closed_form) {
  const PartSolid solid =
      MakePartSolid(q_in_part, shape, camera_from_part, options.near_m);
  bool fallback = false;
  const OutlineKind kind = ProjectWithSolid(shape, solid, camera_from_part, K,
                                            options, part, pieces, &fallback);
  if (closed_form != nullptr) *closed_form = fallback;
  return kind;
}

ModelProjector::ModelProjector(const Model& model, ProjectionOptions options)
    : model_(model), options_(options), shapes_(model.Shapes()) {
  options_.Check();
  for (int p = 0; p < kNumParts; ++p) quadrics_[p] = QuadricInPart(shapes_[p]);
  pieces_.reserve(kNumParts * (2 + 2 * options_.ellipse_segments));
  last_pieces_.reserve(pieces_.capacity());
}

void ModelProjector::Project(const Kinematics& kin, const Camera& camera,
                             ProjectedModel* out, unsigned output_parts) {
  out->Clear();
  // The last call's pieces stay readable for the parts that did not move.
  std::swap(pieces_, last_pieces_);
  pieces_.clear();
  closed_form_fallbacks_ = 0;
  const bool same_k = camera.K == cached_k_;
  cached_k_ = camera.K;
  for (int p = 0; p < kNumParts; ++p) {
    const Eigen::Isometry3d camera_from_part =
        camera.camera_from_world * kin.world_from_part[p];
    PartCache& cache = cache_[p];
    // A part that has not moved relative to the camera (the torso and head,
    // fixed DOFs) projects as last time: the same inputs give the same
    // outputs, so the cache is exact.
    if (cache.valid && same_k &&
        camera_from_part.matrix() == cache.camera_from_part.matrix()) {
      // solids_[p] and kinds_[p] still hold this part's last results.
      const std::size_t first = pieces_.size();
      pieces_.insert(pieces_.end(), last_pieces_.begin() + cache.begin,
                     last_pieces_.begin() + cache.end);
      cache.begin = first;
      cache.end = pieces_.size();
      closed_form_fallbacks_ += cache.fallback ? 1 : 0;
      out->outline_length_px[p] = cache.length_px;
      continue;
    }
    solids_[p] = MakePartSolid(quadrics_[p], shapes_[p], camera_from_part,
                               options_.near_m);
    bool fallback = false;
    const std::size_t first = pieces_.size();
    kinds_[p] = ProjectWithSolid(shapes_[p], solids_[p], camera_from_part,
                                 camera.K, options_, p, &pieces_, &fallback);
    closed_form_fallbacks_ += fallback ? 1 : 0;
    cache.valid = true;
    cache.camera_from_part = camera_from_part;
    cache.fallback = fallback;
    cache.begin = first;
    cache.end = pieces_.size();
    double length = 0.0;
    for (std::size_t i = first; i < cache.end; ++i) {
      length += (pieces_[i].b - pieces_[i].a).norm();
    }
    cache.length_px = length;
    out->outline_length_px[p] = length;
  }
  if (out->with_outline) {
    for (const OutlinePiece& s : pieces_) {
      out->outline.push_back({s.a, s.b, s.part});
    }
  }
  if (!options_.hidden_lines) {
    for (const OutlinePiece& s : pieces_) {
      if (((output_parts >> s.part) & 1u) != 0) {
        out->visible.push_back({s.a, s.b, s.part});
      }
    }
    for (int p = 0; p < kNumParts; ++p) {
      if (((output_parts >> p) & 1u) != 0) {
        out->visible_length_px[p] = out->outline_length_px[p];
      }
    }
    return;
  }
  remover_.Run(pieces_, solids_, options_.near_m, options_.intersections,
               &out->visible, &out->visible_length_px, nullptr, output_parts);
}

bool ModelProjector::IsOccluded(const Kinematics& kin, const Camera& camera,
                                const Eigen::Vector3d& x_in_world,
                                int skip_part) const {
  return IsOccluded(kin, camera, x_in_world,
                    std::span<const int>(&skip_part, 1));
}

bool ModelProjector::IsOccluded(const Kinematics& kin, const Camera& camera,
                                const Eigen::Vector3d& x_in_world,
                                std::span<const int> skip_parts) const {
  const Eigen::Vector3d x = camera.camera_from_world * x_in_world;
  if (!(x.z() >= options_.near_m)) return false;
  for (int p = 0; p < kNumParts; ++p) {
    if (std::find(skip_parts.begin(), skip_parts.end(), p) !=
        skip_parts.end()) {
      continue;
    }
    const PartSolid solid = MakePartSolid(
        quadrics_[p], shapes_[p],
        camera.camera_from_world * kin.world_from_part[p], options_.near_m);
    if (RayHitsSolid(solid, x, options_.near_m / x.z(), 1.0 - 1e-7)) {
      return true;
    }
  }
  return false;
}

}  // namespace qmocap
