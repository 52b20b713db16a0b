// Per-frame image features, computed once per frame and shared read-only by
// every particle (section IV-A to IV-C):
//   * edges: Canny on the smoothed grey image;
//   * moving edges: the edge pixels whose normal flow |I_t| / |grad I| exceeds
//     a threshold (IV-C; frame differencing or dense Farneback flow as
//     options);
//   * the truncated (chamfer) distance transforms of both edge sets, combined
//     point-wise by eq. (13): d_f(p) = min(d_all(p), K_of d_of(p)), so that a
//     particle samples one image;
//   * the colour histogram bin of every pixel and channel (IV-B).
// Images are OpenCV BGR, 8 bits per channel; pixel centres follow camera.h.
#ifndef QMOCAP_TRACKER_PF_FEATURES_H_
#define QMOCAP_TRACKER_PF_FEATURES_H_

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "tracker/model/camera.h"
#include "tracker/pf/chamfer.h"
#include "tracker/pf/thread_pool.h"

namespace qmocap::pf {

inline constexpr unsigned char kNoOrientation = 255;
// The value came from a moving edge (eq. 13): any orientation matches.
inline constexpr unsigned char kAnyOrientation = 254;

enum class MotionMode { kNone, kNormalFlow, kDifference, kFarneback };

struct FeatureOptions {
  double blur_sigma_px = 1.0;  // Gaussian pre-smoothing (0: none)
  double canny_low = 40.0;
  double canny_high = 100.0;
  // Beyond-paper: where the frame changed since the last one, edges are
  // also taken at moving_canny_scale times both Canny thresholds (a fast
  // limb's outline is blurred and weak); 1 = off. Changed: |I_t| averaged
  // over 5x5 pixels above motion_min_diff and above motion_noise_factor
  // times its median over the frame (the noise), within motion_blur_px of
  // such a pixel.
  double moving_canny_scale = 1.0;
  int motion_blur_px = 4;
  double motion_noise_factor = 5.0;
  // Beyond-paper: Canny on the colour gradient instead of the grey one (at
  // each pixel the channel whose Sobel gradient is largest; the edge
  // orientation of the oriented matching from it too), so that a boundary
  // between two colours of like brightness (skin on a beige wall) gives an
  // edge. The motion test stays on the grey image.
  bool colour_edges = false;
  float dt_truncate_px = 20.0f;  // DT values are capped here
  // Chamfer mask of the DTs (chamfer.h): 3, 5 or 0 (exact Euclidean). With
  // `orientation` the DT of all edges always uses the 5x5 mask.
  int dt_mask = 3;
  MotionMode motion = MotionMode::kNormalFlow;
  // Normal flow: an edge pixel moves when |I_t| > normal_flow_px * |grad I|
  // (grey levels per frame vs grey levels per pixel) and |I_t| >
  // motion_min_diff. Difference: when |I_t| > motion_min_diff. Farneback:
  // when the flow magnitude exceeds normal_flow_px.
  double normal_flow_px = 0.3;
  double motion_min_diff = 6.0;
  double min_gradient = 4.0;  // |grad I| floor in the normal-flow ratio
  int motion_dilate_px = 1;   // |I_t| is taken as the max over this radius
  // Eq. (13): K_of.
  double k_of = 0.5;
  int colour_bins = 4;  // N_b per channel, 2..64
  // Soft binning: every channel value is shared between its two nearest
  // bins in proportion to its distance from their centres, so that a small
  // change of shade moves a histogram a little instead of a whole bin.
  // `bins` then holds the channel values themselves (beyond-paper).
  bool colour_soft = false;
  // Also give, for every pixel, the gradient orientation of its nearest edge
  // pixel (for the oriented contour matching of edge_cost.h; beyond-paper).
  bool orientation = true;
  // The resolution the frames are processed at (MakeProcessingView below):
  // `scale` in (0, kMaxProcessingScale] is a fixed factor; 0 (auto) resizes
  // frames in which the person appears more than kAutoScaleSlack times larger
  // or smaller than `reference_px_per_m` image pixels per metre to that size,
  // so that the pixel-valued parameters (truncation, sampling step, cost
  // scales) keep their meaning whatever the camera's resolution, focal length
  // and distance.
  double scale = 0.0;
  double reference_px_per_m = 220.0;
  // Exposure (beyond-paper). The grey-level parameters (the Canny and motion
  // thresholds) and the colour bins assume a normally exposed image. `gain`
  // > 0 multiplies every frame by that factor (saturating) before its
  // features; 0 (auto) brightens very dark input only: when the 99th
  // percentile of frame 0's grey levels is below `auto_gain_below`, every
  // frame is multiplied by auto_gain_level / that percentile (at most
  // kMaxGain), and any other input is used as it is.
  double gain = 0.0;
  double auto_gain_below = 128.0;
  double auto_gain_level = 200.0;

