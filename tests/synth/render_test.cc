// Rendering checks that need a GL context (ctest label `gl`):
//   * the rendered part masks agree with the analytic projection of the model
//     (tracker/model/projection.h) on the suite's poses: mean distance between
//     the analytic visible contour and the mask boundary < 1 px, both ways;
//   * joints2d.csv = K joints3d.csv, masks and depth agree, the sequence files
//     read back through the shared readers;
//   * frame 0 of every suite scene is not blank and has the expected clutter
//     edge density;
//   * same seed, same bytes (any thread count); another seed, other clutter;
//   * OSMesa and EGL give identical frames.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "synth/effects.h"
#include "synth/synth.h"
#include "tests/synth/suite_scenes.h"
#include "tracker/model/pose_csv.h"
#include "tracker/model/projection.h"
#include "tracker/model/sequence.h"

namespace qmocap::synth {
namespace {

namespace fs = std::filesystem;
const fs::path kSuite = testing::SuiteDir();

GlContext& Osmesa() {
  static GlContext context = CreateContext(Backend::kOsmesa, false);
  context.MakeCurrent();
  return context;
}

using testing::SuiteScenes;

Scene Small(Scene s, int w, int h, int frames) {
  SceneOverrides o;
  o.width = w;
  o.height = h;
  o.frames = frames;
  return ApplyOverrides(std::move(s), o);
}

// --- mask boundary against the analytic contour --------------------------

struct BoundaryPoint {
  Eigen::Vector2d p;
  int a, b;  // labels on the two sides
};

// Midpoints between 4-neighbour pixel centres whose labels differ.
std::vector<BoundaryPoint> MaskBoundary(const RenderedFrame& f) {
  std::vector<BoundaryPoint> out;
  auto at = [&](int x, int y) {
    return static_cast<int>(f.mask[y * f.width + x]);
  };
  for (int y = 0; y < f.height; ++y) {
    for (int x = 0; x < f.width; ++x) {
      if (x + 1 < f.width && at(x, y) != at(x + 1, y)) {
        out.push_back(
            {{x + 0.5, static_cast<double>(y)}, at(x, y), at(x + 1, y)});
      }
      if (y + 1 < f.height && at(x, y) != at(x, y + 1)) {
        out.push_back(
            {{static_cast<double>(x), y + 0.5}, at(x, y), at(x, y + 1)});
      }
    }
  }
  return out;
}

double PointSegment(const Eigen::Vector2d& p, const ContourSegment& s) {
  const Eigen::Vector2d d = s.b - s.a;
  const double len2 = d.squaredNorm();
  const double t =
      len2 > 0 ? std::clamp((p - s.a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (s.a + t * d - p).norm();
}

struct MaskAgreement {
  double analytic_to_mask_px = 0.0;  // mean over samples of the visible contour
  double mask_to_analytic_px =
      0.0;  // mean over part/background boundary points
  int samples = 0;
  int boundary_points = 0;
};

MaskAgreement CompareMask(const RenderedFrame& f, const ProjectedModel& pm) {
  constexpr int kWindow = 3;       // search radius, pixels
  constexpr double kMiss = 4.0;    // distance charged when nothing is near
  constexpr double kBorder = 2.0;  // ignore what is this close to the border
  MaskAgreement r;
  auto label = [&](int x, int y) {
    return static_cast<int>(f.mask[y * f.width + x]);
  };
  auto inside = [&](const Eigen::Vector2d& p) {
    return p.x() > kBorder && p.y() > kBorder &&
           p.x() < f.width - 1 - kBorder && p.y() < f.height - 1 - kBorder;
  };
  double sum = 0.0;
  for (const ContourSegment& s : pm.visible) {
    const int own = s.part + 1;
    const double len = (s.b - s.a).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / 0.5)));
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d p = s.a + (s.b - s.a) * ((i + 0.5) / n);
      if (!inside(p)) continue;
      double best = kMiss;
      const int cx = static_cast<int>(std::lround(p.x())),
                cy = static_cast<int>(std::lround(p.y()));
      for (int y = cy - kWindow; y <= cy + kWindow; ++y) {
        for (int x = cx - kWindow; x <= cx + kWindow; ++x) {
          if (x < 0 || y < 0 || x + 1 >= f.width || y + 1 >= f.height) continue;
          const int l = label(x, y);
          const int lx = label(x + 1, y), ly = label(x, y + 1);
          if (l != lx && (l == own || lx == own)) {
            best = std::min(best, (Eigen::Vector2d(x + 0.5, y) - p).norm());
          }
          if (l != ly && (l == own || ly == own)) {
            best = std::min(best, (Eigen::Vector2d(x, y + 0.5) - p).norm());
          }
        }
      }
      sum += best;
      ++r.samples;
    }
  }
  r.analytic_to_mask_px = r.samples > 0 ? sum / r.samples : 0.0;

