#pragma once
// Shared helpers for the test suites: build a scene from inline TOML and run it.
#include <string>

#include "sim/core/scene.hpp"

namespace granbeam::test_support {

inline Scene scene_from(const std::string& toml, const std::vector<std::string>& sets = {}) {
  return load_scene_text(toml, "test.toml", sets, GRANBEAM_SOURCE_DIR);
}

inline Simulation& start(Scene& s) {
  s.simulation->initialize(s.run.dt, s.run.dt_override);
  return *s.simulation;
}

}  // namespace granbeam::test_support
