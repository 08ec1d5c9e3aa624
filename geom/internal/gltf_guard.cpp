#include "geom/internal/gltf_guard.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "geom/input_error.h"
#include "geom/json_reader.h"

namespace thrustspace::geom::internal {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

uint32_t Word(const std::string& bytes, std::size_t at) {
  uint32_t v = 0;
  std::memcpy(&v, bytes.data() + at, 4);  // glTF is little-endian, as is every target we build for
  return v;
}

// The number of bytes a data URI's base64 payload decodes to.
double DataUriBytes(const std::string& uri) {
  const std::size_t comma = uri.find(',');
  if (comma == std::string::npos) return 0.0;
  std::size_t n = uri.size() - comma - 1;
  std::size_t pad = 0;
  while (n > 0 && pad < 2 && uri[comma + n] == '=') ++pad, --n;
  return std::floor((uri.size() - comma - 1) * 3.0 / 4.0) - pad;
}

int ComponentBytes(int type) {
  switch (type) {
    case 5120:
    case 5121:
      return 1;
    case 5122:
    case 5123:
      return 2;
    case 5125:
    case 5126:
      return 4;
    default:
      return 4;
  }
}

int Components(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4" || type == "MAT2") return 4;
  if (type == "MAT3") return 9;
  if (type == "MAT4") return 16;
  return 16;
}

void CheckConfined(const std::string& path, const std::string& field, const std::string& uri);

void CheckJson(const json& g, const std::string& path, double bin_bytes) {
  const auto fail = [&](const std::string& field, const std::string& expected,
                        const std::string& found) {
    throw InputError(path, field, expected, found);
  };
  if (!g.is_object()) fail("", "a glTF JSON object", g.type_name());
  const fs::path folder = fs::path(path).parent_path();
  std::vector<double> buffer_bytes;
  if (g.contains("buffers") && g["buffers"].is_array()) {
    for (std::size_t k = 0; k < g["buffers"].size(); ++k) {
      const json& b = g["buffers"][k];
      const std::string field = "buffers[" + std::to_string(k) + "].byteLength";
      if (!b.is_object() || !b.contains("byteLength") || !b["byteLength"].is_number() ||
          b["byteLength"].get<double>() < 0.0) {
        fail(
            field, "a byte length >= 0",
            b.is_object() && b.contains("byteLength") ? describe_json(b["byteLength"]) : "nothing");
      }
      const double length = b["byteLength"].get<double>();
      double available = bin_bytes;
      std::string where = "the binary chunk";
      if (b.contains("uri") && b["uri"].is_string()) {
        const std::string uri = b["uri"].get<std::string>();
        if (uri.rfind("data:", 0) == 0) {
          available = DataUriBytes(uri);
          where = "its data URI";
        } else {
          CheckConfined(path, "buffers[" + std::to_string(k) + "].uri", uri);
          std::error_code error;
          const auto size = fs::file_size(folder / uri, error);
          available = error ? -1.0 : static_cast<double>(size);
          where = "the file " + uri;
        }
      }
      if (available >= 0.0 && (length > available || length > kMaxGltfBytes)) {
        char found[96];
        std::snprintf(found, sizeof found, "%.0f bytes declared, %.0f available", length,
                      available);
        fail(field, "at most the bytes behind the buffer (" + where + ")", found);
      }
      buffer_bytes.push_back(length);
    }
  }
  if (g.contains("images") && g["images"].is_array()) {
    for (std::size_t k = 0; k < g["images"].size(); ++k) {
      const json& image = g["images"][k];
      if (image.is_object() && image.contains("uri") && image["uri"].is_string()) {
        const std::string uri = image["uri"].get<std::string>();
        if (uri.rfind("data:", 0) != 0)
          CheckConfined(path, "images[" + std::to_string(k) + "].uri", uri);
      }
    }
  }
  std::vector<double> view_bytes;
  if (g.contains("bufferViews") && g["bufferViews"].is_array()) {
    for (std::size_t k = 0; k < g["bufferViews"].size(); ++k) {
      const json& v = g["bufferViews"][k];
      const std::string field = "bufferViews[" + std::to_string(k) + "]";
      double length = 0.0, offset = 0.0;
      int buffer = -1;
      if (v.is_object()) {
        if (v.contains("byteLength") && v["byteLength"].is_number())
          length = v["byteLength"].get<double>();
        if (v.contains("byteOffset") && v["byteOffset"].is_number())
          offset = v["byteOffset"].get<double>();
        if (v.contains("buffer") && v["buffer"].is_number_integer())
          buffer = v["buffer"].get<int>();
      }
      if (buffer < 0 || buffer >= static_cast<int>(buffer_bytes.size()) || length < 0.0 ||
          offset < 0.0 || offset + length > buffer_bytes[buffer]) {
        fail(field, "a view inside an existing buffer", describe_json(v));
      }
      view_bytes.push_back(length);
    }
  }
  if (g.contains("accessors") && g["accessors"].is_array()) {
    for (std::size_t k = 0; k < g["accessors"].size(); ++k) {
      const json& a = g["accessors"][k];
      const std::string field = "accessors[" + std::to_string(k) + "].count";
      if (!a.is_object() || !a.contains("count") || !a["count"].is_number() ||
          a["count"].get<double>() < 0.0 || a["count"].get<double>() > 1e8) {
        fail(field, "a count in [0, 1e8]",
             a.is_object() && a.contains("count") ? describe_json(a["count"]) : "nothing");
      }
      const double count = a["count"].get<double>();
      const int component = a.contains("componentType") && a["componentType"].is_number_integer()
                                ? ComponentBytes(a["componentType"].get<int>())
                                : 4;
      const int components = a.contains("type") && a["type"].is_string()
                                 ? Components(a["type"].get<std::string>())
                                 : 16;
      if (a.contains("bufferView") && a["bufferView"].is_number_integer()) {
        const int view = a["bufferView"].get<int>();
        const double offset = a.contains("byteOffset") && a["byteOffset"].is_number()
                                  ? a["byteOffset"].get<double>()
                                  : 0.0;
        if (view < 0 || view >= static_cast<int>(view_bytes.size()) ||
            offset + count * component * components > view_bytes[view] + 1e-9) {
          fail(field, "elements that fit their buffer view",
               std::to_string(static_cast<long long>(count)));
        }
      } else if (count * component * components > kMaxGltfBytes) {
        fail(field, "an accessor of at most 1e9 bytes",
             std::to_string(static_cast<long long>(count)));
      }
    }
  }
}

// glTF JSON, parsed with its nesting bounded (assimp's own JSON reader recurses).
json ParseBounded(const std::string& path, const std::string& field, const char* first,
                  const char* last, const std::string& what) {
  JsonParseLimits limits;
  limits.unique_keys = false;  // as assimp reads it
  limits.what = "glTF JSON";
  try {
    return parse_json_limited(first, last, path, limits);
  } catch (const json::exception&) {
    throw InputError(path, field, what, "text that does not parse");
  }
}

// Nodes form a forest no deeper than kMaxSceneDepth (assimp and our own visit walk it recursively)
// and no node is a child twice (a cycle, or a node shared by two parents).
void CheckNodes(const json& g, const std::string& path) {
  if (!g.contains("nodes") || !g["nodes"].is_array()) return;
  const json& nodes = g["nodes"];
  const std::size_t n = nodes.size();
  if (n > kMaxSceneNodes) {
    throw InputError(path, "nodes", "at most " + std::to_string(kMaxSceneNodes) + " nodes",
                     std::to_string(n));
  }
  std::vector<int> parent(n, -1);
  for (std::size_t k = 0; k < n; ++k) {
    if (!nodes[k].is_object() || !nodes[k].contains("children")) continue;
    const json& children = nodes[k]["children"];
    if (!children.is_array()) continue;
    for (const json& c : children) {
      const std::string field = "nodes[" + std::to_string(k) + "].children";
      if (!c.is_number_integer() || c.get<long long>() < 0 ||
          c.get<long long>() >= static_cast<long long>(n)) {
        throw InputError(path, field, "indices of existing nodes", describe_json(c));
      }
      const std::size_t child = c.get<std::size_t>();
      if (parent[child] >= 0 || child == k) {
        throw InputError(path, field, "a tree: each node the child of at most one node, no cycle",
                         "node " + std::to_string(child) + " a second time");
      }
      parent[child] = static_cast<int>(k);
    }
  }
  // Depth by walking up from each node, memoised: O(n) in all.
  std::vector<int> depth(n, 0);
  std::vector<std::size_t> chain;
  for (std::size_t k = 0; k < n; ++k) {
    chain.clear();
    std::size_t at = k;
    while (depth[at] == 0 && parent[at] >= 0) {
      chain.push_back(at);
      at = static_cast<std::size_t>(parent[at]);
      if (chain.size() > n) {
        throw InputError(path, "nodes", "a tree without cycles",
                         "a cycle through node " + std::to_string(k));
      }
    }
    int d = depth[at] == 0 ? 1 : depth[at];
    depth[at] = d;
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) depth[*it] = ++d;
    if (d > kMaxSceneDepth) {
      throw InputError(
          path, "nodes[" + std::to_string(k) + "]",
          "a node hierarchy at most " + std::to_string(kMaxSceneDepth) + " levels deep",
          std::to_string(d) + " levels");
    }
  }
}

