#include "tracker/pf/camera_pose.h"

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "tracker/model/error.h"
#include "tracker/model/kinematics.h"

namespace qmocap::pf {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Closer than this (metres) to the camera plane counts as behind it.
constexpr double kMinDepth = 0.05;
// The shoulder width is fitted only when 1 px of error on the joints moves
// it by less than this (relative): seen from the side the shoulders are too
// close together in the image to say (a 1 px error gave up to 11 %).
constexpr double kMaxShoulderSd = 0.02;

// The camera pose (camera_from_world = (r, t)), the factors on the upper
// arm, forearm and hand lengths and the shoulder width, and the arms' pose.
struct Params {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Vector4d scale = Eigen::Vector4d::Ones();
  Pose pose = Pose::Zero();
};

struct Problem {
  const Model* model = nullptr;
  Pose pose = Pose::Zero();
  std::vector<JointPixel> joints;
  Eigen::Matrix3d K;
  bool camera_free = true;
  std::array<bool, 4> scale_free{};
  // Free DOFs of the pose, held near `pose` by a Gaussian prior of
  // deviation `pose_sd` (radians): each adds the residual
  // (x - pose) / pose_sd, in the units of a pixel residual.
  std::array<bool, kNumDofs> pose_free{};
  double pose_sd = 1.0;
  // With length_sd > 0 the free scales are held near 1 the same way.
  double length_sd = 0.0;
  // The camera's tilt and roll (with sd > 0) and pan (where given) held near
  // level's while the camera is free.
  std::optional<LevelPrior> level;

  int NumLevelPriors() const {
    if (!camera_free || !level) return 0;
    return (level->sd > 0.0 ? 2 : 0) + (level->pan ? 1 : 0);
  }
  // The joints' body-frame positions while the lengths and pose are fixed.
  std::vector<Eigen::Vector3d> world;

