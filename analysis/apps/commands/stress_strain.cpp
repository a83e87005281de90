// granbeam-analyze stress-strain: E_b and Y_b of one bending run, and its curve with the
// smoothed series and derivatives the strength rule reads (docs/analysis.md).
#include <limits>
#include <string>

#include "analysis/apps/commands/command.hpp"
#include "analysis/argument_checks.hpp"
#include "analysis/bending_curve.hpp"
#include "analysis/table.hpp"

namespace granbeam::analysis::commands {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void note_curve(Table& t, const BendingCurve& c, const CurveOptions& o) {
  t.note("epsilon_max", o.epsilon_max, "1");
  t.note("filter_strain", o.filter_strain, "1");
  t.note("filter_width", c.strength.filter_width, "samples");
  t.note("Y_b_wiggles",
         std::to_string(c.strength.wiggles) + " sign changes of sigma'' that did not persist");
  t.note("E_b", c.stiffness.modulus, "Pa");
  t.note("E_b_stderr", c.stiffness.modulus_stderr, "Pa");
  t.note("E_b_intercept", c.stiffness.intercept, "Pa");
  t.note("Y_b", c.yb(), "Pa");
  t.note("epsilon_Y", c.epsilon_y(), "1");
  t.note("first_loading_branch", std::to_string(c.branch) + " samples (E_b and Y_b from these)");
}

// The whole curve; the smoothed series and derivatives on the first loading branch only.
void add_curve_rows(Table& t, const BendingCurve& c) {
  t.columns = {{"epsilon", "1"},          {"sigma", "Pa"},           {"epsilon_smooth", "1"},
               {"sigma_smooth", "Pa"},    {"dsigma_depsilon", "Pa"}, {"d2sigma_depsilon2", "Pa"},
               {"loading_direction", "1"}};
  const StrengthResult& s = c.strength;
  for (std::size_t k = 0; k < c.epsilon.size(); ++k) {
    const bool b = k < c.branch;
    t.add_row({c.epsilon[k], c.sigma[k], b ? s.epsilon_smooth[k] : kNaN,
               b ? s.sigma_smooth[k] : kNaN, b ? s.slope[k] : kNaN, b ? s.curvature[k] : kNaN,
               c.direction[k]});
  }
}

class StressStrain final : public Command {
 public:
  CLI::App* add_to(CLI::App& app) override {
    auto* s = app.add_subcommand("stress-strain", "E_b and Y_b of one bending run");
    s->add_option("--in", in_, "bending HDF5 file")->required();
    s->add_option("--out", out_, "table of the curve and its derivatives")->required();
    s->add_option("--summary", summary_, "one-row table E_b, Y_b");
    add_curve_options(s, curve_);
    add_allow_partial(s, allow_partial_);
    return s;
  }

  void check() const override {
    check_analysis_files({in_}, {out_, summary_});
    check_curve_options(curve_);
    if (!allow_partial_) check_complete_inputs({in_});
  }

  void run() const override {
    const GranbeamFile f(in_);
    const BendingCurve c = read_bending_curve(f, curve_);
    Table t{"stress-strain", {}, {input_provenance(f)}, {}, {}};
    note_curve(t, c, curve_);
    add_curve_rows(t, c);
    t.write(out_);
    if (summary_.empty()) return;
    Table s{"stress-strain summary", {}, {input_provenance(f)}, {}, {}};
    s.note("filter_strain", curve_.filter_strain, "1");
    s.columns = {{"E_b", "Pa"},
                 {"E_b_stderr", "Pa"},
                 {"E_b_intercept", "Pa"},
                 {"Y_b", "Pa"},
                 {"epsilon_Y", "1"}};
    s.add_row({c.stiffness.modulus, c.stiffness.modulus_stderr, c.stiffness.intercept, c.yb(),
               c.epsilon_y()});
    s.write(summary_);
  }

 private:
  std::string in_, out_, summary_;
  CurveOptions curve_;
  bool allow_partial_ = false;
};

}  // namespace

std::unique_ptr<Command> make_stress_strain() {
  return std::make_unique<StressStrain>();
}

}  // namespace granbeam::analysis::commands
