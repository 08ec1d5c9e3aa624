#pragma once

#include <Eigen/Core>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "geom/input_error.h"
#include "geom/json_reader.h"

namespace thrustspace::geom {

// One field list per struct, for reading, writing and range-checking it (as Drake's Serialize).
// A struct's list is a function template over the archive,
//
//   template <class Archive> void Fields(Archive& a, Verdict& v) {
//     a("band_deg", v.band_deg, Range::Above(0.0, "a band > 0 [deg]"));
//     a("hold_s", v.hold_s, Range::AtLeast(0.0, "a time >= 0 [s]"));
//     a.Group("limits", [&](auto& g) { g("rate_radps", v.rate_radps); });
//   }
//
// and four archives walk it: JsonFieldReader (JSON -> struct: only the keys present, unknown keys
// rejected), JsonFieldWriter (struct -> JSON: every field, unset optionals left out),
// JsonFieldChecker (each field's Range, componentwise for vectors) and the key lister the reader
// uses. Checks that relate two fields (u_off < u_on) stay in the struct's check function.

// The values a number field accepts: [lo, hi] with either end open; `expected` is the message's
// "expected ..." text.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  std::string expected;

  bool Contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  static Range Above(double lo, std::string expected) {
    return {lo, std::numeric_limits<double>::infinity(), true, false, std::move(expected)};
  }
  static Range AtLeast(double lo, std::string expected) {
    return {lo, std::numeric_limits<double>::infinity(), false, false, std::move(expected)};
  }
  static Range AtMost(double hi, std::string expected) {
    return {-std::numeric_limits<double>::infinity(), hi, false, false, std::move(expected)};
  }
  static Range Closed(double lo, double hi, std::string expected) {
    return {lo, hi, false, false, std::move(expected)};
  }
  // (lo, hi]
  static Range AboveUpTo(double lo, double hi, std::string expected) {
    return {lo, hi, true, false, std::move(expected)};
  }
  // (lo, hi)
  static Range Open(double lo, double hi, std::string expected) {
    return {lo, hi, true, true, std::move(expected)};
  }
  // [lo, hi)
  static Range AtLeastBelow(double lo, double hi, std::string expected) {
    return {lo, hi, false, true, std::move(expected)};
  }
};

// The names of an enum field's values, in the order the message lists them.
template <class E>
using ChoiceNames = std::initializer_list<std::pair<const char*, E>>;

namespace internal {

template <class E>
std::string ChoiceList(ChoiceNames<E> names, const char* note) {
  std::string list;
  std::size_t i = 0;
  for (const auto& [name, value] : names) {
    list += std::string(i == 0 ? "" : (i + 1 == names.size() ? " or " : ", ")) + "\"" + name + "\"";
    ++i;
  }
  if (note != nullptr && *note != '\0') list += std::string(" ") + note;
  return list;
}

inline std::string OneOfList(const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& name : names) list += (list.empty() ? "" : ", ") + name;
  return "one of " + list;
}

}  // namespace internal

// Collects the keys of one level (a Group's own fields are not entered).
class JsonKeyLister {
 public:
  std::vector<std::string> keys;

  template <class T, class... Rest>
  void operator()(const char* key, T&, const Rest&...) {
    keys.emplace_back(key);
  }
  template <class E>
  void Choice(const char* key, E&, ChoiceNames<E>, const char* = nullptr) {
    keys.emplace_back(key);
  }
  template <class F>
  void Group(const char* key, F&&) {
    keys.emplace_back(key);
  }
};

// Reads the keys present in `object` at `path`; a key the list does not name is an error
// ("expected one of the keys ...") raised before any value is read.
class JsonFieldReader {
 public:
  JsonFieldReader(const JsonReader& in, const nlohmann::json& object, std::string path)
      : in_(in), object_(object), path_(std::move(path)) {}

  // Checks the object's keys against `fields`' list, then reads them.
  template <class F>
  void Read(F&& fields, std::initializer_list<const char*> extra_keys = {}) {
    JsonKeyLister lister;
    fields(lister);
    for (const char* key : extra_keys) lister.keys.emplace_back(key);
    in_.Object(object_, path_, lister.keys);
    fields(*this);
  }

