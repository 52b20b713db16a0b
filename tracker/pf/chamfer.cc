#include "tracker/pf/chamfer.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <opencv2/core.hpp>

#include "tracker/pf/edge_cost.h"
#include "tracker/pf/features.h"

// AVX2 entry points where the compiler can target them per function.
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#define QMOCAP_CHAMFER_HAS_AVX2 1
#include <immintrin.h>
#else
#define QMOCAP_CHAMFER_HAS_AVX2 0
#endif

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

// The orientation of a gradient with |gx|, |gy| <= kGradRange, from the table.
unsigned char TableOrientation(int gx, int gy) {
  return OrientationTable()[(gy + kGradRange) * kGradSide + gx + kGradRange];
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

// A path of mask moves cheaper than the cap crosses fewer than
// (cap - 1) / RowCost + 1 rows; the neighbours a decision compares lie up to
// two rows further. A pixel with no source within this many rows holds the
// cap (and no orientation).
std::int64_t ReachRows(const ChamferMask& mask, std::int32_t cap) {
  return (static_cast<std::int64_t>(cap) - 1) / RowCost(mask) + 3;
}

// Rows [c0, c1) of the input that hold a source pixel, as prefix counts, so
// that rows out of every source's reach are filled instead of computed: in
// sparse images (the moving edges) most rows are.
class SourceRows {
 public:
  SourceRows(const cv::Mat& src, int src_row0, int c0, int c1,
             std::int64_t reach, std::vector<int>* prefix)
      : c0_(c0), c1_(c1), reach_(reach), prefix_(prefix) {
    prefix->resize(static_cast<std::size_t>(c1 - c0) + 1);
    (*prefix)[0] = 0;
    for (int y = c0; y < c1; ++y) {
      const cv::Mat row = src.row(y - src_row0);
      (*prefix)[y - c0 + 1] = (*prefix)[y - c0] + (cv::countNonZero(row) > 0);
    }
  }
  // Whether a source lies in rows y - reach .. y, which the forward pass
  // reads, or in rows y - reach .. y + reach, which both passes read.
  bool AtOrAbove(int y) const { return Any(y - reach_, y); }
  bool Around(int y) const { return Any(y - reach_, y + reach_); }

 private:
  // Whether a source lies in rows [a, b], clipped to the input.
  bool Any(std::int64_t a, std::int64_t b) const {
    a = std::max<std::int64_t>(c0_, a);
    b = std::min<std::int64_t>(c1_ - 1, b);
    return (*prefix_)[b - c0_ + 1] - (*prefix_)[a - c0_] > 0;
  }

  int c0_, c1_;
  std::int64_t reach_;
  const std::vector<int>* prefix_;
};

// Keeps candidate t when it is strictly smaller.
[[gnu::always_inline]] inline void Offer(std::int32_t t, std::int32_t* best) {
  *best = t < *best ? t : *best;
}

// dist * scale when dist < cap, else truncate, as a select of bits: the
// compiler does not vectorise a branch around a float conversion.
[[gnu::always_inline]] inline float DistanceOrTruncation(std::int32_t dist,
                                                         std::int32_t cap,
                                                         float scale,
                                                         float truncate) {
  const auto v = std::bit_cast<std::uint32_t>(static_cast<float>(dist) * scale);
  const auto t = std::bit_cast<std::uint32_t>(truncate);
  const std::uint32_t below = 0u - static_cast<std::uint32_t>(dist < cap);
  return std::bit_cast<float>((v & below) | (t & ~below));
}

// The instruction sets, as tags for overloads and entry points.
struct BaselineIsa {};
#if QMOCAP_CHAMFER_HAS_AVX2
struct Avx2Isa {};
#endif

// The in-row pass of each sweep: left to right, cur[j] = Best(cur[j - 1] +
// hv, cur[j]) for j = 0 .. w - 1 (cur[-1] is read); right to left the same
// with cur[j + 1] (cur[w] is read). Best(t, b) is t when t < (b & keep),
// else b: keep is ~0 for plain distances and clears the orientation byte of
// a key, so ties keep cur[j]. Every value the passes see has a distance of
// at most that of `fill`, the capped value.
template <typename Key>
[[gnu::always_inline]] inline void ScanForward(BaselineIsa, Key* cur, int w,
                                               Key hv, Key keep, Key /*fill*/) {
  Key left = cur[-1];
  for (int j = 0; j < w; ++j) {
    const Key t = left + hv;
    left = t < (cur[j] & keep) ? t : cur[j];
    cur[j] = left;
  }
}

template <typename Key>
[[gnu::always_inline]] inline void ScanBackward(BaselineIsa, Key* cur, int w,
                                                Key hv, Key keep,
                                                Key /*fill*/) {
  Key right = cur[w];
  for (int j = w - 1; j >= 0; --j) {
    const Key t = right + hv;
    right = t < (cur[j] & keep) ? t : cur[j];
    cur[j] = right;
  }
}

#if QMOCAP_CHAMFER_HAS_AVX2
// Wide keys: the scalar scan.
template <typename Key>
[[gnu::always_inline]] inline void ScanForward(Avx2Isa, Key* cur, int w, Key hv,
                                               Key keep, Key fill) {
  ScanForward(BaselineIsa{}, cur, w, hv, keep, fill);
}

template <typename Key>
[[gnu::always_inline]] inline void ScanBackward(Avx2Isa, Key* cur, int w,
                                                Key hv, Key keep, Key fill) {
  ScanBackward(BaselineIsa{}, cur, w, hv, keep, fill);
}

// Best(t, b) lane by lane.
[[gnu::target("avx2")]] inline __m256i BestOf(__m256i t, __m256i b,
                                              __m256i keep) {
  return _mm256_blendv_epi8(b, t,
                            _mm256_cmpgt_epi32(_mm256_and_si256(b, keep), t));
}

// 32-bit keys, 8 lanes at a time. Best picks the lowest distance with ties
// going to the later pixel of the sweep, which is associative, so each
// vector is scanned in three shift steps (lanes shifted in from outside
// hold `fill`, whose distance plus a move never wins) and then combined
// with the last result before it plus the moves in between. The integer
// sums are exact, so the result is the scalar scan's bit for bit. No sum
// overflows: values are at most fill < 2^30 plus 8 moves of 2^24 at most.
// kForward sweeps left to right (lane i follows lane i - 1), else right to
// left.
template <bool kForward>
class VectorScan {
 public:
  [[gnu::target("avx2")]] VectorScan(std::int32_t hv, std::int32_t keep,
                                     std::int32_t fill)
      : keep_(_mm256_set1_epi32(keep)),
        fill_(_mm256_set1_epi32(fill)),
        h1_(_mm256_set1_epi32(hv)),
        h2_(_mm256_set1_epi32(2 * hv)),
        h4_(_mm256_set1_epi32(4 * hv)) {
    if constexpr (kForward) {
      shift1_ = _mm256_setr_epi32(0, 0, 1, 2, 3, 4, 5, 6);
      shift2_ = _mm256_setr_epi32(0, 0, 0, 1, 2, 3, 4, 5);
      shift4_ = _mm256_setr_epi32(0, 0, 0, 0, 0, 1, 2, 3);
      end_ = _mm256_set1_epi32(7);
      // Lane i is i + 1 moves from the pixel before the vector.
      steps_ =
          _mm256_mullo_epi32(_mm256_setr_epi32(1, 2, 3, 4, 5, 6, 7, 8), h1_);
    } else {
      shift1_ = _mm256_setr_epi32(1, 2, 3, 4, 5, 6, 7, 7);
      shift2_ = _mm256_setr_epi32(2, 3, 4, 5, 6, 7, 7, 7);
      shift4_ = _mm256_setr_epi32(4, 5, 6, 7, 7, 7, 7, 7);
      end_ = _mm256_setzero_si256();
      // Lane i is 8 - i moves from the pixel after the vector.
      steps_ =
          _mm256_mullo_epi32(_mm256_setr_epi32(8, 7, 6, 5, 4, 3, 2, 1), h1_);
    }
  }

  // Scans the 8 values at p, given the last result before them in the sweep
  // (broadcast), stores them and returns the new last result, broadcast.
  [[gnu::target("avx2")]] __m256i Step(std::int32_t* p, __m256i carry) const {
    // The lanes that a shift leaves empty, by the sweep's direction.
    constexpr int kFill1 = kForward ? 0x01 : 0x80;
    constexpr int kFill2 = kForward ? 0x03 : 0xC0;
    constexpr int kFill4 = kForward ? 0x0F : 0xF0;
    __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p));
    __m256i t = _mm256_blend_epi32(_mm256_permutevar8x32_epi32(v, shift1_),
                                   fill_, kFill1);
    v = BestOf(_mm256_add_epi32(t, h1_), v, keep_);
    t = _mm256_blend_epi32(_mm256_permutevar8x32_epi32(v, shift2_), fill_,
                           kFill2);
    v = BestOf(_mm256_add_epi32(t, h2_), v, keep_);
    t = _mm256_blend_epi32(_mm256_permutevar8x32_epi32(v, shift4_), fill_,
                           kFill4);
    v = BestOf(_mm256_add_epi32(t, h4_), v, keep_);
    v = BestOf(_mm256_add_epi32(carry, steps_), v, keep_);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), v);
    return _mm256_permutevar8x32_epi32(v, end_);
  }

 private:
  __m256i keep_, fill_, h1_, h2_, h4_;
  __m256i shift1_, shift2_, shift4_, end_, steps_;
};

