#pragma once

// Loading the reference layouts in tests that link the geometry library.
#include <string>

#include "geom/layout_json.h"
#include "tests/test_support.h"

namespace thrustspace::testing {

// layouts/<name>, loaded (throws geom::InputError as load_layout does).
inline geom::Layout LoadLayout(const std::string& name) {
  return geom::load_layout(LayoutPath(name));
}

}  // namespace thrustspace::testing
