// Off-screen figure time: a 1024 x 1024 attainable-set figure (paper 1 Fig. 9 kind: failed set
// shaded, nominal wireframe, required sphere of 10,242 vertices), rendered with OSMesa at 2x
// supersampling, text overlaid with cairo, PNG-encoded.
//   build/tests/bench/render_bench
// Figures and the machine are in BENCHMARKS.md.
#include <benchmark/benchmark.h>

#include "geom/attainable_set.h"
#include "geom/layout_json.h"
#include "render/figures.h"
#include "render/plot.h"

namespace thrustspace::render {
namespace {

void BM_AmsFigure(benchmark::State& state) {
  const std::unique_ptr<Renderer3d> renderer = make_renderer3d();
  if (!renderer) {
    state.SkipWithError(renderer3d_unavailable_reason().c_str());
    return;
  }
  const geom::Layout layout =
      geom::load_layout(std::string(THRUSTSPACE_LAYOUTS_DIR) + "/ghobadi2020-config1.json");
  geom::AttainableSetOptions options;
  options.sphere_radius = 0.1;
  const geom::AttainableSet nominal = geom::attainable_set(layout, options);
  options.failed = {0, 7};
  const geom::AttainableSet failed = geom::attainable_set(layout, options);
  AmsFigure figure;
  figure.title = "benchmark";
  figure.ams = &failed;
  figure.nominal = &nominal;
  figure.sphere_radius = 0.1;
  const int size = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const Scene3d scene = ams_scene(figure);
    benchmark::DoNotOptimize(renderer->png(scene, View3d{}, size, size).size());
  }
}
BENCHMARK(BM_AmsFigure)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond);

void BM_LinePlot40000Points(benchmark::State& state) {
  Series s{"x", {}, {}, false};
  for (int i = 0; i < 40000; ++i) {
    s.x.push_back(i * 0.01);
    s.y.push_back(std::sin(i * 0.001) + 0.01 * std::sin(i * 0.7));
  }
  const LineFigure figure{"t",
                          "time [s]",
                          {Panel{"a", {s}, std::nullopt, {}}, Panel{"b", {s}, std::nullopt, {}},
                           Panel{"c", {s}, std::nullopt, {}}}};
  for (auto _ : state) benchmark::DoNotOptimize(line_plot_png(figure).size());
}
BENCHMARK(BM_LinePlot40000Points)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace thrustspace::render

BENCHMARK_MAIN();
