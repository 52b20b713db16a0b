#include "tracker/pf/chamfer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/core.hpp>

#include "tracker/pf/features.h"

namespace qmocap::pf {
namespace {

constexpr int kBorder = 2;  // buffer columns / rows around the band
constexpr int kGradRange = 255;
constexpr int kGradSide = 2 * kGradRange + 1;
// The cap on distances (1/65536 px) when the truncation is larger: above any
// distance within an image of kMaxSide x kMaxSide pixels, and small enough
// that the cap plus a mask weight fits an int32.
constexpr std::int32_t kMaxCap = 1 << 30;
constexpr int kMaxSide = 8192;

unsigned char OrientationOf(int gx, int gy) {
  double deg = std::atan2(static_cast<double>(gy), static_cast<double>(gx)) *
               (180.0 / 3.14159265358979323846);
  if (deg < 0.0) deg += 180.0;
  int d = static_cast<int>(deg + 0.5);
  if (d >= 180) d -= 180;
  return static_cast<unsigned char>(d);
}

// orientation[(gy + 255) * 511 + gx + 255] for grey differences in
// [-255, 255].
const std::vector<unsigned char>& OrientationTable() {
  static const std::vector<unsigned char> table = [] {
    std::vector<unsigned char> t(kGradSide * kGradSide);
    for (int gy = -kGradRange; gy <= kGradRange; ++gy) {
      for (int gx = -kGradRange; gx <= kGradRange; ++gx) {
        t[(gy + kGradRange) * kGradSide + gx + kGradRange] =
            OrientationOf(gx, gy);
      }
    }
    return t;
  }();
  return table;
}

// The smallest distance (1/65536 px) that is not below `truncate`, capped.
std::int32_t CapOf(float truncate) {
  const double m = std::ceil(static_cast<double>(truncate) * 65536.0);
  return m >= kMaxCap ? kMaxCap : static_cast<std::int32_t>(m);
}

// The least weight of a mask move per row it crosses.
std::int32_t RowCost(const ChamferMask& mask) {
  std::int32_t c = std::min(mask.hv, mask.diag);
  if (mask.size == 5) c = std::min(c, (mask.knight + 1) / 2);
  return c;
}

// Keeps candidate (t, o) when it is strictly smaller, so that among equal
// candidates the first one offered wins.
template <bool kOrient>
inline void Offer(std::int32_t t, unsigned char o, std::int32_t* best,
                  unsigned char* best_o) {
  const bool take = t < *best;
  *best = take ? t : *best;
  if constexpr (kOrient) *best_o = take ? o : *best_o;
}

template <bool kOrient, int kSize>
void Run(const cv::Mat& src, int src_row0, int width, const ChamferMask& mask,
         std::int32_t cap, float truncate, int c0, int c1, ChamferBand band,
         const cv::Mat* grey, cv::Mat* dt, cv::Mat* orient,
         ChamferBuffers* buffers) {
  const int w = width;
  const int stride = w + 2 * kBorder;
  const int rows = c1 - c0 + 2 * kBorder;
  const std::size_t size = static_cast<std::size_t>(stride) * rows;
  if (buffers->dist.size() < size) buffers->dist.resize(size);
  if (kOrient && buffers->orient.size() < size) buffers->orient.resize(size);
  std::int32_t* const dist = buffers->dist.data();
  unsigned char* const ori = kOrient ? buffers->orient.data() : nullptr;
  const std::int32_t hv = mask.hv, dg = mask.diag, kn = mask.knight;

  auto fill_row = [&](int r) {
    std::fill_n(dist + static_cast<std::size_t>(r) * stride, stride, cap);
    if constexpr (kOrient) {
      std::fill_n(ori + static_cast<std::size_t>(r) * stride, stride,
                  kNoOrientation);
    }
  };
  fill_row(0);
  fill_row(1);
  fill_row(rows - 2);
  fill_row(rows - 1);

  // Forward pass.
  for (int y = c0; y < c1; ++y) {
    const int r = y - c0 + kBorder;
    std::int32_t* __restrict cur =
        dist + static_cast<std::size_t>(r) * stride + kBorder;
    const std::int32_t* __restrict u1 = cur - stride;
    const std::int32_t* __restrict u2 = cur - 2 * stride;
    unsigned char* __restrict oc =
        kOrient ? ori + static_cast<std::size_t>(r) * stride + kBorder
                : nullptr;
    const unsigned char* __restrict o1 = kOrient ? oc - stride : nullptr;
    const unsigned char* __restrict o2 = kOrient ? oc - 2 * stride : nullptr;
    const unsigned char* __restrict s = src.ptr<unsigned char>(y - src_row0);
    cur[-1] = cur[-2] = cur[w] = cur[w + 1] = cap;
    if constexpr (kOrient) {
      oc[-1] = oc[-2] = oc[w] = oc[w + 1] = kNoOrientation;
    }
    for (int j = 0; j < w; ++j) {
      std::int32_t t = cap;
      unsigned char o = kNoOrientation;
      if constexpr (kSize == 5) {
        Offer<kOrient>(u2[j - 1] + kn, kOrient ? o2[j - 1] : 0, &t, &o);
        Offer<kOrient>(u2[j + 1] + kn, kOrient ? o2[j + 1] : 0, &t, &o);
        Offer<kOrient>(u1[j - 2] + kn, kOrient ? o1[j - 2] : 0, &t, &o);
      }
      Offer<kOrient>(u1[j - 1] + dg, kOrient ? o1[j - 1] : 0, &t, &o);
      Offer<kOrient>(u1[j] + hv, kOrient ? o1[j] : 0, &t, &o);
      Offer<kOrient>(u1[j + 1] + dg, kOrient ? o1[j + 1] : 0, &t, &o);
      if constexpr (kSize == 5) {
        Offer<kOrient>(u1[j + 2] + kn, kOrient ? o1[j + 2] : 0, &t, &o);
      }
      cur[j] = s[j] ? 0 : t;
      if constexpr (kOrient) oc[j] = o;
    }
    if constexpr (kOrient) {
      for (int j = 0; j < w; ++j) {
        if (s[j]) oc[j] = GradientOrientation(*grey, j, y);
      }
    }
    // Source pixels hold 0, which the left neighbour never beats.
    for (int j = 0; j < w; ++j) {
      std::int32_t t = cur[j];
      unsigned char o = kOrient ? oc[j] : 0;
      Offer<kOrient>(cur[j - 1] + hv, kOrient ? oc[j - 1] : 0, &t, &o);
      cur[j] = t;
      if constexpr (kOrient) oc[j] = o;
    }
  }

  // Backward pass.
  const float scale = 1.0f / 65536.0f;
  for (int y = c1 - 1; y >= c0; --y) {
    const int r = y - c0 + kBorder;
    std::int32_t* __restrict cur =
        dist + static_cast<std::size_t>(r) * stride + kBorder;
    const std::int32_t* __restrict d1 = cur + stride;
    const std::int32_t* __restrict d2 = cur + 2 * stride;
    unsigned char* __restrict oc =
        kOrient ? ori + static_cast<std::size_t>(r) * stride + kBorder
                : nullptr;
    const unsigned char* __restrict o1 = kOrient ? oc + stride : nullptr;
    const unsigned char* __restrict o2 = kOrient ? oc + 2 * stride : nullptr;
    for (int j = 0; j < w; ++j) {
      std::int32_t t = cur[j];
      unsigned char o = kOrient ? oc[j] : 0;
      if constexpr (kSize == 5) {
        Offer<kOrient>(d2[j + 1] + kn, kOrient ? o2[j + 1] : 0, &t, &o);
        Offer<kOrient>(d2[j - 1] + kn, kOrient ? o2[j - 1] : 0, &t, &o);
        Offer<kOrient>(d1[j + 2] + kn, kOrient ? o1[j + 2] : 0, &t, &o);
      }
      Offer<kOrient>(d1[j + 1] + dg, kOrient ? o1[j + 1] : 0, &t, &o);
      Offer<kOrient>(d1[j] + hv, kOrient ? o1[j] : 0, &t, &o);
      Offer<kOrient>(d1[j - 1] + dg, kOrient ? o1[j - 1] : 0, &t, &o);
      if constexpr (kSize == 5) {
        Offer<kOrient>(d1[j - 2] + kn, kOrient ? o1[j - 2] : 0, &t, &o);
      }
      cur[j] = t;
      if constexpr (kOrient) oc[j] = o;
    }
    for (int j = w - 1; j >= 0; --j) {
      std::int32_t t = cur[j];
      unsigned char o = kOrient ? oc[j] : 0;
      Offer<kOrient>(cur[j + 1] + hv, kOrient ? oc[j + 1] : 0, &t, &o);
      cur[j] = t;
      if constexpr (kOrient) oc[j] = o;
    }
    if (y < band.y0 || y >= band.y1) continue;
    float* __restrict d = dt->ptr<float>(y);
    for (int j = 0; j < w; ++j) {
      d[j] = cur[j] < cap ? static_cast<float>(cur[j]) * scale : truncate;
    }
    if constexpr (kOrient) {
      unsigned char* __restrict od = orient->ptr<unsigned char>(y);
      for (int j = 0; j < w; ++j) {
        od[j] = cur[j] < cap ? oc[j] : kNoOrientation;
      }
    }
  }
}

// The orientation DT with distance and orientation in one int32 key,
// distance << 8 | orientation, for caps below kMaxPackedCap: one compare and
// one select per candidate, on int32 only, which the compiler vectorises.
constexpr std::int32_t kMaxPackedCap = (1 << 22);
constexpr std::int32_t kLow = 0xFF;

// Keeps candidate key t when its distance is strictly smaller than best's.
inline std::int32_t OfferKey(std::int32_t t, std::int32_t best) {
  return t < (best & ~kLow) ? t : best;
}

template <int kSize>
void RunPacked(const cv::Mat& src, int src_row0, int width,
               const ChamferMask& mask, std::int32_t cap, float truncate,
               int c0, int c1, ChamferBand band, const cv::Mat& grey,
               cv::Mat* dt, cv::Mat* orient, ChamferBuffers* buffers) {
  const int w = width;
  const int stride = w + 2 * kBorder;
  const int rows = c1 - c0 + 2 * kBorder;
  const std::size_t size = static_cast<std::size_t>(stride) * rows;
  if (buffers->dist.size() < size) buffers->dist.resize(size);
  std::int32_t* const key = buffers->dist.data();
  const std::int32_t hv = mask.hv << 8, dg = mask.diag << 8,
                     kn = mask.knight << 8;
  const std::int32_t none = (cap << 8) | kNoOrientation;
  for (int r : {0, 1, rows - 2, rows - 1}) {
    std::fill_n(key + static_cast<std::size_t>(r) * stride, stride, none);
  }

  // Forward pass.
  for (int y = c0; y < c1; ++y) {
    std::int32_t* __restrict cur =
        key + static_cast<std::size_t>(y - c0 + kBorder) * stride + kBorder;
    const std::int32_t* __restrict u1 = cur - stride;
    const std::int32_t* __restrict u2 = cur - 2 * stride;
    const unsigned char* __restrict s = src.ptr<unsigned char>(y - src_row0);
    cur[-1] = cur[-2] = cur[w] = cur[w + 1] = none;
    for (int j = 0; j < w; ++j) {
      std::int32_t t = none;
      if constexpr (kSize == 5) {
        t = OfferKey(u2[j - 1] + kn, t);
        t = OfferKey(u2[j + 1] + kn, t);
        t = OfferKey(u1[j - 2] + kn, t);
      }
      t = OfferKey(u1[j - 1] + dg, t);
      t = OfferKey(u1[j] + hv, t);
      t = OfferKey(u1[j + 1] + dg, t);
      if constexpr (kSize == 5) t = OfferKey(u1[j + 2] + kn, t);
      cur[j] = s[j] ? 0 : t;
    }
    for (int j = 0; j < w; ++j) {
      if (s[j]) cur[j] = GradientOrientation(grey, j, y);
    }
    // Source pixels hold distance 0, which the left neighbour never beats.
    std::int32_t left = cur[-1];
    for (int j = 0; j < w; ++j) {
      left = OfferKey(left + hv, cur[j]);
      cur[j] = left;
    }
  }

  // Backward pass.
  const float scale = 1.0f / 65536.0f;
  for (int y = c1 - 1; y >= c0; --y) {
    std::int32_t* __restrict cur =
        key + static_cast<std::size_t>(y - c0 + kBorder) * stride + kBorder;
    const std::int32_t* __restrict d1 = cur + stride;
    const std::int32_t* __restrict d2 = cur + 2 * stride;
    for (int j = 0; j < w; ++j) {
      std::int32_t t = cur[j];
      if constexpr (kSize == 5) {
        t = OfferKey(d2[j + 1] + kn, t);
        t = OfferKey(d2[j - 1] + kn, t);
        t = OfferKey(d1[j + 2] + kn, t);
      }
      t = OfferKey(d1[j + 1] + dg, t);
      t = OfferKey(d1[j] + hv, t);
      t = OfferKey(d1[j - 1] + dg, t);
      if constexpr (kSize == 5) t = OfferKey(d1[j - 2] + kn, t);
      cur[j] = t;
    }
    std::int32_t right = cur[w];
    for (int j = w - 1; j >= 0; --j) {
      right = OfferKey(right + hv, cur[j]);
      cur[j] = right;
    }
    if (y < band.y0 || y >= band.y1) continue;
    float* __restrict d = dt->ptr<float>(y);
    unsigned char* __restrict od = orient->ptr<unsigned char>(y);
    for (int j = 0; j < w; ++j) {
      const std::int32_t dist = cur[j] >> 8;
      d[j] = dist < cap ? static_cast<float>(dist) * scale : truncate;
    }
    for (int j = 0; j < w; ++j) {
      od[j] = static_cast<unsigned char>((cur[j] >> 8) < cap ? (cur[j] & kLow)
                                                             : kNoOrientation);
    }
  }
}

}  // namespace

ChamferMask ChamferMaskOf(int size) {
  CV_Assert(size == 3 || size == 5);
  ChamferMask m;
  m.size = size;
  // As OpenCV rounds its float weights to 1/65536 px.
  if (size == 3) {
    m.hv = cvRound(0.955f * (1 << 16));
    m.diag = cvRound(1.3693f * (1 << 16));
  } else {
    m.hv = cvRound(1.0f * (1 << 16));
    m.diag = cvRound(1.4f * (1 << 16));
    m.knight = cvRound(2.1969f * (1 << 16));
  }
  return m;
}

unsigned char GradientOrientation(const cv::Mat& grey, int x, int y) {
  const int x0 = std::max(x - 1, 0), x1 = std::min(x + 1, grey.cols - 1);
  const int y0 = std::max(y - 1, 0), y1 = std::min(y + 1, grey.rows - 1);
  const int gx = static_cast<int>(grey.ptr<unsigned char>(y)[x1]) -
                 grey.ptr<unsigned char>(y)[x0];
  const int gy = static_cast<int>(grey.ptr<unsigned char>(y1)[x]) -
                 grey.ptr<unsigned char>(y0)[x];
  return OrientationTable()[(gy + kGradRange) * kGradSide + gx + kGradRange];
}

ChamferBand ChamferInputRows(const ChamferMask& mask, float truncate,
                             int height, ChamferBand band) {
  // A path of mask moves cheaper than the cap crosses fewer than
  // (cap - 1) / RowCost + 1 rows; the neighbours a decision compares lie up to
  // two rows further.
  const std::int64_t margin =
      (static_cast<std::int64_t>(CapOf(truncate)) - 1) / RowCost(mask) + 3;
  ChamferBand in;
  in.y0 = static_cast<int>(std::max<std::int64_t>(0, band.y0 - margin));
  in.y1 = static_cast<int>(std::min<std::int64_t>(height, band.y1 + margin));
  return in;
}

void ChamferDt(const cv::Mat& src, int src_row0, int width, int height,
               const ChamferMask& mask, float truncate, ChamferBand band,
               const cv::Mat* grey, cv::Mat* dt, cv::Mat* orient,
               ChamferBuffers* buffers) {
  CV_Assert(src.type() == CV_8U && src.cols == width);
  CV_Assert(width > 0 && height > 0 && width <= kMaxSide && height <= kMaxSide);
  CV_Assert(0 <= band.y0 && band.y0 <= band.y1 && band.y1 <= height);
  CV_Assert(dt->type() == CV_32F && dt->rows == height && dt->cols == width);
  if (band.y0 == band.y1) return;
  const ChamferBand in = ChamferInputRows(mask, truncate, height, band);
  CV_Assert(src_row0 <= in.y0 && in.y1 <= src_row0 + src.rows);
  const std::int32_t cap = CapOf(truncate);
  if (grey != nullptr) {
    CV_Assert(grey->type() == CV_8U && grey->rows == height &&
              grey->cols == width);
    CV_Assert(orient->type() == CV_8U && orient->rows == height &&
              orient->cols == width);
    if (cap < kMaxPackedCap) {
      if (mask.size == 5) {
        RunPacked<5>(src, src_row0, width, mask, cap, truncate, in.y0, in.y1,
                     band, *grey, dt, orient, buffers);
      } else {
        RunPacked<3>(src, src_row0, width, mask, cap, truncate, in.y0, in.y1,
                     band, *grey, dt, orient, buffers);
      }
    } else if (mask.size == 5) {
      Run<true, 5>(src, src_row0, width, mask, cap, truncate, in.y0, in.y1,
                   band, grey, dt, orient, buffers);
    } else {
      Run<true, 3>(src, src_row0, width, mask, cap, truncate, in.y0, in.y1,
                   band, grey, dt, orient, buffers);
    }
  } else if (mask.size == 5) {
    Run<false, 5>(src, src_row0, width, mask, cap, truncate, in.y0, in.y1, band,
                  nullptr, dt, nullptr, buffers);
  } else {
    Run<false, 3>(src, src_row0, width, mask, cap, truncate, in.y0, in.y1, band,
                  nullptr, dt, nullptr, buffers);
  }
}

}  // namespace qmocap::pf
