// The smoke beam (experiments/smoke/beam.toml) through granbeam-prepare, -jam and -bend
// (issue 5). The three outputs are made once per build (cached next to the binaries).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "sim/effects/beam_monitor.hpp"
#include "sim/io/hdf5_util.hpp"
#include "sim/membrane/membrane_geometry.hpp"
#include "sim/membrane/membrane_mesh.hpp"
#include "sim/stages/beam_config.hpp"
#include "sim/stages/stage_scenes.hpp"
#include "tests/cli.hpp"
#include "tests/stages/stage_fixture.hpp"

using namespace granbeam;
using namespace granbeam::test_support;
using namespace granbeam::stage_test;

TEST(StagesSmoke, Prepare_ReachesPhiInit_Within1e3) {
  const BeamConfig b = smoke_config();
  const LoadedCheckpoint cp = read_checkpoint((smoke_outputs() / "packing.h5").string());
  EXPECT_EQ(cp.meta.stage, "prepare");
  EXPECT_EQ(cp.state.particles.size(), static_cast<std::size_t>(b.particle_count()));
  EXPECT_NEAR(volume_fraction(cp.state), b.phi_init, 1.0e-3);
  // Growth scales all radii by one factor: the ratio range of the initial draw is kept.
  const auto [lo, hi] =
      std::minmax_element(cp.state.particles.radius.begin(), cp.state.particles.radius.end());
  EXPECT_LE(*hi / *lo, b.radius_max / b.radius_min * (1.0 + 1e-9));
}

TEST(StagesSmoke, Jam_LoveWeberConfiningPressureBalancesDpMembraneAndMold) {
  // The Love-Weber pressure of all grain contacts (observable confining_pressure) must equal
  // what the membrane side applies: with every vertex and grain at rest, the trace of
  // sum_c f_c (x) (x_c - x_i) equals sum over vertices of (pressure + spring + mold forces) . x_v:
  // -3 dp V from the pressure, -sum_e k_e (l_e - l0_e) l_e from the edge springs and
  // sum_w load_w (n_w . p_w + r_v) from the mold planes pushing vertex spheres of radius r_v.
  const BeamConfig b = smoke_config();
  const fs::path file = smoke_outputs() / "jammed.h5";
  const LoadedCheckpoint cp = read_checkpoint(file.string());
  const State& s = cp.state;
  const MembraneState& m = s.membrane;
  const double volume = enclosed_volume(m.position, m.triangles);
  double springs = 0.0, mold = 0.0;
  for (std::size_t e = 0; e < m.edge_count(); ++e) {
    const double l = norm(m.position[m.edges[2 * e + 1]] - m.position[m.edges[2 * e]]);
    springs += m.stiffness[e] * (l - m.rest_length[e]) * l;
  }
  for (const PlaneState& w : s.planes)
    mold -= -dot(w.force, w.normal) * (dot(w.normal, w.point) + b.vertex_radius);
  const double p_tension = springs / (3.0 * volume), p_mold = mold / (3.0 * volume);
  const double p_lw = observable(file, "confining_pressure").back();
  // Neglected: the residual net forces (force balance < 1e-2 of dp pi R^2 per grain, random in
  // sign), damping of springs and contacts at rms speeds < 1e-4 m/s, and the vertices' overlap
  // with the mold (~1e-7 m against cm lever arms): far below 0.5% of dp.
  EXPECT_NEAR(p_lw, b.dp_target + p_tension + p_mold, 5e-3 * b.dp_target)
      << "tension " << p_tension << " Pa, mold " << p_mold << " Pa";
  // Issue 5 item 7: the packing carries dp_target within 5% (the membrane's own tension, ~5% of
  // dp on this small beam where it drapes over the outer grains, comes on top; see
  // docs/stages.md).
  EXPECT_NEAR(p_lw - p_tension, b.dp_target, 0.05 * b.dp_target);
  EXPECT_GT(p_tension, 0.0);  // stretched over the outer grains
  EXPECT_GT(p_mold, 0.0);     // the mold still touches every face
  const std::vector<double> dp = observable(file, "membrane/pressure");
  EXPECT_DOUBLE_EQ(dp.back(), b.dp_target);
}