[[gnu::target("avx2")]] void ScanForward(Avx2Isa, std::int32_t* cur, int w,
                                         std::int32_t hv, std::int32_t keep,
                                         std::int32_t fill) {
  const VectorScan<true> scan(hv, keep, fill);
  __m256i carry = _mm256_set1_epi32(cur[-1]);
  int j = 0;
  for (; j + 8 <= w; j += 8) carry = scan.Step(cur + j, carry);
  ScanForward(BaselineIsa{}, cur + j, w - j, hv, keep, fill);
}

[[gnu::target("avx2")]] void ScanBackward(Avx2Isa, std::int32_t* cur, int w,
                                          std::int32_t hv, std::int32_t keep,
                                          std::int32_t fill) {
  const VectorScan<false> scan(hv, keep, fill);
  __m256i carry = _mm256_set1_epi32(cur[w]);
  int j = w;
  for (; j >= 8; j -= 8) carry = scan.Step(cur + j - 8, carry);
  ScanBackward(BaselineIsa{}, cur, j, hv, keep, fill);
}
#endif

// The DT without orientation. The loops' bodies are inlined into one entry
// point per instruction set (below), so each is compiled for its own.
template <int kSize, typename Isa>
[[gnu::always_inline]] inline void RunBody(
    Isa isa, const cv::Mat& src, int src_row0, int width,
    const ChamferMask& mask, std::int32_t cap, float truncate, int c0, int c1,
    ChamferBand band, cv::Mat* dt, ChamferBuffers* buffers) {
  const int w = width;
  const int stride = w + 2 * kBorder;
  const int rows = c1 - c0 + 2 * kBorder;
  const std::size_t size = static_cast<std::size_t>(stride) * rows;
  if (buffers->dist.size() < size) buffers->dist.resize(size);
  std::int32_t* const dist = buffers->dist.data();
  const std::int32_t hv = mask.hv, dg = mask.diag, kn = mask.knight;
  for (int r : {0, 1, rows - 2, rows - 1}) {
    std::fill_n(dist + static_cast<std::size_t>(r) * stride, stride, cap);
  }
  const SourceRows near(src, src_row0, c0, c1, ReachRows(mask, cap),
                        &buffers->source_rows);

  // Forward pass.
  for (int y = c0; y < c1; ++y) {
    std::int32_t* __restrict cur =
        dist + static_cast<std::size_t>(y - c0 + kBorder) * stride + kBorder;
    if (!near.AtOrAbove(y)) {
      std::fill_n(cur - kBorder, stride, cap);
      continue;
    }
    const std::int32_t* __restrict u1 = cur - stride;
    const std::int32_t* __restrict u2 = cur - 2 * stride;
    const unsigned char* __restrict s = src.ptr<unsigned char>(y - src_row0);
    cur[-1] = cur[-2] = cur[w] = cur[w + 1] = cap;
    for (int j = 0; j < w; ++j) {
      std::int32_t t = cap;
      if constexpr (kSize == 5) {
        Offer(u2[j - 1] + kn, &t);
        Offer(u2[j + 1] + kn, &t);
        Offer(u1[j - 2] + kn, &t);
      }
      Offer(u1[j - 1] + dg, &t);
      Offer(u1[j] + hv, &t);
      Offer(u1[j + 1] + dg, &t);
      if constexpr (kSize == 5) Offer(u1[j + 2] + kn, &t);
      cur[j] = s[j] ? 0 : t;
    }
    // Source pixels hold 0, which the left neighbour never beats.
    ScanForward(isa, cur, w, hv, ~std::int32_t{0}, cap);
  }

  // Backward pass.
  const float scale = 1.0f / 65536.0f;
  for (int y = c1 - 1; y >= c0; --y) {
    std::int32_t* __restrict cur =
        dist + static_cast<std::size_t>(y - c0 + kBorder) * stride + kBorder;
    if (!near.Around(y)) {
      // The forward pass left the cap here, and nothing below lowers it.
      if (y >= band.y0 && y < band.y1) {
        std::fill_n(dt->ptr<float>(y), w, truncate);
      }
      continue;
    }
    const std::int32_t* __restrict d1 = cur + stride;
    const std::int32_t* __restrict d2 = cur + 2 * stride;
    for (int j = 0; j < w; ++j) {
      std::int32_t t = cur[j];
      if constexpr (kSize == 5) {
        Offer(d2[j + 1] + kn, &t);
        Offer(d2[j - 1] + kn, &t);
        Offer(d1[j + 2] + kn, &t);
      }
      Offer(d1[j + 1] + dg, &t);
      Offer(d1[j] + hv, &t);
      Offer(d1[j - 1] + dg, &t);
      if constexpr (kSize == 5) Offer(d1[j - 2] + kn, &t);
      cur[j] = t;
    }
    ScanBackward(isa, cur, w, hv, ~std::int32_t{0}, cap);
    if (y < band.y0 || y >= band.y1) continue;
    float* __restrict d = dt->ptr<float>(y);
    for (int j = 0; j < w; ++j) {
      d[j] = DistanceOrTruncation(cur[j], cap, scale, truncate);
    }
  }
}