  void operator()(const char* key, double& v, const Range& = {}) {
    if (const nlohmann::json* j = Find(key)) v = in_.Number(*j, Path(key));
  }
  void operator()(const char* key, std::optional<double>& v, const Range& = {}) {
    if (const nlohmann::json* j = Find(key)) v = in_.Number(*j, Path(key));
  }
  void operator()(const char* key, int& v, const Range& = {}) {
    if (const nlohmann::json* j = Find(key)) v = in_.Integer(*j, Path(key));
  }
  void operator()(const char* key, Eigen::Vector3d& v, const Range& = {}) {
    if (const nlohmann::json* j = Find(key)) v = in_.Vector3(*j, Path(key));
  }
  void operator()(const char* key, std::vector<double>& v, const Range& = {}) {
    const nlohmann::json* j = Find(key);
    if (j == nullptr) return;
    if (!j->is_array()) in_.Fail(Path(key), "an array of numbers", describe_json(*j));
    v.clear();
    for (std::size_t k = 0; k < j->size(); ++k) {
      v.push_back(in_.Number((*j)[k], Path(key) + "[" + std::to_string(k) + "]"));
    }
  }
  void operator()(const char* key, bool& v) {
    if (const nlohmann::json* j = Find(key)) v = in_.Boolean(*j, Path(key));
  }
  void operator()(const char* key, std::string& v) {
    if (const nlohmann::json* j = Find(key)) v = in_.String(*j, Path(key));
  }
  // A string that must be one of `names`.
  void operator()(const char* key, std::string& v, const std::vector<std::string>& names) {
    const nlohmann::json* j = Find(key);
    if (j == nullptr) return;
    v = in_.String(*j, Path(key));
    for (const std::string& name : names) {
      if (name == v) return;
    }
    in_.Fail(Path(key), internal::OneOfList(names), describe_json(*j));
  }
  // An array of strings; `what` names its entries in messages ("thruster ids").
  void operator()(const char* key, std::vector<std::string>& v, const char* what) {
    if (const nlohmann::json* j = Find(key)) v = in_.Strings(*j, Path(key), what);
  }
  template <class E>
  void Choice(const char* key, E& v, ChoiceNames<E> names, const char* note = nullptr) {
    const nlohmann::json* j = Find(key);
    if (j == nullptr) return;
    const std::string text = in_.String(*j, Path(key));
    for (const auto& [name, value] : names) {
      if (text == name) {
        v = value;
        return;
      }
    }
    in_.Fail(Path(key), internal::ChoiceList(names, note), "\"" + text + "\"");
  }
  template <class F>
  void Group(const char* key, F&& fields) {
    const nlohmann::json* j = Find(key);
    if (j == nullptr) return;
    JsonFieldReader nested(in_, *j, Path(key));
    nested.Read(fields);
  }

 private:
  const nlohmann::json* Find(const char* key) const {
    const auto it = object_.find(key);
    return it == object_.end() ? nullptr : &*it;
  }
  std::string Path(const char* key) const { return JsonReader::Join(path_, key); }

  const JsonReader& in_;
  const nlohmann::json& object_;
  std::string path_;
};

// Writes every field (unset optionals left out) into `out`, an object.
class JsonFieldWriter {
 public:
  nlohmann::json out = nlohmann::json::object();

  void operator()(const char* key, const double& v, const Range& = {}) { out[key] = v; }
  void operator()(const char* key, const std::optional<double>& v, const Range& = {}) {
    if (v) out[key] = *v;
  }
  void operator()(const char* key, const int& v, const Range& = {}) { out[key] = v; }
  void operator()(const char* key, const Eigen::Vector3d& v, const Range& = {}) {
    out[key] = {v[0], v[1], v[2]};
  }
  void operator()(const char* key, const std::vector<double>& v, const Range& = {}) {
    out[key] = v;
  }
  void operator()(const char* key, const bool& v) { out[key] = v; }
  void operator()(const char* key, const std::string& v) { out[key] = v; }
  void operator()(const char* key, const std::string& v, const std::vector<std::string>&) {
    out[key] = v;
  }
  void operator()(const char* key, const std::vector<std::string>& v, const char*) { out[key] = v; }
  template <class E>
  void Choice(const char* key, const E& v, ChoiceNames<E> names, const char* = nullptr) {
    for (const auto& [name, value] : names) {
      if (value == v) out[key] = name;
    }
  }
  template <class F>
  void Group(const char* key, F&& fields) {
    JsonFieldWriter nested;
    fields(nested);
    out[key] = std::move(nested.out);
  }
};

// Checks each field against its Range (and a named string against its names); throws
// InputError naming `source` and the field path ("gains.kd[0]").
class JsonFieldChecker {
 public:
  explicit JsonFieldChecker(std::string source, std::string path = "")
      : source_(std::move(source)), path_(std::move(path)) {}

  void operator()(const char* key, const double& v, const Range& r = {}) { Check(Path(key), v, r); }
  void operator()(const char* key, const std::optional<double>& v, const Range& r = {}) {
    if (v) Check(Path(key), *v, r);
  }
  void operator()(const char* key, const int& v, const Range& r = {}) { Check(Path(key), v, r); }
  void operator()(const char* key, const Eigen::Vector3d& v, const Range& r = {}) {
    for (int k = 0; k < 3; ++k) Check(Path(key) + "[" + std::to_string(k) + "]", v[k], r);
  }
  void operator()(const char* key, const std::vector<double>& v, const Range& r = {}) {
    for (std::size_t k = 0; k < v.size(); ++k) {
      Check(Path(key) + "[" + std::to_string(k) + "]", v[k], r);
    }
  }
  void operator()(const char*, const bool&) {}
  void operator()(const char*, const std::string&) {}
  void operator()(const char* key, const std::string& v, const std::vector<std::string>& names) {
    for (const std::string& name : names) {
      if (name == v) return;
    }
    throw InputError(source_, Path(key), internal::OneOfList(names), "\"" + v + "\"");
  }
  void operator()(const char*, const std::vector<std::string>&, const char*) {}
  template <class E>
  void Choice(const char*, const E&, ChoiceNames<E>, const char* = nullptr) {}
  template <class F>
  void Group(const char* key, F&& fields) {
    JsonFieldChecker nested(source_, Path(key));
    fields(nested);
  }

 private:
  void Check(const std::string& path, double v, const Range& r) const {
    if (!r.expected.empty()) require(r.Contains(v), source_, path, r.expected, v);
  }
  std::string Path(const char* key) const { return JsonReader::Join(path_, key); }

  std::string source_;
  std::string path_;
};

}  // namespace thrustspace::geom
