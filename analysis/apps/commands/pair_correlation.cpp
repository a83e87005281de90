// granbeam-analyze pair-correlation: g(r) of one frame, the paper's definition and centre shells
// corrected for the boundary with random points (docs/analysis.md).
#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "analysis/apps/commands/command.hpp"
#include "analysis/argument_checks.hpp"
#include "analysis/granbeam_file.hpp"
#include "analysis/pair_correlation.hpp"
#include "analysis/pairs.hpp"
#include "analysis/table.hpp"
#include "sim/core/error.hpp"

namespace granbeam::analysis::commands {
namespace {

class PairCorrelationCommand final : public Command {
 public:
  CLI::App* add_to(CLI::App& app) override {
    auto* s = app.add_subcommand("pair-correlation", "g(r): the paper's and centre shells");
    s->add_option("--in", in_, "HDF5 file")->required();
    s->add_option("--out", out_, "table")->required();
    s->add_option("--frame", frame_, "frame (negative: from the end)");
    s->add_option("--r-max", r_max_, "in mean diameters")->check(CLI::PositiveNumber);
    s->add_option("--bins", bins_)->check(CLI::PositiveNumber);
    s->add_option("--random-factor", random_factor_, "random points per particle")
        ->check(CLI::PositiveNumber);
    s->add_option("--seed", seed_);
    return s;
  }

  void check() const override {
    check_analysis_files({in_}, {out_});
    check_option_range("--r-max", r_max_, 1e-3, 1e3);
    check_option_range("--bins", bins_, 1, 1e6);
    check_option_range("--random-factor", random_factor_, 1e-3, 1e4);
    // Random points, the pairs within r_max (~8 phi r^3 per centre), bins.
    const double n = static_cast<double>(frame_particle_count(in_));
    check_memory_estimate(
        n * (24.0 * random_factor_ +
             16.0 * 8.0 * 0.64 * std::pow(r_max_, 3) * (1 + random_factor_)) +
            32.0 * bins_,
        fmt::format("pair-correlation of {} ({} particles, --random-factor {}, --r-max {})", in_, n,
                    random_factor_, r_max_));
  }

  void run() const override;

 private:
  std::string in_, out_;
  long frame_ = -1;
  double r_max_ = 5.0, random_factor_ = 20.0;
  int bins_ = 100;
  unsigned long long seed_ = 1;
};

void PairCorrelationCommand::run() const {
  const GranbeamFile f(in_);
  const auto x = f.positions(frame_);
  const double d = mean_diameter(f.radii(frame_));
  Vec3 lo, hi;
  bounding_box(x, lo, hi);
  PairCorrelation g;
  PaperPairCorrelation gp;
  try {
    g = pair_correlation(x, lo, hi, {r_max_ * d, bins_, random_factor_, seed_});
    gp = paper_pair_correlation(x, f.radii(frame_), r_max_ * d, bins_);
  } catch (const std::invalid_argument& e) {
    throw InputError(in_ + ": " + e.what());
  }
  Table t{"pair-correlation", {}, {input_provenance(f)}, {}, {}};
  t.note("frame", std::to_string(frame_));
  t.note("d_mean", d, "m");
  // The preparation parameters of the packing (figure legends; NaN where the beam config has
  // none).
  t.note("phi_init", optional_config_number(f, "grains.phi_init"), "1");
  t.note("dp", optional_config_number(f, "jam.dp_target"), "Pa");
  t.note("mu_init", optional_config_number(f, "grains.mu_init"), "1");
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
                                  g.random_points, seed_));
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
  t.write(out_);
}

}  // namespace

std::unique_ptr<Command> make_pair_correlation() {
  return std::make_unique<PairCorrelationCommand>();
}

}  // namespace granbeam::analysis::commands