  bool ShapeFree() const { return NumScaleFree() + NumPoseFree() > 0; }
  int NumPoseFree() const {
    return static_cast<int>(
        std::count(pose_free.begin(), pose_free.end(), true));
  }
  int NumScalePriors() const { return length_sd > 0.0 ? NumScaleFree() : 0; }
  int NumResiduals() const {
    return 2 * static_cast<int>(joints.size()) + NumPoseFree() +
           NumScalePriors() + NumLevelPriors();
  }
  int NumScaleFree() const {
    return static_cast<int>(
        std::count(scale_free.begin(), scale_free.end(), true));
  }
  int NumFree() const {
    return (camera_free ? 6 : 0) + NumScaleFree() + NumPoseFree();
  }
};

// `model` with its upper arm, forearm and hand lengths and shoulder width
// multiplied by `scale`.
Model Scaled(const Model& model, const Eigen::Vector4d& scale) {
  Model scaled = model;
  scaled.shoulder_half_width *= scale[3];
  for (ArmDims& arm : scaled.arms) {
    arm.upper_arm.length *= scale[0];
    arm.forearm.length *= scale[1];
    arm.hand.length *= scale[2];
  }
  return scaled;
}

std::vector<Eigen::Vector3d> JointPositions(const Model& model,
                                            const Pose& pose,
                                            std::span<const JointPixel> joints,
                                            const Eigen::Vector4d& scale) {
  const Kinematics kin = ForwardKinematics(Scaled(model, scale), pose);
  std::vector<Eigen::Vector3d> out;
  for (const JointPixel& j : joints) {
    out.push_back(JointOf(kin.arms[static_cast<int>(j.side)], j.joint));
  }
  return out;
}

// Residuals (2 per joint, pixels, then those of the pose's, the lengths' and
// the camera's priors); false when a joint is not in front of the camera.
bool Residuals(const Problem& p, const Params& x, Eigen::VectorXd* res) {
  const std::vector<Eigen::Vector3d> world =
      p.ShapeFree() ? JointPositions(*p.model, x.pose, p.joints, x.scale)
                    : p.world;
  res->resize(p.NumResiduals());
  for (std::size_t i = 0; i < world.size(); ++i) {
    const Eigen::Vector3d c = x.r * world[i] + x.t;
    if (!(c.z() > kMinDepth)) return false;
    const Eigen::Vector3d h = p.K * c;
    (*res)[2 * i] = h.x() / h.z() - p.joints[i].px.x();
    (*res)[2 * i + 1] = h.y() / h.z() - p.joints[i].px.y();
  }
  int k = 2 * static_cast<int>(world.size());
  for (int d = 0; d < kNumDofs; ++d) {
    if (p.pose_free[d]) (*res)[k++] = (x.pose[d] - p.pose[d]) / p.pose_sd;
  }
  if (p.length_sd > 0.0) {
    for (int i = 0; i < 4; ++i) {
      if (p.scale_free[i]) (*res)[k++] = (x.scale[i] - 1.0) / p.length_sd;
    }
  }
  if (p.NumLevelPriors() > 0) {
    // Rows of r: the camera's x (image right) and z (optical axis) in the
    // world; world up is +y.
    const double tilt = std::asin(std::clamp(-x.r(2, 1), -1.0, 1.0));
    const double roll = std::asin(std::clamp(x.r(0, 1), -1.0, 1.0));
    if (p.level->sd > 0.0) {
      (*res)[k++] = (tilt - p.level->tilt) / p.level->sd;
      (*res)[k++] = (roll - p.level->roll) / p.level->sd;
    }
    if (p.level->pan) {
      const double pan = std::atan2(-x.r(2, 0), -x.r(2, 2));
      // The difference wrapped into (-pi, pi].
      const double d =
          std::remainder(pan - *p.level->pan, 2.0 * std::numbers::pi);
      (*res)[k++] = d / p.level->pan_sd;
    }
  }
  return true;
}

Eigen::Matrix3d Exp(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

// `x` moved by `d` over the free parameters: the rotation as a left
// increment exp(w) r, then t, then the free scales and the free DOFs in
// order.
Params Step(const Problem& p, const Params& x, const Eigen::VectorXd& d) {
  Params y = x;
  int k = 0;
  if (p.camera_free) {
    y.r = Exp(d.segment<3>(0)) * x.r;
    y.t = x.t + d.segment<3>(3);
    k = 6;
  }
  for (int i = 0; i < 4; ++i) {
    if (p.scale_free[i]) y.scale[i] = x.scale[i] + d[k++];
  }
  for (int i = 0; i < kNumDofs; ++i) {
    if (p.pose_free[i]) y.pose[i] = x.pose[i] + d[k++];
  }
  return y;
}

// The residuals' derivatives over the free parameters at `x` (central
// differences); false when a step puts a joint behind the camera.
bool Jacobian(const Problem& p, const Params& x, Eigen::MatrixXd* jac) {
  constexpr double kStep = 1e-6;
  const int n = p.NumFree();
  jac->resize(p.NumResiduals(), n);
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
    d[k] = kStep;
    Eigen::VectorXd plus, minus;
    if (!Residuals(p, Step(p, x, d), &plus) ||
        !Residuals(p, Step(p, x, -d), &minus)) {
      return false;
    }
    jac->col(k) = (plus - minus) / (2.0 * kStep);
  }
  return true;
}

// The standard deviation of each free scale when every joint coordinate has
// an error of 1 px (sd 1, independent) and the priors their deviations, from
// the Gauss-Newton covariance (J^T J)^-1 at the fit; NaN for a scale that is
// not free, infinity when the joints do not determine it.
std::array<double, 4> ScaleSd(const Problem& p, const Params& x) {
  std::array<double, 4> sd;
  sd.fill(std::numeric_limits<double>::quiet_NaN());
  Eigen::MatrixXd jac;
  if (!Jacobian(p, x, &jac)) return sd;
  const Eigen::MatrixXd jtj = jac.transpose() * jac;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(jtj);
  const bool invertible = lu.isInvertible();
  const Eigen::MatrixXd cov =
      invertible ? Eigen::MatrixXd(lu.inverse()) : Eigen::MatrixXd();
  int k = p.camera_free ? 6 : 0;
  for (int i = 0; i < 4; ++i) {
    if (!p.scale_free[i]) continue;
    sd[i] = invertible ? std::sqrt(std::max(0.0, cov(k, k))) : kInf;
    ++k;
  }
  return sd;
}

// Levenberg-Marquardt from `x`; returns the sum of squared residuals
// (infinity when the start has a joint behind the camera).
double Refine(const Problem& p, Params* x) {
  Eigen::VectorXd res, trial;
  if (!Residuals(p, *x, &res)) return kInf;
  double cost = res.squaredNorm();
  double lambda = 1e-3;
  const int m = static_cast<int>(res.size());
  const int n = p.NumFree();
  Eigen::MatrixXd jac(m, n);
  for (int iter = 0; iter < 200; ++iter) {
    if (!Jacobian(p, *x, &jac)) break;
    const Eigen::MatrixXd jtj = jac.transpose() * jac;
    const Eigen::VectorXd jtr = jac.transpose() * res;
    bool improved = false;
    while (lambda < 1e12) {
      Eigen::MatrixXd a = jtj;
      a.diagonal() += lambda * (jtj.diagonal().array() + 1e-9).matrix();
      const Eigen::VectorXd step = a.ldlt().solve(-jtr);
      const Params next = Step(p, *x, step);
      if (step.allFinite() && Residuals(p, next, &trial) &&
          trial.squaredNorm() < cost) {
        const double gain = cost - trial.squaredNorm();
        *x = next;
        res = trial;
        cost = trial.squaredNorm();
        lambda = std::max(1e-9, lambda * 0.3);
        improved = true;
        if (gain < 1e-12 * (1.0 + cost)) return cost;
        break;
      }
      lambda *= 10.0;
    }
    if (!improved) break;
  }
  return cost;
}

// The joints' RMS error in pixels, without the priors' residuals.
double PixelRms(const Problem& p, const Params& x) {
  Eigen::VectorXd res;
  Residuals(p, x, &res);
  const int n = static_cast<int>(p.joints.size());
  return std::sqrt(res.head(2 * n).squaredNorm() / n);
}

// The largest residual and its joint.
void Worst(const Problem& p, const Params& x, double* max_px, int* worst) {
  Eigen::VectorXd res;
  *max_px = 0.0;
  *worst = -1;
  if (!Residuals(p, x, &res)) return;
  for (int i = 0; i < static_cast<int>(p.joints.size()); ++i) {
    const double e = res.segment<2>(2 * i).norm();
    if (e > *max_px) {
      *max_px = e;
      *worst = i;
    }
  }
}

double RotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a * b.transpose()).angle();
}

}  // namespace

