// The start of loading on a beam of the paper's proportions (the quick beam,
// experiments/quick/beam.toml, bent to epsilon = 0.003 only): with the loading ramp the beam
// follows its elastic line, with a sudden start at the same speed it rings (docs/physics.md,
// "Bending: loading and the strength rule").
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "sim/stages/beam_config.hpp"
#include "tests/stages/stage_fixture.hpp"

using namespace granbeam;
using namespace granbeam::test_support;
using namespace granbeam::stage_test;

namespace {

const std::string kQuick = std::string(GRANBEAM_SOURCE_DIR) + "/experiments/quick/beam.toml";

// The quick beam with its bend table's lines replaced (each key once), written to scratch.
fs::path quick_variant(const std::string& name, double ramp) {
  std::ifstream src(kQuick);
  std::string text((std::istreambuf_iterator<char>(src)), {});
  auto replace_line = [&](const std::string& key, const std::string& line) {
    const auto at = text.find("\n" + key + " = ");
    if (at == std::string::npos) throw std::runtime_error("quick config lacks " + key);
    const auto end = text.find('\n', at + 1);
    text.replace(at + 1, end - at - 1, line);
  };
  replace_line("epsilon_max", "epsilon_max = 0.003");
  replace_line("output_strain", "output_strain = 5.0e-5");
  replace_line("loading_ramp_time", "loading_ramp_time = " + std::to_string(ramp));
  const fs::path p =
      fs::temp_directory_path() / ("gb_" + name + "_" + std::to_string(::getpid()) + ".toml");
  std::ofstream(p) << text;
  return p;
}

struct LineFit {
  double modulus = 0.0, rms = 0.0;  // Pa, Pa
  int points = 0;
};

// sigma = E eps + c over the frames with eps <= 0.002, and the rms of the residuals.
LineFit elastic_line(const std::vector<double>& eps, const std::vector<double>& sig) {
  double n = 0, mx = 0, my = 0;
  for (std::size_t k = 0; k < eps.size(); ++k)
    if (eps[k] <= 0.002) n += 1, mx += eps[k], my += sig[k];
  mx /= n, my /= n;
  double sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < eps.size(); ++k)
    if (eps[k] <= 0.002) sxx += (eps[k] - mx) * (eps[k] - mx), sxy += (eps[k] - mx) * (sig[k] - my);
  LineFit f;
  f.modulus = sxy / sxx;
  f.points = static_cast<int>(n);
  double rss = 0;
  for (std::size_t k = 0; k < eps.size(); ++k)
    if (eps[k] <= 0.002) {
      const double r = sig[k] - my - f.modulus * (eps[k] - mx);
      rss += r * r;
    }
  f.rms = std::sqrt(rss / n);
  return f;
}

// The quick beam prepared and jammed once per test process (in a scratch folder).
const fs::path& quick_jammed() {
  static const fs::path jammed = [] {
    const fs::path d = fs::temp_directory_path() / ("gb_quick_" + std::to_string(::getpid()));
    fs::create_directories(d);
    const std::string c = " --config " + kQuick;
    CommandResult r = run_command(stage_cmd("prepare", c + " --out " + (d / "p.h5").string()));
    if (r.code != 0) throw std::runtime_error("prepare failed: " + r.output);
    r = run_command(
        stage_cmd("jam", c + " --in " + (d / "p.h5").string() + " --out " + (d / "j.h5").string()));
    if (r.code != 0) throw std::runtime_error("jam failed: " + r.output);
    return d / "j.h5";
  }();
  return jammed;
}

// The jammed quick beam bent with the given ramp; the fit of its elastic line.
LineFit bend_quick(const std::string& name, double ramp) {
  const fs::path& jammed = quick_jammed();
  const fs::path cfg = quick_variant(name, ramp);
  const fs::path out = jammed.parent_path() / (name + ".h5");
  const CommandResult r = run_command(stage_cmd(
      "bend", "--config " + cfg.string() + " --in " + jammed.string() + " --out " + out.string()));
  if (r.code != 0) throw std::runtime_error("bend failed: " + r.output);
  const LineFit f = elastic_line(observable(out, "epsilon"), observable(out, "sigma"));
  fs::remove(cfg);
  return f;
}

}  // namespace

