// granbeam-analyze: reads granbeam HDF5 files and writes gnuplot-readable tables
// (docs/analysis.md). One subcommand per analysis; bad input exits 2 with one line naming the file.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "analysis/coarse_grain.hpp"
#include "analysis/coordination.hpp"
#include "analysis/d2min.hpp"
#include "analysis/granbeam_file.hpp"
#include "analysis/pair_correlation.hpp"
#include "analysis/pairs.hpp"
#include "analysis/strength_fit.hpp"
#include "analysis/stress_strain.hpp"
#include "analysis/table.hpp"
#include "analysis/voronoi.hpp"
#include "sim/core/error.hpp"

using namespace granbeam;
using namespace granbeam::analysis;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

InputProvenance provenance(const GranbeamFile& f) {
  return {f.path(), f.config_sha256(), f.git_describe()};
}

void bounding_box(const std::vector<Vec3>& x, Vec3& lo, Vec3& hi) {
  lo = hi = x.at(0);
  for (const Vec3& p : x) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
}

struct StressStrainOptions {
  double filter_width = 5.0, epsilon_max = 0.002;
};

struct CurveResult {
  std::vector<double> epsilon, sigma;
  StiffnessFit stiffness;
  StrengthResult strength;
};

CurveResult analyse_curve(const GranbeamFile& f, const StressStrainOptions& o) {
  CurveResult c;
  c.epsilon = f.observable("epsilon").value;
  c.sigma = f.observable("sigma").value;
  if (c.epsilon.size() != c.sigma.size())
    throw InputError(f.path() + ": /observables/epsilon and /observables/sigma differ in length");
  try {
    c.stiffness = fit_stiffness(c.epsilon, c.sigma, o.epsilon_max);
  } catch (const std::invalid_argument& e) {
    throw InputError(f.path() + ": " + e.what());
  }
  c.strength = ultimate_strength(c.epsilon, c.sigma, o.filter_width, o.epsilon_max);
  return c;
}

void note_curve(Table& t, const CurveResult& c, const StressStrainOptions& o) {
  t.note("epsilon_max", o.epsilon_max, "1");
  t.note("filter_width", o.filter_width, "samples");
  t.note("E_b", c.stiffness.modulus, "Pa");
  t.note("E_b_stderr", c.stiffness.modulus_stderr, "Pa");
  t.note("E_b_intercept", c.stiffness.intercept, "Pa");
  t.note("Y_b", c.strength.found ? c.strength.strength : kNaN, "Pa");
  t.note("epsilon_Y", c.strength.found ? c.strength.strain : kNaN, "1");
}

int stress_strain(const std::string& in, const std::string& out, const std::string& summary,
                  const StressStrainOptions& o) {
  const GranbeamFile f(in);
  const CurveResult c = analyse_curve(f, o);
  Table t{"stress-strain", {}, {provenance(f)}, {}, {}};
  note_curve(t, c, o);
  t.columns = {{"epsilon", "1"},       {"sigma", "Pa"},           {"epsilon_smooth", "1"},
               {"sigma_smooth", "Pa"}, {"dsigma_depsilon", "Pa"}, {"d2sigma_depsilon2", "Pa"}};
  for (std::size_t k = 0; k < c.epsilon.size(); ++k)
    t.add_row({c.epsilon[k], c.sigma[k], c.strength.epsilon_smooth[k], c.strength.sigma_smooth[k],
               c.strength.slope[k], c.strength.curvature[k]});
  t.write(out);
  if (!summary.empty()) {
    Table s{"stress-strain summary", {}, {provenance(f)}, {}, {}};
    s.note("filter_width", o.filter_width, "samples");
    s.columns = {{"E_b", "Pa"},
                 {"E_b_stderr", "Pa"},
                 {"E_b_intercept", "Pa"},
                 {"Y_b", "Pa"},
                 {"epsilon_Y", "1"}};
    s.add_row({c.stiffness.modulus, c.stiffness.modulus_stderr, c.stiffness.intercept,
               c.strength.found ? c.strength.strength : kNaN,
               c.strength.found ? c.strength.strain : kNaN});
    s.write(summary);
  }
  return 0;
}

