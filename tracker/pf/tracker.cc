#include "tracker/pf/tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <functional>
#include <future>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "tracker/model/error.h"
#include "tracker/model/kinematics.h"
#include "tracker/model/progress.h"
#include "tracker/model/version.h"
#include "tracker/pf/colour_cost.h"
#include "tracker/pf/features.h"
#include "tracker/pf/hand_proposals.h"
#include "tracker/pf/likelihood.h"
#include "tracker/pf/outputs.h"
#include "tracker/pf/particle_filter.h"
#include "tracker/pf/thread_pool.h"

namespace qmocap::pf {
namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// One frame read ahead on another thread, so decoding overlaps compute.
class Prefetcher {
 public:
  explicit Prefetcher(FrameSource* source) : source_(source) { Schedule(); }
  ~Prefetcher() {
    if (pending_.valid()) pending_.wait();
  }
  // The next frame: true and `bgr` set, false at the end; rethrows a
  // BadFrameError of that frame.
  bool Next(cv::Mat* bgr) {
    Result r = pending_.get();
    if (!r.more) return false;
    Schedule();
    if (r.error) std::rethrow_exception(r.error);
    *bgr = std::move(r.frame);
    return true;
  }

 private:
  struct Result {
    bool more = false;
    cv::Mat frame;
    std::exception_ptr error;
  };
  void Schedule() {
    pending_ = std::async(std::launch::async, [this] {
      Result r;
      try {
        r.more = source_->Next(&r.frame);
      } catch (const BadFrameError&) {
        r.more = true;
        r.error = std::current_exception();
      }
      return r;
    });
  }
  FrameSource* source_;
  std::future<Result> pending_;
};

}  // namespace

void TrackRunOptions::Check() const {
  config.Check();
  if (threads <= 0 || threads > 256) {
    throw InputError("", "--threads",
                     "must be in 1..256, got " + std::to_string(threads));
  }
}

