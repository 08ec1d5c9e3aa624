#pragma once

#include <string>
#include <vector>

namespace thrustspace::geom {

// A backend that the toolkit loads only when it is used (dlopen), so that a command which never
// needs it never loads its dependencies: the OSMesa renderer (and the LLVM behind it), the NSGA-II
// optimiser (pagmo2, Boost, TBB). A plugin file lives beside the shared library that uses it, in
// the build tree and in the install tree alike.
//
// Looks for `file` beside the library (or executable) that contains `anchor`, then in the install
// tree's and the build tree's library folders (as configured); loads it once (never unloaded) and
// returns the address of its extern "C" symbol `entry`. Returns null with `error` saying what was
// looked for and why it failed.
void* plugin_entry(const std::string& file, const char* entry, const void* anchor,
                   std::string& error);

}  // namespace thrustspace::geom
