// Small closed-form helpers for conics and binary quadratic forms, used by the
// analytic projection. Header-only so that the hot path inlines them.
#ifndef QMOCAP_TRACKER_MODEL_INTERNAL_CONIC_H_
#define QMOCAP_TRACKER_MODEL_INTERNAL_CONIC_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace qmocap::internal {

// The cross-product matrix [p]_x, with [p]_x q = p x q.
inline Eigen::Matrix3d CrossMatrix(const Eigen::Vector3d& p) {
  Eigen::Matrix3d m;
  m << 0.0, -p.z(), p.y(), p.z(), 0.0, -p.x(), -p.y(), p.x(), 0.0;
  return m;
}

// The adjugate of a symmetric 3x3 matrix (its cofactor matrix).
inline Eigen::Matrix3d Adjugate(const Eigen::Matrix3d& c) {
  Eigen::Matrix3d b;
  b(0, 0) = c(1, 1) * c(2, 2) - c(1, 2) * c(2, 1);
  b(0, 1) = c(0, 2) * c(2, 1) - c(0, 1) * c(2, 2);
  b(0, 2) = c(0, 1) * c(1, 2) - c(0, 2) * c(1, 1);
  b(1, 0) = c(1, 2) * c(2, 0) - c(1, 0) * c(2, 2);
  b(1, 1) = c(0, 0) * c(2, 2) - c(0, 2) * c(2, 0);
  b(1, 2) = c(0, 2) * c(1, 0) - c(0, 0) * c(1, 2);
  b(2, 0) = c(1, 0) * c(2, 1) - c(1, 1) * c(2, 0);
  b(2, 1) = c(0, 1) * c(2, 0) - c(0, 0) * c(2, 1);
  b(2, 2) = c(0, 0) * c(1, 1) - c(0, 1) * c(1, 0);
  return b;
}

// Real solutions w (up to scale) of the binary quadratic w^T N w = 0 for a
// symmetric 2x2 N. Diagonalising N = l1 v1 v1^T + l2 v2 v2^T (l1 >= l2), the
// roots are sqrt(-l2) v1 +- sqrt(l1) v2. Returns false when N is definite (the
// roots are complex) or zero; a double root (N of rank 1) is returned twice.
// The roots are unit vectors.
inline bool SolveBinaryQuadratic(const Eigen::Matrix2d& n, Eigen::Vector2d* w0,
                                 Eigen::Vector2d* w1) {
  const double half_trace = 0.5 * (n(0, 0) + n(1, 1));
  const double half_diff = 0.5 * (n(0, 0) - n(1, 1));
  const double off = n(0, 1);
  const double rad = std::sqrt(half_diff * half_diff + off * off);
  const double l1 = half_trace + rad;
  const double l2 = half_trace - rad;
  if (!(l1 >= 0.0) || !(l2 <= 0.0) || rad + std::abs(half_trace) == 0.0) {
    return false;
  }
  // Eigenvector of l1 from whichever row of (N - l1 I) is better conditioned.
  Eigen::Vector2d v1 = half_diff >= 0.0 ? Eigen::Vector2d(half_diff + rad, off)
                                        : Eigen::Vector2d(off, rad - half_diff);
  const double norm = v1.norm();
  v1 = norm > 0.0 ? Eigen::Vector2d(v1 / norm) : Eigen::Vector2d(1.0, 0.0);
  const Eigen::Vector2d v2(-v1.y(), v1.x());
  const double s = std::sqrt(-l2);
  const double t = std::sqrt(l1);
  const double scale = 1.0 / std::sqrt(s * s + t * t);
  *w0 = (s * v1 + t * v2) * scale;
  *w1 = (s * v1 - t * v2) * scale;
  return true;
}

// The two lines l, m of a degenerate (rank <= 2) symmetric conic
// C ~ l m^T + m l^T whose singular point is `p` (the image of the cone's apex,
// possibly at infinity). Section III-A brings C to diagonal form with a
// transform B; here the same is done with the one line `p` (line coordinates
// equal to the point's, so it does not pass through p): the conic meets that
// line in two points x_l, x_m, the roots of a binary quadratic, and the lines
// are l = p x x_l, m = p x x_m. On success also returns unit points x_l, x_m
// with x_l on l, x_m on m and x.p = 0. Returns false when the lines are
// complex (C is a single real point: the camera is inside the cone).
inline bool SplitDegenerateConic(const Eigen::Matrix3d& c,
                                 const Eigen::Vector3d& p, Eigen::Vector3d* l,
                                 Eigen::Vector3d* m, Eigen::Vector3d* x_l,
                                 Eigen::Vector3d* x_m) {
  const double p_norm = p.norm();
  if (!(p_norm > 0.0)) return false;
  const Eigen::Vector3d p_unit = p / p_norm;
  const Eigen::Vector3d f1 = p_unit.unitOrthogonal();
  const Eigen::Vector3d f2 = p_unit.cross(f1);
  Eigen::Matrix<double, 3, 2> f;
  f << f1, f2;
  const Eigen::Matrix2d s = f.transpose() * c * f;
  Eigen::Vector2d w0, w1;
  if (!SolveBinaryQuadratic(s, &w0, &w1)) return false;
  *x_l = f * w0;
  *x_m = f * w1;
  *l = p_unit.cross(*x_l);
  *m = p_unit.cross(*x_m);
  return true;
}

// The same split by the adjugate (Richter-Gebert, "Perspectives on Projective
// Geometry", sec. 11.3): adj(C) = -p p^T gives the singular point p, and
// C + [p]_x = 2 l m^T has rank 1. Needs no apex; as accurate as the split
// above in the tests (both within 1e-9 px of the closed-form rulings, also
// for cameras 0.1 um from the surface), but it does not tell which root
// belongs to which line's points and needs a square root of a cofactor of
// C, so the projection uses the apex-anchored split and the tests compare
// both.
inline bool SplitDegenerateConicAdjugate(const Eigen::Matrix3d& c,
                                         Eigen::Vector3d* l,
                                         Eigen::Vector3d* m) {
  const Eigen::Matrix3d b = Adjugate(c);
  int i = 0;
  b.diagonal().cwiseAbs().maxCoeff(&i);
  if (!(b(i, i) < 0.0)) return false;
  const double beta = std::sqrt(-b(i, i));
  const Eigen::Vector3d p = b.col(i) / beta;
  const Eigen::Matrix3d d = c + CrossMatrix(p);
  int r = 0, k = 0;
  d.cwiseAbs().maxCoeff(&r, &k);
  if (!(std::abs(d(r, k)) > 0.0)) return false;
  *l = d.row(r).transpose();
  *m = d.col(k);
  return true;
}

}  // namespace qmocap::internal

#endif  // QMOCAP_TRACKER_MODEL_INTERNAL_CONIC_H_