  std::array<std::vector<const ContourSegment*>, kNumParts> by_part;
  for (const ContourSegment& s : pm.visible) by_part[s.part].push_back(&s);
  sum = 0.0;
  for (const BoundaryPoint& b : MaskBoundary(f)) {
    if ((b.a == 0) == (b.b == 0) || !inside(b.p))
      continue;  // part/background only
    const int part = std::max(b.a, b.b) - 1;
    double best = kMiss;
    for (const ContourSegment* s : by_part[part])
      best = std::min(best, PointSegment(b.p, *s));
    sum += best;
    ++r.boundary_points;
  }
  r.mask_to_analytic_px = r.boundary_points > 0 ? sum / r.boundary_points : 0.0;
  return r;
}

TEST(MaskVsAnalyticProjection, SuitePosesAgreeWithinOnePixel) {
  ProjectionOptions options;
  options.ellipse_segments = 128;
  options.max_chord_error_px = 0.0;
  double worst = 0.0;
  int poses = 0;
  for (const fs::path& path : SuiteScenes()) {
    Scene scene = LoadScene(path.string());
    scene.effects = Effects{};  // masks do not depend on them; faster
    SequenceRenderer renderer(&Osmesa(), scene);
    ModelProjector projector(scene.model, options);
    SynthFrame frame;
    ProjectedModel pm;
    for (int k : {0, scene.frames / 3, (2 * scene.frames) / 3}) {
      SCOPED_TRACE(path.filename().string() + " frame " + std::to_string(k));
      renderer.Render(k, &frame);
      projector.Project(frame.kin, scene.camera, &pm);
      const MaskAgreement a = CompareMask(frame.image, pm);
      EXPECT_GT(a.samples, 500);
      EXPECT_GT(a.boundary_points, 500);
      EXPECT_LT(a.analytic_to_mask_px, 1.0);
      EXPECT_LT(a.mask_to_analytic_px, 1.0);
      worst = std::max({worst, a.analytic_to_mask_px, a.mask_to_analytic_px});
      ++poses;
    }
  }
  std::printf(
      "mask vs analytic contour: %d poses, worst mean distance %.3f px\n",
      poses, worst);
}

TEST(MaskVsAnalyticProjection, DetectsATwoPixelShift) {
  // The comparison must be able to fail: shift K by 2 px and it does.
  Scene scene = LoadScene((kSuite / "two_arms_mild_clutter.yaml").string());
  SequenceRenderer renderer(&Osmesa(), scene);
  SynthFrame frame;
  renderer.Render(20, &frame);
  ProjectedModel pm;
  ModelProjector(scene.model).Project(frame.kin, scene.camera, &pm);
  EXPECT_LT(CompareMask(frame.image, pm).mask_to_analytic_px, 0.5);
  Camera shifted = scene.camera;
  shifted.K(0, 2) += 2.0;
  ModelProjector(scene.model).Project(frame.kin, shifted, &pm);
  EXPECT_GT(CompareMask(frame.image, pm).mask_to_analytic_px, 1.0);
}

// --- the sequence folder --------------------------------------------------

