#include "synth/mesh.h"

#include <cmath>
#include <string>

#include "tracker/model/error.h"

namespace qmocap::synth {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;

Vertex MakeVertex(double x, double y, double z, double nx, double ny, double nz,
                  double u, double v) {
  const double n = std::sqrt(nx * nx + ny * ny + nz * nz);
  return Vertex{
      {static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)},
      {static_cast<float>(nx / n), static_cast<float>(ny / n),
       static_cast<float>(nz / n)},
      {static_cast<float>(u), static_cast<float>(v)},
      {1.0f, 1.0f, 1.0f}};
}

// Radial scale that centres the polygon's error band on the true curve.
double Straddle(double step) { return 2.0 / (1.0 + std::cos(0.5 * step)); }

Mesh Cone(const PartDims& d, int slices) {
  Mesh m;
  const double k = Straddle(kTwoPi / slices);
  const double slope = (d.radius1 - d.radius0) / d.length;  // dr/dz
  // Side: two rings (the surface is ruled, so straight edges are exact).
  for (int ring = 0; ring < 2; ++ring) {
    const double z = ring == 0 ? 0.0 : d.length;
    const double r = ring == 0 ? d.radius0 : d.radius1;
    for (int i = 0; i <= slices; ++i) {
      const double a = kTwoPi * i / slices;
      const double c = std::cos(a), s = std::sin(a);
      // Gradient of (x/r)^2 + (y/(aspect r))^2 - 1, scaled by r/2.
      m.vertices.push_back(MakeVertex(
          k * r * c, k * d.aspect * r * s, z, c, s / d.aspect, -slope,
          static_cast<double>(i) / slices, ring == 0 ? 0.0 : 1.0));
    }
  }
  const std::uint32_t row = slices + 1;
  for (int i = 0; i < slices; ++i) {
    const std::uint32_t a = i, b = i + 1, c = row + i, e = row + i + 1;
    m.indices.insert(m.indices.end(), {a, b, e, a, e, c});
  }
  // Caps: a centre vertex and a ring each, flat normals.
  for (int cap = 0; cap < 2; ++cap) {
    const double z = cap == 0 ? 0.0 : d.length;
    const double r = cap == 0 ? d.radius0 : d.radius1;
    const double nz = cap == 0 ? -1.0 : 1.0;
    const auto centre = static_cast<std::uint32_t>(m.vertices.size());
    m.vertices.push_back(MakeVertex(0, 0, z, 0, 0, nz, 0.5, cap));
    for (int i = 0; i < slices; ++i) {
      const double a = kTwoPi * i / slices;
      m.vertices.push_back(
          MakeVertex(k * r * std::cos(a), k * d.aspect * r * std::sin(a), z, 0,
                     0, nz, static_cast<double>(i) / slices, cap));
    }
    for (int i = 0; i < slices; ++i) {
      const std::uint32_t a = centre + 1 + i;
      const std::uint32_t b = centre + 1 + (i + 1) % slices;
      m.indices.insert(m.indices.end(), {centre, a, b});
    }
  }
  return m;
}

Mesh Ellipsoid(const PartDims& d, int slices, int stacks) {
  Mesh m;
  // Both angular steps leave the facets inside; scale by both sagittas.
  const double k = Straddle(kTwoPi / slices) * Straddle(M_PI / stacks);
  const double ax = d.radius0, ay = d.aspect * d.radius0, az = 0.5 * d.length;
  for (int j = 0; j <= stacks; ++j) {
    const double phi = M_PI * j / stacks;  // 0 at z = 0, pi at z = length
    const double sp = std::sin(phi), cp = -std::cos(phi);
    for (int i = 0; i <= slices; ++i) {
      const double a = kTwoPi * i / slices;
      const double ux = sp * std::cos(a), uy = sp * std::sin(a), uz = cp;
      m.vertices.push_back(MakeVertex(
          k * ax * ux, k * ay * uy, az + k * az * uz, ux / ax, uy / ay, uz / az,
          static_cast<double>(i) / slices, 0.5 * (1.0 + uz)));
    }
  }
  const std::uint32_t row = slices + 1;
  for (int j = 0; j < stacks; ++j) {
    for (int i = 0; i < slices; ++i) {
      const std::uint32_t a = j * row + i, b = a + 1, c = a + row, e = c + 1;
      m.indices.insert(m.indices.end(), {a, b, e, a, e, c});
    }
  }
  return m;
}

}  // namespace

void Mesh::Append(const Mesh& other) {
  const auto base = static_cast<std::uint32_t>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (std::uint32_t i : other.indices) indices.push_back(base + i);
}

void TessellationOptions::Check() const {
  if (slices < 8) {
    throw InputError("", "tessellation.slices",
                     "must be >= 8, got " + std::to_string(slices));
  }
  if (ellipsoid_stacks < 4) {
    throw InputError("", "tessellation.ellipsoid_stacks",
                     "must be >= 4, got " + std::to_string(ellipsoid_stacks));
  }
}

Mesh TessellatePart(const PartShape& shape,
                    const TessellationOptions& options) {
  options.Check();
  return shape.type == ShapeType::kCone
             ? Cone(shape.dims, options.slices)
             : Ellipsoid(shape.dims, options.slices, options.ellipsoid_stacks);
}

}  // namespace qmocap::synth
