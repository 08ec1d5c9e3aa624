#include "geom/layout.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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

Eigen::Vector3d unit_direction(const Eigen::Vector3d& v) {
  const double largest = v.cwiseAbs().maxCoeff();
  if (!std::isfinite(largest) || largest == 0.0) {
    throw std::invalid_argument("unit_direction: direction must be finite and not zero");
  }
  const Eigen::Vector3d scaled = v / largest;
  return scaled / scaled.norm();
}

}  // namespace thrustspace::geom
