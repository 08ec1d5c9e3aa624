#pragma once

#include "render/scene3d.h"

// The OSMesa renderer is a plugin (libthrustspace_osmesa.so, built when OSMesa was found) loaded
// with dlopen on the first 3-D figure, so that commands without 3-D figures never load OSMesa and
// the LLVM it pulls in (issue 16: `info` starts in milliseconds). It lives beside the render
// library in the build tree and in the install tree. Its one entry point returns a new renderer,
// owned by the caller.
extern "C" thrustspace::render::Renderer3d* thrustspace_make_osmesa_renderer();

namespace thrustspace::render::internal {

inline constexpr const char* kOsMesaPluginFile = "libthrustspace_osmesa.so";
inline constexpr const char* kOsMesaPluginEntry = "thrustspace_make_osmesa_renderer";

}  // namespace thrustspace::render::internal
