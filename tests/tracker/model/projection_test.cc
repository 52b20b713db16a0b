// The analytic projection (section III) against independent computations:
// projected surface samples of each part, the contour conic of eq. (5), and
// the closed-form rulings of the cone.
#include "tracker/model/projection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "test_scene.h"
#include "tracker/model/error.h"
#include "tracker/model/internal/conic.h"
#include "tracker/model/kinematics.h"
#include "tracker/model/quadric.h"

namespace qmocap {
namespace {

using test::CameraFromPartLookingAt;
using test::CheckSilhouette;
using test::SilhouetteCheck;

constexpr double kTolPx = 0.5;

struct PartProjection {
  OutlineKind kind = OutlineKind::kNone;
  bool closed_form = false;
  std::vector<OutlinePiece> pieces;
  std::vector<ContourSegment> segments;
};

ProjectionOptions FineOptions() {
  ProjectionOptions o;
  o.ellipse_segments = 128;
  o.max_chord_error_px = 0.0;
  return o;
}

PartProjection ProjectOne(const PartShape& shape,
                          const Eigen::Isometry3d& camera_from_part,
                          const ProjectionOptions& options = FineOptions()) {
  PartProjection p;
  p.kind =
      ProjectPartOutline(shape, QuadricInPart(shape), camera_from_part,
                         test::TestK(), options, 0, &p.pieces, &p.closed_form);
  p.segments = test::ToSegments(p.pieces);
  return p;
}

void ExpectAllFinite(const std::vector<OutlinePiece>& pieces) {
  for (const OutlinePiece& s : pieces) {
    ASSERT_TRUE(s.a.allFinite() && s.b.allFinite() &&
                s.a_in_camera.allFinite() && s.b_in_camera.allFinite());
  }
}

// The silhouette check for one part seen from eye (part frame).
void ExpectSilhouetteMatches(const PartShape& shape, const Eigen::Vector3d& eye,
                             const Eigen::Vector3d& target, OutlineKind kind) {
  const Eigen::Isometry3d camera_from_part =
      CameraFromPartLookingAt(eye, target, Eigen::Vector3d(0.3, 1.0, 0.1));
  const PartProjection p = ProjectOne(shape, camera_from_part);
  ExpectAllFinite(p.pieces);
  EXPECT_EQ(p.kind, kind);
  // Eqs. (5)-(10) must do the work; the closed-form rulings are a fallback
  // for cameras within a micrometre of the surface only.
  EXPECT_FALSE(p.closed_form);
  ASSERT_GE(p.pieces.size(), 3u);
  const SilhouetteCheck check =
      CheckSilhouette(shape, camera_from_part, test::TestK(), p.segments);
  EXPECT_LE(check.max_outside_px, kTolPx) << check.Describe();
  EXPECT_LE(check.max_off_hull_px, kTolPx) << check.Describe();
}

TEST(ConeProjection, ConeSeenFromSide) {
  ExpectSilhouetteMatches(test::TestCone(), {1.0, 0.0, 0.15}, {0.0, 0.0, 0.15},
                          OutlineKind::kContourLines);
}

TEST(ConeProjection, CylinderSeenFromSide) {
  ExpectSilhouetteMatches(test::TestCylinder(), {0.8, 0.2, 0.15},
                          {0.0, 0.0, 0.15}, OutlineKind::kContourLines);
}

TEST(ConeProjection, ConeSeenObliquely) {
  ExpectSilhouetteMatches(test::TestCone(), {0.5, 0.3, 0.9}, {0.0, 0.0, 0.15},
                          OutlineKind::kContourLines);
  ExpectSilhouetteMatches(test::TestCone(), {-0.4, 0.2, -0.6}, {0.0, 0.0, 0.15},
                          OutlineKind::kContourLines);
}

TEST(ConeProjection, CylinderSeenObliquely) {
  ExpectSilhouetteMatches(test::TestCylinder(), {0.5, -0.3, 0.9},
                          {0.0, 0.0, 0.15}, OutlineKind::kContourLines);
}

TEST(ConeProjection, EllipticConeSeenObliquely) {
  ExpectSilhouetteMatches(test::TestEllipticCone(), {1.2, 0.8, -0.9},
                          {0.0, 0.0, 0.3}, OutlineKind::kContourLines);
  ExpectSilhouetteMatches(test::TestEllipticCone(), {0.3, 2.0, 0.2},
                          {0.0, 0.0, 0.3}, OutlineKind::kContourLines);
}

// Perspective: the contour lines of a cylinder seen obliquely meet at the
// vanishing point of its axis.
TEST(ConeProjection, CylinderContourLinesConvergeAtAxisVanishingPoint) {
  const Eigen::Isometry3d camera_from_part = CameraFromPartLookingAt(
      {0.6, 0.2, 0.8}, {0.0, 0.0, 0.15}, Eigen::Vector3d::UnitY());
  const PartProjection p = ProjectOne(test::TestCylinder(), camera_from_part);
  ASSERT_EQ(p.kind, OutlineKind::kContourLines);
  // The first two pieces are the generator segments.
  const auto line = [](const OutlinePiece& s) {
    return Eigen::Vector3d(s.a.x(), s.a.y(), 1.0)
        .cross(Eigen::Vector3d(s.b.x(), s.b.y(), 1.0));
  };
  const Eigen::Vector3d vp = line(p.pieces[0]).cross(line(p.pieces[1]));
  const Eigen::Vector3d axis =
      test::TestK() * (camera_from_part.linear() * Eigen::Vector3d::UnitZ());
  ASSERT_GT(std::abs(vp.z()), 1e-12);
  ASSERT_GT(std::abs(axis.z()), 1e-12);
  EXPECT_LT((vp.head<2>() / vp.z() - axis.head<2>() / axis.z()).norm(), 1e-3);
  // And they are not parallel in the image.
  const Eigen::Vector2d d0 = (p.pieces[0].b - p.pieces[0].a).normalized();
  const Eigen::Vector2d d1 = (p.pieces[1].b - p.pieces[1].a).normalized();
  EXPECT_LT(std::abs(d0.dot(d1)), 0.9999);
}

TEST(ConeProjection, CylinderNearlyEndOnOutsideTheCylinder) {
  // 5 cm off the axis of a 4 cm cylinder: two short generator segments.
  ExpectSilhouetteMatches(test::TestCylinder(), {0.05, 0.0, 1.3},
                          {0.0, 0.0, 0.15}, OutlineKind::kContourLines);
}

TEST(ConeProjection, CylinderNearlyEndOnInsideTheCylinder) {
  ExpectSilhouetteMatches(test::TestCylinder(), {0.02, 0.01, 1.3},
                          {0.0, 0.0, 0.15}, OutlineKind::kCapEllipse);
}

TEST(ConeProjection, CylinderSeenExactlyEndOn) {
  const Eigen::Isometry3d camera_from_part = CameraFromPartLookingAt(
      {0.0, 0.0, 1.3}, {0.0, 0.0, 0.15}, Eigen::Vector3d::UnitY());
  const PartProjection p = ProjectOne(test::TestCylinder(), camera_from_part);
  ASSERT_EQ(p.kind, OutlineKind::kCapEllipse);
  // The near cap, a circle of radius f r / 1.0 about the principal point.
  for (const OutlinePiece& s : p.pieces) {
    EXPECT_NEAR((s.a - Eigen::Vector2d(319.5, 239.5)).norm(), 525.0 * 0.04,
                1e-9);
  }
  const SilhouetteCheck check = CheckSilhouette(
      test::TestCylinder(), camera_from_part, test::TestK(), p.segments);
  EXPECT_LE(check.max_outside_px, kTolPx) << check.Describe();
  EXPECT_LE(check.max_off_hull_px, kTolPx) << check.Describe();
}

TEST(ConeProjection, ConeSeenExactlyEndOnFromBeyondTheApex) {
  // The apex of the test cone is at z = 0.75; from z = 1.3 the far, wide cap
  // bounds the image.
  ExpectSilhouetteMatches(test::TestCone(), {0.0, 0.0, 1.3}, {0.0, 0.0, 0.15},
                          OutlineKind::kCapEllipse);
}

TEST(ConeProjection, ConeSeenExactlyEndOnFromBelowTheApex) {
  ExpectSilhouetteMatches(test::TestCone(), {0.0, 0.0, 0.6}, {0.0, 0.0, 0.15},
                          OutlineKind::kCapEllipse);
  ExpectSilhouetteMatches(test::TestCone(), {0.0, 0.0, -0.8}, {0.0, 0.0, 0.15},
                          OutlineKind::kCapEllipse);
}

TEST(ConeProjection, ApexBehindCamera) {
  // Between the narrow cap and the apex, outside the cone: the apex (z = 0.75)
  // is behind the camera, so the contour lines meet behind it.
  const Eigen::Vector3d eye(0.2, 0.0, 0.6);
  const Eigen::Isometry3d camera_from_part =
      CameraFromPartLookingAt(eye, {0.0, 0.0, 0.15}, Eigen::Vector3d::UnitY());
  ASSERT_LT((camera_from_part * Eigen::Vector3d(0.0, 0.0, 0.75)).z(), 0.0);
  ExpectSilhouetteMatches(test::TestCone(), eye, {0.0, 0.0, 0.15},
                          OutlineKind::kContourLines);
}

TEST(ConeProjection, CameraInTheCapPlane) {
  ExpectSilhouetteMatches(test::TestCone(), {0.6, 0.1, 0.0}, {0.0, 0.0, 0.15},
                          OutlineKind::kContourLines);
  ExpectSilhouetteMatches(test::TestCone(), {0.6, 0.1, 0.3}, {0.0, 0.0, 0.15},
                          OutlineKind::kContourLines);
}

TEST(ConeProjection, PartOutsideTheImage) {
  // The part is 60 degrees off the optical axis: its image lies far right of
  // the image but the outline is still exact.
  const Eigen::Vector3d eye(1.0, 0.0, 0.15);
  const Eigen::Vector3d forward = (Eigen::Vector3d(0.0, 0.0, 0.15) - eye);
  const Eigen::Vector3d target =
      eye + Eigen::AngleAxisd(1.05, Eigen::Vector3d::UnitZ()) * forward;
  const Eigen::Isometry3d camera_from_part =
      CameraFromPartLookingAt(eye, target, Eigen::Vector3d::UnitZ());
  const PartProjection p = ProjectOne(test::TestCone(), camera_from_part);
  ASSERT_EQ(p.kind, OutlineKind::kContourLines);
  for (const OutlinePiece& s : p.pieces) {
    EXPECT_FALSE(Camera::Default().InImage(s.a));
  }
  const SilhouetteCheck check = CheckSilhouette(
      test::TestCone(), camera_from_part, test::TestK(), p.segments);
  EXPECT_LE(check.max_outside_px, kTolPx) << check.Describe();
  EXPECT_LE(check.max_off_hull_px, kTolPx) << check.Describe();
}

TEST(ConeProjection, PartWhollyBehindCamera) {
  const Eigen::Isometry3d camera_from_part = CameraFromPartLookingAt(
      {1.0, 0.0, 0.15}, {2.0, 0.0, 0.15}, Eigen::Vector3d::UnitZ());
  for (const PartShape& shape : {test::TestCone(), test::TestEllipsoid()}) {
    const PartProjection p = ProjectOne(shape, camera_from_part);
    EXPECT_EQ(p.kind, OutlineKind::kNone);
    EXPECT_TRUE(p.pieces.empty());
  }
}

TEST(ConeProjection, PartPartlyBehindCamera) {
  // The camera sits beside the middle of the cone looking along its axis: the
  // half with z < 0.15 is behind it.
  const Eigen::Isometry3d camera_from_part = CameraFromPartLookingAt(
      {0.12, 0.0, 0.15}, {0.12, 0.0, 1.0}, Eigen::Vector3d::UnitX());
  const PartShape shape = test::TestCone();
  const ProjectionOptions options = FineOptions();
  const PartProjection p = ProjectOne(shape, camera_from_part, options);
  ASSERT_EQ(p.kind, OutlineKind::kContourLines);
  ASSERT_FALSE(p.pieces.empty());
  ExpectAllFinite(p.pieces);
  const Eigen::Isometry3d part_from_camera = camera_from_part.inverse();
  for (const OutlinePiece& s : p.pieces) {
    for (const Eigen::Vector3d& x : {s.a_in_camera, s.b_in_camera}) {
      EXPECT_GE(x.z(), options.near_m - 1e-12);
      // On the lateral surface (generator, rim) of the part, within its caps.
      const Eigen::Vector3d x_in_part = part_from_camera * x;
      EXPECT_NEAR(test::SurfaceValue(shape, x_in_part), 0.0, 1e-4);
      EXPECT_GE(x_in_part.z(), -1e-9);
      EXPECT_LE(x_in_part.z(), shape.dims.length + 1e-9);
    }
  }
  // Every silhouette point of the closed-form description at depth >= 5 cm
  // lies on the outline: the rulings theta = phi +- acos(r(o_z) / rho) and
  // the rim points where exactly one of the cap disc and the lateral surface
  // faces the camera.
  const PartDims& d = shape.dims;
  const Eigen::Vector3d o = part_from_camera.translation();
  const double slope = (d.radius1 - d.radius0) / d.length;
  const double r_at = d.radius0 + slope * o.z();
  const double rho = std::hypot(o.x(), o.y() / d.aspect);
  const double phi = std::atan2(o.y() / d.aspect, o.x());
  const double alpha = std::acos(r_at / rho);
  std::vector<Eigen::Vector3d> expected;
  for (double theta : {phi + alpha, phi - alpha}) {
    for (int i = 0; i <= 100; ++i) {
      const double z = d.length * i / 100;
      const double r = d.radius0 + slope * z;
      expected.emplace_back(r * std::cos(theta), r * std::sin(theta), z);
    }
  }
  for (int cap = 0; cap < 2; ++cap) {
    const double z = cap == 0 ? 0.0 : d.length;
    const double r = cap == 0 ? d.radius0 : d.radius1;
    const bool cap_front = cap == 0 ? o.z() < 0.0 : o.z() > d.length;
    for (int i = 0; i < 720; ++i) {
      const double theta = 2.0 * std::numbers::pi * i / 720;
      const double f =
          r_at - (o.x() * std::cos(theta) + o.y() * std::sin(theta));
      if (cap_front ? f > 0.0 : f < 0.0) {
        expected.emplace_back(r * std::cos(theta), r * std::sin(theta), z);
      }
    }
  }
  int covered = 0;
  for (const Eigen::Vector3d& x : expected) {
    const Eigen::Vector3d x_in_camera = camera_from_part * x;
    if (x_in_camera.z() < 0.05) continue;
    const Eigen::Vector2d px = (test::TestK() * x_in_camera).hnormalized();
    EXPECT_LT(test::DistanceToSegments(p.segments, px), kTolPx)
        << "silhouette point " << x.transpose() << " not on the outline";
    ++covered;
  }
  EXPECT_GT(covered, 100);
}

TEST(ConeProjection, CameraInsideThePart) {
  for (const PartShape& shape : {test::TestCone(), test::TestEllipsoid()}) {
    const Eigen::Isometry3d camera_from_part = CameraFromPartLookingAt(
        {0.005, 0.0, 0.1}, {0.0, 0.2, 0.1}, Eigen::Vector3d::UnitZ());
    const PartProjection p = ProjectOne(shape, camera_from_part);
    EXPECT_EQ(p.kind, OutlineKind::kNone);
    EXPECT_TRUE(p.pieces.empty());
  }
}

TEST(EllipsoidProjection, ContourMatchesSamples) {
  for (const Eigen::Vector3d& eye :
       {Eigen::Vector3d(0.0, 0.0, 1.5), Eigen::Vector3d(0.7, 0.3, 0.1),
        Eigen::Vector3d(-0.3, -0.2, 0.4), Eigen::Vector3d(0.2, 0.1, 0.1)}) {
    ExpectSilhouetteMatches(test::TestEllipsoid(), eye, {0.0, 0.0, 0.115},
                            OutlineKind::kEllipse);
  }
}

// The outline vertices of an ellipsoid lie on the contour conic of eq. (5).
TEST(EllipsoidProjection, OutlineLiesOnTheContourConicOfEq5) {
  const PartShape shape = test::TestEllipsoid();
  const Eigen::Isometry3d camera_from_part = CameraFromPartLookingAt(
      {0.5, 0.3, 0.6}, {0.0, 0.0, 0.1}, Eigen::Vector3d::UnitY());
  const PartProjection p = ProjectOne(shape, camera_from_part);
  ASSERT_EQ(p.kind, OutlineKind::kEllipse);
  const Eigen::Matrix4d q =
      TransformQuadric(QuadricInPart(shape).Q, camera_from_part.matrix());
  Eigen::Matrix3d c = ContourConic(q);
  c /= c.norm();
  // A point 0.5 px off the conic gives |x^T C x| well above this.
  const Eigen::Matrix3d k_inv = test::TestK().inverse();
  double worst_on = 0.0;
  double best_off = 1e9;
  for (const OutlinePiece& s : p.pieces) {
    const Eigen::Vector3d x = k_inv * Eigen::Vector3d(s.a.x(), s.a.y(), 1.0);
    worst_on = std::max(worst_on, std::abs(x.dot(c * x)));
    const Eigen::Vector2d centre =
        (test::TestK() *
         (camera_from_part * Eigen::Vector3d(0.0, 0.0, shape.dims.length / 2)))
            .hnormalized();
    const Eigen::Vector2d off = s.a + 0.5 * (s.a - centre).normalized();
    const Eigen::Vector3d y = k_inv * Eigen::Vector3d(off.x(), off.y(), 1.0);
    best_off = std::min(best_off, std::abs(y.dot(c * y)));
  }
  EXPECT_LT(worst_on, 1e-12);
  EXPECT_GT(best_off, 100.0 * worst_on);
}

// Pixel distance from p to the image line l (pixel line coordinates).
double LineDistancePx(const Eigen::Vector3d& l, const Eigen::Vector2d& p) {
  return std::abs(l.dot(p.homogeneous())) / l.head<2>().norm();
}

struct SplitErrors {
  double apex_px = 0.0;      // Project()'s generator ends vs closed form
  double adjugate_px = 0.0;  // the adjugate split's lines vs closed form
  double on_conic = 0.0;     // |x^T C x| of the ends, normalised
  int views = 0;
  int closed_form = 0;  // views that needed the closed-form fallback
};

// The generator segments from eqs. (5)-(10) against the closed-form rulings
// of the cone, theta = phi +- acos(r(o_z) / rho), for a camera at `eye`.
void AccumulateSplitErrors(const PartShape& shape, const Eigen::Vector3d& eye,
                           SplitErrors* e) {
  const Eigen::Isometry3d camera_from_part =
      CameraFromPartLookingAt(eye, {0.0, 0.0, 0.15}, eye.unitOrthogonal());
  const PartProjection p = ProjectOne(shape, camera_from_part);
  if (p.kind != OutlineKind::kContourLines) return;
  e->closed_form += p.closed_form ? 1 : 0;
  const PartDims& d = shape.dims;
  const double slope = (d.radius1 - d.radius0) / d.length;
  const double r_at = d.radius0 + slope * eye.z();
  const double rho = std::hypot(eye.x(), eye.y() / d.aspect);
  const double phi = std::atan2(eye.y() / d.aspect, eye.x());
  const double alpha = std::acos(r_at / rho);
  const Eigen::Matrix3d k = test::TestK();
  std::vector<Eigen::Vector2d> expected;
  for (double theta : {phi + alpha, phi - alpha}) {
    for (int cap = 0; cap < 2; ++cap) {
      const double r = cap == 0 ? d.radius0 : d.radius1;
      const Eigen::Vector3d x(r * std::cos(theta),
                              d.aspect * r * std::sin(theta),
                              cap == 0 ? 0.0 : d.length);
      expected.push_back((k * (camera_from_part * x)).hnormalized());
    }
  }
  const Eigen::Matrix4d q =
      TransformQuadric(QuadricInPart(shape).Q, camera_from_part.matrix());
  const Eigen::Matrix3d c = ContourConic(q) / ContourConic(q).norm();
  Eigen::Vector3d l, m;
  ASSERT_TRUE(internal::SplitDegenerateConicAdjugate(c, &l, &m));
  const Eigen::Matrix3d k_inv_t = k.inverse().transpose();
  const Eigen::Vector3d l_px = k_inv_t * l;
  const Eigen::Vector3d m_px = k_inv_t * m;
  for (const Eigen::Vector2d& x : expected) {
    double best = 1e300;
    for (int j = 0; j < 2; ++j) {
      best = std::min(
          {best, (p.pieces[j].a - x).norm(), (p.pieces[j].b - x).norm()});
    }
    e->apex_px = std::max(e->apex_px, best);
    e->adjugate_px =
        std::max(e->adjugate_px,
                 std::min(LineDistancePx(l_px, x), LineDistancePx(m_px, x)));
  }
  const Eigen::Matrix3d k_inv = k.inverse();
  for (int j = 0; j < 2; ++j) {
    for (const Eigen::Vector2d& end : {p.pieces[j].a, p.pieces[j].b}) {
      const Eigen::Vector3d x = (k_inv * end.homogeneous()).normalized();
      e->on_conic = std::max(e->on_conic, std::abs(x.dot(c * x)));
    }
  }
  ++e->views;
}

// The generator segments lie on the line pair of eq. (5) and end where the
// closed-form rulings meet the caps, for random views.
TEST(ConeProjection, ContourLinesMatchClosedFormRulings) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  SplitErrors e;
  for (int trial = 0; trial < 300; ++trial) {
    Eigen::Vector3d eye(n(rng), n(rng), n(rng));
    eye = eye.normalized() * (0.5 + std::abs(n(rng)));
    AccumulateSplitErrors(test::TestCone(), eye, &e);
    AccumulateSplitErrors(test::TestEllipticCone(), eye * 2.0, &e);
  }
  EXPECT_GT(e.views, 400);
  EXPECT_EQ(e.closed_form, 0);
  EXPECT_LT(e.apex_px, 1e-6);
  EXPECT_LT(e.adjugate_px, 1e-6);
  EXPECT_LT(e.on_conic, 1e-9);
  RecordProperty("apex_split_max_px", testing::PrintToString(e.apex_px));
  RecordProperty("adjugate_split_max_px",
                 testing::PrintToString(e.adjugate_px));
}

// Cameras within 1 mm .. 1 um of the cone's surface, outside the part: the
// two tangent planes nearly coincide (C close to rank 1). Both splits stay
// within a fraction of a pixel of the closed-form rulings.
TEST(ConeProjection, CameraAlmostOnTheConeSurface) {
  const PartShape shape = test::TestCone();
  const PartDims& d = shape.dims;
  const double slope = (d.radius1 - d.radius0) / d.length;
  SplitErrors e;
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * std::numbers::pi);
  for (double eps : {1e-3, 1e-5, 1e-7}) {
    for (double z : {-0.6, -0.2, 0.45, 0.6}) {
      const double theta = angle(rng);
      const double r = d.radius0 + slope * z + eps;
      const Eigen::Vector3d eye(r * std::cos(theta), r * std::sin(theta), z);
      const PartProjection p = ProjectOne(
          shape,
          CameraFromPartLookingAt(eye, {0.0, 0.0, 0.15}, eye.unitOrthogonal()));
      ExpectAllFinite(p.pieces);
      AccumulateSplitErrors(shape, eye, &e);
    }
  }
  EXPECT_GE(e.views, 8);
  EXPECT_LT(e.apex_px, 1e-3);
  EXPECT_LT(e.adjugate_px, 1e-3);
  RecordProperty("closed_form_fallbacks", e.closed_form);
  RecordProperty("apex_split_max_px", testing::PrintToString(e.apex_px));
  RecordProperty("adjugate_split_max_px",
                 testing::PrintToString(e.adjugate_px));
}

