// granbeam-analyze: reads granbeam HDF5 files and writes gnuplot-readable tables
// (docs/analysis.md). One subcommand per analysis; bad input exits 2 with one line naming the file.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "analysis/argument_checks.hpp"
#include "analysis/coarse_grain.hpp"
#include "analysis/contact_snapshots.hpp"
#include "analysis/coordination.hpp"
#include "analysis/d2min.hpp"
#include "analysis/granbeam_file.hpp"
#include "analysis/pair_correlation.hpp"
#include "analysis/pairs.hpp"
#include "analysis/paper_table.hpp"
#include "analysis/strength_fit.hpp"
#include "analysis/stress_strain.hpp"
#include "analysis/table.hpp"
#include "analysis/voronoi.hpp"
#include "analysis/windows.hpp"
#include "sim/core/error.hpp"
#include "sim/io/schema.hpp"

using namespace granbeam;
using namespace granbeam::analysis;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

InputProvenance provenance(const GranbeamFile& f) {
  return {f.path(), f.config_sha256(), f.git_describe(), f.status()};
}

void bounding_box(const std::vector<Vec3>& x, Vec3& lo, Vec3& hi) {
  lo = hi = x.at(0);
  for (const Vec3& p : x) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
}

// filter_strain: the Y_b filter's standard deviation as a strain (docs/physics.md, "Bending:
// loading and the strength rule"); epsilon_max: the E_b fit range and start of the Y_b search.
struct StressStrainOptions {
  double filter_strain = 2.0e-3, epsilon_max = 0.002;
};

struct CurveResult {
  std::vector<double> epsilon, sigma;  // the whole curve as recorded
  std::vector<double> direction;       // loading_direction (+1 loading, -1 unloading)
  std::size_t branch = 0;              // samples of the first loading branch
  StiffnessFit stiffness;              // of the first loading branch
  StrengthResult strength;             // of the first loading branch
};

// E_b and Y_b come from the first loading branch: the samples before the first negative
// /observables/loading_direction (a cyclic run); the whole curve when there is no such observable.
CurveResult analyse_curve(const GranbeamFile& f, const StressStrainOptions& o) {
  CurveResult c;
  c.epsilon = f.observable("epsilon").value;
  c.sigma = f.observable("sigma").value;
  if (c.epsilon.size() != c.sigma.size())
    throw InputError(fmt::format("{}: {} and {} differ in length", f.path(),
                                 schema::observable("epsilon"), schema::observable("sigma")));
  c.direction.assign(c.epsilon.size(), 1.0);
  if (f.has_observable("loading_direction")) {
    c.direction = f.observable("loading_direction").value;
    if (c.direction.size() != c.epsilon.size())
      throw InputError(fmt::format("{}: {} and epsilon differ in length", f.path(),
                                   schema::observable("loading_direction")));
  }
  c.branch = static_cast<std::size_t>(
      std::find_if(c.direction.begin(), c.direction.end(), [](double d) { return d < 0.0; }) -
      c.direction.begin());
  const std::vector<double> e(c.epsilon.begin(), c.epsilon.begin() + long(c.branch)),
      g(c.sigma.begin(), c.sigma.begin() + long(c.branch));
  try {
    c.stiffness = fit_stiffness(e, g, o.epsilon_max);
  } catch (const std::invalid_argument& ex) {
    throw InputError(f.path() + ": " + ex.what());
  }
  c.strength = ultimate_strength(e, g, o.filter_strain, o.epsilon_max);
  return c;
}

// Y_b or NaN; epsilon_Y or NaN.
double yb_of(const CurveResult& c) {
  return c.strength.found ? c.strength.strength : kNaN;
}
double eps_y_of(const CurveResult& c) {
  return c.strength.found ? c.strength.strain : kNaN;
}

// A config number or NaN where the key is in neither the scene nor the beam config.
double optional_number(const GranbeamFile& f, const std::string& key) {
  try {
    return f.config_number(key);
  } catch (const InputError&) {
    return kNaN;
  }
}