int friction_fit(const std::vector<std::string>& ins, const std::string& out,
                 const std::string& curve, const std::string& mu_key,
                 const StressStrainOptions& o) {
  Table t{
      "friction-fit", {}, {}, {{"mu_p", "1"}, {"E_b", "Pa"}, {"Y_b", "Pa"}, {"Y_b_fit", "Pa"}}, {}};
  std::vector<double> mu, yb, eb;
  for (const std::string& in : ins) {
    const GranbeamFile f(in);
    const CurveResult c = analyse_curve(f, o);
    if (!c.strength.found) throw InputError(in + ": no Y_b (no sigma'' sign change in the curve)");
    t.inputs.push_back(provenance(f));
    mu.push_back(f.config_number(mu_key)), eb.push_back(c.stiffness.modulus),
        yb.push_back(c.strength.strength);
  }
  ExponentialFit fit;
  try {
    fit = fit_exponential(mu, yb);
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("{}: {}", out, e.what()));
  }
  t.note("mu_key", mu_key);
  t.note("filter_width", o.filter_width, "samples");
  t.note("model", "Y_b = (Y0 - Yinf) exp(-a mu_p) + Yinf");
  t.note("Y0", fit.y0, "Pa");
  t.note("Y0_stderr", fit.y0_stderr, "Pa");
  t.note("Yinf", fit.y_inf, "Pa");
  t.note("Yinf_stderr", fit.y_inf_stderr, "Pa");
  t.note("a", fit.rate, "1");
  t.note("a_stderr", fit.rate_stderr, "1");
  t.note("rss", fit.rss, "Pa^2");
  for (std::size_t k = 0; k < mu.size(); ++k)
    t.add_row({mu[k], eb[k], yb[k], exponential_model(fit.y0, fit.y_inf, fit.rate, mu[k])});
  std::sort(t.rows.begin(), t.rows.end());
  t.write(out);
  if (!curve.empty()) {
    Table c{"friction-fit curve", t.notes, t.inputs, {{"mu_p", "1"}, {"Y_b_fit", "Pa"}}, {}};
    const auto [lo, hi] = std::minmax_element(mu.begin(), mu.end());
    for (int k = 0; k <= 200; ++k) {
      const double m = *lo + (*hi - *lo) * k / 200.0;
      c.add_row({m, exponential_model(fit.y0, fit.y_inf, fit.rate, m)});
    }
    c.write(curve);
  }
  return 0;
}

int coordination_cmd(const std::vector<std::string>& ins, const std::string& out, long frame,
                     const std::vector<std::string>& keys) {
  Table t{"coordination", {}, {}, {}, {}};
  for (const std::string& k : keys) t.columns.push_back({k, "config"});
  const std::vector<Column> cols = {
      {"particles", "1"},          {"contacts", "1"},      {"z", "1"},     {"rattlers", "1"},
      {"z_without_rattlers", "1"}, {"wall_contacts", "1"}, {"z_wall", "1"}};
  t.columns.insert(t.columns.end(), cols.begin(), cols.end());
  t.note("frame", std::to_string(frame));
  t.note("wall_contacts", "plane walls of the final state (frame -1 only); 0 otherwise");
  for (const std::string& in : ins) {
    const GranbeamFile f(in);
    const auto x = f.positions(frame);
    const auto r = f.radii(frame);
    std::vector<Vec3> pp, pn;
    if (f.frame_index(frame) + 1 == f.frame_count()) f.final_planes(pp, pn);
    const Coordination c =
        coordination(x.size(), find_contacts(x, r), plane_contact_counts(x, r, pp, pn));
    std::vector<double> row;
    for (const std::string& k : keys) row.push_back(f.config_number(k));
    const std::vector<double> vals = {
        double(c.particles),  double(c.contacts),      c.z,     double(c.rattlers),
        c.z_without_rattlers, double(c.wall_contacts), c.z_wall};
    row.insert(row.end(), vals.begin(), vals.end());
    t.add_row(row);
    t.inputs.push_back(provenance(f));
  }
  t.write(out);
  return 0;
}