// Random poses over the joint limits and random cameras: every part wholly in
// front of the camera matches its projected samples.
TEST(ModelProjection, RandomPosesMatchProjectedSamples) {
  const Model model;
  const auto shapes = model.Shapes();
  ProjectionOptions options = FineOptions();
  options.hidden_lines = false;
  ModelProjector projector(model, options);
  ProjectedModel out;
  std::mt19937_64 rng(42);
  int checked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Pose pose = test::RandomPose(model, rng);
    const Camera camera = test::RandomCamera(rng);
    const Kinematics kin = ForwardKinematics(model, pose);
    projector.Project(kin, camera, &out);
    EXPECT_EQ(projector.last_closed_form_fallbacks(), 0) << "trial " << trial;
    for (int part = 0; part < kNumParts; ++part) {
      if (!projector.last_solids()[part].fully_in_front) continue;
      std::vector<ContourSegment> segments;
      for (const ContourSegment& s : out.outline) {
        if (s.part == part) segments.push_back(s);
      }
      const Eigen::Isometry3d camera_from_part =
          camera.camera_from_world * kin.world_from_part[part];
      const SilhouetteCheck check =
          CheckSilhouette(shapes[part], camera_from_part, camera.K, segments);
      EXPECT_LE(check.max_outside_px, kTolPx)
          << "trial " << trial << " part " << part << " " << check.Describe();
      EXPECT_LE(check.max_off_hull_px, kTolPx)
          << "trial " << trial << " part " << part << " " << check.Describe();
      ++checked;
    }
  }
  EXPECT_GT(checked, 250);
}