void note_curve(Table& t, const CurveResult& c, const StressStrainOptions& o) {
  t.note("epsilon_max", o.epsilon_max, "1");
  t.note("filter_strain", o.filter_strain, "1");
  t.note("filter_width", c.strength.filter_width, "samples");
  t.note("Y_b_wiggles",
         std::to_string(c.strength.wiggles) + " sign changes of sigma'' that did not persist");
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
  t.note("first_loading_branch", std::to_string(c.branch) + " samples (E_b and Y_b from these)");
  t.columns = {{"epsilon", "1"},          {"sigma", "Pa"},           {"epsilon_smooth", "1"},
               {"sigma_smooth", "Pa"},    {"dsigma_depsilon", "Pa"}, {"d2sigma_depsilon2", "Pa"},
               {"loading_direction", "1"}};
  for (std::size_t k = 0; k < c.epsilon.size(); ++k) {
    const bool b = k < c.branch;
    t.add_row({c.epsilon[k], c.sigma[k], b ? c.strength.epsilon_smooth[k] : kNaN,
               b ? c.strength.sigma_smooth[k] : kNaN, b ? c.strength.slope[k] : kNaN,
               b ? c.strength.curvature[k] : kNaN, c.direction[k]});
  }
  t.write(out);
  if (!summary.empty()) {
    Table s{"stress-strain summary", {}, {provenance(f)}, {}, {}};
    s.note("filter_strain", o.filter_strain, "1");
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
                 const std::string& curve, const std::string& mu_key, const std::string& label,
                 const StressStrainOptions& o) {
  Table t{
      "friction-fit", {}, {}, {{"mu_p", "1"}, {"E_b", "Pa"}, {"Y_b", "Pa"}, {"Y_b_fit", "Pa"}}, {}};
  std::vector<double> mu, yb, eb, mu_all, yb_all, eb_all;
  double e_p = kNaN;
  for (const std::string& in : ins) {
    const GranbeamFile f(in);
    const CurveResult c = analyse_curve(f, o);
    t.inputs.push_back(provenance(f));
    const double e = optional_number(f, "materials.grain.youngs_modulus");
    if (t.inputs.size() == 1)
      e_p = e;
    else if (!(e == e_p))
      e_p = kNaN;  // mixed particle stiffness: reported as NaN
    mu_all.push_back(f.config_number(mu_key)), eb_all.push_back(c.stiffness.modulus),
        yb_all.push_back(yb_of(c));
    if (c.strength.found)
      mu.push_back(mu_all.back()), eb.push_back(eb_all.back()), yb.push_back(yb_all.back());
  }
  ExponentialFit fit;
  std::string status = "ok";
  try {
    fit = fit_exponential(mu, yb);
  } catch (const std::invalid_argument& e) {
    status =
        fmt::format("not fitted: {} of {} runs have a Y_b ({})", mu.size(), ins.size(), e.what());
    fit.y0 = fit.y_inf = fit.rate = fit.y0_stderr = fit.y_inf_stderr = fit.rate_stderr = fit.rss =
        kNaN;
  }
  // A step (the decay completes between the two smallest mu_p): the curve drawn is the fitted
  // step, but the table reports a's lower bound, and Y0 only where the first point is at mu_p = 0.
  ExponentialFit reported = fit;
  if (status == "ok" && !fit.rate_resolved) {
    status = fmt::format(
        "decay not resolved: Y_b steps between mu_p = {:g} and {:g}, so a > {:.3g} (ln 100 / "
        "step) and Y0 {}",
        fit.mu_first, fit.mu_second, fit.rate_lower_bound,
        fit.mu_first == 0.0 ? "is the value at mu_p = 0" : "(at mu_p = 0) is not measured");
    reported.rate = reported.rate_stderr = reported.y0_stderr = kNaN;
    if (fit.mu_first != 0.0) reported.y0 = kNaN;
  }
  if (!label.empty()) t.note("label", label);
  t.note("E_p", e_p, "Pa");
  t.note("mu_key", mu_key);
  t.note("filter_strain", o.filter_strain, "1");
  t.note("model", "Y_b = (Y0 - Yinf) exp(-a mu_p) + Yinf");
  t.note("fit_status", status);
  t.note("runs_with_Y_b", std::to_string(mu.size()));
  t.note("Y0", reported.y0, "Pa");
  t.note("Y0_stderr", reported.y0_stderr, "Pa");
  t.note("Yinf", reported.y_inf, "Pa");
  t.note("Yinf_stderr", reported.y_inf_stderr, "Pa");
  t.note("a", reported.rate, "1");
  t.note("a_stderr", reported.rate_stderr, "1");
  t.note("a_lower_bound", fit.rate_resolved ? kNaN : fit.rate_lower_bound, "1");
  t.note("rss", fit.rss, "Pa^2");
  for (std::size_t k = 0; k < mu_all.size(); ++k)
    t.add_row({mu_all[k], eb_all[k], yb_all[k],
               exponential_model(fit.y0, fit.y_inf, fit.rate, mu_all[k])});
  std::sort(t.rows.begin(), t.rows.end());
  t.write(out);
  if (!curve.empty()) {
    Table c{"friction-fit curve", t.notes, t.inputs, {{"mu_p", "1"}, {"Y_b_fit", "Pa"}}, {}};
    const auto [lo, hi] = std::minmax_element(mu_all.begin(), mu_all.end());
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
  t.note("wall_contacts",
         "grain-membrane (local minima of the distance, as the engine) and grain-plane contacts "
         "of the final state (frame -1 only); 0 otherwise");
  for (const std::string& in : ins) {
    const GranbeamFile f(in);
    const auto x = f.positions(frame);
    const auto r = f.radii(frame);
    std::vector<Vec3> pp, pn, mv;
    std::vector<std::array<std::uint32_t, 3>> mt;
    if (f.frame_index(frame) + 1 == f.frame_count()) {
      f.final_planes(pp, pn);
      f.final_membrane(mv, mt);
    }
    std::vector<int> walls = plane_contact_counts(x, r, pp, pn);
    const std::vector<int> membrane = membrane_contact_counts(x, r, mv, mt);
    for (std::size_t k = 0; k < walls.size(); ++k) walls[k] += membrane[k];
    const Coordination c = coordination(x.size(), find_contacts(x, r), walls);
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
  PaperPairCorrelation gp;
  try {
    g = pair_correlation(x, lo, hi, o);
    gp = paper_pair_correlation(x, f.radii(frame), r_max_d * d, bins);
  } catch (const std::invalid_argument& e) {
    throw InputError(in + ": " + e.what());
  }
  Table t{"pair-correlation", {}, {provenance(f)}, {}, {}};
  t.note("frame", std::to_string(frame));
  t.note("d_mean", d, "m");
  // The preparation parameters of the packing (figure legends; NaN where the beam config has
  // none).
  t.note("phi_init", optional_number(f, "grains.phi_init"), "1");
  t.note("dp", optional_number(f, "jam.dp_target"), "Pa");
  t.note("mu_init", optional_number(f, "grains.mu_init"), "1");
  t.note(
      "domain",
      fmt::format("bounding box of the centres [{:.6g},{:.6g}]x[{:.6g},{:.6g}]x[{:.6g},{:.6g}] m",
                  lo.x, hi.x, lo.y, hi.y, lo.z, hi.z));
  t.note("g",
         fmt::format("the paper's: <n_i(r)> / (4 pi (r / r_mean)^2), n_i(r) = grains whose body "
                     "the sphere of radius r about grain i cuts, mean over all {} grains, "
                     "r_mean = {:.6g} m; no boundary correction",
                     gp.centres, gp.r_mean));
  t.note("g_centres", fmt::format("centres in shells, normalised by data-random pair counts, {} "
                                  "uniform points, seed {}",
                                  g.random_points, seed));
  t.columns = {{"r", "m"},
               {"r_over_d_mean", "1"},
               {"g", "1 (the paper's definition)"},
               {"n_mean", "1 (grains cut by the sphere)"},
               {"g_centres", "1 (centre shells, boundary corrected)"},
               {"g_centres_error", "1"},
               {"g_centres_uncorrected", "1"},
               {"pairs", "1"}};
  for (std::size_t b = 0; b < g.r.size(); ++b)
    t.add_row({g.r[b], g.r[b] / d, gp.g[b], gp.n_mean[b], g.g[b], g.g_error[b], g.g_uncorrected[b],
               g.pairs[b]});
  t.write(out);
  return 0;
}

// Value of an observable series at the sample nearest in time to t.
double at_time(const Series& s, double t) {
  if (s.time.empty()) return kNaN;
  std::size_t best = 0;
  for (std::size_t k = 1; k < s.time.size(); ++k)
    if (std::abs(s.time[k] - t) < std::abs(s.time[best] - t)) best = k;
  return s.value[best];
}

// --at-sigma: the frame pair (k, k + stride), stride frames = the strain increment (see
// d2min-windows), whose mean sigma is nearest `at_sigma`, among pairs in the first loading branch.
// Sets ref_frame and frame; a NaN at_sigma leaves them.
void pick_pair(const GranbeamFile& f, double at_sigma, double increment, long& ref_frame,
               long& frame) {
  if (std::isnan(at_sigma)) return;
  const Series eps = f.observable("epsilon"), sig = f.observable("sigma");
  const Series dir =
      f.has_observable("loading_direction") ? f.observable("loading_direction") : Series{};
  double frame_strain = optional_number(f, "bend.output_strain");
  if (std::isnan(frame_strain)) frame_strain = 1e-4;
  std::size_t stride = 0;
  try {
    stride = frame_stride(frame_strain, increment);
  } catch (const std::invalid_argument& e) {
    throw InputError(f.path() + ": " + e.what());
  }
  const std::vector<double> times = f.frame_times();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + stride < times.size(); ++k) {
    if (!dir.value.empty() && at_time(dir, times[k + stride]) < 0.0) break;
    const double s = 0.5 * (at_time(sig, times[k]) + at_time(sig, times[k + stride]));
    if (std::abs(s - at_sigma) < best)
      best = std::abs(s - at_sigma), ref_frame = long(k), frame = long(k + stride);
  }
  if (!std::isfinite(best)) throw InputError(f.path() + ": fewer frames than one strain increment");
}

int d2min_cmd(const std::string& in, const std::string& out, long ref_frame, long frame,
              double cutoff_d, int min_contacts, const std::string& ac_out, double ac_r_max_d,
              int ac_bins, double at_sigma, double increment) {
  const GranbeamFile f(in);
  pick_pair(f, at_sigma, increment, ref_frame, frame);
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

// Radical Voronoi cells of one frame, bounded by that frame's membrane (docs/physics.md); files
// without membrane frames: the centres' bounding box grown by the largest radius. `container`
// says which.
VoronoiVolumes frame_voronoi(const GranbeamFile& f, long frame, std::string& container) {
  const auto x = f.positions(frame);
  const auto r = f.radii(frame);
  std::vector<Vec3> mv;
  std::vector<std::array<std::uint32_t, 3>> mt;
  try {
    if (f.membrane_frame(frame, mv, mt)) {
      const double reach = 1.5 * mean_diameter(r);
      container = fmt::format(
          "the membrane of the frame: each cell cut by the membrane's local supporting planes "
          "(smoothed normal and outermost vertex within {:.6g} m = 1.5 d_mean) of the triangles "
          "within that distance of its centre",
          reach);
      return radical_voronoi_in_membrane(x, r, mv, mt, reach, reach);
    }
    Vec3 lo, hi;
    bounding_box(x, lo, hi);
    const double rmax = *std::max_element(r.begin(), r.end());
    lo -= Vec3{rmax, rmax, rmax}, hi += Vec3{rmax, rmax, rmax};
    container = "no membrane frames: bounding box of the centres grown by the largest radius";
    return radical_voronoi(x, r, lo, hi);
  } catch (const std::invalid_argument& e) {
    throw InputError(f.path() + ": " + e.what());
  }
}

int voronoi_cmd(const std::string& in, const std::string& out, long frame) {
  const GranbeamFile f(in);
  const auto x = f.positions(frame);
  const auto r = f.radii(frame);
  std::string container;
  const VoronoiVolumes v = frame_voronoi(f, frame, container);
  double phi_sum = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!v.on_boundary[i]) phi_sum += v.volume_fraction[i];
  const std::size_t interior = x.size() - v.boundary_cells;
  Table t{"voronoi", {}, {provenance(f)}, {}, {}};
  t.note("frame", std::to_string(frame));
  t.note("container", container);
  t.note("container_volume", v.container_volume, "m^3");
  t.note("sum_cell_volumes", v.total_volume, "m^3");
  t.note("boundary_cells",
         std::to_string(v.boundary_cells) +
             " (a face on the membrane or the box; left out of phi_interior_mean)");
  t.note("box_cells", std::to_string(v.box_cells) + " (reaching the container box)");
  t.note("phi_interior_mean", interior > 0 ? phi_sum / double(interior) : kNaN, "1");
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
                     double spacing_d, bool mass_weighted, double at_sigma, double increment) {
  const GranbeamFile f(in);
  pick_pair(f, at_sigma, increment, ref_frame, frame);
  const auto x0 = f.positions(ref_frame), x1 = f.positions(frame);
  const auto r = f.radii(frame);
  const double d = mean_diameter(r);
  Vec3 lo, hi;
  bounding_box(x1, lo, hi);
  // The beam's midspan point in the reference frame (docs/physics.md): x = L/2, y = 0 and the
  // mid-height of the grains at x = L/2, wherever the deflection has taken them; L from the beam
  // config, docs/beam-format.md's default where it is unset.
  double length = optional_number(f, "beam.length");
  const bool length_set = !std::isnan(length);
  if (!length_set) length = 0.40;
  Vec3 centre, motion;
  std::string centre_source = length_set ? "" : " (beam.length unset: its default)";
  try {
    centre = beam_midspan_centre(x0, length, d);
    motion = beam_motion_at(x0, x1, centre, d);
  } catch (const std::invalid_argument&) {
    if (length_set)
      throw InputError(
          in + ": no grain within d_mean of x = L/2 = " + fmt::format("{:.6g}", 0.5 * length) +
          " m in frame " + std::to_string(ref_frame));
    // Not a beam of the stages (no beam config): the reference frame's bounding-box centre.
    Vec3 rlo, rhi;
    bounding_box(x0, rlo, rhi);
    centre = 0.5 * (rlo + rhi), length = rhi.x - rlo.x;
    centre_source =
        " (no beam config and no grain near x = 0.2 m: the centre of the reference "
        "frame's bounding box)";
    try {
      motion = beam_motion_at(x0, x1, centre, d);
    } catch (const std::invalid_argument& e) {
      throw InputError(in + ": " + e.what());
    }
  }
  const auto u = centre_relative_displacement(x0, x1, centre, motion);
  // Neutral plane: sign change of the x component along the local height, grains away from the
  // centre and the ends (d_mean <= |x - L/2| <= L/2 - 2 d_mean).
  const LocalHeight lh = local_height(x1, r, 4.0 * d);
  std::vector<double> xi(x1.size()), ux(x1.size());
  std::vector<std::uint8_t> use(x1.size());
  double half = 0.0, nh = 0.0;
  for (std::size_t i = 0; i < x1.size(); ++i) {
    xi[i] = lh.half_thickness[i] > 0 ? lh.h[i] / lh.half_thickness[i] : 0.0;
    ux[i] = u[i].x;
    const double ax = std::abs(x1[i].x - centre.x);
    use[i] = ax >= d && ax <= 0.5 * length - 2.0 * d;
    if (use[i]) half += lh.half_thickness[i], nh += 1;
  }
  const NeutralPlane np = neutral_plane(xi, ux, use, 10);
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
  t.note("centre",
         fmt::format("{:.10g} {:.10g} {:.10g} m (the midspan point x_c in the reference frame: "
                     "L/2, 0, the grains' mid-height at x = L/2), L = {:.6g} m{}",
                     centre.x, centre.y, centre.z, length, centre_source));
  t.note("centre_motion",
         fmt::format(
             "{:.6g} {:.6g} {:.6g} m (the beam's coarse-grained displacement at the "
             "centre, subtracted from every grain's; the direction factor is taken from x_c + u_c)",
             motion.x, motion.y, motion.z));
  t.note("neutral_plane_xi", np.xi,
         "1 (h / local half thickness where dr_x changes sign, - above; grains with d_mean <= "
         "|x - L/2| <= L/2 - 2 d_mean, 10 bins)");
  t.note("neutral_plane_h", nh > 0 ? np.xi * half / nh : kNaN,
         "m (neutral_plane_xi times the mean local half thickness)");
  t.note("neutral_plane_crossings", std::to_string(np.crossings) + " sign changes of the profile");
  for (const char* q : {"epsilon", "sigma"}) {
    const Series s = f.has_observable(q) ? f.observable(q) : Series{};
    t.note(
        q, 0.5 * (at_time(s, f.frame_time(ref_frame)) + at_time(s, f.frame_time(frame))),
        std::string(q) == "sigma" ? "Pa (mean of the two frames)" : "1 (mean of the two frames)");
  }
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

// --- force per contact ------------------------------------------------------------------------

// Y_b and epsilon_Y of a run's own curve, NaN where it has no curve or no Y_b.
void curve_strength(const GranbeamFile& f, const StressStrainOptions& o, double& yb,
                    double& eps_y) {
  yb = eps_y = kNaN;
  if (!f.has_observable("epsilon") || !f.has_observable("sigma")) return;
  try {
    const CurveResult c = analyse_curve(f, o);
    yb = yb_of(c), eps_y = eps_y_of(c);
  } catch (const InputError&) {
  }
}

void note_case(Table& t, const GranbeamFile& f) {
  t.note("mu_p", optional_number(f, "materials.grain.friction"), "1");
  t.note("E_p", optional_number(f, "materials.grain.youngs_modulus"), "Pa");
}

int force_per_contact_cmd(const std::string& in, const std::string& out, double threshold,
                          const StressStrainOptions& o) {
  const GranbeamFile f(in);
  const ContactSnapshots c = read_contact_snapshots(f);
  double yb, eps_y;
  curve_strength(f, o, yb, eps_y);
  Table t{"force-per-contact", {}, {provenance(f)}, {}, {}};
  note_case(t, f);
  t.note("mu", c.mu, "1 (attribute of /contacts/grains)");
  t.note("threshold", threshold, "1 (at the Coulomb limit: |F_t| >= threshold mu F_n)");
  t.note("Y_b", yb, "Pa");
  t.note("epsilon_Y", eps_y, "1");
  t.columns = {{"step", "1"},
               {"time", "s"},
               {"epsilon", "1"},
               {"sigma", "Pa"},
               {"contacts", "1"},
               {"mean_force", "N"},
               {"mean_normal_force", "N"},
               {"mean_tangential_force", "N"},
               {"coulomb_fraction", "1"},
               {"at_limit", "1"},
               {"undefined_coulomb_ratio", "1"}};
  std::size_t undefined = 0;
  for (std::size_t s = 0; s < c.snapshots(); ++s) {
    const ContactForceSummary m =
        contact_force_summary(c, std::size_t(c.offset[s]), std::size_t(c.offset[s + 1]), threshold);
    undefined += m.undefined_ratio;
    t.add_row({double(c.step[s]), c.time[s], c.epsilon[s], c.sigma[s], double(m.contacts),
               m.mean_force, m.mean_normal, m.mean_tangential, m.coulomb_fraction,
               double(m.at_limit), double(m.undefined_ratio)});
  }
  t.note("undefined_coulomb_ratio_total",
         std::to_string(undefined) +
             " contacts with NaN coulomb_ratio (mu F_n <= 0), not at the limit");
  t.write(out);
  return 0;
}

// --- D_min over a bending run in sigma windows -----------------------------------------------

struct WindowOptions {
  double strain_increment = kPaperSnapshotStrain, window = 25e3, slab_width = 4.0, cutoff = 1.5;
  int min_contacts = 3, height_bins = 10, ac_bins = 20;
  double ac_r_max = 5.0;
  std::string mean_out, height_out, ac_out, phi_out;
};

struct PairResult {
  std::size_t ref = 0, cur = 0;
  double epsilon = 0, sigma = 0, phi = 0;
  long window = 0;
  std::vector<double> dmin;  // D_min / d_mean, NaN where excluded
  std::vector<std::uint8_t> valid;
  std::vector<double> xi, h;  // local normalised height and height, reference frame
};

int d2min_windows_cmd(const std::string& in, const WindowOptions& w,
                      const StressStrainOptions& so) {
  if (w.mean_out.empty() && w.height_out.empty() && w.ac_out.empty() && w.phi_out.empty())
    throw InputError(
        "d2min-windows: give at least one of --mean, --height, --autocorrelation, "
        "--local-phi");
  const GranbeamFile f(in);
  const Series eps = f.observable("epsilon"), sig = f.observable("sigma");
  const bool has_phi = f.has_observable("volume_fraction");
  const Series phi = has_phi ? f.observable("volume_fraction") : Series{};
  double yb, eps_y;
  curve_strength(f, so, yb, eps_y);
  const std::vector<double> times = f.frame_times();
  std::vector<double> fe, fs, fp;
  for (double t : times)
    fe.push_back(at_time(eps, t)), fs.push_back(at_time(sig, t)),
        fp.push_back(has_phi ? at_time(phi, t) : kNaN);
  // Frames are written every bend.output_strain of nominal strain (rod travel); the default of
  // docs/beam-format.md where the beam config does not set it.
  double frame_strain = optional_number(f, "bend.output_strain");
  if (std::isnan(frame_strain)) frame_strain = 1e-4;
  std::size_t stride = 0;
  try {
    stride = frame_stride(frame_strain, w.strain_increment);
  } catch (const std::invalid_argument& e) {
    throw InputError(in + ": " + e.what());
  }
  std::vector<PairResult> pairs;
  std::size_t excluded = 0;
  double d_mean = 0.0;
  for (std::size_t k = 0; k + stride < times.size(); k += stride) {
    PairResult p;
    p.ref = k, p.cur = k + stride;
    const auto x0 = f.positions(long(k)), x1 = f.positions(long(k + stride));
    const auto r0 = f.radii(long(k));
    const double d = mean_diameter(r0);
    d_mean = d;
    const Coordination c = coordination(x0.size(), find_contacts(x0, r0), {});
    const D2minResult r = d2min(x0, x1, w.cutoff * d, c.contact_count, w.min_contacts);
    excluded += r.excluded_few_contacts + r.excluded_singular;
    const LocalHeight lh = local_height(x0, r0, w.slab_width * d);
    p.epsilon = 0.5 * (fe[k] + fe[k + stride]), p.sigma = 0.5 * (fs[k] + fs[k + stride]);
    p.phi = 0.5 * (fp[k] + fp[k + stride]);
    p.window = sigma_window(p.sigma, w.window);
    for (std::size_t i = 0; i < x0.size(); ++i) {
      const bool ok = r.status[i] == D2minStatus::ok;
      p.valid.push_back(ok);
      p.dmin.push_back(ok ? std::sqrt(r.d2min[i]) / d : kNaN);
      p.h.push_back(lh.h[i]);
      p.xi.push_back(lh.half_thickness[i] > 0 ? lh.h[i] / lh.half_thickness[i] : 0.0);
    }
    pairs.push_back(std::move(p));
  }
  if (pairs.empty()) throw InputError(in + ": fewer frames than one strain increment");
  auto base = [&](const std::string& what) {
    Table t{what, {}, {provenance(f)}, {}, {}};
    note_case(t, f);
    t.note("Y_b", yb, "Pa");
    t.note("epsilon_Y", eps_y, "1");
    t.note("strain_increment",
           fmt::format("{} frames x bend.output_strain {:.6g} = {:.6g} nominal (asked {:.6g})",
                       stride, frame_strain, stride * frame_strain, w.strain_increment));
    t.note("pairs",
           "consecutive frames k, k + stride; sigma and epsilon of a pair: the mean of its two "
           "frames");
    t.note("sigma_window", w.window, "Pa");
    t.note("d_mean", d_mean, "m");
    t.note("neighbour_cutoff", w.cutoff, "d_mean");
    t.note("min_contacts", std::to_string(w.min_contacts));
    t.note("excluded_total",
           std::to_string(excluded) + " particle-pairs (few contacts or singular Y)");
    t.note("height",
           fmt::format("local: slabs of {} d_mean along x; faces = extreme grain surfaces; "
                       "top (compression) h > 0, bottom (tension) h < 0",
                       w.slab_width));
    return t;
  };
  // Windows present, in increasing order.
  std::vector<long> windows;
  for (const PairResult& p : pairs) windows.push_back(p.window);
  std::sort(windows.begin(), windows.end());
  windows.erase(std::unique(windows.begin(), windows.end()), windows.end());

  if (!w.mean_out.empty()) {
    Table t = base("d2min-windows mean");
    t.columns = {{"ref_frame", "1"},     {"frame", "1"},
                 {"epsilon", "1"},       {"sigma", "Pa"},
                 {"window", "1"},        {"Dmin_mean", "d_mean"},
                 {"Dmin_top", "d_mean"}, {"Dmin_bottom", "d_mean"},
                 {"phi", "1"},           {"particles", "1"}};
    for (const PairResult& p : pairs) {
      double a = 0, at = 0, ab = 0, n = 0, nt = 0, nb = 0;
      for (std::size_t i = 0; i < p.dmin.size(); ++i) {
        if (!p.valid[i]) continue;
        a += p.dmin[i], n += 1;
        if (p.h[i] > 0)
          at += p.dmin[i], nt += 1;
        else
          ab += p.dmin[i], nb += 1;
      }
      t.add_row({double(p.ref), double(p.cur), p.epsilon, p.sigma, double(p.window),
                 n > 0 ? a / n : kNaN, nt > 0 ? at / nt : kNaN, nb > 0 ? ab / nb : kNaN, p.phi, n});
    }
    t.write(w.mean_out);
  }
  if (!w.height_out.empty()) {
    Table t = base("d2min-windows height");
    t.note("blocks", "one gnuplot data block (index) per sigma window, increasing sigma");
    t.columns = {
        {"window", "1"},      {"sigma_lo", "Pa"},      {"sigma_hi", "Pa"},
        {"sigma_mean", "Pa"}, {"pairs", "1"},          {"xi", "1 (h / local half thickness)"},
        {"h", "m"},           {"Dmin_mean", "d_mean"}, {"count", "1"}};
    for (long win : windows) {
      HeightProfile hp(w.height_bins);
      double ssum = 0, np = 0;
      for (const PairResult& p : pairs) {
        if (p.window != win) continue;
        ssum += p.sigma, np += 1;
        for (std::size_t i = 0; i < p.dmin.size(); ++i)
          if (p.valid[i]) hp.add(p.xi[i], p.h[i], p.dmin[i]);
      }
      t.new_block();
      for (int b = 0; b < hp.bins(); ++b)
        t.add_row({double(win), win * w.window, (win + 1) * w.window, ssum / np, np,
                   hp.xi_centre(b), hp.mean_h(b), hp.mean_value(b), hp.count(b)});
    }
    t.write(w.height_out);
  }
  if (!w.ac_out.empty()) {
    Table t = base("d2min-windows autocorrelation");
    t.note("blocks",
           "one gnuplot data block (index) per sigma window; C(r)/C(0) averaged over the "
           "window's pairs (bins with partners)");
    t.columns = {{"window", "1"}, {"sigma_lo", "Pa"},     {"sigma_hi", "Pa"}, {"sigma_mean", "Pa"},
                 {"pairs", "1"},  {"r_over_d_mean", "1"}, {"C_over_C0", "1"}};
    for (long win : windows) {
      std::vector<double> sum(std::size_t(w.ac_bins), 0.0), cnt(std::size_t(w.ac_bins), 0.0), r;
      double ssum = 0, np = 0;
      for (std::size_t q = 0; q < pairs.size(); ++q) {
        const PairResult& p = pairs[q];
        if (p.window != win) continue;
        ssum += p.sigma, np += 1;
        const auto x0 = f.positions(long(p.ref));
        std::vector<double> v(p.dmin.size());
        for (std::size_t i = 0; i < v.size(); ++i) v[i] = p.valid[i] ? p.dmin[i] : 0.0;
        Autocorrelation a;
        try {
          a = autocorrelation(x0, v, p.valid, w.ac_r_max * d_mean, w.ac_bins);
        } catch (const std::invalid_argument&) {
          continue;  // no valid particle in this pair
        }
        r = a.r;
        for (std::size_t b = 0; b < a.c.size(); ++b)
          if (a.particles[b] > 0) sum[b] += a.c[b], cnt[b] += 1;
      }
      if (r.empty()) continue;
      t.new_block();
      for (std::size_t b = 0; b < r.size(); ++b)
        t.add_row({double(win), win * w.window, (win + 1) * w.window, ssum / np, np, r[b] / d_mean,
                   cnt[b] > 0 ? sum[b] / cnt[b] : kNaN});
    }
    t.write(w.ac_out);
  }
  if (!w.phi_out.empty()) {
    Table t = base("d2min-windows local-phi");
    t.note("pairs_used", "per sigma window the pair whose sigma is nearest the window centre");
    t.note("delta_phi",
           "radical Voronoi phi of the later frame minus that of the reference frame; cells "
           "bounded by each frame's membrane; on_boundary = 1: a face on the membrane in either "
           "frame (left out of the means below and of the figure)");
    t.columns = {{"window", "1"},
                 {"sigma", "Pa"},
                 {"above_Y_b", "1 (epsilon > epsilon_Y; NaN: no Y_b)"},
                 {"top", "1 (h > 0)"},
                 {"index", "1"},
                 {"Dmin", "d_mean"},
                 {"phi_ref", "1"},
                 {"phi", "1"},
                 {"delta_phi", "1"},
                 {"on_boundary", "1"}};
    std::string container;
    auto voro = [&](std::size_t frame) { return frame_voronoi(f, long(frame), container); };
    std::vector<std::string> means;
    for (long win : windows) {
      const PairResult* best = nullptr;
      const double centre = (win + 0.5) * w.window;
      for (const PairResult& p : pairs)
        if (p.window == win &&
            (!best || std::abs(p.sigma - centre) < std::abs(best->sigma - centre)))
          best = &p;
      const VoronoiVolumes v0 = voro(best->ref), v1 = voro(best->cur);
      const double above = std::isnan(eps_y) ? kNaN : (best->epsilon > eps_y ? 1.0 : 0.0);
      double sum[2] = {0, 0}, cnt[2] = {0, 0};  // interior cells: bottom, top
      for (std::size_t i = 0; i < best->dmin.size(); ++i) {
        if (!best->valid[i]) continue;
        const bool boundary = v0.on_boundary[i] || v1.on_boundary[i];
        const double dphi = v1.volume_fraction[i] - v0.volume_fraction[i];
        const int top = best->h[i] > 0 ? 1 : 0;
        if (!boundary) sum[top] += dphi, cnt[top] += 1;
        t.add_row({double(win), best->sigma, above, double(top), double(i), best->dmin[i],
                   v0.volume_fraction[i], v1.volume_fraction[i], dphi, double(boundary)});
      }
      means.push_back(fmt::format(
          "window {} sigma {:.6g} Pa above_Y_b {}: top {:.6g} ({} cells), bottom {:.6g} ({} cells)",
          win, best->sigma, above, cnt[1] > 0 ? sum[1] / cnt[1] : kNaN, cnt[1],
          cnt[0] > 0 ? sum[0] / cnt[0] : kNaN, cnt[0]));
    }
    t.note("container", container);
    for (std::size_t k = 0; k < means.size(); ++k)
      t.note(fmt::format("mean_delta_phi_{}", k), means[k] + " (interior cells)");
    t.write(w.phi_out);
  }
  return 0;
}

// --- beam properties and strength-fit tables ----------------------------------------------------

std::string case_name(const std::string& path) {
  const std::filesystem::path p(path);
  return p.has_parent_path() ? p.parent_path().filename().string() : p.stem().string();
}

std::string fmt_num(double v, const char* spec) {
  return std::isfinite(v) ? fmt::format(fmt::runtime(spec), v) : std::string("n/a");
}

std::string provenance_line(const GranbeamFile& f) {
  return fmt::format("{} config_sha256={} git_describe={}{}", f.path(), f.config_sha256(),
                     f.git_describe(),
                     f.status().empty() || f.status() == "complete"
                         ? std::string()
                         : fmt::format(" status={} (partial: the frames so far)", f.status()));
}

int beam_properties_cmd(const std::vector<std::string>& ins, const std::string& out,
                        const std::string& md, const std::string& tex,
                        const StressStrainOptions& o) {
  Table t{"beam-properties", {}, {}, {}, {}};
  t.note("rows",
         "one per input, in input order; bending files give E_b, Y_b (first loading "
         "branch), phi_bend and z of their first frame; jammed files phi and z of their "
         "last frame");
  t.note("filter_strain", o.filter_strain, "1");
  t.columns = {{"E_p", "Pa"},
               {"mu_init", "1"},
               {"mu_p", "1 (NaN: no bending)"},
               {"phi_init", "1"},
               {"dp", "Pa"},
               {"E_b", "Pa"},
               {"E_b_stderr", "Pa"},
               {"Y_b", "Pa"},
               {"phi_bend", "1"},
               {"z", "1"},
               {"z_without_rattlers", "1"}};
  TextTable text;
  text.caption =
      "Beam properties of every case: stiffness E_b, ultimate strength Y_b, volume "
      "fraction at the onset of bending phi_bend and coordination number z.";
  text.columns_markdown = {"case",     "E_p (MPa)", "mu_init",   "mu_p",     "phi_init",
                           "dp (kPa)", "E_b (MPa)", "Y_b (kPa)", "phi_bend", "z"};
  text.columns_latex = {"case",
                        "$E_\\text{p}$ (MPa)",
                        "$\\mu_\\text{init}$",
                        "$\\mu_\\text{p}$",
                        "$\\phi_\\text{init}$",
                        "$\\Delta p$ (kPa)",
                        "$E_\\text{b}$ (MPa)",
                        "$Y_\\text{b}$ (kPa)",
                        "$\\phi_\\text{bend}$",
                        "$z$"};
  for (const std::string& in : ins) {
    const GranbeamFile f(in);
    const bool bending = f.has_observable("epsilon") && f.has_observable("sigma");
    const long frame = bending ? 0 : -1;
    const double e_p = optional_number(f, "materials.grain.youngs_modulus");
    double mu_init = optional_number(f, "grains.mu_init");
    if (std::isnan(mu_init) && !bending) mu_init = optional_number(f, "materials.grain.friction");
    const double mu_p = bending ? optional_number(f, "materials.grain.friction") : kNaN;
    const double phi_init = optional_number(f, "grains.phi_init");
    const double dp = optional_number(f, "jam.dp_target");
    double eb = kNaN, eb_err = kNaN, yb = kNaN;
    if (bending) {
      const CurveResult c = analyse_curve(f, o);
      eb = c.stiffness.modulus, eb_err = c.stiffness.modulus_stderr, yb = yb_of(c);
    }
    double phi = kNaN;
    if (f.has_observable("volume_fraction")) {
      const Series s = f.observable("volume_fraction");
      if (!s.value.empty()) phi = bending ? s.value.front() : s.value.back();
    }
    const auto x = f.positions(frame);
    const auto r = f.radii(frame);
    const Coordination c = coordination(x.size(), find_contacts(x, r), {});
    t.add_row({e_p, mu_init, mu_p, phi_init, dp, eb, eb_err, yb, phi, c.z, c.z_without_rattlers});
    t.inputs.push_back(provenance(f));
    text.rows.push_back(
        {case_name(in), fmt_num(e_p / 1e6, "{:g}"), fmt_num(mu_init, "{:g}"), fmt_num(mu_p, "{:g}"),
         fmt_num(phi_init, "{:g}"), fmt_num(dp / 1e3, "{:g}"), fmt_num(eb / 1e6, "{:.3g}"),
         fmt_num(yb / 1e3, "{:.3g}"), fmt_num(phi, "{:.4f}"), fmt_num(c.z, "{:.3f}")});
    text.provenance.push_back(provenance_line(f));
  }
  text.footnotes = {
      "n/a: not bent (prepare and jam only), no Y_b found (no sign change of "
      "sigma'' after the initial rise), or the key is not set in the case's beam "
      "config. z: particle contacts per particle, rattlers included."};
  if (!out.empty()) t.write(out);
  if (!md.empty()) text.write_markdown(md);
  if (!tex.empty()) text.write_latex(tex);
  return 0;
}

int strength_table_cmd(const std::vector<std::string>& ins, const std::string& md,
                       const std::string& tex) {
  struct Row {
    double e_p;
    std::string label;
    DatTable d;
  };
  std::vector<Row> rows;
  for (const std::string& in : ins) {
    DatTable d;
    try {
      d = read_dat_table(in);
    } catch (const std::runtime_error& e) {
      throw InputError(e.what());
    }
    if (d.note_text("Y0").empty()) throw InputError(in + ": not a friction-fit table (no Y0 line)");
    rows.push_back({d.note("E_p"), d.note_text("label"), std::move(d)});
  }
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
    return a.e_p != b.e_p ? a.e_p < b.e_p : a.label < b.label;
  });
  TextTable t;
  t.caption =
      "Fit parameters of Y_b(mu_p) = (Y0 - Yinf) exp(-a mu_p) + Yinf for each particle "
      "stiffness E_p and protocol (value \u00b1 standard error).";
  t.columns_markdown = {"E_p (MPa)", "protocol", "Y0 (kPa)", "Yinf (kPa)", "a", "runs"};
  t.columns_latex = {"$E_\\text{p}$ (MPa)",         "protocol", "$Y_\\text{b}^0$ (kPa)",
                     "$Y_\\text{b}^\\infty$ (kPa)", "$a$",      "runs"};
  std::vector<std::string> notes;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const DatTable& d = rows[k].d;
    const bool first = k == 0 || rows[k - 1].e_p != rows[k].e_p;
    if (first && k > 0) t.group_starts.push_back(k);
    auto pm = [&](const std::string& key, double scale) {
      const double v = d.note(key), e = d.note(key + "_stderr");
      if (key == "a" && !std::isfinite(v) && !d.note_text("a_lower_bound").empty() &&
          std::isfinite(d.note("a_lower_bound")))
        return fmt::format("> {:.3g}", d.note("a_lower_bound"));
      if (!std::isfinite(v)) return std::string("n/a");
      if (!std::isfinite(e)) return fmt::format("{:.2f}", v / scale);
      // Two decimals as the paper's table; a degenerate fit's huge values in 3 digits.
      const char* spec = std::abs(v / scale) < 1e4 && std::abs(e / scale) < 1e4
                             ? "{:.2f} \u00b1 {:.2f}"
                             : "{:.3g} \u00b1 {:.3g}";
      return fmt::format(fmt::runtime(spec), v / scale, e / scale);
    };
    t.rows.push_back({first ? fmt_num(rows[k].e_p / 1e6, "{:g}") : "",
                      rows[k].label.empty() ? "?" : rows[k].label, pm("Y0", 1e3), pm("Yinf", 1e3),
                      pm("a", 1.0),
                      d.note_text("runs_with_Y_b") + "/" + std::to_string(d.rows.size())});
    if (d.note_text("fit_status") != "ok")
      notes.push_back(fmt::format("E_p = {} MPa, protocol {}: {}",
                                  fmt_num(rows[k].e_p / 1e6, "{:g}"), rows[k].label,
                                  d.note_text("fit_status")));
    for (const std::string& in : d.inputs()) t.provenance.push_back(in);
  }
  t.footnotes = notes;
  t.footnotes.push_back(
      "runs: runs with a Y_b / runs of the sweep group; fit by variable "
      "projection then Levenberg-Marquardt, standard errors from s^2 (J^T J)^-1.");
  if (!md.empty()) t.write_markdown(md);
  if (!tex.empty()) t.write_latex(tex);
  return 0;
}

