#include "test_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace qmocap::test {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double Cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  return u.x() * v.y() - u.y() * v.x();
}

Eigen::Vector2d ProjectPx(const Eigen::Matrix3d& k, const Eigen::Vector3d& x) {
  const Eigen::Vector3d p = k * x;
  return p.head<2>() / p.z();
}

void RasteriseTriangle(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                       const Eigen::Vector3d& p2, const Eigen::Matrix3d& k,
                       double near_m, DepthImage* image) {
  if (p0.z() < near_m || p1.z() < near_m || p2.z() < near_m) return;
  const Eigen::Vector2d a = ProjectPx(k, p0);
  const Eigen::Vector2d b = ProjectPx(k, p1);
  const Eigen::Vector2d c = ProjectPx(k, p2);
  const double area = Cross(b - a, c - a);
  if (std::abs(area) < 1e-12) return;
  const int u0 =
      std::max(0, static_cast<int>(std::ceil(std::min({a.x(), b.x(), c.x()}))));
  const int u1 =
      std::min(image->width - 1,
               static_cast<int>(std::floor(std::max({a.x(), b.x(), c.x()}))));
  const int v0 =
      std::max(0, static_cast<int>(std::ceil(std::min({a.y(), b.y(), c.y()}))));
  const int v1 =
      std::min(image->height - 1,
               static_cast<int>(std::floor(std::max({a.y(), b.y(), c.y()}))));
  for (int v = v0; v <= v1; ++v) {
    for (int u = u0; u <= u1; ++u) {
      const Eigen::Vector2d q(u, v);
      const double w0 = Cross(c - b, q - b) / area;
      const double w1 = Cross(a - c, q - c) / area;
      const double w2 = Cross(b - a, q - a) / area;
      if (w0 < 0.0 || w1 < 0.0 || w2 < 0.0) continue;
      const double z = 1.0 / (w0 / p0.z() + w1 / p1.z() + w2 / p2.z());
      float& d = image->depth[v * image->width + u];
      d = std::min(d, static_cast<float>(z));
    }
  }
}

}  // namespace

PartShape TestCone() { return {ShapeType::kCone, {0.30, 0.05, 0.03, 1.0}}; }
PartShape TestCylinder() { return {ShapeType::kCone, {0.30, 0.04, 0.04, 1.0}}; }
PartShape TestEllipticCone() {
  return {ShapeType::kCone, {0.55, 0.15, 0.13, 0.65}};
}
PartShape TestEllipsoid() {
  return {ShapeType::kEllipsoid, {0.23, 0.075, 0.075, 1.25}};
}

Eigen::Matrix3d TestK() {
  Eigen::Matrix3d k;
  k << 525.0, 0.0, 319.5, 0.0, 525.0, 239.5, 0.0, 0.0, 1.0;
  return k;
}

Eigen::Isometry3d CameraFromPartLookingAt(const Eigen::Vector3d& eye,
                                          const Eigen::Vector3d& target,
                                          const Eigen::Vector3d& up) {
  const Camera c = Camera::LookAt(640, 480, 525.0, eye, target, up);
  return c.camera_from_world;
}

std::vector<Eigen::Vector3d> SurfacePoints(const PartShape& shape, int n) {
  std::vector<Eigen::Vector3d> out;
  const PartDims& d = shape.dims;
  if (shape.type == ShapeType::kEllipsoid) {
    const double c = d.length / 2.0;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j <= n / 2; ++j) {
        const double theta = kTwoPi * i / n;
        const double phi = std::numbers::pi * j / (n / 2);
        out.emplace_back(d.radius0 * std::sin(phi) * std::cos(theta),
                         d.radius0 * d.aspect * std::sin(phi) * std::sin(theta),
                         c + c * std::cos(phi));
      }
    }
    return out;
  }
  const int nz = std::max(2, n / 4);
  for (int i = 0; i < n; ++i) {
    const double theta = kTwoPi * i / n;
    for (int j = 0; j <= nz; ++j) {
      const double z = d.length * j / nz;
      const double r = d.radius0 + (d.radius1 - d.radius0) * j / nz;
      out.emplace_back(r * std::cos(theta), d.aspect * r * std::sin(theta), z);
    }
    for (int cap = 0; cap < 2; ++cap) {
      const double r = cap == 0 ? d.radius0 : d.radius1;
      for (int k = 0; k < nz; ++k) {
        const double s = r * k / nz;
        out.emplace_back(s * std::cos(theta), d.aspect * s * std::sin(theta),
                         cap == 0 ? 0.0 : d.length);
      }
    }
  }
  return out;
}