// No NaN ever leaves Project(), whatever the pose and camera, including
// cameras inside a part or right on its surface.
TEST(ModelProjection, NoNaNForRandomPosesAndCameras) {
  const Model model;
  ModelProjector projector(model);
  ProjectedModel out;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  for (int trial = 0; trial < 3000; ++trial) {
    const Pose pose = test::RandomPose(model, rng);
    Camera camera = trial % 3 == 0 ? test::RandomCamera(rng, 0.0, 0.8)
                                   : test::RandomCamera(rng, 0.8, 5.0);
    if (trial % 7 == 0) {
      // Right at a joint or a part's end.
      const Kinematics kin = ForwardKinematics(model, pose);
      const Eigen::Vector3d eye = kin.arms[trial % 2].elbow;
      camera = Camera::LookAt(640, 480, 525.0, eye,
                              eye + Eigen::Vector3d(u(rng), u(rng), 1.0),
                              Eigen::Vector3d::UnitY());
    }
    const Kinematics kin = ForwardKinematics(model, pose);
    projector.Project(kin, camera, &out);
    for (const auto* list : {&out.outline, &out.visible}) {
      for (const ContourSegment& s : *list) {
        ASSERT_TRUE(s.a.allFinite() && s.b.allFinite()) << "trial " << trial;
        ASSERT_GE(s.part, 0);
        ASSERT_LT(s.part, kNumParts);
      }
    }
    for (int p = 0; p < kNumParts; ++p) {
      ASSERT_TRUE(std::isfinite(out.visible_length_px[p]));
      ASSERT_LE(out.visible_length_px[p],
                out.outline_length_px[p] * (1 + 1e-9) + 1e-9);
    }
  }
}

