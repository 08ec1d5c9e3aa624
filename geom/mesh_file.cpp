#include "geom/mesh_file.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>
#include <stdexcept>
#include <utility>

#include "geom/input_error.h"
#include "geom/internal/scene_plugin.h"
#include "geom/plugin.h"

namespace thrustspace::geom {
namespace {

namespace fs = std::filesystem;

struct FormatInfo {
  const char* extension;
  MeshFileFormat format;
  const char* assimp_id;
};
constexpr FormatInfo kFormats[] = {{".gltf", MeshFileFormat::kGltf, "gltf2"},
                                   {".glb", MeshFileFormat::kGlb, "glb2"},
                                   {".ply", MeshFileFormat::kPly, "ply"},
                                   {".stl", MeshFileFormat::kStl, "stlb"},
                                   {".obj", MeshFileFormat::kObj, "objnomtl"}};

const FormatInfo& Info(MeshFileFormat format) {
  return *std::find_if(std::begin(kFormats), std::end(kFormats),
                       [format](const FormatInfo& f) { return f.format == format; });
}

// The exporter of the scene plugin, loaded on first use.
internal::ExportEntry ExporterEntry() {
  static const auto entry = [] {
    std::string error;
    void* address = plugin_entry(internal::kScenePluginFile, internal::kExportPluginEntry,
                                 reinterpret_cast<const void*>(&mesh_volume), error);
    return std::make_pair(reinterpret_cast<internal::ExportEntry>(address), error);
  }();
  if (entry.first == nullptr) throw std::runtime_error("mesh export: " + entry.second);
  return entry.first;
}

void CheckMesh(const BodyMesh& mesh, const std::string& source, const std::string& field) {
  if (mesh.triangles.rows() == 0 || mesh.vertices_m.rows() == 0) {
    throw InputError(source, field, "a mesh with at least one triangle", "an empty mesh");
  }
  if (!mesh.vertices_m.allFinite()) {
    throw InputError(source, field, "finite vertex coordinates", "a non-finite coordinate");
  }
  if (mesh.triangles.minCoeff() < 0 || mesh.triangles.maxCoeff() >= mesh.vertices_m.rows()) {
    throw InputError(
        source, field, "triangle indices in [0, " + std::to_string(mesh.vertices_m.rows()) + ")",
        "index " + std::to_string(mesh.triangles.minCoeff() < 0 ? mesh.triangles.minCoeff()
                                                                : mesh.triangles.maxCoeff()));
  }
}

}  // namespace

MeshFileFormat mesh_file_format(const std::string& path, const std::string& source,
                                const std::string& field) {
  std::string extension = fs::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const FormatInfo& f : kFormats) {
    if (extension == f.extension) return f.format;
  }
  throw InputError(source, field, "a mesh file ending .gltf, .glb, .ply, .stl or .obj",
                   "\"" + path + "\"");
}

std::vector<MeshFileBytes> mesh_file_bytes(const BodyMesh& mesh, const std::string& path,
                                           const std::string& name, const std::string& source,
                                           const std::string& field) {
  const MeshFileFormat format = mesh_file_format(path, source, field);
  CheckMesh(mesh, source, field);
  std::vector<std::pair<std::string, std::string>> blobs;
  std::exception_ptr failure;
  ExporterEntry()(mesh, Info(format).assimp_id, name, blobs, failure);
  if (failure) std::rethrow_exception(failure);
  if (blobs.empty()) throw std::runtime_error("mesh export: assimp returned no file");
  std::vector<MeshFileBytes> files;
  for (auto& [blob, bytes] : blobs) {
    files.push_back({blob.empty() ? std::string() : "." + blob, std::move(bytes)});
  }
  if (format == MeshFileFormat::kGltf) {
    // In memory assimp names the buffer "$blobfile.bin"; on disk it is the stem's .bin beside it.
    if (files.size() != 2 || files[1].suffix != ".bin") {
      throw std::runtime_error("mesh export: assimp's glTF came without its one .bin buffer");
    }
    const std::string placeholder = "\"$blobfile.bin\"";
    std::string& text = files[0].bytes;
    const std::size_t at = text.find(placeholder);
    if (at == std::string::npos || text.find(placeholder, at + 1) != std::string::npos) {
      throw std::runtime_error("mesh export: the glTF's buffer reference was not found once");
    }
    const std::string uri = nlohmann::json(fs::path(path).stem().string() + ".bin").dump();
    text.replace(at, placeholder.size(), uri);
  } else if (files.size() != 1) {
    throw std::runtime_error("mesh export: assimp wrote more files than the format has");
  }
  return files;
}

namespace {

BodyMesh FromTriangles(const Eigen::MatrixXd& vertices,
                       const std::vector<std::array<int, 3>>& triangles) {
  BodyMesh mesh;
  mesh.vertices_m = vertices.transpose();
  mesh.triangles.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    mesh.triangles.row(static_cast<Eigen::Index>(t)) << triangles[t][0], triangles[t][1],
        triangles[t][2];
  }
  return mesh;
}

std::vector<std::array<int, 3>> Fan(std::span<const int> polygon,
                                    std::vector<std::array<int, 3>> into) {
  for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
    into.push_back({polygon[0], polygon[k], polygon[k + 1]});
  }
  return into;
}

std::vector<int> InOrder(Eigen::Index count) {
  std::vector<int> all(static_cast<std::size_t>(count));
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  return all;
}

void CheckSurface(int ambient, int dimension, const std::string& source, const std::string& field) {
  if (ambient != 3) {
    throw InputError(source, field, "a set in 3-D (torque, force, pure torque or pure force)",
                     "a " + std::to_string(ambient) + "-D set");
  }
  if (dimension < 2) {
    throw InputError(source, field, "a set of dimension 2 or 3 (a surface to write)",
                     "dimension " + std::to_string(dimension));
  }
}

}  // namespace

BodyMesh surface_mesh(const AttainableSet& set, const std::string& source,
                      const std::string& field) {
  CheckSurface(set.ambient_dimension, set.dimension, source, field);
  std::vector<std::array<int, 3>> triangles;
  if (set.dimension == 3) {
    for (const AttainableFacet& f : set.facets) triangles = Fan(f.vertices, std::move(triangles));
  } else {
    triangles = Fan(InOrder(set.vertices.cols()), {});
  }
  return FromTriangles(set.vertices, triangles);
}

BodyMesh surface_mesh(const PureSet& set, const std::string& source, const std::string& field) {
  CheckSurface(3, set.dimension, source, field);
  return FromTriangles(set.vertices,
                       set.dimension == 3 ? set.triangles : Fan(InOrder(set.vertices.cols()), {}));
}

double mesh_volume(const BodyMesh& mesh) {
  double six_volume = 0.0;
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    const Eigen::Vector3d a = mesh.vertices_m.row(mesh.triangles(t, 0)).transpose();
    const Eigen::Vector3d b = mesh.vertices_m.row(mesh.triangles(t, 1)).transpose();
    const Eigen::Vector3d c = mesh.vertices_m.row(mesh.triangles(t, 2)).transpose();
    six_volume += a.dot(b.cross(c));
  }
  return six_volume / 6.0;
}

}  // namespace thrustspace::geom