TrackSummary Track(TrackSetup* setup, const TrackRunOptions& options) {
  options.Check();
  const TrackerConfig& config = options.config;
  const Model& model = setup->model;
  const Camera& input_camera = setup->camera;
  // Frames are measured at the processing size; everything the user sees
  // (hand rectangles, the overlay) is in input pixels.
  ProcessingView view = MakeProcessingView(config.features, input_camera);
  const Camera& camera = view.camera;
  const Eigen::Vector2d to_input = view.InputPerPixel();
  TrackSummary summary;
  summary.processing_width = camera.width;
  summary.processing_height = camera.height;
  summary.processing_scale = view.scale;

  ThreadPool pool(options.threads);
  FeatureExtractor extractor(config.features);
  Likelihood likelihood(model, camera, config.likelihood, options.threads);
  ParticleFilter filter(model, config.filter, &pool);
  filter.SetCameraCentre(camera.CentreInWorld());
  filter.Initialise(setup->initial);
  HandProposer proposer(model, camera, config.proposals);
  proposer.SetInitialPose(filter.estimate());
  std::vector<Pose> proposal_poses;
  std::vector<Side> proposal_sides;

  std::unique_ptr<OverlayWriter> overlay;
  if (!options.overlay_dir.empty()) {
    overlay = std::make_unique<OverlayWriter>(
        options.overlay_dir, setup->fps, input_camera.width,
        input_camera.height, options.overlay_images);
    summary.overlay_target = overlay->target();
  }

  const int total = setup->frames->count();
  Progress progress("track", std::max(total, 0), options.quiet);
  Prefetcher reader(setup->frames.get());
  ImageFeatures features;
  cv::Mat frame, processed, canvas;

  // Frame 0: the initialisation.
  {
    bool have = false;
    try {
      have = reader.Next(&frame);
    } catch (const BadFrameError& e) {
      throw InputError(e.file(), e.field(),
                       std::string(e.what()) +
                           " (frame 0 holds the initialisation and cannot be "
                           "skipped)");
    }
    if (!have) {
      throw InputError(setup->frames->name(), "", "has no frames");
    }
    const Clock::time_point t0 = Clock::now();
    const ExposureGain exposure = ChooseGain(config.features, frame);
    view.gain = exposure.gain;
    summary.gain = exposure.gain;
    summary.grey_p99 = exposure.grey_p99;
    view.Prepare(frame, &processed);
    extractor.Compute(processed, &features, &pool);
    FrameStat stat;
    stat.features_ms = MsSince(t0);
    const Kinematics kin = ForwardKinematics(model, filter.estimate());
    // Given rectangles are in input pixels; the projected ones are found at
    // the processing size.
    std::array<std::optional<cv::Rect>, 2> rects;
    for (int i = 0; i < 2; ++i) {
      if (setup->hand_rect[i]) {
        rects[i] = view.ToProcessing(*setup->hand_rect[i]);
      }
    }
    if (!rects[0] && !rects[1]) {
      // Both hands on a sequence; with an init file's joints, the hands
      // they pin down.
      std::array<bool, 2> from_pose = {true, true};
      if (!setup->marked_joints.empty()) {
        from_pose = {false, false};
        for (const JointPixel& j : setup->marked_joints) {
          if (j.joint >= 2) from_pose[static_cast<int>(j.side)] = true;
        }
      }
      for (Side s : kSides) {
        if (!from_pose[static_cast<int>(s)]) continue;
        const cv::Rect r = HandRectFromPose(model, kin, camera, s);
        if (r.area() > 0) rects[static_cast<int>(s)] = r;
      }
    }
    std::array<std::optional<ColourHistogram>, 2> refs;
    for (Side s : kSides) {
      const int i = static_cast<int>(s);
      if (rects[i]) {
        refs[i] = HistogramOfRect(features.bins, features.colour_bins,
                                  *rects[i], features.colour_soft);
        summary.reference_rect[i] = setup->hand_rect[i]
                                        ? *setup->hand_rect[i]
                                        : view.ToInput(*rects[i]);
      }
    }
    for (Side s : kSides) {
      const int i = static_cast<int>(s);
      const std::optional<ColourHistogram>& ref =
          refs[i] ? refs[i] : refs[1 - i];
      if (ref && ref->count > 0) {
        likelihood.SetReference(s, *ref);
        proposer.SetReference(s, *ref);
      }
      summary.extension_allowance[i] =
          ExtensionAllowance(config.likelihood.prior, setup->initial, s);
      likelihood.SetExtensionAllowance(s, summary.extension_allowance[i]);
    }
    stat.ms = MsSince(t0);
    stat.ess = filter.size();
    summary.frames.push_back(stat);
    summary.estimate.frames.push_back(0);
    summary.estimate.poses.push_back(filter.estimate());
    if (overlay) {
      frame.copyTo(canvas);
      DrawContours(likelihood.Project(filter.estimate()), &canvas, to_input);
      // Frame 0 also shows where the hands' reference colours were taken
      // and the marked joints (white crosses), each joined by a yellow line
      // to the model's (a yellow circle).
      for (const cv::Rect& r : summary.reference_rect) {
        if (r.area() > 0)
          cv::rectangle(canvas, r, cv::Scalar(255, 255, 255), 1);
      }
      const Kinematics start = ForwardKinematics(model, filter.estimate());
      for (const JointPixel& j : setup->marked_joints) {
        const cv::Point marked(static_cast<int>(std::lround(j.px.x())),
                               static_cast<int>(std::lround(j.px.y())));
        const auto uv = input_camera.Project(
            JointOf(start.arms[static_cast<int>(j.side)], j.joint));
        if (uv) {
          const cv::Point model_px(static_cast<int>(std::lround(uv->x())),
                                   static_cast<int>(std::lround(uv->y())));
          cv::line(canvas, marked, model_px, cv::Scalar(0, 255, 255), 1);
          cv::circle(canvas, model_px, 3, cv::Scalar(0, 255, 255), 1);
        }
        cv::drawMarker(canvas, marked, cv::Scalar(255, 255, 255),
                       cv::MARKER_CROSS, 9, 1);
      }
      overlay->Write(canvas);
    }
    progress.Update(1);
  }

  // Frames k >= 1. While frame k is weighted, one worker computes the first
  // feature stage (edges, colour bins) of frame k + 1, which would otherwise
  // leave the other workers idle; the second stage (the DTs, against the
  // previous frame) runs at the start of frame k + 1. Frames are read one
  // ahead, outside the timing.
  struct Ahead {
    bool have = false;   // a frame was read
    bool bad = false;    // unreadable, to be skipped
    bool edges = false;  // its first feature stage is done
    cv::Mat frame;
  };
  const auto read = [&](Ahead* a) {
    *a = Ahead{};
    try {
      a->have = reader.Next(&a->frame);
    } catch (const BadFrameError&) {
      if (!options.skip_bad_frames) throw;
      a->have = true;
      a->bad = true;
    }
  };
  // Overlay frames wait until their estimate is final (smoothing_lag frames
  // later).
  const int lag = config.filter.smoothing_lag;
  // Written images are kept for reuse, so the buffers are allocated once.
  std::deque<std::pair<int, cv::Mat>> pending_overlay;
  std::vector<cv::Mat> spare_overlay;
  const auto write_overlay = [&](int up_to) {
    while (!pending_overlay.empty() && pending_overlay.front().first <= up_to) {
      auto& [f, shown] = pending_overlay.front();
      DrawContours(likelihood.Project(summary.estimate.poses[f]), &shown,
                   to_input);
      overlay->Write(shown);
      spare_overlay.push_back(std::move(shown));
      pending_overlay.pop_front();
    }
  };
  ImageFeatures ahead_features;
  cv::Mat ahead_processed;
  Ahead next;
  read(&next);
  for (int k = 1; next.have; ++k) {
    Ahead current = std::move(next);
    read(&next);
    if (current.edges) std::swap(features, ahead_features);
    FrameStat stat;
    stat.frame = k;
    const Clock::time_point t0 = Clock::now();
    // The next frame's first stage, on one worker during this frame's
    // weighting; it writes only ahead_features and ahead_processed, which
    // nothing of this frame reads.
    const std::function<void()> look_ahead = [&] {
      if (!options.look_ahead || !next.have || next.bad) return;
      const Clock::time_point ta = Clock::now();
      view.Prepare(next.frame, &ahead_processed);
      extractor.ComputeEdges(ahead_processed, &ahead_features, nullptr);
      next.edges = true;
      stat.lookahead_ms = MsSince(ta);
    };
    FilterStepSummary step;
    if (current.bad) {
      step = filter.Step(k, &likelihood, false, &look_ahead);
      stat.skipped = true;
      summary.skipped_frames.push_back(k);
    } else {
      if (!current.edges) {
        view.Prepare(current.frame, &processed);
        extractor.ComputeEdges(processed, &features, &pool);
      }
      extractor.ComputeDistances(&features, &pool);
      stat.features_ms = MsSince(t0);
      likelihood.SetFrame(
          &features,
          StabilisationTarget(config.likelihood.prior, setup->initial,
                              model.rest_pose, filter.estimate()));
      // The local search's candidates from the hands' colour
      // (hand_proposals.h; they need the colour references), found on one
      // worker during the weighting after the look-ahead: they read only
      // this frame's colour bins and the last estimate, and the search that
      // uses them starts after the weighting.
      const bool propose = config.HandProposalsOn();
      const Pose from = filter.estimate();
      const std::function<void()> alongside = [&] {
        look_ahead();
        if (!propose) return;
        const Clock::time_point tp = Clock::now();
        proposer.Propose(features.bins, features.colour_bins,
                         features.colour_soft, from, &proposal_poses,
                         &proposal_sides);
        stat.proposals = static_cast<int>(proposal_poses.size());
        stat.proposals_ms = MsSince(tp);
      };
      if (propose) {
        filter.SetSearchProposalsFrom(&proposal_poses, &proposal_sides);
      }
      step = filter.Step(k, &likelihood, true, &alongside);
    }
    stat.weighting_ms = step.weighting_ms;
    stat.resampling_ms = step.resampling_ms;
    stat.ess = step.ess;
    stat.min_cost = step.min_cost;
    stat.search_gain = step.search_gain;
    summary.estimate.frames.push_back(k);
    summary.estimate.poses.push_back(filter.estimate());
    // With smoothing, frame k - lag is final now (frame 0, the
    // initialisation, always is).
    if (lag > 0 && k - lag >= 1) {
      summary.estimate.poses[k - lag] = filter.LaggedEstimate(lag);
    }
    stat.ms = MsSince(t0);
    summary.frames.push_back(stat);
    if (overlay) {
      cv::Mat shown;
      if (!spare_overlay.empty()) {
        shown = std::move(spare_overlay.back());
        spare_overlay.pop_back();
      }
      if (current.bad) {
        shown.create(input_camera.height, input_camera.width, CV_8UC3);
        shown.setTo(cv::Scalar::all(0));
      } else {
        current.frame.copyTo(shown);
      }
      pending_overlay.emplace_back(k, std::move(shown));
      write_overlay(k - lag);
    }
    char extra[64];
    std::snprintf(extra, sizeof(extra), "ESS %.0f", step.ess);
    progress.Update(k + 1, extra);
  }
  // The last frames' estimates under the last weights, each as far back as
  // the sequence allows.
  const int last = static_cast<int>(summary.estimate.poses.size()) - 1;
  for (int l = std::min(lag, last) - 1; l >= 1; --l) {
    summary.estimate.poses[last - l] = filter.LaggedEstimate(l);
  }
  if (overlay) {
    write_overlay(last);
    overlay->Close();
  }

  double total_ms = 0.0;
  std::vector<double> ms;
  for (const FrameStat& s : summary.frames) {
    total_ms += s.ms;
    ms.push_back(s.ms);
    summary.features_ms += s.features_ms;
    summary.weighting_ms += s.weighting_ms;
    summary.resampling_ms += s.resampling_ms;
    summary.lookahead_ms += s.lookahead_ms;
  }
  std::sort(ms.begin(), ms.end());
  const std::size_t n = ms.size();
  summary.ms_per_frame_median =
      n == 0 ? 0.0 : (n % 2 ? ms[n / 2] : 0.5 * (ms[n / 2 - 1] + ms[n / 2]));
  summary.fps = total_ms > 0.0 ? 1000.0 * n / total_ms : 0.0;
  char extra[96];
  std::snprintf(extra, sizeof(extra), "%.1f frames/s compute", summary.fps);
  progress.Finish(extra);
  return summary;
}

