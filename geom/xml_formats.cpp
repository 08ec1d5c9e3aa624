// SDF and URDF thruster layouts (layouts/README.md "Other formats"): Gazebo's
// SpacecraftThrusterModel plugin convention, each thruster a link whose +z is the thrust direction,
// pushing from the link's origin, with the plugin's maxThrust; read with tinyxml2 (the only file
// that includes it).

#include <tinyxml2.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "geom/formats.h"
#include "geom/input_error.h"
#include "geom/internal/formats_common.h"
#include "geom/layout_json.h"

namespace thrustspace::geom::internal {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

constexpr const char* kPluginName = "gz::sim::systems::SpacecraftThrusterModel";
constexpr const char* kPluginFile = "gz-sim-spacecraft_thruster_model-system";
constexpr double kPi = 3.14159265358979323846;

std::string line_of(const XMLElement* e) { return "line " + std::to_string(e->GetLineNum()); }

// "line N <tag name="..">": where an element is, for messages.
std::string where(const XMLElement* e) {
  std::string out = line_of(e) + " <" + std::string(e->Name());
  if (const char* name = e->Attribute("name")) out += " name=\"" + std::string(name) + "\"";
  return out + ">";
}

void parse_document(XMLDocument& doc, const std::string& text, const std::string& source) {
  if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS) {
    throw InputError(source, "line " + std::to_string(doc.ErrorLineNum()), "well-formed XML",
                     doc.ErrorStr() ? doc.ErrorStr() : "a parse error");
  }
}

std::vector<double> numbers(const std::string& text, const std::string& source,
                            const std::string& field, std::size_t count_a,
                            std::size_t count_b = 0) {
  std::istringstream in(text);
  std::vector<double> out;
  std::string cell;
  while (in >> cell) {
    char* end = nullptr;
    const double v = std::strtod(cell.c_str(), &end);
    if (*end != '\0' || !std::isfinite(v))
      throw InputError(source, field, "finite numbers", "\"" + cell + "\"");
    out.push_back(v);
  }
  if (out.size() != count_a && (count_b == 0 || out.size() != count_b)) {
    throw InputError(source, field,
                     std::to_string(count_a) +
                         (count_b ? " or " + std::to_string(count_b) : std::string()) + " numbers",
                     std::to_string(out.size()) + " (\"" + text + "\")");
  }
  return out;
}

double number(const XMLElement* e, const std::string& source, const std::string& field) {
  return numbers(e->GetText() ? e->GetText() : "", source, field, 1)[0];
}

const XMLElement* child(const XMLElement* parent, const char* name, const std::string& source,
                        bool required) {
  const XMLElement* e = parent->FirstChildElement(name);
  if (!e && required)
    throw InputError(source, where(parent) + "/" + name, "an element <" + std::string(name) + ">",
                     "nothing");
  return e;
}

std::string text_of(const XMLElement* e) {
  std::string t = e && e->GetText() ? e->GetText() : "";
  const std::size_t a = t.find_first_not_of(" \t\r\n"), b = t.find_last_not_of(" \t\r\n");
  return a == std::string::npos ? "" : t.substr(a, b - a + 1);
}

bool is_thruster_plugin(const XMLElement* plugin) {
  const std::string name = plugin->Attribute("name") ? plugin->Attribute("name") : "";
  const std::string file = plugin->Attribute("filename") ? plugin->Attribute("filename") : "";
  return name.find("SpacecraftThrusterModel") != std::string::npos ||
         file.find("spacecraft_thruster_model") != std::string::npos ||
         file.find("spacecraft-thruster-model") != std::string::npos;
}

