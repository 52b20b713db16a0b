// Truncated chamfer distance transform of a binary image, optionally carrying
// the gradient orientation of the nearest source pixel.
//
// The DT is Borgefors' two-pass chamfer transform with OpenCV's weights and
// fixed-point arithmetic (1/65536 px): mask 3 uses a = 0.955, b = 1.3693; mask
// 5 uses a = 1, b = 1.4, c = 2.1969. Forward pass top-down, left to right, over
// the upper half of the mask; backward pass bottom-up, right to left, over the
// lower half. A pixel's value is the smallest sum of mask weights along a path
// of mask moves from a source pixel that the two passes can follow, so the
// distances are bit-identical to cv::distanceTransform(src == 0, DIST_L2,
// mask) followed by min(d, truncate). With orientation, the nearest source
// pixel is the one whose path the passes kept, ties going to the first
// neighbour in OpenCV's order of the labelled 5x5 transform
// (DIST_LABEL_PIXEL), so that it picks the same source pixel wherever the
// distance is below the truncation; where it is not, the orientation is
// kNoOrientation.
//
// Distances are capped at the truncation, so a value depends only on the
// source pixels within that many pixels; ChamferDt uses that to compute any
// band of rows on its own, with a margin above and below, and the result
// does not depend on how the image is split into bands.
#ifndef QMOCAP_TRACKER_PF_CHAMFER_H_
#define QMOCAP_TRACKER_PF_CHAMFER_H_

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace qmocap::pf {

// Mask weights in 1/65536 px.
struct ChamferMask {
  int size = 3;  // 3 or 5
  std::int32_t hv = 0, diag = 0, knight = 0;
};
ChamferMask ChamferMaskOf(int size);

// Gradient orientation in whole degrees [0, 180) of `grey` at (x, y), from
// central differences (one-sided at the image border): round(atan2(gy, gx))
// folded into [0, 180). Uses a table of every (gx, gy).
unsigned char GradientOrientation(const cv::Mat& grey, int x, int y);
// The same orientation for a gradient (gx, gy) (any scale).
unsigned char OrientationOfGradient(int gx, int gy);

// Scratch for one band; grows to the largest band seen and is then reused.
struct ChamferBuffers {
  std::vector<std::int32_t> dist;
  std::vector<std::int64_t> wide;  // orientation keys for large truncations
  std::vector<int> source_rows;    // prefix counts of rows with a source
};

struct ChamferBand {
  int y0 = 0, y1 = 0;  // output rows [y0, y1)
};

// Rows of source pixels that rows [y0, y1) of the truncated DT depend on.
ChamferBand ChamferInputRows(const ChamferMask& mask, float truncate,
                             int height, ChamferBand band);

// The instruction set the DT's loops run with. The DT is integer arithmetic,
// so its output is bit-identical whatever the set; kAuto takes the widest
// the CPU has (AVX2 where present, on x86).
enum class ChamferIsa { kAuto, kBaseline, kAvx2 };

// Whether this build and this CPU can run `isa`.
bool ChamferIsaAvailable(ChamferIsa isa);

// The set kAuto stands for.
ChamferIsa BestChamferIsa();

// Truncated DT of the non-zero pixels of `src` (CV_8U), for output rows
// [band.y0, band.y1). `src` holds image rows [src_row0, src_row0 + src.rows),
// which must include ChamferInputRows(...); `width` x `height` is the image.
// Writes those rows of `dt` (CV_32F, allocated by the caller) and, when
// `grey` is not null, of `orient` (CV_8U): the orientation of the nearest
// source pixel, from `grey` (the full image), or kNoOrientation where the
// distance is not below `truncate`. `isa` must be available. With
// `source_orientation` (CV_8U, the image's size; needs `grey`) the
// orientation of each source pixel is read from it instead of computed from
// `grey` (edges from a colour gradient, FeatureOptions::colour_edges).
void ChamferDt(const cv::Mat& src, int src_row0, int width, int height,
               const ChamferMask& mask, float truncate, ChamferBand band,
               const cv::Mat* grey, cv::Mat* dt, cv::Mat* orient,
               ChamferBuffers* buffers, ChamferIsa isa = ChamferIsa::kAuto,
               const cv::Mat* source_orientation = nullptr);

}  // namespace qmocap::pf

#endif  // QMOCAP_TRACKER_PF_CHAMFER_H_
