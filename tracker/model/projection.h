// Analytic projection of the model's silhouette (section III) and hidden-line
// removal (section III-B).
//
// For every part the contour generator is projected in closed form: the
// part's quadric in the camera frame, Q = [A b; b^T c] (eq. 7 with
// H = world_from_camera; K is applied to the resulting points), gives the
// contour conic C = b b^T - c A (eq. 5) in normalised image coordinates. For
// a cone C is degenerate and splits into two lines through the image of the
// apex (III-A); their 3D points follow from eq. (6)/(8) and the generator
// segments are truncated by the plane pair Pi by solving eq. (10). The outer
// arcs of the two cap ellipses close the outline: a cap's rim point is on the
// silhouette where exactly one of its two faces (cap disc, lateral surface)
// faces the camera. Seen (nearly) end on, with the camera inside the infinite
// cone, C has no real lines and the outline is the near cap's ellipse. An
// ellipsoid's outline is its contour generator (the conic of eq. 5, rank 3),
// sampled as a polyline. Pieces are clipped in 3D to depth >= near_m, so a part
// partly behind the camera keeps its visible pieces (the section of the part by
// the near plane is not added to the outline) and a part wholly behind gives
// none. All pieces are then split at their strict intersections and each
// sub-piece is kept when the ray through its midpoint meets no other part
// first (hidden_lines.h).
//
// Pixel coordinates follow camera.h. Every outline is a closed convex polygon
// for a part wholly in front of the near plane. No NaN ever leaves Project():
// degenerate views yield fewer or no pieces.
#ifndef QMOCAP_TRACKER_MODEL_PROJECTION_H_
#define QMOCAP_TRACKER_MODEL_PROJECTION_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <span>
#include <vector>

#include "tracker/model/camera.h"
#include "tracker/model/dof.h"
#include "tracker/model/hidden_lines.h"
#include "tracker/model/kinematics.h"
#include "tracker/model/model.h"
#include "tracker/model/quadric.h"

namespace qmocap {

struct ProjectionOptions {
  // The most polyline pieces per full ellipse (ellipsoids, cap ellipses); an
  // arc gets its share, at least one piece.
  int ellipse_segments = 24;
  // Fewer pieces are used where the chords stay within this distance (pixels)
  // of the true curve, judged on the ellipse's image radius, with at least 6
  // per full ellipse. 0: always ellipse_segments.
  double max_chord_error_px = 0.5;
  // Project the silhouette arcs of the cap ellipses of truncated cones as part
  // of the outline. When false only the two generator segments are kept (a
  // cone seen end on then still gives its cap ellipse).
  bool cap_arcs = true;
  // Pieces are clipped to camera depth >= near_m (metres).
  double near_m = 0.01;
  // How strict intersections are found (all give the same set).
  IntersectionMethod intersections = IntersectionMethod::kPartPairs;
  // When false, `visible` is `outline` (no hidden-line removal).
  bool hidden_lines = true;
  // Throws InputError naming the field.
  void Check() const;
};

struct ProjectedModel {
  // Every part's outline, grouped by part; left empty when !with_outline
  // (outline_length_px is given either way).
  std::vector<ContourSegment> outline;
  std::vector<ContourSegment> visible;  // the unoccluded pieces of `outline`
  std::array<double, kNumParts> outline_length_px{};
  std::array<double, kNumParts> visible_length_px{};
  // Whether Project fills `outline` (a caller that samples only `visible`
  // saves the copy). Kept by Clear().
  bool with_outline = true;
  // Keeps the capacity of the vectors.
  void Clear();
};

// What the outline of one part is made of.
enum class OutlineKind {
  kNone,          // wholly behind the near plane, or the camera inside it
  kContourLines,  // a cone: two generator segments (+ cap arcs)
  kCapEllipse,    // a cone seen end on: the near cap's ellipse
  kEllipse,       // an ellipsoid's contour ellipse
};

// Eq. (5): the contour conic C = b b^T - c A of a quadric Q = [A b; b^T c]
// given in the camera frame, for normalised image points x = (X/Z, Y/Z, 1).
Eigen::Matrix3d ContourConic(const Eigen::Matrix4d& Q_in_camera);

// Appends the outline pieces of one part (id `part`) with shape `shape` and
// pose `camera_from_part` to `pieces` and says what they are. When the split
// of eq. (5) fails numerically (the camera within about a micrometre of the
// cone's surface) the generators come from the closed-form rulings instead,
// and `*closed_form` (if given) is set.
OutlineKind ProjectPartOutline(const PartShape& shape,
                               const TruncatedQuadric& q_in_part,
                               const Eigen::Isometry3d& camera_from_part,
                               const Eigen::Matrix3d& K,
                               const ProjectionOptions& options, int part,
                               std::vector<OutlinePiece>* pieces,
                               bool* closed_form = nullptr);

// Reusable projector: holds the part quadrics and all scratch so that Project()
// does no heap allocation once warmed up. Not thread-safe: use one per thread.
class ModelProjector {
 public:
  explicit ModelProjector(const Model& model, ProjectionOptions options = {});

