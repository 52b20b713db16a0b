// Tests of the separate measurement terms: features, contours (eqs. 12-13),
// colour (IV-B), stabilisation (eq. 14) and collision (eq. 15).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "tracker/model/error.h"
#include "tracker/model/kinematics.h"
#include "tracker/pf/colour_cost.h"
#include "tracker/pf/edge_cost.h"
#include "tracker/pf/features.h"
#include "tracker/pf/priors.h"
#include "tracker/pf/thread_pool.h"

namespace qmocap::pf {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

cv::Mat Square(int x) {
  cv::Mat img(120, 160, CV_8UC3, cv::Scalar(40, 40, 40));
  cv::rectangle(img, cv::Rect(x, 40, 40, 40), cv::Scalar(220, 220, 220),
                cv::FILLED);
  return img;
}

TEST(Features, DistanceTransformIsZeroOnEdgesAndTruncated) {
  FeatureOptions o;
  o.dt_truncate_px = 10.0f;
  FeatureExtractor fx(o);
  ImageFeatures f;
  fx.Compute(Square(60), &f, nullptr);
  ASSERT_EQ(f.dt.type(), CV_32F);
  EXPECT_FALSE(f.has_motion);
  // On the left edge of the square (x = 59 or 60), far away in the corner.
  const float on_edge =
      std::min(f.dt.at<float>(60, 59), f.dt.at<float>(60, 60));
  EXPECT_LE(on_edge, 1.0f);
  EXPECT_NEAR(f.dt.at<float>(60, 45), 15.0f > 10.0f ? 10.0f : 15.0f, 1.5f);
  EXPECT_FLOAT_EQ(f.dt.at<float>(5, 5), 10.0f);
  double maxv;
  cv::minMaxLoc(f.dt, nullptr, &maxv);
  EXPECT_LE(maxv, 10.0);
}

// The moving-edge image against the rule of features.h computed directly:
// |I_t| as the maximum over the (2r + 1)^2 window within the image, the
// normal-flow ratio from central differences; for every dilation radius and
// motion mode, one and two workers, on random frames whose edges touch the
// image's border.
TEST(Features, MovingEdgesFollowTheirDefinition) {
  cv::RNG rng(21);
  for (int it = 0; it < 6; ++it) {
    const int w = 37 + rng.uniform(0, 60), h = 23 + rng.uniform(0, 50);
    cv::Mat f0(h, w, CV_8UC3), f1(h, w, CV_8UC3);
    rng.fill(f0, cv::RNG::UNIFORM, 0, 256);
    f0.copyTo(f1);
    // Part of the frame changes, part stays.
    cv::Mat changed = f1(cv::Rect(0, 0, w / 2 + it, h));
    rng.fill(changed, cv::RNG::UNIFORM, 0, 256);
    for (MotionMode mode : {MotionMode::kNormalFlow, MotionMode::kDifference}) {
      for (int r : {0, 1, 2, 4}) {
        for (int threads : {1, 2}) {
          FeatureOptions o;
          o.motion = mode;
          o.motion_dilate_px = r;
          o.motion_min_diff = 20.0;
          FeatureExtractor fx(o);
          ThreadPool pool(threads);
          ImageFeatures f;
          fx.Compute(f0, &f, &pool);
          const cv::Mat prev = f.grey.clone();
          fx.Compute(f1, &f, &pool);
          ASSERT_TRUE(f.has_motion);
          int marked = 0;
          for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
              bool want = false;
              if (x >= 1 && x + 1 < w && y >= 1 && y + 1 < h &&
                  f.edges.at<unsigned char>(y, x)) {
                int d = 0;
                for (int yy = std::max(y - r, 0); yy <= std::min(y + r, h - 1);
                     ++yy) {
                  for (int xx = std::max(x - r, 0);
                       xx <= std::min(x + r, w - 1); ++xx) {
                    d = std::max(d, std::abs(f.grey.at<unsigned char>(yy, xx) -
                                             prev.at<unsigned char>(yy, xx)));
                  }
                }
                want = d > o.motion_min_diff;
                if (want && mode == MotionMode::kNormalFlow) {
                  const double gx = 0.5 * (f.grey.at<unsigned char>(y, x + 1) -
                                           f.grey.at<unsigned char>(y, x - 1));
                  const double gy = 0.5 * (f.grey.at<unsigned char>(y + 1, x) -
                                           f.grey.at<unsigned char>(y - 1, x));
                  const double grad =
                      std::max(std::hypot(gx, gy), o.min_gradient);
                  want = d >= o.normal_flow_px * grad;
                }
              }
              marked += want;
              ASSERT_EQ(f.moving.at<unsigned char>(y, x) != 0, want)
                  << x << "," << y << " r " << r << " threads " << threads;
            }
          }
          EXPECT_GT(marked, 0);
        }
      }
    }
  }
}

TEST(Features, NormalFlowMarksOnlyMovingEdges) {
  FeatureOptions o;
  FeatureExtractor fx(o);
  ImageFeatures f;
  // A static bar and a moving square.
  auto frame = [](int x) {
    cv::Mat img = Square(x);
    cv::rectangle(img, cv::Rect(5, 5, 10, 100), cv::Scalar(200, 200, 200),
                  cv::FILLED);
    return img;
  };
  fx.Compute(frame(60), &f, nullptr);
  fx.Compute(frame(64), &f, nullptr);
  ASSERT_TRUE(f.has_motion);
  int moving_square = 0, moving_bar = 0;
  for (int y = 0; y < f.moving.rows; ++y) {
    for (int x = 0; x < f.moving.cols; ++x) {
      if (!f.moving.at<unsigned char>(y, x)) continue;
      if (x < 25)
        ++moving_bar;
      else
        ++moving_square;
    }
  }
  EXPECT_EQ(moving_bar, 0);
  EXPECT_GT(moving_square, 20);
  // eq. (13): d_f <= d_all everywhere and < d_all near the moving edges.
  cv::Mat diff = f.dt_all - f.dt;
  double minv, maxv;
  cv::minMaxLoc(diff, &minv, &maxv);
  EXPECT_GE(minv, 0.0);
  EXPECT_GT(maxv, 0.5);
  // Near the static bar only d_all counts.
  EXPECT_FLOAT_EQ(f.dt.at<float>(50, 20), f.dt_all.at<float>(50, 20));
}

