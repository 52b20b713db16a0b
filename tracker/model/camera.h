// Pinhole camera.
//
// Camera frame: OpenCV's, +x right, +y down, +z along the optical axis.
// Pixel convention: integer pixel coordinates (u, v) are pixel centres; the
// centre of the top-left pixel is (0, 0) and the image spans
// [-0.5, width - 0.5] x [-0.5, height - 0.5]. Renderers must agree (synth maps
// this onto OpenGL's viewport, whose pixel centres are at +0.5).
#ifndef QMOCAP_TRACKER_MODEL_CAMERA_H_
#define QMOCAP_TRACKER_MODEL_CAMERA_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>

namespace qmocap {

struct Camera {
  int width = 640;
  int height = 480;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  Eigen::Isometry3d camera_from_world = Eigen::Isometry3d::Identity();

  // A camera at `eye` looking at `target`, with `up` roughly up in the image,
  // focal length `focal_px` and the principal point at the image centre.
  static Camera LookAt(int width, int height, double focal_px,
                       const Eigen::Vector3d& eye_in_world,
                       const Eigen::Vector3d& target_in_world,
                       const Eigen::Vector3d& up_in_world);
  // The default: 2.4 m in front of the person at shoulder height, focal length
  // 0.82 * width (about 62 degrees horizontal field of view).
  static Camera Default(int width = 640, int height = 480);

  // Throws InputError naming `source` and the field.
  void Check(const std::string& source = "camera") const;

  // P = K [R | t].
  Eigen::Matrix<double, 3, 4> ProjectionMatrix() const;
  // Eq. (7): H with P H = [I | 0], so that X' = H^-1 X projects through the
  // normalised camera and a quadric Q maps to H^T Q H.
  Eigen::Matrix4d NormalisingH() const;
  Eigen::Matrix4d NormalisingHInverse() const;
  Eigen::Vector3d CentreInWorld() const;

  // Projection of a point; nullopt when it is not in front of the camera.
  std::optional<Eigen::Vector2d> Project(
      const Eigen::Vector3d& x_in_world) const;
  // Projection of a point in the camera frame (z > 0 required by the caller).
  Eigen::Vector2d ProjectInCamera(const Eigen::Vector3d& x_in_camera) const {
    const Eigen::Vector3d p = K * x_in_camera;
    return p.head<2>() / p.z();
  }
  bool InImage(const Eigen::Vector2d& uv) const {
    return uv.x() >= -0.5 && uv.y() >= -0.5 && uv.x() < width - 0.5 &&
           uv.y() < height - 0.5;
  }
};

// Returns `camera` for an image of width x height: K scaled about the pixel
// grid (the continuous image [-0.5, W-0.5] maps onto the new one, so pixel
// x maps to (x + 0.5) width / camera.width - 0.5).
Camera RescaleCamera(const Camera& camera, int width, int height);

}  // namespace qmocap

#endif  // QMOCAP_TRACKER_MODEL_CAMERA_H_
