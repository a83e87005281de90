// granbeam-analyze end to end, the bending-run analyses: force per contact, cyclic stress-strain,
// D_min in sigma windows, beam-property and strength-fit tables, provenance; synthetic files with
// known answers.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "analysis/strength_fit.hpp"
#include "tests/analysis/synthetic_files.hpp"

using namespace granbeam;
using namespace granbeam::test_support;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

TEST(GranbeamAnalyzeBending, ForcePerContact_AveragesEachSnapshotAndCountsUndefinedRatios) {
  const fs::path dir = scratch(), in = dir / "fpc.h5", out = dir / "fpc.dat";
  write_file(in, tanh_run(1.0));
  // Snapshot 0: F_n = 3, 4 (N), F_t = 4, 0; ratios 0.96 (at the limit), 0.2.
  // Snapshot 1: one contact with NaN ratio (mu F_n <= 0): F_n = -1, F_t = 0; one with ratio 0.95.
  // Snapshot 2: no contacts.
  std::vector<SnapshotRows> s(3);
  s[0] = {10, 1, 0.1, 1e-3, 5e3, {{0, 1}, {1, 2}}, {3.0, 4.0}, {4.0, 0.0}, {0.96, 0.2}};
  s[1] = {20, 2, 0.2, 2e-3, 9e3, {{0, 1}, {2, 3}}, {-1.0, 2.0}, {0.0, 1.0}, {kNaN, 0.95}};
  s[2] = {30, 3, 0.3, 3e-3, 1.2e4, {}, {}, {}, {}};
  write_contacts(in, 0.5, s);
  const auto r = run_command(
      cli(fmt::format("force-per-contact --in {} --out {}", in.string(), out.string())));
  ASSERT_EQ(r.code, 0) << r.output;
  const Dat d = read_dat(out);
  ASSERT_EQ(d.rows.size(), 3u);
  EXPECT_EQ(d.note("mu"), 0.5);
  EXPECT_NEAR(d.note("Y_b"), kYUnit, 1e-4 * kYUnit);  // from the run's own curve
  const auto& a = d.rows[0];
  EXPECT_EQ(a[0], 10.0);
  EXPECT_EQ(a[2], 1e-3);
  EXPECT_EQ(a[3], 5e3);
  EXPECT_EQ(a[4], 2.0);
  EXPECT_DOUBLE_EQ(a[5], (5.0 + 4.0) / 2);  // |F| = 5 and 4
  EXPECT_DOUBLE_EQ(a[6], 3.5);
  EXPECT_DOUBLE_EQ(a[7], 2.0);
  EXPECT_DOUBLE_EQ(a[8], 0.5);  // one of two at >= 0.95
  EXPECT_EQ(a[10], 0.0);
  const auto& b = d.rows[1];
  EXPECT_NEAR(b[5], (1.0 + std::sqrt(5.0)) / 2, 1e-9);  // written with 10 digits
  EXPECT_DOUBLE_EQ(b[6], 0.5);
  EXPECT_DOUBLE_EQ(b[8], 0.5);  // the NaN ratio is not at the limit; 0.95 is
  EXPECT_EQ(b[10], 1.0);
  EXPECT_EQ(d.rows[2][4], 0.0);
  EXPECT_TRUE(std::isnan(d.rows[2][5]));
  EXPECT_TRUE(d.has("undefined_coulomb_ratio_total = 1 contacts"));
}