// An SDF <pose>: "x y z roll pitch yaw" (radians, or degrees with degrees="true"), or
// "x y z qx qy qz qw" with rotation_format="quat_xyzw".
Eigen::Isometry3d sdf_pose(const XMLElement* pose, const std::string& source) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (!pose) return t;
  const std::string field = where(pose);
  const std::string format =
      pose->Attribute("rotation_format") ? pose->Attribute("rotation_format") : "euler_rpy";
  const std::string text = text_of(pose);
  if (text.empty()) return t;
  if (format == "quat_xyzw") {
    const std::vector<double> v = numbers(text, source, field, 7);
    Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
    if (q.norm() == 0.0) throw InputError(source, field, "a non-zero quaternion", "(0, 0, 0, 0)");
    t.linear() = q.normalized().toRotationMatrix();
    t.translation() << v[0], v[1], v[2];
    return t;
  }
  if (format != "euler_rpy") {
    throw InputError(source, field + " rotation_format", "euler_rpy or quat_xyzw",
                     "\"" + format + "\"");
  }
  const std::vector<double> v = numbers(text, source, field, 6);
  const bool degrees =
      pose->Attribute("degrees") && std::string(pose->Attribute("degrees")) == "true";
  const double k = degrees ? kPi / 180.0 : 1.0;
  t.linear() = rotation_rpy(v[3] * k, v[4] * k, v[5] * k);
  t.translation() << v[0], v[1], v[2];
  return t;
}

// A URDF <origin xyz=".." rpy=".."/>.
Eigen::Isometry3d urdf_origin(const XMLElement* origin, const std::string& source) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (!origin) return t;
  const std::string field = where(origin);
  if (const char* xyz = origin->Attribute("xyz")) {
    const std::vector<double> v = numbers(xyz, source, field + " xyz", 3);
    t.translation() << v[0], v[1], v[2];
  }
  if (const char* rpy = origin->Attribute("rpy")) {
    const std::vector<double> v = numbers(rpy, source, field + " rpy", 3);
    t.linear() = rotation_rpy(v[0], v[1], v[2]);
  }
  return t;
}

struct Plugin {
  const XMLElement* element = nullptr;
  std::string link;
  double max_thrust = 0.0;
  std::optional<int> actuator;
  std::optional<double> isp, rate;
};

std::vector<Plugin> read_plugins(const std::vector<const XMLElement*>& plugins,
                                 const std::string& source) {
  std::vector<Plugin> out;
  for (const XMLElement* p : plugins) {
    Plugin plugin;
    plugin.element = p;
    plugin.link = text_of(child(p, "linkName", source, true));
    if (plugin.link.empty())
      throw InputError(source, where(p) + "/linkName", "the thruster's link name", "\"\"");
    plugin.max_thrust =
        number(child(p, "maxThrust", source, true), source, where(p) + "/maxThrust");
    if (const XMLElement* a = child(p, "actuatorNumber", source, false)) {
      const double v = number(a, source, where(p) + "/actuatorNumber");
      if (v < 0 || v != std::floor(v))
        throw InputError(source, where(p) + "/actuatorNumber", "an integer >= 0", exact(v));
      plugin.actuator = static_cast<int>(v);
    }
    if (const XMLElement* i = child(p, "isp_s", source, false))
      plugin.isp = number(i, source, where(p) + "/isp_s");
    if (const XMLElement* r = child(p, "failure_rate_per_s", source, false)) {
      plugin.rate = number(r, source, where(p) + "/failure_rate_per_s");
    }
    out.push_back(plugin);
  }
  // The actuator order when every plugin numbers itself (each number once), else file order.
  bool numbered = !out.empty();
  std::set<int> seen;
  for (const Plugin& p : out) numbered = numbered && p.actuator && seen.insert(*p.actuator).second;
  if (numbered) {
    std::stable_sort(out.begin(), out.end(),
                     [](const Plugin& a, const Plugin& b) { return *a.actuator < *b.actuator; });
  }
  return out;
}

struct Inertial {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  std::optional<double> mass;
  std::optional<Eigen::Matrix3d> inertia;
};

