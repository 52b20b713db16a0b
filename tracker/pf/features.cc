#include "tracker/pf/features.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "tracker/model/error.h"

namespace qmocap::pf {
namespace {

void Require(bool ok, const std::string& source, const std::string& field,
             const std::string& message) {
  if (!ok) throw InputError(source, field, message);
}

// Gradient orientation in whole degrees [0, 180) from central differences.
unsigned char OrientationAt(const cv::Mat& grey, int x, int y) {
  const int x0 = std::max(x - 1, 0), x1 = std::min(x + 1, grey.cols - 1);
  const int y0 = std::max(y - 1, 0), y1 = std::min(y + 1, grey.rows - 1);
  const double gx =
      grey.at<unsigned char>(y, x1) - grey.at<unsigned char>(y, x0);
  const double gy =
      grey.at<unsigned char>(y1, x) - grey.at<unsigned char>(y0, x);
  double deg = std::atan2(gy, gx) * (180.0 / 3.14159265358979323846);
  if (deg < 0.0) deg += 180.0;
  int d = static_cast<int>(deg + 0.5);
  if (d >= 180) d -= 180;
  return static_cast<unsigned char>(d);
}

}  // namespace

void FeatureOptions::Check(const std::string& source) const {
  Require(std::isfinite(blur_sigma_px) && blur_sigma_px >= 0.0, source,
          "features.blur_sigma_px", "must be finite and >= 0");
  Require(std::isfinite(canny_low) && canny_low >= 0.0, source,
          "features.canny_low", "must be finite and >= 0");
  Require(std::isfinite(canny_high) && canny_high >= canny_low, source,
          "features.canny_high", "must be finite and >= canny_low");
  Require(std::isfinite(dt_truncate_px) && dt_truncate_px > 0.0f, source,
          "features.dt_truncate_px", "must be > 0");
  Require(dt_mask == 0 || dt_mask == 3 || dt_mask == 5, source,
          "features.dt_mask", "must be 0 (exact), 3 or 5");
  Require(std::isfinite(normal_flow_px) && normal_flow_px >= 0.0, source,
          "features.normal_flow_px", "must be finite and >= 0");
  Require(std::isfinite(motion_min_diff) && motion_min_diff >= 0.0, source,
          "features.motion_min_diff", "must be finite and >= 0");
  Require(std::isfinite(min_gradient) && min_gradient > 0.0, source,
          "features.min_gradient", "must be > 0");
  Require(motion_dilate_px >= 0 && motion_dilate_px <= 10, source,
          "features.motion_dilate_px", "must be in [0, 10]");
  Require(std::isfinite(k_of) && k_of > 0.0, source, "edges.k_of",
          "must be > 0");
  Require(colour_bins >= 2 && colour_bins <= 64, source, "colour.bins",
          "must be in [2, 64]");
}

FeatureExtractor::FeatureExtractor(FeatureOptions options) : options_(options) {
  options_.Check();
  lut_.create(1, 256, CV_8U);
  for (int v = 0; v < 256; ++v) {
    lut_.at<unsigned char>(0, v) =
        static_cast<unsigned char>(v * options_.colour_bins / 256);
  }
}

void FeatureExtractor::Reset() { prev_grey_.release(); }

void FeatureExtractor::Dt(const cv::Mat& edges, const cv::Mat& grey,
                          bool orientation, cv::Mat* inv, cv::Mat* labels,
                          std::vector<unsigned char>* table, cv::Mat* dt,
                          cv::Mat* orient) {
  cv::bitwise_not(edges, *inv);
  const float truncate = options_.dt_truncate_px;
  if (!orientation) {
    cv::distanceTransform(
        *inv, *dt, cv::DIST_L2,
        options_.dt_mask == 0 ? cv::DIST_MASK_PRECISE : options_.dt_mask,
        CV_32F);
    cv::min(*dt, truncate, *dt);
    return;
  }
  // DIST_LABEL_PIXEL numbers the zero pixels of `inv` (the edge pixels) 1, 2,
  // ... in row-major order; table[label] is that edge pixel's orientation.
  cv::distanceTransform(*inv, *dt, *labels, cv::DIST_L2,
                        options_.dt_mask == 0 ? 5 : options_.dt_mask,
                        cv::DIST_LABEL_PIXEL);
  cv::min(*dt, truncate, *dt);
  table->clear();
  table->push_back(kNoOrientation);
  for (int y = 0; y < edges.rows; ++y) {
    const unsigned char* e = edges.ptr<unsigned char>(y);
    for (int x = 0; x < edges.cols; ++x) {
      if (e[x]) table->push_back(OrientationAt(grey, x, y));
    }
  }
  orient->create(edges.size(), CV_8U);
  const int n = static_cast<int>(table->size());
  for (int y = 0; y < edges.rows; ++y) {
    const int* l = labels->ptr<int>(y);
    unsigned char* o = orient->ptr<unsigned char>(y);
    for (int x = 0; x < edges.cols; ++x) {
      o[x] = l[x] > 0 && l[x] < n ? (*table)[l[x]] : kNoOrientation;
    }
  }
}

void FeatureExtractor::MotionEdges(const cv::Mat& grey, const cv::Mat& edges,
                                   cv::Mat* moving) {
  moving->create(grey.size(), CV_8U);
  moving->setTo(0);
  const int w = grey.cols, h = grey.rows;
  if (options_.motion == MotionMode::kFarneback) {
    cv::calcOpticalFlowFarneback(prev_grey_, grey, scratch_flow_, 0.5, 3, 15, 3,
                                 5, 1.2, 0);
    const double t2 = options_.normal_flow_px * options_.normal_flow_px;
    for (int y = 0; y < h; ++y) {
      const unsigned char* e = edges.ptr<unsigned char>(y);
      const cv::Point2f* f = scratch_flow_.ptr<cv::Point2f>(y);
      unsigned char* m = moving->ptr<unsigned char>(y);
      for (int x = 0; x < w; ++x) {
        if (e[x] && f[x].x * f[x].x + f[x].y * f[x].y > t2) m[x] = 255;
      }
    }
    return;
  }
  // |I_t|, optionally as a max over a small neighbourhood so that an edge
  // pixel that just moved onto uniform background still counts.
  cv::absdiff(grey, prev_grey_, scratch_diff_);
  if (options_.motion_dilate_px > 0) {
    const int k = 2 * options_.motion_dilate_px + 1;
    cv::dilate(scratch_diff_, scratch_diff_,
               cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k)));
  }
  const double min_diff = options_.motion_min_diff;
  const bool normal_flow = options_.motion == MotionMode::kNormalFlow;
  const double nf = options_.normal_flow_px;
  const double min_grad = options_.min_gradient;
  for (int y = 1; y + 1 < h; ++y) {
    const unsigned char* e = edges.ptr<unsigned char>(y);
    const unsigned char* d = scratch_diff_.ptr<unsigned char>(y);
    const unsigned char* g0 = grey.ptr<unsigned char>(y - 1);
    const unsigned char* g1 = grey.ptr<unsigned char>(y);
    const unsigned char* g2 = grey.ptr<unsigned char>(y + 1);
    unsigned char* m = moving->ptr<unsigned char>(y);
    for (int x = 1; x + 1 < w; ++x) {
      if (!e[x] || d[x] <= min_diff) continue;
      if (normal_flow) {
        // Central differences: grey levels per pixel.
        const double gx = 0.5 * (g1[x + 1] - g1[x - 1]);
        const double gy = 0.5 * (g2[x] - g0[x]);
        const double grad = std::max(std::sqrt(gx * gx + gy * gy), min_grad);
        if (d[x] < nf * grad) continue;
      }
      m[x] = 255;
    }
  }
}

