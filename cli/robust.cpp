#include "cli/robust.h"

#include <iostream>
#include <memory>

#include "cli/atomic_file.h"
#include "cli/layout_options.h"
#include "cli/present/robust.h"
#include "cli/shared_options.h"
#include "geom/input_error.h"

namespace thrustspace::cli {
namespace {

struct RobustOptions {
  LayoutOptions layout;
  std::string fail;
  std::string space = "torque";
  std::optional<double> sphere;
  int max_failures = 0;
  long long samples = 1000;
  uint64_t seed = 1;
  std::string distribution = "uniform";
  double gap = 0.01;
  bool no_margins = false;
  std::string jsonl;
  int threads = 0;
  bool json = false;
  bool strict = false;
};

int Run(const RobustOptions& o) {
  const geom::Layout loaded = o.layout.Load();
  const SelectedFailures selected = SelectFailures(loaded, o.fail);
  if (!selected.stuck_on.empty()) {
    throw geom::InputError("--fail", "",
                           "thrusters off or degraded (the guarantee is over the realisations of "
                           "the jets still commanded; ams --fail gives a stuck jet's shifted set)",
                           "a thruster stuck on");
  }
  RobustRequest request;
  request.space = geom::parse_space(o.space, "--space");
  request.failed = selected.failed;
  request.sphere = ResolveSphere(o.sphere, selected.layout, request.space);
  request.max_failures = o.max_failures;
  request.samples = o.samples;
  request.seed = o.seed;
  request.distribution =
      geom::parse_thrust_error_distribution(o.distribution, "--thrust-distribution");
  request.relative_gap = o.gap;
  request.margins = !o.no_margins;
  request.threads = o.threads;
  // Output files are opened before the work so that a bad path fails fast; committed at the end.
  if (!o.jsonl.empty() && o.max_failures == 0) {
    throw geom::InputError("--jsonl", "", "--max-failures K >= 1 beside it (one record per subset)",
                           "no --max-failures");
  }
  std::unique_ptr<AtomicFile> jsonl;
  if (!o.jsonl.empty()) jsonl = std::make_unique<AtomicFile>(o.jsonl);
  const RobustRun run = RunRobust(selected.layout, request);
  if (jsonl) {
    for (const geom::RobustSubset& s : run.subsets) {
      jsonl->stream() << RobustSubsetJson(run.layout, s).dump() << "\n";
    }
    jsonl->Commit();
  }
  if (o.json) {
    std::cout << RobustJson(run).dump(2) << "\n";
  } else {
    std::cout << RobustText(run);
  }
  const bool guaranteed =
      run.bracket.verdict && *run.bracket.verdict == geom::RobustVerdict::kGuaranteed;
  return o.strict && run.bracket.verdict && !guaranteed ? 1 : 0;
}

}  // namespace

void AddRobustCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<RobustOptions>();
  CLI::App* command = app.add_subcommand(
      "robust",
      "what the layout guarantees under its uncertainty (layout key `uncertainty`): a certified "
      "bracket on the largest sphere inside every realisation's attainable set, tolerance margins, "
      "Monte Carlo dispersions");
  o->layout.AddTo(*command);
  AddFailOption(command, o->fail);
  AddSpaceOption(command, o->space, true);
  AddSphereOption(command, o->sphere);
  command
      ->add_option("--max-failures", o->max_failures,
                   "also bracket every failure subset of at most K thrusters, and give the "
                   "margins after any K (default 0)")
      ->check(CLI::Range(0, 8));
  command
      ->add_option("--samples", o->samples,
                   "Monte Carlo realisations, each's exact attainable set (default 1000; 0: none)")
      ->check(CLI::Range(0LL, 100000000LL));
  command->add_option("--seed", o->seed, "Monte Carlo seed (default 1)");
  command
      ->add_option("--thrust-distribution", o->distribution,
                   "Monte Carlo thrust error: uniform (default) or gaussian (sigma a third of the "
                   "bound, cut at the bound)")
      ->check(CLI::IsMember({"uniform", "gaussian"}));
  command
      ->add_option("--gap", o->gap,
                   "refine the bracket until its gap is at most this share of the radius "
                   "(default 0.01)")
      ->check(CLI::Range(1e-6, 1.0));
  command->add_flag("--no-margins", o->no_margins, "skip the tolerance margins");
  command->add_option("--jsonl", o->jsonl,
                      "write one JSON object per failure subset (with --max-failures)");
  AddThreadsOption(command, o->threads, "the subsets, margins and Monte Carlo");
  AddJsonFlag(command, o->json);
  AddStrictFlag(command, o->strict, "the required sphere is not guaranteed");
  command->callback([o, &exit_code] { exit_code = Run(*o); });
}

}  // namespace thrustspace::cli
