// granbeam-analyze friction-fit: Y_b(mu_p) = (Y0 - Yinf) exp(-a mu_p) + Yinf over the bending
// runs of a sweep group (docs/analysis.md).
#include <string>
#include <vector>

#include "analysis/apps/commands/command.hpp"
#include "analysis/argument_checks.hpp"
#include "analysis/bending_curve.hpp"
#include "analysis/friction_fit.hpp"
#include "analysis/table.hpp"
#include "sim/core/error.hpp"

namespace granbeam::analysis::commands {
namespace {

class FrictionFitCommand final : public Command {
 public:
  CLI::App* add_to(CLI::App& app) override {
    auto* s = app.add_subcommand("friction-fit", "Y_b(mu_p) exponential fit over several runs");
    s->add_option("--in", ins_,
                  "bending HDF5 files, or beam-properties tables (.dat: the rows of archived "
                  "cases, docs/pipeline.md)")
        ->required();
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
    if (!from_rows()) return check_complete_inputs(ins_);
    for (const std::string& in : ins_)
      if (!is_dat(in))
        throw InputError(in +
                         ": friction-fit reads bending files or beam-properties tables "
                         "(.dat), not both at once");
    if (mu_key_ != kMuKey)
      throw InputError("--mu-key " + mu_key_ + ": beam-properties tables hold " + kMuKey +
                       " (their mu_p column) only");
    try {
      (void)friction_runs_from_rows(read_rows());
    } catch (const std::runtime_error& e) {
      throw InputError(e.what());
    }
  }

  void run() const override {
    if (from_rows()) return run_from_rows();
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
  static constexpr const char* kMuKey = "materials.grain.friction";
  static bool is_dat(const std::string& path) {
    return path.size() > 4 && path.compare(path.size() - 4, 4, ".dat") == 0;
  }
  bool from_rows() const { return !ins_.empty() && is_dat(ins_.front()); }
  std::vector<DatTable> read_rows() const {
    std::vector<DatTable> rows;
    for (const std::string& in : ins_) rows.push_back(read_dat_table(in));
    return rows;
  }

  // The same fit from the rows beam-properties wrote (E_b and Y_b as computed there, with the
  // default curve options): the tables and heatmaps rebuilt from archived cases alone.
  void run_from_rows() const {
    const RunsFromRows r = friction_runs_from_rows(read_rows());
    const FrictionFit fit = fit_friction_runs(r.runs);
    const FrictionFitNotes notes{label_, mu_key_, common_value(r.e_p), curve_.filter_strain};
    Table t = friction_fit_table(r.runs, fit, notes, r.inputs);
    std::string from;
    for (const std::string& in : ins_) from += (from.empty() ? "" : " ") + in;
    t.note("runs_from", from + " (beam-properties rows)");
    t.write(out_);
    if (!curve_out_.empty()) friction_fit_curve(t, r.runs, fit).write(curve_out_);
  }

  std::vector<std::string> ins_;
  std::string out_, curve_out_, label_, mu_key_ = kMuKey;
  CurveOptions curve_;
};

}  // namespace

std::unique_ptr<Command> make_friction_fit() {
  return std::make_unique<FrictionFitCommand>();
}

}  // namespace granbeam::analysis::commands
