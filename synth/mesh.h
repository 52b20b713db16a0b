// Triangle meshes of the model's parts, tessellated in the part frame of
// model.h so that the rendered silhouette is the analytic one:
//   * truncated elliptic cone along +z in [0, length], semi-axes r(z) along x
//     and aspect * r(z) along y, closed by flat caps at z = 0 and z = length;
//   * ellipsoid centred at (0, 0, length/2), semi-axes radius0,
//     aspect * radius0 and length / 2.
// Side normals are the exact surface normals (smooth shading); caps are flat.
// Texture coordinates: u = angle around the axis / 2 pi, v = z / length.
#ifndef QMOCAP_SYNTH_MESH_H_
#define QMOCAP_SYNTH_MESH_H_

#include <cstdint>
#include <vector>

#include "tracker/model/model.h"

namespace qmocap::synth {

struct Vertex {
  float position[3];
  float normal[3];
  float uv[2];
  float colour[3] = {1.0f, 1.0f, 1.0f};  // multiplies the surface colour
};

struct Mesh {
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;  // triangles

  void Append(const Mesh& other);
};

struct TessellationOptions {
  // Segments around the axis. The polygon lies inside the true surface by
  // r (1 - cos(pi / slices)): 0.02 px for the torso at 2.4 m with 128.
  int slices = 32;
  int ellipsoid_stacks = 16;
  void Check() const;
};

Mesh TessellatePart(const PartShape& shape,
                    const TessellationOptions& options = {});

}  // namespace qmocap::synth

#endif  // QMOCAP_SYNTH_MESH_H_
