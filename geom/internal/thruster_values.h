#pragma once

#include <optional>
#include <string>

#include "geom/layout.h"

namespace thrustspace::geom::internal {

// The per-thruster values as a file gave them (before defaults).
struct ThrusterValues {
  std::optional<double> max_thrust_N;
  std::optional<double> min_thrust_N;
  std::optional<double> isp_s;
  std::optional<double> failure_rate_per_s;
  std::optional<double> min_on_time_s;
};

// Where the values came from, for messages: `field_prefix` + key names the field
// (e.g. "thrusters[3]." or "node \"thruster_2\" extras."), `defaults_field` the defaults object.
struct ValueOrigin {
  std::string source;
  std::string field_prefix;
  std::string defaults_field;
};

// Checks a single value against its key's rule (max > 0, isp > 0, rate >= 0, all finite);
// throws InputError at `field`.
void check_value(const std::string& key, double value, const std::string& source,
                 const std::string& field);

// Fills bounds, isp and failure rate of `thruster` from `given`, then `defaults`; checks
// min < max. Throws InputError naming the field.
void apply_values(Thruster& thruster, const ThrusterValues& given, const ThrusterDefaults& defaults,
                  const ValueOrigin& origin);

// Checks a thruster id against the documented character set (geom/layout.h kIdCharacters, at most
// kMaxIdLength characters); throws InputError at `field`.
void check_id(const std::string& id, const std::string& source, const std::string& field);

// Describes a double for a message ("0.5", "nan", "inf").
std::string describe(double value);

}  // namespace thrustspace::geom::internal