// A projector reuses the projection of parts that did not move relative to
// the camera (the torso and head between particles); its output must be
// exactly that of a fresh projector, also when the arms, the camera's pose or
// its K change between calls.
TEST(ModelProjection, ReusedProjectorMatchesAFreshOne) {
  const Model model;
  ModelProjector reused(model);
  ProjectedModel a, b;
  std::mt19937_64 rng(11);
  Camera camera = Camera::Default();
  Pose pose = test::RandomPose(model, rng);
  for (int trial = 0; trial < 400; ++trial) {
    if (trial % 50 == 49) camera = test::RandomCamera(rng, 1.5, 4.0);
    if (trial % 50 == 24) camera.K(0, 0) *= 1.01;
    // Most calls move one arm only, as between particles of a partition.
    const Pose other = test::RandomPose(model, rng);
    for (int d = 0; d < kNumDofs; ++d) {
      if (trial % 3 == 0 || (d < kDofsPerArm) == (trial % 2 == 0)) {
        pose[d] = other[d];
      }
    }
    const Kinematics kin = ForwardKinematics(model, pose);
    reused.Project(kin, camera, &a);
    ModelProjector fresh(model);
    fresh.Project(kin, camera, &b);
    ASSERT_EQ(a.visible.size(), b.visible.size()) << "trial " << trial;
    for (std::size_t i = 0; i < a.visible.size(); ++i) {
      ASSERT_EQ(a.visible[i].a, b.visible[i].a) << "trial " << trial;
      ASSERT_EQ(a.visible[i].b, b.visible[i].b) << "trial " << trial;
      ASSERT_EQ(a.visible[i].part, b.visible[i].part);
    }
    ASSERT_EQ(a.outline.size(), b.outline.size());
    ASSERT_EQ(a.outline_length_px, b.outline_length_px);
    ASSERT_EQ(a.visible_length_px, b.visible_length_px);
    ASSERT_EQ(reused.last_kinds(), fresh.last_kinds());
  }
}

