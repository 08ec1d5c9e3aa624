// Loads a layout and prints its exact attainable torque set's volume, through the installed
// package.
#include <cstdio>
#include <exception>

#include "geom/attainable_set.h"
#include "geom/input_error.h"
#include "geom/layout_json.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer LAYOUT\n");
    return 2;
  }
  try {
    const thrustspace::geom::Layout layout = thrustspace::geom::load_layout(argv[1]);
    const thrustspace::geom::AttainableSet set = thrustspace::geom::attainable_set(layout, {});
    std::printf("%s: %d thrusters, AMS volume %.10g\n", layout.name.c_str(), layout.size(),
                set.volume);
  } catch (const thrustspace::geom::InputError& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
    return 3;
  }
  return 0;
}
