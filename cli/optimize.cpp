#include "cli/optimize.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "alloc/sim/failure_sweep.h"
#include "cli/internal/mpi_runner.h"
#include "cli/json_util.h"
#include "cli/layout_options.h"
#include "cli/output_folder.h"
#include "cli/progress.h"
#include "cli/shard_file.h"
#include "cli/shared_options.h"
#include "geom/attainable_set.h"
#include "geom/audit.h"
#include "geom/input_error.h"
#include "geom/layout_json.h"
#include "reliability/layout_optimizer.h"
#include "reliability/layout_reliability.h"
#include "render/plot.h"

namespace thrustspace::cli {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

struct OptimizeOptions {
  reliability::OptimizerOptions optimizer;
  std::optional<std::string> reference;
  std::optional<int> closed_loop;  // --closed-loop K: fly every subset of at most K failures
  std::string out;
  bool json = false;
  bool mpi = false;  // the population's evaluations over the MPI ranks
};

constexpr const char* kDefaultReference = "layouts/ghobadi2020-config3.json";

// A layout as a thrustspace-layout/1 file (geometric form, every thruster at the layout's thrust).
json LayoutFile(const geom::Layout& layout, const std::string& name, const std::string& description,
                double isp_s) {
  json thrusters = json::array();
  for (const geom::Thruster& t : layout.thrusters) {
    thrusters.push_back(
        {{"id", t.id}, {"position_m", Vector(*t.r_TB_B_m)}, {"direction", Vector(*t.u_T_B)}});
  }
  json mission = json::object();
  if (layout.mission.duration_s) mission["duration_s"] = *layout.mission.duration_s;
  if (layout.mission.required_torque_Nm)
    mission["required_torque_Nm"] = *layout.mission.required_torque_Nm;
  if (layout.mission.required_force_N)
    mission["required_force_N"] = *layout.mission.required_force_N;
  if (layout.mission.redundancy_level)
    mission["redundancy_level"] = *layout.mission.redundancy_level;
  return {{"format", "thrustspace-layout/1"},
          {"name", name},
          {"description", description},
          {"center_of_mass_m", {0.0, 0.0, 0.0}},
          {"defaults",
           {{"max_thrust_N", layout.thrusters.front().max_thrust_N},
            {"min_thrust_N", 0.0},
            {"isp_s", isp_s},
            {"failure_rate_per_s", *layout.thrusters.front().failure_rate_per_s}}},
          {"mission", mission},
          {"thrusters", thrusters}};
}

double AmsVolume(const geom::Layout& layout) {
  geom::AttainableSetOptions options;
  options.vertices = false;
  return geom::attainable_set(layout, options).volume;
}

struct Reference {
  std::string name, path;
  uint64_t active_states = 0;
  std::vector<uint64_t> active_by_failures;
  double reliability = 0.0;
  std::optional<double> required_thrust_N;
  double ams_volume = 0.0;
  double max_thrust_N = 0.0;
  geom::Spacecraft spacecraft;  // the vehicle the closed-loop constraint flies
};

std::optional<Reference> LoadReference(const OptimizeOptions& o) {
  const std::string path = o.reference.value_or(kDefaultReference);
  if (!o.reference && !fs::exists(path)) {
    std::cerr << "warning: no " << path << " here: the summary has no reference column\n";
    return std::nullopt;
  }
  const geom::Layout layout = geom::load_layout(path);
  Reference r;
  r.name = layout.name;
  r.path = path;
  geom::AuditOptions audit_options;
  audit_options.sphere_radius = o.optimizer.sphere_radius_Nm;
  audit_options.tolerate = o.optimizer.redundancy;
  const geom::AuditSummary s = geom::audit(geom::unit_thrust_layout(layout), audit_options);
  r.active_by_failures = s.active_states_by_failures;
  for (uint64_t a : s.active_states_by_failures) r.active_states += a;
  r.reliability = reliability::reliability_from_active_states(
      s.active_states_by_failures, layout.size(),
      std::exp(-o.optimizer.failure_rate_per_s * o.optimizer.duration_s));
  r.required_thrust_N = s.required_thrust_N;
  r.ams_volume = AmsVolume(layout);
  r.max_thrust_N = layout.thrusters.front().max_thrust_N;
  r.spacecraft = layout.spacecraft;
  return r;
}

std::string Number(double v, int digits = 6) { return geom::format_number(v, digits); }

std::string Counts(const std::vector<uint64_t>& counts) {
  std::string out;
  for (std::size_t k = 0; k < counts.size(); ++k) {
    if (k > 0 && counts[k] == 0) break;
    out += (k ? ", " : "") + std::to_string(counts[k]);
  }
  return out;
}

// optimize --mpi: pagmo2's batch fitness evaluation (bfe) over the ranks. Every rank runs the same
// seeded search in lockstep; at each batch the individuals are handed out as ranks finish
// (cli/internal/mpi_runner.h), rank 0 gathers the fitnesses and broadcasts them all, so that every
// rank takes the same next step. Rank 0 alone writes. The polish after NSGA-II runs on every rank
// alike (its result is the same; only the population's evaluations are spread).
reliability::OptimizerOptions::BatchEvaluator MpiBatchEvaluator(internal::MpiRunner& mpi) {
  return [&mpi](const std::vector<std::vector<double>>& xs,
                const std::function<std::vector<double>(const std::vector<double>&)>& fitness) {
    std::vector<std::string> parts(xs.size());
    const auto compute = [&](uint64_t k) -> std::string {
      try {
        return json(fitness(xs[k])).dump();
      } catch (const std::exception& error) {
        std::cerr << "error: optimize --mpi, rank " << mpi.Rank() << ": " << error.what() << "\n";
        mpi.Abort(4);
      }
      return {};  // not reached
    };
    const auto consume = [&](uint64_t k, std::string&& bytes) { parts[k] = std::move(bytes); };
    mpi.Run(xs.size(), compute, consume);
    std::string all;
    if (mpi.Rank() == 0) {
      json list = json::array();
      for (const std::string& part : parts) list.push_back(json::parse(part));
      all = list.dump();
    }
    mpi.Broadcast(all);
    return json::parse(all).get<std::vector<std::vector<double>>>();
  };
}

int RunOptimize(const OptimizeOptions& o) {
  internal::MpiRunner* mpi = o.mpi ? &LoadMpiRunner("optimize --mpi") : nullptr;
  const bool lead = mpi == nullptr || mpi->Rank() == 0;
  std::unique_ptr<OutputFolder> lead_folder;
  if (lead) lead_folder = std::make_unique<OutputFolder>(o.out, "--out");
  reliability::check_optimizer_options(o.optimizer);  // before the reference uses them
  // The reference is rank 0's (it writes the outputs; the other ranks only evaluate).
  const std::optional<Reference> reference = lead ? LoadReference(o) : std::nullopt;
  if (lead && o.closed_loop && (!reference || !reference->spacecraft.inertia_kgm2)) {
    // Before the search: the constraint needs a vehicle to fly.
    throw geom::InputError("--closed-loop", "",
                           "a --reference layout with spacecraft.inertia_kgm2 (the vehicle the "
                           "front's layouts fly)",
                           reference ? "no inertia in " + reference->path : "no reference");
  }
  reliability::OptimizerOptions options = o.optimizer;
  Progress progress("optimize", "generations");
  options.on_generation = [&](int g, int total, double best) {
    if (lead) progress.Update(static_cast<uint64_t>(g), static_cast<uint64_t>(total));
    (void)best;
  };
  if (mpi) options.batch_evaluator = MpiBatchEvaluator(*mpi);
  const reliability::OptimizerResult result = reliability::optimize_layout(options);
  progress.Finish();
  if (!lead) return 0;
  OutputFolder& folder = *lead_folder;

  // --closed-loop K (issue 22 item 6): each front member flies paper 1's manoeuvre under every
  // failure subset of at most K (simulate --fail-all K) on the reference's vehicle; a member with
  // a subset that does not fly leaves the front.
  std::vector<bool> kept(result.front.size(), true);
  std::vector<json> closed_loop(result.front.size(), nullptr);
  json rejected = json::array();
  if (o.closed_loop) {
    for (std::size_t k = 0; k < result.front.size(); ++k) {
      geom::Layout flying = result.front[k].layout;
      flying.spacecraft = reference->spacecraft;
      flying.spacecraft.mesh.reset();
      flying.mission.duration_s = o.optimizer.duration_s;
      flying.mission.required_torque_Nm = o.optimizer.sphere_radius_Nm;
      for (geom::Thruster& t : flying.thrusters) {
        if (!t.isp_s) t.isp_s = 72.0;
      }
      alloc::sim::FailureSweepOptions sweep_options;
      sweep_options.max_failures = *o.closed_loop;
      sweep_options.sphere_radius = o.optimizer.sphere_radius_Nm;
      sweep_options.threads = o.optimizer.threads;
      const alloc::sim::FailureSweep sweep = alloc::sim::fly_every_failure(
          flying, alloc::sim::Scenario{}, sweep_options, "--closed-loop");
      json failing = json::array();
      for (const alloc::sim::FailureRun& run : sweep.runs) {
        if (!run.passed) failing.push_back(Ids(flying, run.failed));
      }
      closed_loop[k] = {{"max_failures", *o.closed_loop},
                        {"runs", sweep.runs.size()},
                        {"passed", sweep.passed},
                        {"failing_subsets", failing}};
      if (sweep.passed != static_cast<int>(sweep.runs.size())) {
        kept[k] = false;
        rejected.push_back({{"required_thrust_N", result.front[k].required_thrust_N},
                            {"reliability", result.front[k].reliability},
                            {"variables", result.front[k].variables},
                            {"closed_loop", closed_loop[k]}});
      }
    }
  }

  json front = json::array();
  render::Series cloud{"feasible layouts of the final population", {}, {}, false, true};
  double least_thrust = HUGE_VAL;
  for (const auto& f : result.front) least_thrust = std::min(least_thrust, f.required_thrust_N);
  for (const auto& [reliability, thrust] : result.feasible_points) {
    if (thrust > 10.0 * least_thrust) continue;  // keep the plot readable around the front
    cloud.x.push_back(thrust);
    cloud.y.push_back(1.0 - reliability);
  }
  render::Series front_series{"Pareto front (NSGA-II)", {}, {}, false, true};
  std::vector<double> volumes;
  std::vector<std::size_t> members;  // the front members kept, in order
  for (std::size_t k = 0; k < result.front.size(); ++k) {
    if (!kept[k]) continue;
    members.push_back(k);
    const reliability::OptimizedLayout& f = result.front[k];
    char file[32];
    std::snprintf(file, sizeof file, "front-%02zu.json", members.size());
    const double volume = AmsVolume(f.layout);
    volumes.push_back(volume);
    const std::string description =
        "thrustspace optimize: NSGA-II front member " + std::to_string(k + 1) + " of " +
        std::to_string(result.front.size()) + " (seed " + std::to_string(o.optimizer.seed) +
        "); cylinder radius " + Number(o.optimizer.radius_m) + " m, z arm +-" +
        Number(o.optimizer.z_arm_m) + " m; max thrust = the exact required thrust for the " +
        Number(o.optimizer.sphere_radius_Nm) + " N·m sphere after any " +
        std::to_string(o.optimizer.redundancy) + " failures.";
    folder.Add(file, LayoutFile(f.layout, std::string("optimized-") + std::to_string(k + 1),
                                description, 72.0)
                             .dump(2) +
                         "\n");
    front.push_back({{"file", file},
                     {"redundancy_level", f.redundancy_level},
                     {"active_states", f.active_states},
                     {"active_states_by_failures", f.active_states_by_failures},
                     {"reliability", f.reliability},
                     {"required_thrust_N", f.required_thrust_N},
                     {"ams_volume", volume},
                     {"closed_loop", closed_loop[k]},
                     {"variables", f.variables}});
    front_series.x.push_back(f.required_thrust_N);
    front_series.y.push_back(1.0 - f.reliability);
  }
  json out = {{"thrusters", o.optimizer.thrusters},
              {"redundancy", o.optimizer.redundancy},
              {"sphere_radius_Nm", o.optimizer.sphere_radius_Nm},
              {"radius_m", o.optimizer.radius_m},
              {"z_arm_m", o.optimizer.z_arm_m},
              {"population", o.optimizer.population},
              {"generations", o.optimizer.generations},
              {"seed", o.optimizer.seed},
              {"evaluations", result.evaluations},
              {"polish_evaluations", result.polish_evaluations},
              {"feasible_in_final_population", result.feasible_in_final_population},
              {"closed_loop_max_failures", Optional(o.closed_loop)},
              {"rejected_by_closed_loop", rejected},
              {"front", front}};
  render::LineFigure plot{
      "Pareto front - " + std::to_string(o.optimizer.thrusters) + " thrusters, redundancy >= " +
          std::to_string(o.optimizer.redundancy) + ", seed " + std::to_string(o.optimizer.seed),
      "required thrust for the sphere after K failures [N]",
      {render::Panel{"layout unreliability 1 - R", {cloud, front_series}, std::nullopt, {}}}};
  plot.height_px = 560;
  if (reference) {
    out["reference"] = {{"name", reference->name},
                        {"file", reference->path},
                        {"active_states", reference->active_states},
                        {"active_states_by_failures", reference->active_by_failures},
                        {"reliability", reference->reliability},
                        {"required_thrust_N", Optional(reference->required_thrust_N)},
                        {"ams_volume", reference->ams_volume}};
    if (reference->required_thrust_N) {
      plot.panels[0].series.push_back(render::Series{reference->name,
                                                     {*reference->required_thrust_N},
                                                     {1.0 - reference->reliability},
                                                     false,
                                                     true});
    }
  }
  if (front_series.x.empty()) {
    // No layout met the redundancy: said across the plot, with no point that would read as a
    // perfect design at (0, 0); the reference, if any, stays.
    std::erase_if(plot.panels[0].series, [](const render::Series& s) { return s.x.empty(); });
    plot.panels[0].note = "no feasible layout: none of the " + std::to_string(result.evaluations) +
                          " evaluated meets the redundancy";
  }
  folder.Add("front.png", render::line_plot_png(plot));
  folder.Add("front.json", out.dump(2) + "\n");

  std::ostringstream md;
  md << "# Layout optimisation: " << o.optimizer.thrusters
     << " thrusters, redundancy >= " << o.optimizer.redundancy << "\n\n"
     << "NSGA-II (pagmo2), population " << o.optimizer.population << ", " << o.optimizer.generations
     << " generations, seed " << o.optimizer.seed << ": " << result.evaluations
     << " evaluations, then " << result.polish_evaluations
     << " to lower the most reliable layout's required thrust. Thrusters on a cylinder of radius "
     << Number(o.optimizer.radius_m) << " m at z = +-" << Number(o.optimizer.z_arm_m)
     << " m. Required thrust: the exact common max "
     << "thrust covering the " << Number(o.optimizer.sphere_radius_Nm) << " N·m sphere after any "
     << o.optimizer.redundancy << " failures. Reliability over " << Number(o.optimizer.duration_s)
     << " s at " << Number(o.optimizer.failure_rate_per_s) << " failures/s per thruster.\n\n"
     << "| layout | redundancy | active states (by failures) | all | reliability | required thrust "
        "[N] | AMS volume at that thrust [(N·m)³] |\n"
     << "|---|---|---|---|---|---|---|\n";
  if (members.empty() && result.front.empty()) {
    md << "| (no feasible layout: none of the " << result.evaluations
       << " evaluated meets the redundancy) | | | | | | |\n";
  } else if (members.empty()) {
    md << "| (every front layout has a failure subset that does not fly: --closed-loop) | | | | | "
          "| |\n";
  }
  for (std::size_t m = 0; m < members.size() && m < 5; ++m) {
    const std::size_t k = members[m];
    const auto& f = result.front[k];
    md << "| front-" << (m < 9 ? "0" : "") << m + 1 << " | " << f.redundancy_level << " | "
       << Counts(f.active_states_by_failures) << " | " << f.active_states << " | "
       << Number(f.reliability, 7) << " | " << Number(f.required_thrust_N, 4) << " | "
       << Number(volumes[m], 4) << " |\n";
  }
  if (o.closed_loop) {
    md << "\nClosed-loop constraint: every member flies paper 1's manoeuvre (simulate --fail-all "
       << *o.closed_loop << ") on the reference's vehicle; " << rejected.size()
       << " member(s) left the front for a subset that does not fly.\n";
  }
  if (reference) {
    md << "| " << reference->name << " (reference, at its " << Number(reference->max_thrust_N)
       << " N) | - | " << Counts(reference->active_by_failures) << " | " << reference->active_states
       << " | " << Number(reference->reliability, 7) << " | "
       << (reference->required_thrust_N ? Number(*reference->required_thrust_N, 4) : "-") << " | "
       << Number(reference->ams_volume, 4) << " |\n";
  }
  folder.Add("summary.md", md.str());
  folder.Commit();

  if (o.json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::printf(
      "optimize: %zu layouts on the front (%llu evaluations); wrote %s/{front.json, "
      "front.png, summary.md%s}\n",
      members.size(), result.evaluations, o.out.c_str(),
      members.empty() ? ""
      : members.size() == 1
          ? ", front-01.json"
          : (", front-01.json .. front-" + std::string(members.size() < 10 ? "0" : "") +
             std::to_string(members.size()) + ".json")
                .c_str());
  std::cout << md.str().substr(md.str().find("| layout"));
  return 0;
}

}  // namespace

void AddOptimizeCommand(CLI::App& app) {
  auto o = std::make_shared<OptimizeOptions>();
  CLI::App* command = app.add_subcommand(
      "optimize",
      "search thruster layouts (paper 1's GA, NSGA-II from pagmo2) for reliability and "
      "required thrust under a hard redundancy constraint");
  auto& p = o->optimizer;
  command->add_option("--thrusters", p.thrusters, "number of thrusters N")->required();
  command->add_option("--redundancy", p.redundancy,
                      "required exact redundancy level K (default 2)");
  command->add_option("--sphere", p.sphere_radius_Nm, "required torque sphere [N·m] (default 0.1)");
  command->add_option("--radius", p.radius_m, "cylinder radius [m] (default 0.3, paper 1 Table 2)");
  command->add_option("--z-arm", p.z_arm_m, "axial position +-z [m] (default 0.3)");
  command->add_option("--population", p.population, "population (default 500; a multiple of 4)");
  command->add_option("--generations", p.generations, "generations (default 25)");
  command->add_option("--seed", p.seed, "random seed (default 1): same seed, same front");
  AddThreadsOption(command, p.threads, "the layout evaluations");
  command->add_option("--polish", p.polish_evaluations,
                      "evaluations of the thrust polish after NSGA-II (default 4000; 0: none)");
  command->add_option("--failure-rate", p.failure_rate_per_s, "per thruster [1/s] (default 1e-4)");
  command->add_option("--duration", p.duration_s, "mission duration [s] (default 400)");
  command
      ->add_option("--closed-loop", o->closed_loop,
                   "keep on the front only layouts that fly paper 1's manoeuvre under every "
                   "failure subset of at most K (simulate --fail-all K, on the reference's "
                   "spacecraft)")
      ->check(CLI::Range(0, 3));
  command->add_option("--reference", o->reference,
                      std::string("layout to compare with (default ") + kDefaultReference + ")");
  command->add_option("--out", o->out, "output folder (created; its parent must exist)")
      ->required();
  AddJsonFlag(command, o->json, "front.json");
  command->add_flag("--mpi", o->mpi,
                    "under mpirun: the population's evaluations (pagmo2's batch evaluator) over "
                    "the ranks; rank 0 writes --out");
  command->callback([o] { RunOptimize(*o); });
}

}  // namespace thrustspace::cli
