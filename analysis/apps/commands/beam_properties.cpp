// granbeam-analyze beam-properties: E_b, Y_b, phi_bend and z of every case, as a .dat table and
// the report's Markdown and LaTeX table (docs/analysis.md).
#include <string>
#include <vector>

#include "analysis/apps/commands/command.hpp"
#include "analysis/argument_checks.hpp"
#include "analysis/beam_properties.hpp"

namespace granbeam::analysis::commands {
namespace {

class BeamPropertiesCommand final : public Command {
 public:
  CLI::App* add_to(CLI::App& app) override {
    auto* s = app.add_subcommand("beam-properties", "E_b, Y_b, phi_bend, z of every case");
    s->add_option("--in", ins_, "bending or jammed HDF5 files (case = parent folder)")->required();
    s->add_option("--out", out_, "one row per input (.dat)");
    s->add_option("--markdown", md_, "table as Markdown");
    s->add_option("--latex", tex_, "table as LaTeX");
    add_curve_options(s, curve_);
    add_allow_partial(s, allow_partial_);
    return s;
  }

  void check() const override {
    check_analysis_files(ins_, {out_, md_, tex_});
    check_curve_options(curve_);
    if (!allow_partial_) check_complete_inputs(ins_);
  }

  void run() const override {
    std::vector<BeamPropertiesRow> rows;
    for (const std::string& in : ins_)
      rows.push_back(beam_properties_row(GranbeamFile(in), curve_));
    if (!out_.empty()) beam_properties_table(rows, curve_).write(out_);
    const TextTable text = beam_properties_text(rows);
    if (!md_.empty()) text.write_markdown(md_);
    if (!tex_.empty()) text.write_latex(tex_);
  }

 private:
  std::vector<std::string> ins_;
  std::string out_, md_, tex_;
  CurveOptions curve_;
  bool allow_partial_ = false;
};

}  // namespace

std::unique_ptr<Command> make_beam_properties() {
  return std::make_unique<BeamPropertiesCommand>();
}

}  // namespace granbeam::analysis::commands
