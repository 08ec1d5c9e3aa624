#pragma once

// Shared by geom/formats.cpp and geom/xml_formats.cpp.

#include <Eigen/Core>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "geom/layout.h"

namespace thrustspace::geom::internal {

// A layout read from another format, as a thrustspace-layout/1 document (validated by the JSON
// loader), with where each thruster is in the source (`thruster_element`) and the source's names
// of the document's keys (`key_names`, e.g. max_thrust_N -> maxThrust), so that a validation
// error names the file's own element.
struct ImportedLayout {
  nlohmann::json document;
  std::vector<std::string> thruster_element;
  std::map<std::string, std::string> key_names;
};
Layout build_layout(const ImportedLayout& imported, const std::string& source);

std::string exact(double value);        // %.17g: reads back to the same double
std::string exact_float(double value);  // the same, always with a '.' or exponent (a float literal)
nlohmann::json vector_json(const Eigen::Vector3d& v);
// SDF / URDF angles: R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d rotation_rpy(double roll, double pitch, double yaw);
// (roll, pitch, yaw) of a rotation taking +z to `axis` (roll 0).
Eigen::Vector3d rpy_of_axis(const Eigen::Vector3d& axis);
void add_spacecraft(nlohmann::json& document, const Layout& layout);
// Throws InputError("export_layout(FORMAT)", ...) for a thruster that is not geometric or not
// one-sided, saying why the format needs it.
void require_one_sided_geometric(const Layout& layout, const std::string& format,
                                 const std::string& why_pose, const std::string& why_min);
// What a format cannot carry of the layout, one sentence each.
std::vector<std::string> not_carried(const Layout& layout, const std::string& format,
                                     bool carries_isp, bool carries_rates, bool carries_mission,
                                     bool carries_on_time);

Layout import_sdf(const std::string& text, const std::string& source);
Layout import_urdf(const std::string& text, const std::string& source);
std::string export_sdf(const Layout& layout);
std::string export_urdf(const Layout& layout);

}  // namespace thrustspace::geom::internal
