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

struct Problem {
  std::vector<Eigen::Vector3d> world;
  std::vector<Eigen::Vector2d> px;
  Eigen::Matrix3d K;
};

// Residuals (2 per joint, pixels) of camera_from_world = (r, t); false when
// a joint is not in front of the camera.
bool Residuals(const Problem& p, const Eigen::Matrix3d& r,
               const Eigen::Vector3d& t, Eigen::VectorXd* res) {
  res->resize(2 * static_cast<int>(p.world.size()));
  for (std::size_t i = 0; i < p.world.size(); ++i) {
    const Eigen::Vector3d x = r * p.world[i] + t;
    if (!(x.z() > kMinDepth)) return false;
    const Eigen::Vector3d h = p.K * x;
    (*res)[2 * i] = h.x() / h.z() - p.px[i].x();
    (*res)[2 * i + 1] = h.y() / h.z() - p.px[i].y();
  }
  return true;
}

Eigen::Matrix3d Exp(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

// Levenberg-Marquardt from (r, t); returns the sum of squared residuals
// (infinity when the start has a joint behind the camera).
double Refine(const Problem& p, Eigen::Matrix3d* r, Eigen::Vector3d* t) {
  Eigen::VectorXd res, trial;
  if (!Residuals(p, *r, *t, &res)) return kInf;
  double cost = res.squaredNorm();
  double lambda = 1e-3;
  const int m = static_cast<int>(res.size());
  Eigen::MatrixXd jac(m, 6);
  for (int iter = 0; iter < 200; ++iter) {
    // Central differences: rotation as a left increment exp(w) r, then t.
    constexpr double kStep = 1e-6;
    bool ok = true;
    for (int k = 0; k < 6 && ok; ++k) {
      Eigen::Matrix<double, 6, 1> d = Eigen::Matrix<double, 6, 1>::Zero();
      d[k] = kStep;
      Eigen::VectorXd plus, minus;
      ok = Residuals(p, Exp(d.head<3>()) * *r, *t + d.tail<3>(), &plus) &&
           Residuals(p, Exp(-d.head<3>()) * *r, *t - d.tail<3>(), &minus);
      if (ok) jac.col(k) = (plus - minus) / (2.0 * kStep);
    }
    if (!ok) break;
    const Eigen::Matrix<double, 6, 6> jtj = jac.transpose() * jac;
    const Eigen::Matrix<double, 6, 1> jtr = jac.transpose() * res;
    bool improved = false;
    while (lambda < 1e12) {
      Eigen::Matrix<double, 6, 6> a = jtj;
      a.diagonal() += lambda * (jtj.diagonal().array() + 1e-9).matrix();
      const Eigen::Matrix<double, 6, 1> step = a.ldlt().solve(-jtr);
      const Eigen::Matrix3d r_new = Exp(step.head<3>()) * *r;
      const Eigen::Vector3d t_new = *t + step.tail<3>();
      if (step.allFinite() && Residuals(p, r_new, t_new, &trial) &&
          trial.squaredNorm() < cost) {
        const double gain = cost - trial.squaredNorm();
        *r = r_new;
        *t = t_new;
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
                            const std::string& source,
                            const std::string& field) {
  if (joints.size() < 4) {
    throw InputError(source, field,
                     "needs at least 4 joints to place the camera, got " +
                         std::to_string(joints.size()));
  }
  const Kinematics kin = ForwardKinematics(model, pose);
  Problem p;
  p.K = intrinsics.K;
  for (const JointPixel& j : joints) {
    p.world.push_back(JointOf(kin.arms[static_cast<int>(j.side)], j.joint));
    p.px.push_back(j.px);
  }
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
      const double d2 = (p.px[i] - p.px[k]).norm();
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
      Eigen::Matrix3d r = start.camera_from_world.linear();
      Eigen::Vector3d t = start.camera_from_world.translation();
      // Centre the joints where the image has them before refining.
      Eigen::Vector2d mean_px = Eigen::Vector2d::Zero();
      for (const auto& u : p.px) mean_px += u;
      mean_px /= n;
      const Eigen::Vector3d ray =
          p.K.inverse() * Eigen::Vector3d(mean_px.x(), mean_px.y(), 1.0);
      t += (ray / ray.z() * distance) - Eigen::Vector3d(0, 0, distance);
      const double cost = Refine(p, &r, &t);
      if (std::isfinite(cost)) fits.push_back({cost, r, t});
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
  out.rms_px = std::sqrt(fits[0].cost / n);
  out.runner_up_rms_px = kInf;
  for (std::size_t i = 1; i < fits.size(); ++i) {
    if (RotationAngle(fits[i].r, fits[0].r) > 10.0 * kDeg) {
      out.runner_up_rms_px = std::sqrt(fits[i].cost / n);
      break;
    }
  }
  Eigen::VectorXd res;
  Residuals(p, fits[0].r, fits[0].t, &res);
  for (int i = 0; i < n; ++i) {
    const double e = res.segment<2>(2 * i).norm();
    if (e > out.max_px) {
      out.max_px = e;
      out.worst = i;
    }
  }
  return out;
}

}  // namespace qmocap::pf
