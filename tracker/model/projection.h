// Analytic projection of the model's silhouette (section III) and hidden-line
// removal (section III-B).
//
// For every part the contour generator is projected in closed form: the part's
// quadric in the normalised camera, Q' = H^T Q H (eq. 7), gives the contour
// conic C = b b^T - c A (eq. 5); for a cone C is degenerate and splits into
// two lines (III-A), whose 3D points follow from eq. (6)/(8) and which are
// truncated by the plane pair Pi by solving eq. (10). The visible halves of the
// two cap ellipses close the outline; an ellipsoid's outline is its contour
// ellipse sampled as a polyline. All outline segments are then split at their
// strict intersections (plane sweep) and each piece is kept when the ray
// through its midpoint meets no other part first.
//
// Pixel coordinates follow camera.h.
#ifndef QMOCAP_TRACKER_MODEL_PROJECTION_H_
#define QMOCAP_TRACKER_MODEL_PROJECTION_H_

#include <Eigen/Core>
#include <array>
#include <vector>

#include "tracker/model/camera.h"
#include "tracker/model/dof.h"
#include "tracker/model/kinematics.h"
#include "tracker/model/model.h"

namespace qmocap {

// One straight piece of a part's projected outline, in pixels.
struct ContourSegment {
  Eigen::Vector2d a;
  Eigen::Vector2d b;
  int part = -1;  // PartId index
};

struct ProjectionOptions {
  // Polyline pieces per full ellipse (ellipsoids, cap ellipses).
  int ellipse_segments = 24;
  // Project the cap ellipses of truncated cones as part of the outline.
  bool cap_arcs = true;
  void Check() const;
};

struct ProjectedModel {
  std::vector<ContourSegment> outline;  // every part's outline
  std::vector<ContourSegment> visible;  // the unoccluded pieces of `outline`
  std::array<double, kNumParts> outline_length_px{};
  std::array<double, kNumParts> visible_length_px{};
  void Clear();
};

// Reusable projector: holds the part quadrics and all scratch so that Project()
// does no heap allocation once warmed up.
class ModelProjector {
 public:
  explicit ModelProjector(const Model& model, ProjectionOptions options = {});

  // Fills `out` (cleared first) for the pose given by `kin`.
  void Project(const Kinematics& kin, const Camera& camera,
               ProjectedModel* out);

  // Whether the world point is hidden from the camera by any part other than
  // `skip_part` (-1: none), by the midpoint ray test of III-B.
  bool IsOccluded(const Kinematics& kin, const Camera& camera,
                  const Eigen::Vector3d& x_in_world, int skip_part) const;

 private:
  struct Impl;
  // Implementation detail; see projection.cc.
  Model model_;
  ProjectionOptions options_;
  std::array<PartShape, kNumParts> shapes_;
  // Scratch buffers (reused between calls).
  std::vector<ContourSegment> scratch_split_;
  std::vector<double> scratch_params_;
};

}  // namespace qmocap

#endif  // QMOCAP_TRACKER_MODEL_PROJECTION_H_
