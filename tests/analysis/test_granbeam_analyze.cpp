// granbeam-analyze end to end on small synthetic granbeam files with known answers.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include <sys/stat.h>

#include "analysis/strength_fit.hpp"
#include "sim/io/hdf5_util.hpp"
#include "tests/cli.hpp"

using namespace granbeam;
namespace fs = std::filesystem;
using granbeam::test_support::exe;
using granbeam::test_support::run_command;

#include "tests/analysis/synthetic_files.hpp"

using namespace granbeam::test_support;

TEST(GranbeamAnalyze, StressStrain_WritesEbYbAndInputProvenance) {
  const fs::path dir = scratch(), in = dir / "ss.h5", out = dir / "results/ss.dat",
                 sum = dir / "ss_summary.dat";
  write_file(in, tanh_run(1.0));
  const auto r = run_command(
      cli(fmt::format("stress-strain --in {} --out {} --summary {} --filter-strain 0.002",
                      in.string(), out.string(), sum.string())));
  ASSERT_EQ(r.code, 0) << r.output;
  const Dat d = read_dat(out);
  EXPECT_EQ(d.rows.size(), 801u);
  EXPECT_EQ(d.rows[0].size(), 7u);  // + loading_direction
  EXPECT_TRUE(d.has("config_sha256=0123abcd git_describe=synthetic-1"));
  EXPECT_TRUE(d.has("1:epsilon[1] 2:sigma[Pa]"));
  EXPECT_NEAR(d.note("Y_b"), kYUnit, 1e-4 * kYUnit);
  EXPECT_NEAR(d.note("epsilon_Y"), 0.03, 5e-6);
  EXPECT_EQ(d.note("filter_strain"), 0.002);
  EXPECT_NEAR(d.note("filter_width"), 20.0, 1e-9);  // 0.002 / 1e-4 samples
  // E_b: the least-squares slope of the curve's first 21 samples, computed independently here.
  double mx = 0, my = 0;
  for (int k = 0; k <= 20; ++k) mx += d.rows[k][0] / 21, my += d.rows[k][1] / 21;
  double sxy = 0, sxx = 0;
  for (int k = 0; k <= 20; ++k)
    sxy += (d.rows[k][0] - mx) * (d.rows[k][1] - my), sxx += std::pow(d.rows[k][0] - mx, 2);
  EXPECT_NEAR(d.note("E_b"), sxy / sxx, 1e-6 * sxy / sxx);
  const Dat s = read_dat(sum);
  ASSERT_EQ(s.rows.size(), 1u);
  EXPECT_NEAR(s.rows[0][3], kYUnit, 1e-4 * kYUnit);
  EXPECT_FALSE(fs::exists(out.string() + ".tmp." + std::to_string(::getpid())));
}

TEST(GranbeamAnalyze, FrictionFit_OverSixRuns_RecoversTheExponential) {
  const fs::path dir = scratch();
  const double y0 = 40e3, yinf = 120e3, a = 4.0;
  std::string ins;
  for (int k = 0; k < 6; ++k) {
    const double mu = 0.1 + 0.15 * k;
    Synthetic s = tanh_run(analysis::exponential_model(y0, yinf, a, mu) / kYUnit);
    s.config_effective = fmt::format("materials.grain.friction = {}\nrun.seed = 1\n", mu);
    s.sha = fmt::format("sha{}", k);
    const fs::path p = dir / fmt::format("mu{}.h5", k);
    write_file(p, s);
    ins += fmt::format(" {}", p.string());
  }
  const fs::path out = dir / "fit.dat", curve = dir / "fit_curve.dat";
  const auto r = run_command(cli(
      fmt::format("friction-fit --in{} --out {} --curve {}", ins, out.string(), curve.string())));
  ASSERT_EQ(r.code, 0) << r.output;
  const Dat d = read_dat(out);
  ASSERT_EQ(d.rows.size(), 6u);
  // Y_b of each run carries the 1e-4 relative method error of the clean tanh curve.
  EXPECT_NEAR(d.note("Y0"), y0, 2e-3 * y0);
  EXPECT_NEAR(d.note("Yinf"), yinf, 2e-3 * yinf);
  EXPECT_NEAR(d.note("a"), a, 1e-2 * a);
  for (int k = 0; k < 6; ++k) EXPECT_TRUE(d.has(fmt::format("config_sha256=sha{}", k)));
  EXPECT_NEAR(d.rows[0][0], 0.1, 1e-12);
  EXPECT_EQ(read_dat(curve).rows.size(), 201u);
}