// The vehicle's mass properties from the base link's <inertial> (SDF: <pose>, <mass>, <inertia>
// with <ixx>.. children; URDF: <origin>, <mass value>, <inertia ixx=..>), in the body frame.
Inertial read_inertial(const XMLElement* link, const Eigen::Isometry3d& link_pose, bool urdf,
                       const std::string& source) {
  Inertial out;
  out.center = link_pose.translation();
  const XMLElement* inertial = link ? link->FirstChildElement("inertial") : nullptr;
  if (!inertial) return out;
  const Eigen::Isometry3d frame =
      link_pose * (urdf ? urdf_origin(inertial->FirstChildElement("origin"), source)
                        : sdf_pose(inertial->FirstChildElement("pose"), source));
  out.center = frame.translation();
  if (const XMLElement* mass = inertial->FirstChildElement("mass")) {
    if (urdf) {
      const char* value = mass->Attribute("value");
      if (!value) throw InputError(source, where(mass) + " value", "a mass [kg]", "nothing");
      out.mass = numbers(value, source, where(mass) + " value", 1)[0];
    } else {
      out.mass = number(mass, source, where(mass));
    }
  }
  if (const XMLElement* inertia = inertial->FirstChildElement("inertia")) {
    const auto get = [&](const char* key) {
      if (urdf) {
        const char* value = inertia->Attribute(key);
        return value ? numbers(value, source, where(inertia) + " " + key, 1)[0] : 0.0;
      }
      const XMLElement* e = inertia->FirstChildElement(key);
      return e ? number(e, source, where(e)) : 0.0;
    };
    Eigen::Matrix3d i;
    i << get("ixx"), get("ixy"), get("ixz"), get("ixy"), get("iyy"), get("iyz"), get("ixz"),
        get("iyz"), get("izz");
    const Eigen::Matrix3d r = frame.linear();
    out.inertia = r * i * r.transpose();
  }
  return out;
}

Layout assemble(const std::string& name, const std::string& format,
                const std::vector<Plugin>& plugins,
                const std::function<Eigen::Isometry3d(const Plugin&)>& pose_of,
                const Inertial& inertial, bool has_inertial, const std::string& source) {
  ImportedLayout imported;
  json thrusters = json::array();
  // Ids: the link names, less a common "thruster_" prefix (as this exporter writes them) when what
  // is left is still unique.
  std::set<std::string> stripped;
  bool strip = true;
  for (const Plugin& p : plugins) {
    strip = strip && p.link.rfind("thruster_", 0) == 0 && p.link.size() > 9 &&
            stripped.insert(p.link.substr(9)).second;
  }
  for (const Plugin& p : plugins) {
    const Eigen::Isometry3d pose = pose_of(p);
    json t = {{"id", strip ? p.link.substr(9) : p.link},
              {"position_m", vector_json(pose.translation())},
              {"direction", vector_json(pose.linear().col(2))},
              {"max_thrust_N", p.max_thrust},
              {"min_thrust_N", 0.0}};
    if (p.isp) t["isp_s"] = *p.isp;
    if (p.rate) t["failure_rate_per_s"] = *p.rate;
    thrusters.push_back(t);
    imported.thruster_element.push_back(where(p.element));
  }
  imported.key_names = {{"id", "linkName"},
                        {"max_thrust_N", "maxThrust"},
                        {"position_m", "linkName (its pose)"},
                        {"direction", "linkName (its pose)"},
                        {"isp_s", "isp_s"},
                        {"spacecraft.mass_kg", "base link <inertial> mass"},
                        {"spacecraft.inertia_kgm2", "base link <inertial> inertia"}};
  imported.document = {{"format", kLayoutFormat},
                       {"name", name},
                       {"description", "imported from the " + format + " file " + source},
                       {"center_of_mass_m", vector_json(inertial.center)},
                       {"thrusters", thrusters}};
  json spacecraft = json::object();
  if (inertial.mass) spacecraft["mass_kg"] = *inertial.mass;
  if (inertial.inertia) {
    const Eigen::Matrix3d& i = *inertial.inertia;
    spacecraft["inertia_kgm2"] =
        json::array({vector_json(i.row(0).transpose()), vector_json(i.row(1).transpose()),
                     vector_json(i.row(2).transpose())});
  }
  if (!spacecraft.empty()) imported.document["spacecraft"] = spacecraft;
  Layout layout = build_layout(imported, source);
  if (!has_inertial) {
    layout.warnings.push_back(
        "the thrusters' parent link has no <inertial>: torques are about its origin");
  }
  return layout;
}

}  // namespace

