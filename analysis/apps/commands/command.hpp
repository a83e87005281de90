#pragma once
// One granbeam-analyze subcommand (docs/analysis.md, "granbeam-analyze"): its CLI11 options, its
// argument checks and its call into the analysis library. Each lives in its own file here and is
// listed in registry.cpp; the options shared by several commands are declared below.
#include <CLI/CLI.hpp>

#include <limits>
#include <string>
#include <vector>

#include "analysis/bending_curve.hpp"
#include "analysis/windows.hpp"

namespace granbeam::analysis::commands {

class Command {
 public:
  Command() = default;
  Command(const Command&) = delete;  // CLI11 holds pointers to the options' members
  Command& operator=(const Command&) = delete;
  virtual ~Command() = default;

  // Adds the subcommand and its options, which write into this object's members.
  virtual CLI::App* add_to(CLI::App& app) = 0;
  // Everything that can be told before any work (argument_checks.hpp): the files first, then the
  // numbers, the memory an analysis would need and the inputs' state. Throws InputError.
  virtual void check() const = 0;
  // The analysis and its tables; bad input throws InputError naming the file.
  virtual void run() const = 0;
};

// --filter-strain and --epsilon-max: the Y_b filter and E_b fit range of a run's curve, with the
// checks that CLI11's ranges let through (NaN, infinity).
void add_curve_options(CLI::App* s, CurveOptions& o);
void check_curve_options(const CurveOptions& o);

// --allow-partial of the analyses that can read an interrupted stage's frames so far.
void add_allow_partial(CLI::App* s, bool& allow);

// --at-sigma and --strain-increment (d2min, displacement): the frame pair a strain increment apart
// whose mean sigma is nearest at_sigma, instead of --ref-frame and --frame.
struct SigmaPairOptions {
  double at_sigma = std::numeric_limits<double>::quiet_NaN(), increment = kPaperSnapshotStrain;
};
void add_sigma_pair_options(CLI::App* s, SigmaPairOptions& o);
void check_sigma_pair_options(const SigmaPairOptions& o);

}  // namespace granbeam::analysis::commands
