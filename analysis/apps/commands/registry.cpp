// The list of granbeam-analyze's commands.
//
// To add a command: write analysis/apps/commands/<name>.cpp with a Command (command.hpp) that adds
// its subcommand and options, checks its arguments and calls into the analysis library (whose new
// logic gets its own analysis/<file>.cpp and tests/unit/test_analysis_<file>.cpp), ending in a
// factory `std::unique_ptr<Command> make_<name>()`; then declare that factory below and add it to
// kFactories, at the place its subcommand should take in --help. CMakeLists.txt globs the folder.
#include "analysis/apps/commands/registry.hpp"

namespace granbeam::analysis::commands {

std::unique_ptr<Command> make_stress_strain();
std::unique_ptr<Command> make_friction_fit();
std::unique_ptr<Command> make_coordination();
std::unique_ptr<Command> make_pair_correlation();
std::unique_ptr<Command> make_d2min();
std::unique_ptr<Command> make_voronoi();
std::unique_ptr<Command> make_displacement();
std::unique_ptr<Command> make_force_per_contact();
std::unique_ptr<Command> make_d2min_windows();
std::unique_ptr<Command> make_beam_properties();
std::unique_ptr<Command> make_strength_table();
std::unique_ptr<Command> make_paper_comparison();
std::unique_ptr<Command> make_provenance();

namespace {
// In --help order.
constexpr std::unique_ptr<Command> (*kFactories[])() = {
    make_stress_strain, make_friction_fit,    make_coordination,   make_pair_correlation,
    make_d2min,         make_voronoi,         make_displacement,   make_force_per_contact,
    make_d2min_windows, make_beam_properties, make_strength_table, make_paper_comparison,
    make_provenance};
}  // namespace

Registry::Registry(CLI::App& app) {
  for (auto factory : kFactories) {
    std::unique_ptr<Command> c = factory();
    CLI::App* sub = c->add_to(app);
    commands_.emplace_back(sub, std::move(c));
  }
}

const Command* Registry::selected() const {
  for (const auto& [sub, command] : commands_)
    if (sub->parsed()) return command.get();
  return nullptr;
}

}  // namespace granbeam::analysis::commands