TEST(GranbeamAnalyzeBending, ForcePerContact_WithoutSnapshotsFailsNamingTheFile) {
  const fs::path dir = scratch(), in = dir / "nofpc.h5", out = dir / "nofpc.dat";
  write_file(in, tanh_run(1.0));
  const auto r = run_command(
      cli(fmt::format("force-per-contact --in {} --out {}", in.string(), out.string())));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(in.string() + ": has no contact snapshots"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(GranbeamAnalyzeBending, StressStrain_OfCyclicRun_FitsTheFirstLoadingBranchOnly) {
  // Up to 0.002 with slope 5 MPa, down with slope 8 MPa, up again: E_b must be the first slope
  // (exact for a linear branch), and every sample stays in the raw curve.
  const fs::path dir = scratch(), in = dir / "cyc.h5", out = dir / "cyc.dat";
  Synthetic s;
  std::vector<double> dir_obs;
  double sigma = 0.0;
  for (int k = 0; k <= 60; ++k) {
    const int phase = k <= 20 ? 0 : (k <= 40 ? 1 : 2);
    const double e = (phase == 0 ? k : (phase == 1 ? 40 - k : k - 40)) * 1e-4;
    if (k > 0) sigma += (phase == 1 ? -8e6 : 5e6) * 1e-4;
    s.epsilon.push_back(e), s.sigma.push_back(sigma + (phase == 0 ? 0.0 : 0.0));
    dir_obs.push_back(phase == 1 ? -1.0 : 1.0);
  }
  s.observables["loading_direction"] = dir_obs;
  write_file(in, s);
  const auto r =
      run_command(cli(fmt::format("stress-strain --in {} --out {}", in.string(), out.string())));
  ASSERT_EQ(r.code, 0) << r.output;
  const Dat d = read_dat(out);
  ASSERT_EQ(d.rows.size(), 61u);
  EXPECT_NEAR(d.note("E_b"), 5e6, 1e-6 * 5e6);
  EXPECT_TRUE(d.has("first_loading_branch = 21 samples"));
  EXPECT_EQ(d.rows[30][6], -1.0);
  EXPECT_TRUE(std::isnan(d.rows[30][3]));  // derived columns only on the first branch
  EXPECT_DOUBLE_EQ(d.rows[30][1], s.sigma[30]);
}

TEST(GranbeamAnalyzeBending, D2minWindows_DisplacedParticleAndAffineFrames) {
  // 6x6x6 lattice; frames every 1e-4 of nominal strain (bend.output_strain in the stored beam
  // config), increment 2e-4 -> pairs (0, 2) and (2, 4). Frame 2 moves one interior particle by
  // delta (its neighbourhood is centrosymmetric: D2min = |delta|^2); frame 4 is frame 2 translated
  // (affine: D2min = 0 for everyone). Sigma puts pair (0, 2) in window 0 and (2, 4) in window 1.
  const fs::path dir = scratch(), in = dir / "dw.h5";
  const double a = 1e-3;
  Synthetic s;
  const auto x0 = cubic(6, a);
  auto x2 = x0;
  const std::size_t p = 2 * 36 + 2 * 6 + 2;  // (2, 2, 2)
  const Vec3 delta{2e-5, 1e-5, -3e-5};
  x2[p] += delta;
  auto x4 = x2;
  for (Vec3& q : x4) q += Vec3{1e-4, -2e-4, 5e-5};
  s.frames = {x0, x0, x2, x2, x4};
  s.radius.assign(x0.size(), 0.5 * a * (1 + 1e-9));
  s.frame_dt = s.observable_dt = 0.1;
  s.epsilon = {0, 1e-4, 2e-4, 3e-4, 4e-4};
  s.sigma = {0, 10e3, 20e3, 30e3, 40e3};
  s.config_effective = "materials.grain.friction = 0.6\nmaterials.grain.youngs_modulus = 1e8\n";
  s.config_toml = "[stage]\nbeam_config = '''\n[bend]\noutput_strain = 1e-4\n'''\n";
  write_file(in, s);
  const fs::path mean = dir / "dw_mean.dat", height = dir / "dw_height.dat", ac = dir / "dw_ac.dat",
                 phi = dir / "dw_phi.dat";
  const auto r = run_command(cli(
      fmt::format("d2min-windows --in {} --mean {} --height {} --autocorrelation {} --local-phi {} "
                  "--strain-increment 2e-4 --window 25e3 --height-bins 6 --slab-width 1",
                  in.string(), mean.string(), height.string(), ac.string(), phi.string())));
  ASSERT_EQ(r.code, 0) << r.output;
  const Dat m = read_dat(mean);
  ASSERT_EQ(m.rows.size(), 2u);
  EXPECT_EQ(m.rows[0][0], 0.0);
  EXPECT_EQ(m.rows[0][1], 2.0);
  EXPECT_DOUBLE_EQ(m.rows[0][3], 10e3);  // mean sigma of frames 0 and 2
  EXPECT_EQ(m.rows[0][4], 0.0);
  EXPECT_EQ(m.rows[1][4], 1.0);           // sigma 30 kPa
  EXPECT_NEAR(m.rows[1][5], 0.0, 1e-12);  // affine: no non-affine motion
  EXPECT_EQ(m.rows[0][9], 216.0);         // every particle has >= 3 contacts
  EXPECT_EQ(m.note("mu_p"), 0.6);
  EXPECT_TRUE(m.has("strain_increment = 2 frames"));
  const Dat h = read_dat(height);
  ASSERT_EQ(h.rows.size(), 12u);  // 2 windows x 6 bins
  // Layers z = 0..5a, faces at -a/2 and 5.5a: xi = (z - 2.5a) / 3a, one layer per bin.
  double top = 0, bottom = 0;
  for (std::size_t k = 0; k < 6; ++k) (h.rows[k][5] > 0 ? top : bottom) += h.rows[k][8];
  EXPECT_EQ(top, 108.0);
  EXPECT_EQ(bottom, 108.0);
  for (std::size_t k = 0; k < 6; ++k) EXPECT_EQ(h.rows[k][8], 36.0) << k;
  EXPECT_NEAR(h.rows[5][6], 2.5 * a, 1e-12);  // mean h of the top layer
  for (std::size_t k = 6; k < 12; ++k) EXPECT_NEAR(h.rows[k][7], 0.0, 1e-12);
  const Dat v = read_dat(phi);
  bool found = false;
  for (const auto& row : v.rows)
    if (row[0] == 0.0 && row[4] == double(p)) {
      found = true;
      EXPECT_NEAR(row[5], std::sqrt(norm2(delta)) / a, 1e-9);
      EXPECT_EQ(row[3], 0.0);  // z = 2a is below the mid-plane 2.5a
    }
  EXPECT_TRUE(found);
  EXPECT_TRUE(std::isnan(v.rows[0][2]));  // no Y_b in a linear curve: regime unknown
  const Dat c = read_dat(ac);
  EXPECT_FALSE(c.rows.empty());
  // --at-sigma: of the pairs (k, k + 2), (1, 3) has the mean sigma (20 kPa) nearest 21 kPa.
  const fs::path one = dir / "dw_at.dat", disp = dir / "dw_disp.dat";
  auto q =
      run_command(cli(fmt::format("d2min --in {} --out {} --at-sigma 21e3 --strain-increment 2e-4",
                                  in.string(), one.string())));
  ASSERT_EQ(q.code, 0) << q.output;
  const Dat o = read_dat(one);
  EXPECT_TRUE(o.has("# reference_frame = 1 (")) << o.header[2];
  EXPECT_TRUE(o.has("# frame = 3 ("));
  EXPECT_NEAR(o.rows[p][4], norm2(delta), 1e-9 * norm2(delta));  // frame 3 holds the displaced one
  q = run_command(
      cli(fmt::format("displacement --in {} --out {} --at-sigma 35e3 --strain-increment 2e-4",
                      in.string(), disp.string())));
  ASSERT_EQ(q.code, 0) << q.output;
  EXPECT_TRUE(read_dat(disp).has("# reference_frame = 2 ("));  // pair (2, 4): 30 kPa
}

TEST(GranbeamAnalyzeBending, BeamPropertiesAndStrengthTable_FromSixRuns) {
  const fs::path dir = scratch();
  const double y0 = 40e3, yinf = 120e3, rate = 4.0;
  std::vector<std::string> ins;
  for (int k = 0; k < 6; ++k) {
    const double mu = 0.1 + 0.15 * k;
    Synthetic s = tanh_run(analysis::exponential_model(y0, yinf, rate, mu) / kYUnit);
    s.config_effective =
        fmt::format("materials.grain.friction = {}\nmaterials.grain.youngs_modulus = 1e7\n", mu);
    s.config_toml = fmt::format(
        "[stage]\nbeam_config = '''\n[grains]\nmu_init = {}\nphi_init = 0.5\n[jam]\n"
        "dp_target = 9e4\n'''\n",
        mu);
    s.frames = {cubic(5, 1e-3)};
    s.radius.assign(125, 0.5e-3 * (1 + 1e-9));
    s.observables["volume_fraction"].assign(s.epsilon.size(), 0.6 + 0.01 * k);
    s.sha = fmt::format("sha{}", k);
    const fs::path c = dir / fmt::format("A_E10_mu{}", mu);
    fs::create_directories(c);
    write_file(c / "bending.h5", s);
    ins.push_back((c / "bending.h5").string());
  }
  std::string list;
  for (const auto& i : ins) list += " " + i;
  const fs::path dat = dir / "bp.dat", md = dir / "bp.md", tex = dir / "bp.tex";
  auto r = run_command(cli(fmt::format("beam-properties --in{} --out {} --markdown {} --latex {}",
                                       list, dat.string(), md.string(), tex.string())));
  ASSERT_EQ(r.code, 0) << r.output;
  const Dat d = read_dat(dat);
  ASSERT_EQ(d.rows.size(), 6u);
  for (int k = 0; k < 6; ++k) {
    const auto& row = d.rows[std::size_t(k)];
    EXPECT_EQ(row[0], 1e7);
    EXPECT_NEAR(row[1], 0.1 + 0.15 * k, 1e-12);  // mu_init from the stored beam config
    EXPECT_EQ(row[3], 0.5);
    EXPECT_EQ(row[4], 9e4);
    const double yb = analysis::exponential_model(y0, yinf, rate, 0.1 + 0.15 * k);
    EXPECT_NEAR(row[7], yb, 1e-4 * yb);
    EXPECT_NEAR(row[8], 0.6 + 0.01 * k, 1e-12);
    EXPECT_DOUBLE_EQ(row[9], 4.8);  // 300 bonds among 125 lattice sites
  }
  const std::string mdt = slurp(md), text = slurp(tex);
  EXPECT_NE(mdt.find("| A_E10_mu0.1 | 10 | 0.1 | 0.1 | 0.5 | 90 |"), std::string::npos) << mdt;
  EXPECT_NE(mdt.find("config_sha256=sha5"), std::string::npos);
  EXPECT_NE(text.find("\\begin{tabular}"), std::string::npos);
  EXPECT_NE(text.find("% input " + ins[0] + " config_sha256=sha0"), std::string::npos);

  const fs::path fit = dir / "fit_A.dat", smd = dir / "s.md", stex = dir / "s.tex";
  r = run_command(cli(fmt::format("friction-fit --label A --in{} --out {}", list, fit.string())));
  ASSERT_EQ(r.code, 0) << r.output;
  const Dat fd = read_dat(fit);
  EXPECT_EQ(fd.note("E_p"), 1e7);
  r = run_command(cli(fmt::format("strength-table --in {} --markdown {} --latex {}", fit.string(),
                                  smd.string(), stex.string())));
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string st = slurp(smd);
  // The table shows the fit's values in kPa with two decimals.
  EXPECT_NE(st.find(fmt::format("| 10 | A | {:.2f} \u00b1 {:.2f} | {:.2f} \u00b1 {:.2f} |",
                                fd.note("Y0") / 1e3, fd.note("Y0_stderr") / 1e3,
                                fd.note("Yinf") / 1e3, fd.note("Yinf_stderr") / 1e3)),
            std::string::npos)
      << st;
  EXPECT_NEAR(fd.note("Y0"), y0, 2e-3 * y0);
  EXPECT_NE(slurp(stex).find("$\\pm$"), std::string::npos);
}

TEST(GranbeamAnalyzeBending, FrictionFit_WithTooFewStrengths_WritesNaNParametersAndWhy) {
  const fs::path dir = scratch();
  std::string list;
  for (int k = 0; k < 2; ++k) {
    Synthetic s = tanh_run(1.0 + k);
    s.config_effective = fmt::format("materials.grain.friction = {}\n", 0.3 * (k + 1));
    const fs::path p = dir / fmt::format("few{}.h5", k);
    write_file(p, s);
    list += " " + p.string();
  }
  const fs::path fit = dir / "few.dat";
  const auto r = run_command(cli(fmt::format("friction-fit --in{} --out {}", list, fit.string())));
  ASSERT_EQ(r.code, 0) << r.output;
  const Dat d = read_dat(fit);
  EXPECT_TRUE(std::isnan(d.note("Y0")));
  EXPECT_TRUE(d.has("# Y0 = NaN Pa"));  // spelled as in the rows, for gnuplot and awk
  EXPECT_TRUE(d.has("fit_status = not fitted: 2 of 2 runs have a Y_b"));
  EXPECT_EQ(d.rows.size(), 2u);
}

TEST(GranbeamAnalyzeBending, Provenance_SumsWallAndCpuSeconds) {
  const fs::path dir = scratch();
  std::string list;
  for (int k = 0; k < 3; ++k) {
    Synthetic s;
    s.provenance = {{"wall_time", 1.5 * (k + 1)}, {"cpu_time", 2.0 * (k + 1)}, {"steps", 100.0}};
    s.sha = fmt::format("h{}", k);
    const fs::path p = dir / fmt::format("prov{}.h5", k);
    write_file(p, s);
    list += " " + p.string();
  }
  fs::remove(dir / "prov_link.h5");
  fs::create_symlink(dir / "prov0.h5", dir / "prov_link.h5");
  list += " " + (dir / "prov_link.h5").string();  // the same run file under another name
  const fs::path out = dir / "prov.dat";
  const auto r = run_command(cli(fmt::format("provenance --in{} --out {}", list, out.string())));
  ASSERT_EQ(r.code, 0) << r.output;
  const Dat d = read_dat(out);
  ASSERT_EQ(d.rows.size(), 3u);
  EXPECT_DOUBLE_EQ(d.note("total_wall_time"), 9.0);
  EXPECT_DOUBLE_EQ(d.note("total_cpu_time"), 12.0);
  EXPECT_TRUE(d.has("config_sha256=h2"));
  EXPECT_TRUE(d.has("duplicates_skipped = 1"));
  EXPECT_TRUE(std::isnan(d.rows[0][3]));  // no threads attribute
}
