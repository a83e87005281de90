// granbeam-bend: one stage of the beam protocol (docs/stages.md).
#include "sim/stages/stage_runner.hpp"

int main(int argc, char** argv) {
  return granbeam::stage_main(granbeam::StageKind::Bend, argc, argv);
}