TEST(StagesSmoke, Jam_BeamStaysCuboid) {
  // Each face's vertices stay within 3/4 of a mean grain radius (rms; the membrane drapes over the
  // outer grains) of their mold plane.
  const BeamConfig b = smoke_config();
  const LoadedCheckpoint cp = read_checkpoint((smoke_outputs() / "jammed.h5").string());
  const MembraneState& m = cp.state.membrane;
  const double r_mean = b.final_mean_radius();
  const TriangleMesh mesh =
      cuboid_mesh({0.0, -0.5 * b.depth, -0.5 * b.height}, {b.length, 0.5 * b.depth, 0.5 * b.height},
                  b.membrane_edge());
  const double face[6] = {0.0,           b.length,        -0.5 * b.depth,
                          0.5 * b.depth, -0.5 * b.height, 0.5 * b.height};
  for (int k = 0; k < 6; ++k) {
    const PlaneState& pl = cp.state.planes[k];
    double sum2 = 0.0;
    int n = 0;
    for (std::size_t v = 0; v < m.size(); ++v) {
      const double orig = k < 2   ? mesh.vertices[v].x
                          : k < 4 ? mesh.vertices[v].y
                                  : mesh.vertices[v].z;
      if (std::abs(orig - face[k]) > 1e-9) continue;
      const double gap = dot(m.position[v] - pl.point, pl.normal) - b.vertex_radius;
      sum2 += gap * gap;
      ++n;
    }
    ASSERT_GT(n, 0);
    EXPECT_LT(std::sqrt(sum2 / n), 0.75 * r_mean) << "face " << k;
  }
}

TEST(StagesSmoke, Jam_DensifiesAndJamsWithCoordinationAboveFour) {
  const BeamConfig b = smoke_config();
  const LoadedCheckpoint cp = read_checkpoint((smoke_outputs() / "jammed.h5").string());
  EXPECT_GT(volume_fraction(cp.state), b.phi_init + 0.05);
  const GrainContactSummary c = grain_contacts(cp.state.particles, 0.0);
  EXPECT_GT(2.0 * static_cast<double>(c.contacts) / cp.state.particles.size(), 4.0);
}

namespace {

// E_b: least-squares slope of sigma(epsilon) over 0 <= epsilon <= 0.002 (docs/physics.md).
double bending_modulus(const std::vector<double>& eps, const std::vector<double>& sigma, int& n) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  n = 0;
  for (std::size_t k = 0; k < eps.size(); ++k)
    if (eps[k] >= 0.0 && eps[k] <= 0.002) {
      sx += eps[k], sy += sigma[k], sxx += eps[k] * eps[k], sxy += eps[k] * sigma[k];
      ++n;
    }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// Loading starts from the relaxed beam with the rods just touching it: epsilon and sigma are 0
// at the first frame (to round-off), the rods carry load from the second frame on (nominal
// strain 2 output strains) in every later frame, and the measured strain does not run away
// from the rods. It does not rise at once: the relaxed beam still moves a little (the grains'
// rms speed is below bend.quasi_static_speed, the membrane rings), and in 23 of 48 smoke
// realizations (seeds 1-12, mu 0.3 and 0, two roundings: docs/performance.md, "The smoke beam
// across realizations") the measured strain first dipped below 0, by 2.7e-5 at most. The bound,
// 5% of the E_b fit window (1e-4, 3.7 times the deepest dip measured), is where the beam would
// lag the rods by a visible part of the fit; a beam that moves away from the rods (the
// regression: no rod load until epsilon ~ 0.0024) also fails the sigma check.
void expect_loading_from_rest(const fs::path& file) {
  const auto eps = observable(file, "epsilon"), sigma = observable(file, "sigma");
  ASSERT_GE(eps.size(), 3u);
  const double s_max = *std::max_element(sigma.begin(), sigma.end());
  EXPECT_LE(std::abs(eps[0]), 1e-12) << file;
  EXPECT_LE(std::abs(sigma[0]), 1e-6 * s_max) << file;
  constexpr double kDip = 0.05 * 0.002;
  for (std::size_t k = 2; k < eps.size(); ++k) {
    EXPECT_GT(sigma[k], 0.0) << file << " frame " << k;
    EXPECT_GE(eps[k], -kDip) << file << " frame " << k;
  }
}

}  // namespace