// A limb moving fast leaves weak, blurred edges: with moving_canny_scale
// they are also taken where the frame changed since the last one, and only
// there (a static bar of the same contrast gives none).
TEST(Features, WeakEdgesAreTakenWhereTheFrameChanged) {
  const auto frame = [](int x) {
    cv::Mat img(120, 160, CV_8UC3, cv::Scalar(100, 100, 100));
    const cv::Scalar weak(123, 123, 123);
    cv::rectangle(img, cv::Rect(5, 5, 10, 100), weak, cv::FILLED);
    cv::rectangle(img, cv::Rect(x, 40, 40, 40), weak, cv::FILLED);
    return img;
  };
  const auto edges_in = [](const cv::Mat& edges, int x0, int x1) {
    return cv::countNonZero(edges.colRange(x0, x1));
  };
  for (const double scale : {1.0, 0.5}) {
    FeatureOptions o;
    o.moving_canny_scale = scale;
    FeatureExtractor fx(o);
    ImageFeatures f;
    // The first frame has no last one: the default thresholds only.
    fx.Compute(frame(60), &f, nullptr);
    EXPECT_EQ(cv::countNonZero(f.edges), 0) << scale;
    fx.Compute(frame(70), &f, nullptr);
    EXPECT_EQ(edges_in(f.edges, 0, 30), 0) << scale;
    if (scale == 1.0) {
      EXPECT_EQ(edges_in(f.edges, 30, 160), 0);
    } else {
      // The square's outline (about 160 pixels).
      EXPECT_GT(edges_in(f.edges, 30, 160), 100);
      EXPECT_GT(cv::countNonZero(f.moving), 50);
    }
  }
  FeatureOptions bad;
  bad.moving_canny_scale = 0.0;
  EXPECT_THROW(bad.Check("t.yaml"), InputError);
  bad = {};
  bad.motion_blur_px = -1;
  EXPECT_THROW(bad.Check("t.yaml"), InputError);
}

// A square whose colour differs from the wall's but whose grey level is the
// same gives no grey edges; with colour_edges its outline is found, with the
// orientation of its sides.
TEST(Features, ColourEdgesFindABoundaryOfLikeBrightness) {
  // Grey 0.114 B + 0.587 G + 0.299 R = 100 for both colours.
  cv::Mat img(120, 160, CV_8UC3, cv::Scalar(100, 100, 100));
  cv::rectangle(img, cv::Rect(50, 30, 60, 60), cv::Scalar(44, 60, 200),
                cv::FILLED);
  cv::Mat grey;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  ASSERT_LE(std::abs(grey.at<unsigned char>(60, 80) - 100), 1);
  FeatureOptions o;
  FeatureExtractor plain(o);
  ImageFeatures f;
  plain.Compute(img, &f, nullptr);
  EXPECT_EQ(cv::countNonZero(f.edges), 0);
  EXPECT_TRUE(f.edge_orientation.empty());
  o.colour_edges = true;
  FeatureExtractor colour(o);
  ThreadPool pool(2);
  colour.Compute(img, &f, &pool);
  // The outline, about 4 x 60 pixels.
  EXPECT_GT(cv::countNonZero(f.edges), 200);
  EXPECT_LT(cv::countNonZero(f.edges), 300);
  // On the outline the DT is 0; on the left side the gradient runs along x
  // (0 deg), on the top side along y (90 deg).
  const auto nearest_edge_x = [&](int y, int x0, int x1) {
    for (int x = x0; x < x1; ++x) {
      if (f.edges.at<unsigned char>(y, x)) return x;
    }
    return -1;
  };
  const int left = nearest_edge_x(60, 44, 56);
  ASSERT_GE(left, 0);
  EXPECT_EQ(f.dt.at<float>(60, left), 0.0f);
  EXPECT_EQ(f.orientation.at<unsigned char>(60, left), 0);
  int top = -1;
  for (int y = 24; y < 36 && top < 0; ++y) {
    if (f.edges.at<unsigned char>(y, 80)) top = y;
  }
  ASSERT_GE(top, 0);
  EXPECT_EQ(f.orientation.at<unsigned char>(top, 80), 90);
}

// colour_edges is Canny on the Sobel derivatives of whichever channel of the
// blurred frame has the largest squared gradient (the first on ties), with
// the orientation of that gradient: checked against that definition on
// random frames (odd widths too, for the vector loop's tail).
TEST(Features, ColourEdgesAreCannyOfTheStrongestChannel) {
  cv::RNG rng(23);
  FeatureOptions o;
  o.colour_edges = true;
  for (const cv::Size size : {cv::Size(64, 48), cv::Size(77, 31)}) {
    cv::Mat img(size, CV_8UC3);
    rng.fill(img, cv::RNG::UNIFORM, 0, 256);
    cv::GaussianBlur(img, img, cv::Size(0, 0), 1.5);
    FeatureExtractor fx(o);
    ImageFeatures f;
    fx.Compute(img, &f, nullptr);
    cv::Mat blurred;
    cv::GaussianBlur(img, blurred, cv::Size(0, 0), o.blur_sigma_px);
    cv::Mat dx3, dy3;
    cv::Sobel(blurred, dx3, CV_16S, 1, 0, 3, 1, 0, cv::BORDER_REPLICATE);
    cv::Sobel(blurred, dy3, CV_16S, 0, 1, 3, 1, 0, cv::BORDER_REPLICATE);
    cv::Mat dx(size, CV_16S), dy(size, CV_16S);
    for (int y = 0; y < size.height; ++y) {
      for (int x = 0; x < size.width; ++x) {
        const cv::Vec3s a = dx3.at<cv::Vec3s>(y, x);
        const cv::Vec3s b = dy3.at<cv::Vec3s>(y, x);
        int best = 0;
        for (int c = 1; c < 3; ++c) {
          if (a[c] * a[c] + b[c] * b[c] >
              a[best] * a[best] + b[best] * b[best]) {
            best = c;
          }
        }
        dx.at<short>(y, x) = a[best];
        dy.at<short>(y, x) = b[best];
      }
    }
    cv::Mat edges;
    cv::Canny(dx, dy, edges, o.canny_low, o.canny_high);
    EXPECT_EQ(cv::norm(edges, f.edges, cv::NORM_INF), 0.0) << size;
    ASSERT_GT(cv::countNonZero(edges), 20) << size;
    for (int y = 0; y < size.height; ++y) {
      for (int x = 0; x < size.width; ++x) {
        if (!edges.at<unsigned char>(y, x)) continue;
        double deg = std::atan2(static_cast<double>(dy.at<short>(y, x)),
                                static_cast<double>(dx.at<short>(y, x))) *
                     (180.0 / std::numbers::pi);
        if (deg < 0.0) deg += 180.0;
        const int want = static_cast<int>(deg + 0.5) % 180;
        ASSERT_EQ(f.edge_orientation.at<unsigned char>(y, x), want)
            << x << "," << y;
      }
    }
  }
}

