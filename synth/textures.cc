#include "synth/textures.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>

#include "tracker/model/error.h"

namespace qmocap::synth {
namespace {

cv::Vec3b ToPixel(const Eigen::Vector3d& c) {
  auto b = [](double x) {
    return static_cast<unsigned char>(
        std::clamp(std::lround(x * 255.0), 0L, 255L));
  };
  return {b(c.x()), b(c.y()), b(c.z())};
}

cv::Scalar ToScalar(const Eigen::Vector3d& c) {
  return cv::Scalar(c.x() * 255.0, c.y() * 255.0, c.z() * 255.0);
}

// Smooth value noise in [0, 1]: a coarse random grid upsampled bicubically.
cv::Mat ValueNoise(int width, int height, int cells_x, int cells_y,
                   std::mt19937_64& rng) {
  cells_x = std::max(cells_x, 2);
  cells_y = std::max(cells_y, 2);
  cv::Mat grid(cells_y, cells_x, CV_32F);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int y = 0; y < cells_y; ++y) {
    for (int x = 0; x < cells_x; ++x) grid.at<float>(y, x) = u(rng);
  }
  cv::Mat out;
  cv::resize(grid, out, cv::Size(width, height), 0, 0, cv::INTER_CUBIC);
  return out;
}

// Adds a fine grain of +-amplitude (in [0, 1] units) to every texel.
void AddGrain(double amplitude, std::mt19937_64& rng, cv::Mat* image) {
  if (amplitude <= 0.0) return;
  std::uniform_int_distribution<int> u(-1000, 1000);
  for (int y = 0; y < image->rows; ++y) {
    auto* row = image->ptr<cv::Vec3b>(y);
    for (int x = 0; x < image->cols; ++x) {
      const double g = amplitude * 255.0 * u(rng) / 1000.0;
      for (int c = 0; c < 3; ++c) {
        row[x][c] = cv::saturate_cast<unsigned char>(row[x][c] + g);
      }
    }
  }
}

Eigen::Vector3d RandomColour(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return {u(rng), u(rng), u(rng)};
}

}  // namespace

cv::Mat MakePartTexture(const Material& material, const PartShape& shape,
                        std::uint64_t seed) {
  constexpr int kWidth = 256, kHeight = 256;
  std::mt19937_64 rng(seed);
  const PartDims& d = shape.dims;
  const double circumference =
      M_PI * (d.radius0 + d.radius1) * (1.0 + d.aspect) * 0.5;
  const double length =
      shape.type == ShapeType::kEllipsoid ? 0.5 * M_PI * d.length : d.length;
  const double scale = std::max(material.scale_m, 1e-3);
  // Whole numbers of repeats around the axis keep the seam invisible.
  const int around =
      std::max(1, static_cast<int>(std::lround(circumference / scale)));
  const double along = length / scale;
  cv::Mat tex(kHeight, kWidth, CV_8UC3);
  const cv::Vec3b a = ToPixel(material.colour_a),
                  b = ToPixel(material.colour_b);
  switch (material.pattern) {
    case Pattern::kPlain:
      tex.setTo(cv::Scalar(a[0], a[1], a[2]));
      break;
    case Pattern::kStripes:
      // Rings around the limb, like a striped sleeve.
      for (int y = 0; y < kHeight; ++y) {
        const int band =
            static_cast<int>(std::floor(2.0 * along * (y + 0.5) / kHeight));
        tex.row(y).setTo(band % 2 == 0 ? cv::Scalar(a[0], a[1], a[2])
                                       : cv::Scalar(b[0], b[1], b[2]));
      }
      break;
    case Pattern::kChecks:
      for (int y = 0; y < kHeight; ++y) {
        const int cy =
            static_cast<int>(std::floor(along * (y + 0.5) / kHeight));
        auto* row = tex.ptr<cv::Vec3b>(y);
        for (int x = 0; x < kWidth; ++x) {
          const int cx =
              static_cast<int>(std::floor(around * (x + 0.5) / kWidth));
          row[x] = (cx + cy) % 2 == 0 ? a : b;
        }
      }
      break;
    case Pattern::kNoise: {
      const cv::Mat n = ValueNoise(kWidth, kHeight, around + 1,
                                   static_cast<int>(std::ceil(along)) + 2, rng);
      for (int y = 0; y < kHeight; ++y) {
        auto* row = tex.ptr<cv::Vec3b>(y);
        const float* nr = n.ptr<float>(y);
        for (int x = 0; x < kWidth; ++x) {
          const float t = std::clamp(nr[x], 0.0f, 1.0f);
          for (int c = 0; c < 3; ++c) {
            row[x][c] = static_cast<unsigned char>(
                std::lround(a[c] * (1 - t) + b[c] * t));
          }
        }
      }
      break;
    }
  }
  AddGrain(material.roughness, rng, &tex);
  return tex;
}

