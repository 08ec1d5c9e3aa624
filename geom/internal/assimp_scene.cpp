// The scene reader (assimp), built as the plugin libthrustspace_assimp.so so that assimp and its
// dependencies are loaded only when a scene is read (geom/internal/scene_plugin.h).
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Dense>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <cfloat>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string_view>
#include <vector>

#include "geom/input_error.h"
#include "geom/internal/gltf_guard.h"
#include "geom/internal/scene_plugin.h"
#include "geom/internal/thruster_extras.h"
#include "geom/internal/thruster_values.h"
#include "geom/json_reader.h"
#include "geom/scene.h"

namespace thrustspace::geom {
namespace {

namespace fs = std::filesystem;

// Single-precision noise of a value that came through assimp's float transforms, relative to the
// size of the vector it belongs to (a few float roundings: quaternion to matrix, matrix products).
constexpr double kFloatNoise = 4.0 * FLT_EPSILON;

struct Resolved {
  std::string prefix;
  Eigen::Vector3d axis;
  double scale;
  double grid;
};

Resolved Resolve(const SceneOptions& options, const std::string& source) {
  Resolved out;
  out.prefix = options.thruster_prefix.value_or(kDefaultThrusterPrefix);
  if (out.prefix.empty()) throw InputError(source, "thruster_prefix", "a non-empty prefix", "\"\"");
  const std::string axis = options.thrust_axis.value_or(kDefaultThrustAxis);
  static const std::map<std::string, Eigen::Vector3d> kAxes = {
      {"+x", Eigen::Vector3d::UnitX()}, {"-x", -Eigen::Vector3d::UnitX()},
      {"+y", Eigen::Vector3d::UnitY()}, {"-y", -Eigen::Vector3d::UnitY()},
      {"+z", Eigen::Vector3d::UnitZ()}, {"-z", -Eigen::Vector3d::UnitZ()}};
  const auto it = kAxes.find(axis);
  if (it == kAxes.end()) {
    throw InputError(source, "thrust_axis", "one of +x -x +y -y +z -z", "\"" + axis + "\"");
  }
  out.axis = it->second;
  out.scale = options.mesh_scale.value_or(kDefaultMeshScale);
  if (!std::isfinite(out.scale) || !(out.scale > 0.0)) {
    throw InputError(source, "mesh_scale", "a scale > 0 [m per scene unit]",
                     internal::describe(out.scale));
  }
  out.grid = options.snap_grid_m.value_or(kDefaultSnapGrid_m);
  if (!std::isfinite(out.grid) || out.grid < 0.0) {
    throw InputError(source, "snap_grid_m", "a grid >= 0 [m] (0 turns snapping off)",
                     internal::describe(out.grid));
  }
  return out;
}

// Rounds to the nearest multiple of `grid`. When 1/grid is a whole number the result is the
// correctly rounded decimal (0.3, not 0.30000000000000004), as a JSON file would give it.
double Snap(double value, double grid) {
  const double inverse = std::round(1.0 / grid);
  if (inverse >= 1.0 && std::abs(inverse * grid - 1.0) < 1e-12) {
    return std::round(value * inverse) / inverse;
  }
  return std::round(value / grid) * grid;
}

Eigen::Matrix4d ToEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d out;
  out << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
      m.d4;
  return out;
}

bool IsGltf(const std::string& path) {
  const std::string extension = lowercase_extension(path);
  return extension == ".gltf" || extension == ".glb";
}

class SceneReader {
 public:
  SceneReader(std::string path, Resolved options, const ThrusterDefaults& defaults)
      : path_(std::move(path)), options_(std::move(options)), defaults_(defaults) {}

  // The guards, then assimp's import; the scene lives as long as `importer`.
  const aiScene* Import(Assimp::Importer& importer, const char* expected) {
    internal::check_gltf_resources(path_);
    internal::check_scene_structure(path_);
    const aiScene* scene = importer.ReadFile(path_, aiProcess_Triangulate | aiProcess_SortByPType);
    if (scene == nullptr || scene->mRootNode == nullptr) {
      throw InputError(path_, "", expected, "\"" + std::string(importer.GetErrorString()) + "\"");
    }
    scene_ = scene;
    return scene;
  }