void FeatureExtractor::Compute(const cv::Mat& bgr, ImageFeatures* out,
                               ThreadPool* pool) {
  CV_Assert(bgr.type() == CV_8UC3);
  out->width = bgr.cols;
  out->height = bgr.rows;
  out->colour_bins = options_.colour_bins;
  out->dt_truncate_px = options_.dt_truncate_px;
  const bool motion = options_.motion != MotionMode::kNone &&
                      !prev_grey_.empty() && prev_grey_.size() == bgr.size();

  // Stage 1: grey + Canny | colour bins.  Stage 2: DT of all edges | motion
  // edges + their DT. Each stage's two jobs touch disjoint outputs.
  auto stage1 = [&](int job) {
    if (job == 0) {
      cv::cvtColor(bgr, out->grey, cv::COLOR_BGR2GRAY);
      if (options_.blur_sigma_px > 0.0) {
        cv::GaussianBlur(out->grey, out->grey, cv::Size(0, 0),
                         options_.blur_sigma_px);
      }
      cv::Canny(out->grey, out->edges, options_.canny_low, options_.canny_high);
    } else {
      cv::LUT(bgr, lut_, out->bins);
    }
  };
  auto stage2 = [&](int job) {
    if (job == 0) {
      Dt(out->edges, out->grey, options_.orientation, &scratch_inv_, &labels_,
         &table_, &out->dt_all, &orient_all_);
    } else if (motion) {
      MotionEdges(out->grey, out->edges, &out->moving);
      Dt(out->moving, out->grey, false, &scratch_inv_of_, nullptr, nullptr,
         &scratch_dt_of_, nullptr);
    }
  };
  if (pool != nullptr && pool->size() >= 2) {
    pool->RunOnAll([&](int w) {
      if (w < 2) stage1(w);
    });
    pool->RunOnAll([&](int w) {
      if (w < 2) stage2(w);
    });
  } else {
    stage1(0);
    stage1(1);
    stage2(0);
    stage2(1);
  }
  out->has_motion = motion;
  if (motion) {
    // eq. (13), point-wise: min(d_all, K_of d_of), still truncated; the
    // orientation follows the edge set that won.
    const float k_of = static_cast<float>(options_.k_of);
    out->dt.create(out->dt_all.size(), CV_32F);
    if (options_.orientation)
      out->orientation.create(out->dt_all.size(), CV_8U);
    for (int y = 0; y < out->dt.rows; ++y) {
      const float* a = out->dt_all.ptr<float>(y);
      const float* m = scratch_dt_of_.ptr<float>(y);
      float* d = out->dt.ptr<float>(y);
      for (int x = 0; x < out->dt.cols; ++x) {
        const float mo = k_of * m[x];
        d[x] = mo < a[x] ? mo : a[x];
      }
      if (options_.orientation) {
        const unsigned char* oa = orient_all_.ptr<unsigned char>(y);
        unsigned char* o = out->orientation.ptr<unsigned char>(y);
        for (int x = 0; x < out->dt.cols; ++x) {
          o[x] = k_of * m[x] < a[x] ? kAnyOrientation : oa[x];
        }
      }
    }
  } else {
    out->moving.release();
    out->dt_all.copyTo(out->dt);
    if (options_.orientation) orient_all_.copyTo(out->orientation);
  }
  // Keep this frame's grey for the next frame's motion.
  out->grey.copyTo(prev_grey_);
}

}  // namespace qmocap::pf
