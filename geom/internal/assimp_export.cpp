// The mesh exporter (assimp), part of the scene plugin libthrustspace_assimp.so
// (geom/internal/scene_plugin.h, geom/mesh_file.h).
#include <assimp/scene.h>

#include <assimp/Exporter.hpp>
#include <memory>
#include <stdexcept>

#include "geom/internal/scene_plugin.h"

namespace thrustspace::geom {
namespace {

// An aiScene of one mesh under the root node; aiScene's destructor frees what is set here.
std::unique_ptr<aiScene> OneMeshScene(const BodyMesh& mesh, const std::string& name) {
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode(name);
  scene->mRootNode->mNumMeshes = 1;
  scene->mRootNode->mMeshes = new unsigned[1]{0};
  scene->mNumMaterials = 1;
  scene->mMaterials = new aiMaterial* [1] { new aiMaterial };
  scene->mNumMeshes = 1;
  scene->mMeshes = new aiMesh* [1] { new aiMesh };
  aiMesh& out = *scene->mMeshes[0];
  out.mName = name;
  out.mMaterialIndex = 0;
  out.mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  out.mNumVertices = static_cast<unsigned>(mesh.vertices_m.rows());
  out.mVertices = new aiVector3D[out.mNumVertices];
  for (unsigned v = 0; v < out.mNumVertices; ++v) {
    out.mVertices[v] = aiVector3D(static_cast<ai_real>(mesh.vertices_m(v, 0)),
                                  static_cast<ai_real>(mesh.vertices_m(v, 1)),
                                  static_cast<ai_real>(mesh.vertices_m(v, 2)));
  }
  out.mNumFaces = static_cast<unsigned>(mesh.triangles.rows());
  out.mFaces = new aiFace[out.mNumFaces];
  for (unsigned t = 0; t < out.mNumFaces; ++t) {
    out.mFaces[t].mNumIndices = 3;
    out.mFaces[t].mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k) {
      out.mFaces[t].mIndices[k] = static_cast<unsigned>(mesh.triangles(t, k));
    }
  }
  return scene;
}

}  // namespace
}  // namespace thrustspace::geom

extern "C" void thrustspace_export_mesh(const thrustspace::geom::BodyMesh& mesh,
                                        const char* format_id, const std::string& name,
                                        std::vector<std::pair<std::string, std::string>>& blobs,
                                        std::exception_ptr& failure) {
  try {
    const std::unique_ptr<aiScene> scene = thrustspace::geom::OneMeshScene(mesh, name);
    Assimp::Exporter exporter;
    const aiExportDataBlob* blob = exporter.ExportToBlob(scene.get(), format_id);
    if (blob == nullptr) {
      throw std::runtime_error(std::string("assimp could not export ") + format_id + ": " +
                               exporter.GetErrorString());
    }
    blobs.clear();
    for (; blob != nullptr; blob = blob->next) {
      blobs.emplace_back(blob->name.C_Str(),
                         std::string(static_cast<const char*>(blob->data), blob->size));
    }
  } catch (...) {
    failure = std::current_exception();
  }
}