  Layout Read() {
    Assimp::Importer importer;
    const aiScene* scene =
        Import(importer, "a scene file assimp can read (glTF, FBX, COLLADA, ...)");
    strict_metadata_ = IsGltf(path_);
    Visit(scene->mRootNode, Eigen::Matrix4d::Identity(), false, 1);

    if (layout_.thrusters.empty()) {
      throw InputError(path_, "",
                       "at least one node whose name starts with \"" + options_.prefix +
                           "\" (SceneOptions::thruster_prefix)",
                       "none among " + std::to_string(node_count_) + " nodes");
    }
    std::map<std::string, std::string> owner;
    for (std::size_t i = 0; i < layout_.thrusters.size(); ++i) {
      const auto [it, inserted] = owner.emplace(layout_.thrusters[i].id, node_names_[i]);
      if (!inserted) {
        throw InputError(path_, NodeField(node_names_[i]) + " id",
                         "a unique thruster id (node \"" + it->second + "\" has it already)",
                         "\"" + layout_.thrusters[i].id + "\"");
      }
    }
    layout_.source = path_;
    layout_.name = fs::path(path_).stem().string();
    layout_.defaults = defaults_;
    layout_.failure_groups = internal::scene_failure_groups(memberships_, path_);
    return std::move(layout_);
  }

  BodyMesh ReadMeshesOnly() {
    Assimp::Importer importer;
    const aiScene* scene = Import(importer, "a mesh file assimp can read");
    meshes_only_ = true;
    Visit(scene->mRootNode, Eigen::Matrix4d::Identity(), false, 1);
    return std::move(layout_.body);
  }

 private:
  static std::string NodeField(const std::string& name) { return "node \"" + name + "\""; }

  void Visit(const aiNode* node, const Eigen::Matrix4d& parent, bool in_thruster, int depth) {
    if (depth > internal::kMaxSceneDepth) {  // formats without a pre-check (FBX, ...)
      throw InputError(
          path_, NodeField(node->mName.C_Str()),
          "a node hierarchy at most " + std::to_string(internal::kMaxSceneDepth) + " levels deep",
          "deeper nesting");
    }
    ++node_count_;
    const Eigen::Matrix4d world = parent * ToEigen(node->mTransformation);
    const std::string name = node->mName.C_Str();
    const bool is_thruster =
        !meshes_only_ && !in_thruster && std::string_view(name).starts_with(options_.prefix);
    if (is_thruster) AddThruster(node, name, world);
    if (!is_thruster && !in_thruster) AddMeshes(node, world);
    for (unsigned i = 0; i < node->mNumChildren; ++i) {
      Visit(node->mChildren[i], world, in_thruster || is_thruster, depth + 1);
    }
  }

