// granbeam-analyze coordination: contact numbers of one frame of each file, with config values as
// leading columns (docs/analysis.md).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/apps/commands/command.hpp"
#include "analysis/argument_checks.hpp"
#include "analysis/coordination.hpp"
#include "analysis/granbeam_file.hpp"
#include "analysis/table.hpp"

namespace granbeam::analysis::commands {
namespace {

// Wall contacts per grain: the final state's planes and membrane, which the file holds for its
// last frame only (none for an earlier frame).
std::vector<int> wall_contacts(const GranbeamFile& f, long frame, const std::vector<Vec3>& x,
                               const std::vector<double>& r) {
  std::vector<Vec3> pp, pn, mv;
  std::vector<std::array<std::uint32_t, 3>> mt;
  if (f.frame_index(frame) + 1 == f.frame_count()) {
    f.final_planes(pp, pn);
    f.final_membrane(mv, mt);
  }
  std::vector<int> walls = plane_contact_counts(x, r, pp, pn);
  const std::vector<int> membrane = membrane_contact_counts(x, r, mv, mt);
  for (std::size_t k = 0; k < walls.size(); ++k) walls[k] += membrane[k];
  return walls;
}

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
           "grain-membrane (local minima of the distance, as the engine) and grain-plane contacts "
           "of the final state (frame -1 only); 0 otherwise");
    for (const std::string& in : ins_) {
      const GranbeamFile f(in);
      const auto x = f.positions(frame_);
      const auto r = f.radii(frame_);
      const std::vector<int> walls = wall_contacts(f, frame_, x, r);
      const Coordination c = coordination(x.size(), find_contacts(x, r), walls);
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
