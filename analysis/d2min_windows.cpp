#include "analysis/d2min_windows.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "analysis/coordination.hpp"
#include "analysis/d2min.hpp"
#include "analysis/frame_selection.hpp"
#include "analysis/pairs.hpp"
#include "sim/core/error.hpp"

namespace granbeam::analysis {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

PairD2min pair_d2min(const std::vector<Vec3>& x0, const std::vector<Vec3>& x1,
                     const std::vector<double>& r0, const WindowOptions& w) {
  PairD2min p;
  const double d = mean_diameter(r0);
  p.d_mean = d;
  const Coordination c = coordination(x0.size(), find_contacts(x0, r0), {});
  const D2minResult r = d2min(x0, x1, w.cutoff * d, c.contact_count, w.min_contacts);
  p.excluded = r.excluded_few_contacts + r.excluded_singular;
  const LocalHeight lh = local_height(x0, r0, w.slab_width * d);
  for (std::size_t i = 0; i < x0.size(); ++i) {
    const bool ok = r.status[i] == D2minStatus::ok;
    p.valid.push_back(ok);
    p.dmin.push_back(ok ? std::sqrt(r.d2min[i]) / d : kNaN);
    p.h.push_back(lh.h[i]);
    p.xi.push_back(lh.half_thickness[i] > 0 ? lh.h[i] / lh.half_thickness[i] : 0.0);
  }
  return p;
}

RunPairs d2min_over_run(const GranbeamFile& f, const WindowOptions& w) {
  const Series eps = f.observable("epsilon"), sig = f.observable("sigma");
  const bool has_phi = f.has_observable("volume_fraction");
  const Series phi = has_phi ? f.observable("volume_fraction") : Series{};
  const std::vector<double> times = f.frame_times();
  std::vector<double> fe, fs, fp;
  for (double t : times)
    fe.push_back(value_at_time(eps, t)), fs.push_back(value_at_time(sig, t)),
        fp.push_back(has_phi ? value_at_time(phi, t) : kNaN);
  RunPairs run;
  run.frame_strain = bend_frame_strain(f);
  run.stride = run_frame_stride(f, w.strain_increment);
  const std::size_t stride = run.stride;
  for (std::size_t k = 0; k + stride < times.size(); k += stride) {
    PairD2min p =
        pair_d2min(f.positions(long(k)), f.positions(long(k + stride)), f.radii(long(k)), w);
    p.ref = k, p.cur = k + stride;
    p.epsilon = 0.5 * (fe[k] + fe[k + stride]), p.sigma = 0.5 * (fs[k] + fs[k + stride]);
    p.phi = 0.5 * (fp[k] + fp[k + stride]);
    p.window = sigma_window(p.sigma, w.window);
    run.d_mean = p.d_mean, run.excluded += p.excluded;
    run.pairs.push_back(std::move(p));
  }
  if (run.pairs.empty()) throw InputError(f.path() + ": fewer frames than one strain increment");
  return run;
}

std::vector<long> windows_present(const std::vector<PairD2min>& pairs) {
  std::vector<long> windows;
  for (const PairD2min& p : pairs) windows.push_back(p.window);
  std::sort(windows.begin(), windows.end());
  windows.erase(std::unique(windows.begin(), windows.end()), windows.end());
  return windows;
}

const PairD2min& pair_nearest_window_centre(const std::vector<PairD2min>& pairs, long win,
                                            double width) {
  const PairD2min* best = nullptr;
  const double centre = (win + 0.5) * width;
  for (const PairD2min& p : pairs)
    if (p.window == win && (!best || std::abs(p.sigma - centre) < std::abs(best->sigma - centre)))
      best = &p;
  if (!best) throw std::invalid_argument(fmt::format("no frame pair in sigma window {}", win));
  return *best;
}

void fill_mean_table(Table& t, const std::vector<PairD2min>& pairs) {
  t.columns = {{"ref_frame", "1"},     {"frame", "1"},
               {"epsilon", "1"},       {"sigma", "Pa"},
               {"window", "1"},        {"Dmin_mean", "d_mean"},
               {"Dmin_top", "d_mean"}, {"Dmin_bottom", "d_mean"},
               {"phi", "1"},           {"particles", "1"}};
  for (const PairD2min& p : pairs) {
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
}

void fill_height_table(Table& t, const std::vector<PairD2min>& pairs,
                       const std::vector<long>& windows, const WindowOptions& w) {
  t.columns = {
      {"window", "1"},      {"sigma_lo", "Pa"},      {"sigma_hi", "Pa"},
      {"sigma_mean", "Pa"}, {"pairs", "1"},          {"xi", "1 (h / local half thickness)"},
      {"h", "m"},           {"Dmin_mean", "d_mean"}, {"count", "1"}};
  for (long win : windows) {
    HeightProfile hp(w.height_bins);
    double ssum = 0, np = 0;
    for (const PairD2min& p : pairs) {
      if (p.window != win) continue;
      ssum += p.sigma, np += 1;
      for (std::size_t i = 0; i < p.dmin.size(); ++i)
        if (p.valid[i]) hp.add(p.xi[i], p.h[i], p.dmin[i]);
    }
    t.new_block();
    for (int b = 0; b < hp.bins(); ++b)
      t.add_row({double(win), win * w.window, (win + 1) * w.window, ssum / np, np, hp.xi_centre(b),
                 hp.mean_h(b), hp.mean_value(b), hp.count(b)});
  }
}

void fill_autocorrelation_table(
    Table& t, const std::vector<PairD2min>& pairs, const std::vector<long>& windows,
    const WindowOptions& w, double d_mean,
    const std::function<std::vector<Vec3>(std::size_t frame)>& positions) {
  t.columns = {{"window", "1"}, {"sigma_lo", "Pa"},     {"sigma_hi", "Pa"}, {"sigma_mean", "Pa"},
               {"pairs", "1"},  {"r_over_d_mean", "1"}, {"C_over_C0", "1"}};
  const auto bins = static_cast<std::size_t>(w.ac_bins);
  for (long win : windows) {
    std::vector<double> sum(bins, 0.0), cnt(bins, 0.0), r;
    double ssum = 0, np = 0;
    for (const PairD2min& p : pairs) {
      if (p.window != win) continue;
      ssum += p.sigma, np += 1;
      std::vector<double> v(p.dmin.size());
      for (std::size_t i = 0; i < v.size(); ++i) v[i] = p.valid[i] ? p.dmin[i] : 0.0;
      Autocorrelation a;
      try {
        a = autocorrelation(positions(p.ref), v, p.valid, w.ac_r_max * d_mean, w.ac_bins);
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
}

std::string add_local_phi_rows(Table& t, const PairD2min& p, long win, const VoronoiVolumes& v0,
                               const VoronoiVolumes& v1, double epsilon_y) {
  const double above = std::isnan(epsilon_y) ? kNaN : (p.epsilon > epsilon_y ? 1.0 : 0.0);
  double sum[2] = {0, 0}, cnt[2] = {0, 0};  // interior cells: bottom, top
  for (std::size_t i = 0; i < p.dmin.size(); ++i) {
    if (!p.valid[i]) continue;
    const bool boundary = v0.on_boundary[i] || v1.on_boundary[i];
    const double dphi = v1.volume_fraction[i] - v0.volume_fraction[i];
    const int top = p.h[i] > 0 ? 1 : 0;
    if (!boundary) sum[top] += dphi, cnt[top] += 1;
    t.add_row({double(win), p.sigma, above, double(top), double(i), p.dmin[i],
               v0.volume_fraction[i], v1.volume_fraction[i], dphi, double(boundary)});
  }
  return fmt::format(
      "window {} sigma {:.6g} Pa above_Y_b {}: top {:.6g} ({} cells), bottom {:.6g} ({} cells)",
      win, p.sigma, above, cnt[1] > 0 ? sum[1] / cnt[1] : kNaN, cnt[1],
      cnt[0] > 0 ? sum[0] / cnt[0] : kNaN, cnt[0]);
}

std::vector<Column> local_phi_columns() {
  return {
      {"window", "1"},      {"sigma", "Pa"}, {"above_Y_b", "1 (epsilon > epsilon_Y; NaN: no Y_b)"},
      {"top", "1 (h > 0)"}, {"index", "1"},  {"Dmin", "d_mean"},
      {"phi_ref", "1"},     {"phi", "1"},    {"delta_phi", "1"},
      {"on_boundary", "1"}};
}

void fill_local_phi_table(Table& t, const GranbeamFile& f, const std::vector<PairD2min>& pairs,
                          const std::vector<long>& windows, const WindowOptions& w,
                          double epsilon_y) {
  t.columns = local_phi_columns();
  std::string container;
  std::vector<std::string> means;
  for (long win : windows) {
    const PairD2min& best = pair_nearest_window_centre(pairs, win, w.window);
    const VoronoiVolumes v0 = frame_voronoi(f, long(best.ref), container),
                         v1 = frame_voronoi(f, long(best.cur), container);
    means.push_back(add_local_phi_rows(t, best, win, v0, v1, epsilon_y));
  }
  t.note("container", container);
  for (std::size_t k = 0; k < means.size(); ++k)
    t.note(fmt::format("mean_delta_phi_{}", k), means[k] + " (interior cells)");
}

}  // namespace granbeam::analysis