Layout import_sdf(const std::string& text, const std::string& source) {
  XMLDocument doc;
  parse_document(doc, text, source);
  const XMLElement* root = doc.RootElement();
  if (!root || std::string(root->Name()) != "sdf") {
    throw InputError(source, root ? where(root) : "", "an <sdf> document",
                     root ? "<" + std::string(root->Name()) + ">" : "nothing");
  }
  // The first model (at the top or in a world) with thruster plugins.
  const XMLElement* model = nullptr;
  std::vector<const XMLElement*> plugins;
  std::function<void(const XMLElement*)> search = [&](const XMLElement* parent) {
    for (const XMLElement* e = parent->FirstChildElement(); e && !model;
         e = e->NextSiblingElement()) {
      const std::string tag = e->Name();
      if (tag == "model") {
        std::vector<const XMLElement*> found;
        for (const XMLElement* p = e->FirstChildElement("plugin"); p;
             p = p->NextSiblingElement("plugin")) {
          if (is_thruster_plugin(p)) found.push_back(p);
        }
        if (!found.empty()) {
          model = e;
          plugins = found;
        }
      } else if (tag == "world") {
        search(e);
      }
    }
  };
  search(root);
  if (!model) {
    throw InputError(source, "<model>",
                     std::string("a model with ") + kPluginName + " plugins (one per thruster)",
                     "none");
  }
  // Frames: links (relative to the model unless relative_to), joints (to their child link),
  // explicit <frame>s (to what they are attached to).
  struct Frame {
    const XMLElement* element;
    const XMLElement* pose;
    std::string relative_to;
  };
  std::map<std::string, Frame> frames;
  std::map<std::string, std::string> parent_of_link;  // child link -> parent link (joints)
  std::map<std::string, const XMLElement*> links;
  for (const XMLElement* e = model->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string tag = e->Name();
    if (tag != "link" && tag != "joint" && tag != "frame") continue;
    const char* name = e->Attribute("name");
    if (!name) throw InputError(source, where(e), "a name attribute", "nothing");
    const XMLElement* pose = e->FirstChildElement("pose");
    std::string relative_to =
        pose && pose->Attribute("relative_to") ? pose->Attribute("relative_to") : "";
    if (relative_to.empty()) {
      if (tag == "joint") relative_to = text_of(child(e, "child", source, true));
      if (tag == "frame" && e->Attribute("attached_to")) relative_to = e->Attribute("attached_to");
    }
    if (!frames.emplace(name, Frame{e, pose, relative_to}).second) {
      throw InputError(source, where(e), "a frame name used once in the model",
                       "\"" + std::string(name) + "\" again");
    }
    if (tag == "link") links[name] = e;
    if (tag == "joint")
      parent_of_link[text_of(child(e, "child", source, true))] =
          text_of(child(e, "parent", source, true));
  }
  std::map<std::string, Eigen::Isometry3d> resolved;
  std::set<std::string> visiting;
  std::function<Eigen::Isometry3d(const std::string&, const std::string&)> resolve =
      [&](const std::string& name, const std::string& asked_by) -> Eigen::Isometry3d {
    if (name.empty() || name == "__model__") return Eigen::Isometry3d::Identity();
    if (const auto done = resolved.find(name); done != resolved.end()) return done->second;
    const auto it = frames.find(name);
    if (it == frames.end())
      throw InputError(source, asked_by, "the name of a link, joint or frame of the model",
                       "\"" + name + "\"");
    if (!visiting.insert(name).second)
      throw InputError(source, where(it->second.element), "poses without a cycle",
                       "a cycle through \"" + name + "\"");
    const Eigen::Isometry3d pose = resolve(it->second.relative_to, where(it->second.element)) *
                                   sdf_pose(it->second.pose, source);
    visiting.erase(name);
    resolved[name] = pose;
    return pose;
  };
  const std::vector<Plugin> thrusters = read_plugins(plugins, source);
  std::set<std::string> parents;
  for (const Plugin& p : thrusters) {
    if (!links.count(p.link))
      throw InputError(source, where(p.element) + "/linkName", "the name of a link of the model",
                       "\"" + p.link + "\"");
    const auto parent = parent_of_link.find(p.link);
    parents.insert(parent == parent_of_link.end() ? "" : parent->second);
  }
  const std::string base = parents.size() == 1 ? *parents.begin() : "";
  const XMLElement* base_link = links.count(base) ? links[base] : nullptr;
  const Inertial inertial = read_inertial(
      base_link, base_link ? resolve(base, "base link") : Eigen::Isometry3d::Identity(), false,
      source);
  const char* name = model->Attribute("name");
  return assemble(
      name ? name : fs::path(source).stem().string(), "SDF", thrusters,
      [&](const Plugin& p) { return resolve(p.link, where(p.element)); }, inertial,
      base_link && base_link->FirstChildElement("inertial"), source);
}

