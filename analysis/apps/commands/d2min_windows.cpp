// granbeam-analyze d2min-windows: D_min between frames a strain increment apart over a bending
// run, in sigma windows: per pair means, height profiles, autocorrelation and Voronoi delta phi
// (docs/analysis.md).
#include <fmt/format.h>

#include <string>
#include <vector>

#include "analysis/apps/commands/command.hpp"
#include "analysis/argument_checks.hpp"
#include "analysis/bending_curve.hpp"
#include "analysis/d2min_windows.hpp"
#include "analysis/table.hpp"
#include "sim/core/error.hpp"

namespace granbeam::analysis::commands {
namespace {

class D2minWindowsCommand final : public Command {
 public:
  CLI::App* add_to(CLI::App& app) override;

  void check() const override {
    check_analysis_files({in_}, {mean_out_, height_out_, ac_out_, phi_out_});
    check_curve_options(curve_);
    check_option_range("--strain-increment", w_.strain_increment, 1e-12, 1.0);
    check_option_range("--window", w_.window, 1e-6, 1e12);
    check_option_range("--height-bins", w_.height_bins, 1, 1e6);
    check_option_range("--slab-width", w_.slab_width, 1e-3, 1e3);
    check_option_range("--cutoff", w_.cutoff, 1e-3, 1e2);
    check_option_range("--ac-r-max", w_.ac_r_max, 1e-3, 1e3);
    check_option_range("--ac-bins", w_.ac_bins, 1, 1e6);
    check_complete_inputs({in_});
    if (mean_out_.empty() && height_out_.empty() && ac_out_.empty() && phi_out_.empty())
      throw InputError(
          "d2min-windows: give at least one of --mean, --height, --autocorrelation, "
          "--local-phi");
  }

  void run() const override;

 private:
  std::string in_, mean_out_, height_out_, ac_out_, phi_out_;
  WindowOptions w_;
  CurveOptions curve_;
};

CLI::App* D2minWindowsCommand::add_to(CLI::App& app) {
  auto* s = app.add_subcommand("d2min-windows",
                               "D_min between frames a strain increment apart, in sigma windows");
  s->add_option("--in", in_, "bending HDF5 file")->required();
  s->add_option("--mean", mean_out_, "table: mean D_min (all, top, bottom) and phi per pair");
  s->add_option("--height", height_out_, "table: D_min versus height per sigma window");
  s->add_option("--autocorrelation", ac_out_, "table: C(r)/C(0) per sigma window");
  s->add_option("--local-phi", phi_out_, "table: D_min and Voronoi delta phi per particle");
  s->add_option("--strain-increment", w_.strain_increment, "strain between compared frames")
      ->check(CLI::PositiveNumber);
  s->add_option("--window", w_.window, "sigma interval, Pa")->check(CLI::PositiveNumber);
  s->add_option("--height-bins", w_.height_bins)->check(CLI::PositiveNumber);
  s->add_option("--slab-width", w_.slab_width, "x slabs of the local faces, mean diameters")
      ->check(CLI::PositiveNumber);
  s->add_option("--cutoff", w_.cutoff, "neighbour cutoff, mean diameters")
      ->check(CLI::PositiveNumber);
  s->add_option("--min-contacts", w_.min_contacts);
  s->add_option("--ac-r-max", w_.ac_r_max, "in mean diameters")->check(CLI::PositiveNumber);
  s->add_option("--ac-bins", w_.ac_bins)->check(CLI::PositiveNumber);
  add_curve_options(s, curve_);
  return s;
}

void D2minWindowsCommand::run() const {
  const GranbeamFile f(in_);
  double yb, eps_y;
  curve_strength(f, curve_, yb, eps_y);
  const RunPairs run = d2min_over_run(f, w_);
  // The notes every table of the run starts with.
  auto base = [&](const std::string& what) {
    Table t{what, {}, {input_provenance(f)}, {}, {}};
    t.note("mu_p", optional_config_number(f, "materials.grain.friction"), "1");
    t.note("E_p", optional_config_number(f, "materials.grain.youngs_modulus"), "Pa");
    t.note("Y_b", yb, "Pa");
    t.note("epsilon_Y", eps_y, "1");
    t.note("strain_increment",
           fmt::format("{} frames x bend.output_strain {:.6g} = {:.6g} nominal (asked {:.6g})",
                       run.stride, run.frame_strain, run.stride * run.frame_strain,
                       w_.strain_increment));
    t.note("pairs",
           "consecutive frames k, k + stride; sigma and epsilon of a pair: the mean of its two "
           "frames");
    t.note("sigma_window", w_.window, "Pa");
    t.note("d_mean", run.d_mean, "m");
    t.note("neighbour_cutoff", w_.cutoff, "d_mean");
    t.note("min_contacts", std::to_string(w_.min_contacts));
    t.note("excluded_total",
           std::to_string(run.excluded) + " particle-pairs (few contacts or singular Y)");
    t.note("height",
           fmt::format("local: slabs of {} d_mean along x; faces = extreme grain surfaces; "
                       "top (compression) h > 0, bottom (tension) h < 0",
                       w_.slab_width));
    return t;
  };
  const std::vector<long> windows = windows_present(run.pairs);
  if (!mean_out_.empty()) {
    Table t = base("d2min-windows mean");
    fill_mean_table(t, run.pairs);
    t.write(mean_out_);
  }
  if (!height_out_.empty()) {
    Table t = base("d2min-windows height");
    t.note("blocks", "one gnuplot data block (index) per sigma window, increasing sigma");
    fill_height_table(t, run.pairs, windows, w_);
    t.write(height_out_);
  }
  if (!ac_out_.empty()) {
    Table t = base("d2min-windows autocorrelation");
    t.note("blocks",
           "one gnuplot data block (index) per sigma window; C(r)/C(0) averaged over the "
           "window's pairs (bins with partners)");
    fill_autocorrelation_table(t, run.pairs, windows, w_, run.d_mean,
                               [&](std::size_t frame) { return f.positions(long(frame)); });
    t.write(ac_out_);
  }
  if (!phi_out_.empty()) {
    Table t = base("d2min-windows local-phi");
    t.note("pairs_used", "per sigma window the pair whose sigma is nearest the window centre");
    t.note("delta_phi",
           "radical Voronoi phi of the later frame minus that of the reference frame; cells "
           "bounded by each frame's membrane; on_boundary = 1: a face on the membrane in either "
           "frame (left out of the means below and of the figure)");
    fill_local_phi_table(t, f, run.pairs, windows, w_, eps_y);
    t.write(phi_out_);
  }
}

}  // namespace

std::unique_ptr<Command> make_d2min_windows() {
  return std::make_unique<D2minWindowsCommand>();
}

}  // namespace granbeam::analysis::commands
