#include "tests/fuzz/fuzz_targets.h"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <stdexcept>

#include "alloc/sim/scenario.h"
#include "alloc/sim/six_dof_scenario.h"
#include "geom/attainable_set.h"
#include "geom/audit.h"
#include "geom/effectiveness.h"
#include "geom/failure_events.h"
#include "geom/formats.h"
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

void scenario_input(const uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const alloc::sim::Scenario scenario = alloc::sim::scenario_from_json_text(text, "<fuzz>");
    alloc::sim::check_scenario(scenario, "<fuzz>");
  } catch (const geom::InputError&) {
  }
  try {
    const alloc::sim::SixDofScenario scenario =
        alloc::sim::six_dof_scenario_from_json_text(text, "<fuzz>");
    alloc::sim::check_six_dof_scenario(scenario, "<fuzz>");
  } catch (const geom::InputError&) {
  }
}

void fail_expression_input(const uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  static const std::vector<geom::Layout> layouts = [] {
    std::vector<geom::Layout> out(2);
    const char* ids[] = {"1", "2", "3", "4", "5", "6", "7", "8"};
    const char* odd[] = {"a-b", "A.1", "x_y", "c+d", "#7", "10", "01", "Z"};
    for (int k = 0; k < 8; ++k) {
      for (int l = 0; l < 2; ++l) {
        geom::Thruster t;
        t.id = l == 0 ? ids[k] : odd[k];
        t.torque_arm_m = Eigen::Vector3d(k % 3 == 0, k % 3 == 1, k % 3 == 2) * (k < 4 ? 1.0 : -1.0);
        t.max_thrust_N = 1.0;
        if (k % 2 == 0) t.degraded_fraction = 0.5;
        out[l].thrusters.push_back(t);
      }
    }
    // Failure groups, one isolating, for the event names ("group:M2").
    for (geom::Layout& layout : out) {
      layout.failure_groups.push_back({"M1", "manifold", {0, 1, 2}, std::nullopt, true, ""});
      layout.failure_groups.push_back({"M2", "pod", {2, 5, 7}, std::nullopt, false, ""});
    }
    return out;
  }();
  for (const geom::Layout& layout : layouts) {
    std::vector<int> indices;
    try {
      indices = geom::thruster_indices(layout, text, "--fail");
    } catch (const geom::InputError&) {
      continue;
    }
    std::vector<bool> seen(layout.size(), false);
    for (int i : indices) {
      if (i < 0 || i >= layout.size() || seen[i])
        throw std::logic_error("--fail gave a bad or repeated index");
      seen[i] = true;
      if (text.find(layout.thrusters[i].id) == std::string::npos) {
        throw std::logic_error("--fail named a thruster the text does not contain");
      }
    }
    geom::failure_mask(layout, indices);
  }
  // Every command now reads --fail as failure events (geom/failure_events.h).
  for (const geom::Layout& layout : layouts) {
    std::vector<geom::FailureEvent> events;
    try {
      events = geom::parse_failure_events(layout, text, "--fail");
    } catch (const geom::InputError&) {
      continue;
    }
    std::string names;
    for (const geom::FailureEvent& e : events) {
      const int limit = e.kind == geom::FailureEvent::Kind::kGroup
                            ? static_cast<int>(layout.failure_groups.size())
                            : layout.size();
      if (e.index < 0 || e.index >= limit) throw std::logic_error("--fail gave a bad event index");
      names += (names.empty() ? "" : ",") + geom::event_name(layout, e);
    }
    // The names round-trip, and the effect is a partition of some thrusters.
    if (geom::parse_failure_events(layout, names, "--fail") != events) {
      throw std::logic_error("event names do not parse back to the same events");
    }
    const geom::FailureEffect effect = geom::failure_effect(layout, events);
    std::vector<int> all = effect.failed;
    all.insert(all.end(), effect.stuck_on.begin(), effect.stuck_on.end());
    all.insert(all.end(), effect.degraded.begin(), effect.degraded.end());
    std::sort(all.begin(), all.end());
    if (std::adjacent_find(all.begin(), all.end()) != all.end()) {
      throw std::logic_error("a thruster in two failure states");
    }
    geom::failure_mask(layout, all);
  }
}

void formats_input(const uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const geom::LayoutFormatInfo& format : geom::layout_formats()) {
    if (!format.imports || format.format == geom::LayoutFormat::kThrustspace) continue;
    geom::Layout layout;
    try {
      layout = geom::import_layout_text(text, "<fuzz>", format.format);
    } catch (const geom::InputError&) {
      continue;
    }
    Exercise(layout);
    for (const geom::LayoutFormatInfo& out : geom::layout_formats()) {
      std::string written;
      try {
        written = geom::export_layout(layout, out.format, nullptr);
      } catch (const geom::InputError&) {
        continue;  // a layout the format cannot express: refused, named
      }
      const geom::Layout back = geom::import_layout_text(written, "<fuzz-written>", out.format);
      if (back.size() != layout.size())
        throw std::logic_error("a written layout reads back otherwise");
    }
  }
}

}  // namespace thrustspace::fuzz
