#pragma once
// D_min over a bending run in sigma windows (granbeam-analyze d2min-windows; docs/physics.md,
// "Analysis definitions"): D2min between frames a strain increment apart, each pair placed in the
// sigma window of its mean stress, and the four tables built from the pairs (means per pair, the
// profile over the local height, the autocorrelation and the Voronoi delta phi per window).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "analysis/granbeam_file.hpp"
#include "analysis/table.hpp"
#include "analysis/voronoi.hpp"
#include "analysis/windows.hpp"
#include "sim/core/vec3.hpp"

namespace granbeam::analysis {

// Lengths in mean diameters (cutoff, slab_width, ac_r_max); window in Pa.
struct WindowOptions {
  double strain_increment = kPaperSnapshotStrain, window = 25e3, slab_width = 4.0, cutoff = 1.5;
  int min_contacts = 3, height_bins = 10, ac_bins = 20;
  double ac_r_max = 5.0;
};

// D_min of one frame pair and where each particle sits between the beam's faces.
struct PairD2min {
  std::size_t ref = 0, cur = 0;            // frames
  double epsilon = 0, sigma = 0, phi = 0;  // means of the two frames' values
  long window = 0;                         // sigma_window(sigma, width)
  double d_mean = 0.0;                     // m, of the reference frame
  std::size_t excluded = 0;                // particles with too few contacts or a singular Y
  std::vector<double> dmin;                // D_min / d_mean, NaN where excluded
  std::vector<std::uint8_t> valid;
  std::vector<double> xi, h;  // local normalised height and height (m), reference frame
};

// D2min from x0 to x1 (neighbours within cutoff d_mean, particles with at least min_contacts
// contacts in x0) and the local height of x0 (slabs of slab_width d_mean); the stresses and window
// are the caller's.
PairD2min pair_d2min(const std::vector<Vec3>& x0, const std::vector<Vec3>& x1,
                     const std::vector<double>& r0, const WindowOptions& w);

// The pairs (k, k + stride), k = 0, stride, 2 stride, ... of a bending run, the stride the whole
// frames nearest w.strain_increment; epsilon, sigma and phi (volume_fraction, NaN where not
// recorded) sampled at the frame times. Throws InputError naming the file.
struct RunPairs {
  std::vector<PairD2min> pairs;
  std::size_t stride = 0;
  double frame_strain = 0.0;  // nominal strain between consecutive frames
  double d_mean = 0.0;        // m, of the last pair's reference frame
  std::size_t excluded = 0;   // over all pairs
};
RunPairs d2min_over_run(const GranbeamFile& f, const WindowOptions& w);

// The sigma windows the pairs fall in, increasing, each once.
std::vector<long> windows_present(const std::vector<PairD2min>& pairs);

// The pair of a window whose sigma is nearest the window's centre (win + 1/2) width; the first of
// equally near ones. Throws std::invalid_argument when no pair is in the window.
const PairD2min& pair_nearest_window_centre(const std::vector<PairD2min>& pairs, long win,
                                            double width);

// The tables: columns and rows added to `t`, whose notes the caller has written.
// One row per pair: mean D_min of the valid particles, of those above the local mid-plane (h > 0)
// and of those below, the pair's phi and valid particle count.
void fill_mean_table(Table& t, const std::vector<PairD2min>& pairs);
// One data block per window: D_min binned over xi (w.height_bins bins) over the window's pairs.
void fill_height_table(Table& t, const std::vector<PairD2min>& pairs,
                       const std::vector<long>& windows, const WindowOptions& w);
// One data block per window with a valid particle: C(r)/C(0) of each pair (positions of its
// reference frame from `positions`, r up to w.ac_r_max d_mean) averaged over the window's pairs
// whose bin has partners.
void fill_autocorrelation_table(
    Table& t, const std::vector<PairD2min>& pairs, const std::vector<long>& windows,
    const WindowOptions& w, double d_mean,
    const std::function<std::vector<Vec3>(std::size_t frame)>& positions);

// The columns of the local-phi table (add_local_phi_rows' rows).
std::vector<Column> local_phi_columns();

// The rows of one window's local-phi table: for the valid particles of pair p, D_min and the
// Voronoi phi of its two frames (v0: reference, v1: later), delta phi = v1 - v0, flagged on the
// boundary where either cell is; above_Y_b from the pair's epsilon against epsilon_y (NaN: no
// Y_b). Returns the window's summary: mean delta phi of the interior cells, top and bottom.
std::string add_local_phi_rows(Table& t, const PairD2min& p, long win, const VoronoiVolumes& v0,
                               const VoronoiVolumes& v1, double epsilon_y);
// The local-phi table of a run: per window the pair nearest the window's centre, the Voronoi cells
// of its two frames bounded by each frame's membrane (frame_voronoi), its rows, and notes naming
// the container and each window's means.
void fill_local_phi_table(Table& t, const GranbeamFile& f, const std::vector<PairD2min>& pairs,
                          const std::vector<long>& windows, const WindowOptions& w,
                          double epsilon_y);

}  // namespace granbeam::analysis
