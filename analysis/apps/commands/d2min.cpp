// granbeam-analyze d2min: D2min per particle between two frames, or the pair a strain increment
// apart nearest a stress, and optionally the autocorrelation of D_min (docs/analysis.md).
#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "analysis/apps/commands/command.hpp"
#include "analysis/argument_checks.hpp"
#include "analysis/coordination.hpp"
#include "analysis/d2min.hpp"
#include "analysis/frame_selection.hpp"
#include "analysis/pairs.hpp"
#include "analysis/table.hpp"

namespace granbeam::analysis::commands {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

class D2minCommand final : public Command {
 public:
  CLI::App* add_to(CLI::App& app) override {
    auto* s = app.add_subcommand("d2min", "D2min per particle between two frames");
    s->add_option("--in", in_, "HDF5 file")->required();
    s->add_option("--out", out_, "per-particle table")->required();
    s->add_option("--ref-frame", ref_frame_, "reference frame");
    s->add_option("--frame", frame_, "deformed frame");
    s->add_option("--cutoff", cutoff_, "neighbour cutoff, mean diameters")
        ->check(CLI::PositiveNumber);
    s->add_option("--min-contacts", min_contacts_);
    s->add_option("--autocorrelation", ac_out_, "also write C(r)/C(0) of D_min");
    s->add_option("--ac-r-max", ac_r_max_, "in mean diameters")->check(CLI::PositiveNumber);
    s->add_option("--ac-bins", ac_bins_)->check(CLI::PositiveNumber);
    add_sigma_pair_options(s, pair_);
    return s;
  }

  void check() const override {
    check_analysis_files({in_}, {out_, ac_out_});
    check_option_range("--cutoff", cutoff_, 1e-3, 1e2);
    check_option_range("--ac-r-max", ac_r_max_, 1e-3, 1e3);
    check_option_range("--ac-bins", ac_bins_, 1, 1e6);
    check_sigma_pair_options(pair_);
  }

  void run() const override;

 private:
  void write_autocorrelation(const Table& t, const std::vector<Vec3>& x0,
                             const std::vector<double>& value,
                             const std::vector<std::uint8_t>& valid, double d) const;

  std::string in_, out_, ac_out_;
  long ref_frame_ = 0, frame_ = -1;
  double cutoff_ = 1.5, ac_r_max_ = 5.0;
  int min_contacts_ = 3, ac_bins_ = 20;
  SigmaPairOptions pair_;
};

void D2minCommand::run() const {
  const GranbeamFile f(in_);
  long ref_frame = ref_frame_, frame = frame_;
  select_sigma_pair(f, pair_.at_sigma, pair_.increment, ref_frame, frame);
  const auto x0 = f.positions(ref_frame), x1 = f.positions(frame);
  const auto r0 = f.radii(ref_frame);
  const double d = mean_diameter(r0);
  const Coordination c = coordination(x0.size(), find_contacts(x0, r0), {});
  const D2minResult r = d2min(x0, x1, cutoff_ * d, c.contact_count, min_contacts_);
  Table t{"d2min", {}, {input_provenance(f)}, {}, {}};
  t.note("reference_frame", fmt::format("{} (t = {:.10g} s)", ref_frame, f.frame_time(ref_frame)));
  t.note("frame", fmt::format("{} (t = {:.10g} s)", frame, f.frame_time(frame)));
  t.note("d_mean", d, "m");
  t.note("neighbour_cutoff", cutoff_ * d, "m");
  t.note("min_contacts", std::to_string(min_contacts_));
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
  t.write(out_);
  if (!ac_out_.empty()) write_autocorrelation(t, x0, value, valid, d);
}

void D2minCommand::write_autocorrelation(const Table& t, const std::vector<Vec3>& x0,
                                         const std::vector<double>& value,
                                         const std::vector<std::uint8_t>& valid, double d) const {
  const Autocorrelation a = autocorrelation(x0, value, valid, ac_r_max_ * d, ac_bins_);
  Table s{"d2min autocorrelation",
          t.notes,
          t.inputs,
          {{"r", "m"}, {"r_over_d_mean", "1"}, {"C_over_C0", "1"}, {"particles", "1"}},
          {}};
  s.note("C0", a.c0, "1 (D_min/d_mean)^2");
  for (std::size_t b = 0; b < a.r.size(); ++b)
    s.add_row({a.r[b], a.r[b] / d, a.c[b], a.particles[b]});
  s.write(ac_out_);
}

}  // namespace

std::unique_ptr<Command> make_d2min() {
  return std::make_unique<D2minCommand>();
}

}  // namespace granbeam::analysis::commands