int pair_correlation_cmd(const std::string& in, const std::string& out, long frame, double r_max_d,
                         int bins, double random_factor, unsigned long long seed) {
  const GranbeamFile f(in);
  const auto x = f.positions(frame);
  const double d = mean_diameter(f.radii(frame));
  Vec3 lo, hi;
  bounding_box(x, lo, hi);
  PairCorrelationOptions o{r_max_d * d, bins, random_factor, seed};
  PairCorrelation g;
  try {
    g = pair_correlation(x, lo, hi, o);
  } catch (const std::invalid_argument& e) {
    throw InputError(in + ": " + e.what());
  }
  Table t{"pair-correlation", {}, {provenance(f)}, {}, {}};
  t.note("frame", std::to_string(frame));
  t.note("d_mean", d, "m");
  t.note(
      "domain",
      fmt::format("bounding box of the centres [{:.6g},{:.6g}]x[{:.6g},{:.6g}]x[{:.6g},{:.6g}] m",
                  lo.x, hi.x, lo.y, hi.y, lo.z, hi.z));
  t.note("normalisation",
         fmt::format("data-random pair counts, {} uniform points, seed {}", g.random_points, seed));
  t.columns = {{"r", "m"},       {"r_over_d_mean", "1"}, {"g", "1"},
               {"g_error", "1"}, {"g_uncorrected", "1"}, {"pairs", "1"}};
  for (std::size_t b = 0; b < g.r.size(); ++b)
    t.add_row({g.r[b], g.r[b] / d, g.g[b], g.g_error[b], g.g_uncorrected[b], g.pairs[b]});
  t.write(out);
  return 0;
}

int d2min_cmd(const std::string& in, const std::string& out, long ref_frame, long frame,
              double cutoff_d, int min_contacts, const std::string& ac_out, double ac_r_max_d,
              int ac_bins) {
  const GranbeamFile f(in);
  const auto x0 = f.positions(ref_frame), x1 = f.positions(frame);
  const auto r0 = f.radii(ref_frame);
  const double d = mean_diameter(r0);
  const Coordination c = coordination(x0.size(), find_contacts(x0, r0), {});
  const D2minResult r = d2min(x0, x1, cutoff_d * d, c.contact_count, min_contacts);
  Table t{"d2min", {}, {provenance(f)}, {}, {}};
  t.note("reference_frame", fmt::format("{} (t = {:.10g} s)", ref_frame, f.frame_time(ref_frame)));
  t.note("frame", fmt::format("{} (t = {:.10g} s)", frame, f.frame_time(frame)));
  t.note("d_mean", d, "m");
  t.note("neighbour_cutoff", cutoff_d * d, "m");
  t.note("min_contacts", std::to_string(min_contacts));
  t.note("excluded_few_contacts", std::to_string(r.excluded_few_contacts));
  t.note("excluded_singular", std::to_string(r.excluded_singular));
  t.columns = {{"index", "1"},
               {"x", "m"},
               {"y", "m"},
               {"z", "m"},
               {"D2min", "m^2"},
               {"Dmin_over_d_mean", "1"},
               {"status", "0 ok|1 few contacts|2 singular"},
               {"neighbours", "1"}};
  std::vector<double> value(x0.size());
  std::vector<std::uint8_t> valid(x0.size());
  for (std::size_t i = 0; i < x0.size(); ++i) {
    const bool ok = r.status[i] == D2minStatus::ok;
    value[i] = std::sqrt(r.d2min[i]) / d, valid[i] = ok;
    t.add_row({double(i), x0[i].x, x0[i].y, x0[i].z, ok ? r.d2min[i] : kNaN, ok ? value[i] : kNaN,
               double(static_cast<int>(r.status[i])), double(r.neighbours[i])});
  }
  t.write(out);
  if (!ac_out.empty()) {
    const Autocorrelation a = autocorrelation(x0, value, valid, ac_r_max_d * d, ac_bins);
    Table s{"d2min autocorrelation",
            t.notes,
            t.inputs,
            {{"r", "m"}, {"r_over_d_mean", "1"}, {"C_over_C0", "1"}, {"particles", "1"}},
            {}};
    s.note("C0", a.c0, "1 (D_min/d_mean)^2");
    for (std::size_t b = 0; b < a.r.size(); ++b)
      s.add_row({a.r[b], a.r[b] / d, a.c[b], a.particles[b]});
    s.write(ac_out);
  }
  return 0;
}

