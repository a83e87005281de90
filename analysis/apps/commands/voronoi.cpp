// granbeam-analyze voronoi: the radical Voronoi local volume fraction of one frame, bounded by the
// frame's membrane (docs/analysis.md).
#include <limits>
#include <string>

#include "analysis/apps/commands/command.hpp"
#include "analysis/argument_checks.hpp"
#include "analysis/table.hpp"
#include "analysis/voronoi.hpp"

namespace granbeam::analysis::commands {
namespace {

class VoronoiCommand final : public Command {
 public:
  CLI::App* add_to(CLI::App& app) override {
    auto* s = app.add_subcommand("voronoi", "radical Voronoi local volume fraction");
    s->add_option("--in", in_, "HDF5 file")->required();
    s->add_option("--out", out_, "per-particle table")->required();
    s->add_option("--frame", frame_, "frame (negative: from the end)");
    return s;
  }

  void check() const override { check_analysis_files({in_}, {out_}); }

  void run() const override {
    const GranbeamFile f(in_);
    const auto x = f.positions(frame_);
    const auto r = f.radii(frame_);
    std::string container;
    const VoronoiVolumes v = frame_voronoi(f, frame_, container);
    double phi_sum = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (!v.on_boundary[i]) phi_sum += v.volume_fraction[i];
    const std::size_t interior = x.size() - v.boundary_cells;
    Table t{"voronoi", {}, {input_provenance(f)}, {}, {}};
    t.note("frame", std::to_string(frame_));
    t.note("container", container);
    t.note("container_volume", v.container_volume, "m^3");
    t.note("sum_cell_volumes", v.total_volume, "m^3");
    t.note("boundary_cells",
           std::to_string(v.boundary_cells) +
               " (a face on the membrane or the box; left out of phi_interior_mean)");
    t.note("box_cells", std::to_string(v.box_cells) + " (reaching the container box)");
    t.note("phi_interior_mean",
           interior > 0 ? phi_sum / double(interior) : std::numeric_limits<double>::quiet_NaN(),
           "1");
    t.columns = {{"index", "1"},     {"x", "m"},          {"y", "m"},
                 {"z", "m"},         {"radius", "m"},     {"cell_volume", "m^3"},
                 {"phi_local", "1"}, {"on_boundary", "1"}};
    for (std::size_t i = 0; i < x.size(); ++i)
      t.add_row({double(i), x[i].x, x[i].y, x[i].z, r[i], v.cell_volume[i], v.volume_fraction[i],
                 double(v.on_boundary[i])});
    t.write(out_);
  }

 private:
  std::string in_, out_;
  long frame_ = -1;
};

}  // namespace

std::unique_ptr<Command> make_voronoi() {
  return std::make_unique<VoronoiCommand>();
}

}  // namespace granbeam::analysis::commands
