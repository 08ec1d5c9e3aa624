// Mesh files of the exact sets (geom/mesh_file.h), read back by assimp's importer: the same
// vertices and the same volume, to the single precision the formats store.
#include "geom/mesh_file.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cfloat>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "geom/attainable_set.h"
#include "geom/input_error.h"
#include "geom/pure_set.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/layout_support.h"

namespace thrustspace::testing {
namespace {

using ::testing::HasSubstr;

const char* const kExtensions[] = {".gltf", ".glb", ".ply", ".stl", ".obj"};

// Writes the files as a caller would; returns the main file's path.
std::string WriteFiles(const TempDir& dir, const geom::BodyMesh& mesh, const std::string& name) {
  const std::string path = dir.File(name);
  for (const geom::MeshFileBytes& file : geom::mesh_file_bytes(mesh, path, "set", "test", "")) {
    std::ofstream(file.suffix.empty() ? path : dir.File("set" + file.suffix), std::ios::binary)
        << file.bytes;
  }
  return path;
}

// Every mesh of the file, identical vertices joined (STL stores each triangle's corners apart).
geom::BodyMesh Reimport(const std::string& path) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_DropNormals | aiProcess_JoinIdenticalVertices);
  EXPECT_NE(scene, nullptr) << importer.GetErrorString();
  geom::BodyMesh out;
  if (scene == nullptr) return out;
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& mesh = *scene->mMeshes[m];
    const int base = static_cast<int>(vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      vertices.emplace_back(mesh.mVertices[v].x, mesh.mVertices[v].y, mesh.mVertices[v].z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      EXPECT_EQ(face.mNumIndices, 3u);
      triangles.emplace_back(base + static_cast<int>(face.mIndices[0]),
                             base + static_cast<int>(face.mIndices[1]),
                             base + static_cast<int>(face.mIndices[2]));
    }
  }
  out.vertices_m.resize(static_cast<Eigen::Index>(vertices.size()), 3);
  for (std::size_t v = 0; v < vertices.size(); ++v) out.vertices_m.row(v) = vertices[v];
  out.triangles.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (std::size_t t = 0; t < triangles.size(); ++t) out.triangles.row(t) = triangles[t];
  return out;
}

// Each written vertex has a re-read one within single precision of the set's size.
void ExpectSameVertices(const geom::BodyMesh& written, const geom::BodyMesh& read) {
  ASSERT_EQ(read.vertices_m.rows(), written.vertices_m.rows());
  const double tolerance = 2.0 * FLT_EPSILON * written.vertices_m.cwiseAbs().maxCoeff();
  for (Eigen::Index v = 0; v < written.vertices_m.rows(); ++v) {
    double nearest = INFINITY;
    for (Eigen::Index w = 0; w < read.vertices_m.rows(); ++w) {
      nearest = std::min(nearest, (read.vertices_m.row(w) - written.vertices_m.row(v)).norm());
    }
    EXPECT_LE(nearest, tolerance) << "vertex " << v;
  }
}

// Volume of a mesh whose coordinates moved by at most 2^-24 of the largest: each term of the
// divergence sum a.(b x c) moves by at most 3 (1 + 2^-24)^2 2^-24 |a||b||c|; summed over triangles.
double VolumeTolerance(const geom::BodyMesh& mesh) {
  const double largest = std::sqrt(3.0) * mesh.vertices_m.cwiseAbs().maxCoeff();
  return 4.0 * FLT_EPSILON * std::pow(largest, 3) * static_cast<double>(mesh.triangles.rows()) /
         6.0;
}

void ExpectRoundTrip(const geom::BodyMesh& mesh, double volume) {
  EXPECT_NEAR(geom::mesh_volume(mesh), volume, 1e-12 * std::max(1.0, volume));
  for (const char* extension : kExtensions) {
    SCOPED_TRACE(extension);
    const TempDir dir;
    const geom::BodyMesh read = Reimport(WriteFiles(dir, mesh, std::string("set") + extension));
    ExpectSameVertices(mesh, read);
    EXPECT_EQ(read.triangles.rows(), mesh.triangles.rows());
    EXPECT_NEAR(geom::mesh_volume(read), volume, VolumeTolerance(mesh));
  }
}