TEST(StagesLoading, LoadingRamp_KeepsTheBeamOnItsElasticLine_WhereASuddenStartRings) {
  // E_b's standard error is rms / (E_b 0.002) x sqrt(12 / n) for n frames spread evenly over
  // epsilon <= 0.002, so an rms residual below 10% of sigma(0.002) = E_b 0.002 keeps it below
  // 5% with the ~40 frames of this window: the bound the loading must meet. Measured (seed 1,
  // speed-up 100): 4% with the profile's 0.05 s ramp; a sudden start rings the beam in its
  // lowest bending mode (~90 Hz) with residuals of ~20%.
  const LineFit ramped = bend_quick("ramped", 0.05);
  const LineFit sudden = bend_quick("sudden", 0.0);
  ASSERT_GE(ramped.points, 20);
  ASSERT_GE(sudden.points, 5);
  EXPECT_GT(ramped.modulus, 1.0e6);  // Pa: a jammed beam (about 6.6 MPa)
  EXPECT_LT(ramped.rms, 0.10 * ramped.modulus * 0.002)
      << "E_b " << ramped.modulus << " Pa, rms " << ramped.rms << " Pa";
  // The same bound in the ramped beam's units (the sudden start's own slope is meaningless).
  EXPECT_GT(sudden.rms, 0.10 * ramped.modulus * 0.002)
      << "E_b " << sudden.modulus << " Pa, rms " << sudden.rms << " Pa";
  fs::remove_all(quick_jammed().parent_path());
}

TEST(StagesLoading, Bend_ResumedDuringTheLoadingRampGivesSameFinalBits) {
  // The ramp's velocity follows from the time alone and its distance is covered exactly in each
  // step, so a run stopped in the middle of the ramp and resumed is the uninterrupted run.
  const fs::path cfg =
      smoke_variant("ramp", "loading_ramp_time = 0.0", "loading_ramp_time = 0.006");
  const std::string in = (smoke_outputs() / "jammed.h5").string();
  const std::string base =
      (fs::temp_directory_path() / ("gb_ramp_" + std::to_string(::getpid()))).string();
  CommandResult r = run_command(
      stage_cmd("bend", "--config " + cfg.string() + " --in " + in + " --out " + base + ".h5"));
  ASSERT_EQ(r.code, 0) << r.output;
  const double t0 = doubles(base + ".h5", "/particles/grains/position/time").front();
  const double mid = t0 + 0.003;  // half way through the ramp
  r = run_command(stage_cmd("bend", "--config " + cfg.string() + " --in " + in + " --out " + base +
                                        ".half.h5 --until " + fmt::format("{:.17g}", mid)));
  ASSERT_EQ(r.code, 0) << r.output;
  const LoadedCheckpoint half = read_checkpoint(base + ".half.h5");
  // Stopped inside the ramp: the rods move, slower than full speed.
  const double v_full = smoke_config().rod_speed * 500.0;
  ASSERT_LT(std::abs(half.state.cylinders[0].velocity.z), 0.9 * v_full);
  ASSERT_GT(std::abs(half.state.cylinders[0].velocity.z), 0.1 * v_full);
  r = run_command(stage_cmd("bend", "--resume " + base + ".half.h5 --out " + base + ".res.h5"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(state_difference(read_checkpoint(base + ".h5").state,
                             read_checkpoint(base + ".res.h5").state),
            "");
  EXPECT_EQ(file_difference(base + ".h5", base + ".res.h5", provenance_or_travel), "");
  for (const char* s : {".h5", ".h5.xdmf", ".half.h5", ".half.h5.xdmf", ".res.h5", ".res.h5.xdmf"})
    fs::remove(base + s);
  fs::remove(cfg);
}
