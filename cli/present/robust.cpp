#include "cli/present/robust.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>

#include "cli/json_util.h"
#include "cli/progress.h"
#include "render/plot.h"

namespace thrustspace::cli {
namespace {

using nlohmann::json;
constexpr double kPi = 3.14159265358979323846;

std::string Fmt(const char* format, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

const char* Unit(geom::Space space) { return space == geom::Space::kForce ? "N" : "N·m"; }

// The q-quantile of sorted values (nearest rank).
double Quantile(const std::vector<double>& sorted, double q) {
  const std::size_t n = sorted.size();
  const std::size_t k =
      std::min(n - 1, static_cast<std::size_t>(std::ceil(q * n)) - (q > 0 ? 1 : 0));
  return sorted[k];
}

json Distribution(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const double mean = std::accumulate(values.begin(), values.end(), 0.0) / values.size();
  return {{"min", values.front()},
          {"p01", Quantile(values, 0.01)},
          {"p05", Quantile(values, 0.05)},
          {"median", Quantile(values, 0.5)},
          {"mean", mean},
          {"p95", Quantile(values, 0.95)},
          {"max", values.back()}};
}

}  // namespace

std::vector<RobustFailureRow> RobustByFailures(const std::vector<geom::RobustSubset>& subsets,
                                               std::size_t base) {
  std::vector<RobustFailureRow> rows;
  for (const geom::RobustSubset& s : subsets) {
    const int k = static_cast<int>(s.failed.size() - base);
    if (static_cast<int>(rows.size()) <= k) {
      rows.resize(k + 1);
      rows[k].failures = k;
      rows[k].worst_lower = rows[k].worst_upper = std::numeric_limits<double>::infinity();
    }
    RobustFailureRow& row = rows[k];
    ++row.subsets;
    if (s.bracket.guaranteed_lower < row.worst_lower) {
      row.worst_lower = s.bracket.guaranteed_lower;
      row.worst_failed = s.failed;
    }
    row.worst_upper = std::min(row.worst_upper, s.bracket.witness_upper);
    if (s.bracket.verdict) {
      row.guaranteed += *s.bracket.verdict == geom::RobustVerdict::kGuaranteed;
      row.violated += *s.bracket.verdict == geom::RobustVerdict::kViolated;
      row.undecided += *s.bracket.verdict == geom::RobustVerdict::kUndecided;
    }
  }
  return rows;
}

json RobustFailureRowsJson(const geom::Layout& layout, const std::vector<RobustFailureRow>& rows) {
  json out = json::array();
  for (const RobustFailureRow& row : rows) {
    out.push_back({{"failures", row.failures},
                   {"subsets", row.subsets},
                   {"worst_guaranteed_lower", row.worst_lower},
                   {"worst_witness_upper", row.worst_upper},
                   {"worst_failed", Ids(layout, row.worst_failed)},
                   {"guaranteed", row.guaranteed},
                   {"violated", row.violated},
                   {"undecided", row.undecided}});
  }
  return out;
}

std::string RobustFailureRowsText(const geom::Layout& layout,
                                  const std::vector<RobustFailureRow>& rows, geom::Space space,
                                  bool with_sphere) {
  std::ostringstream out;
  for (const RobustFailureRow& row : rows) {
    out << "    " << row.failures << " failed: " << row.subsets << " subsets, worst ["
        << Fmt("%.6g", row.worst_lower) << ", " << Fmt("%.6g", row.worst_upper) << "] "
        << Unit(space) << " at " << IdList(layout, row.worst_failed);
    if (with_sphere) {
      out << "; " << row.guaranteed << " guaranteed, " << row.undecided << " undecided, "
          << row.violated << " violated";
    }
    out << "\n";
  }
  return out.str();
}

namespace {

json BracketJson(const geom::RobustBracket& b) {
  return {{"guaranteed_lower", b.guaranteed_lower},
          {"witness_upper", b.witness_upper},
          {"relative_gap", b.relative_gap},
          {"converged", b.converged},
          {"exact", b.exact},
          {"verdict", b.verdict ? json(geom::robust_verdict_name(*b.verdict)) : json(nullptr)}};
}

}  // namespace

std::string MarginValue(geom::MarginParameter parameter, double value) {
  switch (parameter) {
    case geom::MarginParameter::kDirectionError:
      return Fmt("%.4g deg", value);
    case geom::MarginParameter::kThrustError:
      return Fmt("%.4g %%", 100.0 * value);
    case geom::MarginParameter::kCenterOfMassOffset:
      return Fmt("%.4g mm", 1000.0 * value);
  }
  return "";
}

std::string UncertaintySummary(const geom::Layout& layout) {
  double angle = 0.0, thrust = 0.0, position = 0.0;
  int with_angle = 0;
  for (const geom::Thruster& t : layout.thrusters) {
    angle = std::max(angle, t.errors.direction_error_deg);
    thrust = std::max(thrust, t.errors.thrust_error_fraction);
    position = std::max(position, t.errors.position_error_m);
    with_angle += t.errors.direction_error_deg > 0.0;
  }
  std::vector<std::string> parts;
  if (angle > 0.0) {
    parts.push_back("direction error <= " + Fmt("%.4g", angle) + " deg (" +
                    std::to_string(with_angle) + " thrusters)");
  }
  if (thrust > 0.0) parts.push_back("thrust error <= ±" + Fmt("%.4g", 100.0 * thrust) + " %");
  if (position > 0.0)
    parts.push_back("position error <= ±" + Fmt("%.4g", 1000.0 * position) + " mm");
  const Eigen::Vector3d box = layout.uncertainty.center_of_mass_box_m;
  if (box.maxCoeff() > 0.0) {
    parts.push_back("centre of mass in a box ±(" + Fmt("%.4g", 1000 * box[0]) + ", " +
                    Fmt("%.4g", 1000 * box[1]) + ", " + Fmt("%.4g", 1000 * box[2]) + ") mm");
  }
  const auto& path = layout.uncertainty.center_of_mass_path_m;
  if (!path.empty()) {
    parts.push_back("centre of mass along a path of " + std::to_string(path.size()) +
                    " points over " + Fmt("%.6g", path.front().t_s) + "-" +
                    Fmt("%.6g", path.back().t_s) + " s");
  }
  if (parts.empty()) return "none (the layout as drawn)";
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? "" : "; ") + p;
  return out;
}

void ApplyMonteCarlo(RobustRun& run, geom::MonteCarloResult result) {
  run.monte_carlo = std::move(result);
  const double worst = run.monte_carlo->inscribed_radius[run.monte_carlo->worst_index];
  geom::RobustBracket& b = run.bracket;
  if (worst < b.witness_upper) {
    b.witness_upper = worst;
    b.witness = run.monte_carlo->worst;
    b.guaranteed_lower = std::min(b.guaranteed_lower, worst);
    b.relative_gap = worst > 0.0 ? (worst - b.guaranteed_lower) / worst : 0.0;
    b.converged = b.relative_gap <= run.request.relative_gap;
    run.witness_source = "Monte Carlo sample #" + std::to_string(run.monte_carlo->worst_index);
    if (b.verdict && *b.verdict == geom::RobustVerdict::kUndecided &&
        !run.monte_carlo->worst_covered) {
      b.verdict = geom::RobustVerdict::kViolated;
    }
  }
}

RobustRun RunRobust(const geom::Layout& layout, const RobustRequest& request) {
  RobustRun run;
  run.layout = layout;
  run.request = request;
  geom::RobustOptions options;
  options.space = request.space;
  options.failed = request.failed;
  options.sphere_radius = request.sphere.radius;
  options.relative_gap = request.relative_gap;
  run.bracket = geom::certified_radius(layout, options);
  if (request.max_failures > 0) {
    Progress bar("robust: guarantee per failure subset", "subsets");
    run.subsets =
        geom::certified_radius_by_subset(layout, options, request.max_failures, request.threads,
                                         [&](std::size_t done, std::size_t total) {
                                           if (request.progress) bar.Update(done, total);
                                         });
    bar.Finish();
    run.by_failures = RobustByFailures(run.subsets, request.failed.size());
  }
  if (request.margins && request.sphere.radius && *request.sphere.radius > 0.0) {
    Progress bar("robust: tolerance margins", "uncertainties");
    geom::MarginOptions m;
    m.space = request.space;
    m.sphere_radius = *request.sphere.radius;
    m.max_failures = request.max_failures;
    m.failed = request.failed;
    m.threads = request.threads;
    m.progress = [&](std::size_t done, std::size_t total) {
      if (request.progress) bar.Update(done, total);
    };
    run.margins = geom::tolerance_margins(layout, m);
    bar.Finish();
  }
  if (request.samples > 0) {
    Progress bar("robust: Monte Carlo", "realisations");
    geom::MonteCarloOptions mc;
    mc.space = request.space;
    mc.failed = request.failed;
    mc.samples = request.samples;
    mc.seed = request.seed;
    mc.distribution = request.distribution;
    mc.sphere_radius = request.sphere.radius;
    mc.threads = request.threads;
    mc.progress = [&](std::size_t done, std::size_t total) {
      if (request.progress) bar.Update(done, total);
    };
    geom::MonteCarloResult result = geom::monte_carlo(layout, mc);
    bar.Finish();
    ApplyMonteCarlo(run, std::move(result));
  }
  return run;
}

json RealisationJson(const geom::Layout& layout, const geom::Realisation& r) {
  json thrusters = json::array();
  for (int i = 0; i < layout.size(); ++i) {
    const geom::Thruster& t = layout.thrusters[i];
    json entry = {{"id", t.id}, {"thrust_scale", r.thrust_scale[i]}};
    if (t.u_T_B) {
      entry["direction"] = Vector(r.directions[i]);
      const double angle =
          std::atan2(r.directions[i].cross(*t.u_T_B).norm(), r.directions[i].dot(*t.u_T_B));
      entry["direction_error_deg"] = angle * 180.0 / kPi;
    }
    if (t.r_TB_B_m) {
      entry["position_m"] = Vector(r.positions_m[i]);
      entry["position_error_m"] = (r.positions_m[i] - *t.r_TB_B_m).cwiseAbs().maxCoeff();
    }
    thrusters.push_back(entry);
  }
  return {{"center_of_mass_m", Vector(r.center_of_mass_m)},
          {"time_s", Optional(r.time_s)},
          {"thrusters", thrusters}};
}

json RobustSubsetJson(const geom::Layout& layout, const geom::RobustSubset& s) {
  json out = {{"failed", Ids(layout, s.failed)}};
  out.update(BracketJson(s.bracket));
  return out;
}

json RobustJson(const RobustRun& run) {
  const geom::Layout& layout = run.layout;
  const RobustRequest& q = run.request;
  json out = {
      {"name", layout.name},
      {"space", geom::space_name(q.space)},
      {"failed", Ids(layout, q.failed)},
      {"uncertainty", UncertaintySummary(layout)},
      {"sphere_radius", Optional(q.sphere.radius)},
      {"sphere_source", q.sphere.source},
      {"method", run.bracket.exact
                     ? "exact (no uncertainty: the drawn layout is the only realisation)"
                     : "certified: lower bound proven by branch and bound on the unit sphere; "
                       "upper bound the exact radius of the witness realisation"}};
  out.update(BracketJson(run.bracket));
  out["cells"] = run.bracket.cells;
  out["regions"] = run.bracket.regions;
  out["worst_direction"] = Vector(run.bracket.worst_direction);
  out["witness"] = RealisationJson(layout, run.bracket.witness);
  out["witness_source"] = run.witness_source;
  out["by_failures"] = RobustFailureRowsJson(layout, run.by_failures);
  json margins = json::array();
  for (const geom::Margin& m : run.margins) {
    margins.push_back(
        {{"parameter", geom::margin_parameter_name(m.parameter)},
         {"failures", m.failures},
         {"covered_as_drawn", m.covered_as_drawn},
         {"tolerated", m.tolerated},
         {"not_tolerated", Optional(m.not_tolerated)},
         {"violation_proven", m.violation_proven},
         {"search_cap", m.cap},
         {"limiting_failed", Ids(layout, m.limiting_failed)},
         {"not_applicable", m.not_applicable.empty() ? json(nullptr) : json(m.not_applicable)}});
  }
  out["margins"] = margins;
  if (!run.monte_carlo) {
    out["monte_carlo"] = nullptr;
    return out;
  }
  const geom::MonteCarloResult& mc = *run.monte_carlo;
  const long long n = static_cast<long long>(mc.inscribed_radius.size());
  json m = {{"samples", n},
            {"seed", q.seed},
            {"thrust_error_distribution", geom::thrust_error_distribution_name(q.distribution)},
            {"method", "estimated: exact attainable set of each seeded realisation"},
            {"inscribed_radius", Distribution(mc.inscribed_radius)},
            {"volume", Distribution(mc.volume)},
            {"worst_index", mc.worst_index},
            {"worst_inscribed_radius", mc.inscribed_radius[mc.worst_index]},
            {"worst", RealisationJson(layout, mc.worst)},
            {"above_guaranteed_lower",
             mc.inscribed_radius[mc.worst_index] >= run.bracket.guaranteed_lower}};
  if (q.sphere.radius) {
    const auto [lo, hi] = geom::clopper_pearson(mc.covered, n);
    m["covered"] = mc.covered;
    m["p_covered"] = static_cast<double>(mc.covered) / n;
    m["p_covered_95"] = {lo, hi};
    m["p_covered_interval"] = "Clopper-Pearson 95 % confidence interval (an estimate)";
  }
  out["monte_carlo"] = m;
  return out;
}

std::string RobustText(const RobustRun& run) {
  const geom::Layout& layout = run.layout;
  const RobustRequest& q = run.request;
  const geom::RobustBracket& b = run.bracket;
  const char* unit = Unit(q.space);
  std::ostringstream out;
  out << "guarantee under uncertainty for " << layout.name << " (" << layout.size()
      << " thrusters; failed: " << (q.failed.empty() ? "none" : IdList(layout, q.failed)) << "), "
      << geom::space_name(q.space) << " space\n";
  out << "  uncertainty: " << UncertaintySummary(layout) << "\n";
  out << "  largest sphere inside the attainable set of every realisation: ["
      << Fmt("%.6g", b.guaranteed_lower) << ", " << Fmt("%.6g", b.witness_upper) << "] " << unit;
  if (b.exact) {
    out << " (exact: no uncertainty)\n";
  } else {
    out << "\n    lower: proven (branch and bound, " << b.cells << " sphere cells, " << b.regions
        << " centre-of-mass region" << (b.regions == 1 ? "" : "s")
        << "); upper: the exact radius of a realisation (" << run.witness_source
        << ", --json witness); gap " << Fmt("%.3g", 100.0 * b.relative_gap) << " %"
        << (b.converged ? "" : " (not converged)") << "\n";
  }
  if (b.verdict) {
    out << "  required sphere " << Fmt("%.6g", *q.sphere.radius) << " " << unit << " ("
        << q.sphere.source << "): " << geom::robust_verdict_name(*b.verdict);
    if (*b.verdict == geom::RobustVerdict::kViolated) {
      out << " (the witness realisation does not cover it)";
    }
    if (*b.verdict == geom::RobustVerdict::kUndecided) out << " (the bracket straddles it)";
    out << "\n";
  }
  if (!run.by_failures.empty()) {
    out << "  per failure subset (guaranteed lower / witness upper, worst subset):\n";
    out << RobustFailureRowsText(layout, run.by_failures, q.space, q.sphere.radius.has_value());
  }
  if (!run.margins.empty()) {
    out << "  tolerance margins (each uncertainty alone, every thruster alike; the sphere "
           "guaranteed up to the first value, proven):\n";
    for (const geom::Margin& m : run.margins) {
      out << "    " << geom::margin_parameter_name(m.parameter) << ", any " << m.failures
          << " failed: ";
      if (!m.not_applicable.empty()) {
        out << "not applicable (" << m.not_applicable << ")\n";
        continue;
      }
      if (!m.covered_as_drawn) {
        out << "none (" << IdList(layout, m.limiting_failed)
            << " does not cover the sphere as drawn)\n";
        continue;
      }
      if (!m.not_tolerated) {
        out << "tolerates at least " << MarginValue(m.parameter, m.tolerated)
            << " (the search cap)\n";
        continue;
      }
      out << "tolerates " << MarginValue(m.parameter, m.tolerated) << "; not certified at "
          << MarginValue(m.parameter, *m.not_tolerated)
          << (m.violation_proven ? " (a realisation there misses the sphere)" : "")
          << (m.limiting_failed.size() > q.failed.size()
                  ? " with " + IdList(layout, m.limiting_failed) + " failed"
                  : "")
          << "\n";
    }
  }
  if (run.monte_carlo) {
    const geom::MonteCarloResult& mc = *run.monte_carlo;
    std::vector<double> r = mc.inscribed_radius;
    std::sort(r.begin(), r.end());
    const long long n = static_cast<long long>(r.size());
    out << "  Monte Carlo (estimated): " << n << " realisations, seed " << q.seed
        << ", thrust error " << geom::thrust_error_distribution_name(q.distribution) << "\n";
    out << "    inscribed radius: min " << Fmt("%.6g", r.front()) << ", 5 % "
        << Fmt("%.6g", Quantile(r, 0.05)) << ", median " << Fmt("%.6g", Quantile(r, 0.5))
        << ", max " << Fmt("%.6g", r.back()) << " " << unit << "\n";
    out << "    worst sample #" << mc.worst_index << " "
        << (r.front() >= b.guaranteed_lower ? ">=" : "BELOW") << " the certified lower bound "
        << Fmt("%.6g", b.guaranteed_lower) << "\n";
    if (q.sphere.radius) {
      const auto [lo, hi] = geom::clopper_pearson(mc.covered, n);
      out << "    sphere covered in " << mc.covered << " of " << n
          << " (P = " << Fmt("%.4g", static_cast<double>(mc.covered) / n)
          << ", 95 % confidence interval [" << Fmt("%.4g", lo) << ", " << Fmt("%.4g", hi) << "])\n";
    }
  }
  return out.str();
}

std::string RobustHistogramPng(const RobustRun& run) {
  const geom::MonteCarloResult& mc = *run.monte_carlo;
  const std::vector<double>& r = mc.inscribed_radius;
  const double lower = run.bracket.guaranteed_lower, upper = run.bracket.witness_upper;
  double lo = std::min(*std::min_element(r.begin(), r.end()), lower);
  double hi = *std::max_element(r.begin(), r.end());
  if (!(hi > lo)) hi = lo + std::max(1e-12, 1e-6 * std::abs(lo));
  // A margin on both sides, so that a bound at the data's edge is not drawn on the frame.
  const double pad = 0.05 * (hi - lo);
  lo -= pad;
  hi += pad;
  const int bins = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(r.size()))), 5, 60);
  const double width = (hi - lo) / bins;
  std::vector<long long> count(bins, 0);
  for (double v : r) count[std::clamp(static_cast<int>((v - lo) / width), 0, bins - 1)]++;
  // The histogram as a step line: every bin drawn, empty ones on the axis.
  render::Series hist{"Monte Carlo realisations (exact radius each)", {}, {}, false};
  hist.x.push_back(lo);
  hist.y.push_back(0.0);
  long long peak = 1;
  for (int k = 0; k < bins; ++k) {
    peak = std::max(peak, count[k]);
    hist.x.push_back(lo + k * width);
    hist.y.push_back(static_cast<double>(count[k]));
    hist.x.push_back(lo + (k + 1) * width);
    hist.y.push_back(static_cast<double>(count[k]));
  }
  hist.x.push_back(hi);
  hist.y.push_back(0.0);
  const double top = 1.15 * static_cast<double>(peak);
  render::Series bound{
      "certified lower bound " + Fmt("%.5g", lower), {lower, lower}, {0.0, top}, true};
  render::Series witness{"witness (exact) " + Fmt("%.5g", upper), {upper, upper}, {0.0, top}, true};
  render::Panel panel{"realisations per bin", {hist, bound, witness}, std::make_pair(0.0, top), {}};
  if (run.request.sphere.radius) {
    const double s = *run.request.sphere.radius;
    if (s >= lo - (hi - lo) && s <= hi + (hi - lo)) {
      panel.series.push_back(
          render::Series{"required sphere " + Fmt("%.5g", s), {s, s}, {0.0, top}, true});
    }
  }
  render::LineFigure figure{
      "Inscribed radius over " + std::to_string(r.size()) + " realisations - " + run.layout.name,
      std::string("inscribed radius [") + Unit(run.request.space) + "]",
      {panel}};
  figure.height_px = 520;
  return render::line_plot_png(figure);
}

}  // namespace thrustspace::cli
