#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "geom/effectiveness.h"
#include "geom/failure_events.h"
#include "geom/layout.h"
#include "geom/pure_set.h"
#include "render/scene3d.h"

namespace thrustspace::cli {

// The build's 3-D renderer; throws std::runtime_error with the reason when there is none.
const render::Renderer3d& Renderer();

// "WxH" within 16..8192; throws geom::InputError naming `flag`.
std::pair<int, int> ParseSize(const std::string& text, const std::string& flag);
// A view name (render::view_named); throws geom::InputError naming `flag`.
render::View3d ParseView(const std::string& text, const std::string& flag);

// A 3-D figure before it is drawn: the scene (for the PNG and for the report's interactive viewer)
// and the exact set it shades, as a surface for --export (empty when the set is flat below 2-D).
struct Figure3d {
  render::Scene3d scene;
  geom::BodyMesh exact;
  std::string exact_name;
};

struct AmsFigureOptions {
  geom::Space space = geom::Space::kTorque;
  std::vector<int> failed;
  // Failure events besides `failed` (geom/failure_events.h): stuck-on jets shift the set, degraded
  // ones shrink it; the title names them. An allocator is given the demand minus the stuck share.
  std::vector<geom::FailureEvent> events;
  std::optional<std::string> allocator;  // draw this allocator's set inside the AMS
  std::optional<double>
      sphere_radius;  // resolved by the caller (cli/shared_options.h); empty: none
  render::View3d view;
  int width_px = 1024, height_px = 1024;
};

// Paper 1 Figs. 4-9: the AMS (of the layout minus `failed`; with failures the nominal set as a
// wireframe), the allocator's set and the required sphere, as PNG bytes.
Figure3d AmsFigure(const geom::Layout& layout, const AmsFigureOptions& options);
std::string AmsFigurePng(const geom::Layout& layout, const AmsFigureOptions& options);

// The pure-torque or pure-force set (geom/pure_set.h) of the layout minus `failed`, drawn
// exactly, with the nominal pure set as a wireframe after failures (without failures: every
// torque or force the layout reaches, at any force or torque), and the required sphere.
struct PureFigureOptions {
  geom::PureKind kind = geom::PureKind::kTorque;
  std::vector<int> failed;
  std::vector<int> stuck_on;  // held at max_thrust_N (geom::PureSetOptions::stuck_on)
  std::optional<double> sphere_radius;
  render::View3d view;
  int width_px = 1024, height_px = 1024;
};
Figure3d PureFigure(const geom::Layout& layout, const PureFigureOptions& options);
std::string PureFigurePng(const geom::Layout& layout, const PureFigureOptions& options);

// The coupling figure (render/figures.h coupling_scene) for a demand of `magnitude` in every
// direction of an icosphere (subdivision 3: 642 directions; 2: 162); `summary` gets what a reader
// needs beside it (the largest finite cost, how many directions need none, how many cannot be
// reached).
struct CouplingSummary {
  int directions = 0;
  int free = 0;         // cost 0: the pure set reaches it
  int unreachable = 0;  // no command produces the demand
  int boundary = 0;     // on the reachable boundary, not computed
  double largest = 0.0;
};
// `stuck_on`: jets held at max_thrust_N (geom::least_parasitic).
render::Scene3d CouplingScene(const geom::Layout& layout, geom::PureKind kind,
                              const std::vector<int>& failed, const std::vector<int>& stuck_on,
                              double magnitude, CouplingSummary& summary, int subdivisions = 3);
std::string CouplingFigurePng(const geom::Layout& layout, geom::PureKind kind,
                              const std::vector<int>& failed, const std::vector<int>& stuck_on,
                              double magnitude, const render::View3d& view, int width_px,
                              int height_px, CouplingSummary& summary, int subdivisions = 3);

// Paper 1 Figs. 1-3: the body with the thruster arrows and ids.
render::Scene3d LayoutScene(const geom::Layout& layout);
std::string LayoutFigurePng(const geom::Layout& layout, const render::View3d& view, int width_px,
                            int height_px);

}  // namespace thrustspace::cli
