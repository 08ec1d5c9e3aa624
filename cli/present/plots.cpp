#include "cli/present/plots.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "cli/json_util.h"
#include "render/plot.h"

namespace thrustspace::cli {
namespace {

namespace sim = alloc::sim;

render::Series Component(const std::string& name, const std::vector<double>& t,
                         const std::vector<Eigen::Vector3d>& v, int k, double scale = 1.0) {
  render::Series s{name, t, std::vector<double>(t.size()), false};
  for (std::size_t i = 0; i < t.size(); ++i) s.y[i] = v[i][k] * scale;
  return s;
}

std::string Title(const sim::SimulationResult& r, const std::string& what) {
  std::string title = what + " - " + r.layout + ", " + r.allocator + " + " + r.modulator;
  return title + FailureSuffix(r.failed_ids, r.stuck_on_ids, r.degraded_ids);
}

}  // namespace

std::string FailureSweepPng(const std::string& layout, const sim::FailureSweep& sweep) {
  // Each run in one series (no marker hides another): passed or failed, and whether the static
  // verdict says the same.
  const char* names[4] = {"passed", "failed (at the time flown)",
                          "failed (time flown), static set covers: disagree",
                          "passed, static set fails: disagree"};
  std::array<render::Series, 4> time, fuel;
  for (int k = 0; k < 4; ++k) {
    time[k] = render::Series{names[k], {}, {}, false, true};
    fuel[k] = render::Series{names[k], {}, {}, false, true};
  }
  for (std::size_t k = 0; k < sweep.runs.size(); ++k) {
    const sim::FailureRun& run = sweep.runs[k];
    const int which = run.agrees() ? (run.passed ? 0 : 1) : (run.passed ? 3 : 2);
    const double x = static_cast<double>(k + 1);
    time[which].x.push_back(x);
    time[which].y.push_back(run.settling_time_s.value_or(run.duration_s));
    fuel[which].x.push_back(x);
    fuel[which].y.push_back(run.propellant_kg);
  }
  std::string ranges;
  int first = 1;
  for (const sim::FailureSweepRow& row : sweep.by_failures) {
    if (row.runs == 0) continue;
    ranges += std::string(ranges.empty() ? "" : "; ") + std::to_string(row.failures) +
              " failed: " + std::to_string(first) +
              (row.runs > 1 ? "-" + std::to_string(first + row.runs - 1) : "");
    first += row.runs;
  }
  render::LineFigure figure{
      "Closed loop under every failure subset - " + layout + " (" + std::to_string(sweep.passed) +
          " of " + std::to_string(sweep.runs.size()) + " pass, " +
          std::to_string(sweep.disagreements) + " disagree with the static set)",
      "run (" + ranges + ")",
      {}};
  render::Panel time_panel{"settling time [s]", {}, std::nullopt, {}};
  render::Panel fuel_panel{"propellant [kg]", {}, std::nullopt, {}};
  for (int k = 0; k < 4; ++k) {
    if (time[k].x.empty()) continue;
    time_panel.series.push_back(time[k]);
    fuel[k].name.clear();  // one legend, in the upper panel
    fuel_panel.series.push_back(fuel[k]);
  }
  figure.panels = {time_panel, fuel_panel};
  return render::line_plot_png(figure);
}

std::vector<std::pair<std::string, std::string>> SimulationPngs(const sim::SimulationResult& r,
                                                                const sim::Scenario& scenario) {
  std::vector<std::pair<std::string, std::string>> out;
  const sim::TimeHistory& h = r.history;
  const std::vector<double>& t = h.time_s;
  const char* axis[] = {"yaw", "pitch", "roll"};
  const char* rate[] = {"p", "q", "r"};

  render::LineFigure euler{Title(r, "Euler angles (3-2-1)"), "time [s]", {}};
  for (int k = 0; k < 3; ++k) {
    render::Panel panel{std::string(axis[k]) + " [deg]", {}, std::nullopt, {}};
    panel.series.push_back(Component(axis[k], t, h.euler_deg, k));
    panel.series.push_back(
        render::Series{"target",
                       {t.front(), t.back()},
                       {scenario.target_euler_deg[k], scenario.target_euler_deg[k]},
                       true});
    euler.panels.push_back(panel);
  }
  out.emplace_back("euler.png", render::line_plot_png(euler));

  render::LineFigure rates{Title(r, "Body rates"), "time [s]", {}};
  for (int k = 0; k < 3; ++k) {
    rates.panels.push_back(render::Panel{std::string(rate[k]) + " [deg/s]",
                                         {Component(rate[k], t, h.omega_radps, k, 180.0 / M_PI)},
                                         std::nullopt,
                                         {}});
  }
  out.emplace_back("rates.png", render::line_plot_png(rates));

  render::LineFigure error{Title(r, "Attitude error"), "time [s]", {}};
  // Log axis: the band (0.5 deg by default) and the settled error are decades below the start.
  render::Panel error_panel{
      "error [deg] (log)", {{"error", t, h.error_deg, false}}, std::nullopt, {r.band_deg}};
  error_panel.log_y = true;
  error.panels.push_back(error_panel);
  render::Panel torque_panel{"torque [N m]", {}, std::nullopt, {}};
  for (int k = 0; k < 3; ++k) {
    torque_panel.series.push_back(
        Component(std::string("M") + "xyz"[k] + " (interval mean)", t, h.torque_applied_Nm, k));
  }
  error.panels.push_back(torque_panel);
  out.emplace_back("error.png", render::line_plot_png(error));

  render::LineFigure fuel{Title(r, "Propellant used"), "time [s]", {}};
  std::vector<double> grams(h.propellant_kg.size());
  for (std::size_t i = 0; i < grams.size(); ++i) grams[i] = 1000.0 * h.propellant_kg[i];
  fuel.panels.push_back(
      render::Panel{"propellant [g]", {{"propellant", t, grams, false}}, std::nullopt, {}});
  fuel.height_px = 420;
  out.emplace_back("propellant.png", render::line_plot_png(fuel));

  render::RasterFigure firings{
      Title(r, "Thruster firings"), "time [s]", 0.0, std::max(r.duration_s, r.step_s), {}};
  for (const sim::ThrusterUse& use : r.thrusters) {
    firings.rows.push_back(render::RasterRow{"thruster " + use.id, use.firings});
  }
  out.emplace_back("firings.png", render::raster_png(firings));
  return out;
}

std::string ActiveStatesPng(const std::string& layout, const geom::AuditSummary& s) {
  return ActiveStatesPng(layout, s.subsets_by_failures, s.active_states_by_failures, false);
}

std::string ActiveStatesPng(const std::string& layout, const std::vector<uint64_t>& subsets,
                            const std::vector<uint64_t>& active_states, bool events) {
  render::BarFigure f;
  f.title = std::string(events ? "Active states by number of failure events - "
                               : "Active states by number of failures - ") +
            layout;
  f.x_label = events ? "failure events" : "failed thrusters";
  f.y_label = events ? "event combinations" : "failure subsets";
  render::BarSeries all{events ? "combinations" : "subsets", {}},
      active{"active (zero torque inside)", {}};
  if (!events) active.name = "active (still positively spanning)";
  // Every number of failures the audit visited, those with no active state too.
  for (std::size_t k = 0; k < active_states.size(); ++k) {
    if (subsets[k] == 0) continue;  // beyond --max-failures: not visited
    f.categories.push_back(std::to_string(k));
    all.values.push_back(static_cast<double>(subsets[k]));
    active.values.push_back(static_cast<double>(active_states[k]));
  }
  f.series = {all, active};
  return render::bar_chart_png(f);
}

std::string ReliabilityCurvePng(const std::string& layout,
                                const reliability::LayoutReliability& r) {
  // 1 - R on a log axis: R(t) itself sits squashed against 1 for any useful layout.
  render::Series curve{"layout 1 - R(t)", {}, {}, false};
  for (const auto& [t, value] : r.curve) {
    curve.x.push_back(t);
    curve.y.push_back(1.0 - value);
  }
  render::Series single{"one thruster 1 - e^(-lambda t)", {}, {}, true};
  if (!r.thruster_reliability.empty() && r.duration_s > 0.0) {
    const double lambda =
        -std::log(*std::min_element(r.thruster_reliability.begin(), r.thruster_reliability.end())) /
        r.duration_s;
    for (double t : curve.x) {
      single.x.push_back(t);
      single.y.push_back(-std::expm1(-lambda * t));
    }
  }
  char title[160];
  std::snprintf(title, sizeof title, "Reliability over the mission - %s (R = %.6f at %.0f s, %s)",
                layout.c_str(), r.layout_reliability, r.duration_s, r.method.c_str());
  render::Panel panel{"unreliability 1 - R (log)", {curve, single}, std::nullopt, {}};
  panel.log_y = true;
  render::LineFigure f{title, "time [s]", {panel}};
  f.height_px = 460;
  return render::line_plot_png(f);
}

std::string AllocatorRatiosPng(const std::string& layout,
                               const std::vector<alloc::AllocatorComparisonRow>& rows) {
  render::BarFigure f;
  f.title = "Share of the attainable set each allocator reaches - " + layout;
  f.x_label = "allocator";
  f.y_label = "volume ratio";
  // Two bars per allocator, equal where its set is exact: the proven lower and upper bounds.
  render::BarSeries lower{"volume / AMS volume, proven lower bound", {}};
  render::BarSeries upper{"proven upper bound", {}};
  for (const alloc::AllocatorComparisonRow& row : rows) {
    if (!row.reach) continue;
    f.categories.push_back(row.name);
    lower.values.push_back(row.reach->volume_ratio);
    upper.values.push_back(row.reach->volume_ratio_upper);
  }
  if (f.categories.empty()) {
    f.categories.push_back("none");
    lower.values.push_back(0.0);
    upper.values.push_back(0.0);
  }
  f.series = {lower, upper};
  return render::bar_chart_png(f);
}

}  // namespace thrustspace::cli