// Projecting only some parts' visible pieces (the tracker samples the arms
// only) gives exactly those parts' pieces of the full projection, in the same
// order, and nothing for the others; the outline stays complete.
TEST(ModelProjection, OutputPartsSelectExactlyThosePartsPieces) {
  const Model model;
  ModelProjector full(model);
  ModelProjector some(model);
  ProjectedModel a, b;
  std::mt19937_64 rng(12);
  Camera camera = Camera::Default();
  int compared = 0;
  for (int trial = 0; trial < 300; ++trial) {
    if (trial % 60 == 59) camera = test::RandomCamera(rng, 1.5, 4.0);
    const unsigned mask = trial % 4 == 0   ? 0xfcu  // both arms
                          : trial % 4 == 1 ? 0x1cu  // the right arm
                          : trial % 4 == 2
                              ? 0x03u  // torso and head
                              : static_cast<unsigned>(rng() & 0xffu);
    const Kinematics kin =
        ForwardKinematics(model, test::RandomPose(model, rng));
    full.Project(kin, camera, &a);
    some.Project(kin, camera, &b, mask);
    std::vector<ContourSegment> expected;
    for (const ContourSegment& s : a.visible) {
      if ((mask >> s.part) & 1u) expected.push_back(s);
    }
    ASSERT_EQ(b.visible.size(), expected.size()) << "trial " << trial;
    for (std::size_t i = 0; i < expected.size(); ++i) {
      ASSERT_EQ(b.visible[i].a, expected[i].a) << "trial " << trial;
      ASSERT_EQ(b.visible[i].b, expected[i].b) << "trial " << trial;
      ASSERT_EQ(b.visible[i].part, expected[i].part);
    }
    compared += static_cast<int>(expected.size());
    for (int p = 0; p < kNumParts; ++p) {
      EXPECT_EQ(b.visible_length_px[p],
                ((mask >> p) & 1u) ? a.visible_length_px[p] : 0.0);
    }
    ASSERT_EQ(b.outline.size(), a.outline.size());
    ASSERT_EQ(b.outline_length_px, a.outline_length_px);
  }
  EXPECT_GT(compared, 3000);
}