TEST(GranbeamAnalyze, Coordination_OfCubicLattice_CountsBondsAndErodesAllRattlers) {
  const fs::path dir = scratch(), in = dir / "sc.h5", out = dir / "z.dat";
  Synthetic s;
  s.frames = {cubic(5, 1e-3)};
  s.radius.assign(125, 0.5e-3 * (1 + 1e-9));
  write_file(in, s);
  const auto r = run_command(cli(fmt::format(
      "coordination --in {} --out {} --key materials.grain.friction", in.string(), out.string())));
  ASSERT_EQ(r.code, 0) << r.output;
  const Dat d = read_dat(out);
  ASSERT_EQ(d.rows.size(), 1u);
  EXPECT_EQ(d.rows[0][0], 0.3);    // the config key column
  EXPECT_EQ(d.rows[0][1], 125.0);  // particles
  EXPECT_EQ(d.rows[0][2], 300.0);  // 3 axes x 4 x 5 x 5 bonds
  EXPECT_DOUBLE_EQ(d.rows[0][3], 4.8);
  // A finite simple cubic cluster erodes completely under the < 4 rule: its corners have 3
  // contacts, and each removed layer leaves new corners with 3.
  EXPECT_EQ(d.rows[0][4], 125.0);
  EXPECT_EQ(d.rows[0][5], 0.0);
  EXPECT_EQ(d.rows[0][6], 0.0);  // no walls in the file
}

