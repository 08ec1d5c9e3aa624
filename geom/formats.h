#pragma once

#include <string>
#include <vector>

#include "geom/layout.h"

namespace thrustspace::geom {

// Thruster layouts in the formats of the tools engineers keep them in (layouts/README.md
// "Other formats" has each field mapping, unit and convention).
enum class LayoutFormat {
  kThrustspace,     // thrustspace-layout/1 JSON (.json)
  kSdf,             // SDF model with Gazebo's SpacecraftThrusterModel plugins (.sdf)
  kUrdf,            // URDF robot with the same plugins in <gazebo> blocks (.urdf)
  kPx4,             // PX4 CA_ROTOR* parameters: QGC .params file or `param set` lines (.params)
  kArduPilot,       // ArduPilot 6-DoF factor table as a Lua frame script (.lua)
  kBasiliskJson,    // a dump of Basilisk's THRArrayConfigMsgPayload (.json, recognised by content)
  kBasiliskPython,  // a Basilisk thrusterFactory snippet (.py), export only
  kNasa42,          // NASA 42 spacecraft-file thruster block (.42 or .txt), export only
};

struct LayoutFormatInfo {
  LayoutFormat format;
  const char* name;        // as --from / --to take it
  const char* extensions;  // e.g. ".sdf"
  bool imports;
  bool exports;
  const char* description;
};
const std::vector<LayoutFormatInfo>& layout_formats();
const LayoutFormatInfo& format_info(LayoutFormat format);

// A format by name (layout_formats()[k].name); InputError naming `source` otherwise.
LayoutFormat parse_layout_format(const std::string& name, const std::string& source);
// The format a file's name implies: by extension; a .json file to import is Basilisk's dump when
// it has no "format" key and its thrusters carry rThrust_B. InputError naming the file when no
// format has that extension (or, for `for_export`, when the one that has it cannot be written).
LayoutFormat format_of_path(const std::string& path, bool for_export);
// True when a .json text is a Basilisk THRArrayConfigMsgPayload dump (no "format" key, thrusters
// with rThrust_B); parsed only when it names rThrust_B at all.
bool is_basilisk_dump(const std::string& text);

// Reads a layout in one of the importable formats. Throws InputError naming the file, the element
// or line and what was expected; nothing is guessed silently (values a format leaves to the tool's
// own defaults are named in Layout::warnings).
Layout import_layout(const std::string& path, LayoutFormat format);
Layout import_layout_text(const std::string& text, const std::string& source, LayoutFormat format);

// A layout written in an exportable format. `dropped` receives what the format cannot carry (e.g.
// failure modes, uncertainty), one sentence each. Throws InputError("export_layout(FORMAT)", ...)
// when the layout cannot be expressed at all (e.g. matrix-form thrusters in SDF, two-sided jets
// in a plugin that only fires 0 to max).
std::string export_layout(const Layout& layout, LayoutFormat format,
                          std::vector<std::string>* dropped);

// ArduPilot's factor table as exported: per motor roll, pitch, yaw, throttle, forward, right
// factors (n x 6) and the per-axis scales written beside them; `effectiveness` restores the
// wrench matrix [F; M] (6 x n, per N of thrust) from them, the check that the table reproduces it.
struct ArduPilotTable {
  Eigen::MatrixXd factors;  // n x 6
  Eigen::VectorXd
      axis_scale;  // 6: N·m (roll, pitch, yaw) or N (throttle, forward, right) at factor 1
  Eigen::VectorXd max_thrust_N;  // n
  std::vector<bool> reversible;
  Eigen::MatrixXd effectiveness() const;  // 6 x n, rows Fx Fy Fz Mx My Mz
};
ArduPilotTable parse_ardupilot_table(const std::string& text, const std::string& source);

}  // namespace thrustspace::geom