  void Check(const std::string& source = "tracker config") const;
};

// Auto scale keeps the input size within this factor of the reference.
inline constexpr double kAutoScaleSlack = 1.25;
// Upscaling is limited to this factor and, for auto, to this many processed
// pixels (the cost of the image features grows with them).
inline constexpr double kMaxProcessingScale = 2.0;
inline constexpr double kMaxAutoProcessingPixels = 2.0e6;
// The largest gain, fixed or auto.
inline constexpr double kMaxGain = 8.0;

// Where the frames of a camera are processed: the camera for the processing
// image (RescaleCamera of the input one), and whether frames are resized.
struct ProcessingView {
  Camera camera;
  int input_width = 0;
  int input_height = 0;
  double scale = 1.0;  // nominal factor (processing / input)
  bool resized = false;
  double gain = 1.0;  // grey levels are multiplied by it (FeatureOptions)
  // Input pixels per processing pixel, along x and y.
  Eigen::Vector2d InputPerPixel() const {
    return Eigen::Vector2d(static_cast<double>(input_width) / camera.width,
                           static_cast<double>(input_height) / camera.height);
  }
  // Pixel coordinates between the two images (camera.h pixel grid).
  Eigen::Vector2d ToInput(const Eigen::Vector2d& uv) const;
  cv::Rect ToProcessing(const cv::Rect& r) const;
  cv::Rect ToInput(const cv::Rect& r) const;
  // `frame` (input size) at the processing size and gain; shares data when
  // neither applies. Otherwise `out` gets its own buffer (reused from call
  // to call), so it must not share one with an image still in use.
  void Prepare(const cv::Mat& frame, cv::Mat* out) const;
};

// The gain FeatureOptions::gain gives for a run whose frame 0 is `bgr`
// (CV_8UC3), and the 99th percentile of its grey levels (-1 when the gain is
// fixed and the frame was not looked at).
struct ExposureGain {
  double gain = 1.0;
  int grey_p99 = -1;
};
ExposureGain ChooseGain(const FeatureOptions& options, const cv::Mat& bgr);

// The person's scale in the image: focal length over the depth of the body
// frame's origin (between the shoulders), pixels per metre; 0 when that point
// is not in front of the camera.
double PixelsPerMetre(const Camera& camera);
ProcessingView MakeProcessingView(const FeatureOptions& options,
                                  const Camera& input);

struct ImageFeatures {
  int width = 0;
  int height = 0;
  cv::Mat grey;    // CV_8U, smoothed
  cv::Mat edges;   // CV_8U, 255 on edges
  cv::Mat moving;  // CV_8U, 255 on moving edges (empty without motion)
  cv::Mat dt_all;  // CV_32F, truncated DT of `edges`
  cv::Mat dt;      // CV_32F, eq. (13) combined: what particles sample
  // CV_8U, with `orientation`: gradient orientation in degrees [0, 180) of
  // the edge pixel that gave `dt` its value (kNoOrientation: none, no edge
  // pixel nearer than the truncation; kAnyOrientation: a moving edge, whose
  // orientation is not kept - the motion filter already rejects static
  // clutter and it saves carrying orientation through a second DT).
  cv::Mat orientation;
  // CV_8U, with FeatureOptions::colour_edges: the colour gradient's
  // orientation (degrees [0, 180)) at each edge pixel; empty otherwise.
  cv::Mat edge_orientation;
  // CV_8UC3, colour bin per channel (BGR order); with colour_soft, the
  // channel values (the frame itself).
  cv::Mat bins;
  bool has_motion = false;
  int colour_bins = 8;
  bool colour_soft = false;
  float dt_truncate_px = 20.0f;
};

class FeatureExtractor {
 public:
  explicit FeatureExtractor(FeatureOptions options);

  // Features of `bgr` (CV_8UC3). The previous call's frame is the reference
  // for motion; the first frame (or after Reset) has none, so d_f = d_all.
  // `pool` (may be null) runs the independent stages concurrently.
  // Compute is ComputeEdges followed by ComputeDistances.
  void Compute(const cv::Mat& bgr, ImageFeatures* out, ThreadPool* pool);

  // The first stage: grey image, edges and colour bins of `bgr`, on the
  // calling thread and, when `pool` has two workers or more, the colour bins
  // on another. It writes nothing that this frame's features still use, so
  // the next frame's can run (into another ImageFeatures) while this one's
  // are in use. With moving_canny_scale < 1 its edges also depend on the
  // last frame given to ComputeDistances (where the frame changed), so it
  // must follow that call.
  void ComputeEdges(const cv::Mat& bgr, ImageFeatures* out, ThreadPool* pool);
  // The second stage, on `out` filled by ComputeEdges: the moving edges
  // (against the previous frame given to ComputeDistances), both DTs and
  // eq. (13), in bands of rows on the workers. Frames must come in order.
  void ComputeDistances(ImageFeatures* out, ThreadPool* pool);
  void Reset();

  const FeatureOptions& options() const { return options_; }

 private:
  // One band of rows per worker: the moving edges, both DTs and eq. (13)
  // for output rows [y0, y1) (ChamferDt's banding keeps the result
  // independent of the split).
  struct Band {
    int y0 = 0, y1 = 0;
    cv::Mat moving;  // moving edges of the rows the motion DT reads
    ChamferBuffers dt_all, dt_of;
  };
  void MotionRows(const cv::Mat& grey, const cv::Mat& edges, int y0, int y1,
                  cv::Mat* moving, int moving_row0) const;
  void FarnebackEdges(const cv::Mat& grey, const cv::Mat& edges,
                      cv::Mat* moving);
  void DtBand(bool motion, ImageFeatures* out, Band* band);

  FeatureOptions options_;
  ChamferMask mask_all_, mask_of_;
  cv::Mat prev_grey_;
  cv::Mat raw_grey_, dx_, dy_, weak_edges_, changed_;
  cv::Mat blurred_bgr_;
  std::vector<cv::Mat> channels_;
  std::array<cv::Mat, 3> channel_dx_, channel_dy_;
  cv::Mat scratch_flow_, scratch_dt_of_, orient_all_;
  cv::Mat scratch_inv_, scratch_inv_of_;  // exact (dt_mask 0) DT input
  std::vector<Band> bands_;
};

}  // namespace qmocap::pf

#endif  // QMOCAP_TRACKER_PF_FEATURES_H_
