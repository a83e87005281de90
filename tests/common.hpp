#pragma once
// Shared helpers for the test suites: build scenes from the validation files or inline TOML.
#include <fmt/format.h>

#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "sim/core/scene.hpp"

namespace granbeam::test_support {

// A scratch path private to this test process: test binaries may run side by side (ctest -j,
// two checkouts), so fixed names in /tmp would collide.
inline std::filesystem::path scratch(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("granbeam_" + std::to_string(::getpid()) + "_" + name);
}

inline Scene scene_from(const std::string& toml, const std::vector<std::string>& sets = {}) {
  return load_scene_text(toml, "test.toml", sets, GRANBEAM_SOURCE_DIR);
}

inline std::string validation_scene(const std::string& name) {
  return std::string(GRANBEAM_SOURCE_DIR) + "/experiments/validation/" + name;
}

inline Scene load_validation(const std::string& name, const std::vector<std::string>& sets = {}) {
  return load_scene_file(validation_scene(name), sets);
}

inline Simulation& start(Scene& s) {
  s.simulation->initialize(s.run.dt, s.run.dt_override);
  return *s.simulation;
}

inline std::string vec(double x, double y, double z) {
  return fmt::format("[{:.17g}, {:.17g}, {:.17g}]", x, y, z);
}

}  // namespace granbeam::test_support