Layout import_urdf(const std::string& text, const std::string& source) {
  XMLDocument doc;
  parse_document(doc, text, source);
  const XMLElement* robot = doc.RootElement();
  if (!robot || std::string(robot->Name()) != "robot") {
    throw InputError(source, robot ? where(robot) : "", "a <robot> document",
                     robot ? "<" + std::string(robot->Name()) + ">" : "nothing");
  }
  std::map<std::string, const XMLElement*> links;
  struct Joint {
    const XMLElement* element;
    std::string parent;
    Eigen::Isometry3d origin;
  };
  std::map<std::string, Joint> joint_to;  // child link -> its joint
  std::vector<const XMLElement*> plugins;
  for (const XMLElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string tag = e->Name();
    if (tag == "link") {
      const char* name = e->Attribute("name");
      if (!name) throw InputError(source, where(e), "a name attribute", "nothing");
      links[name] = e;
    } else if (tag == "joint") {
      const XMLElement* parent = child(e, "parent", source, true);
      const XMLElement* kid = child(e, "child", source, true);
      if (!parent->Attribute("link") || !kid->Attribute("link")) {
        throw InputError(source, where(e), "<parent link=\"..\"/> and <child link=\"..\"/>",
                         "an element without link");
      }
      if (!joint_to
               .emplace(kid->Attribute("link"),
                        Joint{e, parent->Attribute("link"),
                              urdf_origin(e->FirstChildElement("origin"), source)})
               .second) {
        throw InputError(source, where(e), "one joint per child link (a tree)",
                         "a second joint to \"" + std::string(kid->Attribute("link")) + "\"");
      }
    } else if (tag == "gazebo") {
      for (const XMLElement* p = e->FirstChildElement("plugin"); p;
           p = p->NextSiblingElement("plugin")) {
        if (is_thruster_plugin(p)) plugins.push_back(p);
      }
    }
  }
  if (plugins.empty()) {
    throw InputError(
        source, "<gazebo>",
        std::string("<gazebo> blocks with ") + kPluginName + " plugins (one per thruster)", "none");
  }
  // The body frame is the root link's (the one that is no joint's child).
  std::string root;
  for (const auto& [name, element] : links) {
    if (!joint_to.count(name)) {
      if (!root.empty())
        throw InputError(source, where(element), "one root link",
                         "roots \"" + root + "\" and \"" + name + "\"");
      root = name;
    }
  }
  std::function<Eigen::Isometry3d(const std::string&, int)> pose =
      [&](const std::string& link, int depth) -> Eigen::Isometry3d {
    const auto j = joint_to.find(link);
    if (j == joint_to.end()) return Eigen::Isometry3d::Identity();
    if (depth > static_cast<int>(links.size()))
      throw InputError(source, where(j->second.element), "joints without a cycle", "a cycle");
    return pose(j->second.parent, depth + 1) * j->second.origin;
  };
  const std::vector<Plugin> thrusters = read_plugins(plugins, source);
  for (const Plugin& p : thrusters) {
    if (!links.count(p.link))
      throw InputError(source, where(p.element) + "/linkName", "the name of a link of the robot",
                       "\"" + p.link + "\"");
  }
  const XMLElement* base = links.count(root) ? links[root] : nullptr;
  const Inertial inertial = read_inertial(base, Eigen::Isometry3d::Identity(), true, source);
  const char* name = robot->Attribute("name");
  return assemble(
      name ? name : fs::path(source).stem().string(), "URDF", thrusters,
      [&](const Plugin& p) { return pose(p.link, 0); }, inertial,
      base && base->FirstChildElement("inertial"), source);
}

