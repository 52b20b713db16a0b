#include "tracker/pf/priors.h"

#include <algorithm>
#include <cmath>

#include "tracker/model/error.h"

namespace qmocap::pf {
namespace {

struct Capsule {
  Eigen::Vector3d a, b;
  double r;
};

Capsule CapsuleOf(const std::array<PartShape, kNumParts>& shapes,
                  const Kinematics& kin, PartId part) {
  const PartShape& s = shapes[Index(part)];
  const Eigen::Isometry3d& T = kin.world_from_part[Index(part)];
  Capsule c;
  c.a = T.translation();
  c.b = T * Eigen::Vector3d(0.0, 0.0, s.dims.length);
  c.r = std::max(s.dims.radius0,
                 s.type == ShapeType::kCone ? s.dims.radius1 : s.dims.radius0);
  return c;
}

// Whether a sphere (x, r) enters the torso's elliptic truncated cone deeper
// than `margin`.
bool HitsTorso(const Model& model, const Eigen::Isometry3d& torso_from_world,
               const Eigen::Vector3d& x_in_world, double r, double margin) {
  const Eigen::Vector3d x = torso_from_world * x_in_world;
  const PartDims& d = model.torso.body;
  if (x.z() < 0.0 || x.z() > d.length) return false;
  const double a = d.radius0 + (d.radius1 - d.radius0) * x.z() / d.length;
  const double ra = a + r - margin, rb = d.aspect * a + r - margin;
  if (ra <= 0.0 || rb <= 0.0) return false;
  return (x.x() / ra) * (x.x() / ra) + (x.y() / rb) * (x.y() / rb) < 1.0;
}

bool HitsHead(const Model& model, const Eigen::Isometry3d& head_from_world,
              const Eigen::Vector3d& x_in_world, double r, double margin) {
  const Eigen::Vector3d x = head_from_world * x_in_world;
  const PartDims& d = model.head.body;
  const double half = 0.5 * d.length;
  const double ra = d.radius0 + r - margin,
               rb = d.aspect * d.radius0 + r - margin, rc = half + r - margin;
  if (ra <= 0.0 || rb <= 0.0 || rc <= 0.0) return false;
  const double z = x.z() - half;
  return (x.x() / ra) * (x.x() / ra) + (x.y() / rb) * (x.y() / rb) +
             (z / rc) * (z / rc) <
         1.0;
}

}  // namespace

void StabilisationOptions::Check(const std::string& source) const {
  if (!std::isfinite(k_s) || k_s < 0.0) {
    throw InputError(source, "prior.k_s", "must be finite and >= 0");
  }
  if (!std::isfinite(extension_k) || extension_k < 0.0) {
    throw InputError(source, "prior.extension_k", "must be finite and >= 0");
  }
  for (int d = 0; d < kNumDofs; ++d) {
    if (!std::isfinite(dof_weight[d]) || dof_weight[d] < 0.0) {
      throw InputError(source, "prior.dof_weight." + std::string(kDofNames[d]),
                       "must be finite and >= 0");
    }
  }
}

void CollisionOptions::Check(const std::string& source) const {
  if (!std::isfinite(margin_m) || margin_m < 0.0) {
    throw InputError(source, "collision.margin_m", "must be finite and >= 0");
  }
  if (torso_samples < 2 || torso_samples > 64) {
    throw InputError(source, "collision.samples", "must be in [2, 64]");
  }
}

double StabilisationCost(const Pose& pose, const Pose& x_def,
                         const std::array<bool, kNumDofs>& fixed, double k_s,
                         const std::array<double, kNumDofs>& weight) {
  double sum = 0.0;
  for (int d = 0; d < kNumDofs; ++d) {
    if (fixed[d]) continue;
    const double e = x_def[d] - pose[d];
    sum += weight[d] * e * e;
  }
  return k_s * sum;
}

namespace {

// Flexion moves the elbow forward (flex > 0) or back as long as the arm is
// not raised sideways; above the shoulder (abd > 90 deg, cos abd < 0) the
// sense flips.
double BackAngle(double flex, double cos_abd) {
  return cos_abd >= 0.0 ? -flex : flex;
}

}  // namespace

double ExtensionAngle(const Pose& pose, Side side) {
  return BackAngle(pose[FirstDof(side)], std::cos(pose[FirstDof(side) + 1]));
}

double ExtensionAllowance(const StabilisationOptions& options,
                          const Pose& initial, Side side) {
  return options.extension_from_init
             ? std::max(0.0, ExtensionAngle(initial, side))
             : 0.0;
}

double ExtensionCost(const Pose& pose, Side side, double extension_k,
                     double allowance) {
  const double flex = pose[FirstDof(side)];
  const double abd = pose[FirstDof(side) + 1];
  // Near abd = 90 deg flexion only turns the upper arm about its own axis
  // (the elbow moves by |cos abd| per radian), so the charge fades out from
  // |cos abd| = kFadeFrom (abd 60 or 120 deg) to zero there.
  constexpr double kFadeFrom = 0.5;
  const double c = std::cos(abd);
  const double back = BackAngle(flex, c) - allowance;
  if (!(back > 0.0)) return 0.0;
  const double fade = std::min(1.0, std::abs(c) / kFadeFrom);
  return extension_k * fade * fade * back * back;
}

double SegmentDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                       const Eigen::Vector3d& q0, const Eigen::Vector3d& q1) {
  // Closest points of two segments (Ericson, Real-Time Collision Detection
  // 5.1.9).
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kEps = 1e-12;
  double s = 0.0, t = 0.0;
  if (a <= kEps && e <= kEps) return r.norm();
  if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > kEps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p0 + s * d1) - (q0 + t * d2)).norm();
}