nlohmann::json RunJson(const TrackSummary& summary,
                       const TrackRunOptions& options,
                       const std::string& input) {
  using nlohmann::json;
  json per_frame = json::array();
  const bool proposals = options.config.HandProposalsOn();
  const bool search = options.config.filter.search_rounds > 0 || proposals;
  for (const FrameStat& s : summary.frames) {
    json frame = {{"frame", s.frame},
                  {"ms", s.ms},
                  {"ess", s.ess},
                  {"features_ms", s.features_ms},
                  {"weighting_ms", s.weighting_ms},
                  {"lookahead_ms", s.lookahead_ms},
                  {"resampling_ms", s.resampling_ms},
                  {"min_cost", s.min_cost},
                  {"skipped", s.skipped}};
    if (search) frame["search_gain"] = {s.search_gain[0], s.search_gain[1]};
    if (proposals) {
      frame["proposals"] = s.proposals;
      frame["proposals_ms"] = s.proposals_ms;
    }
    per_frame.push_back(std::move(frame));
  }
  json rects = json::object();
  for (Side s : kSides) {
    const cv::Rect& r = summary.reference_rect[static_cast<int>(s)];
    if (r.area() > 0) {
      rects[s == Side::kRight ? "right" : "left"] = {r.x, r.y, r.width,
                                                     r.height};
    }
  }
  const std::size_t n = summary.frames.size();
  const double per = n > 0 ? 1.0 / n : 0.0;
  return json{
      {"version", kVersion},
      {"input", input},
      {"seed", options.config.filter.seed},
      {"threads", options.threads},
      {"particles", options.config.filter.particles},
      {"config", ConfigToJson(options.config)},
      {"frame_count", n},
      {"fps", summary.fps},
      {"ms_per_frame_median", summary.ms_per_frame_median},
      {"per_frame", per_frame},
      {"skipped_frames", summary.skipped_frames},
      {"hand_rect", rects},
      {"processing",
       {{"width", summary.processing_width},
        {"height", summary.processing_height},
        {"scale", summary.processing_scale},
        {"gain", summary.gain},
        {"grey_p99", summary.grey_p99}}},
      {"extension_allowance_deg",
       {{"right", summary.extension_allowance[0] * 180.0 / std::numbers::pi},
        {"left", summary.extension_allowance[1] * 180.0 / std::numbers::pi}}},
      {"overlay", summary.overlay_target},
      {"timing",
       {{"features_ms", summary.features_ms * per},
        {"weighting_ms", summary.weighting_ms * per},
        {"lookahead_ms", summary.lookahead_ms * per},
        {"resampling_ms", summary.resampling_ms * per},
        {"total_features_ms", summary.features_ms},
        {"total_weighting_ms", summary.weighting_ms},
        {"total_lookahead_ms", summary.lookahead_ms},
        {"total_resampling_ms", summary.resampling_ms}}},
  };
}

}  // namespace qmocap::pf
