// Parts as quadrics (section II-A): a surface X^T Q X = 0 and, for cones, the
// pair of planes Pi that truncates it, X^T Pi X <= 0 (eq. 2).
#ifndef QMOCAP_TRACKER_MODEL_QUADRIC_H_
#define QMOCAP_TRACKER_MODEL_QUADRIC_H_

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tracker/model/model.h"

namespace qmocap {

struct TruncatedQuadric {
  ShapeType type = ShapeType::kCone;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();   // surface
  Eigen::Matrix4d Pi = Eigen::Matrix4d::Zero();  // truncating plane pair
                                                 // (zero for ellipsoids)
};

// The quadric of a part in its own frame (see model.h for the part frame).
TruncatedQuadric QuadricInPart(const PartShape& shape);

// Q' = T^-T Q T^-1 for points moved by X' = T X (section II-A), where
// T = b_from_a maps a-frame points to b-frame points.
Eigen::Matrix4d TransformQuadric(const Eigen::Matrix4d& Q_in_a,
                                 const Eigen::Matrix4d& b_from_a);
TruncatedQuadric TransformQuadric(const TruncatedQuadric& q_in_a,
                                  const Eigen::Matrix4d& b_from_a);

}  // namespace qmocap

#endif  // QMOCAP_TRACKER_MODEL_QUADRIC_H_