TEST(StagesSmoke, Bend_PositiveInitialSlopeAndReachesEpsilonMax) {
  const BeamConfig b = smoke_config();
  const auto eps = observable(smoke_outputs() / "bending.h5", "epsilon");
  const auto sigma = observable(smoke_outputs() / "bending.h5", "sigma");
  ASSERT_EQ(eps.size(), sigma.size());
  EXPECT_GE(eps.back(), b.epsilon_max);
  int n = 0;
  const double slope = bending_modulus(eps, sigma, n);
  ASSERT_GE(n, 4);
  EXPECT_GT(slope, 1.0e5);  // Pa: a jammed beam, not a loose bag (smoke beam: 7-11 MPa)
  EXPECT_EQ(observable(smoke_outputs() / "bending.h5", "rod_force").size(), eps.size());
  expect_loading_from_rest(smoke_outputs() / "bending.h5");
}

TEST(StagesSmoke, Bend_FrictionlessBeamCarriesTheRodsFromTheStart) {
  // mu = 0 (jam and bend) with E_p = 100 MPa: before the relaxation phase, the rods hung above
  // the relaxing beam until epsilon ~ 0.0024 and E_b came out 0.
  const fs::path cfg =
      smoke_variant("mu0", "mu_init = 0.3\nmu_p = 0.3", "mu_init = 0.0\nmu_p = 0.0");
  const std::string base =
      (fs::temp_directory_path() / ("gb_mu0_" + std::to_string(::getpid()))).string();
  CommandResult r = run_command(stage_cmd("jam", "--config " + cfg.string() + " --in " +
                                                     (smoke_outputs() / "packing.h5").string() +
                                                     " --out " + base + ".jam.h5"));
  ASSERT_EQ(r.code, 0) << r.output;
  r = run_command(stage_cmd(
      "bend", "--config " + cfg.string() + " --in " + base + ".jam.h5 --out " + base + ".h5"));
  ASSERT_EQ(r.code, 0) << r.output;
  expect_loading_from_rest(base + ".h5");
  int n0 = 0, n3 = 0;
  const double e0 =
      bending_modulus(observable(base + ".h5", "epsilon"), observable(base + ".h5", "sigma"), n0);
  const double e3 = bending_modulus(observable(smoke_outputs() / "bending.h5", "epsilon"),
                                    observable(smoke_outputs() / "bending.h5", "sigma"), n3);
  ASSERT_GE(n0, 4);
  ASSERT_GE(n3, 4);
  // Both beams are held by the same dp and membrane; friction stiffens the packing by a factor
  // of order one. Over 24 smoke realizations (seeds 1-12, two roundings: docs/performance.md,
  // "The smoke beam across realizations") E_b(mu=0) / E_b(mu=0.3) was 0.32-0.80, mean 0.49,
  // sd 0.13: below 1 (3.9 sd above the mean) in every one, and 1/10 lies 3.0 sd below the
  // mean. A mis-placed rod or a non-equilibrium reference shows up as E_b near 0 (the
  // regression gave exactly 0).
  EXPECT_GT(e0, 0.0);
  EXPECT_GT(e0, e3 / 10.0) << "E_b(mu=0) " << e0 << " E_b(mu=0.3) " << e3;
  EXPECT_LT(e0, e3) << "E_b(mu=0) " << e0 << " E_b(mu=0.3) " << e3;
  for (const char* s : {".jam.h5", ".jam.h5.xdmf", ".h5", ".h5.xdmf"}) fs::remove(base + s);
  fs::remove(cfg);
}

TEST(StagesSmoke, Prepare_SameSeedGivesBitIdenticalCheckpoint) {
  const fs::path again =
      fs::temp_directory_path() / ("gb_prepare_" + std::to_string(::getpid()) + ".h5");
  const CommandResult r =
      run_command(stage_cmd("prepare", "--config " + kSmoke + " --out " + again.string()));
  ASSERT_EQ(r.code, 0) << r.output;
  const LoadedCheckpoint a = read_checkpoint((smoke_outputs() / "packing.h5").string());
  const LoadedCheckpoint c = read_checkpoint(again.string());
  EXPECT_EQ(state_difference(a.state, c.state), "");
  fs::remove(again);
  fs::remove(again.string() + ".xdmf");
}

