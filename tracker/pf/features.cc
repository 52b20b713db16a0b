#include "tracker/pf/features.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <vector>

#include "tracker/model/error.h"
#include "tracker/pf/chamfer.h"

namespace qmocap::pf {
namespace {

// (ox, oy)[x] = the (gx[c], gy[c])[x] with the largest gx^2 + gy^2 (ties: the
// first channel), for x < w. Sobel derivatives of 8-bit channels, so the
// squares fit 32 bits.
void StrongestChannel(const std::array<const short*, 3>& gx,
                      const std::array<const short*, 3>& gy, int w, short* ox,
                      short* oy) {
  int x = 0;
#if defined(__SSE2__)
  const auto square = [](__m128i a, __m128i b, __m128i* lo, __m128i* hi) {
    const __m128i l = _mm_unpacklo_epi16(a, b);
    const __m128i h = _mm_unpackhi_epi16(a, b);
    *lo = _mm_madd_epi16(l, l);
    *hi = _mm_madd_epi16(h, h);
  };
  const auto select = [](__m128i mask, __m128i yes, __m128i no) {
    return _mm_or_si128(_mm_and_si128(mask, yes), _mm_andnot_si128(mask, no));
  };
  for (; x + 8 <= w; x += 8) {
    __m128i a[3], b[3], lo[3], hi[3];
    for (int c = 0; c < 3; ++c) {
      a[c] = _mm_loadu_si128(reinterpret_cast<const __m128i*>(gx[c] + x));
      b[c] = _mm_loadu_si128(reinterpret_cast<const __m128i*>(gy[c] + x));
      square(a[c], b[c], &lo[c], &hi[c]);
    }
    const __m128i c1_lo = _mm_cmpgt_epi32(lo[1], lo[0]);
    const __m128i c1_hi = _mm_cmpgt_epi32(hi[1], hi[0]);
    const __m128i m_lo = select(c1_lo, lo[1], lo[0]);
    const __m128i m_hi = select(c1_hi, hi[1], hi[0]);
    const __m128i c1 = _mm_packs_epi32(c1_lo, c1_hi);
    const __m128i c2 = _mm_packs_epi32(_mm_cmpgt_epi32(lo[2], m_lo),
                                       _mm_cmpgt_epi32(hi[2], m_hi));
    const __m128i sx = select(c2, a[2], select(c1, a[1], a[0]));
    const __m128i sy = select(c2, b[2], select(c1, b[1], b[0]));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(ox + x), sx);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(oy + x), sy);
  }
#endif
  for (; x < w; ++x) {
    int best = 0;
    int best_m = gx[0][x] * gx[0][x] + gy[0][x] * gy[0][x];
    for (int c = 1; c < 3; ++c) {
      const int m = gx[c][x] * gx[c][x] + gy[c][x] * gy[c][x];
      if (m > best_m) {
        best_m = m;
        best = c;
      }
    }
    ox[x] = gx[best][x];
    oy[x] = gy[best][x];
  }
}

void Require(bool ok, const std::string& source, const std::string& field,
             const std::string& message) {
  if (!ok) throw InputError(source, field, message);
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
  Require(std::isfinite(moving_canny_scale) && moving_canny_scale > 0.0 &&
              moving_canny_scale <= 1.0,
          source, "features.moving_canny_scale", "must be in (0, 1]");
  Require(std::isfinite(motion_noise_factor) && motion_noise_factor >= 0.0,
          source, "features.motion_noise_factor", "must be finite and >= 0");
  Require(motion_blur_px >= 0 && motion_blur_px <= 20, source,
          "features.motion_blur_px", "must be in [0, 20]");
  Require(motion_dilate_px >= 0 && motion_dilate_px <= 10, source,
          "features.motion_dilate_px", "must be in [0, 10]");
  Require(std::isfinite(k_of) && k_of > 0.0, source, "edges.k_of",
          "must be > 0");
  Require(colour_bins >= 2 && colour_bins <= 64, source, "colour.bins",
          "must be in [2, 64]");
  Require(std::isfinite(scale) && scale >= 0.0 && scale <= kMaxProcessingScale,
          source, "features.scale", "must be 'auto' or a number in (0, 2]");
  Require(std::isfinite(reference_px_per_m) && reference_px_per_m > 0.0, source,
          "features.reference_px_per_m", "must be > 0");
  Require(std::isfinite(gain) && gain >= 0.0 && gain <= kMaxGain, source,
          "features.gain", "must be 'auto' or a number in (0, 8]");
  Require(std::isfinite(auto_gain_level) && auto_gain_level > 0.0 &&
              auto_gain_level <= 255.0,
          source, "features.auto_gain_level", "must be in (0, 255]");
  Require(std::isfinite(auto_gain_below) && auto_gain_below >= 0.0 &&
              auto_gain_below <= auto_gain_level,
          source, "features.auto_gain_below",
          "must be in [0, features.auto_gain_level]");
}

