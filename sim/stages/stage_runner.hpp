#pragma once
// The common main() of granbeam-prepare, -jam and -bend (docs/stages.md): command line, input
// checks, scene translation, the run loop with the stage's end criterion, resume.
namespace granbeam {

enum class StageKind { Prepare, Jam, Bend };

int stage_main(StageKind kind, int argc, char** argv);

}  // namespace granbeam