// Without the outline copy (as the tracker's weighting asks), the visible
// pieces and every length are the same bit for bit, with and without hidden
// lines; the flag survives Clear.
TEST(ModelProjection, WithoutTheOutlineCopyTheRestIsUnchanged) {
  const Model model;
  for (bool hidden : {true, false}) {
    ProjectionOptions options;
    options.hidden_lines = hidden;
    ModelProjector with(model, options);
    ModelProjector without(model, options);
    ProjectedModel a, b;
    b.with_outline = false;
    std::mt19937_64 rng(31);
    const Camera camera = Camera::Default();
    for (int trial = 0; trial < 100; ++trial) {
      const unsigned mask =
          trial % 2 == 0 ? 0xfcu : HiddenLineRemover::kAllParts;
      const Kinematics kin =
          ForwardKinematics(model, test::RandomPose(model, rng));
      with.Project(kin, camera, &a, mask);
      without.Project(kin, camera, &b, mask);
      ASSERT_FALSE(a.outline.empty());
      ASSERT_TRUE(b.outline.empty());
      ASSERT_FALSE(b.with_outline);
      ASSERT_EQ(b.visible.size(), a.visible.size()) << "trial " << trial;
      for (std::size_t i = 0; i < a.visible.size(); ++i) {
        ASSERT_EQ(b.visible[i].a, a.visible[i].a) << "trial " << trial;
        ASSERT_EQ(b.visible[i].b, a.visible[i].b) << "trial " << trial;
        ASSERT_EQ(b.visible[i].part, a.visible[i].part);
      }
      ASSERT_EQ(b.outline_length_px, a.outline_length_px);
      ASSERT_EQ(b.visible_length_px, a.visible_length_px);
    }
  }
}

TEST(ModelProjection, DefaultViewHasEveryPart) {
  const Model model;
  ModelProjector projector(model);
  ProjectedModel out;
  projector.Project(ForwardKinematics(model, Pose::Zero()), Camera::Default(),
                    &out);
  for (int p = 0; p < kNumParts; ++p) {
    EXPECT_GT(out.visible_length_px[p], 20.0) << kPartNames[p];
    EXPECT_GT(out.outline_length_px[p], 20.0) << kPartNames[p];
  }
  EXPECT_EQ(projector.last_kinds()[0], OutlineKind::kContourLines);
  EXPECT_EQ(projector.last_kinds()[1], OutlineKind::kEllipse);
}

TEST(ProjectionOptions, CheckNamesTheField) {
  ProjectionOptions o;
  o.ellipse_segments = 2;
  try {
    o.Check();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ellipse_segments"),
              std::string::npos);
  }
  o = {};
  o.near_m = -1.0;
  EXPECT_THROW(o.Check(), InputError);
}

}  // namespace
}  // namespace qmocap