int paper_comparison_cmd(const std::vector<std::string>& ins, const std::string& paper_path,
                         double factor, const std::string& md, const std::string& tex,
                         const std::string& runs_md, const std::string& runs_tex) {
  std::vector<DatTable> fits;
  std::vector<PaperStrengthFit> paper;
  try {
    paper = read_paper_table(paper_path);
    for (const std::string& in : ins) {
      fits.push_back(read_dat_table(in));
      if (fits.back().note_text("Y0").empty())
        throw InputError(in + ": not a friction-fit table (no Y0 line)");
    }
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  const TextTable f = fit_comparison_table(fits, paper, factor);
  const TextTable r = run_comparison_table(fits, paper, factor);
  if (!md.empty()) f.write_markdown(md);
  if (!tex.empty()) f.write_latex(tex);
  if (!runs_md.empty()) r.write_markdown(runs_md);
  if (!runs_tex.empty()) r.write_latex(runs_tex);
  return 0;
}

int provenance_cmd(const std::vector<std::string>& ins, const std::string& out) {
  Table t{"provenance",
          {},
          {},
          {{"wall_time", "s"}, {"cpu_time", "s"}, {"steps", "1"}, {"threads", "1"}},
          {}};
  double wall = 0, cpu = 0;
  std::vector<std::string> seen;  // a run file linked into several cases counts once
  std::size_t duplicates = 0;
  for (const std::string& in : ins) {
    std::error_code ec;
    const std::string canon = std::filesystem::weakly_canonical(in, ec).string();
    if (std::find(seen.begin(), seen.end(), canon) != seen.end()) {
      ++duplicates;
      continue;
    }
    seen.push_back(canon);
    const GranbeamFile f(in);
    t.inputs.push_back(provenance(f));
    const double w = f.provenance_number("wall_time"), c = f.provenance_number("cpu_time");
    t.add_row({w, c, f.provenance_number("steps"), f.provenance_number("threads")});
    if (std::isfinite(w)) wall += w;
    if (std::isfinite(c)) cpu += c;
  }
  t.note("duplicates_skipped", std::to_string(duplicates) + " (the same file under another path)");
  t.note("total_wall_time", wall, "s");
  t.note("total_cpu_time", cpu, "s");
  t.write(out);
  return 0;
}

int analyze(int argc, char** argv) {
  CLI::App app{"granbeam-analyze: tables (.dat) from granbeam HDF5 files (docs/analysis.md)"};
  app.option_defaults()->always_capture_default();
  app.footer(
      "Tables and their columns: docs/analysis.md; granbeam-analyze SUBCOMMAND --help lists a "
      "subcommand's options and defaults");
  app.require_subcommand(1);
  StressStrainOptions sso;
  std::string in, out, summary, curve, ac_out, label, mu_key = "materials.grain.friction";
  std::vector<std::string> ins, keys;
  long frame = -1, ref_frame = 0;
  double r_max = 5.0, random_factor = 20.0, cutoff = 1.5, ac_r_max = 5.0, spacing = 1.0;
  int bins = 100, min_contacts = 3, ac_bins = 20;
  unsigned long long seed = 1;
  bool mass = false;
  auto filter = [&](CLI::App* s) {
    s->add_option("--filter-strain", sso.filter_strain,
                  "Y_b: Gaussian filter sd and persistence of the turning point, as a strain")
        ->check(CLI::Range(1.0e-6, 0.1));
    s->add_option("--epsilon-max", sso.epsilon_max, "E_b fit range and start of the Y_b search")
        ->check(CLI::PositiveNumber);
  };
  auto* ss = app.add_subcommand("stress-strain", "E_b and Y_b of one bending run");
  ss->add_option("--in", in, "bending HDF5 file")->required();
  ss->add_option("--out", out, "table of the curve and its derivatives")->required();
  ss->add_option("--summary", summary, "one-row table E_b, Y_b");
  filter(ss);
  bool allow_partial = false;
  const char* partial_help =
      "also read an interrupted stage's file (a periodic checkpoint of a run in progress, a "
      "--until stop): the frames so far, noted as status=interrupted in the header";
  ss->add_flag("--allow-partial", allow_partial, partial_help);
  auto* ff = app.add_subcommand("friction-fit", "Y_b(mu_p) exponential fit over several runs");
  ff->add_option("--in", ins, "bending HDF5 files")->required();
  ff->add_option("--out", out, "one row per run, fit parameters in the header")->required();
  ff->add_option("--curve", curve, "the fitted curve sampled in mu_p");
  ff->add_option("--mu-key", mu_key, "config key of the friction coefficient");
  ff->add_option("--label", label, "label noted in the table (e.g. the protocol)");
  filter(ff);
  auto* co = app.add_subcommand("coordination", "contact numbers of one frame per file");
  co->add_option("--in", ins, "HDF5 files")->required();
  co->add_option("--out", out, "one row per file")->required();
  co->add_option("--frame", frame, "frame (negative: from the end)");
  co->add_option("--key", keys, "config keys to add as leading columns");
  auto* pc = app.add_subcommand("pair-correlation", "g(r): the paper's and centre shells");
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
  double at_sigma = kNaN, increment = kPaperSnapshotStrain;
  for (CLI::App* a : {dm, di}) {
    a->add_option(
        "--at-sigma", at_sigma,
        "instead of the frames: the pair a strain increment apart nearest this sigma, Pa");
    a->add_option("--strain-increment", increment, "with --at-sigma")->check(CLI::PositiveNumber);
  }
  double threshold = 0.95;
  auto* fp = app.add_subcommand("force-per-contact", "force per contact versus sigma");
  fp->add_option("--in", in, "bending HDF5 file with /contacts/grains")->required();
  fp->add_option("--out", out, "one row per contact snapshot")->required();
  fp->add_option("--threshold", threshold, "Coulomb-limit fraction")->check(CLI::Range(0.0, 1.0));
  filter(fp);
  WindowOptions wo;
  auto* dw = app.add_subcommand("d2min-windows",
                                "D_min between frames a strain increment apart, in sigma windows");
  dw->add_option("--in", in, "bending HDF5 file")->required();
  dw->add_option("--mean", wo.mean_out, "table: mean D_min (all, top, bottom) and phi per pair");
  dw->add_option("--height", wo.height_out, "table: D_min versus height per sigma window");
  dw->add_option("--autocorrelation", wo.ac_out, "table: C(r)/C(0) per sigma window");
  dw->add_option("--local-phi", wo.phi_out, "table: D_min and Voronoi delta phi per particle");
  dw->add_option("--strain-increment", wo.strain_increment, "strain between compared frames")
      ->check(CLI::PositiveNumber);
  dw->add_option("--window", wo.window, "sigma interval, Pa")->check(CLI::PositiveNumber);
  dw->add_option("--height-bins", wo.height_bins)->check(CLI::PositiveNumber);
  dw->add_option("--slab-width", wo.slab_width, "x slabs of the local faces, mean diameters")
      ->check(CLI::PositiveNumber);
  dw->add_option("--cutoff", wo.cutoff, "neighbour cutoff, mean diameters")
      ->check(CLI::PositiveNumber);
  dw->add_option("--min-contacts", wo.min_contacts);
  dw->add_option("--ac-r-max", wo.ac_r_max, "in mean diameters")->check(CLI::PositiveNumber);
  dw->add_option("--ac-bins", wo.ac_bins)->check(CLI::PositiveNumber);
  filter(dw);
  std::string md, tex;
  auto* bp = app.add_subcommand("beam-properties", "E_b, Y_b, phi_bend, z of every case");
  bp->add_option("--in", ins, "bending or jammed HDF5 files (case = parent folder)")->required();
  bp->add_option("--out", out, "one row per input (.dat)");
  bp->add_option("--markdown", md, "table as Markdown");
  bp->add_option("--latex", tex, "table as LaTeX");
  filter(bp);
  bp->add_flag("--allow-partial", allow_partial, partial_help);
  auto* st = app.add_subcommand("strength-table", "Y_b(mu_p) fit parameters table");
  st->add_option("--in", ins, "friction-fit tables (.dat, with --label)")->required();
  st->add_option("--markdown", md, "table as Markdown");
  st->add_option("--latex", tex, "table as LaTeX");
  std::string paper_path = "experiments/paper_table_I.dat", runs_md, runs_tex;
  double factor = 1.5;
  auto* cmp =
      app.add_subcommand("paper-comparison", "our Y_b fits and runs next to the paper's Table I");
  cmp->add_option("--in", ins, "friction-fit tables (.dat, with --label)")->required();
  cmp->add_option("--paper", paper_path, "the paper's Table I (E_p[MPa] protocol Y0 Yinf a)");
  cmp->add_option("--factor", factor, "agreement: ours / paper within [1/factor, factor]")
      ->check(CLI::Range(1.0, 100.0));
  cmp->add_option("--markdown", md, "fit parameters next to the paper's, as Markdown");
  cmp->add_option("--latex", tex, "fit parameters next to the paper's, as LaTeX");
  cmp->add_option("--runs-markdown", runs_md, "each run's Y_b next to the paper's fit, Markdown");
  cmp->add_option("--runs-latex", runs_tex, "each run's Y_b next to the paper's fit, LaTeX");
  auto* pv = app.add_subcommand("provenance", "config hashes and cost of run files");
  pv->add_option("--in", ins, "HDF5 files")->required();
  pv->add_option("--out", out, "one row per file")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help prints and exits 0; a command-line error is one line, like any bad input.
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "%s: error: %s\n", "granbeam-analyze", e.what());
    return 2;
  }
  // An option given with an empty value (`--out ''`) is refused by name: an option not given is
  // empty too, so the file checks below cannot tell the two apart.
  for (const CLI::App* sub : app.get_subcommands())
    for (const CLI::Option* o : sub->get_options())
      if (o->count() > 0)
        for (const std::string& v : o->results())
          if (v.empty())
            throw InputError(fmt::format("{} {} '': empty value (expected a file name or number)",
                                         sub->get_name(), o->get_name()));
  {  // Files, numbers and memory before any work (argument_checks.hpp).
    std::vector<std::string> inputs = ins;
    if (!in.empty()) inputs.push_back(in);
    check_analysis_files(inputs, {out, summary, curve, ac_out, md, tex, wo.mean_out, wo.height_out,
                                  wo.ac_out, wo.phi_out});
    check_option_range("--filter-strain", sso.filter_strain, 1e-6, 0.1);
    check_option_range("--epsilon-max", sso.epsilon_max, 1e-9, 1.0);
    check_option_range("--r-max", r_max, 1e-3, 1e3);
    check_option_range("--bins", bins, 1, 1e6);
    check_option_range("--random-factor", random_factor, 1e-3, 1e4);
    check_option_range("--cutoff", cutoff, 1e-3, 1e2);
    check_option_range("--ac-r-max", ac_r_max, 1e-3, 1e3);
    check_option_range("--ac-bins", ac_bins, 1, 1e6);
    check_option_range("--spacing", spacing, 1e-2, 1e4);
    check_option_range("--strain-increment", increment, 1e-12, 1.0);
    if (!std::isnan(at_sigma)) check_option_range("--at-sigma", at_sigma, -1e12, 1e12);
    check_option_range("--strain-increment", wo.strain_increment, 1e-12, 1.0);
    check_option_range("--window", wo.window, 1e-6, 1e12);
    check_option_range("--height-bins", wo.height_bins, 1, 1e6);
    check_option_range("--slab-width", wo.slab_width, 1e-3, 1e3);
    check_option_range("--cutoff", wo.cutoff, 1e-3, 1e2);
    check_option_range("--ac-r-max", wo.ac_r_max, 1e-3, 1e3);
    check_option_range("--ac-bins", wo.ac_bins, 1, 1e6);
    const double n = in.empty() ? 0.0 : static_cast<double>(frame_particle_count(in));
    if (pc->parsed())  // random points, the pairs within r_max (~8 phi r^3 per centre), bins
      check_memory_estimate(
          n * (24.0 * random_factor +
               16.0 * 8.0 * 0.64 * std::pow(r_max, 3) * (1 + random_factor)) +
              32.0 * bins,
          fmt::format("pair-correlation of {} ({} particles, --random-factor {}, --r-max {})", in,
                      n, random_factor, r_max));
    if (di->parsed())  // grid nodes (~1.5 per particle volume / spacing^3), each a few rows
      check_memory_estimate(
          1.5 * std::max(n, 1.0) / std::pow(spacing, 3) * 256.0,
          fmt::format("displacement grid of {} ({} particles, --spacing {})", in, n, spacing));
    if (st->parsed()) check_dat_tables(ins);
    if ((ss->parsed() || ff->parsed() || fp->parsed() || dw->parsed() || bp->parsed()) &&
        !allow_partial)
      check_complete_inputs(inputs);
  }
  if (ss->parsed()) return stress_strain(in, out, summary, sso);
  if (ff->parsed()) return friction_fit(ins, out, curve, mu_key, label, sso);
  if (co->parsed()) return coordination_cmd(ins, out, frame, keys);
  if (pc->parsed()) return pair_correlation_cmd(in, out, frame, r_max, bins, random_factor, seed);
  if (dm->parsed())
    return d2min_cmd(in, out, ref_frame, frame, cutoff, min_contacts, ac_out, ac_r_max, ac_bins,
                     at_sigma, increment);
  if (vo->parsed()) return voronoi_cmd(in, out, frame);
  if (fp->parsed()) return force_per_contact_cmd(in, out, threshold, sso);
  if (dw->parsed()) return d2min_windows_cmd(in, wo, sso);
  if (bp->parsed()) return beam_properties_cmd(ins, out, md, tex, sso);
  if (st->parsed()) return strength_table_cmd(ins, md, tex);
  if (cmp->parsed())
    return paper_comparison_cmd(ins, paper_path, factor, md, tex, runs_md, runs_tex);
  if (pv->parsed()) return provenance_cmd(ins, out);
  return displacement_cmd(in, out, ref_frame, frame, spacing, mass, at_sigma, increment);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return analyze(argc, argv);
  } catch (const InputError& e) {
    print_error("granbeam-analyze", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granbeam-analyze: error: %s\n", e.what());
    return 1;
  }
}
