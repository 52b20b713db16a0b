// Independent reference computations for the geometry tests: surface samples
// of the parts, convex hulls and polygons in the image, and a software
// z-buffer rasteriser of tessellated parts.
#ifndef QMOCAP_TESTS_TRACKER_MODEL_TEST_SCENE_H_
#define QMOCAP_TESTS_TRACKER_MODEL_TEST_SCENE_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "tracker/model/camera.h"
#include "tracker/model/hidden_lines.h"
#include "tracker/model/model.h"
#include "tracker/model/projection.h"

namespace qmocap::test {

// Shapes used by the single-part tests.
PartShape TestCone();          // r0 0.05, r1 0.03, length 0.30
PartShape TestCylinder();      // r 0.04, length 0.30
PartShape TestEllipticCone();  // the default torso: aspect 0.65
PartShape TestEllipsoid();     // the default head

// 640x480, fx = fy = 525, principal point at the image centre.
Eigen::Matrix3d TestK();

// camera_from_part for a camera at `eye` (part frame) looking at `target`
// (part frame), with `up` (part frame) roughly up in the image.
Eigen::Isometry3d CameraFromPartLookingAt(const Eigen::Vector3d& eye,
                                          const Eigen::Vector3d& target,
                                          const Eigen::Vector3d& up);

// Points all over the closed surface (lateral + cap discs for a cone), in the
// part frame.
std::vector<Eigen::Vector3d> SurfacePoints(const PartShape& shape, int n);
// Points whose convex hull is the part (rims for a cone, a dense grid for an
// ellipsoid), in the part frame.
std::vector<Eigen::Vector3d> HullPoints(const PartShape& shape, int n);
// The part-frame surface value: 0 on the lateral surface / ellipsoid.
double SurfaceValue(const PartShape& shape, const Eigen::Vector3d& x_in_part);

std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> points);
double DistanceToPolygonBoundary(const std::vector<Eigen::Vector2d>& polygon,
                                 const Eigen::Vector2d& p);
double DistanceToSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                         const Eigen::Vector2d& p);
// Crossing-number test against an unordered set of segments forming closed
// curves.
bool InsideSegments(std::span<const ContourSegment> segments,
                    const Eigen::Vector2d& p);
double DistanceToSegments(std::span<const ContourSegment> segments,
                          const Eigen::Vector2d& p);

std::vector<ContourSegment> ToSegments(std::span<const OutlinePiece> pieces);

// Compares the analytic outline of one part against its projected surface
// samples (both in pixels, the part wholly in front of the camera).
struct SilhouetteCheck {
  // Largest distance of a projected surface sample outside the outline.
  double max_outside_px = 0.0;
  // Largest distance of an outline point from the boundary of the convex hull
  // of the projected samples.
  double max_off_hull_px = 0.0;
  int samples = 0;
  int outline_points = 0;
  std::string Describe() const;
};
SilhouetteCheck CheckSilhouette(const PartShape& shape,
                                const Eigen::Isometry3d& camera_from_part,
                                const Eigen::Matrix3d& K,
                                std::span<const ContourSegment> outline);

// A z-buffer of camera depths (metres), +inf where empty.
struct DepthImage {
  int width = 0;
  int height = 0;
  std::vector<float> depth;
  float At(int u, int v) const { return depth[v * width + u]; }
};
// Rasterises the tessellated part (pixel centres at integer coordinates) into
// `image`, keeping the nearest depth. Triangles reaching behind `near_m` are
// dropped.
void RasterisePart(const PartShape& shape,
                   const Eigen::Isometry3d& camera_from_part,
                   const Eigen::Matrix3d& K, double near_m, DepthImage* image);

// A random pose within the model's joint limits.
Pose RandomPose(const Model& model, std::mt19937_64& rng);
// A random camera 1.5..4 m from the body looking at it from any direction.
Camera RandomCamera(std::mt19937_64& rng, double min_distance = 1.5,
                    double max_distance = 4.0);

}  // namespace qmocap::test

#endif  // QMOCAP_TESTS_TRACKER_MODEL_TEST_SCENE_H_