std::string JointPixelName(Side side, int joint) {
  return std::string(side == Side::kRight ? "r_" : "l_") +
         std::string(kJointNames[joint]);
}

CameraPoseFit FitCameraPose(const Model& model, const Pose& pose,
                            const Camera& intrinsics,
                            std::span<const JointPixel> joints,
                            const std::string& source, const std::string& field,
                            const std::optional<LevelPrior>& level) {
  if (joints.size() < 4) {
    throw InputError(source, field,
                     "needs at least 4 joints to place the camera, got " +
                         std::to_string(joints.size()));
  }
  Problem p;
  p.model = &model;
  p.pose = pose;
  p.joints.assign(joints.begin(), joints.end());
  p.K = intrinsics.K;
  p.level = level;
  p.world = JointPositions(model, pose, joints, Eigen::Vector4d::Ones());
  const int n = static_cast<int>(p.world.size());
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& x : p.world) centroid += x;
  centroid /= n;
  Eigen::MatrixXd spread(n, 3);
  for (int i = 0; i < n; ++i)
    spread.row(i) = (p.world[i] - centroid).transpose();
  const Eigen::Vector3d sv =
      Eigen::JacobiSVD<Eigen::MatrixXd>(spread).singularValues();
  if (sv[1] < 0.02) {
    throw InputError(source, field,
                     "the joints given lie on one line at this pose (they "
                     "span " +
                         std::to_string(sv[1]) +
                         " m across it); give joints of both arms or of a bent "
                         "arm");
  }
  // Distance from the image scale: focal length times the joints' spread in
  // space over their spread in the image (median over pairs).
  std::vector<double> ratios;
  for (int i = 0; i < n; ++i) {
    for (int k = i + 1; k < n; ++k) {
      const double d2 = (p.joints[i].px - p.joints[k].px).norm();
      if (d2 > 3.0) {
        ratios.push_back(intrinsics.K(0, 0) * (p.world[i] - p.world[k]).norm() /
                         d2);
      }
    }
  }
  double reach = 0.0;
  for (const auto& x : p.world) reach = std::max(reach, (x - centroid).norm());
  double distance = 2.5;
  if (!ratios.empty()) {
    std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2,
                     ratios.end());
    distance = ratios[ratios.size() / 2];
  }
  distance = std::max(distance, 2.0 * reach + 0.2);

  struct Fit {
    double cost;
    Eigen::Matrix3d r;
    Eigen::Vector3d t;
  };
  std::vector<Fit> fits;
  constexpr double kDeg = std::numbers::pi / 180.0;
  for (int azimuth = 0; azimuth < 360; azimuth += 45) {
    for (const int elevation : {-30, 0, 30, 60}) {
      const double a = azimuth * kDeg;
      const double e = elevation * kDeg;
      const Eigen::Vector3d eye =
          centroid + distance * Eigen::Vector3d(std::sin(a) * std::cos(e),
                                                std::sin(e),
                                                std::cos(a) * std::cos(e));
      const Camera start =
          Camera::LookAt(intrinsics.width, intrinsics.height, 1.0, eye,
                         centroid, Eigen::Vector3d::UnitY());
      Params x;
      x.r = start.camera_from_world.linear();
      x.t = start.camera_from_world.translation();
      // Centre the joints where the image has them before refining.
      Eigen::Vector2d mean_px = Eigen::Vector2d::Zero();
      for (const JointPixel& j : p.joints) mean_px += j.px;
      mean_px /= n;
      const Eigen::Vector3d ray =
          p.K.inverse() * Eigen::Vector3d(mean_px.x(), mean_px.y(), 1.0);
      x.t += (ray / ray.z() * distance) - Eigen::Vector3d(0, 0, distance);
      const double cost = Refine(p, &x);
      if (std::isfinite(cost)) fits.push_back({cost, x.r, x.t});
    }
  }
  if (fits.empty()) {
    throw InputError(source, field,
                     "no camera pose puts every joint in front of the camera");
  }
  std::sort(fits.begin(), fits.end(),
            [](const Fit& a, const Fit& b) { return a.cost < b.cost; });
  CameraPoseFit out;
  out.camera_from_world.linear() = fits[0].r;
  out.camera_from_world.translation() = fits[0].t;
  const auto rms_px = [&](const Fit& fit) {
    Params x;
    x.r = fit.r;
    x.t = fit.t;
    return PixelRms(p, x);
  };
  out.rms_px = rms_px(fits[0]);
  out.runner_up_rms_px = kInf;
  for (std::size_t i = 1; i < fits.size(); ++i) {
    if (RotationAngle(fits[i].r, fits[0].r) > 10.0 * kDeg) {
      out.runner_up_rms_px = rms_px(fits[i]);
      break;
    }
  }
  Params best;
  best.r = fits[0].r;
  best.t = fits[0].t;
  Worst(p, best, &out.max_px, &out.worst);
  return out;
}