ExposureGain ChooseGain(const FeatureOptions& options, const cv::Mat& bgr) {
  ExposureGain g;
  if (options.gain > 0.0) {
    g.gain = options.gain;
    return g;
  }
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  std::array<std::int64_t, 256> histogram{};
  for (int y = 0; y < grey.rows; ++y) {
    const unsigned char* row = grey.ptr<unsigned char>(y);
    for (int x = 0; x < grey.cols; ++x) ++histogram[row[x]];
  }
  // The smallest level with at least 99 % of the pixels at or below it.
  const std::int64_t total = static_cast<std::int64_t>(grey.total());
  std::int64_t below = 0;
  g.grey_p99 = 255;
  for (int v = 0; v < 256; ++v) {
    below += histogram[v];
    if (100 * below >= 99 * total) {
      g.grey_p99 = v;
      break;
    }
  }
  if (g.grey_p99 < options.auto_gain_below) {
    g.gain =
        std::min(kMaxGain, options.auto_gain_level / std::max(1, g.grey_p99));
  }
  return g;
}

double PixelsPerMetre(const Camera& camera) {
  const double z = camera.camera_from_world.translation().z();
  if (!(z > 0.0)) return 0.0;
  return 0.5 * (camera.K(0, 0) + camera.K(1, 1)) / z;
}

ProcessingView MakeProcessingView(const FeatureOptions& options,
                                  const Camera& input) {
  double s = options.scale;
  if (s == 0.0) {
    const double ppm = PixelsPerMetre(input);
    const double ratio = ppm > 0.0 ? options.reference_px_per_m / ppm : 1.0;
    s = ratio * kAutoScaleSlack < 1.0 || ratio > kAutoScaleSlack ? ratio : 1.0;
    if (s > 1.0) {
      const double pixels = static_cast<double>(input.width) * input.height;
      s = std::min(
          {s, kMaxProcessingScale,
           std::max(1.0, std::sqrt(kMaxAutoProcessingPixels / pixels))});
    }
  }
  ProcessingView v;
  v.camera = input;
  v.input_width = input.width;
  v.input_height = input.height;
  v.scale = s;
  // At least 32 pixels a side.
  const int w = std::max(std::min(32, input.width),
                         static_cast<int>(std::lround(input.width * s)));
  const int h = std::max(std::min(32, input.height),
                         static_cast<int>(std::lround(input.height * s)));
  if (w != input.width || h != input.height) {
    v.camera = RescaleCamera(input, w, h);
    v.resized = true;
  }
  return v;
}

Eigen::Vector2d ProcessingView::ToInput(const Eigen::Vector2d& uv) const {
  if (!resized) return uv;
  return Eigen::Vector2d((uv.x() + 0.5) * input_width / camera.width - 0.5,
                         (uv.y() + 0.5) * input_height / camera.height - 0.5);
}

cv::Rect ProcessingView::ToProcessing(const cv::Rect& r) const {
  if (!resized) return r;
  const Eigen::Vector2d s(static_cast<double>(camera.width) / input_width,
                          static_cast<double>(camera.height) / input_height);
  const int x0 = static_cast<int>(std::floor(r.x * s.x()));
  const int y0 = static_cast<int>(std::floor(r.y * s.y()));
  const int x1 = static_cast<int>(std::ceil((r.x + r.width) * s.x()));
  const int y1 = static_cast<int>(std::ceil((r.y + r.height) * s.y()));
  return cv::Rect(x0, y0, std::max(1, x1 - x0), std::max(1, y1 - y0)) &
         cv::Rect(0, 0, camera.width, camera.height);
}

cv::Rect ProcessingView::ToInput(const cv::Rect& r) const {
  if (!resized) return r;
  const Eigen::Vector2d s = InputPerPixel();
  const int x0 = static_cast<int>(std::lround(r.x * s.x()));
  const int y0 = static_cast<int>(std::lround(r.y * s.y()));
  const int x1 = static_cast<int>(std::lround((r.x + r.width) * s.x()));
  const int y1 = static_cast<int>(std::lround((r.y + r.height) * s.y()));
  return cv::Rect(x0, y0, x1 - x0, y1 - y0);
}

