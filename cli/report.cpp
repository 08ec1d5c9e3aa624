#include "cli/report.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "alloc/compare.h"
#include "alloc/sim/dp_policy.h"
#include "alloc/sim/failure_sweep.h"
#include "alloc/sim/scenario.h"
#include "alloc/sim/simulation.h"
#include "alloc/sim/six_dof.h"
#include "alloc/sim/six_dof_scenario.h"
#include "cli/json_util.h"
#include "cli/layout_options.h"
#include "cli/output_folder.h"
#include "cli/present/allocators.h"
#include "cli/present/figures.h"
#include "cli/present/plots.h"
#include "cli/present/pure.h"
#include "cli/present/robust.h"
#include "cli/progress.h"
#include "cli/shared_options.h"
#include "cli/simulate.h"
#include "cli/simulate_6dof.h"
#include "cli/simulation_outputs.h"
#include "geom/algebraic_feasibility.h"
#include "geom/attainable_set.h"
#include "geom/audit.h"
#include "geom/event_audit.h"
#include "geom/failure_events.h"
#include "geom/input_error.h"
#include "reliability/layout_reliability.h"
#include "render/scene3d.h"
#include "render/web_viewer.h"

namespace thrustspace::cli {
namespace {

using nlohmann::json;

std::string Fixed(double v, int digits = 6) { return geom::format_number(v, digits); }

// "x" for an exact value, "[lower, upper]" for a bracket.
std::string Bracketed(double lower, double upper, int digits) {
  return lower == upper ? Fixed(lower, digits)
                        : "[" + Fixed(lower, digits) + ", " + Fixed(upper, digits) + "]";
}

// The shortest text that reads back as `v` (a flag value in a command line).
std::string Exact(double v) {
  for (int digits = 1; digits < 17; ++digits) {
    const std::string text = geom::format_number(v, digits);
    if (std::strtod(text.c_str(), nullptr) == v) return text;
  }
  return geom::format_number(v, 17);
}

// A figure: the PNG, and for a 3-D one the scene file its interactive viewer draws.
struct Figure {
  std::string file;  // PNG, or empty when only the interactive view exists (no OSMesa)
  std::string caption;
  std::string command;  // the command that draws this figure alone
  std::string scene;    // viewer id, empty for a 2-D plot or when three.js is missing
  std::string scene_file;
};

// What the report found, section by section, as Markdown (the HTML is rendered from the same rows).
struct Section {
  std::string title;
  std::vector<std::string> paragraphs;          // plain text
  std::vector<std::vector<std::string>> table;  // first row: header
  std::vector<Figure> figures;
};

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// One line of the summary at the top: a verdict, whether it is met (empty: nothing was asked),
// what was found, and the section that shows it.
struct Verdict {
  std::string name;
  std::optional<bool> met;
  std::string detail;
  std::string section;   // the section's title (its anchor is derived from it)
  bool assessed = true;  // false: the report could not decide it (`detail` says why)
};

// A section's anchor: its title in lower case, letters and digits, words joined by '-'.
std::string Anchor(const std::string& title) {
  std::string out;
  for (unsigned char c : title) {
    if (std::isalnum(c)) {
      out += static_cast<char>(std::tolower(c));
    } else if (!out.empty() && out.back() != '-') {
      out += '-';
    }
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out;
}

const char* MetText(const Verdict& v) {
  return !v.assessed ? "not assessed" : !v.met ? "no requirement" : *v.met ? "met" : "NOT met";
}

const char* MetClass(const Verdict& v) {
  return !v.assessed || !v.met ? "no-requirement" : *v.met ? "met" : "not-met";
}

std::string Markdown(const std::string& title, const std::vector<Verdict>& verdicts,
                     const std::vector<Section>& sections) {
  std::ostringstream md;
  md << "# " << title << "\n\n";
  if (!verdicts.empty()) {
    md << "| verdict | | found | section |\n|---|---|---|---|\n";
    for (const Verdict& v : verdicts) {
      md << "| " << v.name << " | " << MetText(v) << " | " << v.detail << " | [" << v.section
         << "](#" << Anchor(v.section) << ") |\n";
    }
    md << "\n";
  }
  for (const Section& s : sections) {
    md << "## " << s.title << "\n\n";
    for (const std::string& p : s.paragraphs) md << p << "\n\n";
    if (!s.table.empty()) {
      for (std::size_t r = 0; r < s.table.size(); ++r) {
        md << "|";
        for (const std::string& cell : s.table[r]) md << " " << cell << " |";
        md << "\n";
        if (r == 0) {
          md << "|";
          for (std::size_t c = 0; c < s.table[0].size(); ++c) md << "---|";
          md << "\n";
        }
      }
      md << "\n";
    }
    for (const Figure& f : s.figures) {
      if (!f.file.empty()) md << "![" << f.caption << "](" << f.file << ")\n\n";
      if (!f.command.empty()) md << "`" << f.command << "`\n\n";
      if (!f.scene.empty()) {
        md << "(" << (f.file.empty() ? f.caption + " - " : "")
           << "interactive in report.html: " << f.scene_file << ")\n\n";
      }
    }
  }
  return md.str();
}

std::string Html(const std::string& title, const std::vector<Verdict>& verdicts,
                 const std::vector<Section>& sections) {
  std::ostringstream h;
  std::vector<std::string> scenes;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>"
    << Escape(title) << "</title>\n<style>\n"
    << "body{font-family:'DejaVu Sans',sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;"
       "color:#222}\n"
    << "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:.3em .6em;"
       "text-align:right}th{background:#eef}\n"
    << "figure{margin:1em 0}img{max-width:100%;border:1px solid #ddd}figcaption{font-size:.9em;"
       "color:#555}\n"
    << ".fig3d{display:flex;flex-wrap:wrap;gap:1em;align-items:flex-start}"
       ".fig3d img{width:480px}.fig3d figcaption{flex-basis:100%}"
       ".viewer{flex:1 1 480px;min-width:280px;max-width:560px}"
       ".viewer canvas{border:1px solid #ddd;display:block;cursor:grab}"
       ".viewer-label{position:absolute;font-size:12px;white-space:nowrap;pointer-events:none}"
       ".viewer-axis{font-style:italic}"
       ".viewer-controls{font-size:.85em;margin:.3em 0}.viewer-controls label{margin-right:1em;"
       "display:inline-block}.viewer-swatch{display:inline-block;width:.9em;height:.9em;"
       "margin:0 .3em;vertical-align:middle;border:1px solid #888}"
       ".viewer-message{color:#a33;font-size:.9em}\n"
    << ".summary{width:100%;max-width:900px}.summary td,.summary th{text-align:left}"
       ".summary td:nth-child(2){font-weight:bold;white-space:nowrap}"
       ".met{background:#d9f2df;color:#0b5d1e}.not-met{background:#fbdad7;color:#8c1a10}"
       ".no-requirement{background:#eee;color:#444}"
       "@media (max-width:640px){body{margin:.5em auto}.summary td,.summary th{display:block;"
       "border:0;padding:.15em .4em}.summary tr{display:block;border:1px solid #bbb;margin:.4em 0}"
       ".summary tr:first-child{display:none}table{display:block;overflow-x:auto}"
       ".fig3d img{width:100%}}\n</style>\n</head>\n<body>\n<h1>"
    << Escape(title) << "</h1>\n";
  if (!verdicts.empty()) {
    h << "<table class=\"summary\" id=\"summary\">\n<tr><th>verdict</th><th></th><th>found</th>"
         "<th>section</th></tr>\n";
    for (const Verdict& v : verdicts) {
      h << "<tr class=\"" << MetClass(v) << "\"><td>" << Escape(v.name) << "</td><td>" << MetText(v)
        << "</td><td>" << Escape(v.detail) << "</td><td><a href=\"#" << Anchor(v.section) << "\">"
        << Escape(v.section) << "</a></td></tr>\n";
    }
    h << "</table>\n";
  }
  for (const Section& s : sections) {
    h << "<h2 id=\"" << Anchor(s.title) << "\">" << Escape(s.title) << "</h2>\n";
    for (const std::string& p : s.paragraphs) h << "<p>" << Escape(p) << "</p>\n";
    if (!s.table.empty()) {
      h << "<table>\n";
      for (std::size_t r = 0; r < s.table.size(); ++r) {
        h << "<tr>";
        for (const std::string& cell : s.table[r]) {
          h << (r == 0 ? "<th>" : "<td>") << Escape(cell) << (r == 0 ? "</th>" : "</td>");
        }
        h << "</tr>\n";
      }
      h << "</table>\n";
    }
    for (const Figure& f : s.figures) {
      h << (f.scene.empty() ? "<figure>" : "<figure class=\"fig3d\">");
      if (!f.file.empty()) {
        h << "<img src=\"" << Escape(f.file) << "\" alt=\"" << Escape(f.caption) << "\">";
      }
      if (!f.scene.empty()) {
        h << "<div class=\"viewer\" data-scene=\"" << Escape(f.scene) << "\" data-src=\""
          << Escape(f.scene_file) << "\"></div>";
        scenes.push_back(f.scene_file);
      }
      h << "<figcaption>" << Escape(f.caption)
        << (f.scene.empty() ? "" : " Drag to turn, wheel to zoom; the boxes show and hide parts.");
      if (!f.command.empty()) h << "<br>Alone: <code>" << Escape(f.command) << "</code>";
      h << "</figcaption></figure>\n";
    }
  }
  if (!scenes.empty()) {
    // The viewer first (it defines thrustspace.scene), then the scenes; a missing scene file is
    // said in its viewer, not an error of the page.
    h << "<script src=\"three.min.js\"></script>\n<script src=\"OrbitControls.js\"></script>\n"
         "<script src=\"viewer.js\"></script>\n";
    for (const std::string& file : scenes)
      h << "<script src=\"" << Escape(file) << "\"></script>\n";
  }
  // A self-check for headless browsers: after loading, the body says how many images decoded.
  h << "<script>window.addEventListener('load',function(){var i=document.images,n=0;"
       "for(var k=0;k<i.length;++k)if(i[k].complete&&i[k].naturalWidth>0)++n;"
       "document.body.setAttribute('data-images-loaded',n+'/'+i.length);});</script>\n";
  h << "</body>\n</html>\n";
  return h.str();
}

void Step(const std::string& what) { ProgressStep("report", what); }

// The layout without the given thrusters: what the report studies under --fail (ids are kept, so
// every list of ids means the same thrusters).
geom::Layout WithoutThrusters(const geom::Layout& layout, const std::vector<int>& failed) {
  return geom::layout_without_thrusters(layout, failed);
}

// The 6-D analyses (wrench set, pure sets and their coupling figures) grow as C(n, 5) facets: a
// report runs them for at most this many thrusters, and says how to run them alone beyond.
constexpr int kReportWrenchThrusters = 24;

std::string SkippedWrench(const std::string& what, const std::string& command) {
  return "Skipped in the report: " + what + " for more than " +
         std::to_string(kReportWrenchThrusters) +
         " thrusters (6-D, C(n, 5) facets). Alone: thrustspace " + command + ".";
}

// What every section of the report shares: the layout, the folder being written, the JSON, the
// 3-D renderer (null without OSMesa) and the verdicts met so far.
struct ReportContext {
  const geom::Layout& layout;
  OutputFolder& folder;
  json& report;
  std::vector<std::string>& figures;
  std::unique_ptr<render::Renderer3d> renderer;
  render::View3d iso;
  int width = 0, height = 0;
  std::optional<double> sphere;  // torque space: --sphere, else the mission's
  std::string sphere_flag;       // " --sphere R" when it came from the flag, else ""
  std::vector<int> failed;       // --fail, indices of `layout`: off
  std::vector<int> stuck_on;     // --fail's stuck-on jets (indices of `layout`)
  std::vector<int> degraded;     // --fail's degraded jets: their bounds already scaled in `layout`
  const ReportOptions& options;
  const geom::Layout& drawn;  // the layout as loaded (the simulations apply --fail themselves)
  bool all_met = true;        // every verdict stated (redundancy, reliability target, simulation)
  // The layout the failure analyses run on: `layout` minus `failed` (the stuck jets stay, held on).
  geom::Layout remaining = WithoutThrusters(layout, failed);
  int n = remaining.size();
  std::vector<int> stuck_remaining = RemainingIndices(stuck_on);  // indices of `remaining`
  bool viewers = false;               // three.js found: 3-D figures are interactive too
  std::string viewer_skipped{};       // why not
  std::vector<std::string> scenes{};  // scene files written
  std::vector<Verdict> verdicts{};
  std::string report_worst_stuck{};  // the stuck-on event drawn, when one is
  bool o_sphere_given() const { return options.sphere.has_value(); }
  // --fail as the simulations take it (their scenario's failures replaced), unset without it.
  std::optional<std::string> FailFlag() const {
    return options.fail.empty() ? std::nullopt : std::optional<std::string>(options.fail);
  }

  // 3-D figures are drawn when either the PNG renderer (OSMesa) or the viewer (three.js) exists.
  bool draws_3d() const { return renderer || viewers; }

  // Indices of `layout` as indices of `remaining` (by id).
  std::vector<int> RemainingIndices(const std::vector<int>& layout_indices) const {
    std::vector<int> out;
    for (int i : layout_indices) out.push_back(remaining.index_of(layout.thrusters[i].id));
    return out;
  }
  // The stuck-on jets as failure events of `layout` (for the figures).
  std::vector<geom::FailureEvent> StuckEvents() const {
    std::vector<geom::FailureEvent> out;
    for (int i : stuck_on) {
      out.push_back({geom::FailureEvent::Kind::kThruster, i, geom::FailureMode::kOn});
    }
    return out;
  }

  // Indices of `remaining` as indices of `layout`, with --fail's thrusters added: what the
  // commands that take the whole layout are given.
  std::vector<int> WithFailed(const std::vector<int>& remaining_indices) const {
    std::vector<int> out = failed;
    for (int r : remaining_indices) {
      for (int i = 0; i < layout.size(); ++i) {
        if (layout.thrusters[i].id == remaining.thrusters[r].id) out.push_back(i);
      }
    }
    std::sort(out.begin(), out.end());
    return out;
  }

  // "thrustspace COMMAND 'LAYOUT' --fail EVENTS --sphere R ARGS --out FILE": the figure alone.
  // EVENTS: --fail's, then the thrusters of `fail` it does not name (render-layout takes none).
  std::string Command(const std::string& command, const std::vector<int>& fail,
                      const std::string& args, const std::string& file) const {
    std::string events;
    const auto listed = [](const std::vector<int>& list, int i) {
      return std::find(list.begin(), list.end(), i) != list.end();
    };
    if (command != "render-layout") {
      // --fail's events, less those of a thruster `fail` turns off (off wins over its mode).
      for (const geom::FailureEvent& e :
           geom::parse_failure_events(layout, options.fail, "--fail")) {
        if (e.kind == geom::FailureEvent::Kind::kThruster && !listed(failed, e.index) &&
            listed(fail, e.index)) {
          continue;
        }
        events += (events.empty() ? "" : ",") + geom::event_name(layout, e);
      }
    }
    for (int i : fail) {
      if (listed(failed, i)) continue;
      events += (events.empty() ? "" : ",") + layout.thrusters[i].id;
    }
    const std::string size = options.size == kDefaultFigureSize ? "" : " --size " + options.size;
    return "thrustspace " + command + " '" + layout.source + "'" +
           (events.empty() ? "" : " --fail " + events) + args + size + " --out " + file;
  }

  void add_figure(Section& section, const std::string& file, std::string bytes,
                  const std::string& caption) {
    folder.Add(file, std::move(bytes));
    section.figures.push_back({file, caption, "", "", ""});
    figures.push_back(file);
  }

  // A 3-D figure: FILE.png (OSMesa) and FILE.scene.js for the page's viewer (three.js).
  void add_figure(Section& section, const std::string& file, const render::Scene3d& scene,
                  const std::string& caption, const std::string& command) {
    Figure figure{"", caption, command, "", ""};
    const std::string stem = file.substr(0, file.rfind('.'));
    if (renderer) {
      folder.Add(file, renderer->png(scene, iso, width, height));
      figure.file = file;
      figures.push_back(file);
    }
    if (viewers) {
      figure.scene = stem;
      figure.scene_file = stem + ".scene.js";
      folder.Add(figure.scene_file, render::scene_script(stem, scene, iso));
      scenes.push_back(figure.scene_file);
    }
    section.figures.push_back(std::move(figure));
  }

  // The sections, in the report's order.
  Section LayoutSection();
  Section AuditSection();
  Section ReliabilitySection();
  Section AllocatorSection(int samples);
  Section SimulationSection();
  // With an inertia and no --fail: the closed loop under every failure subset (issue 22).
  Section FailureSweepSection();
  // SPHERES-type layouts only (empty title otherwise): paper 2's 6-DOF run.
  Section SixDofSection();
  // Geometric layouts only (empty title otherwise): the 6-D wrench set.
  Section WrenchSection();
  // Geometric layouts only (empty title otherwise): pure torque and pure force.
  Section PureSection();
  // Layouts with failure events or modes only (none otherwise): the event audit, nominal and
  // per mode, and the worst stuck-on case drawn.
  std::vector<Section> FailureEventSections();
  // With a torque sphere: the tolerance margins; with the layout's `uncertainty` also the
  // certified bracket, the Monte Carlo histogram and the witness drawn (issue 21).
  Section RobustSection();
};

Section ReportContext::LayoutSection() {
  // --- info ---
  Step("layout");
  const geom::AlgebraicFeasibility feasibility =
      geom::algebraic_feasibility(layout, geom::Space::kTorque);
  Section info{"Layout", {}, {}, {}};
  info.paragraphs.push_back(layout.description.empty() ? "(no description)" : layout.description);
  if (!options.fail.empty()) {
    std::string what = failed.empty() ? "" : "off " + IdList(layout, failed);
    if (!stuck_on.empty())
      what += std::string(what.empty() ? "" : ", ") + "stuck on " + IdList(layout, stuck_on);
    if (!degraded.empty())
      what += std::string(what.empty() ? "" : ", ") + "degraded " + IdList(layout, degraded);
    info.paragraphs.push_back(
        "Failure events for this whole report (--fail " + options.fail + "): " + what +
        ". The failure analyses below are of the " + std::to_string(n) + " remaining thrusters" +
        (stuck_on.empty() ? ""
                          : ", the stuck jets firing at max thrust throughout (the sets shifted "
                            "by their torque, the allocators given the demand minus it)") +
        (degraded.empty() ? "" : ", the degraded jets at their degraded_fraction") +
        "; figures show the nominal sets as wireframes.");
  }
  info.paragraphs.push_back(
      std::to_string(layout.size()) + " thrusters (" +
      (layout.is_geometric() ? "geometric form" : "matrix form") + "); torque matrix rank " +
      std::to_string(feasibility.rank) + " of 3; " +
      (feasibility.is_positively_spanning
           ? "positively spanning (paper 1's algebraic test): every torque direction is reachable."
           : "NOT positively spanning: some torque directions are unreachable."));
  info.table.push_back({"id", "max thrust [N]", "min thrust [N]", "Isp [s]", "failure rate [1/s]"});
  for (const geom::Thruster& t : layout.thrusters) {
    info.table.push_back({t.id, Fixed(t.max_thrust_N), Fixed(t.min_thrust_N),
                          t.isp_s ? Fixed(*t.isp_s) : "-",
                          t.failure_rate_per_s ? Fixed(*t.failure_rate_per_s) : "-"});
  }
  report["info"] = {
      {"thrusters", layout.size()},
      {"ids", layout.ids()},
      {"failed", Ids(layout, failed)},
      {"stuck_on", Ids(layout, stuck_on)},
      {"degraded", Ids(layout, degraded)},
      {"rank", feasibility.rank},
      {"positively_spanning", feasibility.is_positively_spanning},
      {"torque_matrix", Rows(geom::effectiveness_matrix(layout, geom::Space::kTorque))}};
  if (!renderer) {
    info.paragraphs.push_back("Static 3-D figures skipped: " +
                              render::renderer3d_unavailable_reason());
  }
  if (!viewers) info.paragraphs.push_back("Interactive 3-D views skipped: " + viewer_skipped);
  if (draws_3d()) {
    Step("layout figure");
    add_figure(info, "layout.png", LayoutScene(layout),
               "The layout: body and thruster force directions (or torque columns), with ids.",
               Command("render-layout", {}, "", "layout.png"));
  }
  return info;
}

Section ReportContext::AuditSection() {
  // --- audit ---
  Step("audit of the failure subsets");
  geom::AuditOptions audit_options;
  audit_options.sphere_radius = sphere;
  // The failures to tolerate: the mission's redundancy level, else its fault tolerance.
  audit_options.tolerate =
      layout.mission.redundancy_level.value_or(layout.mission.fault_tolerance.value_or(0));
  if (n > geom::kMaxFullEnumerationThrusters) {
    audit_options.max_failures = layout.mission.redundancy_level.value_or(2) + 1;
  }
  if (!stuck_on.empty()) {
    // Jets stuck on: each subset by the exact path (geom/audit.h), up to one past the tolerance.
    audit_options.stuck_on = stuck_remaining;
    audit_options.max_failures = *audit_options.tolerate + 1;
  }
  const geom::AuditSummary audit = geom::audit(remaining, audit_options);
  Section audit_section{"Failures: redundancy, active states, minimal cut sets", {}, {}, {}};
  const int required_level = layout.mission.redundancy_level.value_or(-1);
  if (required_level >= 0 && audit.redundancy_level < required_level) all_met = false;
  verdicts.push_back(
      {"Redundancy",
       required_level >= 0 ? std::optional<bool>(audit.redundancy_level >= required_level)
                           : std::nullopt,
       "level " + std::to_string(audit.redundancy_level) +
           (required_level >= 0 ? " (mission asks " + std::to_string(required_level) + ")"
                                : " (the mission asks none)") +
           "; " + std::to_string(audit.minimal_cut_sets.size()) + " minimal cut sets",
       audit_section.title});
  if (!sphere) {
    const std::string why = "no required sphere (mission.required_torque_Nm, or --sphere)";
    verdicts.push_back({"Coverage", std::nullopt, why, audit_section.title, false});
    verdicts.push_back({"Fault tolerance", std::nullopt, why, audit_section.title, false});
  }
  if (sphere && !audit.worst_inscribed_radius_by_failures.empty()) {
    const double r0 = audit.worst_inscribed_radius_by_failures[0].inscribed_radius;
    verdicts.push_back({"Coverage", r0 >= *sphere,
                        "the attainable torque set's inscribed radius " + Fixed(r0, 4) +
                            " N·m against the required sphere " + Fixed(*sphere, 4) + " N·m" +
                            (failed.empty() ? "" : " (after --fail)"),
                        audit_section.title});
  }
  if (sphere &&
      audit.tolerate < static_cast<int>(audit.worst_inscribed_radius_by_failures.size())) {
    // Covered after any `tolerate` failures: every subset of at most that many keeps the sphere.
    bool covered = true;
    for (int k = 0; k <= audit.tolerate; ++k) {
      covered = covered && audit.worst_inscribed_radius_by_failures[k].inscribed_radius >= *sphere;
    }
    const geom::WorstRadius& w = audit.worst_inscribed_radius_by_failures[audit.tolerate];
    verdicts.push_back({"Fault tolerance", covered,
                        "after any " + std::to_string(audit.tolerate) +
                            " failures the worst inscribed radius is " +
                            Fixed(w.inscribed_radius, 4) + " N·m (" +
                            IdList(remaining, geom::mask_indices(w.failed, n)) +
                            ") against the required " + Fixed(*sphere, 4) + " N·m",
                        audit_section.title});
  }
  audit_section.paragraphs.push_back(
      "Redundancy level " + std::to_string(audit.redundancy_level) +
      (required_level >= 0
           ? (audit.redundancy_level >= required_level
                  ? " (mission asks " + std::to_string(required_level) + ": met)"
                  : " (mission asks " + std::to_string(required_level) + ": NOT met)")
           : "") +
      "; " + std::to_string(audit.subsets_checked) + " failure subsets checked exactly; " +
      std::to_string(audit.minimal_cut_sets.size()) + " minimal cut sets" +
      (stuck_on.empty() ? ""
                        : " (with " + IdList(layout, stuck_on) +
                              " stuck on: failures of the other jets, up to " +
                              std::to_string(*audit_options.max_failures) +
                              "; active means the others still cancel the stuck torque with "
                              "room to spare, and a level equal to that bound means at least)") +
      ".");
  std::string cuts;
  for (std::size_t k = 0; k < audit.minimal_cut_sets.size() && k < 40; ++k) {
    cuts += (k ? " " : "") + IdList(remaining, audit.minimal_cut_sets[k]);
  }
  if (audit.minimal_cut_sets.size() > 40) cuts += " ...";
  if (!cuts.empty()) audit_section.paragraphs.push_back("Minimal cut sets: " + cuts);
  if (audit.required_thrust_N) {
    audit_section.paragraphs.push_back("Required common max thrust for the " + Fixed(*sphere) +
                                       " N·m sphere after any " + std::to_string(audit.tolerate) +
                                       " failures: " + Fixed(*audit.required_thrust_N) + " N.");
  }
  audit_section.table.push_back(
      {"failures", "subsets", "active", "worst inscribed radius [N·m]", "worst subset"});
  for (std::size_t k = 0; k < audit.subsets_by_failures.size(); ++k) {
    if (audit.subsets_by_failures[k] == 0) continue;
    const geom::WorstRadius& w = audit.worst_inscribed_radius_by_failures[k];
    audit_section.table.push_back({std::to_string(k), std::to_string(audit.subsets_by_failures[k]),
                                   std::to_string(audit.active_states_by_failures[k]),
                                   Fixed(w.inscribed_radius),
                                   IdList(remaining, geom::mask_indices(w.failed, n))});
  }
  json cut_ids = json::array();
  for (const auto& cut : audit.minimal_cut_sets) cut_ids.push_back(Ids(remaining, cut));
  report["audit"] = {{"subsets_checked", audit.subsets_checked},
                     {"redundancy_level", audit.redundancy_level},
                     {"active_states_by_failures", audit.active_states_by_failures},
                     {"minimal_cut_sets", cut_ids},
                     {"required_thrust_N", Optional(audit.required_thrust_N)}};
  add_figure(
      audit_section, "active-states.png", ActiveStatesPng(layout.name, audit),
      stuck_on.empty()
          ? "Failure subsets and the active ones (still positively spanning) by number of "
            "failures."
          : "Failure subsets of the other jets and the active ones (zero torque still strictly "
            "inside: the others cancel the stuck torque) by number of failures.");
  if (draws_3d()) {
    Step("attainable-set figures");
    AmsFigureOptions ams_options;
    ams_options.sphere_radius = sphere;
    ams_options.failed = failed;
    ams_options.events = StuckEvents();
    ams_options.view = iso;
    ams_options.width_px = width;
    ams_options.height_px = height;
    add_figure(audit_section, "ams.png", AmsFigure(layout, ams_options).scene,
               "The attainable torque set against the required sphere (red: parts of the sphere "
               "outside).",
               Command("render", failed, sphere_flag, "ams.png"));
    if (audit.worst_inscribed_radius_by_failures.size() > 2 && n >= 2) {
      const std::vector<int> worst =
          geom::mask_indices(audit.worst_inscribed_radius_by_failures[2].failed, n);
      ams_options.failed = WithFailed(worst);
      add_figure(
          audit_section, "ams-worst-double-failure.png", AmsFigure(layout, ams_options).scene,
          "The worst double failure " + IdList(remaining, worst) +
              " (smallest inscribed radius): its set shaded, the nominal one as a "
              "wireframe.",
          Command("render", ams_options.failed, sphere_flag, "ams-worst-double-failure.png"));
      report["audit"]["worst_double_failure"] = Ids(remaining, worst);
    }
  }
  return audit_section;
}

std::vector<Section> ReportContext::FailureEventSections() {
  std::vector<Section> out;
  if (!remaining.has_failure_events() && remaining.modes.empty()) return out;
  if (!stuck_on.empty()) {
    Section skipped{"Failure events: jets off and stuck on, groups", {}, {}, {}};
    const std::string why =
        "the event audit counts events from the layout without any; with " +
        IdList(layout, stuck_on) +
        " stuck on for the whole report it is not run. Every combination that includes that "
        "jet's stuck-on event is in: thrustspace audit '" +
        layout.source + "' --max-failures K";
    skipped.paragraphs.push_back("Skipped: " + why + ".");
    report["failure_events"] = {{"skipped", why}};
    out.push_back(std::move(skipped));
    return out;
  }
  Step("audit over failure events");
  const std::optional<int> asked = layout.mission.fault_tolerance;
  const int k_max = asked ? *asked + 1 : 2;
  json modes = json::array();
  std::optional<geom::EventRecord> worst_stuck;
  double worst_stuck_radius = HUGE_VAL;
  std::vector<std::string> names;
  // The nominal configuration, then each mode (its inhibited thrusters removed).
  std::vector<std::string> mode_ids{""};
  for (const geom::InhibitMode& m : remaining.modes) mode_ids.push_back(m.id);
  for (const std::string& id : mode_ids) {
    const geom::Layout shown =
        id.empty() ? remaining : geom::layout_in_mode(remaining, id, "modes");
    // A mode's own required_torque_Nm is its mission's (geom::layout_in_mode), unless --sphere.
    const std::optional<double> mode_sphere =
        id.empty() || o_sphere_given() ? sphere : shown.mission.required_torque_Nm;
    geom::EventAuditOptions options;
    options.max_events = k_max;
    options.sphere_radius = mode_sphere && *mode_sphere > 0.0 ? mode_sphere : std::nullopt;
    const std::vector<geom::FailureEvent> events = geom::layout_failure_events(shown);
    if (id.empty()) {
      options.on_records = [&](const std::vector<geom::EventRecord>& records) {
        // The worst single stuck-on jet, as it is before any valve closes.
        for (const geom::EventRecord& r : records) {
          if (r.events.size() != 1) continue;
          const geom::FailureEvent& e = events[r.events[0]];
          if (e.kind != geom::FailureEvent::Kind::kThruster || e.mode != geom::FailureMode::kOn) {
            continue;
          }
          const double radius = r.unisolated_radius.value_or(r.inscribed_radius);
          if (radius < worst_stuck_radius) {
            worst_stuck_radius = radius;
            worst_stuck = r;
          }
        }
      };
    }
    const geom::EventAuditSummary s = geom::event_audit(shown, options);
    const geom::FaultTolerance& ft = s.fault_tolerance;
    const auto event_list = [&](const std::vector<int>& combination) {
      return "{" + JoinIds(geom::combination_names(shown, s.events, combination)) + "}";
    };
    Section section{id.empty() ? "Failure events: jets off and stuck on, groups"
                               : "Mode " + id + ": failure events with its jets inhibited",
                    {},
                    {},
                    {}};
    int off = 0, on = 0, degraded = 0, groups = 0;
    for (const geom::FailureEvent& e : s.events) {
      if (e.kind == geom::FailureEvent::Kind::kGroup) {
        ++groups;
      } else {
        (e.mode == geom::FailureMode::kOff  ? off
         : e.mode == geom::FailureMode::kOn ? on
                                            : degraded)++;
      }
    }
    section.paragraphs.push_back(
        std::to_string(shown.size()) + " thrusters, " + std::to_string(s.events.size()) +
        " failure events (" + std::to_string(off) + " jets off, " + std::to_string(on) +
        " stuck on, " + std::to_string(degraded) + " degraded, " + std::to_string(groups) +
        " failure groups); every combination of at most " + std::to_string(k_max) +
        " events checked exactly (" + std::to_string(s.combinations_checked) +
        " combinations), a stuck-on jet isolated by its valve when that leaves more margin." +
        (options.sphere_radius ? " Required sphere " + Fixed(*options.sphere_radius) + " N·m."
                               : " No required sphere: the criterion is zero torque inside."));
    std::string verdict_text;
    if (ft.counterexample) {
      verdict_text = ft.level < 0 ? "none: the layout without failures does not keep it"
                                  : "level " + std::to_string(ft.level) + "; " +
                                        event_list(*ft.counterexample) + " breaks it";
    } else {
      verdict_text = "at least " + std::to_string(ft.level) + " (every combination checked)";
    }
    section.paragraphs.push_back("Fault tolerance: " + verdict_text +
                                 (asked ? " (mission asks " + std::to_string(*asked) + ": " +
                                              (ft.level >= *asked ? "met" : "NOT met") + ")"
                                        : "") +
                                 ".");
    if (asked && ft.level < *asked) all_met = false;
    verdicts.push_back({id.empty() ? "Fault tolerance over events" : "Fault tolerance, mode " + id,
                        asked ? std::optional<bool>(ft.level >= *asked) : std::nullopt,
                        verdict_text, section.title});
    section.table.push_back({"events", "combinations", options.sphere_radius ? "covered" : "active",
                             "worst inscribed radius [N·m]", "worst events"});
    json rows = json::array();
    for (std::size_t k = 0; k < s.combinations_by_size.size(); ++k) {
      if (s.combinations_by_size[k] == 0) continue;
      const geom::EventRecord& w = s.worst_by_size[k];
      const uint64_t kept = s.covered_by_size ? (*s.covered_by_size)[k] : s.active_by_size[k];
      section.table.push_back({std::to_string(k), std::to_string(s.combinations_by_size[k]),
                               std::to_string(kept), Fixed(w.inscribed_radius),
                               event_list(w.events)});
      rows.push_back({{"failures", k},
                      {"combinations", s.combinations_by_size[k]},
                      {"kept", kept},
                      {"worst_inscribed_radius", w.inscribed_radius},
                      {"worst", geom::combination_names(shown, s.events, w.events)}});
    }
    modes.push_back(
        {{"mode", id.empty() ? json(nullptr) : json(id)},
         {"sphere_radius", Optional(options.sphere_radius)},
         {"events", s.events.size()},
         {"fault_tolerance",
          {{"level", ft.level},
           {"counterexample",
            ft.counterexample ? json(geom::combination_names(shown, s.events, *ft.counterexample))
                              : json(nullptr)},
           {"checked_up_to", ft.checked_up_to}}},
         {"by_failures", rows}});
    if (id.empty() && worst_stuck && draws_3d()) {
      const geom::FailureEvent stuck_event = s.events[worst_stuck->events[0]];
      AmsFigureOptions figure;
      figure.sphere_radius = options.sphere_radius;
      figure.failed = failed;
      figure.events = {stuck_event};
      figure.view = iso;
      figure.width_px = width;
      figure.height_px = height;
      const std::string name = geom::event_name(shown, stuck_event);
      add_figure(section, "ams-worst-stuck-on.png", AmsFigure(layout, figure).scene,
                 "The worst stuck-on jet, " + name +
                     ", without isolation: the others' set shifted "
                     "by its torque, against the required sphere (inscribed radius " +
                     Fixed(worst_stuck_radius, 4) + " N·m).",
                 "thrustspace render '" + layout.source + "' --fail " +
                     (this->options.fail.empty() ? "" : this->options.fail + ",") + name +
                     sphere_flag + " --out ams-worst-stuck-on.png");
      report_worst_stuck = name;
    }
    out.push_back(std::move(section));
  }
  report["failure_events"] = {{"max_failures", k_max}, {"modes", modes}};
  if (!report_worst_stuck.empty()) report["failure_events"]["worst_stuck_on"] = report_worst_stuck;
  return out;
}

Section ReportContext::PureSection() {
  Section section{"", {}, {}, {}};
  if (!geom::has_space(layout, geom::Space::kWrench)) return section;
  Step("pure torque and pure force");
  section.title = "Pure torque and pure force";
  if (n > kReportWrenchThrusters) {
    section.paragraphs.push_back(SkippedWrench("the pure torque and pure force sets",
                                               "ams '" + layout.source + "' --pure torque"));
    return section;
  }
  section.paragraphs.push_back(
      "The torques reachable with zero net force and the forces reachable with zero torque: exact "
      "slices of the 6-D wrench set (geom/pure_set.h). The required spheres are "
      "mission.required_torque_Nm and mission.required_force_N.");
  const int tolerate = layout.mission.redundancy_level.value_or(1);
  section.table.push_back({"set", "nominal", "required sphere",
                           "after any " + std::to_string(tolerate) + " failures: worst radius",
                           "worst subset", "required thrust [N]"});
  report["pure"] = json::object();
  for (geom::PureKind kind : {geom::PureKind::kTorque, geom::PureKind::kForce}) {
    // --sphere is the torque sphere (as for `ams --pure torque`); forces keep the mission's.
    const std::optional<double> flag =
        kind == geom::PureKind::kTorque ? options.sphere : std::nullopt;
    const RequiredSphere required = ResolvePureSphere(flag, layout, kind);
    const std::string flag_text = flag ? " --sphere " + Exact(*flag) : "";
    geom::PureSetOptions set_options{kind, failed, required.radius};
    set_options.stuck_on = stuck_on;
    const geom::PureSet nominal = geom::pure_set(layout, set_options);
    json entry = PureSetJson(layout, nominal, required.source, false);
    std::vector<std::string> row{PureTitle(kind), PureSummary(nominal),
                                 required.radius
                                     ? Fixed(*required.radius) + " " + PureUnit(kind) +
                                           (*nominal.sphere_covered ? " covered" : " NOT covered")
                                     : "-"};
    if (!stuck_on.empty()) {
      row.insert(row.end(), {"not run (a jet stuck on: the pure audit models jets off)", "-", "-"});
    } else if (n <= geom::kMaxAuditThrusters && n <= 24) {
      geom::PureAuditOptions audit;
      audit.kind = kind;
      audit.max_failures = std::min(tolerate, n);
      audit.tolerate = std::min(tolerate, n);
      audit.sphere_radius = required.radius;
      const geom::PureAudit a = geom::pure_audit(remaining, audit);
      row.push_back(Fixed(a.worst_radius) + " " + PureUnit(kind));
      row.push_back(IdList(remaining, geom::mask_indices(a.worst_mask, n)));
      row.push_back(!a.required_thrust_N                  ? "-"
                    : std::isfinite(*a.required_thrust_N) ? Fixed(*a.required_thrust_N)
                                                          : "none suffices");
      entry["after_failures"] = {
          {"tolerate", a.tolerate},
          {"worst_inscribed_radius", a.worst_radius},
          {"worst_failed", Ids(remaining, geom::mask_indices(a.worst_mask, n))},
          {"sphere_covered", Optional(a.sphere_covered)},
          {"required_thrust_N", a.required_thrust_N && std::isfinite(*a.required_thrust_N)
                                    ? json(*a.required_thrust_N)
                                    : json(nullptr)}};
    } else {
      row.insert(row.end(), {"not run (more than 24 thrusters)", "-", "-"});
    }
    section.table.push_back(row);
    if (draws_3d()) {
      PureFigureOptions figure;
      figure.kind = kind;
      figure.failed = failed;
      figure.stuck_on = stuck_on;
      figure.sphere_radius = required.radius;
      figure.view = iso;
      figure.width_px = width;
      figure.height_px = height;
      const std::string file = std::string("pure-") + geom::pure_kind_name(kind) + ".png";
      add_figure(
          section, file, PureFigure(layout, figure).scene,
          "The " + PureTitle(kind) + " set (shaded) inside every " +
              (kind == geom::PureKind::kTorque ? "torque at any force" : "force at any torque") +
              " (wireframe).",
          Command("render", failed,
                  std::string(" --pure ") + geom::pure_kind_name(kind) + flag_text, file));
      if (required.radius) {
        CouplingSummary coupling;
        const render::Scene3d scene =
            CouplingScene(layout, kind, failed, stuck_on, *required.radius, coupling,
                          /*subdivisions=*/2);
        const std::string name = std::string("coupling-") + geom::pure_kind_name(kind) + ".png";
        add_figure(
            section, name, scene,
            "Coupling: the least parasitic " +
                std::string(kind == geom::PureKind::kTorque ? "force" : "torque") +
                " that the required " + Fixed(*required.radius) + " " + PureUnit(kind) +
                " costs in each direction (" + std::to_string(coupling.directions) +
                " directions; largest " + Fixed(coupling.largest, 4) + ").",
            Command("render", failed,
                    std::string(" --coupling ") + geom::pure_kind_name(kind) + flag_text, name));
        entry["coupling"] = {{"directions", coupling.directions},
                             {"free_directions", coupling.free},
                             {"unreachable_directions", coupling.unreachable},
                             {"largest_parasitic", coupling.largest}};
      }
    }
    report["pure"][geom::pure_kind_name(kind)] = entry;
  }
  return section;
}

Section ReportContext::ReliabilitySection() {
  // --- reliability ---
  Step("reliability");
  Section reliability_section{"Reliability", {}, {}, {}};
  if (!stuck_on.empty()) {
    const std::string why = "with " + IdList(layout, stuck_on) +
                            " stuck on for the whole report, success means the other jets "
                            "cancelling it, which the thruster-off reliability model does not "
                            "describe (reliability over failure events treats a stuck-on jet "
                            "with an isolating valve: reliability/README.md)";
    reliability_section.paragraphs.push_back("Skipped: " + why + ".");
    verdicts.push_back({"Reliability", std::nullopt, why, reliability_section.title, false});
    report["reliability"] = {{"skipped", why}};
    return reliability_section;
  }
  try {
    const reliability::LayoutReliability r = reliability::layout_reliability(remaining, {});
    if (layout.mission.target_reliability &&
        r.layout_reliability < *layout.mission.target_reliability) {
      all_met = false;
    }
    verdicts.push_back(
        {"Reliability",
         layout.mission.target_reliability
             ? std::optional<bool>(r.layout_reliability >= *layout.mission.target_reliability)
             : std::nullopt,
         "R = " + Fixed(r.layout_reliability, 7) + " over " + Fixed(r.duration_s) + " s" +
             (layout.mission.target_reliability
                  ? " against the target " + Fixed(*layout.mission.target_reliability)
                  : " (the mission sets no target)"),
         reliability_section.title});
    reliability_section.paragraphs.push_back(
        "Layout reliability " + Fixed(r.layout_reliability, 7) + " over " + Fixed(r.duration_s) +
        " s (" + r.method + "; thruster reliability " + Fixed(r.thruster_reliability.front()) +
        ")" +
        (layout.mission.target_reliability
             ? (r.layout_reliability >= *layout.mission.target_reliability ? "; target "
                                                                           : "; NOT the target ") +
                   Fixed(*layout.mission.target_reliability)
             : "") +
        ". Mean time to failure " + Fixed(r.mttf_s) + " s.");
    add_figure(reliability_section, "reliability.png", ReliabilityCurvePng(layout.name, r),
               "R(t) of the layout over the mission, beside a single thruster's.");
    report["reliability"] = {{"layout_reliability", r.layout_reliability},
                             {"method", r.method},
                             {"duration_s", r.duration_s},
                             {"mttf_s", r.mttf_s}};
  } catch (const geom::InputError& error) {
    const std::string why = error.what();  // the layout's field: report has no such flag
    reliability_section.paragraphs.push_back("Skipped: " + why);
    verdicts.push_back({"Reliability", std::nullopt, why, reliability_section.title, false});
    report["reliability"] = {{"skipped", why}};
  }
  return reliability_section;
}

Section ReportContext::AllocatorSection(int samples) {
  // --- compare ---
  Step("allocators (" + std::to_string(samples) + " samples where a set is bracketed)");
  const alloc::AllocatorComparison comparison = alloc::compare_allocators(
      layout, geom::Space::kTorque, failed, samples, std::nullopt, stuck_on);
  const geom::AttainableSet& ams = comparison.ams;
  const std::vector<alloc::AllocatorComparisonRow>& rows = comparison.rows;
  Section compare_section{"Allocators", {}, {}, {}};
  compare_section.paragraphs.push_back("AMS volume " + Fixed(ams.volume) +
                                       " (N·m)³, inscribed radius " + Fixed(ams.inscribed_radius) +
                                       " N·m. Each allocator's set: the part " +
                                       "of the AMS it reaches without saturating.");
  compare_section.table.push_back(
      {"allocator", "volume", "ratio", "inscribed radius [N·m]", "method"});
  for (const alloc::AllocatorComparisonRow& row : rows) {
    if (!row.reach) {
      compare_section.table.push_back({row.name, "-", "-", "-", "not applicable"});
      continue;
    }
    const alloc::AllocatorReach& r = *row.reach;
    compare_section.table.push_back({row.name, Bracketed(r.volume, r.volume_upper, 6),
                                     Bracketed(r.volume_ratio, r.volume_ratio_upper, 4),
                                     Bracketed(r.inscribed_radius, r.inscribed_radius_upper, 6),
                                     r.method});
  }
  report["allocators"] = AllocatorRowsJson(rows);
  report["ams"] = {{"volume", ams.volume}, {"inscribed_radius", ams.inscribed_radius}};
  add_figure(compare_section, "allocators.png", AllocatorRatiosPng(layout.name, rows),
             "The share of the AMS each allocator reaches.");
  if (draws_3d() && ams.origin_interior) {
    AmsFigureOptions reach_options;
    reach_options.sphere_radius = sphere;
    reach_options.failed = failed;
    reach_options.events = StuckEvents();
    reach_options.view = iso;
    reach_options.width_px = width;
    reach_options.height_px = height;
    reach_options.allocator = "pinv";
    add_figure(compare_section, "ams-pinv.png", AmsFigure(layout, reach_options).scene,
               "The pseudo-inverse's set (orange) inside the AMS: what paper 1's generalised "
               "inverse reaches.",
               Command("render", failed, " --allocator pinv" + sphere_flag, "ams-pinv.png"));
  }
  return compare_section;
}

// --scenario names either kind of scenario file; its "format" says which run it is for.
bool IsSixDofScenarioFile(const std::string& path) {
  std::ifstream in(path);
  const json root = json::parse(in, nullptr, /*allow_exceptions=*/false);
  return root.is_object() && root.contains("format") && root["format"].is_string() &&
         root["format"] == alloc::sim::kSixDofScenarioFormat;
}

Section ReportContext::SimulationSection() {
  // --- simulate ---
  Section sim_section{"Closed-loop manoeuvre (paper 1)", {}, {}, {}};
  const bool from_file = !options.scenario.empty() && !IsSixDofScenarioFile(options.scenario);
  if (drawn.spacecraft.inertia_kgm2) {
    Step("simulation");
    try {
      alloc::sim::Scenario scenario = from_file
                                          ? alloc::sim::scenario_from_json_file(options.scenario)
                                          : alloc::sim::Scenario{};
      OverrideFailures(drawn, FailFlag(), scenario.failed_ids, scenario.stuck_on_ids,
                       scenario.degraded_ids);
      alloc::sim::check_scenario(scenario, ScenarioSource(from_file ? options.scenario : ""));
      const alloc::sim::SimulationResult r = alloc::sim::simulate(drawn, scenario);
      if (!r.passed) all_met = false;
      verdicts.push_back({"Closed loop (attitude)", r.passed, r.reason, sim_section.title});
      sim_section.paragraphs.push_back(
          std::string(from_file ? "Scenario " + options.scenario : "The default scenario") + ": " +
          r.allocator + " + " + r.modulator +
          FailureSuffix(r.failed_ids, r.stuck_on_ids, r.degraded_ids) + ": verdict " +
          (r.passed ? "PASS" : "FAIL") + " - " + r.reason + ". Propellant " +
          Fixed(r.propellant_kg) + " kg, total impulse " + Fixed(r.total_impulse_Ns) +
          " N·s; propulsion mass estimate " + Fixed(r.mass.total_kg, 4) +
          " kg. Alone: " + "thrustspace simulate '" + layout.source + "'" +
          (from_file ? " --scenario '" + options.scenario + "'" : "") +
          (options.fail.empty() ? "" : " --fail " + options.fail) + " --out DIR");
      for (auto& [name, bytes] : SimulationPngs(r, scenario)) {
        add_figure(sim_section, "simulation-" + name, std::move(bytes),
                   "Simulation: " + name.substr(0, name.size() - 4));
      }
      folder.Add("simulation.csv", SimulationCsv(r));
      report["simulation"] = SimulationSummaryJson(r, {"simulation.csv"});
    } catch (const geom::InputError& error) {
      if (from_file) throw;  // the user's scenario file: an error, not a skipped section
      const std::string why = error.what();  // the layout's field: report has no such flag
      sim_section.paragraphs.push_back("Skipped: " + why);
      report["simulation"] = {{"skipped", why}};
    }
  } else {
    if (from_file) {
      throw geom::InputError("--scenario", "",
                             "a layout with spacecraft.inertia_kgm2 for an attitude scenario",
                             "none in " + layout.source);
    }
    sim_section.paragraphs.push_back("Skipped: the layout has no spacecraft.inertia_kgm2.");
    report["simulation"] = {{"skipped", "no spacecraft.inertia_kgm2"}};
  }
  return sim_section;
}

Section ReportContext::FailureSweepSection() {
  Section section{"", {}, {}, {}};
  if (!drawn.spacecraft.inertia_kgm2 || !report.contains("simulation") ||
      report["simulation"].contains("skipped") || n > geom::kMaxAuditThrusters) {
    return section;
  }
  section.title = "Closed loop under every failure";
  const bool from_file = !options.scenario.empty() && !IsSixDofScenarioFile(options.scenario);
  if (!options.fail.empty()) {
    const std::string why =
        "the sweep flies every failure subset of the layout itself, not on top of --fail; alone: "
        "thrustspace simulate '" +
        layout.source + "' --fail-all K --out DIR";
    section.paragraphs.push_back("Skipped: " + why + ".");
    report["closed_loop_failures"] = {{"skipped", why}};
    return section;
  }
  // As many failures as the mission tolerates (at least one), fewer when that is over 64 runs.
  const int tolerate = std::max(
      1, layout.mission.redundancy_level.value_or(layout.mission.fault_tolerance.value_or(1)));
  int k = std::min(tolerate, n);
  while (k > 1 && geom::audit_work_estimate(n, k).subsets > 64) --k;
  Step("closed loop under every failure subset of at most " + std::to_string(k));
  alloc::sim::Scenario scenario =
      from_file ? alloc::sim::scenario_from_json_file(options.scenario) : alloc::sim::Scenario{};
  alloc::sim::FailureSweepOptions sweep_options;
  sweep_options.max_failures = k;
  sweep_options.sphere_radius = sphere;
  const alloc::sim::FailureSweep sweep =
      alloc::sim::fly_every_failure(drawn, scenario, sweep_options);
  const int total = static_cast<int>(sweep.runs.size());
  const bool all = sweep.passed == total;
  if (!all) all_met = false;
  const std::string criterion =
      sphere ? "the " + Fixed(*sphere) + " N·m sphere covered" : "zero torque strictly inside";
  verdicts.push_back({"Closed loop under failures", all,
                      std::to_string(sweep.passed) + " of " + std::to_string(total) +
                          " failure subsets of at most " + std::to_string(k) + " fly; " +
                          std::to_string(sweep.disagreements) + " disagree with the static verdict",
                      section.title});
  section.paragraphs.push_back(
      "The manoeuvre flown once per failure subset of at most " + std::to_string(k) +
      " thrusters (" + scenario.allocator + " + " +
      alloc::sim::modulator_name(scenario.modulator.kind) +
      "), beside the static verdict of the "
      "same subset (" +
      criterion +
      ", exact). Static coverage is necessary, not sufficient: "
      "where they differ the loop fails although the set keeps the sphere. Alone: thrustspace "
      "simulate '" +
      layout.source + "'" + (from_file ? " --scenario '" + options.scenario + "'" : "") +
      " --fail-all " + std::to_string(k) + " --out DIR");
  section.table.push_back({"failures", "runs", "fly", "static verdict holds", "disagree"});
  for (const alloc::sim::FailureSweepRow& row : sweep.by_failures) {
    section.table.push_back({std::to_string(row.failures), std::to_string(row.runs),
                             std::to_string(row.passed), std::to_string(row.static_passed),
                             std::to_string(row.disagreements)});
  }
  json disagree = json::array();
  std::string listed;
  for (const alloc::sim::FailureRun& run : sweep.runs) {
    if (run.agrees()) continue;
    disagree.push_back({{"failed", Ids(layout, run.failed)},
                        {"verdict", run.passed ? "pass" : "fail"},
                        {"reason", run.reason},
                        {"diagnosis", run.diagnosis.empty() ? json() : json(run.diagnosis)},
                        {"static_inscribed_radius_Nm", run.static_radius_Nm}});
    listed += std::string(listed.empty() ? "" : "; ") + IdList(layout, run.failed) + ": static " +
              (run.static_pass() ? "holds" : "fails") + " (radius " +
              Fixed(run.static_radius_Nm, 4) + " N·m), closed loop " +
              (run.passed ? "flies" : "fails") + " - " + run.reason +
              (run.diagnosis.empty() ? "" : " (" + run.diagnosis + ")");
  }
  if (!listed.empty()) section.paragraphs.push_back("Where they disagree: " + listed + ".");
  add_figure(section, "fail-all.png", FailureSweepPng(layout.name, sweep),
             "Settling time (failed runs at the time flown) and propellant per failure subset, "
             "in order of size then ids; failed runs and disagreements marked.");
  report["closed_loop_failures"] = {{"max_failures", k},
                                    {"runs", total},
                                    {"passed", sweep.passed},
                                    {"by_failures", FailureSweepRowsJson(sweep)},
                                    {"disagreements", disagree}};
  return section;
}

Section ReportContext::RobustSection() {
  Section section{"", {}, {}, {}};
  const bool uncertain = layout.has_uncertainty();
  if (!uncertain && (!sphere || *sphere <= 0.0)) return section;
  section.title = "Built as drawn? Guarantees under uncertainty";
  if (!stuck_on.empty()) {
    const std::string why =
        "a jet stuck on for the whole report: the guarantee is over the jets still commanded "
        "(thrustspace robust takes jets off)";
    section.paragraphs.push_back("Skipped: " + why + ".");
    report["robust"] = {{"skipped", why}};
    return section;
  }
  // As many failures as the mission tolerates, fewer when that is over 200 subsets.
  const int tolerate =
      layout.mission.redundancy_level.value_or(layout.mission.fault_tolerance.value_or(1));
  int k = std::clamp(tolerate, 0, n);
  while (k > 0 && geom::audit_work_estimate(n, k).subsets > 200) --k;
  Step("guarantees under uncertainty (any " + std::to_string(k) + " failed)");
  RobustRequest request;
  request.failed = failed;
  request.sphere = {sphere, sphere_flag.empty() ? "mission.required_torque_Nm" : "--sphere"};
  request.max_failures = k;
  request.samples = uncertain ? 1000 : 0;
  request.margins = sphere && *sphere > 0.0;
  request.progress = false;
  const RobustRun run = RunRobust(layout, request);
  const std::vector<geom::Margin>& margins = run.margins;
  const std::string alone = "thrustspace robust '" + layout.source + "'" +
                            (options.fail.empty() ? "" : " --fail " + options.fail) + sphere_flag +
                            " --max-failures " + std::to_string(k);
  section.paragraphs.push_back(
      "Uncertainty in the layout: " + UncertaintySummary(layout) +
      ". The guarantee is the largest torque sphere inside the attainable set of every admissible "
      "realisation, bracketed: the lower bound proven (branch and bound over the unit sphere on "
      "bounds of each thruster's worst support), the upper bound the exact radius of a concrete "
      "realisation. Alone: " +
      alone);
  json out = RobustJson(run);
  if (uncertain) {
    const geom::RobustBracket& b = run.bracket;
    std::string line = "Largest sphere inside every realisation: [" + Fixed(b.guaranteed_lower, 5) +
                       ", " + Fixed(b.witness_upper, 5) + "] N·m (gap " +
                       Fixed(100.0 * b.relative_gap, 2) + " %; witness: " + run.witness_source +
                       ")";
    if (b.verdict) line += std::string("; the sphere: ") + geom::robust_verdict_name(*b.verdict);
    section.paragraphs.push_back(line + ".");
    section.table.push_back({"failed", "subsets", "guaranteed lower [N·m]", "witness upper [N·m]",
                             "worst subset", "guaranteed", "undecided", "violated"});
    bool all = true;
    for (const RobustFailureRow& row : run.by_failures) {
      section.table.push_back({std::to_string(row.failures), std::to_string(row.subsets),
                               Fixed(row.worst_lower, 5), Fixed(row.worst_upper, 5),
                               IdList(layout, row.worst_failed), std::to_string(row.guaranteed),
                               std::to_string(row.undecided), std::to_string(row.violated)});
      all = all && row.guaranteed == row.subsets;
    }
    if (sphere && *sphere > 0.0) {
      if (!all) all_met = false;
      verdicts.push_back({"Guarantee under uncertainty", all,
                          "the " + Fixed(*sphere) + " N·m sphere " +
                              (all ? "guaranteed" : "not guaranteed") + " after every subset of " +
                              "at most " + std::to_string(k) + " failed, for every realisation",
                          section.title});
    }
    if (run.monte_carlo) {
      add_figure(section, "robust-monte-carlo.png", RobustHistogramPng(run),
                 "Inscribed radius of 1,000 seeded realisations (each the exact set), with the "
                 "certified lower bound and the witness: no sample may fall left of the bound.");
    }
    if (draws_3d()) {
      AmsFigureOptions figure;
      figure.failed = failed;
      figure.sphere_radius = sphere;
      figure.view = iso;
      figure.width_px = width;
      figure.height_px = height;
      geom::Layout worst = geom::realised_layout(layout, run.bracket.witness);
      worst.name += " as built (worst realisation found)";
      add_figure(section, "robust-witness.png", AmsFigure(worst, figure).scene,
                 "The worst realisation found (the witness: " + run.witness_source +
                     "), its exact attainable set against the sphere; thrustspace robust --json "
                     "lists its directions, positions and thrusts.",
                 "");
    }
  }
  if (!margins.empty()) {
    std::vector<std::string> header = {"uncertainty, alone, every thruster alike"};
    for (int f = 0; f <= k; ++f) {
      header.push_back(f == 0 ? "nominal" : "any " + std::to_string(f) + " failed");
    }
    std::vector<std::vector<std::string>> rows;
    for (const geom::Margin& m : margins) {
      if (m.failures == 0) rows.push_back({geom::margin_parameter_name(m.parameter)});
      std::string cell;
      if (!m.not_applicable.empty()) {
        cell = "n/a";
      } else if (!m.covered_as_drawn) {
        cell = "none (not covered as drawn)";
      } else if (!m.not_tolerated) {
        cell = ">= " + MarginValue(m.parameter, m.tolerated);
      } else {
        cell = MarginValue(m.parameter, m.tolerated) + " (not " +
               MarginValue(m.parameter, *m.not_tolerated) + ")";
      }
      rows.back().push_back(cell);
    }
    section.paragraphs.push_back(
        "Tolerance margins: the largest value of each uncertainty alone for which the sphere stays "
        "guaranteed (proven); in brackets the first value not certified. \"n/a\": the centre "
        "of mass needs force directions.");
    if (section.table.empty()) {
      section.table.push_back(header);
      for (auto& r : rows) section.table.push_back(r);
    } else {
      std::string text;
      for (const auto& r : rows) {
        text += (text.empty() ? "" : "; ") + r[0] + ":";
        for (std::size_t c = 1; c < r.size(); ++c) text += " " + header[c] + " " + r[c] + ",";
        text.pop_back();
      }
      section.paragraphs.push_back(text + ".");
    }
  }
  report["robust"] = out;
  return section;
}

Section ReportContext::SixDofSection() {
  Section section{"", {}, {}, {}};
  const bool from_file = !options.scenario.empty() && IsSixDofScenarioFile(options.scenario);
  alloc::sim::SixDofScenario scenario =
      from_file ? alloc::sim::six_dof_scenario_from_json_file(options.scenario)
                : alloc::sim::SixDofScenario{};
  OverrideFailures(drawn, FailFlag(), scenario.failed_ids, scenario.stuck_on_ids,
                   scenario.degraded_ids);
  try {
    alloc::sim::check_six_dof_scenario(scenario, ScenarioSource(from_file ? options.scenario : ""));
    alloc::sim::six_dof_policy_problems(drawn, scenario);  // not SPHERES-type: InputError
  } catch (const geom::InputError&) {
    if (from_file) throw;
    return section;  // not a layout for paper 2's controller: no section
  }
  Step("6-DOF run (paper 2)");
  section.title = "6-DOF run (paper 2)";
  alloc::sim::SixDofOptions six;
  six.policy_cache_dir =
      options.policy_cache ? *options.policy_cache : alloc::sim::default_policy_cache_dir();
  const alloc::sim::SixDofResult r = alloc::sim::simulate_six_dof(drawn, scenario, six);
  if (!r.passed) all_met = false;
  verdicts.push_back({"Closed loop (6-DOF)", r.passed, r.reason, section.title});
  std::string policies;
  for (const alloc::sim::PolicyUse& p : r.policies) {
    policies += (policies.empty() ? "" : ", ") + p.name + (p.loaded ? " loaded" : " computed");
  }
  section.paragraphs.push_back(
      std::string(from_file ? "Scenario " + options.scenario : "Paper 2's scenario") + " (" +
      r.scenario + FailureSuffix(r.failed_ids, r.stuck_on_ids, r.degraded_ids) + "), " +
      Fixed(r.duration_s) + " s: verdict " + (r.passed ? "PASS" : "FAIL") + " - " + r.reason +
      ". Total impulse " + Fixed(r.total_impulse_Ns, 4) + " N·s" +
      (r.settling_time_s ? "; settled at " + Fixed(*r.settling_time_s, 4) + " s" : "") +
      " (paper 2 Table 4, nominal: 238.5 s, 2.03 N·s). DP policies: " + policies +
      ". Alone: thrustspace simulate-6dof '" + layout.source + "'" +
      (from_file ? " --scenario '" + options.scenario + "'" : "") +
      (options.fail.empty() ? "" : " --fail " + options.fail) + " --out DIR");
  section.table.push_back({"channel", "band", "settled at [s]", "final error"});
  for (const alloc::sim::ChannelSettling& c : r.channels) {
    const bool angle = c.name.rfind("theta", 0) == 0;
    section.table.push_back({c.name, Fixed(c.band, 3) + (angle ? " deg" : " m"),
                             c.settling_time_s ? Fixed(*c.settling_time_s, 4) : "never",
                             Fixed(c.final_error, 3) + (angle ? " deg" : " m")});
  }
  for (auto& [name, bytes] : SixDofPngs(r)) {
    add_figure(section, "six-dof-" + name, std::move(bytes),
               "6-DOF run: " + name.substr(0, name.size() - 4));
  }
  folder.Add("six-dof.csv", SixDofCsv(r));
  report["six_dof"] = SixDofSummaryJson(r, {"six-dof.csv"});
  return section;
}

Section ReportContext::WrenchSection() {
  Section section{"", {}, {}, {}};
  if (!geom::has_space(layout, geom::Space::kWrench)) return section;
  Step("wrench space (6-D)");
  section.title = "Wrench space (6-D): force and torque together";
  if (n > kReportWrenchThrusters) {
    section.paragraphs.push_back(SkippedWrench("the 6-D wrench set and its audit",
                                               "ams '" + layout.source + "' --space wrench"));
    return section;
  }
  geom::AttainableSetOptions set_options;
  set_options.space = geom::Space::kWrench;
  set_options.failed = failed;
  set_options.stuck_on = stuck_on;
  const geom::AttainableSet set = geom::attainable_set(layout, set_options);
  const std::optional<long long> vertices = geom::vertex_count(set);
  geom::AuditOptions audit_options;
  audit_options.space = geom::Space::kWrench;
  if (n > geom::kMaxFullEnumerationThrusters) audit_options.max_failures = 3;
  if (!stuck_on.empty()) {
    audit_options.stuck_on = stuck_remaining;
    audit_options.max_failures = 2;  // the exact path per subset (6-D)
  }
  const geom::AuditSummary audit = geom::audit(remaining, audit_options);
  section.paragraphs.push_back(
      "The exact 6-D attainable wrench set (force rows scaled by 1 m, so that force and torque "
      "share N·m): dimension " +
      std::to_string(set.dimension) + " of 6, " + std::to_string(set.facets.size()) + " facets, " +
      (vertices ? std::to_string(*vertices) + " vertices" : std::string("vertices not counted")) +
      ", volume " + Fixed(set.volume) + ", inscribed radius " + Fixed(set.inscribed_radius) +
      (set.origin_interior ? ""
                           : " (the origin is not interior: some wrench direction is "
                             "unreachable)") +
      ". Redundancy level in wrench space " + std::to_string(audit.redundancy_level) + " (" +
      std::to_string(audit.subsets_checked) +
      " failure subsets checked exactly). Alone: "
      "thrustspace ams '" +
      layout.source + "' --space wrench" + (options.fail.empty() ? "" : " --fail " + options.fail));
  const alloc::AllocatorComparison comparison = alloc::compare_allocators(
      layout, geom::Space::kWrench, failed, options.samples, std::nullopt, stuck_on);
  section.table.push_back({"allocator", "volume ratio", "inscribed radius", "method"});
  for (const alloc::AllocatorComparisonRow& row : comparison.rows) {
    if (!row.reach) {
      section.table.push_back({row.name, "-", "-", "not applicable"});
      continue;
    }
    const alloc::AllocatorReach& r = *row.reach;
    section.table.push_back({row.name, Bracketed(r.volume_ratio, r.volume_ratio_upper, 4),
                             Bracketed(r.inscribed_radius, r.inscribed_radius_upper, 6), r.method});
  }
  report["wrench"] = {{"dimension", set.dimension},
                      {"facets", set.facets.size()},
                      {"vertex_count", Optional(vertices)},
                      {"volume", set.volume},
                      {"inscribed_radius", set.inscribed_radius},
                      {"origin_interior", set.origin_interior},
                      {"redundancy_level", audit.redundancy_level},
                      {"allocators", AllocatorRowsJson(comparison.rows)}};
  return section;
}

}  // namespace

ReportResult WriteReport(const ReportOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const geom::Layout drawn = o.layout.Load();
  const auto [width, height] = ParseSize(o.size, "--size");
  // --fail takes every failure event: the degraded bounds scaled, the stuck jets held on.
  const SelectedFailures selected = SelectFailures(drawn, o.fail);
  const geom::Layout& layout = selected.layout;
  const std::vector<int>& failed = selected.failed;
  if (!o.scenario.empty() && !std::filesystem::is_regular_file(o.scenario)) {
    throw geom::InputError("--scenario", "", "a scenario file", "\"" + o.scenario + "\"");
  }
  OutputFolder folder(o.out, "--out");
  json report = {
      {"format", "thrustspace-report/1"}, {"layout", layout.name}, {"source", layout.source}};
  std::vector<std::string> figures;
  // The report is of the torque space, where the mission's sphere applies (the one rule of
  // cli/shared_options.h, as every command applies it).
  ReportContext c{layout,
                  folder,
                  report,
                  figures,
                  render::make_renderer3d(),
                  render::view_named("iso"),
                  width,
                  height,
                  ResolveSphere(o.sphere, layout, geom::Space::kTorque).radius,
                  o.sphere ? " --sphere " + Exact(*o.sphere) : "",
                  failed,
                  selected.stuck_on,
                  selected.degraded,
                  o,
                  drawn};
  std::string three_js, orbit_controls_js;
  c.viewers = render::read_three_js(three_js, orbit_controls_js, c.viewer_skipped);
  // With --strict, a verdict that is not met makes the exit code 1, after the report is written.
  std::vector<Section> sections = {c.LayoutSection(), c.AuditSection()};
  for (Section& section : c.FailureEventSections()) sections.push_back(std::move(section));
  sections.push_back(c.RobustSection());
  for (Section section :
       {c.PureSection(), c.WrenchSection(), c.ReliabilitySection(), c.AllocatorSection(o.samples),
        c.SimulationSection(), c.FailureSweepSection(), c.SixDofSection()}) {
    sections.push_back(std::move(section));
  }
  std::erase_if(sections, [](const Section& s) { return s.title.empty(); });
  if (std::none_of(c.verdicts.begin(), c.verdicts.end(),
                   [](const Verdict& v) { return v.name.rfind("Closed loop", 0) == 0; })) {
    c.verdicts.push_back({"Closed loop", std::nullopt,
                          report["simulation"].value("skipped", std::string("not run")),
                          "Closed-loop manoeuvre (paper 1)", false});
  }
  json summary = json::array();
  for (const Verdict& v : c.verdicts) {
    summary.push_back({{"verdict", v.name},
                       {"met", Optional(v.met)},
                       {"assessed", v.assessed},
                       {"detail", v.detail},
                       {"section", v.section}});
  }
  report["summary"] = summary;
  report["options"] = {{"failed", Ids(layout, failed)},
                       {"stuck_on", Ids(layout, selected.stuck_on)},
                       {"degraded", Ids(layout, selected.degraded)},
                       {"sphere_radius", Optional(c.sphere)},
                       {"scenario", o.scenario.empty() ? json(nullptr) : json(o.scenario)}};

  report["figures"] = figures;
  report["files"] = {"report.html", "report.md", "report.json"};
  if (!c.scenes.empty()) {
    folder.Add("three.min.js", std::move(three_js));
    folder.Add("OrbitControls.js", std::move(orbit_controls_js));
    folder.Add("viewer.js", render::viewer_script());
    report["viewers"] = {{"scenes", c.scenes},
                         {"scripts", {"three.min.js", "OrbitControls.js", "viewer.js"}}};
    for (const char* file : {"three.min.js", "OrbitControls.js", "viewer.js"}) {
      report["files"].push_back(file);
    }
    for (const std::string& file : c.scenes) report["files"].push_back(file);
  } else {
    report["viewers"] = {{"skipped", c.viewers ? "no 3-D figure" : c.viewer_skipped}};
  }
  const std::string title = "Thrustspace report - " + layout.name;
  folder.Add("report.md", Markdown(title, c.verdicts, sections));
  folder.Add("report.html", Html(title, c.verdicts, sections));
  folder.Add("report.json", report.dump(2) + "\n");
  folder.Commit();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  Step("done in " + Fixed(seconds, 3) + " s");
  return {layout.name, c.all_met, figures};
}

namespace {

int RunReport(const ReportOptions& o) {
  const ReportResult r = WriteReport(o);
  if (o.json) {
    std::cout << json{{"report", o.out + "/report.html"}, {"figures", r.figures}}.dump(2) << "\n";
  } else {
    std::printf("report of %s: %s/report.html (with report.md, report.json and %zu figures)\n",
                r.name.c_str(), o.out.c_str(), r.figures.size());
  }
  return o.strict && !r.met ? 1 : 0;
}

}  // namespace

void AddReportCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* command = app.add_subcommand(
      "report",
      "the main job: info, audit, reliability, allocators and the simulation, as "
      "report.html, report.md and report.json with PNG figures in one folder");
  command
      ->add_option("LAYOUT", o->layouts,
                   "layout: a thrustspace-layout/1 JSON file or a scene file; several, or a folder "
                   "of them: a batch, each layout's report in DIR/NAME (NAME: its file name "
                   "without extension) beside DIR/index.json and index.md")
      ->required();
  AddSceneOptions(*command, o->layout.scene);
  AddModeOption(*command, o->layout.mode);
  command->add_option("--out", o->out, "output folder (created; its parent must exist)")
      ->required();
  AddFailOption(command, o->fail,
                "the whole report is of the layout without them (figures keep the nominal sets "
                "as wireframes)");
  AddSphereOption(command, o->sphere);
  command->add_option("--scenario", o->scenario,
                      "the closed-loop run's scenario file: thrustspace-scenario/1 (simulate) or "
                      "thrustspace-scenario-6dof/1 (simulate-6dof); default: each one's defaults");
  command->add_option("--policy-cache", o->policy_cache,
                      "folder for the 6-DOF run's DP policies (as simulate-6dof)");
  AddSamplesOption(command, o->samples);
  AddFigureSizeOption(command, o->size);
  AddJsonFlag(command, o->json, "{report, figures} as JSON");
  AddStrictFlag(command, o->strict,
                "a verdict of the report (redundancy level, target reliability, simulation) is "
                "not met; the report is written either way");
  command->add_option(
      "--shard", o->shard,
      "I/N, a batch: only the I-th (0-based) of N consecutive parts of its layouts, "
      "into --shard-out; `thrustspace merge` writes the batch's folder from the N "
      "shard files, byte for byte");
  command->add_option("--shard-out", o->shard_out, "the shard file --shard writes (atomically)");
  command->add_option("--checkpoint", o->checkpoint,
                      "a batch: save each finished layout's report in FILE; the same command run "
                      "again continues after them, and writes --out only once all are done (FILE "
                      "is removed then)");
  command->add_flag("--mpi", o->mpi,
                    "a batch under mpirun: the layouts handed to the ranks as they finish; rank 0 "
                    "writes the batch's folder, byte for byte");
  command->callback([o, &exit_code] {
    const std::vector<std::string> paths = ExpandLayoutPaths(o->layouts);
    const bool batch = paths.size() > 1 || o->layouts.size() > 1 ||
                       std::filesystem::is_directory(o->layouts.front());
    if (batch || !o->shard.empty() || o->mpi || !o->checkpoint.empty()) {
      exit_code = RunReportBatch(*o, paths);
      return;
    }
    ReportOptions one = *o;
    one.layout.path = paths.front();
    exit_code = RunReport(one);
  });
}

}  // namespace thrustspace::cli
