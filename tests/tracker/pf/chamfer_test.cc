// Tests of the truncated chamfer DT with orientation (chamfer.h): against a
// brute-force exact Euclidean DT, against cv::distanceTransform, and the
// independence of the result from the split into bands.
#include "tracker/pf/chamfer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <initializer_list>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "tracker/pf/features.h"

namespace qmocap::pf {
namespace {

struct Case {
  cv::Mat src;   // CV_8U, non-zero: source pixels
  cv::Mat grey;  // CV_8U
};

Case RandomCase(cv::RNG* rng, int w, int h, double density) {
  Case c;
  c.src.create(h, w, CV_8U);
  c.grey.create(h, w, CV_8U);
  rng->fill(c.grey, cv::RNG::UNIFORM, 0, 256);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      c.src.at<unsigned char>(y, x) =
          rng->uniform(0.0, 1.0) < density ? 255 : 0;
    }
  }
  return c;
}

// Reference orientation, as features.cc documents it.
int Orientation(const cv::Mat& grey, int x, int y) {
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
  return d;
}

void Dt(const Case& c, int mask, float truncate, bool orient, int bands,
        cv::Mat* dt, cv::Mat* o, ChamferIsa isa = ChamferIsa::kAuto) {
  dt->create(c.src.size(), CV_32F);
  dt->setTo(-1.0f);
  if (orient) {
    o->create(c.src.size(), CV_8U);
    o->setTo(77);
  }
  ChamferBuffers buffers;
  for (int b = 0; b < bands; ++b) {
    const ChamferBand band{c.src.rows * b / bands,
                           c.src.rows * (b + 1) / bands};
    ChamferDt(c.src, 0, c.src.cols, c.src.rows, ChamferMaskOf(mask), truncate,
              band, orient ? &c.grey : nullptr, dt, orient ? o : nullptr,
              &buffers, isa);
  }
}

