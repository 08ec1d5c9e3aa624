#include "cli/report.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "alloc/sim/simulation.h"
#include "cli/json_util.h"
#include "cli/layout_options.h"
#include "cli/output_folder.h"
#include "cli/present/allocators.h"
#include "cli/present/figures.h"
#include "cli/present/plots.h"
#include "cli/present/pure.h"
#include "cli/progress.h"
#include "cli/shared_options.h"
#include "cli/simulate.h"
#include "geom/algebraic_feasibility.h"
#include "geom/audit.h"
#include "geom/input_error.h"
#include "reliability/layout_reliability.h"
#include "render/scene3d.h"
#include "render/web_viewer.h"

namespace thrustspace::cli {
namespace {

using nlohmann::json;

struct ReportOptions {
  LayoutOptions layout;
  std::string out;
  int samples = kDefaultSamples;
  std::string size = kDefaultFigureSize;
  bool json = false;
  bool strict = false;
};

std::string Fixed(double v, int digits = 6) { return geom::format_number(v, digits); }

// A figure: the PNG, and for a 3-D one the scene file its interactive viewer draws.
struct Figure {
  std::string file;  // PNG, or empty when only the interactive view exists (no OSMesa)
  std::string caption;
  std::string scene;  // viewer id, empty for a 2-D plot or when three.js is missing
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

std::string Markdown(const std::string& title, const std::vector<Section>& sections) {
  std::ostringstream md;
  md << "# " << title << "\n\n";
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
      if (!f.scene.empty()) {
        md << "(" << (f.file.empty() ? f.caption + " - " : "")
           << "interactive in report.html: " << f.scene_file << ")\n\n";
      }
    }
  }
  return md.str();
}

std::string Html(const std::string& title, const std::vector<Section>& sections) {
  std::ostringstream h;
  std::vector<std::string> scenes;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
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
       ".viewer-message{color:#a33;font-size:.9em}\n</style>\n</head>\n<body>\n<h1>"
    << Escape(title) << "</h1>\n";
  for (const Section& s : sections) {
    h << "<h2>" << Escape(s.title) << "</h2>\n";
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
        << (f.scene.empty() ? "" : " Drag to turn, wheel to zoom; the boxes show and hide parts.")
        << "</figcaption></figure>\n";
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
  std::optional<double> sphere;  // the mission's, in torque space
  bool all_met = true;  // every verdict stated (redundancy, reliability target, simulation)
  int n = layout.size();
  bool viewers = false;             // three.js found: 3-D figures are interactive too
  std::string viewer_skipped;       // why not
  std::vector<std::string> scenes;  // scene files written

  // 3-D figures are drawn when either the PNG renderer (OSMesa) or the viewer (three.js) exists.
  bool draws_3d() const { return renderer || viewers; }

  void add_figure(Section& section, const std::string& file, std::string bytes,
                  const std::string& caption) {
    folder.Add(file, std::move(bytes));
    section.figures.push_back({file, caption, "", ""});
    figures.push_back(file);
  }

  // A 3-D figure: FILE.png (OSMesa) and FILE.scene.js for the page's viewer (three.js).
  void add_figure(Section& section, const std::string& file, const render::Scene3d& scene,
                  const std::string& caption) {
    Figure figure{"", caption, "", ""};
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
  // Geometric layouts only (empty title otherwise): pure torque and pure force.
  Section PureSection();
};

Section ReportContext::LayoutSection() {
  // --- info ---
  Step("layout");
  const geom::AlgebraicFeasibility feasibility =
      geom::algebraic_feasibility(layout, geom::Space::kTorque);
  Section info{"Layout", {}, {}, {}};
  info.paragraphs.push_back(layout.description.empty() ? "(no description)" : layout.description);
  info.paragraphs.push_back(
      std::to_string(n) + " thrusters (" +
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
      {"thrusters", n},
      {"ids", layout.ids()},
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
               "The layout: body and thruster force directions (or torque columns), with ids.");
  }
  return info;
}

Section ReportContext::AuditSection() {
  // --- audit ---
  Step("audit of the failure subsets");
  geom::AuditOptions audit_options;
  audit_options.sphere_radius = sphere;
  if (n > geom::kMaxFullEnumerationThrusters) {
    audit_options.max_failures = layout.mission.redundancy_level.value_or(2) + 1;
  }
  const geom::AuditSummary audit = geom::audit(layout, audit_options);
  Section audit_section{"Failures: redundancy, active states, minimal cut sets", {}, {}, {}};
  const int required_level = layout.mission.redundancy_level.value_or(-1);
  if (required_level >= 0 && audit.redundancy_level < required_level) all_met = false;
  audit_section.paragraphs.push_back(
      "Redundancy level " + std::to_string(audit.redundancy_level) +
      (required_level >= 0
           ? (audit.redundancy_level >= required_level
                  ? " (mission asks " + std::to_string(required_level) + ": met)"
                  : " (mission asks " + std::to_string(required_level) + ": NOT met)")
           : "") +
      "; " + std::to_string(audit.subsets_checked) + " failure subsets checked exactly; " +
      std::to_string(audit.minimal_cut_sets.size()) + " minimal cut sets.");
  std::string cuts;
  for (std::size_t k = 0; k < audit.minimal_cut_sets.size() && k < 40; ++k) {
    cuts += (k ? " " : "") + IdList(layout, audit.minimal_cut_sets[k]);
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
                                   IdList(layout, geom::mask_indices(w.failed, n))});
  }
  json cut_ids = json::array();
  for (const auto& cut : audit.minimal_cut_sets) cut_ids.push_back(Ids(layout, cut));
  report["audit"] = {{"subsets_checked", audit.subsets_checked},
                     {"redundancy_level", audit.redundancy_level},
                     {"active_states_by_failures", audit.active_states_by_failures},
                     {"minimal_cut_sets", cut_ids},
                     {"required_thrust_N", Optional(audit.required_thrust_N)}};
  add_figure(
      audit_section, "active-states.png", ActiveStatesPng(layout.name, audit),
      "Failure subsets and the active ones (still positively spanning) by number of failures.");
  if (draws_3d()) {
    Step("attainable-set figures");
    AmsFigureOptions ams_options;
    ams_options.sphere_radius = sphere;
    ams_options.view = iso;
    ams_options.width_px = width;
    ams_options.height_px = height;
    add_figure(audit_section, "ams.png", AmsFigure(layout, ams_options).scene,
               "The attainable torque set against the required sphere (red: parts of the sphere "
               "outside).");
    if (audit.worst_inscribed_radius_by_failures.size() > 2 && n >= 2) {
      ams_options.failed =
          geom::mask_indices(audit.worst_inscribed_radius_by_failures[2].failed, n);
      add_figure(
          audit_section, "ams-worst-double-failure.png", AmsFigure(layout, ams_options).scene,
          "The worst double failure " + IdList(layout, ams_options.failed) +
              " (smallest inscribed radius): its set shaded, the nominal one as a wireframe.");
      report["audit"]["worst_double_failure"] = Ids(layout, ams_options.failed);
    }
  }
  return audit_section;
}