JointFit FitToJoints(const Model& model, const Pose& pose, const Camera& camera,
                     const JointFitOptions& options,
                     std::span<const JointPixel> joints,
                     const std::string& source, const std::string& field) {
  const double pose_sd = options.pose_sd;
  const bool refine_camera = options.refine_camera;
  Problem p;
  p.length_sd = options.lengths ? options.length_sd : 0.0;
  p.level = options.level;
  p.model = &model;
  p.pose = pose;
  p.joints.assign(joints.begin(), joints.end());
  p.K = camera.K;
  p.camera_free = refine_camera;
  p.pose_sd = pose_sd;
  std::array<bool, 2> shoulder{};
  for (const JointPixel& j : joints) {
    if (j.joint >= 1) {
      p.scale_free[j.joint - 1] = options.lengths;
      // The joints of an arm beyond its shoulder move with its DOFs.
      if (pose_sd > 0.0) {
        const int first = FirstDof(j.side);
        for (int d = first; d < first + kDofsPerArm; ++d) {
          // A fixed DOF is held over the sequence at its initial value,
          // which the joints show as well as any other.
          p.pose_free[d] = true;
        }
      }
    }
    if (j.joint == 0) shoulder[static_cast<int>(j.side)] = true;
  }
  p.scale_free[3] =
      options.lengths && !refine_camera && shoulder[0] && shoulder[1];
  if (options.lengths && !p.scale_free[0] && !p.scale_free[1] &&
      !p.scale_free[2]) {
    throw InputError(source, field,
                     "fitting the limb lengths needs an elbow, wrist or hand "
                     "tip among the joints");
  }
  // The pose, and the lengths under a prior, are held by their priors; the
  // rest needs the joints, with some to spare.
  const int unheld = p.NumFree() - p.NumPoseFree() - p.NumScalePriors();
  if (static_cast<int>(joints.size()) * 2 < unheld + 2) {
    throw InputError(source, field,
                     std::string("too few joints to fit the ") +
                         (options.lengths ? "limb lengths" : "pose") +
                         (refine_camera ? " and the camera" : ""));
  }
  // Used while neither the lengths nor the pose is free.
  p.world = JointPositions(model, pose, joints, Eigen::Vector4d::Ones());
  Params start;
  start.r = camera.camera_from_world.linear();
  start.t = camera.camera_from_world.translation();
  start.pose = pose;
  Params x = start;
  if (!std::isfinite(Refine(p, &x))) {
    throw InputError(source, field,
                     "the joints put part of the arms behind the camera");
  }
  std::array<double, 4> sd = ScaleSd(p, x);
  bool shoulders_too_close = false;
  if (p.scale_free[3] && !(sd[3] <= kMaxShoulderSd)) {
    // Shoulders seen nearly end-on: their width is left as in the model
    // rather than fitted to the clicks' error.
    p.scale_free[3] = false;
    shoulders_too_close = true;
    x = start;
    Refine(p, &x);
    sd = ScaleSd(p, x);
  }
  JointFit out;
  out.shoulders_too_close = shoulders_too_close;
  for (int i = 0; i < 4; ++i) {
    out.scale[i] = x.scale[i];
    out.fitted[i] = p.scale_free[i];
    out.sd_1px[i] = p.scale_free[i] ? sd[i] : 0.0;
    if (!(x.scale[i] >= 0.6 && x.scale[i] <= 1.6)) {
      throw InputError(source, field,
                       std::string("the joints ask for a ") + kLengthNames[i] +
                           " " + std::to_string(x.scale[i]) +
                           " times the model's; check the joints, the pose "
                           "and the model");
    }
  }
  out.model = Scaled(model, x.scale);
  out.camera_from_world.linear() = x.r;
  out.camera_from_world.translation() = x.t;
  out.given_pose = pose;
  out.pose = model.Clamp(x.pose);
  out.pose_fitted = p.pose_free;
  out.camera_refined = refine_camera;
  out.rms_px = PixelRms(p, x);
  Worst(p, x, &out.max_px, &out.worst);
  return out;
}

}  // namespace qmocap::pf
