#pragma once

#include <memory>

#include "render/scene3d.h"

namespace thrustspace::render::internal {

// Defined in osmesa_renderer.cpp, built only when OSMesa was found.
std::unique_ptr<Renderer3d> make_osmesa_renderer();

}  // namespace thrustspace::render::internal
