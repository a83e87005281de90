#pragma once
// What the stages add to the run driver's output (docs/stages.md): contact snapshots of the
// bending stage (/contacts/grains) and, on --resume, the frames and snapshots of the file resumed
// from, so a resumed stage writes the same datasets as one uninterrupted run.
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

#include "sim/contact/contact_report.hpp"
#include "sim/core/state.hpp"

namespace granbeam {

// /contacts/grains (docs/checkpoint-format.md, "Contact snapshots"): per snapshot s step, time,
// frame, epsilon, sigma; contacts of snapshot s are rows offset[s] .. offset[s+1]-1.
struct ContactSnapshots {
  std::vector<long long> step, frame;
  std::vector<double> time, epsilon, sigma;
  std::vector<long long> offset{0};
  std::vector<long long> pair;                                                 // [M][2], i < j
  std::vector<double> normal_force, tangential_force, coulomb_ratio, overlap;  // [M]
  std::vector<double> normal;                                                  // [M][3], i -> j
  std::size_t size() const { return step.size(); }
};

// Appends one snapshot of the grain-grain contacts of the last recorded force evaluation.
void take_snapshot(ContactSnapshots& out, const State& s, const ContactReport& pairs,
                   long long frame, double epsilon, double sigma);
// Writes /contacts/grains (chunked, deflated, Fletcher-32) with attribute mu.
void write_snapshots(hid_t file, const ContactSnapshots& c, double mu);
// Reads /contacts/grains of a file (empty when absent), keeping the snapshots with frame < frames.
ContactSnapshots read_snapshots(hid_t file, long long frames);
// Appends b to a (b's offsets shifted).
void append_snapshots(ContactSnapshots& a, const ContactSnapshots& b);

// Frames of `previous` (a checkpoint resumed at step `resume_step`) that an uninterrupted run has
// too: those before resume_step, and the one at resume_step if it is a regular frame
// ((step - origin) % every == 0).
long long frames_to_keep(hid_t previous, long long resume_step, long long origin, long long every);
// In the open output `file`, replaces the first frame of every time series below /particles and
// /observables by the first `keep` frames of the same series in `previous`.
void prepend_frames(hid_t file, hid_t previous, long long keep);
// Rewrites the ParaView sidecar <path>.xdmf for the frames now in <path>.
void rewrite_sidecar(const std::string& path);

}  // namespace granbeam
