#include "geom/input_error.h"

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

}  // namespace thrustspace::geom