TEST(Features, SameImageTwiceHasNoMovingEdges) {
  FeatureExtractor fx(FeatureOptions{});
  ImageFeatures f;
  fx.Compute(Square(60), &f, nullptr);
  fx.Compute(Square(60), &f, nullptr);
  EXPECT_EQ(cv::countNonZero(f.moving), 0);
}

TEST(Features, ColourBinsAndParallelStagesAgree) {
  FeatureOptions o;
  o.colour_bins = 4;
  FeatureExtractor a(o), b(o);
  ImageFeatures fa, fb;
  ThreadPool pool(2);
  a.Compute(Square(60), &fa, nullptr);
  b.Compute(Square(60), &fb, &pool);
  EXPECT_EQ(fa.bins.at<cv::Vec3b>(60, 80), cv::Vec3b(3, 3, 3));  // 220 / 64
  EXPECT_EQ(fa.bins.at<cv::Vec3b>(5, 5), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(cv::norm(fa.dt, fb.dt, cv::NORM_INF), 0.0);
  EXPECT_FALSE(fa.colour_soft);
  // Soft bins keep the channel values: the frame itself.
  o.colour_soft = true;
  FeatureExtractor soft(o);
  ImageFeatures fs;
  soft.Compute(Square(60), &fs, &pool);
  EXPECT_TRUE(fs.colour_soft);
  EXPECT_EQ(cv::norm(fs.bins, Square(60), cv::NORM_INF), 0.0);
}

TEST(FeatureOptions, CheckNamesTheField) {
  FeatureOptions o;
  o.dt_mask = 4;
  try {
    o.Check("t.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("dt_mask"), std::string::npos);
  }
}

TEST(ProcessingView, AutoKeepsTheDefaultCameraAndResizesOthers) {
  FeatureOptions o;
  const Camera vga = Camera::Default(640, 480);
  const ProcessingView same = MakeProcessingView(o, vga);
  EXPECT_FALSE(same.resized);
  EXPECT_EQ(same.scale, 1.0);
  EXPECT_EQ(same.camera.K, vga.K);
  // Twice the resolution (and focal length): the person is twice as large in
  // pixels, so auto processes at about the VGA size.
  const Camera big = Camera::Default(1280, 960);
  EXPECT_NEAR(PixelsPerMetre(big), 2.0 * PixelsPerMetre(vga), 1e-9);
  const ProcessingView half = MakeProcessingView(o, big);
  ASSERT_TRUE(half.resized);
  EXPECT_NEAR(half.scale, o.reference_px_per_m / PixelsPerMetre(big), 1e-12);
  EXPECT_NEAR(PixelsPerMetre(half.camera), o.reference_px_per_m, 2.0);
  EXPECT_NEAR(half.camera.width, 644, 1);
  // Just above the reference: no resampling for a small gain.
  Camera near = vga;
  near.K(0, 0) *= 1.2;
  near.K(1, 1) *= 1.2;
  EXPECT_FALSE(MakeProcessingView(o, near).resized);
  // A person 0.6 times as large in pixels: upscaled to the reference.
  Camera far = vga;
  far.K(0, 0) *= 0.6;
  far.K(1, 1) *= 0.6;
  const ProcessingView up = MakeProcessingView(o, far);
  ASSERT_TRUE(up.resized);
  EXPECT_NEAR(up.scale, o.reference_px_per_m / PixelsPerMetre(far), 1e-12);
  EXPECT_NEAR(PixelsPerMetre(up.camera), o.reference_px_per_m, 2.0);
  // Still smaller: upscaling stops at kMaxProcessingScale.
  far.K(0, 0) *= 0.5;
  far.K(1, 1) *= 0.5;
  EXPECT_EQ(MakeProcessingView(o, far).scale, kMaxProcessingScale);
  // A large image is not upscaled beyond kMaxAutoProcessingPixels.
  Camera wide = Camera::Default(1280, 960);
  wide.K(0, 0) *= 0.25;
  wide.K(1, 1) *= 0.25;
  const ProcessingView capped = MakeProcessingView(o, wide);
  EXPECT_NEAR(static_cast<double>(capped.camera.width) * capped.camera.height,
              kMaxAutoProcessingPixels, 0.005 * kMaxAutoProcessingPixels);
  EXPECT_GT(capped.scale, 1.2);
  // A fixed factor.
  o.scale = 0.5;
  const ProcessingView fixed = MakeProcessingView(o, vga);
  ASSERT_TRUE(fixed.resized);
  EXPECT_EQ(fixed.camera.width, 320);
  EXPECT_EQ(fixed.camera.height, 240);
  o.scale = 1.5;
  EXPECT_NO_THROW(o.Check());
  o.scale = 2.5;
  EXPECT_THROW(o.Check(), InputError);
}

TEST(ProcessingView, PixelsMapBetweenTheTwoImages) {
  FeatureOptions o;
  const Camera big = Camera::Default(1280, 960);
  const ProcessingView v = MakeProcessingView(o, big);
  ASSERT_TRUE(v.resized);
  for (const Eigen::Vector3d& x :
       {Eigen::Vector3d(0.1, -0.2, 0.05), Eigen::Vector3d(-0.4, 0.3, 0.2)}) {
    const std::optional<Eigen::Vector2d> in = big.Project(x);
    const std::optional<Eigen::Vector2d> proc = v.camera.Project(x);
    ASSERT_TRUE(in && proc);
    EXPECT_LT((v.ToInput(*proc) - *in).norm(), 1e-9);
  }
  // A rectangle keeps covering the same region (rounded outwards).
  const cv::Rect r(401, 300, 37, 21);
  const cv::Rect p = v.ToProcessing(r);
  const cv::Rect back = v.ToInput(p);
  EXPECT_EQ(back & r, r);
  EXPECT_LE(back.width, r.width + 4);
  // The frame itself: area-averaged to the processing size.
  cv::Mat frame(big.height, big.width, CV_8UC3, cv::Scalar(10, 20, 30));
  cv::Mat out;
  v.Prepare(frame, &out);
  EXPECT_EQ(out.cols, v.camera.width);
  EXPECT_EQ(out.rows, v.camera.height);
  EXPECT_EQ(out.at<cv::Vec3b>(7, 9), cv::Vec3b(10, 20, 30));
  // Not resized: the same pixels, not a copy.
  const ProcessingView same = MakeProcessingView(o, Camera::Default());
  cv::Mat vga(480, 640, CV_8UC3), shared;
  same.Prepare(vga, &shared);
  EXPECT_EQ(shared.data, vga.data);
}

TEST(Exposure, AutoGainBrightensDarkFramesOnly) {
  FeatureOptions o;
  // 99 % of the pixels at 30, the rest at 200: the percentile is 30.
  cv::Mat dark(100, 100, CV_8UC3, cv::Scalar(30, 30, 30));
  dark(cv::Rect(0, 0, 10, 10)).setTo(cv::Scalar(200, 200, 200));
  ExposureGain g = ChooseGain(o, dark);
  EXPECT_EQ(g.grey_p99, 30);
  EXPECT_DOUBLE_EQ(g.gain, o.auto_gain_level / 30.0);
  // Just below the percentile's threshold and at it.
  const int below = static_cast<int>(o.auto_gain_below);
  ASSERT_EQ(below, o.auto_gain_below);
  cv::Mat grey(100, 100, CV_8UC3, cv::Scalar::all(below - 1));
  g = ChooseGain(o, grey);
  EXPECT_EQ(g.grey_p99, below - 1);
  EXPECT_DOUBLE_EQ(g.gain, o.auto_gain_level / (below - 1));
  grey.setTo(cv::Scalar::all(below));
  g = ChooseGain(o, grey);
  EXPECT_EQ(g.grey_p99, below);
  EXPECT_EQ(g.gain, 1.0);
  // A black frame: the largest gain.
  EXPECT_EQ(ChooseGain(o, cv::Mat(50, 50, CV_8UC3, cv::Scalar(0, 0, 0))).gain,
            kMaxGain);
  // A fixed gain does not look at the frame.
  o.gain = 2.5;
  g = ChooseGain(o, dark);
  EXPECT_EQ(g.gain, 2.5);
  EXPECT_EQ(g.grey_p99, -1);
  for (const double bad : {-1.0, 9.0, std::nan("")}) {
    o.gain = bad;
    EXPECT_THROW(o.Check(), InputError) << bad;
  }
  o.gain = 0.0;
  o.auto_gain_below = o.auto_gain_level + 1.0;
  try {
    o.Check();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("auto_gain_below"), std::string::npos);
  }
}

TEST(Exposure, PrepareAppliesTheGainWithoutTouchingTheFrame) {
  FeatureOptions o;
  for (const Camera& input : {Camera::Default(), Camera::Default(1280, 960)}) {
    ProcessingView v = MakeProcessingView(o, input);
    v.gain = 3.0;
    cv::Mat frame(input.height, input.width, CV_8UC3, cv::Scalar(10, 50, 90));
    cv::Mat out = frame;  // sharing the frame's pixels to start with
    v.Prepare(frame, &out);
    EXPECT_NE(out.data, frame.data);
    EXPECT_EQ(out.cols, v.camera.width);
    EXPECT_EQ(out.at<cv::Vec3b>(5, 7), cv::Vec3b(30, 150, 255));  // saturated
    EXPECT_EQ(frame.at<cv::Vec3b>(5, 7), cv::Vec3b(10, 50, 90));
  }
}

// The edges of a frame taken at a fifth of the exposure are lost at the
// default Canny thresholds, and found again with the auto gain.
TEST(Exposure, GainRecoversTheEdgesOfAnUnderexposedFrame) {
  cv::Mat bright(240, 320, CV_8UC3, cv::Scalar(120, 110, 100));
  cv::rectangle(bright, cv::Rect(60, 50, 80, 120), cv::Scalar(170, 150, 140),
                cv::FILLED);
  cv::circle(bright, cv::Point(230, 120), 45, cv::Scalar(80, 90, 70),
             cv::FILLED);
  cv::Mat dark;
  bright.convertTo(dark, -1, 0.2);
  FeatureOptions o;
  ASSERT_EQ(ChooseGain(o, bright).gain, 1.0);
  const ExposureGain g = ChooseGain(o, dark);
  ASSERT_GT(g.gain, 4.0);
  const auto edges_of = [&](const cv::Mat& frame, double gain) {
    ProcessingView v = MakeProcessingView(o, Camera::Default(320, 240));
    v.gain = gain;
    cv::Mat processed;
    v.Prepare(frame, &processed);
    FeatureExtractor fx(o);
    ImageFeatures f;
    fx.Compute(processed, &f, nullptr);
    return f.edges;
  };
  const cv::Mat reference = edges_of(bright, 1.0);
  const int total = cv::countNonZero(reference);
  ASSERT_GT(total, 400);
  // The share of the reference edge pixels with an edge pixel within 1 px.
  const auto found = [&](const cv::Mat& edges) {
    cv::Mat near;
    cv::dilate(edges, near, cv::Mat::ones(3, 3, CV_8U));
    return static_cast<double>(cv::countNonZero(near & reference)) / total;
  };
  EXPECT_LT(found(edges_of(dark, 1.0)), 0.5);
  EXPECT_GT(found(edges_of(dark, g.gain)), 0.95);
}

// A projection with one arm part outlined by the given segments.
ProjectedModel OnePart(
    const std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>>& segs,
    double hidden_px = 0.0) {
  ProjectedModel pm;
  double len = 0.0;
  for (const auto& [a, b] : segs) {
    pm.visible.push_back({a, b, Index(PartId::kRForearm)});
    pm.outline.push_back({a, b, Index(PartId::kRForearm)});
    len += (b - a).norm();
  }
  pm.visible_length_px[Index(PartId::kRForearm)] = len;
  pm.outline_length_px[Index(PartId::kRForearm)] = len + hidden_px;
  return pm;
}

std::array<bool, kNumParts> ArmParts() {
  std::array<bool, kNumParts> p{};
  for (int i = 2; i < kNumParts; ++i) p[i] = true;
  return p;
}

TEST(EdgeCost, LowOnTheEdgeAndGrowsWithOffset) {
  FeatureExtractor fx(FeatureOptions{});
  ImageFeatures f;
  fx.Compute(Square(60), &f, nullptr);
  EdgeCostOptions o;
  o.k_ch = 1.0;
  double prev = -1.0;
  for (double off : {0.0, 3.0, 6.0}) {
    const auto pm = OnePart({{{59.5 + off, 45}, {59.5 + off, 75}}});
    const EdgeCostResult r = EdgeCost(pm, f, ArmParts(), o);
    EXPECT_GT(r.samples, 5);
    EXPECT_NEAR(r.missing_px, 0.0, 1e-9);
    EXPECT_GT(r.cost, prev);
    prev = r.cost;
  }
  const auto on = OnePart({{{59.5, 45}, {59.5, 75}}});
  EXPECT_LE(EdgeCost(on, f, ArmParts(), o).cost, 1.0 + 1e-9);
}

TEST(EdgeCost, HidingDoesNotPay) {
  FeatureExtractor fx(FeatureOptions{});
  ImageFeatures f;
  fx.Compute(Square(60), &f, nullptr);
  EdgeCostOptions o;
  // Half of the outline matches an edge at distance ~4, the other half is
  // hidden: charged hidden_cost_px, not dropped.
  const auto shown =
      OnePart({{{55.5, 42}, {55.5, 60}}, {{55.5, 60}, {55.5, 78}}});
  const auto half_hidden = OnePart({{{55.5, 42}, {55.5, 60}}}, 18.0);
  const auto all_hidden = OnePart({}, 36.0);
  const double c_shown = EdgeCost(shown, f, ArmParts(), o).cost;
  const double c_half = EdgeCost(half_hidden, f, ArmParts(), o).cost;
  const double c_none = EdgeCost(all_hidden, f, ArmParts(), o).cost;
  EXPECT_LT(c_shown, c_half);
  EXPECT_LT(c_half, c_none);
  EXPECT_NEAR(c_none, o.k_ch * o.hidden_cost_px, 1e-9);
}

TEST(EdgeCost, OffImageLengthIsCharged) {
  FeatureExtractor fx(FeatureOptions{});
  ImageFeatures f;
  fx.Compute(Square(60), &f, nullptr);
  EdgeCostOptions o;
  const auto pm = OnePart({{{-100, 60}, {-10, 60}}});  // entirely off-image
  const EdgeCostResult r = EdgeCost(pm, f, ArmParts(), o);
  EXPECT_EQ(r.samples, 0);
  EXPECT_NEAR(r.missing_px, 90.0, 1e-9);
  EXPECT_NEAR(r.cost, o.k_ch * o.hidden_cost_px, 1e-9);
}

TEST(EdgeCost, ClipToImage) {
  Eigen::Vector2d a(-10, 10), b(20, 10);
  ASSERT_TRUE(ClipToImage(&a, &b, 16, 12));
  EXPECT_DOUBLE_EQ(a.x(), 0.0);
  EXPECT_DOUBLE_EQ(b.x(), 15.0);
  Eigen::Vector2d c(-10, -1), d(-1, -5);
  EXPECT_FALSE(ClipToImage(&c, &d, 16, 12));
}

// The polynomial normal direction must give the std::atan2 formula's degree
// for every direction: random ones of all lengths, the axes and diagonals,
// and directions just either side of every rounding boundary.
TEST(EdgeCost, OutlineNormalDegreesEqualsTheAtan2Formula) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(-std::numbers::pi,
                                               std::numbers::pi);
  std::uniform_real_distribution<double> log_len(-6.0, 4.0);
  std::vector<Eigen::Vector2d> dirs;
  for (int i = 0; i < 1000000; ++i) {
    const double t = angle(rng);
    const double len = std::pow(10.0, log_len(rng));
    dirs.emplace_back(len * std::cos(t), len * std::sin(t));
  }
  for (int k = -360; k <= 360; ++k) {
    for (const double off : {-1e-12, -1e-9, -1e-6, -1e-4, -1e-3, -2e-3, -3e-3,
                             0.0, 1e-12, 1e-9, 1e-6, 1e-4, 1e-3, 2e-3, 3e-3}) {
      // atan2(d.x, -d.y) = (k + 0.5 + off) deg
      const double t = (k * 0.5 + off) * kDeg;
      dirs.emplace_back(std::sin(t), -std::cos(t));
      dirs.emplace_back(37.0 * std::sin(t), -37.0 * std::cos(t));
    }
  }
  for (const double x : {-1.0, -0.0, 0.0, 1.0}) {
    for (const double y : {-1.0, -0.0, 0.0, 1.0}) {
      if (x != 0.0 || y != 0.0) dirs.emplace_back(x, y);
    }
  }
  int mismatches = 0;
  for (const Eigen::Vector2d& d : dirs) {
    const int got = OutlineNormalDegrees(d);
    const int want = OutlineNormalDegreesReference(d);
    if (got != want && ++mismatches <= 5) {
      ADD_FAILURE() << "d = (" << d.x() << ", " << d.y() << "): " << got
                    << " instead of " << want;
    }
    ASSERT_GE(got, 0);
    ASSERT_LT(got, 180);
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(Colour, BhattacharyyaOfIdenticalAndDisjointHistograms) {
  cv::Mat bins(10, 10, CV_8UC3, cv::Scalar(1, 2, 3));
  const ColourHistogram a = HistogramOfRect(bins, 8, {0, 0, 10, 10});
  EXPECT_EQ(a.count, 100);
  EXPECT_NEAR(BhattacharyyaSum(a, a), 0.0, 1e-9);
  cv::Mat other(10, 10, CV_8UC3, cv::Scalar(5, 6, 7));
  const ColourHistogram b = HistogramOfRect(other, 8, {0, 0, 10, 10});
  EXPECT_NEAR(BhattacharyyaSum(a, b), 3.0, 1e-9);
}

// The right arm raised sideways, its hand well inside a 160 x 120 image.
Pose RightArmOut() {
  Pose x = Pose::Zero();
  x[Index(Dof::kRShoulderAbd)] = 80 * kDeg;
  return x;
}

TEST(Colour, HandOnSkinCostsLessThanHandOnBackground) {
  const Model model;
  const Camera camera = Camera::Default(160, 120);
  const Pose x = RightArmOut();
  const Kinematics kin = ForwardKinematics(model, x);
  ColourCostOptions o;
  // Paint the hand's grid points in "skin" bin 3, the rest bin 0.
  std::array<Eigen::Vector2d, 24> uv;
  std::array<bool, 24> in;
  ASSERT_EQ(HandGrid(model, kin, camera, Side::kRight, o, uv.data(), in.data()),
            24);
  cv::Mat bins(120, 160, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int i = 0; i < 24; ++i) {
    ASSERT_TRUE(in[i]);
    cv::circle(bins, cv::Point(std::lround(uv[i].x()), std::lround(uv[i].y())),
               1, cv::Scalar(3, 3, 3), cv::FILLED);
  }
  cv::Mat ref_bins(4, 4, CV_8UC3, cv::Scalar(3, 3, 3));
  const ColourHistogram ref = HistogramOfRect(ref_bins, 8, {0, 0, 4, 4});
  const double on =
      ColourCost(model, kin, camera, bins, 8, Side::kRight, ref, o);
  Pose y = x;
  y[Index(Dof::kRShoulderAbd)] = 20 * kDeg;
  const double off = ColourCost(model, ForwardKinematics(model, y), camera,
                                bins, 8, Side::kRight, ref, o);
  EXPECT_NEAR(on, 0.0, 1e-9);
  EXPECT_GT(off, 2.0);
  // The reference rectangle of the pose lies on the painted hand.
  const cv::Rect r = HandRectFromPose(model, kin, camera, Side::kRight);
  EXPECT_GT(r.area(), 0);
  EXPECT_GT(HistogramOfRect(bins, 8, r).h[0][3], 0.5);
}

// Soft binning: a value at a bin's centre goes wholly to it, one half-way
// between two centres half to each, and the weights are linear in between.
TEST(Colour, SoftBinSharesBetweenTheTwoNearestCentres) {
  for (int n : {2, 4, 8, 64}) {
    const double width = 256.0 / n;
    for (unsigned v = 0; v < 256; ++v) {
      int lower;
      double upper;
      SoftBin(v, n, &lower, &upper);
      ASSERT_GE(lower, 0);
      ASSERT_LT(lower, n);
      ASSERT_GE(upper, 0.0);
      ASSERT_LT(upper, 1.0);
      if (upper > 0.0) {
        ASSERT_LT(lower + 1, n);
      }
      // The weighted mean of the two centres is the value itself, inside the
      // outermost centres.
      const double centre = (lower + 0.5) * width;
      const double x = v + 0.5;
      if (x > 0.5 * width && x < 256.0 - 0.5 * width) {
        EXPECT_NEAR(centre + upper * width, x, 1e-9) << n << " " << v;
      } else {
        EXPECT_EQ(upper, 0.0) << n << " " << v;
      }
    }
  }
  int lower;
  double upper;
  // Four bins: centres at 32, 96, 160 and 224 (pixel value + 0.5).
  SoftBin(31, 4, &lower, &upper);  // below the first centre
  EXPECT_EQ(lower, 0);
  EXPECT_EQ(upper, 0.0);
  SoftBin(127, 4, &lower, &upper);  // 127.5: just short of half-way to 160
  EXPECT_EQ(lower, 1);
  EXPECT_DOUBLE_EQ(upper, 31.5 / 64.0);
  SoftBin(128, 4, &lower, &upper);
  EXPECT_EQ(lower, 1);
  EXPECT_DOUBLE_EQ(upper, 32.5 / 64.0);
  SoftBin(250, 4, &lower, &upper);  // beyond the last centre
  EXPECT_EQ(lower, 3);
  EXPECT_EQ(upper, 0.0);
}

// With soft bins the cost moves a little for a small change of shade, where
// hard bins jump when the shade crosses a bin boundary.
TEST(Colour, SoftBinsChangeSmoothlyWithTheShade) {
  const Model model;
  const Camera camera = Camera::Default(160, 120);
  const Kinematics kin = ForwardKinematics(model, RightArmOut());
  const ColourCostOptions o;
  const int n = 4;
  // A uniform image of one shade: its channel values (soft) or bins.
  const auto uniform = [&](int rows, int cols, int shade, bool soft) {
    const int v[3] = {shade, shade / 2, shade / 3};
    const auto code = [&](int c) { return soft ? v[c] : (v[c] * n) >> 8; };
    return cv::Mat(rows, cols, CV_8UC3, cv::Scalar(code(0), code(1), code(2)));
  };
  const auto cost = [&](int ref_shade, int shade, bool soft) {
    const cv::Mat bins = uniform(120, 160, shade, soft);
    const cv::Mat ref_bins = uniform(4, 4, ref_shade, soft);
    const ColourHistogram ref =
        HistogramOfRect(ref_bins, n, {0, 0, 4, 4}, soft);
    return ColourCost(model, kin, camera, bins, n, Side::kRight, ref, o, soft);
  };
  // Hard bins: 127 and 128 fall into bins 1 and 2, a full mismatch in red.
  EXPECT_NEAR(cost(127, 127, false), 0.0, 1e-9);
  EXPECT_GT(cost(127, 128, false), 0.99);
  // Soft: the same two shades barely differ; the cost grows with the change.
  EXPECT_NEAR(cost(127, 127, true), 0.0, 1e-9);
  EXPECT_LT(cost(127, 128, true), 0.1);
  EXPECT_LT(cost(127, 128, true), cost(127, 140, true));
  EXPECT_LT(cost(127, 140, true), cost(127, 180, true));
  // Far apart, soft bins still tell the colours apart fully.
  EXPECT_GT(cost(40, 220, true), 2.0);
}

TEST(Stabilisation, QuadraticInTheFreeDofs) {
  std::array<bool, kNumDofs> fixed{};
  fixed[7] = true;
  Pose x = Pose::Zero(), def = Pose::Zero();
  x[0] = 0.5;
  x[7] = 3.0;  // fixed: ignored
  EXPECT_NEAR(StabilisationCost(x, def, fixed, 2.0), 2.0 * 0.25, 1e-12);
}

TEST(Stabilisation, PerDofWeightsScaleEachTerm) {
  std::array<bool, kNumDofs> fixed{};
  fixed[7] = true;
  Pose x = Pose::Zero(), def = Pose::Zero();
  x[0] = 0.5;
  x[2] = 1.0;
  x[7] = 3.0;  // fixed: ignored whatever its weight
  std::array<double, kNumDofs> w = UniformDofWeight(1.0);
  EXPECT_NEAR(StabilisationCost(x, def, fixed, 2.0, w),
              StabilisationCost(x, def, fixed, 2.0), 1e-12);
  w[0] = 0.0;
  w[2] = 3.0;
  w[7] = 10.0;
  EXPECT_NEAR(StabilisationCost(x, def, fixed, 2.0, w), 2.0 * 3.0, 1e-12);
}

// The shoulder-extension prior: k flex^2 for an arm held back below the
// shoulder, nothing in front; it fades out towards abd = 90 deg, where
// flexion turns the upper arm about its own axis, and changes sense above the
// shoulder.
TEST(ExtensionPrior, ChargesTheUpperArmHeldBehindTheBody) {
  const double k = 20.0;
  for (Side s : kSides) {
    const int flex = FirstDof(s), abd = FirstDof(s) + 1;
    Pose x = Pose::Zero();
    x[abd] = 20 * kDeg;
    x[flex] = 30 * kDeg;
    EXPECT_EQ(ExtensionCost(x, s, k), 0.0);
    x[flex] = -30 * kDeg;
    EXPECT_DOUBLE_EQ(ExtensionCost(x, s, k), k * x[flex] * x[flex]);
    EXPECT_EQ(ExtensionCost(x, s, 0.0), 0.0);
    // The other arm's DOFs do not count.
    Pose other = Pose::Zero();
    other[FirstDof(s == Side::kRight ? Side::kLeft : Side::kRight)] =
        -30 * kDeg;
    EXPECT_EQ(ExtensionCost(other, s, k), 0.0);
    // Full charge up to abd = 60 deg (|cos abd| = 0.5); at |cos abd| = 0.25,
    // half-way to 90 deg in the fade, a quarter of it; none at 90 deg.
    x[abd] = 60 * kDeg;
    EXPECT_NEAR(ExtensionCost(x, s, k), k * x[flex] * x[flex], 1e-9);
    x[abd] = std::acos(0.25);
    EXPECT_NEAR(ExtensionCost(x, s, k), 0.25 * k * x[flex] * x[flex], 1e-9);
    x[abd] = 90 * kDeg;
    EXPECT_NEAR(ExtensionCost(x, s, k), 0.0, 1e-12);
    // Above the shoulder a negative flexion points the arm forward, a positive
    // one back.
    x[abd] = 150 * kDeg;
    x[flex] = -30 * kDeg;
    EXPECT_EQ(ExtensionCost(x, s, k), 0.0);
    x[flex] = 30 * kDeg;
    EXPECT_DOUBLE_EQ(ExtensionCost(x, s, k), k * x[flex] * x[flex]);
    // It follows the elbow: the charged poses are those whose elbow lies
    // behind the shoulder's coronal plane.
    for (double a = -40; a <= 170; a += 10) {
      for (double f = -60; f <= 60; f += 10) {
        x[abd] = a * kDeg;
        x[flex] = f * kDeg;
        const Kinematics kin = ForwardKinematics(Model(), x);
        const double z_elbow =
            kin.world_from_part[Index(Forearm(s))].translation().z() -
            kin.world_from_part[Index(UpperArm(s))].translation().z();
        if (ExtensionCost(x, s, k) > 0.0) {
          EXPECT_LT(z_elbow, 0.0) << "abd " << a << " flex " << f;
        } else if (std::abs(z_elbow) > 1e-9) {
          EXPECT_GT(z_elbow, 0.0) << "abd " << a << " flex " << f;
        }
      }
    }
  }
}

// With an allowance (the initial pose's extension) only what lies beyond it
// is charged; ExtensionAngle is the angle the charge is taken on.
TEST(ExtensionPrior, AllowanceMovesTheOnset) {
  const double k = 20.0;
  const double allowance = 10 * kDeg;
  for (Side s : kSides) {
    const int flex = FirstDof(s), abd = FirstDof(s) + 1;
    Pose x = Pose::Zero();
    x[abd] = 20 * kDeg;
    x[flex] = -10 * kDeg;
    EXPECT_NEAR(ExtensionAngle(x, s), 10 * kDeg, 1e-15);
    EXPECT_EQ(ExtensionCost(x, s, k, allowance), 0.0);
    EXPECT_GT(ExtensionCost(x, s, k), 0.0);
    x[flex] = -5 * kDeg;
    EXPECT_EQ(ExtensionCost(x, s, k, allowance), 0.0);
    x[flex] = -30 * kDeg;
    EXPECT_NEAR(ExtensionCost(x, s, k, allowance),
                k * (20 * kDeg) * (20 * kDeg), 1e-12);
    // Forward of the plane the angle is negative and nothing is charged.
    x[flex] = 25 * kDeg;
    EXPECT_NEAR(ExtensionAngle(x, s), -25 * kDeg, 1e-15);
    EXPECT_EQ(ExtensionCost(x, s, k, allowance), 0.0);
    // Above the shoulder the sense flips, for the angle as for the charge.
    x[abd] = 150 * kDeg;
    x[flex] = 30 * kDeg;
    EXPECT_NEAR(ExtensionAngle(x, s), 30 * kDeg, 1e-15);
    EXPECT_NEAR(ExtensionCost(x, s, k, allowance),
                k * (20 * kDeg) * (20 * kDeg), 1e-12);
    // The fade applies to what is charged.
    x[abd] = std::acos(0.25);
    x[flex] = -30 * kDeg;
    EXPECT_NEAR(ExtensionCost(x, s, k, allowance),
                0.25 * k * (20 * kDeg) * (20 * kDeg), 1e-12);
  }
}

// The allowance qmocap-track and the cost probe take from the initial pose.
TEST(ExtensionPrior, AllowanceFromTheInitialPose) {
  StabilisationOptions o;
  Pose initial = Pose::Zero();
  initial[FirstDof(Side::kRight)] = -12 * kDeg;  // held back
  initial[FirstDof(Side::kLeft)] = 8 * kDeg;     // in front
  EXPECT_NEAR(ExtensionAllowance(o, initial, Side::kRight), 12 * kDeg, 1e-15);
  EXPECT_EQ(ExtensionAllowance(o, initial, Side::kLeft), 0.0);
  o.extension_from_init = false;
  EXPECT_EQ(ExtensionAllowance(o, initial, Side::kRight), 0.0);
}

TEST(Collision, RestPoseIsFree) {
  const Model model;
  EXPECT_FALSE(InCollision(model, ForwardKinematics(model, Pose::Zero()), {}));
}

TEST(Collision, ForearmThroughTheTorso) {
  const Model model;
  Pose x = Pose::Zero();
  // Shoulder flexed forward, elbow bent 150 deg, internal rotation: the
  // forearm folds across the chest into the torso.
  x[Index(Dof::kRShoulderAbd)] = -30 * kDeg;
  x[Index(Dof::kRShoulderRot)] = 90 * kDeg;
  x[Index(Dof::kRElbowFlex)] = 100 * kDeg;
  EXPECT_TRUE(InCollision(model, ForwardKinematics(model, x), {}));
}

TEST(Collision, HandsCrossingInFront) {
  const Model model;
  Pose x = Pose::Zero();
  for (Side s : kSides) {
    x[FirstDof(s) + 0] = 90 * kDeg;   // arms forward, horizontal
    x[FirstDof(s) + 1] = -40 * kDeg;  // towards the midline
  }
  EXPECT_TRUE(InCollision(model, ForwardKinematics(model, x), {}));
  // Arms forward and parallel: no collision.
  Pose y = Pose::Zero();
  y[0] = y[4] = 90 * kDeg;
  EXPECT_FALSE(InCollision(model, ForwardKinematics(model, y), {}));
}

// eq. (15) as the sampled tests say, with nothing skipped: arm capsules
// against each other, then every sample of every capsule against the torso
// (not the upper arm, which meets it at the shoulder) and the head.
CollisionKind ReferenceCollision(const Model& model, const Kinematics& kin,
                                 const CollisionOptions& o) {
  const auto shapes = model.Shapes();
  struct Cap {
    Eigen::Vector3d a, b;
    double r;
  };
  std::array<std::array<Cap, 3>, 2> arms;
  for (Side s : kSides) {
    int k = 0;
    for (PartId part : {UpperArm(s), Forearm(s), Hand(s)}) {
      const PartShape& sh = shapes[Index(part)];
      const Eigen::Isometry3d& t = kin.world_from_part[Index(part)];
      arms[static_cast<int>(s)][k++] = {
          t.translation(), t * Eigen::Vector3d(0, 0, sh.dims.length),
          std::max(sh.dims.radius0, sh.type == ShapeType::kCone
                                        ? sh.dims.radius1
                                        : sh.dims.radius0)};
    }
  }
  const double m = o.margin_m;
  for (const Cap& p : arms[0]) {
    for (const Cap& q : arms[1]) {
      if (SegmentDistance(p.a, p.b, q.a, q.b) < p.r + q.r - m) {
        return CollisionKind::kArmArm;
      }
    }
  }
  const Eigen::Isometry3d torso_inv =
      kin.world_from_part[Index(PartId::kTorso)].inverse();
  const Eigen::Isometry3d head_inv =
      kin.world_from_part[Index(PartId::kHead)].inverse();
  const PartDims& t = model.torso.body;
  const PartDims& h = model.head.body;
  for (const auto& arm : arms) {
    for (int k = 0; k < 3; ++k) {
      const Cap& c = arm[k];
      for (int i = 0; i < o.torso_samples; ++i) {
        const double u = static_cast<double>(i) / (o.torso_samples - 1);
        const Eigen::Vector3d x = c.a + u * (c.b - c.a);
        const Eigen::Vector3d xt = torso_inv * x;
        if (k > 0 && xt.z() >= 0.0 && xt.z() <= t.length) {
          const double a =
              t.radius0 + (t.radius1 - t.radius0) * xt.z() / t.length;
          const double ra = a + c.r - m, rb = t.aspect * a + c.r - m;
          if (ra > 0.0 && rb > 0.0 &&
              std::pow(xt.x() / ra, 2) + std::pow(xt.y() / rb, 2) < 1.0) {
            return CollisionKind::kArmTorso;
          }
        }
        const Eigen::Vector3d xh = head_inv * x;
        const double ra = h.radius0 + c.r - m;
        const double rb = h.aspect * h.radius0 + c.r - m;
        const double rc = 0.5 * h.length + c.r - m;
        if (ra > 0.0 && rb > 0.0 && rc > 0.0 &&
            std::pow(xh.x() / ra, 2) + std::pow(xh.y() / rb, 2) +
                    std::pow((xh.z() - 0.5 * h.length) / rc, 2) <
                1.0) {
          return CollisionKind::kArmHead;
        }
      }
    }
  }
  return CollisionKind::kNone;
}

// InCollision skips the sampled tests of capsules too far from the torso or
// head to pass them; over random poses it must say exactly what the full
// tests say, including which fired first.
TEST(Collision, SameAsTheFullSampledTestsOnRandomPoses) {
  const Model model;
  std::mt19937 rng(11);
  std::array<int, 4> seen{};
  for (const double margin : {0.03, 0.0}) {
    CollisionOptions o;
    o.margin_m = margin;
    for (int n = 0; n < 20000; ++n) {
      Pose x;
      for (int d = 0; d < kNumDofs; ++d) {
        x[d] = std::uniform_real_distribution<double>(model.limits[d].min,
                                                      model.limits[d].max)(rng);
      }
      const Kinematics kin = ForwardKinematics(model, x);
      CollisionKind kind = CollisionKind::kNone;
      const bool hit = InCollision(model, kin, o, &kind);
      const CollisionKind want = ReferenceCollision(model, kin, o);
      ASSERT_EQ(kind, want) << "pose " << n << " margin " << margin;
      ASSERT_EQ(hit, want != CollisionKind::kNone);
      ++seen[static_cast<int>(want)];
    }
  }
  // Every outcome occurs often enough for the comparison to mean something.
  for (int k = 0; k < 4; ++k) EXPECT_GT(seen[k], 200) << "kind " << k;
}

TEST(Collision, SegmentDistance) {
  using V = Eigen::Vector3d;
  EXPECT_NEAR(SegmentDistance(V(0, 0, 0), V(1, 0, 0), V(0, 1, 0), V(1, 1, 0)),
              1.0, 1e-12);
  EXPECT_NEAR(
      SegmentDistance(V(0, 0, 0), V(1, 0, 0), V(0.5, -1, 1), V(0.5, 1, 1)), 1.0,
      1e-12);
  EXPECT_NEAR(SegmentDistance(V(0, 0, 0), V(1, 0, 0), V(2, 0, 0), V(3, 0, 0)),
              1.0, 1e-12);
}

}  // namespace
}  // namespace qmocap::pf