namespace {

void require_plugin_thrusters(const Layout& layout, const std::string& format) {
  require_one_sided_geometric(layout, format, "a link has a pose",
                              "the plugin fires from 0 to maxThrust");
}

std::string triple(const Eigen::Vector3d& v) {
  return exact(v.x()) + " " + exact(v.y()) + " " + exact(v.z());
}

std::string link_name(const Thruster& t) { return "thruster_" + t.id; }

void plugin_block(std::ostringstream& out, const Layout& layout, int k, const std::string& indent) {
  const Thruster& t = layout.thrusters[static_cast<std::size_t>(k)];
  out << indent << "<plugin filename=\"" << kPluginFile << "\" name=\"" << kPluginName << "\">\n"
      << indent << "  <jointName>" << link_name(t) << "_joint</jointName>\n"
      << indent << "  <linkName>" << link_name(t) << "</linkName>\n"
      << indent << "  <actuatorNumber>" << k << "</actuatorNumber>\n"
      << indent << "  <dutyCycleFrequency>10</dutyCycleFrequency>\n"
      << indent << "  <maxThrust>" << exact(t.max_thrust_N) << "</maxThrust>\n"
      << indent << "  <commandSubTopic>command/motor_speed</commandSubTopic>\n";
  if (t.isp_s) out << indent << "  <isp_s>" << exact(*t.isp_s) << "</isp_s>\n";
  if (t.failure_rate_per_s)
    out << indent << "  <failure_rate_per_s>" << exact(*t.failure_rate_per_s)
        << "</failure_rate_per_s>\n";
  out << indent << "</plugin>\n";
}

std::string xml_escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

}  // namespace