cv::Mat MakeBackground(const Background& background, int width, int height,
                       std::uint64_t seed) {
  cv::Mat img(height, width, CV_8UC3, ToScalar(background.colour));
  if (background.type == BackgroundType::kPlain) return img;
  if (background.type == BackgroundType::kImage) {
    cv::Mat file = cv::imread(background.image, cv::IMREAD_COLOR);
    if (file.empty()) {
      throw InputError(background.image, "background.image",
                       "cannot read the image");
    }
    cv::cvtColor(file, file, cv::COLOR_BGR2RGB);
    // Cover the frame, cropping the centre.
    const double s = std::max(static_cast<double>(width) / file.cols,
                              static_cast<double>(height) / file.rows);
    cv::Mat scaled;
    cv::resize(
        file, scaled,
        cv::Size(std::max(width, static_cast<int>(std::ceil(file.cols * s))),
                 std::max(height, static_cast<int>(std::ceil(file.rows * s)))),
        0, 0, cv::INTER_AREA);
    const int x0 = (scaled.cols - width) / 2, y0 = (scaled.rows - height) / 2;
    scaled(cv::Rect(x0, y0, width, height)).copyTo(img);
    return img;
  }

  const ClutterOptions& o = background.clutter;
  std::mt19937_64 rng(seed ^ 0xc1077e5ULL);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double area = static_cast<double>(width) * height / (640.0 * 480.0);
  const double unit = std::sqrt(area);  // lengths scale with the image side
  auto count = [&](int n) {
    return static_cast<int>(std::lround(n * o.density * area));
  };
  auto pt = [&]() {
    return cv::Point(static_cast<int>(u(rng) * width),
                     static_cast<int>(u(rng) * height));
  };
  // Mostly muted colours around the base, some saturated accents.
  auto colour = [&]() {
    if (u(rng) < 0.3) return ToScalar(RandomColour(rng));
    const Eigen::Vector3d c =
        background.colour +
        0.45 * (RandomColour(rng) - Eigen::Vector3d::Constant(0.5));
    return ToScalar(c.cwiseMax(0.0).cwiseMin(1.0));
  };
  auto line_type = [&]() { return u(rng) < 0.5 ? cv::LINE_AA : cv::LINE_8; };

  if (o.gradient) {
    const Eigen::Vector3d c0 =
        (background.colour +
         0.25 * (RandomColour(rng) - Eigen::Vector3d::Constant(0.5)))
            .cwiseMax(0.0)
            .cwiseMin(1.0);
    const Eigen::Vector3d c1 =
        (background.colour +
         0.25 * (RandomColour(rng) - Eigen::Vector3d::Constant(0.5)))
            .cwiseMax(0.0)
            .cwiseMin(1.0);
    const double ang = 2.0 * M_PI * u(rng);
    const double dx = std::cos(ang), dy = std::sin(ang);
    const double span = std::abs(dx) * width + std::abs(dy) * height;
    for (int y = 0; y < height; ++y) {
      auto* row = img.ptr<cv::Vec3b>(y);
      for (int x = 0; x < width; ++x) {
        double t =
            ((x - 0.5 * width) * dx + (y - 0.5 * height) * dy) / span + 0.5;
        row[x] = ToPixel(c0 * (1 - t) + c1 * t);
      }
    }
  }
  // Large shapes first (furniture, posters), fine detail last.
  for (int i = 0, n = count(o.polygons); i < n; ++i) {
    const cv::Point c = pt();
    const int k = 3 + static_cast<int>(u(rng) * 5);
    const double r = unit * (15.0 + 90.0 * u(rng) * u(rng));
    std::vector<cv::Point> poly;
    const double a0 = 2.0 * M_PI * u(rng);
    for (int j = 0; j < k; ++j) {
      const double a = a0 + 2.0 * M_PI * (j + 0.6 * u(rng)) / k;
      const double rr = r * (0.5 + 0.5 * u(rng));
      poly.emplace_back(c.x + static_cast<int>(rr * std::cos(a)),
                        c.y + static_cast<int>(rr * std::sin(a)));
    }
    if (u(rng) < 0.75) {
      cv::fillPoly(img, std::vector<std::vector<cv::Point>>{poly}, colour(),
                   line_type());
    } else {
      cv::polylines(img, poly, true, colour(), 1 + static_cast<int>(u(rng) * 3),
                    line_type());
    }
  }
  for (int i = 0, n = count(o.ellipses); i < n; ++i) {
    const cv::Size axes(static_cast<int>(unit * (5 + 50 * u(rng))),
                        static_cast<int>(unit * (5 + 50 * u(rng))));
    const int thickness =
        u(rng) < 0.5 ? cv::FILLED : 1 + static_cast<int>(u(rng) * 3);
    cv::ellipse(img, pt(), axes, 360.0 * u(rng), 0, 360, colour(), thickness,
                line_type());
  }
  for (int i = 0, n = count(o.texture_patches); i < n; ++i) {
    const int w = static_cast<int>(unit * (20 + 70 * u(rng)));
    const int h = static_cast<int>(unit * (20 + 70 * u(rng)));
    const cv::Point p0 = pt();
    const cv::Rect rect =
        cv::Rect(p0.x, p0.y, w, h) & cv::Rect(0, 0, width, height);
    if (rect.empty()) continue;
    const cv::Vec3b ca = ToPixel(RandomColour(rng)),
                    cb = ToPixel(RandomColour(rng));
    const int kind = static_cast<int>(u(rng) * 3);
    const int cell = 2 + static_cast<int>(u(rng) * 5);
    cv::Mat roi = img(rect);
    for (int y = 0; y < roi.rows; ++y) {
      auto* row = roi.ptr<cv::Vec3b>(y);
      for (int x = 0; x < roi.cols; ++x) {
        bool on = false;
        if (kind == 0) on = ((x / cell) + (y / cell)) % 2 == 0;  // checks
        if (kind == 1) on = ((x + y) / cell) % 2 == 0;  // diagonal stripes
        if (kind == 2) on = u(rng) < 0.5;               // random dots
        row[x] = on ? ca : cb;
      }
    }
  }
  for (int i = 0, n = count(o.lines); i < n; ++i) {
    const cv::Point a = pt();
    const double ang = 2.0 * M_PI * u(rng), len = unit * (20 + 250 * u(rng));
    const cv::Point b(a.x + static_cast<int>(len * std::cos(ang)),
                      a.y + static_cast<int>(len * std::sin(ang)));
    cv::line(img, a, b, colour(), 1 + static_cast<int>(u(rng) * 4),
             line_type());
  }
  static const char* kWords[] = {
      "EXIT",        "Lab 3", "qmocap", "NO ENTRY",   "42",
      "calibration", "ROBOT", "B-204",  "keep clear", "FRAGILE",
      "vision",      "STOP",  "2005",   "TLS"};
  const int fonts[] = {cv::FONT_HERSHEY_SIMPLEX, cv::FONT_HERSHEY_DUPLEX,
                       cv::FONT_HERSHEY_COMPLEX, cv::FONT_HERSHEY_PLAIN};
  for (int i = 0, n = count(o.texts); i < n; ++i) {
    const char* word = kWords[static_cast<int>(u(rng) * 14) % 14];
    cv::putText(img, word, pt(), fonts[static_cast<int>(u(rng) * 4) % 4],
                unit * (0.5 + 1.5 * u(rng)), colour(),
                1 + static_cast<int>(u(rng) * 3), line_type());
  }
  return img;
}

}  // namespace qmocap::synth
