#include "tracker/model/camera.h"

#include <cmath>

#include "tracker/model/error.h"

namespace qmocap {

Camera Camera::LookAt(int width, int height, double focal_px,
                      const Eigen::Vector3d& eye_in_world,
                      const Eigen::Vector3d& target_in_world,
                      const Eigen::Vector3d& up_in_world) {
  Camera c;
  c.width = width;
  c.height = height;
  c.K << focal_px, 0.0, (width - 1) / 2.0, 0.0, focal_px, (height - 1) / 2.0,
      0.0, 0.0, 1.0;
  const Eigen::Vector3d z = (target_in_world - eye_in_world).normalized();
  Eigen::Vector3d x = z.cross(up_in_world);
  if (x.norm() < 1e-9) x = z.unitOrthogonal();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d camera_from_world_r;
  camera_from_world_r.row(0) = x.transpose();
  camera_from_world_r.row(1) = y.transpose();
  camera_from_world_r.row(2) = z.transpose();
  c.camera_from_world.linear() = camera_from_world_r;
  c.camera_from_world.translation() = -camera_from_world_r * eye_in_world;
  return c;
}

Camera Camera::Default(int width, int height) {
  return LookAt(width, height, 0.82 * width, Eigen::Vector3d(0.0, 0.05, 2.4),
                Eigen::Vector3d(0.0, 0.05, 0.0), Eigen::Vector3d::UnitY());
}

void Camera::Check(const std::string& source) const {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384) {
    throw InputError(source, "width/height",
                     "image size must be in 1..16384, got " +
                         std::to_string(width) + "x" + std::to_string(height));
  }
  if (!K.allFinite() || K(0, 0) <= 0.0 || K(1, 1) <= 0.0 || K(1, 0) != 0.0 ||
      K(2, 0) != 0.0 || K(2, 1) != 0.0 || K(2, 2) != 1.0) {
    throw InputError(source, "K",
                     "must be finite, upper triangular with fx, fy > 0 and "
                     "K[2] = [0, 0, 1]");
  }
  const Eigen::Matrix3d r = camera_from_world.linear();
  if (!camera_from_world.matrix().allFinite() ||
      !(r * r.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-6) ||
      r.determinant() < 0.0) {
    throw InputError(source, "camera_from_world",
                     "rotation must be finite, orthonormal and proper");
  }
}

Eigen::Matrix<double, 3, 4> Camera::ProjectionMatrix() const {
  Eigen::Matrix<double, 3, 4> p;
  p.leftCols<3>() = K * camera_from_world.linear();
  p.col(3) = K * camera_from_world.translation();
  return p;
}

Eigen::Matrix4d Camera::NormalisingHInverse() const {
  Eigen::Matrix4d h_inv = Eigen::Matrix4d::Zero();
  h_inv.topRows<3>() = ProjectionMatrix();
  h_inv(3, 3) = 1.0;
  return h_inv;
}

Eigen::Matrix4d Camera::NormalisingH() const {
  // H^-1 = [K R, K t; 0 1] has the closed-form inverse [R^T K^-1, -R^T t; 0 1].
  const Eigen::Matrix3d rt = camera_from_world.linear().transpose();
  Eigen::Matrix4d h = Eigen::Matrix4d::Zero();
  h.topLeftCorner<3, 3>() = rt * K.inverse();
  h.topRightCorner<3, 1>() = -rt * camera_from_world.translation();
  h(3, 3) = 1.0;
  return h;
}

Eigen::Vector3d Camera::CentreInWorld() const {
  return camera_from_world.inverse().translation();
}

std::optional<Eigen::Vector2d> Camera::Project(
    const Eigen::Vector3d& x_in_world) const {
  const Eigen::Vector3d x_in_camera = camera_from_world * x_in_world;
  if (!(x_in_camera.z() > 1e-9)) return std::nullopt;
  return ProjectInCamera(x_in_camera);
}

Camera RescaleCamera(const Camera& camera, int width, int height) {
  Camera c = camera;
  const double sx = static_cast<double>(width) / camera.width;
  const double sy = static_cast<double>(height) / camera.height;
  // Continuous coordinates x + 0.5 scale; pixel centres sit at +0.5 of them.
  c.K(0, 0) *= sx;
  c.K(0, 1) *= sx;
  c.K(0, 2) = (camera.K(0, 2) + 0.5) * sx - 0.5;
  c.K(1, 1) *= sy;
  c.K(1, 2) = (camera.K(1, 2) + 0.5) * sy - 0.5;
  c.width = width;
  c.height = height;
  return c;
}

}  // namespace qmocap
