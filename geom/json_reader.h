#pragma once

#include <Eigen/Core>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace thrustspace::geom {

// Shared by every JSON input of the toolkit (layouts, scenarios): parsing that rejects duplicate
// keys, and typed reads that throw InputError naming the file, the JSON path, what was expected
// and what was found ("layouts/x.json: thrusters[3].max_thrust_N: expected a number, found ...").

// The whole file as text; throws InputError naming the path when it cannot be read.
std::string read_text_file(const std::string& path);

// A path's extension in lower case, with its dot (".glb"), or "": what kind of file a loader
// takes it for (layouts, scenes and their guards alike).
std::string lowercase_extension(const std::string& path);

// Input files are read whole, so their size is bounded: a layout of kMaxThrusters thrusters is a
// few MB. Nesting is bounded too, so that no recursive walk of a value can overflow the stack.
inline constexpr std::size_t kMaxInputFileBytes = 32u << 20;  // 32 MiB
inline constexpr int kMaxJsonDepth = 64;

// Parses JSON text; throws InputError for malformed text or a key given twice in one object.
nlohmann::json parse_json(const std::string& text, const std::string& source);

// What parse_json_limited refuses while it parses (InputError naming `source` and the JSON path):
// nesting deeper than kMaxJsonDepth, arrays longer than `max_array_entries`, and (with
// `unique_keys`) a key given twice in one object. The DOM is built by a SAX handler in one linear
// pass (nlohmann's callback parser rescans the enclosing container at every object's end, which
// is quadratic in an array of objects: a glTF of 20,000 nodes took seconds, 100,000 minutes).
struct JsonParseLimits {
  std::size_t max_array_entries = static_cast<std::size_t>(-1);
  bool unique_keys = true;
  std::string what = "JSON";  // in the depth message: "glTF JSON nested at most 64 levels deep"
};
// Malformed text throws nlohmann::json::parse_error, for the caller to word.
nlohmann::json parse_json_limited(const char* first, const char* last, const std::string& source,
                                  const JsonParseLimits& limits);

// A value as a short text for messages: `"abc" (string)`, `1e400 (number)`.
std::string describe_json(const nlohmann::json& value);

class JsonReader {
 public:
  explicit JsonReader(std::string source) : source_(std::move(source)) {}

  const std::string& source() const { return source_; }

  [[noreturn]] void Fail(const std::string& path, const std::string& expected,
                         const std::string& found) const;

  // Checks that `value` is an object whose keys are all in `allowed`.
  void Object(const nlohmann::json& value, const std::string& path,
              std::initializer_list<const char*> allowed) const;
  void Object(const nlohmann::json& value, const std::string& path,
              const std::vector<std::string>& allowed) const;
  // Checks that `root` has "format": `format` (the first check of every file kind).
  void Format(const nlohmann::json& root, const char* format) const;
  // A finite number.
  double Number(const nlohmann::json& value, const std::string& path) const;
  std::optional<double> OptionalNumber(const nlohmann::json& object, const std::string& path,
                                       const char* key) const;
  // An integer within +-1e9.
  int Integer(const nlohmann::json& value, const std::string& path) const;
  bool Boolean(const nlohmann::json& value, const std::string& path) const;
  std::string String(const nlohmann::json& value, const std::string& path) const;
  // An array of strings; `what` names the entries in the message ("thruster ids").
  std::vector<std::string> Strings(const nlohmann::json& value, const std::string& path,
                                   const std::string& what) const;
  Eigen::Vector3d Vector3(const nlohmann::json& value, const std::string& path) const;
  // A non-zero vector, normalised.
  Eigen::Vector3d Direction(const nlohmann::json& value, const std::string& path) const;

  static std::string Join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

 private:
  std::string source_;
};

}  // namespace thrustspace::geom