std::vector<Eigen::Vector3d> HullPoints(const PartShape& shape, int n) {
  if (shape.type == ShapeType::kEllipsoid) {
    return SurfacePoints(shape, std::min(n, 360));
  }
  std::vector<Eigen::Vector3d> out;
  const PartDims& d = shape.dims;
  for (int i = 0; i < n; ++i) {
    const double theta = kTwoPi * i / n;
    for (int cap = 0; cap < 2; ++cap) {
      const double r = cap == 0 ? d.radius0 : d.radius1;
      out.emplace_back(r * std::cos(theta), d.aspect * r * std::sin(theta),
                       cap == 0 ? 0.0 : d.length);
    }
  }
  return out;
}

double SurfaceValue(const PartShape& shape, const Eigen::Vector3d& x) {
  const PartDims& d = shape.dims;
  if (shape.type == ShapeType::kEllipsoid) {
    const double c = d.length / 2.0;
    return std::pow(x.x() / d.radius0, 2) +
           std::pow(x.y() / (d.radius0 * d.aspect), 2) +
           std::pow((x.z() - c) / c, 2) - 1.0;
  }
  const double r = d.radius0 + (d.radius1 - d.radius0) * x.z() / d.length;
  return x.x() * x.x() + std::pow(x.y() / d.aspect, 2) - r * r;
}

std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && Cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && Cross(h[k - 1] - h[k - 2], p[i - 1] - h[k - 2]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

double DistanceToSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                         const Eigen::Vector2d& p) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t =
      len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

double DistanceToPolygonBoundary(const std::vector<Eigen::Vector2d>& poly,
                                 const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    best = std::min(best,
                    DistanceToSegment(poly[i], poly[(i + 1) % poly.size()], p));
  }
  return best;
}

bool InsideSegments(std::span<const ContourSegment> segments,
                    const Eigen::Vector2d& p) {
  bool inside = false;
  for (const ContourSegment& s : segments) {
    const bool a_above = s.a.y() > p.y();
    const bool b_above = s.b.y() > p.y();
    if (a_above == b_above) continue;
    const double x =
        s.a.x() + (p.y() - s.a.y()) / (s.b.y() - s.a.y()) * (s.b.x() - s.a.x());
    if (x > p.x()) inside = !inside;
  }
  return inside;
}

double DistanceToSegments(std::span<const ContourSegment> segments,
                          const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const ContourSegment& s : segments) {
    best = std::min(best, DistanceToSegment(s.a, s.b, p));
  }
  return best;
}

std::vector<ContourSegment> ToSegments(std::span<const OutlinePiece> pieces) {
  std::vector<ContourSegment> out;
  for (const OutlinePiece& p : pieces) out.push_back({p.a, p.b, p.part});
  return out;
}

std::string SilhouetteCheck::Describe() const {
  std::ostringstream s;
  s << "max_outside_px=" << max_outside_px
    << " max_off_hull_px=" << max_off_hull_px << " samples=" << samples
    << " outline_points=" << outline_points;
  return s.str();
}