void ProcessingView::Prepare(const cv::Mat& frame, cv::Mat* out) const {
  if (!resized) {
    if (gain == 1.0) {
      *out = frame;
      return;
    }
    if (out->data == frame.data) out->release();
    frame.convertTo(*out, -1, gain);
    return;
  }
  // Area averaging: the anti-aliased downscale; bilinear up.
  cv::resize(frame, *out, cv::Size(camera.width, camera.height), 0.0, 0.0,
             camera.width < frame.cols ? cv::INTER_AREA : cv::INTER_LINEAR);
  if (gain != 1.0) out->convertTo(*out, -1, gain);
}

FeatureExtractor::FeatureExtractor(FeatureOptions options) : options_(options) {
  options_.Check();
  // With orientation the DT of all edges is the labelled 5x5 one, as
  // cv::distanceTransform with labels uses whatever the mask.
  mask_all_ =
      ChamferMaskOf(options_.orientation || options_.dt_mask == 5 ? 5 : 3);
  mask_of_ = ChamferMaskOf(options_.dt_mask == 5 ? 5 : 3);
}

void FeatureExtractor::Reset() { prev_grey_.release(); }

void FeatureExtractor::MotionRows(const cv::Mat& grey, const cv::Mat& edges,
                                  int y0, int y1, cv::Mat* moving,
                                  int moving_row0) const {
  const int w = grey.cols, h = grey.rows;
  const int r = options_.motion_dilate_px;
  const double min_diff = options_.motion_min_diff;
  const bool normal_flow = options_.motion == MotionMode::kNormalFlow;
  const double nf = options_.normal_flow_px;
  const double min_grad = options_.min_gradient;
  // |I_t| as its maximum over the (2r + 1)^2 window within the image, so
  // that an edge pixel that just moved onto uniform background still counts:
  // the maximum over the window's rows, then over its columns, with r zeros
  // on either side of the row standing for the columns outside the image
  // (|I_t| >= 0, and the window holds the pixel itself).
  std::vector<unsigned char> rows_max(static_cast<std::size_t>(w + 2 * r));
  std::vector<unsigned char> window_max(static_cast<std::size_t>(w));
  unsigned char* __restrict vm = rows_max.data() + r;
  unsigned char* __restrict wm = window_max.data();
  for (int y = y0; y < y1; ++y) {
    unsigned char* m = moving->ptr<unsigned char>(y - moving_row0);
    std::fill_n(m, w, static_cast<unsigned char>(0));
    if (y < 1 || y + 1 >= h) continue;
    const unsigned char* e = edges.ptr<unsigned char>(y);
    if (w < 3 || cv::countNonZero(edges.row(y).colRange(1, w - 1)) == 0) {
      continue;
    }
    const int wy0 = std::max(y - r, 0), wy1 = std::min(y + r, h - 1);
    std::fill(rows_max.begin(), rows_max.end(), static_cast<unsigned char>(0));
    for (int yy = wy0; yy <= wy1; ++yy) {
      const unsigned char* __restrict a = grey.ptr<unsigned char>(yy);
      const unsigned char* __restrict b = prev_grey_.ptr<unsigned char>(yy);
      for (int x = 0; x < w; ++x) {
        const unsigned char d = a[x] > b[x] ? a[x] - b[x] : b[x] - a[x];
        vm[x] = d > vm[x] ? d : vm[x];
      }
    }
    std::copy_n(vm - r, w, wm);
    for (int k = -r + 1; k <= r; ++k) {
      for (int x = 0; x < w; ++x) {
        wm[x] = vm[x + k] > wm[x] ? vm[x + k] : wm[x];
      }
    }
    const unsigned char* g0 = grey.ptr<unsigned char>(y - 1);
    const unsigned char* g1 = grey.ptr<unsigned char>(y);
    const unsigned char* g2 = grey.ptr<unsigned char>(y + 1);
    for (int x = 1; x + 1 < w; ++x) {
      if (!e[x]) continue;
      const int d = wm[x];
      if (d <= min_diff) continue;
      if (normal_flow) {
        // Central differences: grey levels per pixel.
        const double gx = 0.5 * (g1[x + 1] - g1[x - 1]);
        const double gy = 0.5 * (g2[x] - g0[x]);
        const double grad = std::max(std::sqrt(gx * gx + gy * gy), min_grad);
        if (d < nf * grad) continue;
      }
      m[x] = 255;
    }
  }
}

