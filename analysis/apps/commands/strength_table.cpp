// granbeam-analyze strength-table: the report's table of Y_b(mu_p) fit parameters from the
// friction-fit tables (docs/analysis.md).
#include <string>
#include <vector>

#include "analysis/apps/commands/command.hpp"
#include "analysis/argument_checks.hpp"
#include "analysis/strength_table.hpp"

namespace granbeam::analysis::commands {
namespace {

class StrengthTableCommand final : public Command {
 public:
  CLI::App* add_to(CLI::App& app) override {
    auto* s = app.add_subcommand("strength-table", "Y_b(mu_p) fit parameters table");
    s->add_option("--in", ins_, "friction-fit tables (.dat, with --label)")->required();
    s->add_option("--markdown", md_, "table as Markdown");
    s->add_option("--latex", tex_, "table as LaTeX");
    return s;
  }

  void check() const override {
    check_analysis_files(ins_, {md_, tex_});
    check_dat_tables(ins_);
  }

  void run() const override {
    const TextTable t = strength_fit_table(read_friction_fit_tables(ins_));
    if (!md_.empty()) t.write_markdown(md_);
    if (!tex_.empty()) t.write_latex(tex_);
  }

 private:
  std::vector<std::string> ins_;
  std::string md_, tex_;
};

}  // namespace

std::unique_ptr<Command> make_strength_table() {
  return std::make_unique<StrengthTableCommand>();
}

}  // namespace granbeam::analysis::commands