// The same image bit for bit, else the first pixel where they differ.
::testing::AssertionResult SameImage(const cv::Mat& got, const cv::Mat& want) {
  if (got.size() != want.size() || got.type() != want.type()) {
    return ::testing::AssertionFailure() << "size or type differs";
  }
  cv::Mat diff;
  cv::compare(got.reshape(1), want.reshape(1), diff, cv::CMP_NE);
  std::vector<cv::Point> where;
  cv::findNonZero(diff, where);
  if (where.empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << where.size() << " pixels differ, the first at " << where[0].x << ","
         << where[0].y;
}

// OpenCV's truncated labelled 5x5 DT of the case's sources, and the
// orientation of the source it labels each pixel with (kNoOrientation where
// the distance reaches the truncation): what ChamferDt with orientation
// must give.
void OpenCvOrientedDt(const Case& c, float truncate, cv::Mat* dt,
                      cv::Mat* orientation) {
  cv::Mat inv, labels;
  cv::bitwise_not(c.src, inv);
  cv::distanceTransform(inv, *dt, labels, cv::DIST_L2, 5, cv::DIST_LABEL_PIXEL);
  cv::min(*dt, truncate, *dt);
  std::vector<int> table{kNoOrientation};
  for (int y = 0; y < c.src.rows; ++y) {
    for (int x = 0; x < c.src.cols; ++x) {
      if (c.src.at<unsigned char>(y, x)) {
        table.push_back(Orientation(c.grey, x, y));
      }
    }
  }
  orientation->create(c.src.size(), CV_8U);
  for (int y = 0; y < c.src.rows; ++y) {
    for (int x = 0; x < c.src.cols; ++x) {
      orientation->at<unsigned char>(y, x) = static_cast<unsigned char>(
          dt->at<float>(y, x) < truncate ? table[labels.at<int>(y, x)]
                                         : kNoOrientation);
    }
  }
}

// Computing the DT in each of `bands` bands gives dt1 and o1 (one band).
void ExpectSameInBands(const Case& c, int mask, float truncate, bool orient,
                       std::initializer_list<int> bands, const cv::Mat& dt1,
                       const cv::Mat& o1) {
  for (int n : bands) {
    cv::Mat dt, o;
    Dt(c, mask, truncate, orient, n, &dt, &o);
    ASSERT_TRUE(SameImage(dt, dt1)) << n << " bands";
    if (orient) {
      ASSERT_TRUE(SameImage(o, o1)) << n << " bands";
    }
  }
}

// The instruction sets this build and CPU can run.
std::vector<ChamferIsa> AvailableIsas() {
  std::vector<ChamferIsa> isas{ChamferIsa::kBaseline};
  if (ChamferIsaAvailable(ChamferIsa::kAvx2)) isas.push_back(ChamferIsa::kAvx2);
  return isas;
}

TEST(Chamfer, GradientOrientationMatchesAtan2) {
  cv::RNG rng(3);
  for (int it = 0; it < 20; ++it) {
    const Case c = RandomCase(&rng, 9, 7, 0.0);
    for (int y = 0; y < c.grey.rows; ++y) {
      for (int x = 0; x < c.grey.cols; ++x) {
        ASSERT_EQ(GradientOrientation(c.grey, x, y), Orientation(c.grey, x, y));
      }
    }
  }
}

// The chamfer distances lie within the masks' relative error of the exact
// Euclidean distance to the nearest source pixel (3x3 (0.955, 1.3693): 4.5%;
// 5x5 (1, 1.4, 2.1969): 2.1%), and the orientation is that of a source pixel
// at the distance the transform found.
TEST(Chamfer, WithinMaskErrorOfBruteForceEuclidean) {
  cv::RNG rng(11);
  for (int it = 0; it < 12; ++it) {
    const Case c =
        RandomCase(&rng, 40 + it * 3, 30 + it * 2, it % 3 == 0 ? 0.003 : 0.02);
    std::vector<cv::Point> sources;
    cv::findNonZero(c.src, sources);
    for (int mask : {3, 5}) {
      const double rel = mask == 3 ? 0.045 : 0.021;
      const float truncate = 12.0f;
      cv::Mat dt, o;
      Dt(c, mask, truncate, mask == 5, 1, &dt, &o);
      for (int y = 0; y < c.src.rows; ++y) {
        for (int x = 0; x < c.src.cols; ++x) {
          double best = 1e9;
          for (const cv::Point& s : sources) {
            best = std::min(best, std::hypot(s.x - x, s.y - y));
          }
          const double d = dt.at<float>(y, x);
          const double want = std::min<double>(best, truncate);
          ASSERT_NEAR(d, want, rel * want + 1e-4)
              << "mask " << mask << " at " << x << "," << y;
          if (mask != 5) continue;
          const int got = o.at<unsigned char>(y, x);
          if (d >= truncate) {
            EXPECT_EQ(got, kNoOrientation);
            continue;
          }
          // A source pixel with this orientation at the distance found.
          bool found = false;
          for (const cv::Point& s : sources) {
            const double e = std::hypot(s.x - x, s.y - y);
            if (e <= d / (1.0 - rel) + 1e-4 && e >= d / (1.0 + rel) - 1e-4 &&
                Orientation(c.grey, s.x, s.y) == got) {
              found = true;
              break;
            }
          }
          ASSERT_TRUE(found)
              << "orientation " << got << " at " << x << "," << y;
        }
      }
    }
  }
}

// Distances equal cv::distanceTransform's bit for bit; with orientation, the
// source pixel is the labelled 5x5 transform's one wherever the distance is
// below the truncation.
TEST(Chamfer, MatchesOpenCvDistanceTransform) {
  cv::RNG rng(5);
  for (int it = 0; it < 16; ++it) {
    Case c = RandomCase(&rng, 7 + rng.uniform(0, 120), 5 + rng.uniform(0, 90),
                        rng.uniform(0.0, 0.05));
    if (it == 0) c.src.setTo(0);  // no source at all
    cv::Mat inv;
    cv::bitwise_not(c.src, inv);
    for (float truncate : {20.0f, 3.5f, 100.0f, 5000.0f}) {
      for (int mask : {3, 5}) {
        cv::Mat ref, dt, o;
        cv::distanceTransform(inv, ref, cv::DIST_L2, mask, CV_32F);
        cv::min(ref, truncate, ref);
        for (ChamferIsa isa : AvailableIsas()) {
          Dt(c, mask, truncate, false, 1, &dt, &o, isa);
          ASSERT_EQ(cv::norm(dt, ref, cv::NORM_INF), 0.0)
              << "mask " << mask << " truncate " << truncate << " isa "
              << static_cast<int>(isa);
        }
      }
      cv::Mat ref, want, dt, o;
      OpenCvOrientedDt(c, truncate, &ref, &want);
      for (ChamferIsa isa : AvailableIsas()) {
        Dt(c, 5, truncate, true, 1, &dt, &o, isa);
        ASSERT_TRUE(SameImage(dt, ref)) << "truncate " << truncate;
        ASSERT_TRUE(SameImage(o, want))
            << "truncate " << truncate << " isa " << static_cast<int>(isa);
      }
    }
  }
}

TEST(Chamfer, BandsGiveTheSameResult) {
  cv::RNG rng(7);
  for (int it = 0; it < 10; ++it) {
    const Case c = RandomCase(&rng, 30 + rng.uniform(0, 60),
                              40 + rng.uniform(0, 160), rng.uniform(0.0, 0.03));
    for (float truncate : {20.0f, 2.0f, 6.5f, 100.0f}) {
      for (int mask : {3, 5}) {
        for (bool orient : {false, true}) {
          cv::Mat dt1, o1;
          Dt(c, mask, truncate, orient, 1, &dt1, &o1);
          ExpectSameInBands(c, mask, truncate, orient, {2, 3, 7}, dt1, o1);
        }
      }
    }
  }
}

// Sources in a few clusters of rows with long empty runs between them, as
// the moving edges are: the rows out of every source's reach are filled, not
// computed, and must come out as OpenCV computes them, in any banding.
TEST(Chamfer, SparseRowsMatchOpenCvInAnyBanding) {
  cv::RNG rng(11);
  for (int it = 0; it < 12; ++it) {
    Case c = RandomCase(&rng, 20 + rng.uniform(0, 100),
                        60 + rng.uniform(0, 200), 0.0);
    const int clusters = it % 4;  // 0: no source at all
    for (int k = 0; k < clusters; ++k) {
      const int y0 = rng.uniform(0, c.src.rows);
      const int rows = rng.uniform(1, 4);
      for (int y = y0; y < std::min(y0 + rows, c.src.rows); ++y) {
        for (int n = 0; n < 3; ++n) {
          c.src.at<unsigned char>(y, rng.uniform(0, c.src.cols)) = 255;
        }
      }
    }
    cv::Mat inv;
    cv::bitwise_not(c.src, inv);
    for (float truncate : {20.0f, 3.5f, 9.0f}) {
      for (int mask : {3, 5}) {
        cv::Mat ref;
        cv::distanceTransform(inv, ref, cv::DIST_L2, mask, CV_32F);
        cv::min(ref, truncate, ref);
        for (bool orient : {false, true}) {
          cv::Mat dt1, o1;
          Dt(c, mask, truncate, orient, 1, &dt1, &o1);
          if (!orient) {
            ASSERT_EQ(cv::norm(dt1, ref, cv::NORM_INF), 0.0)
                << "mask " << mask << " truncate " << truncate;
          } else if (mask == 5) {
            // The orientation of the source OpenCV's labelled DT picks.
            cv::Mat lref, want;
            OpenCvOrientedDt(c, truncate, &lref, &want);
            ASSERT_TRUE(SameImage(dt1, lref)) << truncate;
            ASSERT_TRUE(SameImage(o1, want)) << truncate;
          }
          ExpectSameInBands(c, mask, truncate, orient, {2, 5}, dt1, o1);
        }
      }
    }
  }
}

// The AVX2 loops give the baseline's output bit for bit: every mask, with
// and without orientation, packed and wide keys, widths that leave a partial
// vector, any banding.
TEST(Chamfer, InstructionSetsGiveIdenticalResults) {
  if (!ChamferIsaAvailable(ChamferIsa::kAvx2)) {
    GTEST_SKIP() << "this CPU or build has no AVX2 loops";
  }
  EXPECT_EQ(BestChamferIsa(), ChamferIsa::kAvx2);
  cv::RNG rng(13);
  for (int it = 0; it < 12; ++it) {
    const Case c = RandomCase(&rng, 1 + rng.uniform(0, 90),
                              1 + rng.uniform(0, 120), rng.uniform(0.0, 0.05));
    for (float truncate : {20.0f, 1.5f, 300.0f, 70000.0f}) {
      for (int mask : {3, 5}) {
        for (bool orient : {false, true}) {
          for (int bands : {1, 3}) {
            cv::Mat dt0, o0, dt1, o1;
            Dt(c, mask, truncate, orient, bands, &dt0, &o0,
               ChamferIsa::kBaseline);
            Dt(c, mask, truncate, orient, bands, &dt1, &o1, ChamferIsa::kAvx2);
            ASSERT_EQ(std::memcmp(dt0.data, dt1.data, dt0.total() * 4), 0)
                << c.src.cols << "x" << c.src.rows << " mask " << mask
                << " truncate " << truncate << " orient " << orient;
            if (orient) {
              ASSERT_EQ(std::memcmp(o0.data, o1.data, o0.total()), 0)
                  << c.src.cols << "x" << c.src.rows << " mask " << mask
                  << " truncate " << truncate;
            }
          }
        }
      }
    }
  }
}

// OrientationOfGradient is the orientation of GradientOrientation for any
// gradient, as Sobel derivatives of a colour channel give (up to 4 x 255).
TEST(Chamfer, OrientationOfGradientMatchesAtan2) {
  cv::RNG rng(5);
  for (int it = 0; it < 20000; ++it) {
    const int range = it % 2 == 0 ? 255 : 1020;
    const int gx = rng.uniform(-range, range + 1);
    const int gy = rng.uniform(-range, range + 1);
    double deg = std::atan2(static_cast<double>(gy), static_cast<double>(gx)) *
                 (180.0 / 3.14159265358979323846);
    if (deg < 0.0) deg += 180.0;
    int want = static_cast<int>(deg + 0.5);
    if (want >= 180) want -= 180;
    ASSERT_EQ(OrientationOfGradient(gx, gy), want) << gx << "," << gy;
  }
}

// With a source orientation map, the orientation of the nearest source pixel
// comes from the map: the map of GradientOrientation gives the result of the
// grey image bit for bit, and a constant map that constant wherever the
// distance is below the truncation, with either instruction set.
TEST(Chamfer, SourceOrientationMapIsCarried) {
  cv::RNG rng(17);
  std::vector<ChamferIsa> isas = {ChamferIsa::kBaseline};
  if (ChamferIsaAvailable(ChamferIsa::kAvx2)) isas.push_back(ChamferIsa::kAvx2);
  for (int it = 0; it < 8; ++it) {
    const Case c = RandomCase(&rng, 30 + 7 * it, 20 + 5 * it, 0.02);
    cv::Mat from_grey(c.grey.size(), CV_8U), constant(c.grey.size(), CV_8U);
    constant.setTo(42);
    for (int y = 0; y < c.grey.rows; ++y) {
      for (int x = 0; x < c.grey.cols; ++x) {
        from_grey.at<unsigned char>(y, x) = GradientOrientation(c.grey, x, y);
      }
    }
    for (const ChamferIsa isa : isas) {
      for (int mask : {3, 5}) {
        cv::Mat dt0, o0;
        Dt(c, mask, 12.0f, true, 1, &dt0, &o0, isa);
        for (const cv::Mat* map : {&from_grey, &constant}) {
          cv::Mat dt(c.src.size(), CV_32F), o(c.src.size(), CV_8U);
          ChamferBuffers buffers;
          ChamferDt(c.src, 0, c.src.cols, c.src.rows, ChamferMaskOf(mask),
                    12.0f, ChamferBand{0, c.src.rows}, &c.grey, &dt, &o,
                    &buffers, isa, map);
          ASSERT_TRUE(SameImage(dt, dt0)) << "mask " << mask;
          if (map == &from_grey) {
            ASSERT_TRUE(SameImage(o, o0)) << "mask " << mask;
            continue;
          }
          for (int y = 0; y < c.src.rows; ++y) {
            for (int x = 0; x < c.src.cols; ++x) {
              const int want = dt.at<float>(y, x) < 12.0f ? 42 : kNoOrientation;
              ASSERT_EQ(o.at<unsigned char>(y, x), want) << x << "," << y;
            }
          }
        }
      }
    }
  }
}

TEST(Chamfer, BandReadsOnlyItsInputRows) {
  cv::RNG rng(9);
  const Case c = RandomCase(&rng, 64, 200, 0.01);
  const ChamferMask mask = ChamferMaskOf(3);
  const ChamferBand band{90, 120};
  const ChamferBand in = ChamferInputRows(mask, 10.0f, c.src.rows, band);
  EXPECT_LT(in.y0, band.y0);
  EXPECT_GT(in.y1, band.y1);
  cv::Mat full, part;
  Dt(c, 3, 10.0f, false, 1, &full, nullptr);
  part.create(c.src.size(), CV_32F);
  ChamferBuffers buffers;
  ChamferDt(c.src.rowRange(in.y0, in.y1), in.y0, c.src.cols, c.src.rows, mask,
            10.0f, band, nullptr, &part, nullptr, &buffers);
  EXPECT_EQ(cv::norm(part.rowRange(band.y0, band.y1),
                     full.rowRange(band.y0, band.y1), cv::NORM_INF),
            0.0);
}

}  // namespace
}  // namespace qmocap::pf