void FeatureExtractor::FarnebackEdges(const cv::Mat& grey, const cv::Mat& edges,
                                      cv::Mat* moving) {
  moving->setTo(0);
  cv::calcOpticalFlowFarneback(prev_grey_, grey, scratch_flow_, 0.5, 3, 15, 3,
                               5, 1.2, 0);
  const double t2 = options_.normal_flow_px * options_.normal_flow_px;
  for (int y = 0; y < grey.rows; ++y) {
    const unsigned char* e = edges.ptr<unsigned char>(y);
    const cv::Point2f* f = scratch_flow_.ptr<cv::Point2f>(y);
    unsigned char* m = moving->ptr<unsigned char>(y);
    for (int x = 0; x < grey.cols; ++x) {
      if (e[x] && f[x].x * f[x].x + f[x].y * f[x].y > t2) m[x] = 255;
    }
  }
}

void FeatureExtractor::DtBand(bool motion, ImageFeatures* out, Band* band) {
  const int w = out->width, h = out->height;
  const ChamferBand rows{band->y0, band->y1};
  if (rows.y0 == rows.y1) return;
  const float truncate = options_.dt_truncate_px;
  const bool exact = options_.dt_mask == 0;
  if (motion && !exact) {
    const cv::Mat* src = &out->moving;
    int src_row0 = 0;
    if (options_.motion != MotionMode::kFarneback) {
      const ChamferBand in = ChamferInputRows(mask_of_, truncate, h, rows);
      band->moving.create(in.y1 - in.y0, w, CV_8U);
      MotionRows(out->grey, out->edges, in.y0, in.y1, &band->moving, in.y0);
      band->moving.rowRange(rows.y0 - in.y0, rows.y1 - in.y0)
          .copyTo(out->moving.rowRange(rows.y0, rows.y1));
      src = &band->moving;
      src_row0 = in.y0;
    }
    ChamferDt(*src, src_row0, w, h, mask_of_, truncate, rows, nullptr,
              &scratch_dt_of_, nullptr, &band->dt_of);
  }
  if (options_.orientation) {
    ChamferDt(out->edges, 0, w, h, mask_all_, truncate, rows, &out->grey,
              &out->dt_all, &orient_all_, &band->dt_all, ChamferIsa::kAuto,
              out->edge_orientation.empty() ? nullptr : &out->edge_orientation);
  } else if (!exact) {
    ChamferDt(out->edges, 0, w, h, mask_all_, truncate, rows, nullptr,
              &out->dt_all, nullptr, &band->dt_all);
  }
  if (!motion) {
    out->dt_all.rowRange(rows.y0, rows.y1)
        .copyTo(out->dt.rowRange(rows.y0, rows.y1));
    if (options_.orientation) {
      orient_all_.rowRange(rows.y0, rows.y1)
          .copyTo(out->orientation.rowRange(rows.y0, rows.y1));
    }
    return;
  }
  // eq. (13), point-wise: min(d_all, K_of d_of), still truncated; the
  // orientation follows the edge set that won.
  const float k_of = static_cast<float>(options_.k_of);
  for (int y = rows.y0; y < rows.y1; ++y) {
    const float* a = out->dt_all.ptr<float>(y);
    const float* m = scratch_dt_of_.ptr<float>(y);
    float* d = out->dt.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      const float mo = k_of * m[x];
      d[x] = mo < a[x] ? mo : a[x];
    }
    if (options_.orientation) {
      const unsigned char* __restrict oa = orient_all_.ptr<unsigned char>(y);
      unsigned char* __restrict o = out->orientation.ptr<unsigned char>(y);
      for (int x = 0; x < w; ++x) {
        // A select of bits, which vectorises.
        const auto moved =
            static_cast<unsigned char>(0u - (k_of * m[x] < a[x] ? 1u : 0u));
        o[x] = static_cast<unsigned char>((moved & kAnyOrientation) |
                                          (~moved & oa[x]));
      }
    }
  }
}

void FeatureExtractor::Compute(const cv::Mat& bgr, ImageFeatures* out,
                               ThreadPool* pool) {
  ComputeEdges(bgr, out, pool);
  ComputeDistances(out, pool);
}

