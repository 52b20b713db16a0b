// cost_probe SEQ_DIR OUT_DIR FRAME... [--config F] [--dump DIR]: the
// measurement terms (eq. 16) of the ground-truth pose and of the estimate at
// the given frames, for tuning. With --dump, DIR/probe_FRAME.png shows the
// frame's edges (grey: static, white: moving) with the visible outline of
// the truth (green) and of the estimate (red), at the processing size.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "tracker/model/kinematics.h"
#include "tracker/model/pose_csv.h"
#include "tracker/model/sequence.h"
#include "tracker/pf/colour_cost.h"
#include "tracker/pf/config.h"
#include "tracker/pf/features.h"
#include "tracker/pf/likelihood.h"

using namespace qmocap;
using namespace qmocap::pf;

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr,
                 "usage: cost_probe SEQ_DIR OUT_DIR FRAME... [--config F]\n");
    return 2;
  }
  const std::string seq = argv[1], out = argv[2];
  TrackerConfig config = TrackerConfig::Defaults();
  std::string dump;
  for (int i = 3; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--config")
      config = LoadTrackerConfig(argv[i + 1]);
    if (std::string(argv[i]) == "--dump") dump = argv[i + 1];
  }
  const SequenceInfo info = ReadSequenceInfo(seq);
  const PoseTable gt = ReadPoseCsv(seq + "/groundtruth.csv");
  const PoseTable est = ReadPoseCsv(out + "/estimate.csv");
  // Frames are measured as qmocap-track measures them: at the processing
  // size and gain.
  ProcessingView view = MakeProcessingView(config.features, info.camera);
  const cv::Mat frame0 = cv::imread(FramePath(seq, 0).string());
  view.gain = ChooseGain(config.features, frame0).gain;
  cv::Mat processed;
  const auto read = [&](int k) -> const cv::Mat& {
    view.Prepare(cv::imread(FramePath(seq, k).string()), &processed);
    return processed;
  };
  FeatureExtractor fx(config.features);
  ImageFeatures f;
  fx.Compute(read(0), &f, nullptr);
  Likelihood lik(info.model, view.camera, config.likelihood, 1);
  const Kinematics kin = ForwardKinematics(info.model, gt.poses[0]);
  for (Side s : kSides) {
    const cv::Rect r = HandRectFromPose(info.model, kin, view.camera, s);
    if (r.area() > 0)
      lik.SetReference(
          s, HistogramOfRect(f.bins, f.colour_bins, r, f.colour_soft));
    lik.SetExtensionAllowance(
        s, ExtensionAllowance(config.likelihood.prior, gt.poses[0], s));
  }
  for (int i = 3; i < argc; ++i) {
    if (std::string(argv[i]) == "--config" ||
        std::string(argv[i]) == "--dump") {
      break;
    }
    const int k = std::atoi(argv[i]);
    if (k < 1 || k >= static_cast<int>(gt.poses.size()) ||
        k >= static_cast<int>(est.poses.size())) {
      std::fprintf(stderr,
                   "cost_probe: frame %s: must be in [1, %zu) (the motion term "
                   "needs the frame before)\n",
                   argv[i], std::min(gt.poses.size(), est.poses.size()));
      return 2;
    }
    fx.Reset();
    fx.Compute(read(k - 1), &f, nullptr);
    fx.Compute(read(k), &f, nullptr);
    // x_def of eq. (14), as qmocap-track sets it.
    lik.SetFrame(&f,
                 StabilisationTarget(config.likelihood.prior, gt.poses[0],
                                     info.model.rest_pose, est.poses[k - 1]));
    cv::Mat image;
    if (!dump.empty()) {
      cv::Mat grey = f.edges / 2;
      if (!f.moving.empty()) grey.setTo(255, f.moving);
      cv::cvtColor(grey, image, cv::COLOR_GRAY2BGR);
    }
    for (int which = 0; which < 2; ++which) {
      const Pose& x = which == 0 ? gt.poses[k] : est.poses[k];
      const CostTerms t = lik.Terms(x, 0);
      if (!dump.empty()) {
        const cv::Scalar colour =
            which == 0 ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 0, 255);
        for (const ContourSegment& s : lik.Project(x).visible) {
          cv::line(image, cv::Point2d(s.a.x(), s.a.y()),
                   cv::Point2d(s.b.x(), s.b.y()), colour, 1, cv::LINE_AA);
        }
        // The hands' colour grid points.
        const Kinematics kx = ForwardKinematics(info.model, x);
        for (Side side : kSides) {
          std::vector<Eigen::Vector2d> uv(config.likelihood.colour.grid_along *
                                          config.likelihood.colour.grid_across);
          std::unique_ptr<bool[]> in(new bool[uv.size()]);
          const int n = HandGrid(info.model, kx, view.camera, side,
                                 config.likelihood.colour, uv.data(), in.get());
          for (int g = 0; g < n; ++g) {
            if (in[g]) {
              cv::circle(image, cv::Point2d(uv[g].x(), uv[g].y()), 0, colour);
            }
          }
        }
      }
      CollisionKind kind;
      InCollision(info.model, ForwardKinematics(info.model, x),
                  config.likelihood.collision, &kind);
      {
        const Kinematics kx = ForwardKinematics(info.model, x);
        const auto shapes = info.model.Shapes();
        double worst = 1e9;
        int wp = -1, wq = -1;
        for (int p = 2; p <= 4; ++p) {
          for (int q = 5; q <= 7; ++q) {
            const auto& P = kx.world_from_part[p];
            const auto& Q = kx.world_from_part[q];
            const double d = SegmentDistance(
                P.translation(),
                P * Eigen::Vector3d(0, 0, shapes[p].dims.length),
                Q.translation(),
                Q * Eigen::Vector3d(0, 0, shapes[q].dims.length));
            const double c =
                d - std::max(shapes[p].dims.radius0, shapes[p].dims.radius1) -
                std::max(shapes[q].dims.radius0, shapes[q].dims.radius1);
            if (c < worst) {
              worst = c;
              wp = p;
              wq = q;
            }
          }
        }
        std::printf("  arm-arm clearance %.3f m (parts %d, %d)\n", worst, wp,
                    wq);
      }
      std::printf(
          "frame %d %s: total %.3f edges %.3f (mean dt %.2f, vis %.0f px, "
          "missing %.0f px) colour %.3f prior %.3f collision %.0f (kind %d)\n",
          k, which == 0 ? "truth   " : "estimate", t.total, t.edges,
          t.edge_detail.mean_dt_px, t.edge_detail.visible_px,
          t.edge_detail.missing_px, t.colour, t.prior, t.collision,
          static_cast<int>(kind));
    }
    if (!dump.empty()) {
      cv::imwrite(dump + "/probe_" + std::to_string(k) + ".png", image);
      // The model's neighbourhood, three times enlarged.
      cv::Rect box;
      for (const ContourSegment& s : lik.Project(gt.poses[k]).visible) {
        const cv::Rect r(cv::Point(s.a.x(), s.a.y()),
                         cv::Point(s.b.x(), s.b.y()));
        box = box.area() > 0 ? (box | r) : r;
      }
      box = cv::Rect(box.x - 20, box.y - 20, box.width + 40, box.height + 40) &
            cv::Rect(0, 0, image.cols, image.rows);
      if (box.area() > 0) {
        cv::Mat zoom;
        cv::resize(image(box), zoom, cv::Size(), 3, 3, cv::INTER_NEAREST);
        cv::imwrite(dump + "/probe_" + std::to_string(k) + "_zoom.png", zoom);
      }
    }
  }
  return 0;
}
