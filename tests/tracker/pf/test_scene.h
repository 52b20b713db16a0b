// Frames for the tracker's tests, drawn without the synth module: every part
// is filled as the convex hull of projected surface points (a truncated cone
// and an ellipsoid project to convex regions), far parts first.
#ifndef QMOCAP_TESTS_TRACKER_PF_TEST_SCENE_H_
#define QMOCAP_TESTS_TRACKER_PF_TEST_SCENE_H_

#include <cstdint>
#include <filesystem>
#include <functional>
#include <opencv2/core.hpp>

#include "tracker/model/camera.h"
#include "tracker/model/dof.h"
#include "tracker/model/model.h"
#include "tracker/pf/lens.h"

namespace qmocap::pf::testing {

// Plain grey, or random rectangles and lines (clutter).
cv::Mat Background(int width, int height, bool clutter, std::uint64_t seed);

// The model drawn over `background` (BGR), hands skin-coloured.
cv::Mat RenderScene(const Model& model, const Camera& camera, const Pose& pose,
                    const cv::Mat& background);

// `pinhole` as a camera with `camera`'s K and the lens `lens` would record
// it: each recorded pixel samples the pinhole image (bilinearly, borders
// repeated) where its undistorted ray points.
cv::Mat ThroughLens(const cv::Mat& pinhole, const Camera& camera,
                    const LensDistortion& lens);

// A smooth two-arm motion used by the tests.
Pose TestMotion(int frame);

// Writes a sequence folder (sequence.yaml, frames/, groundtruth.csv and
// placeholder masks/, depth/, joints3d.csv, joints2d.csv) of `frames` frames.
void WriteTestSequence(const std::filesystem::path& dir, const Model& model,
                       const Camera& camera, int frames, bool clutter,
                       const std::function<Pose(int)>& motion = TestMotion);

}  // namespace qmocap::pf::testing

#endif  // QMOCAP_TESTS_TRACKER_PF_TEST_SCENE_H_