void FeatureExtractor::ComputeEdges(const cv::Mat& bgr, ImageFeatures* out,
                                    ThreadPool* pool) {
  CV_Assert(bgr.type() == CV_8UC3);
  const int w = bgr.cols, h = bgr.rows;
  out->width = w;
  out->height = h;
  out->colour_bins = options_.colour_bins;
  out->colour_soft = options_.colour_soft;
  out->dt_truncate_px = options_.dt_truncate_px;
  const bool parallel = pool != nullptr && pool->size() >= 2;

  // Grey + Canny on this thread | colour bins.
  auto stage1 = [&](int job) {
    if (job == 0) {
      if (options_.blur_sigma_px > 0.0) {
        cv::cvtColor(bgr, raw_grey_, cv::COLOR_BGR2GRAY);
        cv::GaussianBlur(raw_grey_, out->grey, cv::Size(0, 0),
                         options_.blur_sigma_px);
      } else {
        cv::cvtColor(bgr, out->grey, cv::COLOR_BGR2GRAY);
      }
      // Canny from its 3x3 Sobel derivatives (as cv::Canny computes them), in
      // buffers kept across frames.
      if (options_.colour_edges) {
        if (options_.blur_sigma_px > 0.0) {
          cv::GaussianBlur(bgr, blurred_bgr_, cv::Size(0, 0),
                           options_.blur_sigma_px);
        } else {
          bgr.copyTo(blurred_bgr_);
        }
        cv::split(blurred_bgr_, channels_);
        for (int c = 0; c < 3; ++c) {
          cv::Sobel(channels_[c], channel_dx_[c], CV_16S, 1, 0, 3, 1, 0,
                    cv::BORDER_REPLICATE);
          cv::Sobel(channels_[c], channel_dy_[c], CV_16S, 0, 1, 3, 1, 0,
                    cv::BORDER_REPLICATE);
        }
        dx_.create(h, w, CV_16S);
        dy_.create(h, w, CV_16S);
        for (int y = 0; y < h; ++y) {
          std::array<const short*, 3> gx, gy;
          for (int c = 0; c < 3; ++c) {
            gx[c] = channel_dx_[c].ptr<short>(y);
            gy[c] = channel_dy_[c].ptr<short>(y);
          }
          StrongestChannel(gx, gy, w, dx_.ptr<short>(y), dy_.ptr<short>(y));
        }
      } else {
        cv::Sobel(out->grey, dx_, CV_16S, 1, 0, 3, 1, 0, cv::BORDER_REPLICATE);
        cv::Sobel(out->grey, dy_, CV_16S, 0, 1, 3, 1, 0, cv::BORDER_REPLICATE);
      }
      cv::Canny(dx_, dy_, out->edges, options_.canny_low, options_.canny_high);
      if (options_.moving_canny_scale < 1.0 &&
          options_.motion != MotionMode::kNone && !prev_grey_.empty() &&
          prev_grey_.size() == out->grey.size()) {
        const double s = options_.moving_canny_scale;
        cv::Canny(dx_, dy_, weak_edges_, s * options_.canny_low,
                  s * options_.canny_high);
        cv::absdiff(out->grey, prev_grey_, changed_);
        // Averaged over 5x5 pixels: a moving limb changes a whole region,
        // noise single pixels.
        cv::blur(changed_, changed_, cv::Size(5, 5), cv::Point(-1, -1),
                 cv::BORDER_REPLICATE);
        // Changed: |I_t| above motion_min_diff and above the sensor noise,
        // motion_noise_factor times the frame's median |I_t| (most of a
        // frame does not move).
        std::array<int, 256> counts{};
        for (int y = 0; y < changed_.rows; ++y) {
          const unsigned char* c = changed_.ptr<unsigned char>(y);
          for (int x = 0; x < changed_.cols; ++x) ++counts[c[x]];
        }
        const long half = static_cast<long>(changed_.total()) / 2;
        long seen = 0;
        int median = 0;
        while (median < 255 && seen + counts[median] <= half) {
          seen += counts[median++];
        }
        const double threshold = std::max(
            options_.motion_min_diff, options_.motion_noise_factor * median);
        cv::threshold(changed_, changed_, threshold, 255, cv::THRESH_BINARY);
        const int r = options_.motion_blur_px;
        if (r > 0) {
          cv::dilate(changed_, changed_,
                     cv::getStructuringElement(cv::MORPH_RECT,
                                               cv::Size(2 * r + 1, 2 * r + 1)));
        }
        cv::bitwise_and(weak_edges_, changed_, weak_edges_);
        cv::bitwise_or(out->edges, weak_edges_, out->edges);
      }
      if (options_.colour_edges) {
        out->edge_orientation.create(h, w, CV_8U);
        for (int y = 0; y < h; ++y) {
          const unsigned char* e = out->edges.ptr<unsigned char>(y);
          const short* gx = dx_.ptr<short>(y);
          const short* gy = dy_.ptr<short>(y);
          unsigned char* o = out->edge_orientation.ptr<unsigned char>(y);
          for (int x = 0; x < w; ++x) {
            o[x] = e[x] ? OrientationOfGradient(gx[x], gy[x]) : 0;
          }
        }
      } else {
        out->edge_orientation.release();
      }
    } else if (options_.colour_soft) {
      bgr.copyTo(out->bins);
    } else {
      // Bin v * N_b / 256 of every byte.
      out->bins.create(bgr.size(), CV_8UC3);
      const unsigned n = static_cast<unsigned>(options_.colour_bins);
      for (int y = 0; y < h; ++y) {
        const unsigned char* __restrict s = bgr.ptr<unsigned char>(y);
        unsigned char* __restrict b = out->bins.ptr<unsigned char>(y);
        const int bytes = 3 * w;  // not reloaded through the char pointers
        for (int x = 0; x < bytes; ++x) {
          b[x] = static_cast<unsigned char>((s[x] * n) >> 8);
        }
      }
    }
  };
  if (parallel) {
    pool->RunOnAll([&](int worker) {
      if (worker < 2) stage1(worker);
    });
  } else {
    stage1(0);
    stage1(1);
  }
}