  void AddMeshes(const aiNode* node, const Eigen::Matrix4d& world) {
    BodyMesh& body = layout_.body;
    for (unsigned k = 0; k < node->mNumMeshes; ++k) {
      const aiMesh* mesh = scene_->mMeshes[node->mMeshes[k]];
      const Eigen::Index first = body.vertices_m.rows();
      body.vertices_m.conservativeResize(first + mesh->mNumVertices, Eigen::NoChange);
      for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
        const aiVector3D& p = mesh->mVertices[v];
        const Eigen::Vector4d at = world * Eigen::Vector4d(p.x, p.y, p.z, 1.0);
        const Eigen::Vector3d vertex = options_.scale * at.head<3>();
        // Body vertices are checked like thruster positions: finite, within the input limits.
        if (!vertex.allFinite() || vertex.cwiseAbs().maxCoeff() > kMaxCoordinate_m) {
          throw InputError(path_,
                           NodeField(node->mName.C_Str()) + " mesh " + std::to_string(k) +
                               " vertex " + std::to_string(v),
                           "a finite position within " + internal::describe(kMaxCoordinate_m) +
                               " m of the origin",
                           "(" + internal::describe(vertex.x()) + ", " +
                               internal::describe(vertex.y()) + ", " +
                               internal::describe(vertex.z()) + ")");
        }
        body.vertices_m.row(first + v) = vertex.transpose();
      }
      Eigen::Index row = body.triangles.rows();
      body.triangles.conservativeResize(row + mesh->mNumFaces, Eigen::NoChange);
      for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
        const aiFace& face = mesh->mFaces[f];
        if (face.mNumIndices != 3) continue;  // points and lines are not body surface
        for (int c = 0; c < 3; ++c) {
          body.triangles(row, c) = static_cast<int>(first + face.mIndices[c]);
        }
        ++row;
      }
      body.triangles.conservativeResize(row, Eigen::NoChange);
    }
  }

  // Snaps each component to the grid (relative to `unit`), warning when a value moves by more
  // than single-precision noise of a vector of size `noise_scale`.
  Eigen::Vector3d SnapVector(const Eigen::Vector3d& raw, double grid, double noise_scale,
                             const std::string& what, const char* unit) {
    if (grid == 0.0) return raw;
    Eigen::Vector3d snapped;
    for (int k = 0; k < 3; ++k) {
      snapped[k] = Snap(raw[k], grid);
      const double change = std::abs(snapped[k] - raw[k]);
      if (change > kFloatNoise * noise_scale) {
        layout_.warnings.push_back(
            what + " " + "xyz"[k] + " = " + internal::describe(raw[k]) + " snapped to " +
            internal::describe(snapped[k]) + " (moved " + internal::describe(change) + unit +
            ", more than single-precision noise; SceneOptions::snap_grid_m 0 keeps it)");
      }
    }
    return snapped;
  }

  void AddThruster(const aiNode* node, const std::string& name, const Eigen::Matrix4d& world) {
    const std::string field = NodeField(name);
    const Eigen::Matrix3d linear = world.topLeftCorner<3, 3>();
    if (!linear.allFinite() || !world.col(3).allFinite()) {
      throw InputError(path_, field, "a finite transform", "non-finite values");
    }
    if (linear.determinant() == 0.0) {
      throw InputError(path_, field, "an invertible world transform", "a singular one (scale 0?)");
    }
    const Eigen::Vector3d raw_position = options_.scale * world.block<3, 1>(0, 3);
    const Eigen::Vector3d raw_axis = linear * options_.axis;
    const double largest = raw_axis.cwiseAbs().maxCoeff();
    if (!(largest > 0.0)) {
      throw InputError(path_, field, "a non-zero thrust axis", "a zero one");
    }

    if (raw_position.cwiseAbs().maxCoeff() > kMaxCoordinate_m) {
      throw InputError(
          path_, field, "a position within 1e6 m of the origin (after SceneOptions::mesh_scale)",
          "a component of " + std::to_string(raw_position.cwiseAbs().maxCoeff()) + " m");
    }
    if (layout_.thrusters.size() >= static_cast<std::size_t>(kMaxThrusters)) {
      throw InputError(path_, field, "at most " + std::to_string(kMaxThrusters) + " thruster nodes",
                       "more");
    }
    Thruster thruster;
    thruster.r_TB_B_m = SnapVector(raw_position, options_.grid, raw_position.cwiseAbs().maxCoeff(),
                                   field + " position", " m");
    const Eigen::Vector3d axis =
        SnapVector(raw_axis / largest, options_.grid, 1.0, field + " direction", "");
    if (axis.isZero(0.0)) throw InputError(path_, field, "a non-zero thrust axis", "a zero one");
    thruster.u_T_B = unit_direction(axis);

    internal::NodeExtras extras = ReadMetadata(node, field, thruster);
    thruster.id = extras.id ? *extras.id : DefaultId(name);
    internal::check_id(thruster.id, path_,
                       field + (extras.id ? " extras.id" : " (the id its name gives)"));
    memberships_.push_back(std::move(extras.groups));
    layout_.thrusters.push_back(std::move(thruster));
    node_names_.push_back(name);
  }

  std::string DefaultId(const std::string& name) const {
    std::string rest = name.substr(options_.prefix.size());
    const auto start = rest.find_first_not_of("_-. ");
    rest = start == std::string::npos ? "" : rest.substr(start);
    return rest.empty() ? std::to_string(layout_.thrusters.size() + 1) : rest;
  }

  // The node's metadata as JSON: assimp gives a glTF array as nested metadata whose entries all
  // carry the array's name, an object as nested metadata with its own keys.
  static nlohmann::json ToJson(const aiMetadata& meta, const std::string& name, int depth) {
    bool is_array = !name.empty() && meta.mNumProperties > 0;
    for (unsigned i = 0; i < meta.mNumProperties && is_array; ++i) {
      is_array = name == meta.mKeys[i].C_Str();
    }
    nlohmann::json out = is_array ? nlohmann::json::array() : nlohmann::json::object();
    for (unsigned i = 0; i < meta.mNumProperties; ++i) {
      const aiMetadataEntry& entry = meta.mValues[i];
      const std::string key = meta.mKeys[i].C_Str();
      nlohmann::json value;
      if (entry.mType == AI_AISTRING) {
        value = static_cast<const aiString*>(entry.mData)->C_Str();
      } else if (entry.mType == AI_BOOL) {
        value = *static_cast<const bool*>(entry.mData);
      } else if (entry.mType == AI_AIMETADATA) {
        // The glTF guard bounds the JSON's nesting; other formats do not nest metadata this deep.
        if (depth < kMaxJsonDepth)
          value = ToJson(*static_cast<const aiMetadata*>(entry.mData), key, depth + 1);
      } else if (const std::optional<double> number = Number(entry)) {
        value = *number;
      }  // other types (vectors) stay null: "expected a number, found null"
      if (is_array)
        out.push_back(std::move(value));
      else
        out[key] = std::move(value);
    }
    return out;
  }

  internal::NodeExtras ReadMetadata(const aiNode* node, const std::string& field,
                                    Thruster& thruster) {
    const nlohmann::json extras = node->mMetaData == nullptr
                                      ? nlohmann::json::object()
                                      : ToJson(*node->mMetaData, std::string(), 0);
    return internal::read_node_extras(extras, path_, field, strict_metadata_, defaults_, thruster,
                                      layout_.warnings);
  }

  static std::optional<double> Number(const aiMetadataEntry& entry) {
    switch (entry.mType) {
      case AI_DOUBLE:
        return *static_cast<const double*>(entry.mData);
      case AI_FLOAT:
        return *static_cast<const float*>(entry.mData);
      case AI_INT32:
        return *static_cast<const int32_t*>(entry.mData);
      case AI_UINT64:
        return static_cast<double>(*static_cast<const uint64_t*>(entry.mData));
      default:
        return std::nullopt;
    }
  }

  std::string path_;
  Resolved options_;
  ThrusterDefaults defaults_;
  const aiScene* scene_ = nullptr;
  bool strict_metadata_ = false;
  bool meshes_only_ = false;
  int node_count_ = 0;
  Layout layout_;
  std::vector<std::string> node_names_;
  std::vector<std::vector<internal::ExtrasGroup>> memberships_;  // per thruster
};

}  // namespace

}  // namespace thrustspace::geom

extern "C" void thrustspace_read_scene(const std::string& path,
                                       const thrustspace::geom::SceneOptions& options,
                                       const thrustspace::geom::ThrusterDefaults& defaults,
                                       bool meshes_only, thrustspace::geom::Layout& out,
                                       std::exception_ptr& failure) {
  using namespace thrustspace::geom;
  try {
    SceneReader reader(path, Resolve(options, path), defaults);
    if (meshes_only) {
      out.body = reader.ReadMeshesOnly();
    } else {
      out = reader.Read();
    }
  } catch (...) {
    failure = std::current_exception();
  }
}