bool InCollision(const Model& model, const Kinematics& kin,
                 const CollisionOptions& options, CollisionKind* kind) {
  const double m = options.margin_m;
  auto hit = [kind](CollisionKind k) {
    if (kind != nullptr) *kind = k;
    return true;
  };
  if (kind != nullptr) *kind = CollisionKind::kNone;
  const std::array<PartShape, kNumParts> shapes = model.Shapes();
  std::array<std::array<Capsule, 3>, 2> arms;
  for (Side s : kSides) {
    arms[static_cast<int>(s)] = {CapsuleOf(shapes, kin, UpperArm(s)),
                                 CapsuleOf(shapes, kin, Forearm(s)),
                                 CapsuleOf(shapes, kin, Hand(s))};
  }
  // Arm against arm.
  for (const Capsule& p : arms[0]) {
    for (const Capsule& q : arms[1]) {
      if (SegmentDistance(p.a, p.b, q.a, q.b) < p.r + q.r - m) {
        return hit(CollisionKind::kArmArm);
      }
    }
  }
  const Eigen::Isometry3d torso_from_world =
      kin.world_from_part[Index(PartId::kTorso)].inverse();
  const Eigen::Isometry3d head_from_world =
      kin.world_from_part[Index(PartId::kHead)].inverse();
  // Bounds that skip the sampled tests of a capsule that cannot pass them:
  // a point that HitsTorso accepts lies within torso_reach + r - m of the
  // torso's axis segment, one that HitsHead accepts within head_reach + r - m
  // of the head's centre. The samples lie on the capsule's segment, so a
  // segment farther away than that (by more than rounding) has none that hit.
  constexpr double kSlack = 1e-9;
  const PartDims& torso = model.torso.body;
  const PartDims& head = model.head.body;
  const Eigen::Isometry3d& world_from_torso =
      kin.world_from_part[Index(PartId::kTorso)];
  const Eigen::Vector3d torso_bottom = world_from_torso.translation();
  const Eigen::Vector3d torso_top =
      world_from_torso * Eigen::Vector3d(0.0, 0.0, torso.length);
  const double torso_reach =
      std::max(torso.radius0, torso.radius1) * std::max(1.0, torso.aspect);
  const Eigen::Vector3d head_centre =
      kin.world_from_part[Index(PartId::kHead)] *
      Eigen::Vector3d(0.0, 0.0, 0.5 * head.length);
  const double head_reach =
      std::max({head.radius0, head.aspect * head.radius0, 0.5 * head.length});
  const int n = options.torso_samples;
  for (const auto& arm : arms) {
    for (int k = 0; k < 3; ++k) {
      const Capsule& c = arm[k];
      const bool near_torso =
          k > 0 && SegmentDistance(c.a, c.b, torso_bottom, torso_top) <
                       torso_reach + c.r - m + kSlack;
      const bool near_head =
          SegmentDistance(c.a, c.b, head_centre, head_centre) <
          head_reach + c.r - m + kSlack;
      if (!near_torso && !near_head) continue;
      for (int i = 0; i < n; ++i) {
        const double t = static_cast<double>(i) / (n - 1);
        const Eigen::Vector3d x = c.a + t * (c.b - c.a);
        // The upper arm meets the torso at the shoulder: adjacent, skipped.
        if (near_torso && HitsTorso(model, torso_from_world, x, c.r, m)) {
          return hit(CollisionKind::kArmTorso);
        }
        if (near_head && HitsHead(model, head_from_world, x, c.r, m)) {
          return hit(CollisionKind::kArmHead);
        }
      }
    }
  }
  return false;
}

}  // namespace qmocap::pf
