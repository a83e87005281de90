#pragma once
// Inputs the fuzz cases damage: a membrane scene (granbeam-run, stopped by --until so that it
// can be resumed), and a tiny beam's packing and jammed state (tests/fuzz/tiny_beam.toml), made
// once per build and shared by the test processes.
#include <stdexcept>
#include <string>

#include "sim/io/checkpoint.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace granbeam::fuzz {

inline const std::string kScene =
    std::string(GRANBEAM_SOURCE_DIR) + "/experiments/validation/membrane_jamming.toml";
inline const std::string kTinyBeam =
    std::string(GRANBEAM_SOURCE_DIR) + "/tests/fuzz/tiny_beam.toml";

// The membrane scene shortened to 2 ms, frames every 0.25 ms.
inline std::string scene_run(const std::string& more) {
  return exe("granbeam-run") + " --config " + kScene +
         " --set run.duration=2e-3 --set run.output_interval=2.5e-4 --log-level warn " + more;
}

inline std::string stage(const std::string& name, const std::string& args) {
  return exe("granbeam-" + name) + " --log-level warn " + args;
}

// Files made once per build: run.h5 (the scene to its end), part.h5 (stopped by --until at
// 1 ms: resumable), packing.h5, jammed.h5 (the tiny beam), jam_part.h5 (its jam stopped by
// --until).
inline const fs::path& fixtures() {
  static const fs::path dir = [] {
    const auto stamp = fs::last_write_time(exe("granbeam-bend")).time_since_epoch().count() ^
                       fs::last_write_time(exe("granbeam-run")).time_since_epoch().count() ^
                       fs::last_write_time(kTinyBeam).time_since_epoch().count();
    const fs::path d = fs::path(GRANBEAM_BIN_DIR) / ("fuzz_inputs_" + std::to_string(stamp));
    if (fs::exists(d / "jam_part.h5")) {
      test_support::remove_other_build_caches(d, "fuzz_inputs_");
      return d;
    }
    const fs::path tmp = d.string() + ".tmp" + std::to_string(::getpid());
    fs::create_directories(tmp);
    const std::string c = " --config " + kTinyBeam;
    auto must = [](const std::string& cmd) {
      const CommandResult r = run_command(cmd);
      if (r.code != 0) throw std::runtime_error(cmd + " failed: " + r.output);
    };
    must(scene_run("--out " + (tmp / "run.h5").string()));
    must(scene_run("--out " + (tmp / "part.h5").string() + " --until 1e-3"));
    const std::string packing = (tmp / "packing.h5").string();
    must(stage("prepare", c + " --out " + packing));
    must(stage("jam", c + " --in " + packing + " --out " + (tmp / "jammed.h5").string()));
    const double t0 = read_checkpoint(packing).state.time;
    must(stage("jam", c + " --in " + packing + " --out " + (tmp / "jam_part.h5").string() +
                          fmt::format(" --until {:.17g}", t0 + 1e-3)));
    std::error_code ec;
    fs::rename(tmp, d, ec);  // another test process may have won the race: use its files
    if (ec) fs::remove_all(tmp);
    test_support::remove_other_build_caches(d, "fuzz_inputs_");
    return d;
  }();
  return dir;
}

// A copy of fixture `name` in `dir` (fixtures stay pristine).
inline fs::path copy_fixture(const std::string& name, const fs::path& dir,
                             const std::string& as = "") {
  const fs::path to = dir / (as.empty() ? name : as);
  fs::copy_file(fixtures() / name, to, fs::copy_options::overwrite_existing);
  return to;
}

}  // namespace granbeam::fuzz