namespace {
// A closed box of 12 triangles with faces at lo and hi on every axis.
std::pair<std::vector<Vec3>, std::vector<std::array<std::uint32_t, 3>>> box_membrane(double lo,
                                                                                     double hi) {
  std::vector<Vec3> v;
  for (int c = 0; c < 8; ++c) v.push_back({c & 1 ? hi : lo, c & 2 ? hi : lo, c & 4 ? hi : lo});
  // Each face: its four corners (bit `axis` of the corner index fixed to `side`, the other two
  // bits in cyclic order) as two triangles.
  std::vector<std::array<std::uint32_t, 3>> t;
  const std::array<std::array<std::uint32_t, 2>, 4> cycle = {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
  for (std::uint32_t axis = 0; axis < 3; ++axis)
    for (std::uint32_t side = 0; side < 2; ++side) {
      std::array<std::uint32_t, 4> q{};
      for (int k = 0; k < 4; ++k)
        q[k] =
            (side << axis) | (cycle[k][0] << ((axis + 1) % 3)) | (cycle[k][1] << ((axis + 2) % 3));
      t.push_back({q[0], q[1], q[2]});
      t.push_back({q[0], q[2], q[3]});
    }
  return {v, t};
}
}  // namespace

TEST(GranbeamAnalyze,
     Coordination_OfCubicLatticeInAMembraneBox_CountsThatFramesMembraneAndKeepsEveryGrain) {
  // The 5 x 5 x 5 lattice of the test above, in frame 0 pressed 1 um into a box membrane: a face
  // grain has 5 grain contacts and 1 with the membrane, an edge grain 4 + 2, a corner 3 + 3, so
  // no grain is a rattler; in frame 1 the box has moved off and the lattice erodes completely.
  const fs::path dir = scratch(), in = dir / "box.h5", out = dir / "z.dat", bp = dir / "bp.dat";
  const double a = 1e-3, overlap = 1e-6;
  Synthetic s = tanh_run(1.0);
  s.frames = {cubic(5, a), cubic(5, a)};
  s.radius.assign(125, 0.5e-3 * (1 + 1e-9));
  const auto pressed = box_membrane(-0.5 * a + overlap, 4.5 * a - overlap);
  const auto off = box_membrane(-a, 5 * a);
  s.membrane_frames = {pressed.first, off.first};
  s.triangles = pressed.second;
  write_file(in, s);
  for (const int frame : {0, 1}) {
    const auto r = run_command(cli(
        fmt::format("coordination --in {} --out {} --frame {}", in.string(), out.string(), frame)));
    ASSERT_EQ(r.code, 0) << r.output;
    const Dat d = read_dat(out);
    ASSERT_EQ(d.rows.size(), 1u);
    EXPECT_EQ(d.rows[0][1], 300.0) << frame;                          // grain-grain bonds
    EXPECT_EQ(d.rows[0][3], frame == 0 ? 0.0 : 125.0) << frame;       // rattlers
    EXPECT_DOUBLE_EQ(d.rows[0][4], frame == 0 ? 4.8 : 0.0) << frame;  // z_without_rattlers
    EXPECT_EQ(d.rows[0][5], frame == 0 ? 6.0 * 25.0 : 0.0) << frame;  // wall contacts
  }
  // beam-properties takes z of a bending file's first frame, with that frame's membrane.
  const auto r =
      run_command(cli(fmt::format("beam-properties --in {} --out {}", in.string(), bp.string())));
  ASSERT_EQ(r.code, 0) << r.output;
  const Dat d = read_dat(bp);
  ASSERT_EQ(d.rows.size(), 1u);
  EXPECT_DOUBLE_EQ(d.rows[0][9], 4.8);   // z
  EXPECT_DOUBLE_EQ(d.rows[0][10], 4.8);  // z_without_rattlers
}

TEST(GranbeamAnalyze, D2min_OfDisplacedParticle_IsItsDisplacementSquared) {
  const fs::path dir = scratch(), in = dir / "d2.h5", out = dir / "d2.dat", ac = dir / "ac.dat";
  Synthetic s;
  const auto x0 = cubic(5, 1e-3);
  auto x1 = x0;
  const std::size_t centre = 62;  // (2, 2, 2)
  const Vec3 delta{3e-5, -2e-5, 1e-5};
  x1[centre] += delta;
  s.frames = {x0, x1};
  s.radius.assign(x0.size(), 0.5e-3 * (1 + 1e-9));
  write_file(in, s);
  const auto r = run_command(
      cli(fmt::format("d2min --in {} --out {} --ref-frame 0 --frame 1 --autocorrelation {}",
                      in.string(), out.string(), ac.string())));
  ASSERT_EQ(r.code, 0) << r.output;
  const Dat d = read_dat(out);
  ASSERT_EQ(d.rows.size(), 125u);
  EXPECT_NEAR(d.rows[centre][4], norm2(delta), 1e-9 * norm2(delta));
  EXPECT_NEAR(d.rows[centre][5], norm(delta) / 1e-3, 1e-9);
  EXPECT_EQ(d.rows[0][4], 0.0);  // a corner far from the moved particle: affine (no motion)
  EXPECT_EQ(d.note("excluded_few_contacts"), 0.0);  // corners have exactly 3 contacts
  const Dat a = read_dat(ac);
  ASSERT_EQ(a.rows.size(), 20u);
  EXPECT_TRUE(a.has("config_sha256=0123abcd"));
}

TEST(GranbeamAnalyze, PairCorrelationAndVoronoi_OfKnownConfigurations) {
  const fs::path dir = scratch(), gas = dir / "gas.h5", sc = dir / "sc.h5";
  Synthetic g;
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> x(3000);
  for (Vec3& p : x) p = {0.4 * u(rng), 0.04 * u(rng), 0.08 * u(rng)};
  g.frames = {x};
  g.radius.assign(x.size(), 1e-3);  // d_mean = 2 mm
  write_file(gas, g);
  const fs::path gout = dir / "g.dat";
  auto r = run_command(cli(fmt::format("pair-correlation --in {} --out {} --r-max 5 --bins 10",
                                       gas.string(), gout.string())));
  ASSERT_EQ(r.code, 0) << r.output;
  const Dat gd = read_dat(gout);
  ASSERT_EQ(gd.rows.size(), 10u);
  for (std::size_t b = 3; b < 10; ++b) EXPECT_NEAR(gd.rows[b][2], 1.0, 4.0 * gd.rows[b][3]) << b;
  EXPECT_NEAR(gd.rows[9][1], 4.75, 1e-9);  // r / d_mean of the last bin centre

  Synthetic c;
  c.frames = {cubic(4, 2e-3)};
  c.radius.assign(64, 1e-3);
  write_file(sc, c);
  const fs::path vout = dir / "v.dat";
  r = run_command(cli(fmt::format("voronoi --in {} --out {}", sc.string(), vout.string())));
  ASSERT_EQ(r.code, 0) << r.output;
  const Dat vd = read_dat(vout);
  ASSERT_EQ(vd.rows.size(), 64u);
  for (const auto& row : vd.rows) EXPECT_NEAR(row[6], std::numbers::pi / 6, 1e-9);
  EXPECT_NEAR(vd.note("sum_cell_volumes"), vd.note("container_volume"),
              1e-9 * vd.note("container_volume"));
}

TEST(GranbeamAnalyze, BadInput_FailsWithOneLineNamingTheFile) {
  const fs::path dir = scratch(), nothing = dir / "missing.h5", bare = dir / "bare.h5";
  auto r = run_command(cli(
      fmt::format("stress-strain --in {} --out {}", nothing.string(), (dir / "x.dat").string())));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(nothing.string()), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  write_file(bare, Synthetic{});
  r = run_command(
      cli(fmt::format("stress-strain --in {} --out {}", bare.string(), (dir / "x.dat").string())));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(bare.string() + ": has no observable /observables/epsilon"),
            std::string::npos)
      << r.output;
  r = run_command(cli(
      fmt::format("d2min --in {} --out {} --frame 3", bare.string(), (dir / "x.dat").string())));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(bare.string()), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "x.dat"));
}

TEST(GranbeamAnalyze, PaperComparison_RefusesARunsTableThatWouldReplaceAnInputOrASpecialFile) {
  // The checks run before any file is read, so any regular file stands in for a fit table; a FIFO
  // in the scratch folder stands for a special file (never /dev/null: a binary without the check
  // would rename its table over it).
  const fs::path dir = scratch(), fit = dir / "fit.dat", fifo = dir / "fifo";
  std::ofstream(fit) << "# a table\n";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  for (const char* option : {"--runs-markdown", "--runs-latex"}) {
    auto r = run_command(
        cli(fmt::format("paper-comparison --in {} {} {}", fit.string(), option, fit.string())));
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("refusing to overwrite an input"), std::string::npos) << r.output;
    r = run_command(
        cli(fmt::format("paper-comparison --in {} {} {}", fit.string(), option, fifo.string())));
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("is a FIFO; refusing to replace it"), std::string::npos) << r.output;
  }
  EXPECT_EQ(fs::file_size(fit), 10u);  // "# a table\n" untouched
  EXPECT_TRUE(fs::is_fifo(fifo));
}