TEST(MeshFile, AttainableSetsRoundTripInEveryFormat) {
  for (const char* name :
       {"ghobadi2020-config1.json", "ghobadi2020-config2.json", "ghobadi2020-config3.json",
        "spheres.json", "example-bus-geometric.json"}) {
    SCOPED_TRACE(name);
    const geom::AttainableSet set = geom::attainable_set(LoadLayout(name));
    ASSERT_EQ(set.dimension, 3);
    const geom::BodyMesh mesh = geom::surface_mesh(set, "test", "");
    EXPECT_EQ(mesh.vertices_m.rows(), set.vertices.cols());
    ExpectRoundTrip(mesh, set.volume);
  }
}

TEST(MeshFile, PureSetsRoundTripFlatOnesToo) {
  // SPHERES' pure torque set is a full polytope; the example bus has none about z: a polygon.
  const geom::PureSet spheres = geom::pure_set(LoadLayout("spheres.json"));
  ASSERT_EQ(spheres.dimension, 3);
  ExpectRoundTrip(geom::surface_mesh(spheres, "test", ""), spheres.volume);
  const geom::PureSet bus = geom::pure_set(LoadLayout("example-bus-geometric.json"));
  ASSERT_EQ(bus.dimension, 2);
  const geom::BodyMesh polygon = geom::surface_mesh(bus, "test", "");
  EXPECT_EQ(polygon.triangles.rows(), bus.vertices.cols() - 2);
  for (const char* extension : kExtensions) {
    SCOPED_TRACE(extension);
    const TempDir dir;
    ExpectSameVertices(polygon, Reimport(WriteFiles(dir, polygon, std::string("set") + extension)));
  }
}

TEST(MeshFile, GltfNamesItsBufferBesideIt) {
  const geom::AttainableSet set = geom::attainable_set(LoadLayout("ghobadi2020-config3.json"));
  const std::vector<geom::MeshFileBytes> files =
      geom::mesh_file_bytes(geom::surface_mesh(set, "test", ""), "/x/my set.gltf", "ams", "t", "");
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[1].suffix, ".bin");
  EXPECT_THAT(files[0].bytes, HasSubstr("\"uri\": \"my set.bin\""));
  EXPECT_EQ(files[0].bytes.find("$blobfile"), std::string::npos);
}

TEST(MeshFile, RefusesWhatItCannotWrite) {
  const geom::AttainableSet set = geom::attainable_set(LoadLayout("ghobadi2020-config3.json"));
  const geom::BodyMesh mesh = geom::surface_mesh(set, "test", "");
  try {
    geom::mesh_file_bytes(mesh, "a.dae", "ams", "out.json", "export");
    FAIL() << "no error";
  } catch (const geom::InputError& e) {
    EXPECT_EQ(e.source(), "out.json");
    EXPECT_EQ(e.field(), "export");
    EXPECT_THAT(e.what(), HasSubstr(".gltf, .glb, .ply, .stl or .obj"));
  }
  EXPECT_EQ(geom::mesh_file_format("A.GLB", "s", ""), geom::MeshFileFormat::kGlb);
  geom::BodyMesh bad = mesh;
  bad.triangles(0, 1) = static_cast<int>(mesh.vertices_m.rows());
  EXPECT_THROW(geom::mesh_file_bytes(bad, "a.stl", "x", "s", ""), geom::InputError);
  bad = mesh;
  bad.vertices_m(0, 0) = NAN;
  EXPECT_THROW(geom::mesh_file_bytes(bad, "a.stl", "x", "s", ""), geom::InputError);
  EXPECT_THROW(geom::mesh_file_bytes(geom::BodyMesh{}, "a.stl", "x", "s", ""), geom::InputError);
  geom::AttainableSetOptions wrench;
  wrench.space = geom::Space::kWrench;
  EXPECT_THROW(
      geom::surface_mesh(geom::attainable_set(LoadLayout("spheres.json"), wrench), "s", ""),
      geom::InputError);
}

}  // namespace
}  // namespace thrustspace::testing
