#include "geom/json_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <vector>

#include "geom/input_error.h"
#include "geom/layout.h"

namespace thrustspace::geom {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// --- a linear, bounded DOM builder ---------------------------------------------------------

// nlohmann's SAX interface, building the value as json_sax_dom_parser does (each value written
// where the enclosing container expects it), with the checks of JsonParseLimits on the way.
class BoundedDomBuilder {
 public:
  BoundedDomBuilder(std::string source, const JsonParseLimits& limits)
      : source_(std::move(source)), limits_(limits) {}

  json Take() { return std::move(root_); }

  bool null() { return Value(nullptr); }
  bool boolean(bool value) { return Value(value); }
  bool number_integer(json::number_integer_t value) { return Value(value); }
  bool number_unsigned(json::number_unsigned_t value) { return Value(value); }
  bool number_float(json::number_float_t value, const std::string&) { return Value(value); }
  bool string(json::string_t& value) { return Value(std::move(value)); }
  bool binary(json::binary_t& value) { return Value(json::binary(std::move(value))); }

  bool start_object(std::size_t) { return Open(json::object(), false); }
  bool start_array(std::size_t) { return Open(json::array(), true); }
  bool end_object() { return Close(); }
  bool end_array() { return Close(); }

  bool key(json::string_t& key) {
    Frame& frame = frames_.back();
    frame.key = key;
    if (limits_.unique_keys && frame.value->contains(key)) {
      throw InputError(source_, Path(), "each key once in an object",
                       "\"" + frame.key + "\" a second time");
    }
    slot_ = &(*frame.value)[key];
    return true;
  }

  template <class Exception>
  bool parse_error(std::size_t, const std::string&, const Exception& error) {
    throw error;
  }

 private:
  struct Frame {
    json* value;
    bool is_array;
    std::size_t index;  // entries so far (arrays)
    std::string key;    // the current key (objects)
  };

  // Where the next value goes: the root, the end of the open array, or the key just read.
  json* Place(json&& value) {
    if (frames_.empty()) {
      root_ = std::move(value);
      return &root_;
    }
    Frame& frame = frames_.back();
    if (frame.is_array) {
      if (++frame.index > limits_.max_array_entries) {
        throw InputError(source_, Path(),
                         "an array of at most " + std::to_string(limits_.max_array_entries) +
                             " entries (a layout has at most that many thrusters)",
                         "more");
      }
      frame.value->push_back(std::move(value));
      return &frame.value->back();
    }
    *slot_ = std::move(value);
    return slot_;
  }

  bool Value(json&& value) {
    Place(std::move(value));
    return true;
  }

  // Deep nesting is refused while parsing: no input needs more than a few levels, and every later
  // walk of the value (destruction, dump) is then bounded.
  bool Open(json&& empty, bool is_array) {
    json* placed = Place(std::move(empty));
    if (static_cast<int>(frames_.size()) >= kMaxJsonDepth) {
      throw InputError(
          source_, Path(),
          limits_.what + " nested at most " + std::to_string(kMaxJsonDepth) + " levels deep",
          "deeper nesting");
    }
    frames_.push_back(Frame{placed, is_array, 0, {}});
    return true;
  }

  bool Close() {
    frames_.pop_back();
    return true;
  }

  std::string Path() const {
    std::string path;
    for (const Frame& frame : frames_) {
      if (frame.is_array) {
        path += "[" + std::to_string(frame.index == 0 ? 0 : frame.index - 1) + "]";
      } else {
        if (!path.empty()) path += ".";
        path += frame.key;
      }
    }
    return path;
  }

  std::string source_;
  const JsonParseLimits& limits_;
  json root_;
  json* slot_ = nullptr;
  std::vector<Frame> frames_;
};

}  // namespace

// Never recursive: containers are described by their size, strings cut before they are dumped.
std::string describe_json(const json& value) {
  if (value.is_array()) {
    return value.empty() ? "[] (array)"
                         : "an array of " + std::to_string(value.size()) + " entries";
  }
  if (value.is_object()) {
    return value.empty() ? "{} (object)" : "an object of " + std::to_string(value.size()) + " keys";
  }
  std::string text;
  if (value.is_string()) {
    const std::string& s = value.get_ref<const std::string&>();
    text = json(s.size() > 60 ? s.substr(0, 57) : s)
               .dump(-1, ' ', false, json::error_handler_t::replace);
    if (s.size() > 60) text += "...";
  } else {
    text = value.dump();
  }
  if (text.size() > 64) text = text.substr(0, 61) + "...";
  const char* kind = value.type_name();
  if (value.is_number()) kind = "number";
  return text + " (" + kind + ")";
}

std::string read_text_file(const std::string& path) {
  std::error_code error;
  if (fs::is_directory(path, error)) throw InputError(path, "", "a file", "a folder");
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    throw InputError(path, "", "a readable file",
                     fs::exists(path, error) ? "a file that cannot be opened" : "no such file");
  }
  // Read in pieces up to the bound, so that /dev/zero or a huge file is refused, not swallowed.
  std::string text;
  char buffer[1 << 16];
  while (file.read(buffer, sizeof buffer) || file.gcount() > 0) {
    text.append(buffer, static_cast<std::size_t>(file.gcount()));
    if (text.size() > kMaxInputFileBytes) {
      throw InputError(
          path, "", "an input file of at most " + std::to_string(kMaxInputFileBytes >> 20) + " MiB",
          "a larger file");
    }
  }
  if (file.bad()) throw InputError(path, "", "a readable file", "a read error");
  return text;
}

