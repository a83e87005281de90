// granbeam-analyze provenance: the config hash, version and cost of every run file, each file
// once (docs/analysis.md).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "analysis/apps/commands/command.hpp"
#include "analysis/argument_checks.hpp"
#include "analysis/granbeam_file.hpp"
#include "analysis/table.hpp"

namespace granbeam::analysis::commands {
namespace {

class ProvenanceCommand final : public Command {
 public:
  CLI::App* add_to(CLI::App& app) override {
    auto* s = app.add_subcommand("provenance", "config hashes and cost of run files");
    s->add_option("--in", ins_, "HDF5 files")->required();
    s->add_option("--out", out_, "one row per file")->required();
    return s;
  }

  void check() const override { check_analysis_files(ins_, {out_}); }

  void run() const override {
    Table t{"provenance",
            {},
            {},
            {{"wall_time", "s"}, {"cpu_time", "s"}, {"steps", "1"}, {"threads", "1"}},
            {}};
    double wall = 0, cpu = 0;
    std::vector<std::string> seen;  // a run file linked into several cases counts once
    std::size_t duplicates = 0;
    for (const std::string& in : ins_) {
      std::error_code ec;
      const std::string canon = std::filesystem::weakly_canonical(in, ec).string();
      if (std::find(seen.begin(), seen.end(), canon) != seen.end()) {
        ++duplicates;
        continue;
      }
      seen.push_back(canon);
      const GranbeamFile f(in);
      t.inputs.push_back(input_provenance(f));
      const double w = f.provenance_number("wall_time"), c = f.provenance_number("cpu_time");
      t.add_row({w, c, f.provenance_number("steps"), f.provenance_number("threads")});
      if (std::isfinite(w)) wall += w;
      if (std::isfinite(c)) cpu += c;
    }
    t.note("duplicates_skipped",
           std::to_string(duplicates) + " (the same file under another path)");
    t.note("total_wall_time", wall, "s");
    t.note("total_cpu_time", cpu, "s");
    t.write(out_);
  }

 private:
  std::vector<std::string> ins_;
  std::string out_;
};

}  // namespace

std::unique_ptr<Command> make_provenance() {
  return std::make_unique<ProvenanceCommand>();
}

}  // namespace granbeam::analysis::commands