std::vector<std::vector<std::string>> ReadCsv(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

fs::path TempDir(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("qmocap_synth_render_test_" + name);
  fs::remove_all(p);
  return p;
}

SynthOptions SmallRun(const std::string& scene, const fs::path& out,
                      int frames) {
  SynthOptions o;
  o.scene_path = (kSuite / scene).string();
  o.out_dir = out.string();
  o.overrides.frames = frames;
  o.overrides.width = 160;
  o.overrides.height = 120;
  o.quiet = true;
  o.backend = Backend::kOsmesa;
  return o;
}

TEST(SequenceFolder, JointsMasksDepthAndFilesAgree) {
  const fs::path out = TempDir("folder");
  RunSynth(SmallRun("arms_crossing.yaml", out, 4));
  const SequenceInfo info = ReadSequenceInfo(out);
  EXPECT_EQ(info.frame_count, 4);
  EXPECT_EQ(info.camera.width, 160);
  EXPECT_EQ(info.backend, "osmesa");
  const PoseTable truth = ReadPoseCsv((out / "groundtruth.csv").string());
  ASSERT_EQ(truth.poses.size(), 4u);

  const auto j3 = ReadCsv(out / "joints3d.csv"),
             j2 = ReadCsv(out / "joints2d.csv");
  ASSERT_EQ(j3.size(), 5u);
  ASSERT_EQ(j2.size(), 5u);
  ASSERT_EQ(j3[0].size(), 1u + 3u * 8u);
  ASSERT_EQ(j2[0].size(), 1u + 3u * 8u);
  EXPECT_EQ(j2[0][1], "r_shoulder_u");
  EXPECT_EQ(j3[0].back(), "l_hand_tip_z");
  const Model model = info.model;
  int visible = 0;
  for (int k = 0; k < 4; ++k) {
    const Kinematics kin = ForwardKinematics(model, truth.poses[k]);
    for (int j = 0; j < 8; ++j) {
      const Eigen::Vector3d x(std::stod(j3[k + 1][1 + 3 * j]),
                              std::stod(j3[k + 1][2 + 3 * j]),
                              std::stod(j3[k + 1][3 + 3 * j]));
      const Eigen::Vector3d p = info.camera.K * x;
      EXPECT_NEAR(std::stod(j2[k + 1][1 + 3 * j]), p.x() / p.z(), 1e-9);
      EXPECT_NEAR(std::stod(j2[k + 1][2 + 3 * j]), p.y() / p.z(), 1e-9);
      // joints3d is the camera-frame image of the ground-truth kinematics.
      const Eigen::Vector3d expect =
          info.camera.camera_from_world * JointOf(kin.arms[j / 4], j % 4);
      EXPECT_NEAR((x - expect).norm(), 0.0, 1e-12);
      visible += j2[k + 1][3 + 3 * j] == "1";
    }
    const cv::Mat mask =
        cv::imread(MaskPath(out, k).string(), cv::IMREAD_UNCHANGED);
    const cv::Mat depth =
        cv::imread(DepthPath(out, k).string(), cv::IMREAD_UNCHANGED);
    const cv::Mat rgb =
        cv::imread(FramePath(out, k).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(mask.type(), CV_8UC1);
    ASSERT_EQ(depth.type(), CV_16UC1);
    ASSERT_EQ(rgb.type(), CV_8UC3);
    int person = 0;
    for (int y = 0; y < mask.rows; ++y) {
      for (int x = 0; x < mask.cols; ++x) {
        const int m = mask.at<std::uint8_t>(y, x);
        const int d = depth.at<std::uint16_t>(y, x);
        ASSERT_LE(m, kNumParts);
        ASSERT_EQ(m == 0, d == 0) << x << "," << y;
        if (m == 0) continue;
        ++person;
        // The depth lies within the part's extent along the camera axis.
        const Eigen::Isometry3d cp =
            info.camera.camera_from_world * kin.world_from_part[m - 1];
        const PartShape shape = model.Shapes()[m - 1];
        const double r = std::max(shape.dims.radius0, shape.dims.radius1) *
                         std::max(1.0, shape.dims.aspect);
        const double z0 = cp.translation().z();
        const double z1 = (cp * Eigen::Vector3d(0, 0, shape.dims.length)).z();
        EXPECT_GE(d, 1000.0 * (std::min(z0, z1) - r) - 1.0);
        EXPECT_LE(d, 1000.0 * (std::max(z0, z1) + r) + 1.0);
      }
    }
    EXPECT_GT(person, 200);
  }
  EXPECT_GT(visible, 16);  // most joints are visible
  EXPECT_LT(visible, 32);  // crossing arms hide some
  fs::remove_all(out);
}

// --- frame 0 of every suite scene -----------------------------------------

TEST(SuiteFrameZero, NotBlankWithExpectedClutterEdgeDensity) {
  for (const fs::path& path : SuiteScenes()) {
    SCOPED_TRACE(path.filename().string());
    const Scene scene = Small(LoadScene(path.string()), 320, 240, 1);
    SequenceRenderer renderer(&Osmesa(), scene);
    SynthFrame f;
    renderer.Render(0, &f);
    ApplySensorEffects(scene.effects, scene.seed, 0, 320, 240, &f.image.rgb);
    cv::Mat rgb(240, 320, CV_8UC3, f.image.rgb.data());
    cv::Mat mask(240, 320, CV_8UC1, f.image.mask.data());
    cv::Scalar mean, stddev;
    cv::meanStdDev(rgb, mean, stddev);
    EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 15.0);
    const double person = cv::countNonZero(mask) / (320.0 * 240.0);
    EXPECT_GT(person, 0.02);
    EXPECT_LT(person, 0.5);
    // Canny edges in the background only (mask dilated past the outline).
    cv::Mat gray, edges, person_zone;
    cv::cvtColor(rgb, gray, cv::COLOR_RGB2GRAY);
    cv::GaussianBlur(gray, gray, cv::Size(3, 3), 0.8);
    cv::Canny(gray, edges, 60, 140);
    cv::dilate(mask > 0, person_zone, cv::Mat(), cv::Point(-1, -1), 2);
    const double bg_pixels = 320.0 * 240.0 - cv::countNonZero(person_zone);
    const double density = cv::countNonZero(edges & ~person_zone) / bg_pixels;
    const Background& b = scene.background;
    std::printf("%-28s edge density %.4f\n", path.filename().c_str(), density);
    if (b.type == BackgroundType::kPlain) {
      EXPECT_LT(density, 0.002);
    } else {
      // Clutter density d gives about 0.025 d to 0.035 d of edge pixels;
      // props (shelves of books) add their own.
      EXPECT_GT(density, 0.018 * b.clutter.density);
      EXPECT_LT(density,
                0.06 * b.clutter.density + 0.01 + 0.02 * scene.props.size());
    }
  }
}

// --- backgrounds and camera effects ----------------------------------------

TEST(Background, ImageFileShowsWhereThePersonIsNot) {
  const fs::path dir = TempDir("image");
  fs::create_directories(dir);
  cv::Mat img(60, 80, CV_8UC3);  // smaller than the frame: scaled up to cover
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x)
      img.at<cv::Vec3b>(y, x) = cv::Vec3b(3 * x, 4 * y, 90);
  }
  cv::imwrite((dir / "wall.png").string(), img);
  std::ofstream(dir / "scene.yaml")
      << "size: [160, 120]\nbackground: {type: image, image: wall.png}\n";
  const Scene scene = LoadScene((dir / "scene.yaml").string());
  SequenceRenderer r(&Osmesa(), scene);
  SynthFrame f;
  r.Render(0, &f);
  cv::Mat expect;
  cv::resize(img, expect, cv::Size(160, 120), 0, 0, cv::INTER_AREA);
  cv::cvtColor(expect, expect, cv::COLOR_BGR2RGB);
  int background = 0;
  for (int y = 0; y < 120; ++y) {
    for (int x = 0; x < 160; ++x) {
      if (f.image.mask[y * 160 + x] != 0) continue;
      ++background;
      for (int c = 0; c < 3; ++c) {
        ASSERT_EQ(f.image.rgb[3 * (y * 160 + x) + c],
                  expect.at<cv::Vec3b>(y, x)[c]);
      }
    }
  }
  EXPECT_GT(background, 160 * 120 / 2);
  fs::remove_all(dir);
}

