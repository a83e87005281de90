// granbeam-analyze friction-fit: Y_b(mu_p) = (Y0 - Yinf) exp(-a mu_p) + Yinf over the bending
// runs of a sweep group (docs/analysis.md).
#include <string>
#include <vector>

#include "analysis/apps/commands/command.hpp"
#include "analysis/argument_checks.hpp"
#include "analysis/bending_curve.hpp"
#include "analysis/friction_fit.hpp"

namespace granbeam::analysis::commands {
namespace {

class FrictionFitCommand final : public Command {
 public:
  CLI::App* add_to(CLI::App& app) override {
    auto* s = app.add_subcommand("friction-fit", "Y_b(mu_p) exponential fit over several runs");
    s->add_option("--in", ins_, "bending HDF5 files")->required();
    s->add_option("--out", out_, "one row per run, fit parameters in the header")->required();
    s->add_option("--curve", curve_out_, "the fitted curve sampled in mu_p");
    s->add_option("--mu-key", mu_key_, "config key of the friction coefficient");
    s->add_option("--label", label_, "label noted in the table (e.g. the protocol)");
    add_curve_options(s, curve_);
    return s;
  }

  void check() const override {
    check_analysis_files(ins_, {out_, curve_out_});
    check_curve_options(curve_);
    check_complete_inputs(ins_);
  }

  void run() const override {
    std::vector<FrictionRun> runs;
    std::vector<InputProvenance> inputs;
    std::vector<double> e_p;
    for (const std::string& in : ins_) {
      const GranbeamFile f(in);
      const BendingCurve c = read_bending_curve(f, curve_);
      inputs.push_back(input_provenance(f));
      e_p.push_back(optional_config_number(f, "materials.grain.youngs_modulus"));
      runs.push_back({f.config_number(mu_key_), c.stiffness.modulus, c.yb(), c.strength.found});
    }
    const FrictionFit fit = fit_friction_runs(runs);
    // Mixed particle stiffness in one group: E_p reported as NaN.
    const FrictionFitNotes notes{label_, mu_key_, common_value(e_p), curve_.filter_strain};
    const Table t = friction_fit_table(runs, fit, notes, inputs);
    t.write(out_);
    if (!curve_out_.empty()) friction_fit_curve(t, runs, fit).write(curve_out_);
  }

 private:
  std::vector<std::string> ins_;
  std::string out_, curve_out_, label_, mu_key_ = "materials.grain.friction";
  CurveOptions curve_;
};

}  // namespace

std::unique_ptr<Command> make_friction_fit() {
  return std::make_unique<FrictionFitCommand>();
}

}  // namespace granbeam::analysis::commands