void FeatureExtractor::ComputeDistances(ImageFeatures* out, ThreadPool* pool) {
  const int w = out->width, h = out->height;
  CV_Assert(out->grey.rows == h && out->grey.cols == w &&
            out->edges.size() == out->grey.size());
  const bool motion = options_.motion != MotionMode::kNone &&
                      !prev_grey_.empty() &&
                      prev_grey_.size() == out->grey.size();
  const bool parallel = pool != nullptr && pool->size() >= 2;

  // Stage 2, in bands of rows, one per worker: moving edges, both DTs and
  // eq. (13).
  out->dt_all.create(h, w, CV_32F);
  out->dt.create(h, w, CV_32F);
  if (options_.orientation) {
    orient_all_.create(h, w, CV_8U);
    out->orientation.create(h, w, CV_8U);
  } else {
    out->orientation.release();
  }
  if (motion) {
    out->moving.create(h, w, CV_8U);
    scratch_dt_of_.create(h, w, CV_32F);
    if (options_.motion == MotionMode::kFarneback) {
      FarnebackEdges(out->grey, out->edges, &out->moving);
    }
  } else {
    out->moving.release();
  }
  if (options_.dt_mask == 0) {
    // Exact Euclidean DTs (not banded); with orientation d_all is the
    // labelled 5x5 chamfer one.
    const float truncate = options_.dt_truncate_px;
    if (!options_.orientation) {
      cv::bitwise_not(out->edges, scratch_inv_);
      cv::distanceTransform(scratch_inv_, out->dt_all, cv::DIST_L2,
                            cv::DIST_MASK_PRECISE, CV_32F);
      cv::min(out->dt_all, truncate, out->dt_all);
    }
    if (motion) {
      if (options_.motion != MotionMode::kFarneback) {
        MotionRows(out->grey, out->edges, 0, h, &out->moving, 0);
      }
      cv::bitwise_not(out->moving, scratch_inv_of_);
      cv::distanceTransform(scratch_inv_of_, scratch_dt_of_, cv::DIST_L2,
                            cv::DIST_MASK_PRECISE, CV_32F);
      cv::min(scratch_dt_of_, truncate, scratch_dt_of_);
    }
  }
  const int n_bands = parallel ? pool->size() : 1;
  bands_.resize(n_bands);
  for (int b = 0; b < n_bands; ++b) {
    bands_[b].y0 = h * b / n_bands;
    bands_[b].y1 = h * (b + 1) / n_bands;
  }
  if (parallel) {
    pool->RunOnAll([&](int worker) { DtBand(motion, out, &bands_[worker]); });
  } else {
    DtBand(motion, out, &bands_[0]);
  }
  out->has_motion = motion;
  // Keep this frame's grey for the next frame's motion.
  out->grey.copyTo(prev_grey_);
}

}  // namespace qmocap::pf
