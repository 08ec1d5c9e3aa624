#pragma once

#include <string>

#include "geom/input_error.h"

namespace thrustspace::cli {

// Libraries name their own options in errors (`AuditOptions::max_failures`,
// `make_allocator(name)`; geom/input_error.h). This is the one table from those names to the
// flags that set them: the error is reworded for the command line, every occurrence of a mapped
// name in its source, field, expectation and finding replaced by its flag. Errors about files
// (a layout, a scenario) pass unchanged.
geom::InputError AsCommandLineError(const geom::InputError& error);
// The same rewording for any text a library gives (a load warning).
std::string AsCommandLineText(std::string text);

}  // namespace thrustspace::cli