int voronoi_cmd(const std::string& in, const std::string& out, long frame) {
  const GranbeamFile f(in);
  const auto x = f.positions(frame);
  const auto r = f.radii(frame);
  Vec3 lo, hi;
  bounding_box(x, lo, hi);
  const double rmax = *std::max_element(r.begin(), r.end());
  lo -= Vec3{rmax, rmax, rmax}, hi += Vec3{rmax, rmax, rmax};
  VoronoiVolumes v;
  try {
    v = radical_voronoi(x, r, lo, hi);
  } catch (const std::invalid_argument& e) {
    throw InputError(in + ": " + e.what());
  }
  Table t{"voronoi", {}, {provenance(f)}, {}, {}};
  t.note("frame", std::to_string(frame));
  t.note("container", "bounding box of the centres grown by the largest radius");
  t.note("container_volume", v.container_volume, "m^3");
  t.note("sum_cell_volumes", v.total_volume, "m^3");
  t.columns = {{"index", "1"},     {"x", "m"},          {"y", "m"},
               {"z", "m"},         {"radius", "m"},     {"cell_volume", "m^3"},
               {"phi_local", "1"}, {"on_boundary", "1"}};
  for (std::size_t i = 0; i < x.size(); ++i)
    t.add_row({double(i), x[i].x, x[i].y, x[i].z, r[i], v.cell_volume[i], v.volume_fraction[i],
               double(v.on_boundary[i])});
  t.write(out);
  return 0;
}

int displacement_cmd(const std::string& in, const std::string& out, long ref_frame, long frame,
                     double spacing_d, bool mass_weighted) {
  const GranbeamFile f(in);
  const auto x0 = f.positions(ref_frame), x1 = f.positions(frame);
  const auto r = f.radii(frame);
  const double d = mean_diameter(r);
  Vec3 lo, hi;
  bounding_box(x1, lo, hi);
  const Vec3 centre = 0.5 * (lo + hi);
  const auto u = centre_relative_displacement(x0, x1, centre);
  std::vector<double> w;
  if (mass_weighted)
    for (double ri : r) w.push_back(ri * ri * ri);  // equal density: mass ~ R^3
  const double h = spacing_d * d;
  std::vector<Vec3> q;
  for (double z = lo.z; z <= hi.z + 1e-12; z += h)
    for (double y = lo.y; y <= hi.y + 1e-12; y += h)
      for (double xx = lo.x; xx <= hi.x + 1e-12; xx += h) q.push_back({xx, y, z});
  const CoarseField c = coarse_grain(x1, u, w, q, d);
  Table t{"displacement", {}, {provenance(f)}, {}, {}};
  t.note("reference_frame", fmt::format("{} (t = {:.10g} s)", ref_frame, f.frame_time(ref_frame)));
  t.note("frame", fmt::format("{} (t = {:.10g} s)", frame, f.frame_time(frame)));
  t.note("kernel", fmt::format("Gaussian, w = d_mean = {:.6g} m, cut at 3w; {} weighted", d,
                               mass_weighted ? "mass" : "number"));
  t.note("centre", fmt::format("{:.10g} {:.10g} {:.10g} m", centre.x, centre.y, centre.z));
  t.columns = {{"x", "m"},
               {"y", "m"},
               {"z", "m"},
               {"dr_x", "m"},
               {"dr_y", "m"},
               {"dr_z", "m"},
               {"density", mass_weighted ? "m^3 m-3" : "m-3"}};
  for (std::size_t k = 0; k < q.size(); ++k)
    t.add_row({q[k].x, q[k].y, q[k].z, c.value[k].x, c.value[k].y, c.value[k].z, c.density[k]});
  t.write(out);
  return 0;
}