// The orientation DT, with distance and orientation in one key,
// distance << 8 | orientation: one compare and one select per candidate,
// which the compiler vectorises. Key is int32 for caps below kMaxPackedCap
// (the usual truncations, under 64 px) and int64 above.
constexpr std::int32_t kMaxPackedCap = (1 << 22);

// Keeps candidate key t when its distance is strictly smaller than best's.
template <typename Key>
[[gnu::always_inline]] inline Key OfferKey(Key t, Key best) {
  return t < (best & ~Key{0xFF}) ? t : best;
}

template <int kSize, typename Key, typename Isa>
[[gnu::always_inline]] inline void RunOrientedBody(
    Isa isa, const cv::Mat& src, int src_row0, int width,
    const ChamferMask& mask, std::int32_t cap, float truncate, int c0, int c1,
    ChamferBand band, const cv::Mat& grey, const cv::Mat* given, cv::Mat* dt,
    cv::Mat* orient, std::vector<Key>* buffer, std::vector<int>* source_rows) {
  const int w = width;
  const int stride = w + 2 * kBorder;
  const int rows = c1 - c0 + 2 * kBorder;
  const std::size_t size = static_cast<std::size_t>(stride) * rows;
  if (buffer->size() < size) buffer->resize(size);
  Key* const key = buffer->data();
  const Key hv = Key{mask.hv} << 8, dg = Key{mask.diag} << 8,
            kn = Key{mask.knight} << 8;
  const Key none = (Key{cap} << 8) | kNoOrientation;
  for (int r : {0, 1, rows - 2, rows - 1}) {
    std::fill_n(key + static_cast<std::size_t>(r) * stride, stride, none);
  }
  const SourceRows near(src, src_row0, c0, c1, ReachRows(mask, cap),
                        source_rows);

  // Forward pass.
  for (int y = c0; y < c1; ++y) {
    Key* __restrict cur =
        key + static_cast<std::size_t>(y - c0 + kBorder) * stride + kBorder;
    if (!near.AtOrAbove(y)) {
      std::fill_n(cur - kBorder, stride, none);
      continue;
    }
    const Key* __restrict u1 = cur - stride;
    const Key* __restrict u2 = cur - 2 * stride;
    const unsigned char* __restrict s = src.ptr<unsigned char>(y - src_row0);
    cur[-1] = cur[-2] = cur[w] = cur[w + 1] = none;
    for (int j = 0; j < w; ++j) {
      Key t = none;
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
    // Sources are sparse: skip 8 bytes at a time where there is none.
    int j = 0;
    for (; j + 8 <= w; j += 8) {
      std::uint64_t word;
      std::memcpy(&word, s + j, sizeof(word));
      if (word == 0) continue;
      for (int k = j; k < j + 8; ++k) {
        if (s[k]) {
          cur[k] = given != nullptr ? given->ptr<unsigned char>(y)[k]
                                    : GradientOrientation(grey, k, y);
        }
      }
    }
    for (; j < w; ++j) {
      if (s[j]) {
        cur[j] = given != nullptr ? given->ptr<unsigned char>(y)[j]
                                  : GradientOrientation(grey, j, y);
      }
    }
    // Source pixels hold distance 0, which the left neighbour never beats.
    ScanForward(isa, cur, w, hv, ~Key{0xFF}, none);
  }

  // Backward pass.
  const float scale = 1.0f / 65536.0f;
  for (int y = c1 - 1; y >= c0; --y) {
    Key* __restrict cur =
        key + static_cast<std::size_t>(y - c0 + kBorder) * stride + kBorder;
    if (!near.Around(y)) {
      if (y >= band.y0 && y < band.y1) {
        std::fill_n(dt->ptr<float>(y), w, truncate);
        std::fill_n(orient->ptr<unsigned char>(y), w,
                    static_cast<unsigned char>(kNoOrientation));
      }
      continue;
    }
    const Key* __restrict d1 = cur + stride;
    const Key* __restrict d2 = cur + 2 * stride;
    for (int j = 0; j < w; ++j) {
      Key t = cur[j];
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
    ScanBackward(isa, cur, w, hv, ~Key{0xFF}, none);
    if (y < band.y0 || y >= band.y1) continue;
    float* __restrict d = dt->ptr<float>(y);
    unsigned char* __restrict od = orient->ptr<unsigned char>(y);
    for (int j = 0; j < w; ++j) {
      const auto dist = static_cast<std::int32_t>(cur[j] >> 8);
      d[j] = DistanceOrTruncation(dist, cap, scale, truncate);
    }
    for (int j = 0; j < w; ++j) {
      const auto dist = static_cast<std::int32_t>(cur[j] >> 8);
      const auto o = static_cast<unsigned char>(cur[j] & 0xFF);
      od[j] = dist < cap ? o : static_cast<unsigned char>(kNoOrientation);
    }
  }
}

// One entry point per template instance and instruction set; the tag picks
// the set. Only these carry a target attribute: whatever they call without
// inlining it is the baseline code, so a CPU without AVX2 never reaches an
// AVX2 instruction unless ChamferDt picked the AVX2 entry points.
template <int kSize>
void Run(BaselineIsa, const cv::Mat& src, int src_row0, int width,
         const ChamferMask& mask, std::int32_t cap, float truncate, int c0,
         int c1, ChamferBand band, cv::Mat* dt, ChamferBuffers* buffers) {
  RunBody<kSize>(BaselineIsa{}, src, src_row0, width, mask, cap, truncate, c0,
                 c1, band, dt, buffers);
}

template <int kSize, typename Key>
void RunOriented(BaselineIsa, const cv::Mat& src, int src_row0, int width,
                 const ChamferMask& mask, std::int32_t cap, float truncate,
                 int c0, int c1, ChamferBand band, const cv::Mat& grey,
                 const cv::Mat* given, cv::Mat* dt, cv::Mat* orient,
                 std::vector<Key>* buffer, std::vector<int>* source_rows) {
  RunOrientedBody<kSize>(BaselineIsa{}, src, src_row0, width, mask, cap,
                         truncate, c0, c1, band, grey, given, dt, orient,
                         buffer, source_rows);
}

#if QMOCAP_CHAMFER_HAS_AVX2
template <int kSize>
[[gnu::target("avx2")]] void Run(Avx2Isa, const cv::Mat& src, int src_row0,
                                 int width, const ChamferMask& mask,
                                 std::int32_t cap, float truncate, int c0,
                                 int c1, ChamferBand band, cv::Mat* dt,
                                 ChamferBuffers* buffers) {
  RunBody<kSize>(Avx2Isa{}, src, src_row0, width, mask, cap, truncate, c0, c1,
                 band, dt, buffers);
}

template <int kSize, typename Key>
[[gnu::target("avx2")]] void RunOriented(
    Avx2Isa, const cv::Mat& src, int src_row0, int width,
    const ChamferMask& mask, std::int32_t cap, float truncate, int c0, int c1,
    ChamferBand band, const cv::Mat& grey, const cv::Mat* given, cv::Mat* dt,
    cv::Mat* orient, std::vector<Key>* buffer, std::vector<int>* source_rows) {
  RunOrientedBody<kSize>(Avx2Isa{}, src, src_row0, width, mask, cap, truncate,
                         c0, c1, band, grey, given, dt, orient, buffer,
                         source_rows);
}
#endif

// The DT of ChamferDt (arguments checked) with the instruction set `Isa`.
template <typename Isa>
void DtWith(Isa isa, const cv::Mat& src, int src_row0, int width,
            const ChamferMask& mask, std::int32_t cap, float truncate,
            ChamferBand in, ChamferBand band, const cv::Mat* grey,
            const cv::Mat* given, cv::Mat* dt, cv::Mat* orient,
            ChamferBuffers* buffers) {
  if (grey != nullptr) {
    std::vector<int>* rows = &buffers->source_rows;
    if (cap < kMaxPackedCap && mask.size == 5) {
      RunOriented<5>(isa, src, src_row0, width, mask, cap, truncate, in.y0,
                     in.y1, band, *grey, given, dt, orient, &buffers->dist,
                     rows);
    } else if (cap < kMaxPackedCap) {
      RunOriented<3>(isa, src, src_row0, width, mask, cap, truncate, in.y0,
                     in.y1, band, *grey, given, dt, orient, &buffers->dist,
                     rows);
    } else if (mask.size == 5) {
      RunOriented<5>(isa, src, src_row0, width, mask, cap, truncate, in.y0,
                     in.y1, band, *grey, given, dt, orient, &buffers->wide,
                     rows);
    } else {
      RunOriented<3>(isa, src, src_row0, width, mask, cap, truncate, in.y0,
                     in.y1, band, *grey, given, dt, orient, &buffers->wide,
                     rows);
    }
  } else if (mask.size == 5) {
    Run<5>(isa, src, src_row0, width, mask, cap, truncate, in.y0, in.y1, band,
           dt, buffers);
  } else {
    Run<3>(isa, src, src_row0, width, mask, cap, truncate, in.y0, in.y1, band,
           dt, buffers);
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

unsigned char OrientationOfGradient(int gx, int gy) {
  if (gx >= -kGradRange && gx <= kGradRange && gy >= -kGradRange &&
      gy <= kGradRange) {
    return TableOrientation(gx, gy);
  }
  // atan2(gy, gx) in degrees is atan2(d.x, -d.y) for d = (gy, -gx): the
  // outline normal's formula, whose polynomial form gives the same degree.
  return static_cast<unsigned char>(
      OutlineNormalDegrees(Eigen::Vector2d(gy, -gx)));
}

unsigned char GradientOrientation(const cv::Mat& grey, int x, int y) {
  const int x0 = std::max(x - 1, 0), x1 = std::min(x + 1, grey.cols - 1);
  const int y0 = std::max(y - 1, 0), y1 = std::min(y + 1, grey.rows - 1);
  const int gx = static_cast<int>(grey.ptr<unsigned char>(y)[x1]) -
                 grey.ptr<unsigned char>(y)[x0];
  const int gy = static_cast<int>(grey.ptr<unsigned char>(y1)[x]) -
                 grey.ptr<unsigned char>(y0)[x];
  return TableOrientation(gx, gy);
}

ChamferBand ChamferInputRows(const ChamferMask& mask, float truncate,
                             int height, ChamferBand band) {
  const std::int64_t margin = ReachRows(mask, CapOf(truncate));
  ChamferBand in;
  in.y0 = static_cast<int>(std::max<std::int64_t>(0, band.y0 - margin));
  in.y1 = static_cast<int>(std::min<std::int64_t>(height, band.y1 + margin));
  return in;
}

void ChamferDt(const cv::Mat& src, int src_row0, int width, int height,
               const ChamferMask& mask, float truncate, ChamferBand band,
               const cv::Mat* grey, cv::Mat* dt, cv::Mat* orient,
               ChamferBuffers* buffers, ChamferIsa isa,
               const cv::Mat* source_orientation) {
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
    CV_Assert(source_orientation == nullptr ||
              (source_orientation->type() == CV_8U &&
               source_orientation->rows == height &&
               source_orientation->cols == width));
  }
  if (isa == ChamferIsa::kAuto) isa = BestChamferIsa();
  CV_Assert(ChamferIsaAvailable(isa));
#if QMOCAP_CHAMFER_HAS_AVX2
  if (isa == ChamferIsa::kAvx2) {
    DtWith(Avx2Isa{}, src, src_row0, width, mask, cap, truncate, in, band, grey,
           source_orientation, dt, orient, buffers);
    return;
  }
#endif
  DtWith(BaselineIsa{}, src, src_row0, width, mask, cap, truncate, in, band,
         grey, source_orientation, dt, orient, buffers);
}

bool ChamferIsaAvailable(ChamferIsa isa) {
  switch (isa) {
    case ChamferIsa::kAuto:
    case ChamferIsa::kBaseline:
      return true;
    case ChamferIsa::kAvx2:
#if QMOCAP_CHAMFER_HAS_AVX2
      return __builtin_cpu_supports("avx2");
#else
      return false;
#endif
  }
  return false;
}

ChamferIsa BestChamferIsa() {
  static const ChamferIsa best = ChamferIsaAvailable(ChamferIsa::kAvx2)
                                     ? ChamferIsa::kAvx2
                                     : ChamferIsa::kBaseline;
  return best;
}

}  // namespace qmocap::pf
