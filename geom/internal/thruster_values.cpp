#include "geom/internal/thruster_values.h"

#include <cmath>
#include <cstdio>

#include "geom/input_error.h"

namespace thrustspace::geom::internal {

void check_id(const std::string& id, const std::string& source, const std::string& field) {
  const bool allowed = !id.empty() && id.size() <= kMaxIdLength &&
                       id.find_first_not_of(kIdCharacters) == std::string::npos;
  if (allowed) return;
  std::string shown;
  for (char c : id.substr(0, 40)) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7f && c != '"' && c != '\\') {
      shown += c;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", u);
      shown += hex;
    }
  }
  throw InputError(source, field,
                   "an id of 1 to " + std::to_string(kMaxIdLength) +
                       " letters, digits and _ - . + # (no commas, quotes, colons, spaces or "
                       "control characters)",
                   "\"" + shown + (id.size() > 40 ? "..." : "") + "\"");
}

std::string describe(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

void check_value(const std::string& key, double value, const std::string& source,
                 const std::string& field) {
  if (!std::isfinite(value)) throw InputError(source, field, "a finite number", describe(value));
  if (key == "max_thrust_N" && !(value > 0.0 && value <= kMaxThrust_N)) {
    throw InputError(source, field, "a thrust in (0, 1e6] [N]", describe(value));
  }
  if (key == "min_thrust_N" && !(std::abs(value) <= kMaxThrust_N)) {
    throw InputError(source, field, "a thrust in [-1e6, 1e6] [N]", describe(value));
  }
  if (key == "isp_s" && !(value > 0.0 && value <= 1e7)) {
    throw InputError(source, field, "a specific impulse in (0, 1e7] [s]", describe(value));
  }
  if (key == "failure_rate_per_s" && !(value >= 0.0 && value <= 1e3)) {
    throw InputError(source, field, "a failure rate in [0, 1e3] [1/s]", describe(value));
  }
  if (key == "min_on_time_s" && !(value >= 0.0 && value <= 10.0)) {
    throw InputError(source, field, "a minimum on-time in [0, 10] [s]", describe(value));
  }
}

void apply_values(Thruster& thruster, const ThrusterValues& given, const ThrusterDefaults& defaults,
                  const ValueOrigin& origin) {
  const auto field = [&](const char* key) { return origin.field_prefix + key; };
  const auto pick = [](const std::optional<double>& own, const std::optional<double>& fallback) {
    return own ? own : fallback;
  };

  const std::optional<double> max = pick(given.max_thrust_N, defaults.max_thrust_N);
  if (!max) {
    throw InputError(origin.source, field("max_thrust_N"),
                     "a number [N] (here or in " + origin.defaults_field + ".max_thrust_N)",
                     "nothing");
  }
  thruster.max_thrust_N = *max;
  // A real thruster's least thrust is zero; only an explicit negative value makes it two-sided.
  thruster.min_thrust_N = pick(given.min_thrust_N, defaults.min_thrust_N).value_or(0.0);
  thruster.isp_s = pick(given.isp_s, defaults.isp_s);
  thruster.failure_rate_per_s = pick(given.failure_rate_per_s, defaults.failure_rate_per_s);
  thruster.min_on_time_s = pick(given.min_on_time_s, defaults.min_on_time_s);

  if (!(thruster.min_thrust_N < thruster.max_thrust_N)) {
    const bool min_is_own = given.min_thrust_N.has_value() || !given.max_thrust_N.has_value();
    throw InputError(origin.source, field(min_is_own ? "min_thrust_N" : "max_thrust_N"),
                     "min_thrust_N < max_thrust_N",
                     "min_thrust_N " + describe(thruster.min_thrust_N) + " and max_thrust_N " +
                         describe(thruster.max_thrust_N));
  }
}

}  // namespace thrustspace::geom::internal
