#include "reliability/mission_sizing.h"

#include <cmath>
#include <string>

#include "geom/input_error.h"

namespace thrustspace::reliability {
namespace {}  // namespace

MissionSizing mission_sizing(int dimensions, double duration_s, double failure_rate_per_s,
                             double target_reliability) {
  if (dimensions < 1 || dimensions > 1000) {
    throw geom::InputError("mission_sizing(dimensions)", "",
                           "a number of controlled dimensions >= 1", std::to_string(dimensions));
  }
  if (!std::isfinite(duration_s) || !(duration_s > 0.0)) {
    throw geom::InputError("mission_sizing(duration_s)", "", "a duration > 0 [s]",
                           geom::format_number(duration_s, 17));
  }
  if (!std::isfinite(failure_rate_per_s) || failure_rate_per_s < 0.0) {
    throw geom::InputError("mission_sizing(failure_rate_per_s)", "", "a failure rate >= 0 [1/s]",
                           geom::format_number(failure_rate_per_s, 17));
  }
  if (!(target_reliability > 0.0 && target_reliability < 1.0)) {
    throw geom::InputError("mission_sizing(target_reliability)", "",
                           "a reliability strictly between 0 and 1",
                           geom::format_number(target_reliability, 17));
  }
  const int channels = 2 * dimensions;  // a positive and a negative channel per dimension
  MissionSizing out;
  out.thruster_reliability = std::exp(-failure_rate_per_s * duration_s);
  out.series_reliability = std::pow(out.thruster_reliability, channels);
  // Eq. 3 in logarithms: R_TDi = R_TD^(1/2D), and 1 - R_TDi = -expm1(ln(R_TD) / 2D) keeps its
  // digits when the target is within a few ulps of 1 (where R_TDi itself rounds to 1).
  const double log_per_channel = std::log1p(target_reliability - 1.0) / channels;
  out.required_thruster_reliability = std::exp(log_per_channel);
  out.required_thruster_unreliability = -std::expm1(log_per_channel);
  // Eq. 4: 1 - (1 - R)^m >= R_TDi, i.e. m >= ln(1 - R_TDi) / ln(1 - R) (both logarithms < 0).
  const double unreliability = -std::expm1(-failure_rate_per_s * duration_s);
  if (unreliability == 0.0) {
    out.thrusters_per_channel = 1;
  } else if (!(unreliability < 1.0)) {
    out.sized = false;
    out.why =
        "a thruster is certain to fail within the duration (reliability e^(-lambda t) = 0 "
        "for lambda t = " +
        geom::format_number(failure_rate_per_s * duration_s, 17) +
        "): no number of thrusters per channel reaches the target";
    return out;
  } else {
    const double bound = std::log(out.required_thruster_unreliability) / std::log(unreliability);
    if (!(bound <= kMaxThrustersPerChannel)) {
      out.sized = false;
      out.why = "more than " + std::to_string(kMaxThrustersPerChannel) +
                " thrusters per channel would be needed (Eq. 4 gives " +
                geom::format_number(bound, 17) + ")";
      return out;
    }
    // The smallest whole m >= bound; a bound that is a whole number up to rounding stays.
    out.thrusters_per_channel = std::max(1, static_cast<int>(std::ceil(bound - 1e-12)));
  }
  out.redundancy_level = out.thrusters_per_channel - 1;
  out.n_max = channels * (out.redundancy_level + 1);
  out.n_min = dimensions - 1 + 2 * (out.redundancy_level + 1);
  return out;
}

}  // namespace thrustspace::reliability
