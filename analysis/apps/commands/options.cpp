// The options several granbeam-analyze commands share (command.hpp).
#include <cmath>

#include "analysis/apps/commands/command.hpp"
#include "analysis/argument_checks.hpp"

namespace granbeam::analysis::commands {

void add_curve_options(CLI::App* s, CurveOptions& o) {
  s->add_option("--filter-strain", o.filter_strain,
                "Y_b: Gaussian filter sd and persistence of the turning point, as a strain")
      ->check(CLI::Range(1.0e-6, 0.1));
  s->add_option("--epsilon-max", o.epsilon_max, "E_b fit range and start of the Y_b search")
      ->check(CLI::PositiveNumber);
}

void check_curve_options(const CurveOptions& o) {
  check_option_range("--filter-strain", o.filter_strain, 1e-6, 0.1);
  check_option_range("--epsilon-max", o.epsilon_max, 1e-9, 1.0);
}

void add_allow_partial(CLI::App* s, bool& allow) {
  s->add_flag("--allow-partial", allow,
              "also read an interrupted stage's file (a periodic checkpoint of a run in progress, "
              "a --until stop): the frames so far, noted as status=interrupted in the header");
}

void add_sigma_pair_options(CLI::App* s, SigmaPairOptions& o) {
  s->add_option("--at-sigma", o.at_sigma,
                "instead of the frames: the pair a strain increment apart nearest this sigma, Pa");
  s->add_option("--strain-increment", o.increment, "with --at-sigma")->check(CLI::PositiveNumber);
}

void check_sigma_pair_options(const SigmaPairOptions& o) {
  check_option_range("--strain-increment", o.increment, 1e-12, 1.0);
  if (!std::isnan(o.at_sigma)) check_option_range("--at-sigma", o.at_sigma, -1e12, 1e12);
}

}  // namespace granbeam::analysis::commands