Section ReportContext::PureSection() {
  Section section{"", {}, {}, {}};
  if (!geom::has_space(layout, geom::Space::kWrench)) return section;
  Step("pure torque and pure force");
  section.title = "Pure torque and pure force";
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
    const RequiredSphere required = ResolvePureSphere(std::nullopt, layout, kind);
    const geom::PureSet nominal = geom::pure_set(layout, {kind, {}, required.radius});
    json entry = PureSetJson(layout, nominal, required.source, false);
    std::vector<std::string> row{PureTitle(kind), PureSummary(nominal),
                                 required.radius
                                     ? Fixed(*required.radius) + " " + PureUnit(kind) +
                                           (*nominal.sphere_covered ? " covered" : " NOT covered")
                                     : "-"};
    if (n <= geom::kMaxAuditThrusters && n <= 24) {
      geom::PureAuditOptions audit;
      audit.kind = kind;
      audit.max_failures = std::min(tolerate, n);
      audit.tolerate = std::min(tolerate, n);
      audit.sphere_radius = required.radius;
      const geom::PureAudit a = geom::pure_audit(layout, audit);
      row.push_back(Fixed(a.worst_radius) + " " + PureUnit(kind));
      row.push_back(IdList(layout, geom::mask_indices(a.worst_mask, n)));
      row.push_back(!a.required_thrust_N                  ? "-"
                    : std::isfinite(*a.required_thrust_N) ? Fixed(*a.required_thrust_N)
                                                          : "none suffices");
      entry["after_failures"] = {
          {"tolerate", a.tolerate},
          {"worst_inscribed_radius", a.worst_radius},
          {"worst_failed", Ids(layout, geom::mask_indices(a.worst_mask, n))},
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
      figure.sphere_radius = required.radius;
      figure.view = iso;
      figure.width_px = width;
      figure.height_px = height;
      const std::string file = std::string("pure-") + geom::pure_kind_name(kind) + ".png";
      add_figure(
          section, file, PureFigure(layout, figure).scene,
          "The " + PureTitle(kind) + " set (shaded) inside every " +
              (kind == geom::PureKind::kTorque ? "torque at any force" : "force at any torque") +
              " (wireframe).");
      if (required.radius) {
        CouplingSummary coupling;
        const render::Scene3d scene =
            CouplingScene(layout, kind, {}, *required.radius, coupling, /*subdivisions=*/2);
        const std::string name = std::string("coupling-") + geom::pure_kind_name(kind) + ".png";
        add_figure(section, name, scene,
                   "Coupling: the least parasitic " +
                       std::string(kind == geom::PureKind::kTorque ? "force" : "torque") +
                       " that the required " + Fixed(*required.radius) + " " + PureUnit(kind) +
                       " costs in each direction (" + std::to_string(coupling.directions) +
                       " directions; largest " + Fixed(coupling.largest, 4) + ").");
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
  try {
    const reliability::LayoutReliability r = reliability::layout_reliability(layout, {});
    if (layout.mission.target_reliability &&
        r.layout_reliability < *layout.mission.target_reliability) {
      all_met = false;
    }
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
    report["reliability"] = {{"skipped", why}};
  }
  return reliability_section;
}

Section ReportContext::AllocatorSection(int samples) {
  // --- compare ---
  Step("allocators (" + std::to_string(samples) + " samples where a set is bracketed)");
  const alloc::AllocatorComparison comparison =
      alloc::compare_allocators(layout, geom::Space::kTorque, {}, samples);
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
    const auto value = [&](double lower, double upper, int digits) {
      return lower == upper ? Fixed(lower, digits)
                            : "[" + Fixed(lower, digits) + ", " + Fixed(upper, digits) + "]";
    };
    compare_section.table.push_back({row.name, value(r.volume, r.volume_upper, 6),
                                     value(r.volume_ratio, r.volume_ratio_upper, 4),
                                     value(r.inscribed_radius, r.inscribed_radius_upper, 6),
                                     r.method});
  }
  report["allocators"] = AllocatorRowsJson(rows);
  report["ams"] = {{"volume", ams.volume}, {"inscribed_radius", ams.inscribed_radius}};
  add_figure(compare_section, "allocators.png", AllocatorRatiosPng(layout.name, rows),
             "The share of the AMS each allocator reaches.");
  if (draws_3d() && ams.origin_interior) {
    AmsFigureOptions reach_options;
    reach_options.sphere_radius = sphere;
    reach_options.view = iso;
    reach_options.width_px = width;
    reach_options.height_px = height;
    reach_options.allocator = "pinv";
    add_figure(compare_section, "ams-pinv.png", AmsFigure(layout, reach_options).scene,
               "The pseudo-inverse's set (orange) inside the AMS: what paper 1's generalised "
               "inverse reaches.");
  }
  return compare_section;
}

Section ReportContext::SimulationSection() {
  // --- simulate ---
  Section sim_section{"Closed-loop manoeuvre (paper 1)", {}, {}, {}};
  if (layout.spacecraft.inertia_kgm2) {
    Step("simulation");
    try {
      const alloc::sim::Scenario scenario;
      const alloc::sim::SimulationResult r = alloc::sim::simulate(layout, scenario);
      if (!r.passed) all_met = false;
      sim_section.paragraphs.push_back(
          "From (0, 0, 0) to (10, 20, -15) deg yaw, pitch, roll with " + r.allocator + " + " +
          r.modulator + ": verdict " + (r.passed ? "PASS" : "FAIL") + " - " + r.reason +
          ". Propellant " + Fixed(r.propellant_kg) + " kg, total impulse " +
          Fixed(r.total_impulse_Ns) + " N·s; propulsion mass estimate " +
          Fixed(r.mass.total_kg, 4) + " kg.");
      for (auto& [name, bytes] : SimulationPngs(r, scenario)) {
        add_figure(sim_section, "simulation-" + name, std::move(bytes),
                   "Simulation: " + name.substr(0, name.size() - 4));
      }
      folder.Add("simulation.csv", SimulationCsv(r));
      report["simulation"] = SimulationSummaryJson(r, {"simulation.csv"});
    } catch (const geom::InputError& error) {
      const std::string why = error.what();  // the layout's field: report has no such flag
      sim_section.paragraphs.push_back("Skipped: " + why);
      report["simulation"] = {{"skipped", why}};
    }
  } else {
    sim_section.paragraphs.push_back("Skipped: the layout has no spacecraft.inertia_kgm2.");
    report["simulation"] = {{"skipped", "no spacecraft.inertia_kgm2"}};
  }
  return sim_section;
}

int RunReport(const ReportOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const geom::Layout layout = o.layout.Load();
  const auto [width, height] = ParseSize(o.size, "--size");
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
                  ResolveSphere(std::nullopt, layout, geom::Space::kTorque).radius};
  std::string three_js, orbit_controls_js;
  c.viewers = render::read_three_js(three_js, orbit_controls_js, c.viewer_skipped);
  // With --strict, a verdict that is not met makes the exit code 1, after the report is written.
  std::vector<Section> sections = {c.LayoutSection(),
                                   c.AuditSection(),
                                   c.PureSection(),
                                   c.ReliabilitySection(),
                                   c.AllocatorSection(o.samples),
                                   c.SimulationSection()};
  std::erase_if(sections, [](const Section& s) { return s.title.empty(); });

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
  folder.Add("report.md", Markdown(title, sections));
  folder.Add("report.html", Html(title, sections));
  folder.Add("report.json", report.dump(2) + "\n");
  folder.Commit();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  Step("done in " + Fixed(seconds, 3) + " s");
  if (o.json) {
    std::cout << json{{"report", o.out + "/report.html"}, {"figures", figures}}.dump(2) << "\n";
  } else {
    std::printf("report of %s: %s/report.html (with report.md, report.json and %zu figures)\n",
                layout.name.c_str(), o.out.c_str(), figures.size());
  }
  return o.strict && !c.all_met ? 1 : 0;
}

}  // namespace

void AddReportCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* command = app.add_subcommand(
      "report",
      "the main job: info, audit, reliability, allocators and the simulation, as "
      "report.html, report.md and report.json with PNG figures in one folder");
  o->layout.AddTo(*command);
  command->add_option("--out", o->out, "output folder (created; its parent must exist)")
      ->required();
  AddSamplesOption(command, o->samples);
  AddFigureSizeOption(command, o->size);
  AddJsonFlag(command, o->json, "{report, figures} as JSON");
  AddStrictFlag(command, o->strict,
                "a verdict of the report (redundancy level, target reliability, simulation) is "
                "not met; the report is written either way");
  command->callback([o, &exit_code] { exit_code = RunReport(*o); });
}

}  // namespace thrustspace::cli