// An external resource must lie inside the scene's folder: no absolute path, no way out by "..",
// no link leading elsewhere.
void CheckConfined(const std::string& path, const std::string& field, const std::string& uri) {
  const fs::path folder =
      fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  std::error_code error;
  const fs::path root = fs::weakly_canonical(fs::absolute(folder, error), error);
  const fs::path target = fs::weakly_canonical(fs::absolute(folder / uri, error), error);
  const auto [end, at] = std::mismatch(root.begin(), root.end(), target.begin(), target.end());
  if (fs::path(uri).is_absolute() || uri.find(':') != std::string::npos || end != root.end() ||
      error) {
    throw InputError(path, field, "a file inside the scene's folder",
                     "\"" + uri.substr(0, 80) + "\"");
  }
}

}  // namespace

void check_scene_structure(const std::string& path) {
  const std::string extension = lowercase_extension(path);
  if (extension != ".dae" && extension != ".xml") return;
  std::ifstream in(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // COLLADA nests <node> elements; count open minus closed ones as the text goes.
  int depth = 0, deepest = 0;
  for (std::size_t at = text.find('<'); at != std::string::npos; at = text.find('<', at + 1)) {
    const bool closing = text.compare(at, 6, "</node") == 0;
    const bool opening = text.compare(at, 5, "<node") == 0 && at + 5 < text.size() &&
                         (text[at + 5] == ' ' || text[at + 5] == '>' || text[at + 5] == '\t' ||
                          text[at + 5] == '\n' || text[at + 5] == '\r' || text[at + 5] == '/');
    if (closing) {
      --depth;
    } else if (opening) {
      const std::size_t end = text.find('>', at);
      if (end == std::string::npos) break;
      if (text[end - 1] != '/') deepest = std::max(deepest, ++depth);
    }
    if (deepest > kMaxSceneDepth) {
      throw InputError(
          path, "node",
          "a node hierarchy at most " + std::to_string(kMaxSceneDepth) + " levels deep",
          "deeper nesting");
    }
  }
}

void check_gltf_resources(const std::string& path) {
  std::error_code error;
  const auto size = fs::file_size(path, error);
  if (error) return;  // assimp reports the missing file
  if (static_cast<double>(size) > kMaxGltfBytes) {
    throw InputError(path, "", "a scene file of at most 1e9 bytes",
                     std::to_string(size) + " bytes");
  }
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const bool binary = bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0;
  const std::string extension = lowercase_extension(path);
  if (!binary && extension != ".gltf") return;
  json g;
  double bin_bytes = 0.0;
  if (binary) {
    if (bytes.size() < 20)
      throw InputError(path, "", "a binary glTF of at least 20 bytes",
                       std::to_string(bytes.size()) + " bytes");
    if (Word(bytes, 4) != 2)
      throw InputError(path, "header.version", "2", std::to_string(Word(bytes, 4)));
    if (Word(bytes, 8) != bytes.size()) {
      throw InputError(path, "header.length",
                       "the file size (" + std::to_string(bytes.size()) + " bytes)",
                       std::to_string(Word(bytes, 8)));
    }
    const uint32_t json_length = Word(bytes, 12);
    if (bytes.compare(16, 4, "JSON") != 0 || json_length > bytes.size() - 20) {
      throw InputError(path, "chunk[0]", "a JSON chunk inside the file",
                       std::to_string(json_length) + " bytes declared");
    }
    const std::size_t next = 20 + static_cast<std::size_t>(json_length);
    if (bytes.size() >= next + 8) {
      const uint32_t bin_length = Word(bytes, next);
      if (bin_length > bytes.size() - next - 8) {
        throw InputError(path, "chunk[1]", "a binary chunk inside the file",
                         std::to_string(bin_length) + " bytes declared");
      }
      bin_bytes = bin_length;
    }
    g = ParseBounded(path, "chunk[0]", bytes.data() + 20, bytes.data() + next,
                     "a well-formed JSON chunk");
  } else {
    g = ParseBounded(path, "", bytes.data(), bytes.data() + bytes.size(), "well-formed glTF JSON");
  }
  CheckJson(g, path, bin_bytes);
  CheckNodes(g, path);
}

}  // namespace thrustspace::geom::internal