int analyze(int argc, char** argv) {
  CLI::App app{"granbeam-analyze: tables (.dat) from granbeam HDF5 files (docs/analysis.md)"};
  app.require_subcommand(1);
  StressStrainOptions sso;
  std::string in, out, summary, curve, ac_out, mu_key = "materials.grain.friction";
  std::vector<std::string> ins, keys;
  long frame = -1, ref_frame = 0;
  double r_max = 5.0, random_factor = 20.0, cutoff = 1.5, ac_r_max = 5.0, spacing = 1.0;
  int bins = 100, min_contacts = 3, ac_bins = 20;
  unsigned long long seed = 1;
  bool mass = false;
  auto filter = [&](CLI::App* s) {
    s->add_option("--filter-width", sso.filter_width, "Gaussian filter sd, samples")
        ->check(CLI::PositiveNumber);
    s->add_option("--epsilon-max", sso.epsilon_max, "E_b fit range and start of the Y_b search")
        ->check(CLI::PositiveNumber);
  };
  auto* ss = app.add_subcommand("stress-strain", "E_b and Y_b of one bending run");
  ss->add_option("--in", in, "bending HDF5 file")->required();
  ss->add_option("--out", out, "table of the curve and its derivatives")->required();
  ss->add_option("--summary", summary, "one-row table E_b, Y_b");
  filter(ss);
  auto* ff = app.add_subcommand("friction-fit", "Y_b(mu_p) exponential fit over several runs");
  ff->add_option("--in", ins, "bending HDF5 files")->required();
  ff->add_option("--out", out, "one row per run, fit parameters in the header")->required();
  ff->add_option("--curve", curve, "the fitted curve sampled in mu_p");
  ff->add_option("--mu-key", mu_key, "config key of the friction coefficient");
  filter(ff);
  auto* co = app.add_subcommand("coordination", "contact numbers of one frame per file");
  co->add_option("--in", ins, "HDF5 files")->required();
  co->add_option("--out", out, "one row per file")->required();
  co->add_option("--frame", frame, "frame (negative: from the end)");
  co->add_option("--key", keys, "config keys to add as leading columns");
  auto* pc = app.add_subcommand("pair-correlation", "g(r), boundary corrected");
  pc->add_option("--in", in, "HDF5 file")->required();
  pc->add_option("--out", out, "table")->required();
  pc->add_option("--frame", frame, "frame (negative: from the end)");
  pc->add_option("--r-max", r_max, "in mean diameters")->check(CLI::PositiveNumber);
  pc->add_option("--bins", bins)->check(CLI::PositiveNumber);
  pc->add_option("--random-factor", random_factor, "random points per particle")
      ->check(CLI::PositiveNumber);
  pc->add_option("--seed", seed);
  auto* dm = app.add_subcommand("d2min", "D2min per particle between two frames");
  dm->add_option("--in", in, "HDF5 file")->required();
  dm->add_option("--out", out, "per-particle table")->required();
  dm->add_option("--ref-frame", ref_frame, "reference frame");
  dm->add_option("--frame", frame, "deformed frame");
  dm->add_option("--cutoff", cutoff, "neighbour cutoff, mean diameters")
      ->check(CLI::PositiveNumber);
  dm->add_option("--min-contacts", min_contacts);
  dm->add_option("--autocorrelation", ac_out, "also write C(r)/C(0) of D_min");
  dm->add_option("--ac-r-max", ac_r_max, "in mean diameters")->check(CLI::PositiveNumber);
  dm->add_option("--ac-bins", ac_bins)->check(CLI::PositiveNumber);
  auto* vo = app.add_subcommand("voronoi", "radical Voronoi local volume fraction");
  vo->add_option("--in", in, "HDF5 file")->required();
  vo->add_option("--out", out, "per-particle table")->required();
  vo->add_option("--frame", frame, "frame (negative: from the end)");
  auto* di = app.add_subcommand("displacement", "coarse-grained displacement field");
  di->add_option("--in", in, "HDF5 file")->required();
  di->add_option("--out", out, "grid table")->required();
  di->add_option("--ref-frame", ref_frame, "earlier frame");
  di->add_option("--frame", frame, "later frame");
  di->add_option("--spacing", spacing, "grid spacing, mean diameters")->check(CLI::PositiveNumber);
  di->add_flag("--mass-weighted", mass, "weight by mass instead of number");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (ss->parsed()) return stress_strain(in, out, summary, sso);
  if (ff->parsed()) return friction_fit(ins, out, curve, mu_key, sso);
  if (co->parsed()) return coordination_cmd(ins, out, frame, keys);
  if (pc->parsed()) return pair_correlation_cmd(in, out, frame, r_max, bins, random_factor, seed);
  if (dm->parsed())
    return d2min_cmd(in, out, ref_frame, frame, cutoff, min_contacts, ac_out, ac_r_max, ac_bins);
  if (vo->parsed()) return voronoi_cmd(in, out, frame);
  return displacement_cmd(in, out, ref_frame, frame, spacing, mass);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return analyze(argc, argv);
  } catch (const InputError& e) {
    std::fprintf(stderr, "granbeam-analyze: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granbeam-analyze: %s\n", e.what());
    return 1;
  }
}
