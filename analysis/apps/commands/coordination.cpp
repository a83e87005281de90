// granbeam-analyze coordination: contact numbers of one frame of each file, with config values as
// leading columns (docs/analysis.md).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/apps/commands/command.hpp"
#include "analysis/argument_checks.hpp"
#include "analysis/coordination.hpp"
#include "analysis/frame_coordination.hpp"
#include "analysis/granbeam_file.hpp"
#include "analysis/table.hpp"

namespace granbeam::analysis::commands {
namespace {

class CoordinationCommand final : public Command {
 public:
  CLI::App* add_to(CLI::App& app) override {
    auto* s = app.add_subcommand("coordination", "contact numbers of one frame per file");
    s->add_option("--in", ins_, "HDF5 files")->required();
    s->add_option("--out", out_, "one row per file")->required();
    s->add_option("--frame", frame_, "frame (negative: from the end)");
    s->add_option("--key", keys_, "config keys to add as leading columns");
    return s;
  }

  void check() const override { check_analysis_files(ins_, {out_}); }

  void run() const override {
    Table t{"coordination", {}, {}, {}, {}};
    for (const std::string& k : keys_) t.columns.push_back({k, "config"});
    const std::vector<Column> cols = {
        {"particles", "1"},          {"contacts", "1"},      {"z", "1"},     {"rattlers", "1"},
        {"z_without_rattlers", "1"}, {"wall_contacts", "1"}, {"z_wall", "1"}};
    t.columns.insert(t.columns.end(), cols.begin(), cols.end());
    t.note("frame", std::to_string(frame_));
    t.note("wall_contacts",
           "grain-membrane contacts of the frame (local minima of the distance, as the engine; "
           "the final state's membrane where the file has no membrane frames) and grain-plane "
           "contacts of the final state (last frame only); rods and supports not counted");
    for (const std::string& in : ins_) {
      const GranbeamFile f(in);
      const Coordination c = frame_coordination(f, frame_);
      std::vector<double> row;
      for (const std::string& k : keys_) row.push_back(f.config_number(k));
      const std::vector<double> vals = {
          double(c.particles),  double(c.contacts),      c.z,     double(c.rattlers),
          c.z_without_rattlers, double(c.wall_contacts), c.z_wall};
      row.insert(row.end(), vals.begin(), vals.end());
      t.add_row(row);
      t.inputs.push_back(input_provenance(f));
    }
    t.write(out_);
  }

 private:
  std::vector<std::string> ins_, keys_;
  std::string out_;
  long frame_ = -1;
};

}  // namespace

std::unique_ptr<Command> make_coordination() {
  return std::make_unique<CoordinationCommand>();
}

}  // namespace granbeam::analysis::commands
