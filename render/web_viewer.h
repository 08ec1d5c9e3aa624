#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "render/scene3d.h"

namespace thrustspace::render {

// The interactive 3-D viewer of report.html: the same Scene3d that the PNG is drawn from, turned,
// zoomed and toggled in the browser by three.js (Debian's libjs-three, copied beside the page).
// A page loads it with plain <script> tags, which work from a file:// URL where fetch() of a JSON
// file does not; the geometry is a JSON object inside a one-line script.

// The scene as JSON: {title, view: {azimuth_deg, elevation_deg}, axes: {show, names, unit},
// bounds: {min, max}, meshes: [{name, colour: [r,g,b,a], smooth, vertices: [x,y,z,...],
// triangles: [i,j,k,...], vertex_colours: [r,g,b,...] or absent}], lines: [{name, colour,
// width_px, points: [x,y,z,...]}], labels: [{position, text, colour}], legend: [{text, colour}]}.
// Numbers keep 7 significant digits: WebGL draws in single precision anyway.
nlohmann::json scene_json(const Scene3d& scene, const View3d& view);

// `thrustspace.scene("ID", {...});` - the file a viewer <div data-scene="ID"> draws.
std::string scene_script(const std::string& id, const Scene3d& scene, const View3d& view);

// viewer.js: builds every <div class="viewer" data-scene="ID" data-src="FILE"> of the page on
// load, or says in the div why it cannot (no WebGL, the scene's file missing); afterwards
// <body data-viewers="DRAWN/TOTAL" data-viewer-errors="..."> tells a headless check what happened,
// and each div has data-state ("drawn", "missing", "no-webgl", "error") and data-rect
// ("x,y,width,height" of its canvas in page pixels); data-page-height is the whole page's height.
const std::string& viewer_script();

// Debian's three.js files: three.min.js and examples/js/controls/OrbitControls.js under
// `three_js_folder()` (/usr/share/javascript/three, or as found when the build was configured).
// Returns false with `why` naming the missing file and the package.
bool read_three_js(std::string& three_min_js, std::string& orbit_controls_js, std::string& why);

}  // namespace thrustspace::render
