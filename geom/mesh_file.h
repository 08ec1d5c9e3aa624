#pragma once

#include <string>
#include <vector>

#include "geom/attainable_set.h"
#include "geom/layout.h"
#include "geom/pure_set.h"

namespace thrustspace::geom {

// Triangle meshes as files other tools open (Blender, ParaView, MeshLab, CAD): written by assimp's
// exporter in the scene plugin (geom/internal/scene_plugin.h), so that nothing else loads assimp.
//
//   .gltf  glTF 2.0, JSON with its buffer in a second file NAME.bin beside it
//   .glb   glTF 2.0, binary, one file
//   .ply   PLY, ASCII
//   .stl   STL, binary (unindexed: every triangle carries its own three corners)
//   .obj   Wavefront OBJ, no material file
//
// Coordinates are single precision in every one of them (assimp's ai_real is float): a vertex
// read back differs from the written one by at most 2^-24 of its largest coordinate.
enum class MeshFileFormat { kGltf, kGlb, kPly, kStl, kObj };

// The format named by `path`'s extension (case-insensitive); throws InputError(source, field)
// listing the extensions for any other.
MeshFileFormat mesh_file_format(const std::string& path, const std::string& source,
                                const std::string& field);

// One file of an export: `suffix` is "" for the file named by the path, ".bin" for glTF's buffer
// (the path's stem + ".bin", which the .gltf refers to by that file name).
struct MeshFileBytes {
  std::string suffix;
  std::string bytes;
};

// The files that represent `mesh` (vertices in its units, triangles counter-clockwise seen from
// outside) as the format of `path`, with `name` as the mesh's (and node's) name. Nothing is
// written: the caller writes each file (atomically). Throws InputError(source, field) for an empty
// mesh, an index out of range or a non-finite vertex, std::runtime_error when the plugin or assimp
// fails.
std::vector<MeshFileBytes> mesh_file_bytes(const BodyMesh& mesh, const std::string& path,
                                           const std::string& name, const std::string& source,
                                           const std::string& field);

// The boundary of a 3-D set as triangles counter-clockwise seen from outside (each facet polygon
// fanned from its first vertex), or a flat set's polygon fanned; the set's own vertices, in its
// units. Throws InputError(source, field) for a 6-D set or one of dimension below 2.
BodyMesh surface_mesh(const AttainableSet& set, const std::string& source,
                      const std::string& field);
BodyMesh surface_mesh(const PureSet& set, const std::string& source, const std::string& field);

// The volume enclosed by a closed, consistently oriented triangle mesh (divergence theorem):
// positive when the triangles are counter-clockwise seen from outside.
double mesh_volume(const BodyMesh& mesh);

}  // namespace thrustspace::geom