TEST(Props, StaticPropsBakedIntoTheBackgroundOccludeLikeDrawnOnes) {
  // A shelf half in front of the person, a plant behind: baked as static
  // props (composited by depth) and drawn every frame (z-buffer) must agree.
  Scene scene = Small(
      LoadScene((kSuite / "two_arms_mild_clutter.yaml").string()), 160, 120, 2);
  const fs::path props = fs::path(QMOCAP_SOURCE_DIR) / "scenes" / "props";
  Prop shelf;
  shelf.file = (props / "bookshelf.obj").string();
  shelf.position = {0.05, -1.2, 0.3};
  Prop plant;
  plant.file = (props / "plant_pot.ply").string();
  plant.position = {-0.2, -0.9, -0.4};
  scene.props = {shelf, plant};
  SynthFrame baked, drawn;
  SequenceRenderer(&Osmesa(), scene).Render(0, &baked);
  for (Prop& p : scene.props) p.amplitude = {1e-3, 0, 0};  // moving: sin(0) = 0
  SequenceRenderer(&Osmesa(), scene).Render(0, &drawn);
  EXPECT_EQ(baked.image.mask, drawn.image.mask);
  EXPECT_EQ(baked.image.depth_mm, drawn.image.depth_mm);
  EXPECT_EQ(baked.image.rgb, drawn.image.rgb);
  // The shelf hides part of the person.
  Scene alone = scene;
  alone.props.clear();  // (the amplitude does not matter without props)
  SynthFrame person;
  SequenceRenderer(&Osmesa(), alone).Render(0, &person);
  EXPECT_LT(std::count_if(baked.image.mask.begin(), baked.image.mask.end(),
                          [](std::uint8_t m) { return m != 0; }) +
                100,
            std::count_if(person.image.mask.begin(), person.image.mask.end(),
                          [](std::uint8_t m) { return m != 0; }));
}

