// Hidden-line removal for the projected outline (section III-B).
//
// Every outline piece is split at its strict intersections with the pieces of
// the other parts, and also where its 3D chord pierces another part (parts
// that interpenetrate, as at the shoulders, change visibility there without
// an image crossing). Visibility is constant between cuts along a chain of
// pieces, so each run of sub-pieces between cuts is tested once, at the
// midpoint of its longest sub-piece: the ray from
// the camera centre through the midpoint of each sub-piece is then tested
// against the solids of the other parts (truncated cones: the quadric's
// interior between the two cap planes, so the caps occlude as discs;
// ellipsoids: the interior). A part's own outline is the boundary of its
// silhouette, where the viewing ray only grazes the convex part, so a part
// never hides its own outline. The cost depends on the number of parts and
// pieces, not on the image size.
#ifndef QMOCAP_TRACKER_MODEL_HIDDEN_LINES_H_
#define QMOCAP_TRACKER_MODEL_HIDDEN_LINES_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <span>
#include <utility>
#include <vector>

#include "tracker/model/dof.h"
#include "tracker/model/quadric.h"
#include "tracker/model/segment_sweep.h"

namespace qmocap {

// One straight piece of a part's projected outline, in pixels.
struct ContourSegment {
  Eigen::Vector2d a;
  Eigen::Vector2d b;
  int part = -1;  // PartId index
};

// A part's solid in the camera frame, for the ray test.
struct PartSolid {
  bool present = false;         // false: wholly behind the near plane
  bool fully_in_front = false;  // the whole part lies beyond the near plane
  ShapeType type = ShapeType::kCone;
  Eigen::Matrix4d Q_in_camera = Eigen::Matrix4d::Zero();  // < 0 inside
  // Part-frame z of the camera-frame point X: z_row . (X, 1) (cones only).
  Eigen::Vector4d z_row = Eigen::Vector4d::Zero();
  double length = 0.0;
  double z_min = 0.0;  // depth range of the part in the camera frame
  double z_max = 0.0;
  // An axis-aligned box (camera frame) that contains the part.
  Eigen::Vector3d box_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d box_max = Eigen::Vector3d::Zero();
  Eigen::Isometry3d part_from_camera = Eigen::Isometry3d::Identity();
};

// The solid of a part whose quadric in its own frame is `q_in_part`.
PartSolid MakePartSolid(const TruncatedQuadric& q_in_part,
                        const PartShape& shape,
                        const Eigen::Isometry3d& camera_from_part,
                        double near_m);

// Whether some point t x with t_min < t < t_max (x in the camera frame) lies
// strictly inside the solid.
bool RayHitsSolid(const PartSolid& solid, const Eigen::Vector3d& x_in_camera,
                  double t_min, double t_max);

// The parameters u in (0, 1) where the chord a + u (b - a) (camera frame)
// crosses the boundary of the solid (lateral surface between the cap planes,
// or a cap disc); returns how many were written to `u` (at most 4).
int ChordCrossings(const PartSolid& solid, const Eigen::Vector3d& a,
                   const Eigen::Vector3d& b, double* u);

// A piece of outline: its image segment and the 3D chord (camera frame, depth
// >= the near plane) that projects onto it.
struct OutlinePiece {
  Eigen::Vector2d a;
  Eigen::Vector2d b;
  Eigen::Vector3d a_in_camera;
  Eigen::Vector3d b_in_camera;
  int part = -1;
  // Starts exactly where the previous piece (of the same part) ends, as
  // within a sampled arc: visibility can only change there at a cut.
  bool continues = false;
};

enum class IntersectionMethod {
  kPartPairs,   // brute force over piece pairs of parts whose boxes overlap
  kSweep,       // SegmentSweep over all pieces
  kBruteForce,  // every pair (reference)
};

// One sub-piece made by the split: the part [t0, t1] of outline piece
// `parent` (image parameter from a to b), and whether it was kept.
struct SubPiece {
  int parent = -1;
  double t0 = 0.0;
  double t1 = 1.0;
  bool visible = true;
};

class HiddenLineRemover {
 public:
  // Appends the unoccluded sub-pieces of `outline` to `visible` and adds
  // their lengths to `visible_length_px`. `solids` has one entry per part.
  // When `sub_pieces` is given, every sub-piece, kept or not, is appended to
  // it (for tests). Only the parts whose bit is set in `output_parts` (bit p:
  // part p) are split and tested; the others still cut and hide them but get
  // no output of their own, and their visibility is not computed. The output
  // of a part does not depend on which other parts are output.
  void Run(std::span<const OutlinePiece> outline,
           std::span<const PartSolid> solids, double near_m,
           IntersectionMethod method, std::vector<ContourSegment>* visible,
           std::array<double, kNumParts>* visible_length_px,
           std::vector<SubPiece>* sub_pieces = nullptr,
           unsigned output_parts = kAllParts);

  static constexpr unsigned kAllParts = (1u << kNumParts) - 1;

  // The strict intersections found by the last Run (indices into `outline`).
  const std::vector<StrictIntersection>& last_intersections() const {
    return hits_;
  }

 private:
  void FindPartPairs(std::span<const OutlinePiece> outline,
                     unsigned output_parts);
  // Writes to `out` (sized for every piece) the pieces in [begin, end) whose
  // boxes overlap `box` (all of them when !has_box); returns how many.
  int Near(int begin, int end, bool has_box, const Eigen::Vector4d& box,
           std::vector<int>* out);

  std::vector<Eigen::Vector4d> piece_boxes_;  // min x, min y, max x, max y
  std::vector<int> near_p_;
  std::vector<int> near_q_;
  std::vector<int> pair_j_;
  std::vector<Segment2> segments_;
  std::vector<int> groups_;
  std::vector<StrictIntersection> hits_;
  std::vector<std::pair<int, double>> cuts_;  // (piece, t), unordered
  std::vector<int> cut_begin_;  // piece i's cuts: cut_t_[begin[i], begin[i+1])
  std::vector<int> cut_fill_;
  std::vector<double> cut_t_;
  std::vector<SubPiece> run_;
  SegmentSweep sweep_;
  std::array<int, kNumParts + 1> part_begin_{};
  std::array<Eigen::Vector4d, kNumParts> boxes_;  // min x, min y, max x, max y
  std::array<Eigen::Vector4d, kNumParts> occlusion_boxes_;
  std::array<bool, kNumParts> has_box_{};
  std::array<unsigned, kNumParts> occluders_{};  // bit q: q may hide p
  std::array<unsigned, kNumParts> touching_{};   // bit q: 3D boxes overlap
};

}  // namespace qmocap

#endif  // QMOCAP_TRACKER_MODEL_HIDDEN_LINES_H_
