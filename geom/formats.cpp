// Layouts in other tools' formats: PX4 parameters, ArduPilot's 6-DoF factor table, Basilisk, NASA
// 42, and the thrustspace-layout/1 writer (SDF and URDF are in xml_formats.cpp). layouts/README.md
// "Other formats" documents every mapping.

#include "geom/formats.h"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "geom/effectiveness.h"
#include "geom/input_error.h"
#include "geom/internal/formats_common.h"
#include "geom/json_reader.h"
#include "geom/layout_json.h"

namespace thrustspace::geom {

namespace fs = std::filesystem;
using nlohmann::json;

namespace internal {

std::string exact(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

std::string exact_float(double value) {
  std::string text = exact(value);
  if (text.find_first_of(".eEn") == std::string::npos) text += ".0";  // a Python float literal
  return text;
}

Layout build_layout(const ImportedLayout& imported, const std::string& source) {
  try {
    return layout_from_json_text(imported.document.dump(), source,
                                 fs::path(source).parent_path().string());
  } catch (const InputError& error) {
    if (error.source() != source) throw;
    static const std::regex thruster(R"(^thrusters\[(\d+)\]\.?([a-z_A-Z]*)(.*)$)");
    std::smatch match;
    const std::string field = error.field();
    if (std::regex_match(field, match, thruster)) {
      const std::size_t k = std::stoul(match[1]);
      if (k < imported.thruster_element.size()) {
        const std::string key = match[2];
        const auto named = imported.key_names.find(key);
        const std::string part = key.empty()                         ? ""
                                 : named != imported.key_names.end() ? named->second
                                                                     : key;
        throw InputError(source, imported.thruster_element[k] + (part.empty() ? "" : "/" + part),
                         error.expected(), error.found());
      }
    }
    const auto named = imported.key_names.find(field);
    if (named != imported.key_names.end()) {
      throw InputError(source, named->second, error.expected(), error.found());
    }
    throw;
  }
}

Eigen::Matrix3d rotation_rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d rpy_of_axis(const Eigen::Vector3d& axis) {
  // R = Rz(yaw) Ry(pitch) with R e_z = axis: pitch from the z component, yaw from x and y.
  const Eigen::Vector3d u = axis.normalized();
  const double pitch = std::atan2(std::hypot(u.x(), u.y()), u.z());
  const double yaw = std::hypot(u.x(), u.y()) == 0.0 ? 0.0 : std::atan2(u.y(), u.x());
  return {0.0, pitch, yaw};
}

json vector_json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

void add_spacecraft(json& document, const Layout& layout) {
  if (!layout.spacecraft.mass_kg && !layout.spacecraft.inertia_kgm2) return;
  json spacecraft = json::object();
  if (layout.spacecraft.mass_kg) spacecraft["mass_kg"] = *layout.spacecraft.mass_kg;
  if (layout.spacecraft.inertia_kgm2) {
    const Eigen::Matrix3d& i = *layout.spacecraft.inertia_kgm2;
    spacecraft["inertia_kgm2"] =
        json::array({vector_json(i.row(0).transpose()), vector_json(i.row(1).transpose()),
                     vector_json(i.row(2).transpose())});
  }
  document["spacecraft"] = spacecraft;
}

void require_one_sided_geometric(const Layout& layout, const std::string& format,
                                 const std::string& why_pose, const std::string& why_min) {
  for (int i = 0; i < layout.size(); ++i) {
    const Thruster& t = layout.thrusters[static_cast<std::size_t>(i)];
    if (!t.is_geometric()) {
      throw InputError("export_layout(" + format + ")", "thrusters[" + std::to_string(i) + "]",
                       "a thruster with position_m and direction (" + why_pose + ")",
                       "torque_arm_m (matrix form)");
    }
    if (t.min_thrust_N != 0.0) {
      throw InputError("export_layout(" + format + ")",
                       "thrusters[" + std::to_string(i) + "].min_thrust_N", "0 (" + why_min + ")",
                       exact(t.min_thrust_N));
    }
  }
}

std::vector<std::string> not_carried(const Layout& layout, const std::string& format,
                                     bool carries_isp, bool carries_rates, bool carries_mission,
                                     bool carries_on_time) {
  std::vector<std::string> out;
  const auto say = [&](const std::string& what) {
    out.push_back(format + ": no place for " + what);
  };
  bool isp = false, rate = false, modes = false, errors = false, on_time = false;
  for (const Thruster& t : layout.thrusters) {
    on_time = on_time || t.min_on_time_s.has_value();
    isp = isp || t.isp_s.has_value();
    rate = rate || t.failure_rate_per_s.has_value();
    modes = modes || !t.failure_modes.empty() || t.degraded_fraction.has_value();
    errors = errors || t.errors.any();
  }
  if (isp && !carries_isp) say("the specific impulses (isp_s)");
  if (rate && !carries_rates) say("the failure rates (failure_rate_per_s)");
  if (on_time && !carries_on_time) say("the minimum on-times (min_on_time_s)");
  if (modes) say("the failure modes (failure_modes, degraded_fraction)");
  if (!layout.failure_groups.empty()) say("the failure groups");
  if (!layout.modes.empty()) say("the inhibit modes");
  if (errors || layout.has_uncertainty()) say("the uncertainty");
  const Mission& m = layout.mission;
  if (!carries_mission && (m.duration_s || m.required_torque_Nm || m.required_force_N ||
                           m.target_reliability || m.redundancy_level || m.fault_tolerance)) {
    say("the mission");
  }
  return out;
}

}  // namespace internal

namespace {

using internal::exact;
using internal::exact_float;
using internal::ImportedLayout;

// Line-based formats are matched line by line with std::regex, whose matcher recurses per
// character: a line longer than any real parameter or factory line is refused first.
constexpr std::size_t kMaxLineLength = 1024;
void check_line(const std::string& line, int number, const std::string& source) {
  if (line.size() > kMaxLineLength) {
    throw InputError(source, "line " + std::to_string(number),
                     "a line of at most " + std::to_string(kMaxLineLength) + " characters",
                     std::to_string(line.size()) + " characters");
  }
}

const std::vector<LayoutFormatInfo> kFormats = {
    {LayoutFormat::kThrustspace, "thrustspace", ".json", true, true, "thrustspace-layout/1 JSON"},
    {LayoutFormat::kSdf, "sdf", ".sdf", true, true,
     "SDF model, Gazebo SpacecraftThrusterModel plugins (thrust along each thruster link's +z)"},
    {LayoutFormat::kUrdf, "urdf", ".urdf", true, true,
     "URDF robot, the same plugins in <gazebo> blocks (thrust along each thruster link's +z)"},
    {LayoutFormat::kPx4, "px4", ".params", true, true,
     "PX4 CA_ROTOR* parameters (QGC .params file; `param set` lines on import)"},
    {LayoutFormat::kArduPilot, "ardupilot", ".lua", true, true,
     "ArduPilot 6-DoF factor table (Motors_6DoF:add_motor scripted frame)"},
    {LayoutFormat::kBasiliskJson, "basilisk-json", ".json", true, true,
     "a JSON dump of Basilisk's THRArrayConfigMsgPayload (rThrust_B, tHatThrust_B, maxThrust)"},
    {LayoutFormat::kBasiliskPython, "basilisk", ".py", true, true,
     "a Basilisk thrusterFactory snippet (create(...) lines)"},
    {LayoutFormat::kNasa42, "42", ".42", true, true, "NASA 42 spacecraft-file thruster block"},
};

std::string format_names() {
  std::string out;
  for (const LayoutFormatInfo& f : kFormats) out += (out.empty() ? "" : ", ") + std::string(f.name);
  return out;
}

// ---- PX4 -------------------------------------------------------------------------------------

struct Px4Parameter {
  double value = 0.0;
  int line = 0;
};

std::map<std::string, Px4Parameter> read_px4(const std::string& text, const std::string& source) {
  std::map<std::string, Px4Parameter> out;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  static const std::regex qgc(R"(^\s*\d+\s+\d+\s+([A-Za-z0-9_]+)\s+(\S+)\s+(\d+)\s*$)");
  static const std::regex script(R"(^\s*param\s+set(?:-default)?\s+([A-Za-z0-9_]+)\s+(\S+)\s*$)");
  while (std::getline(in, line)) {
    ++number;
    check_line(line, number, source);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::size_t hash = line.find('#');
    const std::string body = hash == std::string::npos ? line : line.substr(0, hash);
    std::smatch match;
    if (!std::regex_match(body, match, qgc) && !std::regex_match(body, match, script)) {
      // Airframe scripts hold shell lines too (`set MAV_TYPE 2`, `. ${R}etc/...`): only a
      // malformed parameter line is an error.
      if (std::regex_search(body, std::regex(R"(^\s*param\s)"))) {
        throw InputError(source, "line " + std::to_string(number),
                         "`param set NAME VALUE` or `param set-default NAME VALUE`",
                         "\"" + line + "\"");
      }
      continue;
    }
    const std::string name = match[1], value = match[2];
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (end == value.c_str() || *end != '\0' || !std::isfinite(v)) {
      throw InputError(source, "line " + std::to_string(number) + ": " + name, "a finite number",
                       "\"" + value + "\"");
    }
    out[name] = {v, number};  // a later line overrides, as in PX4
  }
  return out;
}

Layout import_px4(const std::string& text, const std::string& source) {
  const std::map<std::string, Px4Parameter> p = read_px4(text, source);
  const auto count = p.find("CA_ROTOR_COUNT");
  if (count == p.end()) {
    throw InputError(source, "CA_ROTOR_COUNT", "the number of rotors (thrusters), 1 or more",
                     "nothing");
  }
  const double n_value = count->second.value;
  if (!(n_value >= 1 && n_value <= kMaxThrusters && n_value == std::floor(n_value))) {
    throw InputError(source, "line " + std::to_string(count->second.line) + ": CA_ROTOR_COUNT",
                     "an integer in [1, " + std::to_string(kMaxThrusters) + "]", exact(n_value));
  }
  const int n = static_cast<int>(n_value);
  const int reversible = p.count("CA_R_REV") ? static_cast<int>(p.at("CA_R_REV").value) : 0;
  ImportedLayout imported;
  std::vector<std::string> defaulted;
  struct Rotor {
    Eigen::Vector3d position, axis;
    double ct = 0.0, km = 0.0;
  };
  std::vector<Rotor> rotors(static_cast<std::size_t>(n));
  bool any_km = false;
  for (int i = 0; i < n; ++i) {
    const std::string prefix = "CA_ROTOR" + std::to_string(i) + "_";
    const auto get = [&](const std::string& key, double fallback) {
      const auto it = p.find(prefix + key);
      if (it != p.end()) return it->second.value;
      defaulted.push_back(prefix + key + " = " + format_number(fallback));
      return fallback;
    };
    Rotor& r = rotors[static_cast<std::size_t>(i)];
    // PX4's own defaults (its parameter definitions): position 0, axis (0, 0, -1), CT 6.5, KM 0.05.
    r.position = {get("PX", 0.0), get("PY", 0.0), get("PZ", 0.0)};
    r.axis = {get("AX", 0.0), get("AY", 0.0), get("AZ", -1.0)};
    r.ct = get("CT", 6.5);
    r.km = get("KM", 0.05);
    any_km = any_km || r.km != 0.0;
    imported.thruster_element.push_back(prefix + "*");
  }
  imported.key_names = {{"position_m", "P{X,Y,Z}"},      {"direction", "A{X,Y,Z}"},
                        {"force_direction", "A{X,Y,Z}"}, {"max_thrust_N", "CT"},
                        {"min_thrust_N", "CT"},          {"torque_arm_m", "P, A, KM"}};
  json thrusters = json::array();
  for (int i = 0; i < n; ++i) {
    const Rotor& r = rotors[static_cast<std::size_t>(i)];
    json t = {{"id", "rotor" + std::to_string(i)},
              {"max_thrust_N", r.ct},
              {"min_thrust_N", i < 31 && ((reversible >> i) & 1) ? -r.ct : 0.0}};
    if (any_km) {
      // The rotor's reaction torque -KM CT a_hat (PX4's effectiveness) joins its moment arm:
      // matrix form, torque per newton (p x a_hat) - KM a_hat, force along a_hat.
      if (r.axis.squaredNorm() == 0.0) {
        throw InputError(source, "CA_ROTOR" + std::to_string(i) + "_A{X,Y,Z}", "a non-zero axis",
                         "(0, 0, 0)");
      }
      const Eigen::Vector3d a = unit_direction(r.axis);
      t["torque_arm_m"] = internal::vector_json(r.position.cross(a) - r.km * a);
      t["force_direction"] = internal::vector_json(a);
    } else {
      t["position_m"] = internal::vector_json(r.position);
      t["direction"] = internal::vector_json(r.axis);
    }
    thrusters.push_back(t);
  }
  imported.document = {
      {"format", kLayoutFormat},
      {"name", fs::path(source).stem().string()},
      {"description", "imported from PX4 parameters " + source +
                          " (body frame FRD, positions relative to the centre of gravity)"},
      {"thrusters", thrusters}};
  Layout layout = internal::build_layout(imported, source);
  if (!defaulted.empty()) {
    std::string list;
    for (const std::string& d : defaulted) list += (list.empty() ? "" : ", ") + d;
    layout.warnings.push_back("PX4 defaults used for parameters the file does not set: " + list);
  }
  return layout;
}

std::string export_px4(const Layout& layout) {
  if (!layout.has_force_directions()) {
    throw InputError("export_layout(px4)", "thrusters", "force directions (a rotor has an axis)",
                     "matrix-form thrusters without force_direction");
  }
  std::ostringstream out;
  out << "# Onboard parameters for Vehicle 1\n#\n# Written by Thrustspace from layout \""
      << layout.name << "\" (" << layout.size()
      << " thrusters): CA_ROTOR{i}_P* relative to the centre of mass in the\n"
      << "# layout's body axes taken as FRD, _A* the thrust direction, _CT the max thrust [N], _KM "
         "the\n"
      << "# reaction torque per newton along -A (0 for a thruster on an arm)\n#\n"
      << "# Vehicle-Id Component-Id Name Value Type\n";
  const auto param = [&](const std::string& name, const std::string& value, int type) {
    out << "1\t1\t" << name << "\t" << value << "\t" << type << "\n";
  };
  param("CA_ROTOR_COUNT", std::to_string(layout.size()), 6);
  int reversible = 0;
  for (int i = 0; i < layout.size(); ++i) {
    const Thruster& t = layout.thrusters[static_cast<std::size_t>(i)];
    const Eigen::Vector3d a = *t.u_T_B;
    Eigen::Vector3d p;
    double km = 0.0;
    if (t.is_geometric()) {
      p = *t.r_TB_B_m - layout.center_of_mass_m;
    } else {
      // Any p with p x a = b - (b . a) a: p = a x b; the rest is a reaction torque along a.
      const Eigen::Vector3d& b = *t.torque_arm_m;
      p = a.cross(b);
      km = -b.dot(a);
    }
    if (t.min_thrust_N < 0.0) {
      if (t.min_thrust_N != -t.max_thrust_N) {
        throw InputError("export_layout(px4)", "thrusters[" + std::to_string(i) + "].min_thrust_N",
                         "0 or -max_thrust_N (a PX4 rotor is one-sided or reversible)",
                         exact(t.min_thrust_N));
      }
      if (i >= 31) {
        throw InputError("export_layout(px4)", "thrusters[" + std::to_string(i) + "].min_thrust_N",
                         "reversible rotors among the first 31 (CA_R_REV is a 32-bit mask)",
                         exact(t.min_thrust_N));
      }
      reversible |= 1 << i;
    }
    const std::string prefix = "CA_ROTOR" + std::to_string(i) + "_";
    param(prefix + "PX", exact(p.x()), 9);
    param(prefix + "PY", exact(p.y()), 9);
    param(prefix + "PZ", exact(p.z()), 9);
    param(prefix + "AX", exact(a.x()), 9);
    param(prefix + "AY", exact(a.y()), 9);
    param(prefix + "AZ", exact(a.z()), 9);
    param(prefix + "CT", exact(t.max_thrust_N), 9);
    param(prefix + "KM", exact(km), 9);
  }
  if (reversible != 0) param("CA_R_REV", std::to_string(reversible), 6);
  return out.str();
}

// ---- ArduPilot -------------------------------------------------------------------------------

// Our wrench rows (Fx Fy Fz Mx My Mz) as ArduPilot's axes: roll, pitch, yaw, throttle (upward,
// -z in FRD), forward, right.
Eigen::Matrix<double, 6, 6> ardupilot_axes() {
  Eigen::Matrix<double, 6, 6> m = Eigen::Matrix<double, 6, 6>::Zero();
  m(0, 3) = 1.0;   // roll = Mx
  m(1, 4) = 1.0;   // pitch = My
  m(2, 5) = 1.0;   // yaw = Mz
  m(3, 2) = -1.0;  // throttle = -Fz
  m(4, 0) = 1.0;   // forward = Fx
  m(5, 1) = 1.0;   // right = Fy
  return m;
}

std::string export_ardupilot(const Layout& layout) {
  const Eigen::MatrixXd wrench =
      effectiveness_matrix(layout, Space::kWrench);  // throws without forces
  const int n = layout.size();
  Eigen::MatrixXd effect = ardupilot_axes() * wrench;  // 6 x n, per newton
  Eigen::VectorXd max(n);
  for (int i = 0; i < n; ++i) max[i] = layout.thrusters[static_cast<std::size_t>(i)].max_thrust_N;
  effect = effect * max.asDiagonal();  // at full thrust
  Eigen::VectorXd scale(6);
  for (int a = 0; a < 6; ++a) {
    const double m = effect.row(a).cwiseAbs().maxCoeff();
    scale[a] = m > 0.0 ? m : 1.0;
  }
  std::ostringstream out;
  out << "-- ArduPilot 6-DoF frame written by Thrustspace from layout \"" << layout.name << "\" ("
      << n << " thrusters).\n"
      << "-- Factors: each motor's share of roll, pitch, yaw (torques about x, y, z), throttle "
         "(upward\n"
      << "-- force, -z), forward (+x) and right (+y) at full thrust, the layout's body axes taken "
         "as FRD\n"
      << "-- and each axis divided by its largest entry (ArduSub's factor convention). The factor "
         "table\n"
      << "-- times these scales and divided by each motor's max thrust is the wrench matrix\n"
      << "-- (`thrustspace convert` reads it back; the machine-readable lines keep every digit).\n"
      << "-- thrustspace-axis-scale:";
  for (int a = 0; a < 6; ++a) out << " " << exact(scale[a]);
  out << "\n-- thrustspace-max-thrust:";
  for (int i = 0; i < n; ++i) out << " " << exact(max[i]);
  out << "\n";
  for (int i = 0; i < n; ++i) {
    const Thruster& t = layout.thrusters[static_cast<std::size_t>(i)];
    if (t.min_thrust_N < 0.0 && t.min_thrust_N != -t.max_thrust_N) {
      throw InputError("export_layout(ardupilot)",
                       "thrusters[" + std::to_string(i) + "].min_thrust_N",
                       "0 or -max_thrust_N (an ArduPilot motor is one-sided or reversible)",
                       exact(t.min_thrust_N));
    }
    out << "Motors_6DoF:add_motor(" << i;
    for (int a = 0; a < 6; ++a) out << ", " << exact(effect(a, i) / scale[a]);
    out << ", " << (t.min_thrust_N < 0.0 ? "true" : "false") << ", " << (i + 1) << ")  -- " << t.id
        << "\n";
  }
  out << "assert(Motors_6DoF:init(" << n << "), 'unable to set up " << n << " motors')\n";
  return out.str();
}

std::vector<double> numbers_after(const std::string& text, const std::string& tag,
                                  const std::string& source) {
  const std::size_t at = text.find(tag);
  if (at == std::string::npos) {
    throw InputError(
        source, tag,
        "Thrustspace's axis scales and max thrusts (ArduPilot's factors alone are normalised: "
        "they give no newtons)",
        "nothing");
  }
  std::istringstream in(text.substr(at + tag.size(), text.find('\n', at) - at - tag.size()));
  std::vector<double> out;
  double v;
  while (in >> v) out.push_back(v);
  return out;
}

}  // namespace

Eigen::MatrixXd ArduPilotTable::effectiveness() const {
  const Eigen::MatrixXd effect =
      (factors * axis_scale.asDiagonal()).transpose();  // 6 x n at full thrust
  const Eigen::MatrixXd per_newton = effect * max_thrust_N.cwiseInverse().asDiagonal();
  return ardupilot_axes().transpose() * per_newton;  // the axes map is a signed permutation
}

ArduPilotTable parse_ardupilot_table(const std::string& text, const std::string& source) {
  ArduPilotTable table;
  const std::vector<double> scale = numbers_after(text, "thrustspace-axis-scale:", source);
  if (scale.size() != 6) {
    throw InputError(source, "thrustspace-axis-scale", "6 numbers", std::to_string(scale.size()));
  }
  table.axis_scale = Eigen::Map<const Eigen::VectorXd>(scale.data(), 6);
  const std::vector<double> max = numbers_after(text, "thrustspace-max-thrust:", source);
  static const std::regex motor(
      R"(Motors_6DoF:add_motor\(\s*(\d+)\s*,([^,]+),([^,]+),([^,]+),([^,]+),([^,]+),([^,]+),\s*(true|false)\s*,\s*\d+\s*\))");
  std::vector<std::array<double, 6>> rows;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    check_line(line, number, source);
    std::smatch m;
    if (!std::regex_search(line, m, motor)) {
      if (line.find("add_motor") != std::string::npos && line.rfind("--", 0) != 0) {
        throw InputError(source, "line " + std::to_string(number),
                         "Motors_6DoF:add_motor(num, roll, pitch, yaw, throttle, forward, right, "
                         "reversible, order)",
                         "\"" + line + "\"");
      }
      continue;
    }
    if (std::stoul(m[1]) != rows.size()) {
      throw InputError(source, "line " + std::to_string(number),
                       "motor " + std::to_string(rows.size()) + " next",
                       "motor " + std::string(m[1]));
    }
    std::array<double, 6> row{};
    for (int a = 0; a < 6; ++a) {
      const std::string cell = m[a + 2];
      char* end = nullptr;
      row[static_cast<std::size_t>(a)] = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str())
        throw InputError(source, "line " + std::to_string(number), "a number", "\"" + cell + "\"");
    }
    rows.push_back(row);
    table.reversible.push_back(m[8] == "true");
  }
  if (rows.empty()) throw InputError(source, "Motors_6DoF:add_motor", "at least one motor", "none");
  if (max.size() != rows.size()) {
    throw InputError(source, "thrustspace-max-thrust",
                     std::to_string(rows.size()) + " numbers (one per motor)",
                     std::to_string(max.size()));
  }
  table.max_thrust_N =
      Eigen::Map<const Eigen::VectorXd>(max.data(), static_cast<Eigen::Index>(max.size()));
  table.factors.resize(static_cast<Eigen::Index>(rows.size()), 6);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (int a = 0; a < 6; ++a)
      table.factors(static_cast<Eigen::Index>(i), a) = rows[i][static_cast<std::size_t>(a)];
  }
  return table;
}