namespace {

// Time of the first bending frame (loading starts after the relaxation on the supports).
double loading_start_time(const fs::path& bending) {
  return doubles(bending, "/particles/grains/position/time").front();
}

std::string stage_of(const std::string& checkpoint) {
  const LoadedCheckpoint cp = read_checkpoint(checkpoint);
  return read_stage_info(cp.config_toml, checkpoint).name;
}

// --until at `until`, --resume: the same final state and the same file as the uninterrupted run.
void expect_resume_gives_same_file(double until, const std::string& phase, const std::string& tag) {
  const fs::path full_file = smoke_outputs() / "bending.h5";
  const LoadedCheckpoint full = read_checkpoint(full_file.string());
  const std::string base =
      (fs::temp_directory_path() / ("gb_bend_" + tag + std::to_string(::getpid()))).string();
  const std::string in = (smoke_outputs() / "jammed.h5").string();
  CommandResult r =
      run_command(stage_cmd("bend", "--config " + kSmoke + " --in " + in + " --out " + base +
                                        ".half.h5 --until " + fmt::format("{:.17g}", until)));
  ASSERT_EQ(r.code, 0) << r.output;
  ASSERT_TRUE(fs::exists(base + ".half.h5"));
  EXPECT_FALSE(fs::exists(base + ".half.relax.h5"));
  EXPECT_EQ(stage_of(base + ".half.h5"), phase);
  r = run_command(stage_cmd("bend", "--resume " + base + ".half.h5 --out " + base + ".h5"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(fs::exists(base + ".relax.h5"));
  const LoadedCheckpoint resumed = read_checkpoint(base + ".h5");
  EXPECT_GT(resumed.state.step, 0);
  EXPECT_EQ(state_difference(full.state, resumed.state), "");
  // Frames, observables and contact snapshots too: the resumed file carries the first half over.
  EXPECT_EQ(file_difference(full_file, base + ".h5", provenance_or_travel), "");
  // The cost it records covers both segments and both phases: the same steps as the
  // uninterrupted run (step counts are exact), two segments, at least the first half's CPU time.
  const LoadedCheckpoint half = read_checkpoint(base + ".half.h5");
  EXPECT_EQ(full.cost.segments, 1);
  EXPECT_EQ(half.cost.segments, 1);
  EXPECT_EQ(resumed.cost.segments, 2);
  EXPECT_EQ(full.cost.steps, full.state.step - read_checkpoint(in).state.step);
  EXPECT_EQ(half.cost.steps, half.state.step - read_checkpoint(in).state.step);
  EXPECT_EQ(resumed.cost.steps, full.cost.steps);
  EXPECT_GT(resumed.cost.cpu_time, half.cost.cpu_time);
  EXPECT_GT(resumed.cost.wall_time, half.cost.wall_time);
  for (const char* s : {".half.h5", ".half.h5.xdmf", ".h5", ".h5.xdmf"}) fs::remove(base + s);
}

}  // namespace

TEST(StagesSmoke, Bend_ResumedHalfWayGivesSameFinalBits) {
  const fs::path f = smoke_outputs() / "bending.h5";
  const double half = 0.5 * (loading_start_time(f) + read_checkpoint(f.string()).state.time);
  expect_resume_gives_same_file(half, "bend", "load");
}

TEST(StagesSmoke, Bend_ResumedDuringRelaxationGivesSameFinalBits) {
  const double t_jam = read_checkpoint((smoke_outputs() / "jammed.h5").string()).state.time;
  const double t0 = loading_start_time(smoke_outputs() / "bending.h5");
  ASSERT_GT(t0, t_jam);  // the relaxation takes time
  expect_resume_gives_same_file(0.5 * (t_jam + t0), "bend.relax", "relax");
}

TEST(StagesSmoke, Jam_RefusesPackingOfAnotherParticleCount) {
  const fs::path cfg =
      fs::temp_directory_path() / ("gb_beam_" + std::to_string(::getpid()) + ".toml");
  std::ifstream src(kSmoke);
  std::string text((std::istreambuf_iterator<char>(src)), {});
  text.replace(text.find("[grains]"), 8, "[grains]\ncount = 250");
  std::ofstream(cfg) << text;
  const CommandResult r = run_command(stage_cmd(
      "jam", "--config " + cfg.string() + " --in " + (smoke_outputs() / "packing.h5").string() +
                 " --out " + (fs::temp_directory_path() / "gb_never.h5").string()));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("grains.count"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(fs::temp_directory_path() / "gb_never.h5"));
  fs::remove(cfg);
}
