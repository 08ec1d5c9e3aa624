#pragma once

#include <exception>

#include "reliability/layout_optimizer.h"

// The NSGA-II optimiser is a plugin (libthrustspace_nsga2.so, geom/plugin.h): optimize_layout
// loads it on first use, so that no other command loads pagmo2, Boost.Serialization and TBB (whose
// start-up alone took a quarter of `thrustspace info`). Its one entry point runs the search; an
// exception comes back through `failure`.
extern "C" void thrustspace_nsga2_optimize(
    const thrustspace::reliability::OptimizerOptions& options,
    thrustspace::reliability::OptimizerResult& result, std::exception_ptr& failure);

namespace thrustspace::reliability::internal {

using Nsga2Entry = void (*)(const OptimizerOptions&, OptimizerResult&, std::exception_ptr&);
inline constexpr const char* kNsga2PluginFile = "libthrustspace_nsga2.so";
inline constexpr const char* kNsga2PluginEntry = "thrustspace_nsga2_optimize";

}  // namespace thrustspace::reliability::internal
