// The bounded, linear JSON parser (geom/json_reader.h) against nlohmann's own parser, and its
// refusals.
#include "geom/json_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "geom/input_error.h"

namespace thrustspace::geom {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

json RandomValue(std::mt19937& rng, int depth) {
  std::uniform_int_distribution<int> kind(0, depth > 5 ? 4 : 6), count(0, 5), small(-1000, 1000);
  switch (kind(rng)) {
    case 0:
      return nullptr;
    case 1:
      return small(rng) > 0;
    case 2:
      return small(rng);
    case 3:
      return small(rng) / 7.0;
    case 4:
      return "s" + std::to_string(small(rng));
    case 5: {
      json a = json::array();
      for (int k = count(rng); k > 0; --k) a.push_back(RandomValue(rng, depth + 1));
      return a;
    }
    default: {
      json o = json::object();
      for (int k = count(rng); k > 0; --k) o["k" + std::to_string(k)] = RandomValue(rng, depth + 1);
      return o;
    }
  }
}

json Parse(const std::string& text, const JsonParseLimits& limits = {}) {
  return parse_json_limited(text.data(), text.data() + text.size(), "t.json", limits);
}

TEST(JsonReader, SameValueAsNlohmannOnRandomDocuments) {
  std::mt19937 rng(17);
  for (int trial = 0; trial < 500; ++trial) {
    const json value = RandomValue(rng, 0);
    const std::string text = value.dump(trial % 2 ? 2 : -1);
    EXPECT_EQ(Parse(text), json::parse(text)) << text;
  }
  // Arrays of objects, the shape that nlohmann's callback parser made quadratic.
  json nodes = json::array();
  for (int k = 0; k < 20000; ++k)
    nodes.push_back({{"name", "n" + std::to_string(k)}, {"children", {k + 1}}});
  const std::string text = json{{"nodes", nodes}}.dump();
  EXPECT_EQ(Parse(text), json::parse(text));
}

TEST(JsonReader, RefusalsNameThePath) {
  EXPECT_THAT(
      [] { Parse(R"({"a": {"b": 1, "b": 2}})"); },
      ThrowsMessage<InputError>(HasSubstr("t.json: a.b: expected each key once in an object")));
  JsonParseLimits duplicates_allowed;
  duplicates_allowed.unique_keys = false;
  EXPECT_EQ(Parse(R"({"b": 1, "b": 2})", duplicates_allowed)["b"], 2);
  EXPECT_THAT([] { Parse(R"({"d": )" + std::string(100, '[') + std::string(100, ']') + "}"); },
              ThrowsMessage<InputError>(HasSubstr("d[0][0]")));
  EXPECT_THAT([] { Parse(std::string(100000, '[') + std::string(100000, ']')); },
              ThrowsMessage<InputError>(HasSubstr("JSON nested at most 64 levels deep")));
  JsonParseLimits short_arrays;
  short_arrays.max_array_entries = 3;
  EXPECT_EQ(Parse(R"({"x": [1, 2, 3]})", short_arrays)["x"].size(), 3u);
  EXPECT_THAT([&] { Parse(R"({"x": [1, 2, 3, 4]})", short_arrays); },
              ThrowsMessage<InputError>(HasSubstr("x[3]: expected an array of at most 3 entries")));
  EXPECT_THROW(Parse(R"({"x": )"), json::parse_error);
  EXPECT_THAT([] { parse_json("[1, 2", "u.json"); },
              ThrowsMessage<InputError>(HasSubstr("u.json: expected well-formed JSON")));
}

}  // namespace
}  // namespace thrustspace::geom