namespace {

Layout import_ardupilot(const std::string& text, const std::string& source) {
  const ArduPilotTable table = parse_ardupilot_table(text, source);
  const Eigen::MatrixXd wrench = table.effectiveness();
  ImportedLayout imported;
  json thrusters = json::array();
  for (Eigen::Index i = 0; i < wrench.cols(); ++i) {
    const double max = table.max_thrust_N[i];
    thrusters.push_back(
        {{"id", std::to_string(i + 1)},
         {"torque_arm_m", internal::vector_json(wrench.col(i).tail<3>())},
         {"force_direction", internal::vector_json(wrench.col(i).head<3>())},
         {"max_thrust_N", max},
         {"min_thrust_N", table.reversible[static_cast<std::size_t>(i)] ? -max : 0.0}});
    imported.thruster_element.push_back("motor " + std::to_string(i));
  }
  imported.document = {{"format", kLayoutFormat},
                       {"name", fs::path(source).stem().string()},
                       {"description", "imported from the ArduPilot factor table " + source},
                       {"thrusters", thrusters}};
  return internal::build_layout(imported, source);
}

// ---- Basilisk --------------------------------------------------------------------------------

Layout import_basilisk_json(const std::string& text, const std::string& source) {
  json dump;
  try {
    dump = json::parse(text);
  } catch (const json::parse_error& error) {
    throw InputError(source, "", "JSON (a THRArrayConfigMsgPayload dump)", error.what());
  }
  if (!dump.is_object() || !dump.contains("thrusters") || !dump["thrusters"].is_array()) {
    throw InputError(source, "thrusters", "an array of THRConfigMsgPayload objects", "nothing");
  }
  std::size_t n = dump["thrusters"].size();
  if (dump.contains("numThrusters")) {
    const json& count = dump["numThrusters"];
    if (!count.is_number_integer() || count.get<long long>() < 1 || count.get<std::size_t>() > n) {
      throw InputError(source, "numThrusters",
                       "an integer in [1, " + std::to_string(n) + "] (entries given)",
                       count.dump());
    }
    n = count.get<std::size_t>();  // the message's array is MAX_EFF_CNT long: the rest is unused
  }
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  ImportedLayout imported;
  std::vector<std::string> notes;
  const auto vector3 = [&](const json& v, const std::string& field) {
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
        !v[2].is_number()) {
      throw InputError(source, field, "3 numbers", v.dump());
    }
    return Eigen::Vector3d(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  };
  if (dump.contains("r_BcB_B"))
    c = vector3(dump["r_BcB_B"], "r_BcB_B");
  else
    notes.push_back("no r_BcB_B (the hub's centre of mass in B): torques are about the B origin");
  json thrusters = json::array();
  for (std::size_t k = 0; k < n; ++k) {
    const std::string element = "thrusters[" + std::to_string(k) + "]";
    const json& t = dump["thrusters"][k];
    if (!t.is_object()) throw InputError(source, element, "a THRConfigMsgPayload object", t.dump());
    for (const auto& [key, value] : t.items()) {
      static const std::set<std::string> known = {"rThrust_B",   "tHatThrust_B", "maxThrust",
                                                  "swirlTorque", "steadyIsp",    "label",
                                                  "MinOnTime",   "areaNozzle",   "thrusterMagDisp"};
      if (!known.count(key)) {
        throw InputError(source, element + "." + key,
                         "a THRConfigMsgPayload key (rThrust_B, tHatThrust_B, maxThrust, "
                         "swirlTorque) or steadyIsp, "
                         "label, MinOnTime, areaNozzle, thrusterMagDisp",
                         "\"" + key + "\"");
      }
    }
    for (const char* key : {"rThrust_B", "tHatThrust_B", "maxThrust"}) {
      if (!t.contains(key)) throw InputError(source, element + "." + key, "a value", "nothing");
    }
    const Eigen::Vector3d r = vector3(t["rThrust_B"], element + ".rThrust_B");
    const Eigen::Vector3d u = vector3(t["tHatThrust_B"], element + ".tHatThrust_B");
    if (!t["maxThrust"].is_number())
      throw InputError(source, element + ".maxThrust", "a number [N]", t["maxThrust"].dump());
    const double max = t["maxThrust"].get<double>();
    json entry = {{"max_thrust_N", max}, {"min_thrust_N", 0.0}};
    std::string id = std::to_string(k + 1);
    if (t.contains("label") && t["label"].is_string() && !t["label"].get<std::string>().empty()) {
      id = t["label"].get<std::string>();
    }
    entry["id"] = id;
    const double swirl = t.contains("swirlTorque") && t["swirlTorque"].is_number()
                             ? t["swirlTorque"].get<double>()
                             : 0.0;
    if (swirl != 0.0) {
      // A swirl torque about the thrust axis at full thrust: matrix form, its share per newton.
      if (u.squaredNorm() == 0.0)
        throw InputError(source, element + ".tHatThrust_B", "a non-zero direction", "(0, 0, 0)");
      const Eigen::Vector3d a = unit_direction(u);
      entry["torque_arm_m"] = internal::vector_json((r - c).cross(a) + (swirl / max) * a);
      entry["force_direction"] = internal::vector_json(a);
    } else {
      entry["position_m"] = internal::vector_json(r);
      entry["direction"] = internal::vector_json(u);
    }
    if (t.contains("steadyIsp") && t["steadyIsp"].is_number()) entry["isp_s"] = t["steadyIsp"];
    if (t.contains("MinOnTime") && t["MinOnTime"].is_number())
      entry["min_on_time_s"] = t["MinOnTime"];
    thrusters.push_back(entry);
    imported.thruster_element.push_back(element);
  }
  imported.key_names = {{"position_m", "rThrust_B"},     {"direction", "tHatThrust_B"},
                        {"max_thrust_N", "maxThrust"},   {"force_direction", "tHatThrust_B"},
                        {"torque_arm_m", "swirlTorque"}, {"isp_s", "steadyIsp"},
                        {"min_on_time_s", "MinOnTime"},  {"id", "label"},
                        {"center_of_mass_m", "r_BcB_B"}};
  imported.document = {
      {"format", kLayoutFormat},
      {"name", fs::path(source).stem().string()},
      {"description", "imported from the Basilisk THRArrayConfigMsgPayload dump " + source},
      {"center_of_mass_m", internal::vector_json(c)},
      {"thrusters", thrusters}};
  Layout layout = internal::build_layout(imported, source);
  for (const std::string& note : notes) layout.warnings.push_back(note);
  return layout;
}

// The Basilisk label of a thruster: its id when it fits Basilisk's 5 characters, else TH<k>.
std::string basilisk_label(const Thruster& t, int k) {
  return t.id.size() <= 5 ? t.id : "TH" + std::to_string(k + 1);
}

void require_geometric(const Layout& layout, const std::string& format) {
  internal::require_one_sided_geometric(layout, format, "geometric form",
                                        "the format's thrusters fire from 0 to their max");
}

std::string export_basilisk_json(const Layout& layout) {
  require_geometric(layout, "basilisk-json");
  json thrusters = json::array();
  for (int k = 0; k < layout.size(); ++k) {
    const Thruster& t = layout.thrusters[static_cast<std::size_t>(k)];
    json entry = {{"rThrust_B", internal::vector_json(*t.r_TB_B_m)},
                  {"tHatThrust_B", internal::vector_json(*t.u_T_B)},
                  {"maxThrust", t.max_thrust_N},
                  {"swirlTorque", 0.0},
                  {"label", basilisk_label(t, k)}};
    if (t.isp_s) entry["steadyIsp"] = *t.isp_s;
    if (t.min_on_time_s) entry["MinOnTime"] = *t.min_on_time_s;
    thrusters.push_back(entry);
  }
  const json dump = {{"numThrusters", layout.size()},
                     {"r_BcB_B", internal::vector_json(layout.center_of_mass_m)},
                     {"thrusters", thrusters}};
  return dump.dump(2) + "\n";
}

std::string export_basilisk_python(const Layout& layout) {
  require_geometric(layout, "basilisk");
  std::ostringstream out;
  out << "# Basilisk thruster set written by Thrustspace from layout \"" << layout.name << "\" ("
      << layout.size() << " thrusters).\n"
      << "# Positions [m] and unit force directions in the layout's body frame B; MaxThrust [N],\n"
      << "# steadyIsp [s]; the centre of mass the layout assumes is r_BcB_B below.\n"
      << "from Basilisk.utilities import simIncludeThruster\n"
      << "from Basilisk.simulation import thrusterDynamicEffector\n\n"
      << "thFactory = simIncludeThruster.thrusterFactory()\n";
  for (int k = 0; k < layout.size(); ++k) {
    const Thruster& t = layout.thrusters[static_cast<std::size_t>(k)];
    const Eigen::Vector3d& r = *t.r_TB_B_m;
    const Eigen::Vector3d& u = *t.u_T_B;
    out << "thFactory.create('Blank_Thruster', [" << exact_float(r.x()) << ", "
        << exact_float(r.y()) << ", " << exact_float(r.z()) << "], [" << exact_float(u.x()) << ", "
        << exact_float(u.y()) << ", " << exact_float(u.z())
        << "], MaxThrust=" << exact_float(t.max_thrust_N);
    if (t.isp_s) out << ", steadyIsp=" << exact_float(*t.isp_s);
    // Basilisk applies MinOnTime only with useMinPulseTime=True (create() zeroes it otherwise).
    if (t.min_on_time_s)
      out << ", MinOnTime=" << exact_float(*t.min_on_time_s) << ", useMinPulseTime=True";
    out << ", label='" << basilisk_label(t, k) << "')";
    if (basilisk_label(t, k) != t.id) out << "  # id " << t.id;
    out << "\n";
  }
  const Eigen::Vector3d& c = layout.center_of_mass_m;
  out << "\nr_BcB_B = [[" << exact_float(c.x()) << "], [" << exact_float(c.y()) << "], ["
      << exact_float(c.z()) << "]]  # scObject.hub.r_BcB_B\n"
      << "thrusterSet = thrusterDynamicEffector.ThrusterDynamicEffector()\n"
      << "# thFactory.addToSpacecraft(\"thrusters\", thrusterSet, scObject)\n";
  return out.str();
}

// Basilisk's thruster types (simIncludeThruster.thrusterFactory): max thrust [N], steady Isp [s];
// MaxThrust= / steadyIsp= in create() override them, as in Basilisk.
// MinOnTime [s] is the type's (create() sets 0.020 before the type's own), in force only with
// useMinPulseTime=True.
struct BasiliskType {
  const char* name;
  double max_thrust_N;
  double isp_s;
  double min_on_time_s;
};
constexpr BasiliskType kBasiliskTypes[] = {
    {"MOOG_Monarc_1", 0.9, 227.5, 0.020},     {"MOOG_Monarc_5", 4.5, 226.1, 0.020},
    {"MOOG_Monarc_22_6", 22.0, 229.5, 0.020}, {"MOOG_Monarc_22_12", 22.0, 228.1, 0.020},
    {"MOOG_Monarc_90LT", 90.0, 232.1, 0.020}, {"MOOG_Monarc_90HT", 116.0, 234.0, 0.010},
    {"MOOG_Monarc_445", 445.0, 234.0, 0.025}, {"TEST_Thruster", 0.9, 227.5, 0.020},
};
constexpr double kBasiliskDefaultMinOnTime_s = 0.020;

Layout import_basilisk_python(const std::string& text, const std::string& source) {
  static const std::regex number(R"(\s*([-+0-9.eE]+)\s*)");
  static const std::regex create(
      R"(\.create\(\s*['"]([^'"]*)['"]\s*,\s*\[([^\]]*)\]\s*,\s*\[([^\]]*)\]\s*((?:,\s*[A-Za-z]+\s*=\s*[^,)]+)*)\s*\))");
  static const std::regex keyword(R"(,\s*([A-Za-z]+)\s*=\s*([^,)]+))");
  static const std::regex com(
      R"(r_BcB_B\s*=\s*\[\[([^\]]*)\]\s*,\s*\[([^\]]*)\]\s*,\s*\[([^\]]*)\]\])");
  ImportedLayout imported;
  json thrusters = json::array();
  std::istringstream in(text);
  std::string line;
  int number_line = 0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  std::vector<std::string> notes;
  const auto parse = [&](const std::string& cell, const std::string& field) {
    char* end = nullptr;
    const std::string trimmed = std::regex_replace(cell, std::regex(R"(^\s+|\s+$)"), "");
    const double v = std::strtod(trimmed.c_str(), &end);
    if (trimmed.empty() || *end != '\0')
      throw InputError(source, field, "a number", "\"" + trimmed + "\"");
    return v;
  };
  const auto triple = [&](const std::string& list, const std::string& field) {
    std::vector<double> v;
    std::stringstream cells(list);
    std::string cell;
    while (std::getline(cells, cell, ',')) v.push_back(parse(cell, field));
    if (v.size() != 3)
      throw InputError(source, field, "3 numbers", std::to_string(v.size()) + " numbers");
    return Eigen::Vector3d(v[0], v[1], v[2]);
  };
  while (std::getline(in, line)) {
    ++number_line;
    check_line(line, number_line, source);
    std::string code = line.substr(0, line.find('#'));
    const std::string where = "line " + std::to_string(number_line);
    // A call continues over the following lines until its brackets close (Python's implicit
    // line joining), as multi-line create(...) calls are written.
    const auto open_brackets = [](const std::string& text) {
      long depth = 0;
      for (char ch : text) depth += (ch == '(' || ch == '[') - (ch == ')' || ch == ']');
      return depth;
    };
    const int first_line = number_line;
    while (open_brackets(code) > 0 && number_line - first_line < 50 && std::getline(in, line)) {
      ++number_line;
      check_line(line, number_line, source);
      code += " " + line.substr(0, line.find('#'));
    }
    line = code;
    std::smatch m;
    if (std::regex_search(code, m, com)) {
      c = {parse(m[1], where + ": r_BcB_B"), parse(m[2], where + ": r_BcB_B"),
           parse(m[3], where + ": r_BcB_B")};
      continue;
    }
    if (code.find(".create(") == std::string::npos) continue;
    if (!std::regex_search(code, m, create)) {
      throw InputError(source, where,
                       "thFactory.create('TYPE', [x, y, z], [dx, dy, dz], MaxThrust=..., ...)",
                       "\"" + line + "\"");
    }
    json entry = {{"position_m", internal::vector_json(triple(m[2], where + ": r_B"))},
                  {"direction", internal::vector_json(triple(m[3], where + ": tHat_B"))},
                  {"min_thrust_N", 0.0}};
    const std::string type = m[1];
    double min_on_time_s = kBasiliskDefaultMinOnTime_s;
    for (const BasiliskType& known : kBasiliskTypes) {
      if (type == known.name) {
        entry["max_thrust_N"] = known.max_thrust_N;
        entry["isp_s"] = known.isp_s;
        min_on_time_s = known.min_on_time_s;
      }
    }
    std::string id = std::to_string(thrusters.size() + 1);
    const std::string keywords = m[4];
    bool min_on_time_given = false, min_pulse = false;
    for (std::sregex_iterator k(keywords.begin(), keywords.end(), keyword), end; k != end; ++k) {
      const std::string key = (*k)[1], value = (*k)[2];
      const std::string bare = std::regex_replace(value, std::regex(R"(^\s+|\s+$)"), "");
      if (key == "MaxThrust") {
        entry["max_thrust_N"] = parse(value, where + ": MaxThrust");
      } else if (key == "steadyIsp") {
        entry["isp_s"] = parse(value, where + ": steadyIsp");
      } else if (key == "MinOnTime") {
        min_on_time_s = parse(value, where + ": MinOnTime");
        min_on_time_given = true;
      } else if (key == "useMinPulseTime") {
        if (bare != "True" && bare != "False")
          throw InputError(source, where + ": useMinPulseTime", "True or False",
                           "\"" + bare + "\"");
        min_pulse = bare == "True";
      } else if (key == "label") {
        id = std::regex_replace(value, std::regex(R"(^\s*['"]|['"]\s*$)"), "");
      }
    }
    if (min_pulse) {
      entry["min_on_time_s"] = min_on_time_s;
    } else if (min_on_time_given) {
      notes.push_back(where +
                      ": MinOnTime without useMinPulseTime=True, which Basilisk's create() "
                      "sets to 0; not read");
    }
    if (!entry.contains("max_thrust_N")) {
      throw InputError(
          source, where + ": MaxThrust",
          "MaxThrust=... or one of Basilisk's thruster types (MOOG_Monarc_1, ..., TEST_Thruster)",
          "type '" + type + "' without MaxThrust");
    }
    entry["id"] = id;
    thrusters.push_back(entry);
    imported.thruster_element.push_back(where);
  }
  if (thrusters.empty())
    throw InputError(source, "thFactory.create", "at least one thruster", "none");
  imported.key_names = {{"position_m", "r_B"},          {"direction", "tHat_B"},
                        {"max_thrust_N", "MaxThrust"},  {"isp_s", "steadyIsp"},
                        {"min_on_time_s", "MinOnTime"}, {"id", "label"}};
  imported.document = {{"format", kLayoutFormat},
                       {"name", fs::path(source).stem().string()},
                       {"description", "imported from the Basilisk snippet " + source},
                       {"center_of_mass_m", internal::vector_json(c)},
                       {"thrusters", thrusters}};
  Layout layout = internal::build_layout(imported, source);
  for (const std::string& note : notes) layout.warnings.push_back(note);
  return layout;
}

// ---- NASA 42 ---------------------------------------------------------------------------------

std::string export_42(const Layout& layout) {
  require_geometric(layout, "42");
  std::ostringstream out;
  const auto row = [&](const std::string& value, const std::string& comment) {
    std::string cell = value;
    if (cell.size() < 30) cell.resize(30, ' ');
    out << cell << " ! " << comment << "\n";
  };
  out << "************************* Thruster Parameters **************************\n";
  row(std::to_string(layout.size()), "Number of Thrusters");
  for (int k = 0; k < layout.size(); ++k) {
    const Thruster& t = layout.thrusters[static_cast<std::size_t>(k)];
    const Eigen::Vector3d& r = *t.r_TB_B_m;
    const Eigen::Vector3d& u = *t.u_T_B;
    out << "==============================  Thr " << k << "  =================================\n";
    row(exact(t.max_thrust_N), "Thrust Force (N)");
    row(exact(u.x()) + "  " + exact(u.y()) + "  " + exact(u.z()), "Thrust Axis");
    row(exact(r.x()) + "  " + exact(r.y()) + "  " + exact(r.z()), "Location in Body, m");
    row("0", "Body");
    row("0", "Flex Node Index");
  }
  return out.str();
}

Layout import_42(const std::string& text, const std::string& source) {
  std::vector<std::pair<int, std::string>> lines;  // (line number, text before '!')
  {
    std::istringstream in(text);
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      lines.emplace_back(number, line);
    }
  }
  std::size_t at = 0;
  while (at < lines.size() && lines[at].second.find("Thruster Parameters") == std::string::npos)
    ++at;
  if (at == lines.size())
    throw InputError(source, "Thruster Parameters", "42's thruster block", "nothing");
  const auto values = [&](std::size_t k) {
    const std::string& line = lines.at(k).second;
    return line.substr(0, line.find('!'));
  };
  const auto numbers = [&](std::size_t k, std::size_t count, const std::string& what) {
    if (k >= lines.size()) throw InputError(source, what, "a line", "the end of the file");
    std::istringstream in(values(k));
    std::vector<double> out;
    std::string cell;
    while (in >> cell) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (*end != '\0') {
        throw InputError(source, "line " + std::to_string(lines[k].first) + ": " + what, "numbers",
                         "\"" + cell + "\"");
      }
      out.push_back(v);
    }
    if (out.size() != count) {
      throw InputError(source, "line " + std::to_string(lines[k].first) + ": " + what,
                       std::to_string(count) + " number" + (count > 1 ? "s" : ""),
                       std::to_string(out.size()));
    }
    return out;
  };
  const double count = numbers(at + 1, 1, "Number of Thrusters")[0];
  if (!(count >= 1 && count <= kMaxThrusters && count == std::floor(count))) {
    throw InputError(source,
                     "line " + std::to_string(lines[at + 1].first) + ": Number of Thrusters",
                     "an integer >= 1", exact(count));
  }
  ImportedLayout imported;
  json thrusters = json::array();
  std::size_t k = at + 2;
  for (int t = 0; t < static_cast<int>(count); ++t) {
    if (k >= lines.size() || lines[k].second.find("Thr") == std::string::npos) {
      throw InputError(source, "Thr " + std::to_string(t),
                       "the thruster's header line (=== Thr " + std::to_string(t) + " ===)",
                       k < lines.size() ? "\"" + lines[k].second + "\"" : "the end of the file");
    }
    const std::string element = "Thr " + std::to_string(t);
    ++k;
    // Newer 42 files start with a mode line (PULSED / PROPORTIONAL) and locate thrusters by a
    // flex node of the body's node file: that form needs the node file, which is not read here.
    std::istringstream first(values(k));
    std::string word;
    first >> word;
    if (word == "PULSED" || word == "PROPORTIONAL") ++k;
    const double force = numbers(k++, 1, element + ": Thrust Force (N)")[0];
    const std::vector<double> axis = numbers(k++, 3, element + ": Thrust Axis");
    if (k < lines.size() && lines[k].second.find("Location") == std::string::npos) {
      throw InputError(
          source, "line " + std::to_string(lines[k].first) + ": " + element,
          "\"Location in Body, m\" (thrusters located by node need 42's node file, not read here)",
          "\"" + lines[k].second + "\"");
    }
    const std::vector<double> location = numbers(k++, 3, element + ": Location in Body, m");
    k += 2;  // Body, Flex Node Index
    thrusters.push_back({{"id", std::to_string(t)},
                         {"position_m", {location[0], location[1], location[2]}},
                         {"direction", {axis[0], axis[1], axis[2]}},
                         {"max_thrust_N", force},
                         {"min_thrust_N", 0.0}});
    imported.thruster_element.push_back(element);
  }
  imported.key_names = {{"position_m", "Location in Body"},
                        {"direction", "Thrust Axis"},
                        {"max_thrust_N", "Thrust Force"}};
  imported.document = {{"format", kLayoutFormat},
                       {"name", fs::path(source).stem().string()},
                       {"description", "imported from the 42 spacecraft file " + source},
                       {"thrusters", thrusters}};
  Layout layout = internal::build_layout(imported, source);
  layout.warnings.push_back(
      "42 gives no centre of mass in the thruster block: torques are about the body origin");
  return layout;
}

// ---- thrustspace-layout/1 --------------------------------------------------------------------

std::string export_thrustspace(const Layout& layout) {
  json document = {{"format", kLayoutFormat}, {"name", layout.name}};
  if (!layout.description.empty()) document["description"] = layout.description;
  document["center_of_mass_m"] = internal::vector_json(layout.center_of_mass_m);
  const Mission& m = layout.mission;
  json mission = json::object();
  if (m.duration_s) mission["duration_s"] = *m.duration_s;
  if (m.required_torque_Nm) mission["required_torque_Nm"] = *m.required_torque_Nm;
  if (m.required_force_N) mission["required_force_N"] = *m.required_force_N;
  if (m.target_reliability) mission["target_reliability"] = *m.target_reliability;
  if (m.redundancy_level) mission["redundancy_level"] = *m.redundancy_level;
  if (m.fault_tolerance) mission["fault_tolerance"] = *m.fault_tolerance;
  if (!mission.empty()) document["mission"] = mission;
  internal::add_spacecraft(document, layout);
  if (layout.spacecraft.mesh) document["spacecraft"]["mesh"] = *layout.spacecraft.mesh;
  json thrusters = json::array();
  for (const Thruster& t : layout.thrusters) {
    json entry = {{"id", t.id}};
    if (t.is_geometric()) {
      entry["position_m"] = internal::vector_json(*t.r_TB_B_m);
      entry["direction"] = internal::vector_json(*t.u_T_B);
    } else {
      entry["torque_arm_m"] = internal::vector_json(*t.torque_arm_m);
      if (t.u_T_B) entry["force_direction"] = internal::vector_json(*t.u_T_B);
    }
    entry["max_thrust_N"] = t.max_thrust_N;
    entry["min_thrust_N"] = t.min_thrust_N;
    if (t.isp_s) entry["isp_s"] = *t.isp_s;
    if (t.failure_rate_per_s) entry["failure_rate_per_s"] = *t.failure_rate_per_s;
    if (t.min_on_time_s) entry["min_on_time_s"] = *t.min_on_time_s;
    if (!t.failure_modes.empty()) {
      json modes = json::array();
      for (const ThrusterFailureMode& mode : t.failure_modes) {
        if (mode.failure_rate_per_s) {
          modes.push_back({{"mode", failure_mode_name(mode.mode)},
                           {"failure_rate_per_s", *mode.failure_rate_per_s}});
        } else {
          modes.push_back(failure_mode_name(mode.mode));
        }
      }
      entry["failure_modes"] = modes;
    }
    if (t.degraded_fraction) entry["degraded_fraction"] = *t.degraded_fraction;
    const ThrusterErrors& e = t.errors;
    const ThrusterErrors& base = layout.uncertainty.defaults;
    if (e.direction_error_deg != base.direction_error_deg ||
        e.thrust_error_fraction != base.thrust_error_fraction ||
        e.position_error_m != base.position_error_m) {
      entry["uncertainty"] = {{"direction_error_deg", e.direction_error_deg},
                              {"thrust_error_fraction", e.thrust_error_fraction}};
      if (t.is_geometric()) entry["uncertainty"]["position_error_m"] = e.position_error_m;
    }
    thrusters.push_back(entry);
  }
  document["thrusters"] = thrusters;
  const Uncertainty& u = layout.uncertainty;
  if (u.defaults.any() || u.center_of_mass_box_m.maxCoeff() > 0.0 ||
      !u.center_of_mass_path_m.empty()) {
    json uncertainty = {{"direction_error_deg", u.defaults.direction_error_deg},
                        {"thrust_error_fraction", u.defaults.thrust_error_fraction}};
    if (u.defaults.position_error_m > 0.0)
      uncertainty["position_error_m"] = u.defaults.position_error_m;
    if (u.center_of_mass_box_m.maxCoeff() > 0.0)
      uncertainty["center_of_mass_box_m"] = internal::vector_json(u.center_of_mass_box_m);
    if (!u.center_of_mass_path_m.empty()) {
      json path = json::array();
      for (const CenterOfMassPoint& point : u.center_of_mass_path_m)
        path.push_back(
            {{"t_s", point.t_s}, {"position_m", internal::vector_json(point.position_m)}});
      uncertainty["center_of_mass_path_m"] = path;
    }
    document["uncertainty"] = uncertainty;
  }
  const auto ids = [&](const std::vector<int>& indices) {
    json out = json::array();
    for (int i : indices) out.push_back(layout.thrusters[static_cast<std::size_t>(i)].id);
    return out;
  };
  if (!layout.failure_groups.empty()) {
    json groups = json::array();
    for (const FailureGroup& g : layout.failure_groups) {
      json group = {{"id", g.id}, {"kind", g.kind}, {"thrusters", ids(g.thrusters)}};
      if (g.failure_rate_per_s) group["failure_rate_per_s"] = *g.failure_rate_per_s;
      if (g.isolates) group["isolates"] = true;
      groups.push_back(group);
    }
    document["failure_groups"] = groups;
  }
  if (!layout.modes.empty()) {
    json modes = json::array();
    for (const InhibitMode& m : layout.modes) {
      json mode = {{"id", m.id}, {"inhibited", ids(m.inhibited)}};
      if (m.required_torque_Nm) mode["required_torque_Nm"] = *m.required_torque_Nm;
      modes.push_back(mode);
    }
    document["modes"] = modes;
  }
  return document.dump(2) + "\n";
}

}  // namespace

const std::vector<LayoutFormatInfo>& layout_formats() { return kFormats; }

const LayoutFormatInfo& format_info(LayoutFormat format) {
  for (const LayoutFormatInfo& f : kFormats) {
    if (f.format == format) return f;
  }
  return kFormats.front();
}

LayoutFormat parse_layout_format(const std::string& name, const std::string& source) {
  for (const LayoutFormatInfo& f : kFormats) {
    if (name == f.name) return f.format;
  }
  throw InputError(source, "", "one of " + format_names(), "\"" + name + "\"");
}

bool is_basilisk_dump(const std::string& text) {
  // A thrustspace layout always has its "format" key: the parse happens only for a likely dump.
  if (text.find("\"rThrust_B\"") == std::string::npos) return false;
  const json document = json::parse(text, nullptr, false);
  return document.is_object() && !document.contains("format") && document.contains("thrusters") &&
         document["thrusters"].is_array() && !document["thrusters"].empty() &&
         document["thrusters"][0].is_object() && document["thrusters"][0].contains("rThrust_B");
}

LayoutFormat format_of_path(const std::string& path, bool for_export) {
  const std::string extension = lowercase_extension(path);
  if (extension == ".json") {
    if (!for_export && fs::exists(path) && is_basilisk_dump(read_text_file(path))) {
      return LayoutFormat::kBasiliskJson;
    }
    return LayoutFormat::kThrustspace;
  }
  if (extension == ".txt") return LayoutFormat::kNasa42;
  for (const LayoutFormatInfo& f : kFormats) {
    if (extension == f.extensions) return f.format;
  }
  throw InputError(path, "",
                   "a file name ending in one of .json, .sdf, .urdf, .params, .lua, .py, .42 (or "
                   "the format named: " +
                       format_names() + ")",
                   extension.empty() ? "no extension" : "\"" + extension + "\"");
}

Layout import_layout_text(const std::string& text, const std::string& source, LayoutFormat format) {
  switch (format) {
    case LayoutFormat::kThrustspace:
      return layout_from_json_text(text, source, fs::path(source).parent_path().string());
    case LayoutFormat::kSdf:
      return internal::import_sdf(text, source);
    case LayoutFormat::kUrdf:
      return internal::import_urdf(text, source);
    case LayoutFormat::kPx4:
      return import_px4(text, source);
    case LayoutFormat::kArduPilot:
      return import_ardupilot(text, source);
    case LayoutFormat::kBasiliskJson:
      return import_basilisk_json(text, source);
    case LayoutFormat::kBasiliskPython:
      return import_basilisk_python(text, source);
    case LayoutFormat::kNasa42:
      return import_42(text, source);
  }
  throw InputError(source, "", "a known format", "another");
}

Layout import_layout(const std::string& path, LayoutFormat format) {
  return import_layout_text(read_text_file(path), path, format);
}

std::string export_layout(const Layout& layout, LayoutFormat format,
                          std::vector<std::string>* dropped) {
  std::vector<std::string> lost;
  std::string text;
  switch (format) {
    case LayoutFormat::kThrustspace:
      if (layout.body.vertices_m.rows() > 0 && !layout.spacecraft.mesh)
        lost.push_back("this writer: no place for the scene's body mesh (figures draw none)");
      text = export_thrustspace(layout);
      break;
    case LayoutFormat::kSdf:
      lost = internal::not_carried(layout, "SDF", true, true, false, false);
      text = internal::export_sdf(layout);
      break;
    case LayoutFormat::kUrdf:
      lost = internal::not_carried(layout, "URDF", true, true, false, false);
      text = internal::export_urdf(layout);
      break;
    case LayoutFormat::kPx4:
      lost = internal::not_carried(layout, "PX4's CA_ROTOR parameters", false, false, false, false);
      text = export_px4(layout);
      break;
    case LayoutFormat::kArduPilot:
      lost = internal::not_carried(layout, "ArduPilot's factor table", false, false, false, false);
      text = export_ardupilot(layout);
      break;
    case LayoutFormat::kBasiliskJson:
      lost = internal::not_carried(layout, "THRArrayConfigMsgPayload", true, false, false, true);
      text = export_basilisk_json(layout);
      break;
    case LayoutFormat::kBasiliskPython:
      lost = internal::not_carried(layout, "the Basilisk snippet", true, false, false, true);
      text = export_basilisk_python(layout);
      break;
    case LayoutFormat::kNasa42:
      lost = internal::not_carried(layout, "42's thruster block", false, false, false, false);
      if (layout.center_of_mass_m != Eigen::Vector3d::Zero()) {
        lost.push_back(
            "42's thruster block has no centre of mass: set the body's \"Location of mass center\" "
            "to (" +
            exact(layout.center_of_mass_m.x()) + ", " + exact(layout.center_of_mass_m.y()) + ", " +
            exact(layout.center_of_mass_m.z()) + ") m");
      }
      text = export_42(layout);
      break;
  }
  if (dropped) *dropped = lost;
  return text;
}

}  // namespace thrustspace::geom
