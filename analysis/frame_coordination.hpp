#pragma once
// Contact numbers of one frame of a granbeam file, with the walls the file holds for that frame
// (docs/analysis.md, "coordination").
#include <vector>

#include "analysis/coordination.hpp"
#include "analysis/granbeam_file.hpp"

namespace granbeam::analysis {

// Wall contacts per grain at `frame`: grain-membrane contacts from the membrane's vertex frame
// (/particles/membrane, written with every grain frame), or from the final state's membrane
// (/checkpoint/membrane) for the last frame of a file without membrane frames; grain-plane
// contacts of the final state's planes, for the last frame only (planes have no frames). Rods
// and supports are not counted.
std::vector<int> frame_wall_contacts(const GranbeamFile& f, long frame, const std::vector<Vec3>& x,
                                     const std::vector<double>& r);

// coordination() of `frame`: grain-grain contacts with overlap > 0 and frame_wall_contacts(), so
// that a grain held by the membrane is not taken for a rattler.
Coordination frame_coordination(const GranbeamFile& f, long frame);

}  // namespace granbeam::analysis