std::string lowercase_extension(const std::string& path) {
  std::string extension = fs::path(path).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension;
}

json parse_json_limited(const char* first, const char* last, const std::string& source,
                        const JsonParseLimits& limits) {
  BoundedDomBuilder builder(source, limits);
  json::sax_parse(first, last, &builder);
  return builder.Take();
}

json parse_json(const std::string& text, const std::string& source) {
  JsonParseLimits limits;
  // Arrays longer than any input needs (a layout holds at most kMaxThrusters thrusters) are
  // refused while parsing, before a huge file is turned into a huge DOM.
  limits.max_array_entries = kMaxThrusters;
  try {
    return parse_json_limited(text.data(), text.data() + text.size(), source, limits);
  } catch (const json::exception& error) {
    // e.g. "parse error at line 3, column 5: syntax error while parsing value - ..."
    std::string what = error.what();
    const auto bracket = what.find("] ");
    if (bracket != std::string::npos) what = what.substr(bracket + 2);
    throw InputError(source, "", "well-formed JSON (numbers finite, no NaN or Infinity)", what);
  }
}

void JsonReader::Fail(const std::string& path, const std::string& expected,
                      const std::string& found) const {
  throw InputError(source_, path, expected, found);
}

void JsonReader::Object(const json& value, const std::string& path,
                        std::initializer_list<const char*> allowed) const {
  Object(value, path, std::vector<std::string>(allowed.begin(), allowed.end()));
}

void JsonReader::Object(const json& value, const std::string& path,
                        const std::vector<std::string>& allowed) const {
  if (!value.is_object()) Fail(path, "an object", describe_json(value));
  for (const auto& [key, unused] : value.items()) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (const std::string& name : allowed) list += (list.empty() ? "" : ", ") + name;
      Fail(Join(path, key), "one of the keys " + list, "unknown key \"" + key + "\"");
    }
  }
}

void JsonReader::Format(const json& root, const char* format) const {
  const std::string expected = std::string("\"") + format + "\"";
  if (!root.is_object()) Fail("", "an object", describe_json(root));
  if (!root.contains("format")) Fail("format", expected, "nothing");
  if (String(root.at("format"), "format") != format) {
    Fail("format", expected, describe_json(root.at("format")));
  }
}

double JsonReader::Number(const json& value, const std::string& path) const {
  if (!value.is_number()) Fail(path, "a number", describe_json(value));
  const double number = value.get<double>();
  if (!std::isfinite(number)) Fail(path, "a finite number", describe_json(value));
  return number;
}

std::optional<double> JsonReader::OptionalNumber(const json& object, const std::string& path,
                                                 const char* key) const {
  if (!object.contains(key)) return std::nullopt;
  return Number(object.at(key), Join(path, key));
}

int JsonReader::Integer(const json& value, const std::string& path) const {
  if (!value.is_number_integer()) Fail(path, "an integer", describe_json(value));
  const auto number = value.get<long long>();
  if (number < -1000000000LL || number > 1000000000LL) {
    Fail(path, "an integer of reasonable size", describe_json(value));
  }
  return static_cast<int>(number);
}

bool JsonReader::Boolean(const json& value, const std::string& path) const {
  if (!value.is_boolean()) Fail(path, "true or false", describe_json(value));
  return value.get<bool>();
}

std::string JsonReader::String(const json& value, const std::string& path) const {
  if (!value.is_string()) Fail(path, "a string", describe_json(value));
  return value.get<std::string>();
}

std::vector<std::string> JsonReader::Strings(const json& value, const std::string& path,
                                             const std::string& what) const {
  if (!value.is_array()) Fail(path, "an array of " + what, describe_json(value));
  std::vector<std::string> out;
  for (std::size_t k = 0; k < value.size(); ++k) {
    out.push_back(String(value[k], path + "[" + std::to_string(k) + "]"));
  }
  return out;
}

Eigen::Vector3d JsonReader::Vector3(const json& value, const std::string& path) const {
  if (!value.is_array() || value.size() != 3) {
    Fail(path, "an array of 3 numbers", describe_json(value));
  }
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) v[k] = Number(value[k], path + "[" + std::to_string(k) + "]");
  return v;
}

Eigen::Vector3d JsonReader::Direction(const json& value, const std::string& path) const {
  const Eigen::Vector3d v = Vector3(value, path);
  if (v.isZero(0.0)) Fail(path, "a direction of non-zero length", describe_json(value));
  if (v.cwiseAbs().maxCoeff() < std::numeric_limits<double>::min()) {
    Fail(path, "a direction with a component of normal size (all of these are denormal)",
         describe_json(value));
  }
  return unit_direction(v);
}

}  // namespace thrustspace::geom
