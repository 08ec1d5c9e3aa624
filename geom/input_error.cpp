#include "geom/input_error.h"

#include <cstdio>
#include <utility>

namespace thrustspace::geom {
namespace {

std::string Message(const std::string& source, const std::string& field,
                    const std::string& expected, const std::string& found) {
  std::string message = source;
  if (!field.empty()) message += ": " + field;
  message += ": expected " + expected + ", found " + found;
  return message;
}

}  // namespace

InputError::InputError(std::string source, std::string field, std::string expected,
                       std::string found)
    : std::runtime_error(Message(source, field, expected, found)),
      source_(std::move(source)),
      field_(std::move(field)),
      expected_(std::move(expected)),
      found_(std::move(found)) {}

std::string format_number(double value, int significant) {
  char text[48];
  std::snprintf(text, sizeof text, "%.*g", significant, value);
  return text;
}

void require(bool ok, const std::string& source, const std::string& field,
             const std::string& expected, double found) {
  if (!ok) throw InputError(source, field, expected, format_number(found));
}

}  // namespace thrustspace::geom
