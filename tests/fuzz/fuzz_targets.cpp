#include "tests/fuzz/fuzz_targets.h"

#include <unistd.h>

#include <fstream>
#include <stdexcept>

#include "geom/attainable_set.h"
#include "geom/audit.h"
#include "geom/effectiveness.h"
#include "geom/input_error.h"
#include "geom/layout_json.h"
#include "geom/redundancy.h"
#include "geom/scene.h"

namespace thrustspace::fuzz {
namespace {

// What a user would run next on an accepted layout, kept small enough for fuzzing speed.
void Exercise(const geom::Layout& layout) {
  for (const geom::Space space : {geom::Space::kTorque, geom::Space::kForce}) {
    if (!geom::has_space(layout, space)) continue;
    const Eigen::MatrixXd b = geom::effectiveness_matrix(layout, space);
    if (!b.allFinite()) throw std::logic_error("accepted layout gives a non-finite matrix");
    if (layout.size() > 12) continue;
    try {
      geom::AttainableSetOptions options;
      options.space = space;
      const geom::AttainableSet set = geom::attainable_set(layout, options);
      if (!std::isfinite(set.volume) || set.volume < 0.0) {
        throw std::logic_error("attainable set volume is not a finite number >= 0");
      }
      geom::redundancy(layout, space);
      if (layout.size() <= 8) {
        geom::AuditOptions audit_options;
        audit_options.space = space;
        audit_options.threads = 1;
        geom::audit(layout, audit_options);
      }
    } catch (const geom::InputError&) {
      // A layout the exact engine refuses (two-sided bounds for the audit, too many classes):
      // a clear error is the contract.
    }
  }
}

}  // namespace

void layout_json_input(const uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  geom::Layout layout;
  try {
    layout = geom::layout_from_json_text(text, "<fuzz>", "", {});
  } catch (const geom::InputError&) {
    return;
  }
  Exercise(layout);
}

void scene_input(const uint8_t* data, std::size_t size, const std::string& scratch_dir) {
  const bool binary = size >= 4 && std::string(reinterpret_cast<const char*>(data), 4) == "glTF";
  const std::string path =
      scratch_dir + "/fuzz-" + std::to_string(::getpid()) + (binary ? ".glb" : ".gltf");
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  geom::Layout layout;
  try {
    layout = geom::layout_from_scene(path, {});
  } catch (const geom::InputError&) {
    std::remove(path.c_str());
    return;
  }
  std::remove(path.c_str());
  Exercise(layout);
}

}  // namespace thrustspace::fuzz