SilhouetteCheck CheckSilhouette(const PartShape& shape,
                                const Eigen::Isometry3d& camera_from_part,
                                const Eigen::Matrix3d& K,
                                std::span<const ContourSegment> outline) {
  SilhouetteCheck check;
  for (const Eigen::Vector3d& x : SurfacePoints(shape, 64)) {
    const Eigen::Vector2d p = ProjectPx(K, camera_from_part * x);
    ++check.samples;
    if (InsideSegments(outline, p)) continue;
    check.max_outside_px =
        std::max(check.max_outside_px, DistanceToSegments(outline, p));
  }
  std::vector<Eigen::Vector2d> projected;
  for (const Eigen::Vector3d& x : HullPoints(shape, 1440)) {
    projected.push_back(ProjectPx(K, camera_from_part * x));
  }
  const std::vector<Eigen::Vector2d> hull = ConvexHull(projected);
  for (const ContourSegment& s : outline) {
    for (int i = 0; i <= 4; ++i) {
      const Eigen::Vector2d p = s.a + (s.b - s.a) * (i / 4.0);
      ++check.outline_points;
      check.max_off_hull_px =
          std::max(check.max_off_hull_px, DistanceToPolygonBoundary(hull, p));
    }
  }
  return check;
}

void RasterisePart(const PartShape& shape,
                   const Eigen::Isometry3d& camera_from_part,
                   const Eigen::Matrix3d& K, double near_m, DepthImage* image) {
  const PartDims& d = shape.dims;
  const auto tri = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       const Eigen::Vector3d& c) {
    RasteriseTriangle(camera_from_part * a, camera_from_part * b,
                      camera_from_part * c, K, near_m, image);
  };
  if (shape.type == ShapeType::kEllipsoid) {
    const int nt = 128;
    const int np = 64;
    const double c = d.length / 2.0;
    const auto pt = [&](int i, int j) {
      const double theta = kTwoPi * i / nt;
      const double phi = std::numbers::pi * j / np;
      return Eigen::Vector3d(
          d.radius0 * std::sin(phi) * std::cos(theta),
          d.radius0 * d.aspect * std::sin(phi) * std::sin(theta),
          c + c * std::cos(phi));
    };
    for (int i = 0; i < nt; ++i) {
      for (int j = 0; j < np; ++j) {
        tri(pt(i, j), pt(i + 1, j), pt(i + 1, j + 1));
        tri(pt(i, j), pt(i + 1, j + 1), pt(i, j + 1));
      }
    }
    return;
  }
  const int nt = 160;
  const int nz = 4;
  const auto pt = [&](int i, int j) {
    const double theta = kTwoPi * i / nt;
    const double r = d.radius0 + (d.radius1 - d.radius0) * j / nz;
    return Eigen::Vector3d(r * std::cos(theta), d.aspect * r * std::sin(theta),
                           d.length * j / nz);
  };
  for (int i = 0; i < nt; ++i) {
    for (int j = 0; j < nz; ++j) {
      tri(pt(i, j), pt(i + 1, j), pt(i + 1, j + 1));
      tri(pt(i, j), pt(i + 1, j + 1), pt(i, j + 1));
    }
    tri(Eigen::Vector3d(0, 0, 0), pt(i, 0), pt(i + 1, 0));
    tri(Eigen::Vector3d(0, 0, d.length), pt(i, nz), pt(i + 1, nz));
  }
}

Pose RandomPose(const Model& model, std::mt19937_64& rng) {
  Pose pose;
  for (int i = 0; i < kNumDofs; ++i) {
    std::uniform_real_distribution<double> u(model.limits[i].min,
                                             model.limits[i].max);
    pose[i] = u(rng);
  }
  return pose;
}

Camera RandomCamera(std::mt19937_64& rng, double min_distance,
                    double max_distance) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> dist(min_distance, max_distance);
  Eigen::Vector3d dir(n(rng), n(rng), n(rng));
  dir.normalize();
  const Eigen::Vector3d target(0.05 * n(rng), -0.2 + 0.05 * n(rng),
                               0.05 * n(rng));
  const Eigen::Vector3d eye = target + dist(rng) * dir;
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  if (std::abs(dir.dot(up)) > 0.99) up = Eigen::Vector3d::UnitZ();
  return Camera::LookAt(640, 480, 525.0, eye, target, up);
}

}  // namespace qmocap::test