double Mean(const std::vector<std::uint8_t>& v) {
  double s = 0;
  for (std::uint8_t x : v) s += x;
  return s / v.size();
}

TEST(Effects, ExposureGammaNoiseAndJpeg) {
  Scene scene = Small(
      LoadScene((kSuite / "two_arms_mild_clutter.yaml").string()), 160, 120, 2);
  SynthFrame base, bright, gamma;
  SequenceRenderer(&Osmesa(), scene).Render(1, &base);
  scene.effects.exposure = 2.0;
  SequenceRenderer(&Osmesa(), scene).Render(1, &bright);
  scene.effects.exposure = 1.0;
  scene.effects.gamma = 1.0;  // no display encoding: darker mid-tones
  SequenceRenderer(&Osmesa(), scene).Render(1, &gamma);
  EXPECT_GT(Mean(bright.image.rgb), Mean(base.image.rgb) + 15.0);
  EXPECT_LT(Mean(gamma.image.rgb), Mean(base.image.rgb) - 5.0);
  EXPECT_EQ(bright.image.mask, base.image.mask);  // labels do not change

  Effects noise;
  noise.noise_sigma = 5.0;
  std::vector<std::uint8_t> a = base.image.rgb, b = base.image.rgb,
                            c = base.image.rgb;
  ApplySensorEffects(noise, 7, 3, 160, 120, &a);
  ApplySensorEffects(noise, 7, 3, 160, 120, &b);
  ApplySensorEffects(noise, 7, 4, 160, 120, &c);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  double var = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double d = double(a[i]) - base.image.rgb[i];
    var += d * d;
  }
  EXPECT_NEAR(std::sqrt(var / a.size()), 5.0, 0.6);  // clipping trims a little

  Effects jpeg;
  jpeg.jpeg_quality = 30;
  std::vector<std::uint8_t> j = base.image.rgb;
  ApplySensorEffects(jpeg, 7, 3, 160, 120, &j);
  EXPECT_NE(j, base.image.rgb);
  EXPECT_NEAR(Mean(j), Mean(base.image.rgb), 2.0);
}

