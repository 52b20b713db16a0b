// 3D props (furniture, lamps, a ball) loaded with assimp from OBJ, PLY or
// glTF, flattened into one mesh in the file's own frame and units (metres).
#ifndef QMOCAP_SYNTH_PROPS_H_
#define QMOCAP_SYNTH_PROPS_H_

#include <Eigen/Geometry>
#include <string>

#include "synth/mesh.h"
#include "synth/scene.h"

namespace qmocap::synth {

struct PropMesh {
  Mesh mesh;
  Eigen::Vector3d diffuse{0.6, 0.6, 0.6};  // of the first material
  bool vertex_colours = false;  // per-vertex colours (PLY) or materials (OBJ)
};

// Throws InputError naming the file when assimp cannot read it or it holds no
// triangles.
PropMesh LoadPropMesh(const std::string& path);

// world_from_prop at time t: the prop's motion, then its placement.
Eigen::Affine3d WorldFromProp(const Prop& prop, double time_s);

}  // namespace qmocap::synth

#endif  // QMOCAP_SYNTH_PROPS_H_
