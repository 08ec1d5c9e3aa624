#include "geom/layout.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "geom/input_error.h"

namespace thrustspace::geom {

std::vector<std::string> Layout::ids() const {
  std::vector<std::string> out;
  out.reserve(thrusters.size());
  for (const Thruster& t : thrusters) out.push_back(t.id);
  return out;
}

int Layout::index_of(const std::string& id) const {
  for (int i = 0; i < size(); ++i) {
    if (thrusters[i].id == id) return i;
  }
  return -1;
}

bool Layout::has_force_directions() const {
  return std::all_of(thrusters.begin(), thrusters.end(),
                     [](const Thruster& t) { return t.has_force_direction(); });
}

bool Layout::is_geometric() const {
  return std::all_of(thrusters.begin(), thrusters.end(),
                     [](const Thruster& t) { return t.is_geometric(); });
}

bool Layout::is_matrix_form() const {
  return std::none_of(thrusters.begin(), thrusters.end(),
                      [](const Thruster& t) { return t.is_geometric(); });
}

const char* failure_mode_name(FailureMode mode) {
  switch (mode) {
    case FailureMode::kOff:
      return "off";
    case FailureMode::kOn:
      return "on";
    case FailureMode::kDegraded:
      return "degraded";
  }
  return "off";
}

std::vector<ThrusterFailureMode> Layout::failure_modes_of(int i) const {
  const Thruster& t = thrusters.at(i);
  if (t.failure_modes.empty()) return {ThrusterFailureMode{}};
  return t.failure_modes;
}

bool Layout::has_failure_events() const {
  if (!failure_groups.empty()) return true;
  return std::any_of(thrusters.begin(), thrusters.end(), [](const Thruster& t) {
    return std::any_of(t.failure_modes.begin(), t.failure_modes.end(),
                       [](const ThrusterFailureMode& m) { return m.mode != FailureMode::kOff; });
  });
}

int Layout::group_index(const std::string& id) const {
  for (int g = 0; g < static_cast<int>(failure_groups.size()); ++g) {
    if (failure_groups[g].id == id) return g;
  }
  return -1;
}

int Layout::mode_index(const std::string& id) const {
  for (int m = 0; m < static_cast<int>(modes.size()); ++m) {
    if (modes[m].id == id) return m;
  }
  return -1;
}

bool Layout::has_uncertainty() const {
  if (uncertainty.center_of_mass_box_m.maxCoeff() > 0.0) return true;
  const auto& path = uncertainty.center_of_mass_path_m;
  for (std::size_t k = 1; k < path.size(); ++k) {
    if (path[k].position_m != path[0].position_m) return true;
  }
  if (!path.empty() && path[0].position_m != center_of_mass_m) return true;
  return std::any_of(thrusters.begin(), thrusters.end(),
                     [](const Thruster& t) { return t.errors.any(); });
}

std::vector<int> thruster_indices(const Layout& layout, const std::string& ids,
                                  const std::string& source) {
  std::vector<int> out;
  std::size_t start = 0;
  while (start < ids.size()) {
    std::size_t comma = ids.find(',', start);
    if (comma == std::string::npos) comma = ids.size();
    std::string id = ids.substr(start, comma - start);
    const auto first = id.find_first_not_of(' ');
    const auto last = id.find_last_not_of(' ');
    id = first == std::string::npos ? "" : id.substr(first, last - first + 1);
    const int index = layout.index_of(id);
    if (index < 0) {
      std::string known;
      for (const Thruster& t : layout.thrusters) known += (known.empty() ? "" : " ") + t.id;
      throw InputError(source, "", "thruster ids of " + layout.name + " (" + known + ")",
                       "\"" + id + "\"");
    }
    if (std::find(out.begin(), out.end(), index) != out.end()) {
      throw InputError(source, "", "each id once", "\"" + id + "\" twice");
    }
    out.push_back(index);
    start = comma + 1;
  }
  return out;
}

std::vector<bool> failure_mask(const Layout& layout, const std::vector<int>& failed) {
  std::vector<bool> mask(layout.size(), false);
  for (int i : failed) {
    if (i < 0 || i >= layout.size()) {
      throw InputError(layout.source, "failed",
                       "thruster indices 0.." + std::to_string(layout.size() - 1),
                       std::to_string(i));
    }
    mask[i] = true;
  }
  return mask;
}

Layout unit_thrust_layout(const Layout& layout) {
  Layout unit = layout;
  for (Thruster& t : unit.thrusters) {
    t.min_thrust_N /= t.max_thrust_N;
    t.max_thrust_N = 1.0;
  }
  return unit;
}

Eigen::Vector3d unit_direction(const Eigen::Vector3d& v) {
  const double largest = v.cwiseAbs().maxCoeff();
  if (!std::isfinite(largest) || largest == 0.0) {
    throw std::invalid_argument("unit_direction: direction must be finite and not zero");
  }
  const Eigen::Vector3d scaled = v / largest;
  return scaled / scaled.norm();
}

}  // namespace thrustspace::geom
