#pragma once
// Shared helpers for the test suites: build scenes from the validation files or inline TOML.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "sim/scene/scene.hpp"

namespace granbeam::test_support {

// The scratch paths this test process has handed out. When the process ends with every test
// passed, each is removed together with what the programs under test wrote beside it under its
// stem (a.h5: a.h5.xdmf, a.h5.tmp.<pid>, a.interrupted.h5, ...); after a failure they stay for
// inspection, and GRANBEAM_KEEP_SCRATCH=1 keeps them always. Without this each `make test` left
// ~30 files and folders (~17 MB) in the temporary directory.
class ScratchRegistry {
 public:
  void add(const std::filesystem::path& p) {
    for (const std::filesystem::path& q : paths_)
      if (q == p) return;
    paths_.push_back(p);
  }
  ~ScratchRegistry() {
    if (std::getenv("GRANBEAM_KEEP_SCRATCH") != nullptr) return;
    if (!::testing::UnitTest::GetInstance()->Passed()) return;
    namespace fs = std::filesystem;
    std::error_code ec;
    for (const fs::path& p : paths_) {
      // The name itself, or the stem and a dot: never another name that merely
      // starts with this one's (granbeam_12_run is not granbeam_12_run2's).
      const std::string name = p.filename().string(), dotted = p.stem().string() + ".";
      for (fs::directory_iterator it(p.parent_path(), ec), end; !ec && it != end;
           it.increment(ec)) {
        const std::string f = it->path().filename().string();
        if (f == name || f.rfind(dotted, 0) == 0) fs::remove_all(it->path(), ec);
      }
    }
  }

 private:
  std::vector<std::filesystem::path> paths_;
};

// A scratch path private to this test process: test binaries may run side by side (ctest -j,
// two checkouts), so fixed names in /tmp would collide. Removed at the end of a passing process
// (ScratchRegistry).
inline std::filesystem::path scratch(const std::string& name) {
  static ScratchRegistry registry;
  const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                  ("granbeam_" + std::to_string(::getpid()) + "_" + name);
  registry.add(p);
  return p;
}

// After `kept` (a per-build cache of stage outputs, <prefix><stamp>) has been made: removes the
// caches of other builds beside it (other stamps, and their scratch folders left by interrupted
// runs), so that rebuilding and retesting do not pile them up. Folders of this stamp, such as a
// concurrent process's <kept>.tmp<pid>, are left alone.
inline void remove_other_build_caches(const std::filesystem::path& kept,
                                      const std::string& prefix) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const std::string mine = kept.filename().string();
  for (const auto& e : fs::directory_iterator(kept.parent_path(), ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0 || name.rfind(mine, 0) == 0) continue;
    const std::string stamp = name.substr(prefix.size(), name.find('.') - prefix.size());
    if (stamp.empty() || stamp.find_first_not_of("0123456789") != std::string::npos) continue;
    fs::remove_all(e.path(), ec);
  }
}

// A scene of one grain at rest and nothing else (run.duration 1 s, the default material): the
// base that tests of the scene readers add their own tables to.
inline std::string one_grain_scene() {
  return R"(
[run]
duration = 1.0
[materials.grain]
[[particles]]
material = "grain"
position = [0.0, 0.0, 0.0]
radius = 1.0e-3
)";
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