  // Fills `out` (cleared first) for the pose given by `kin`. Only the parts
  // whose bit is set in `output_parts` (bit p: part p) get visible pieces; the
  // others still occlude and cut them, and every part's outline is returned.
  // A part's visible pieces are the same whatever the other bits are, so a
  // caller that samples only some parts can skip the visibility of the rest.
  void Project(const Kinematics& kin, const Camera& camera, ProjectedModel* out,
               unsigned output_parts = HiddenLineRemover::kAllParts);

  // Whether the world point is hidden from the camera by any part other than
  // `skip_part` (-1: none), by the midpoint ray test of III-B. A point not in
  // front of the near plane is reported as not occluded.
  bool IsOccluded(const Kinematics& kin, const Camera& camera,
                  const Eigen::Vector3d& x_in_world, int skip_part) const;
  // The same, skipping every part in `skip_parts`. A point inside a part (a
  // joint centre is inside both limbs that meet there) is hidden by that part
  // unless it is skipped.
  bool IsOccluded(const Kinematics& kin, const Camera& camera,
                  const Eigen::Vector3d& x_in_world,
                  std::span<const int> skip_parts) const;

  const ProjectionOptions& options() const { return options_; }
  // The outline pieces (with their 3D chords) and solids of the last Project.
  const std::vector<OutlinePiece>& last_pieces() const { return pieces_; }
  const std::array<PartSolid, kNumParts>& last_solids() const {
    return solids_;
  }
  const std::array<OutlineKind, kNumParts>& last_kinds() const {
    return kinds_;
  }
  // How many cones of the last Project fell back to the closed-form rulings.
  int last_closed_form_fallbacks() const { return closed_form_fallbacks_; }
  // The strict intersections of the last Project (indices into last_pieces).
  const std::vector<StrictIntersection>& last_intersections() const {
    return remover_.last_intersections();
  }

 private:
  Model model_;
  ProjectionOptions options_;
  std::array<PartShape, kNumParts> shapes_;
  std::array<TruncatedQuadric, kNumParts> quadrics_;  // in the part frames
  // Scratch (reused between calls).
  std::array<PartSolid, kNumParts> solids_;
  std::array<OutlineKind, kNumParts> kinds_{};
  int closed_form_fallbacks_ = 0;
  std::vector<OutlinePiece> pieces_;
  std::vector<OutlinePiece> last_pieces_;  // pieces_ of the previous call
  // The last projection of each part, reused while the part's pose in the
  // camera frame and K are bit-identical: its pieces are
  // pieces_[begin, end) (last_pieces_ once the next call has begun).
  struct PartCache {
    bool valid = false;
    Eigen::Isometry3d camera_from_part = Eigen::Isometry3d::Identity();
    bool fallback = false;
    double length_px = 0.0;  // the outline length of its pieces
    std::size_t begin = 0;
    std::size_t end = 0;
  };
  std::array<PartCache, kNumParts> cache_;
  Eigen::Matrix3d cached_k_ = Eigen::Matrix3d::Zero();
  HiddenLineRemover remover_;
};

}  // namespace qmocap

#endif  // QMOCAP_TRACKER_MODEL_PROJECTION_H_
