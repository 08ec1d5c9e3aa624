#pragma once

#include <string>

namespace thrustspace::cli {

// "thrustspace 0.1.0 (commit 0b15eda..., built from a modified tree)": the project version and the
// git commit the binary was built from, written at build time by cli/version.cmake.
std::string VersionLine();

}  // namespace thrustspace::cli
