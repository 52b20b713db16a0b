// Outputs of qmocap-track besides estimate.csv: the motion as BVH, the joint
// positions, and the overlay of the estimated model contours on the input
// (the paper's Fig. 4).
#ifndef QMOCAP_TRACKER_PF_OUTPUTS_H_
#define QMOCAP_TRACKER_PF_OUTPUTS_H_

#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>

#include "tracker/model/model.h"
#include "tracker/model/pose_csv.h"
#include "tracker/model/projection.h"

namespace qmocap::pf {

// BVH of `table` on a skeleton torso -> {r,l}_shoulder -> elbow -> wrist ->
// end site at the hand tip, offsets in centimetres from the model. The
// shoulder has channels "Xrotation Zrotation Yrotation" holding
// (-flex, s abd, -s rot) in degrees (s = -1 right, +1 left) and the elbow
// "Xrotation" holding -elbow, which is exactly the rotation chain of
// kinematics.h; the root and the wrists carry zero channels.
std::string MotionToBvh(const Model& model, const PoseTable& table, double fps);

// joints.csv of `table` (docs/tracker.md): a row per frame with, for each
// arm (right, then left) and joint (shoulder, elbow, wrist, hand tip), its
// centre in the body frame (`<joint>_x,_y,_z`, metres), its pixel in
// `camera`'s image (`_u,_v`) and `_visible`: 1 when it projects inside the
// image and no part of the model at that pose other than the limbs it is
// inside hides it (the ray test of III-B), 0 otherwise.
std::string JointsCsv(const Model& model, const Camera& camera,
                      const PoseTable& table);

// Draws the visible contour segments on `bgr` (in place), coloured by part.
// `scale` maps the projection's image onto `bgr` (the camera.h pixel grid:
// x -> (x + 0.5) scale - 0.5), for a projection at the processing size.
void DrawContours(const ProjectedModel& projection, cv::Mat* bgr,
                  const Eigen::Vector2d& scale = Eigen::Vector2d::Ones());

// Overlay sink: overlay.mp4 through cv::VideoWriter when an encoder opens,
// otherwise (or when `images`) overlay/000000.png ...
class OverlayWriter {
 public:
  OverlayWriter(const std::filesystem::path& out_dir, double fps, int width,
                int height, bool images = false);
  void Write(const cv::Mat& bgr);
  void Close();
  // The file or folder written, relative to out_dir.
  const std::string& target() const { return target_; }

 private:
  std::filesystem::path dir_;
  cv::VideoWriter writer_;
  std::string target_;
  int next_ = 0;
};

}  // namespace qmocap::pf

#endif  // QMOCAP_TRACKER_PF_OUTPUTS_H_