TEST(Effects, MotionBlurSmearsMovingArmsOnly) {
  Scene scene =
      Small(LoadScene((kSuite / "fast_blur.yaml").string()), 160, 120, 8);
  SynthFrame blurred, sharp;
  SequenceRenderer(&Osmesa(), scene).Render(6, &blurred);
  scene.effects.blur_samples = 1;
  SequenceRenderer(&Osmesa(), scene).Render(6, &sharp);
  EXPECT_EQ(blurred.image.mask,
            sharp.image.mask);  // ground truth of the frame time
  EXPECT_EQ(blurred.pose, sharp.pose);
  int changed = 0, changed_far = 0;
  cv::Mat near_person;
  cv::dilate(cv::Mat(120, 160, CV_8UC1, sharp.image.mask.data()) > 0,
             near_person, cv::Mat(), cv::Point(-1, -1), 8);
  for (int i = 0; i < 160 * 120; ++i) {
    bool diff = false;
    for (int c = 0; c < 3; ++c)
      diff |= blurred.image.rgb[3 * i + c] != sharp.image.rgb[3 * i + c];
    changed += diff;
    changed_far += diff && near_person.data[i] == 0;
  }
  EXPECT_GT(changed, 100);
  EXPECT_EQ(changed_far, 0);  // the static background stays sharp
}

// --- determinism ----------------------------------------------------------

std::vector<std::uint8_t> RenderBytes(GlContext* context, const Scene& scene,
                                      int frame) {
  SequenceRenderer r(context, scene);
  SynthFrame f;
  r.Render(frame, &f);
  std::vector<std::uint8_t> bytes = f.image.rgb;
  bytes.insert(bytes.end(), f.image.mask.begin(), f.image.mask.end());
  const auto* d =
      reinterpret_cast<const std::uint8_t*>(f.image.depth_mm.data());
  bytes.insert(bytes.end(), d, d + 2 * f.image.depth_mm.size());
  return bytes;
}

TEST(Determinism, SameSeedSameFramesOtherSeedOtherClutter) {
  const Scene scene = Small(
      LoadScene((kSuite / "two_arms_clutter.yaml").string()), 160, 120, 3);
  const auto a = RenderBytes(&Osmesa(), scene, 2);
  EXPECT_EQ(a, RenderBytes(&Osmesa(), scene, 2));
  SceneOverrides o;
  o.seed = scene.seed + 1;
  const auto b = RenderBytes(&Osmesa(), ApplyOverrides(scene, o), 2);
  ASSERT_EQ(a.size(), b.size());
  int differ = 0;
  for (std::size_t i = 0; i < 160 * 120 * 3; ++i) differ += a[i] != b[i];
  EXPECT_GT(differ, 160 * 120 * 3 / 4);  // the clutter is another one
}

bool SameFiles(const fs::path& a, const fs::path& b, std::string* which) {
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a);
    if (rel == "sequence.yaml")
      continue;  // names the output folder? no, but skip
    std::ifstream fa(e.path(), std::ios::binary), fb(b / rel, std::ios::binary);
    const std::string sa((std::istreambuf_iterator<char>(fa)), {});
    const std::string sb((std::istreambuf_iterator<char>(fb)), {});
    if (sa != sb) {
      *which = rel.string();
      return false;
    }
  }
  return true;
}

TEST(Determinism, OutputDoesNotDependOnTheThreadCount) {
  const fs::path one = TempDir("threads1"), three = TempDir("threads3");
  SynthOptions o = SmallRun("low_light_noise.yaml", one, 4);  // noise + JPEG
  o.threads = 1;
  RunSynth(o);
  o.out_dir = three.string();
  o.threads = 3;
  RunSynth(o);
  std::string which;
  EXPECT_TRUE(SameFiles(one, three, &which)) << which;
  fs::remove_all(one);
  fs::remove_all(three);
}

TEST(Backends, OsmesaAndEglGiveIdenticalFrames) {
  std::string error;
  std::optional<GlContext> egl = GlContext::TryCreate(Backend::kEgl, &error);
  ASSERT_TRUE(egl.has_value()) << error;
  if (egl->description().find("llvmpipe") == std::string::npos) {
    GTEST_SKIP() << "EGL runs on another rasteriser here ("
                 << egl->description()
                 << "): frames are not expected to be identical";
  }
  for (const char* name :
       {"two_arms_mild_clutter.yaml", "fast_blur.yaml", "distractor.yaml"}) {
    SCOPED_TRACE(name);
    const Scene scene = Small(LoadScene((kSuite / name).string()), 160, 120, 6);
    egl->MakeCurrent();
    const auto e = RenderBytes(&*egl, scene, 5);
    const auto o = RenderBytes(&Osmesa(), scene, 5);
    EXPECT_TRUE(e == o);
  }
}

}  // namespace
}  // namespace qmocap::synth