std::string export_sdf(const Layout& layout) {
  require_plugin_thrusters(layout, "sdf");
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n<!-- Written by Thrustspace from layout \""
      << xml_escape(layout.name)
      << "\": each thruster a link on a fixed joint, pushing along the link's +z from its origin\n"
      << "     (Gazebo's SpacecraftThrusterModel); base_link's inertial is the vehicle's. -->\n"
      << "<sdf version=\"1.9\">\n  <model name=\"" << xml_escape(layout.name) << "\">\n"
      << "    <link name=\"base_link\">\n      <inertial>\n        <pose>"
      << triple(layout.center_of_mass_m) << " 0 0 0</pose>\n";
  if (layout.spacecraft.mass_kg)
    out << "        <mass>" << exact(*layout.spacecraft.mass_kg) << "</mass>\n";
  if (layout.spacecraft.inertia_kgm2) {
    const Eigen::Matrix3d& i = *layout.spacecraft.inertia_kgm2;
    out << "        <inertia><ixx>" << exact(i(0, 0)) << "</ixx><ixy>" << exact(i(0, 1))
        << "</ixy><ixz>" << exact(i(0, 2)) << "</ixz><iyy>" << exact(i(1, 1)) << "</iyy><iyz>"
        << exact(i(1, 2)) << "</iyz><izz>" << exact(i(2, 2)) << "</izz></inertia>\n";
  }
  out << "      </inertial>\n    </link>\n";
  for (int k = 0; k < layout.size(); ++k) {
    const Thruster& t = layout.thrusters[static_cast<std::size_t>(k)];
    const Eigen::Vector3d rpy = rpy_of_axis(*t.u_T_B);
    out << "    <link name=\"" << link_name(t) << "\">\n      <pose relative_to=\"base_link\">"
        << triple(*t.r_TB_B_m) << " " << triple(rpy) << "</pose>\n"
        << "      "
           "<inertial><mass>1e-06</mass><inertia><ixx>1e-12</ixx><iyy>1e-12</iyy><izz>1e-12</izz></"
           "inertia></inertial>\n"
        << "    </link>\n    <joint name=\"" << link_name(t)
        << "_joint\" type=\"fixed\">\n      <pose>0 0 0 0 0 0</pose>\n"
        << "      <parent>base_link</parent>\n      <child>" << link_name(t)
        << "</child>\n    </joint>\n";
  }
  for (int k = 0; k < layout.size(); ++k) plugin_block(out, layout, k, "    ");
  out << "  </model>\n</sdf>\n";
  return out.str();
}

std::string export_urdf(const Layout& layout) {
  require_plugin_thrusters(layout, "urdf");
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n<!-- Written by Thrustspace from layout \""
      << xml_escape(layout.name)
      << "\": each thruster a link on a fixed joint, pushing along the link's +z from its origin\n"
      << "     (Gazebo's SpacecraftThrusterModel in <gazebo> blocks); base_link's inertial is the "
         "vehicle's. -->\n"
      << "<robot name=\"" << xml_escape(layout.name)
      << "\">\n  <link name=\"base_link\">\n    <inertial>\n"
      << "      <origin xyz=\"" << triple(layout.center_of_mass_m) << "\" rpy=\"0 0 0\"/>\n";
  if (layout.spacecraft.mass_kg)
    out << "      <mass value=\"" << exact(*layout.spacecraft.mass_kg) << "\"/>\n";
  if (layout.spacecraft.inertia_kgm2) {
    const Eigen::Matrix3d& i = *layout.spacecraft.inertia_kgm2;
    out << "      <inertia ixx=\"" << exact(i(0, 0)) << "\" ixy=\"" << exact(i(0, 1)) << "\" ixz=\""
        << exact(i(0, 2)) << "\" iyy=\"" << exact(i(1, 1)) << "\" iyz=\"" << exact(i(1, 2))
        << "\" izz=\"" << exact(i(2, 2)) << "\"/>\n";
  }
  out << "    </inertial>\n  </link>\n";
  for (int k = 0; k < layout.size(); ++k) {
    const Thruster& t = layout.thrusters[static_cast<std::size_t>(k)];
    out << "  <link name=\"" << link_name(t) << "\"/>\n  <joint name=\"" << link_name(t)
        << "_joint\" type=\"fixed\">\n"
        << "    <parent link=\"base_link\"/>\n    <child link=\"" << link_name(t)
        << "\"/>\n    <origin xyz=\"" << triple(*t.r_TB_B_m) << "\" rpy=\""
        << triple(rpy_of_axis(*t.u_T_B)) << "\"/>\n  </joint>\n";
  }
  for (int k = 0; k < layout.size(); ++k) {
    out << "  <gazebo>\n";
    plugin_block(out, layout, k, "    ");
    out << "  </gazebo>\n";
  }
  out << "</robot>\n";
  return out.str();
}

}  // namespace thrustspace::geom::internal
