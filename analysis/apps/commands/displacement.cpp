// granbeam-analyze displacement: the coarse-grained displacement field between two frames,
// relative to the beam's centre and its motion, with the neutral plane (docs/analysis.md).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/apps/commands/command.hpp"
#include "analysis/argument_checks.hpp"
#include "analysis/coarse_grain.hpp"
#include "analysis/displacement.hpp"
#include "analysis/frame_selection.hpp"
#include "analysis/pairs.hpp"
#include "analysis/table.hpp"
#include "sim/core/error.hpp"

namespace granbeam::analysis::commands {
namespace {

void note_centre(Table& t, const BeamCentre& c, const BeamNeutralPlane& np) {
  t.note("centre",
         fmt::format("{:.10g} {:.10g} {:.10g} m (the midspan point x_c in the reference frame: "
                     "L/2, 0, the grains' mid-height at x = L/2), L = {:.6g} m{}",
                     c.point.x, c.point.y, c.point.z, c.length, c.source));
  t.note("centre_motion",
         fmt::format(
             "{:.6g} {:.6g} {:.6g} m (the beam's coarse-grained displacement at the "
             "centre, subtracted from every grain's; the direction factor is taken from x_c + u_c)",
             c.motion.x, c.motion.y, c.motion.z));
  t.note("neutral_plane_xi", np.plane.xi,
         "1 (h / local half thickness where dr_x changes sign, - above; grains with d_mean <= "
         "|x - L/2| <= L/2 - 2 d_mean, 10 bins)");
  t.note("neutral_plane_h", np.h, "m (neutral_plane_xi times the mean local half thickness)");
  t.note("neutral_plane_crossings",
         std::to_string(np.plane.crossings) + " sign changes of the profile");
}

// The curve's epsilon and sigma over the pair: the mean of the two frames' values.
void note_curve_at(Table& t, const GranbeamFile& f, long ref_frame, long frame) {
  for (const char* q : {"epsilon", "sigma"}) {
    const Series s = f.has_observable(q) ? f.observable(q) : Series{};
    t.note(
        q,
        0.5 * (value_at_time(s, f.frame_time(ref_frame)) + value_at_time(s, f.frame_time(frame))),
        std::string(q) == "sigma" ? "Pa (mean of the two frames)" : "1 (mean of the two frames)");
  }
}

class DisplacementCommand final : public Command {
 public:
  CLI::App* add_to(CLI::App& app) override {
    auto* s = app.add_subcommand("displacement", "coarse-grained displacement field");
    s->add_option("--in", in_, "HDF5 file")->required();
    s->add_option("--out", out_, "grid table")->required();
    s->add_option("--ref-frame", ref_frame_, "earlier frame");
    s->add_option("--frame", frame_, "later frame");
    s->add_option("--spacing", spacing_, "grid spacing, mean diameters")
        ->check(CLI::PositiveNumber);
    s->add_flag("--mass-weighted", mass_weighted_, "weight by mass instead of number");
    add_sigma_pair_options(s, pair_);
    return s;
  }

  void check() const override {
    check_analysis_files({in_}, {out_});
    check_option_range("--spacing", spacing_, 1e-2, 1e4);
    check_sigma_pair_options(pair_);
    // Grid nodes (~1.5 per particle volume / spacing^3), each a few rows.
    const double n = static_cast<double>(frame_particle_count(in_));
    check_memory_estimate(
        1.5 * std::max(n, 1.0) / std::pow(spacing_, 3) * 256.0,
        fmt::format("displacement grid of {} ({} particles, --spacing {})", in_, n, spacing_));
  }

  void run() const override;

 private:
  std::string in_, out_;
  long ref_frame_ = 0, frame_ = -1;
  double spacing_ = 1.0;
  bool mass_weighted_ = false;
  SigmaPairOptions pair_;
};

void DisplacementCommand::run() const {
  const GranbeamFile f(in_);
  long ref_frame = ref_frame_, frame = frame_;
  select_sigma_pair(f, pair_.at_sigma, pair_.increment, ref_frame, frame);
  const auto x0 = f.positions(ref_frame), x1 = f.positions(frame);
  const auto r = f.radii(frame);
  const double d = mean_diameter(r);
  // The beam's midspan point in the reference frame (docs/physics.md); L from the beam config.
  const double length = optional_config_number(f, "beam.length");
  BeamCentre centre;
  try {
    centre = locate_beam_centre(x0, x1, length, d);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::isnan(length)
                         ? in_ + ": " + e.what()
                         : fmt::format("{}: {} in frame {}", in_, e.what(), ref_frame));
  }
  const auto u = centre_relative_displacement(x0, x1, centre.point, centre.motion);
  const BeamNeutralPlane np = beam_neutral_plane(x1, r, u, centre, d);
  std::vector<double> w;
  if (mass_weighted_)
    for (double ri : r) w.push_back(ri * ri * ri);  // equal density: mass ~ R^3
  Vec3 lo, hi;
  bounding_box(x1, lo, hi);
  const std::vector<Vec3> q = grid_nodes(lo, hi, spacing_ * d);
  const CoarseField c = coarse_grain(x1, u, w, q, d);
  Table t{"displacement", {}, {input_provenance(f)}, {}, {}};
  t.note("reference_frame", fmt::format("{} (t = {:.10g} s)", ref_frame, f.frame_time(ref_frame)));
  t.note("frame", fmt::format("{} (t = {:.10g} s)", frame, f.frame_time(frame)));
  t.note("kernel", fmt::format("Gaussian, w = d_mean = {:.6g} m, cut at 3w; {} weighted", d,
                               mass_weighted_ ? "mass" : "number"));
  note_centre(t, centre, np);
  note_curve_at(t, f, ref_frame, frame);
  t.columns = {{"x", "m"},
               {"y", "m"},
               {"z", "m"},
               {"dr_x", "m"},
               {"dr_y", "m"},
               {"dr_z", "m"},
               {"density", mass_weighted_ ? "m^3 m-3" : "m-3"}};
  for (std::size_t k = 0; k < q.size(); ++k)
    t.add_row({q[k].x, q[k].y, q[k].z, c.value[k].x, c.value[k].y, c.value[k].z, c.density[k]});
  t.write(out_);
}

}  // namespace

std::unique_ptr<Command> make_displacement() {
  return std::make_unique<DisplacementCommand>();
}

}  // namespace granbeam::analysis::commands
