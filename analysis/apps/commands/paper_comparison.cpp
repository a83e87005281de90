// granbeam-analyze paper-comparison: our Y_b fits and each run's Y_b next to the paper's Table I
// (docs/analysis.md, "Comparison with the paper").
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/apps/commands/command.hpp"
#include "analysis/argument_checks.hpp"
#include "analysis/paper_table.hpp"
#include "analysis/strength_table.hpp"
#include "sim/core/error.hpp"

namespace granbeam::analysis::commands {
namespace {

class PaperComparisonCommand final : public Command {
 public:
  CLI::App* add_to(CLI::App& app) override {
    auto* s =
        app.add_subcommand("paper-comparison", "our Y_b fits and runs next to the paper's Table I");
    s->add_option("--in", ins_, "friction-fit tables (.dat, with --label)")->required();
    s->add_option("--paper", paper_, "the paper's Table I (E_p[MPa] protocol Y0 Yinf a)");
    s->add_option("--factor", factor_, "agreement: ours / paper within [1/factor, factor]")
        ->check(CLI::Range(1.0, 100.0));
    s->add_option("--markdown", md_, "fit parameters next to the paper's, as Markdown");
    s->add_option("--latex", tex_, "fit parameters next to the paper's, as LaTeX");
    s->add_option("--runs-markdown", runs_md_, "each run's Y_b next to the paper's fit, Markdown");
    s->add_option("--runs-latex", runs_tex_, "each run's Y_b next to the paper's fit, LaTeX");
    return s;
  }

  void check() const override { check_analysis_files(ins_, {md_, tex_, runs_md_, runs_tex_}); }

  void run() const override {
    std::vector<PaperStrengthFit> paper;
    try {
      paper = read_paper_table(paper_);
    } catch (const std::runtime_error& e) {
      throw InputError(e.what());
    }
    const std::vector<DatTable> fits = read_friction_fit_tables(ins_);
    const TextTable f = fit_comparison_table(fits, paper, factor_);
    const TextTable r = run_comparison_table(fits, paper, factor_);
    if (!md_.empty()) f.write_markdown(md_);
    if (!tex_.empty()) f.write_latex(tex_);
    if (!runs_md_.empty()) r.write_markdown(runs_md_);
    if (!runs_tex_.empty()) r.write_latex(runs_tex_);
  }

 private:
  std::vector<std::string> ins_;
  std::string paper_ = "experiments/paper_table_I.dat", md_, tex_, runs_md_, runs_tex_;
  double factor_ = 1.5;
};

}  // namespace

std::unique_ptr<Command> make_paper_comparison() {
  return std::make_unique<PaperComparisonCommand>();
}

}  // namespace granbeam::analysis::commands
