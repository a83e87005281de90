// granbeam-analyze force-per-contact: mean contact forces and the fraction of contacts at the
// Coulomb limit per contact snapshot of a bending run (docs/analysis.md).
#include <string>

#include "analysis/apps/commands/command.hpp"
#include "analysis/argument_checks.hpp"
#include "analysis/bending_curve.hpp"
#include "analysis/contact_snapshots.hpp"
#include "analysis/table.hpp"

namespace granbeam::analysis::commands {
namespace {

class ForcePerContactCommand final : public Command {
 public:
  CLI::App* add_to(CLI::App& app) override {
    auto* s = app.add_subcommand("force-per-contact", "force per contact versus sigma");
    s->add_option("--in", in_, "bending HDF5 file with /contacts/grains")->required();
    s->add_option("--out", out_, "one row per contact snapshot")->required();
    s->add_option("--threshold", threshold_, "Coulomb-limit fraction")->check(CLI::Range(0.0, 1.0));
    add_curve_options(s, curve_);
    return s;
  }

  void check() const override {
    check_analysis_files({in_}, {out_});
    check_curve_options(curve_);
    check_complete_inputs({in_});
  }

  void run() const override {
    const GranbeamFile f(in_);
    const ContactSnapshots c = read_contact_snapshots(f);
    double yb, eps_y;
    curve_strength(f, curve_, yb, eps_y);
    Table t{"force-per-contact", {}, {input_provenance(f)}, {}, {}};
    t.note("mu_p", optional_config_number(f, "materials.grain.friction"), "1");
    t.note("E_p", optional_config_number(f, "materials.grain.youngs_modulus"), "Pa");
    t.note("mu", c.mu, "1 (attribute of /contacts/grains)");
    t.note("threshold", threshold_, "1 (at the Coulomb limit: |F_t| >= threshold mu F_n)");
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
      const ContactForceSummary m = contact_force_summary(c, std::size_t(c.offset[s]),
                                                          std::size_t(c.offset[s + 1]), threshold_);
      undefined += m.undefined_ratio;
      t.add_row({double(c.step[s]), c.time[s], c.epsilon[s], c.sigma[s], double(m.contacts),
                 m.mean_force, m.mean_normal, m.mean_tangential, m.coulomb_fraction,
                 double(m.at_limit), double(m.undefined_ratio)});
    }
    t.note("undefined_coulomb_ratio_total",
           std::to_string(undefined) +
               " contacts with NaN coulomb_ratio (mu F_n <= 0), not at the limit");
    t.write(out_);
  }

 private:
  std::string in_, out_;
  double threshold_ = 0.95;
  CurveOptions curve_;
};

}  // namespace

std::unique_ptr<Command> make_force_per_contact() {
  return std::make_unique<ForcePerContactCommand>();
}

}  // namespace granbeam::analysis::commands
