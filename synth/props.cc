#include "synth/props.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>

#include "tracker/model/error.h"

namespace qmocap::synth {

PropMesh LoadPropMesh(const std::string& path) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_GenSmoothNormals |
                aiProcess_PreTransformVertices |
                aiProcess_JoinIdenticalVertices);
  if (scene == nullptr || scene->mNumMeshes == 0) {
    throw InputError(path, "",
                     std::string("cannot load the prop: ") +
                         (scene ? "no meshes" : importer.GetErrorString()));
  }
  PropMesh out;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    if (!mesh->HasFaces() || !mesh->HasNormals()) continue;
    Mesh part;
    // Colour per vertex: the file's vertex colours, else its material's.
    aiColor4D material(0.6f, 0.6f, 0.6f, 1.0f);
    if (mesh->mMaterialIndex < scene->mNumMaterials) {
      scene->mMaterials[mesh->mMaterialIndex]->Get(AI_MATKEY_COLOR_DIFFUSE,
                                                   material);
    }
    const bool has_colours = mesh->HasVertexColors(0);
    if (has_colours || scene->mNumMaterials > 1) out.vertex_colours = true;
    for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
      const aiVector3D& p = mesh->mVertices[i];
      aiVector3D n = mesh->mNormals[i];
      // Degenerate triangles (e.g. a lathe's axis points) give no normal.
      if (!(n.SquareLength() > 1e-12f)) n = aiVector3D(0.0f, 1.0f, 0.0f);
      n.Normalize();
      const aiColor4D c = has_colours ? mesh->mColors[0][i] : material;
      part.vertices.push_back(
          Vertex{{p.x, p.y, p.z},
                 {n.x, n.y, n.z},
                 {0, 0},
                 {std::clamp(c.r, 0.0f, 1.0f), std::clamp(c.g, 0.0f, 1.0f),
                  std::clamp(c.b, 0.0f, 1.0f)}});
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      part.indices.insert(
          part.indices.end(),
          {face.mIndices[0], face.mIndices[1], face.mIndices[2]});
    }
    if (m == 0 && mesh->mMaterialIndex < scene->mNumMaterials) {
      aiColor4D c;
      if (scene->mMaterials[mesh->mMaterialIndex]->Get(AI_MATKEY_COLOR_DIFFUSE,
                                                       c) == aiReturn_SUCCESS) {
        out.diffuse =
            Eigen::Vector3d(c.r, c.g, c.b).cwiseMax(0.0).cwiseMin(1.0);
      }
    }
    out.mesh.Append(part);
  }
  if (out.mesh.indices.empty()) {
    throw InputError(path, "", "the prop holds no triangles");
  }
  return out;
}

Eigen::Affine3d WorldFromProp(const Prop& prop, double time_s) {
  const double deg = M_PI / 180.0;
  const Eigen::Vector3d offset =
      prop.amplitude *
      std::sin(2.0 * M_PI * time_s / prop.period_s + prop.phase);
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  t.translate(prop.position + offset);
  t.rotate(
      Eigen::AngleAxisd(prop.rotation_deg.z() * deg, Eigen::Vector3d::UnitZ()) *
      Eigen::AngleAxisd(prop.rotation_deg.y() * deg, Eigen::Vector3d::UnitY()) *
      Eigen::AngleAxisd(prop.rotation_deg.x() * deg, Eigen::Vector3d::UnitX()));
  t.rotate(Eigen::AngleAxisd(prop.spin_deg_per_s * deg * time_s,
                             Eigen::Vector3d::UnitY()));
  t.scale(prop.scale);
  return t;
}

}  // namespace qmocap::synth
