#include "tracker/model/quadric.h"

namespace qmocap {

TruncatedQuadric QuadricInPart(const PartShape& shape) {
  const PartDims& d = shape.dims;
  TruncatedQuadric q;
  q.type = shape.type;
  if (shape.type == ShapeType::kEllipsoid) {
    // (x/a)^2 + (y/b)^2 + ((z - c)/c)^2 - 1 = 0 with c = length / 2, which
    // expands to x^2/a^2 + y^2/b^2 + z^2/c^2 - 2 z / c = 0.
    const double a = d.radius0;
    const double b = d.radius0 * d.aspect;
    const double c = d.length / 2.0;
    q.Q.diagonal() << 1.0 / (a * a), 1.0 / (b * b), 1.0 / (c * c), 0.0;
    q.Q(2, 3) = q.Q(3, 2) = -1.0 / c;
    return q;
  }
  // Elliptic cone (x/1)^2 + (y/aspect)^2 = (r0 + k z)^2, k = (r1 - r0) / L:
  // x^2 + y^2/aspect^2 - k^2 z^2 - 2 r0 k z - r0^2 = 0.
  const double k = (d.radius1 - d.radius0) / d.length;
  q.Q.diagonal() << 1.0, 1.0 / (d.aspect * d.aspect), -k * k,
      -d.radius0 * d.radius0;
  q.Q(2, 3) = q.Q(3, 2) = -d.radius0 * k;
  // Plane pair z (z - L) <= 0, i.e. 0 <= z <= L (eq. 2).
  q.Pi(2, 2) = 1.0;
  q.Pi(2, 3) = q.Pi(3, 2) = -d.length / 2.0;
  return q;
}

Eigen::Matrix4d TransformQuadric(const Eigen::Matrix4d& Q_in_a,
                                 const Eigen::Matrix4d& b_from_a) {
  const Eigen::Matrix4d a_from_b = b_from_a.inverse();
  return a_from_b.transpose() * Q_in_a * a_from_b;
}

TruncatedQuadric TransformQuadric(const TruncatedQuadric& q_in_a,
                                  const Eigen::Matrix4d& b_from_a) {
  const Eigen::Matrix4d a_from_b = b_from_a.inverse();
  TruncatedQuadric out;
  out.type = q_in_a.type;
  out.Q = a_from_b.transpose() * q_in_a.Q * a_from_b;
  out.Pi = a_from_b.transpose() * q_in_a.Pi * a_from_b;
  return out;
}

}  // namespace qmocap
