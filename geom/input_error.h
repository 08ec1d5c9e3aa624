#pragma once

#include <stdexcept>
#include <string>

namespace thrustspace::geom {

// Bad input: a file, a field or a value that does not meet its contract.
// The message reads "SOURCE: FIELD: expected EXPECTED, found FOUND", e.g.
//   layouts/x.json: thrusters[3].max_thrust_N: expected a number > min_thrust_N (0), found -1
// `source` is the file (or "<text>"), `field` the JSON path or node name. A library's own option
// is named as `Struct::member` (e.g. AuditOptions::max_failures) or `function(parameter)`, never
// as a command-line flag: the CLI maps these names to its flags in one table (cli/field_flags.h).
class InputError : public std::runtime_error {
 public:
  InputError(std::string source, std::string field, std::string expected, std::string found);

  const std::string& source() const { return source_; }
  const std::string& field() const { return field_; }
  const std::string& expected() const { return expected_; }
  const std::string& found() const { return found_; }

 private:
  std::string source_;
  std::string field_;
  std::string expected_;
  std::string found_;
};

// A number as text with `significant` digits (printf %.*g): 17 round-trips a double, 9 reads
// well in a message, 4 labels a figure. One formatter for every library and command.
std::string format_number(double value, int significant = 9);

// Throws InputError(source, field, expected, format_number(found)) unless `ok`.
void require(bool ok, const std::string& source, const std::string& field,
             const std::string& expected, double found);

}  // namespace thrustspace::geom
